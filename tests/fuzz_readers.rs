//! Property tests of the file readers (a bounded stand-in for `cargo fuzz`): each reader is fed
//! several hundred mutations of a valid file (bytes flipped, the file cut short, lines deleted,
//! repeated or replaced with garbage, numbers replaced with extreme ones: 1e308, -1, 0, NaN, inf,
//! 20-digit counts), from a fixed seed so a failure reproduces. A reader may refuse a mutation with
//! an error, never panic. Readers covered here: setfl, funcfl and Finnis-Sinclair potentials,
//! extxyz, the cohesive-law file and STL tool meshes (the scene, checkpoint and material-card
//! readers are run the same way by the unit tests of `splat` itself).

use md::rng::SplitMix64;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

/// Mutations per reader.
const ROUNDS: usize = 300;

const NUMBERS: &[&str] = &[
    "1e308",
    "-1",
    "0",
    "nan",
    "inf",
    "-inf",
    "99999999999999999999",
    "-0",
    "1e-320",
    "4294967297",
];

fn pick(rng: &mut SplitMix64, n: usize) -> usize {
    if n == 0 {
        0
    } else {
        (rng.next_u64() % n as u64) as usize
    }
}

/// One random mutation of `src`.
fn mutate(src: &[u8], rng: &mut SplitMix64) -> Vec<u8> {
    let mut b = src.to_vec();
    match rng.next_u64() % 6 {
        0 => {
            for _ in 0..1 + pick(rng, 8) {
                let i = pick(rng, b.len());
                if i < b.len() {
                    b[i] = (rng.next_u64() & 0xff) as u8;
                }
            }
            b
        }
        1 => {
            b.truncate(pick(rng, b.len()));
            b
        }
        k => {
            let text = String::from_utf8_lossy(&b).to_string();
            let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
            if lines.is_empty() {
                return b;
            }
            let i = pick(rng, lines.len());
            match k {
                2 => {
                    lines.remove(i);
                }
                3 => {
                    let l = lines[i].clone();
                    lines.insert(i, l);
                }
                4 => lines[i] = "garbage ]] = [[ \"unterminated".into(),
                _ => {
                    let toks: Vec<String> =
                        lines[i].split_whitespace().map(str::to_string).collect();
                    if !toks.is_empty() {
                        let t = pick(rng, toks.len());
                        let mut toks = toks;
                        toks[t] = NUMBERS[pick(rng, NUMBERS.len())].into();
                        lines[i] = toks.join(" ");
                    }
                }
            }
            (lines.join("\n") + "\n").into_bytes()
        }
    }
}

/// Feed `ROUNDS` mutations of `src` to `read` (given the mutated file's path); none may panic.
fn fuzz(name: &str, src: &[u8], seed: u64, read: impl Fn(&Path) + std::panic::RefUnwindSafe) {
    let dir = std::env::temp_dir().join(format!("splat-fuzz-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let mut rng = SplitMix64(seed);
    // the panic hook would print every caught panic; the failure message names the round
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let mut failed = None;
    for round in 0..ROUNDS {
        let m = mutate(src, &mut rng);
        std::fs::write(&path, &m).unwrap();
        if std::panic::catch_unwind(|| read(&path)).is_err() {
            let keep = dir.join(format!("{name}.panic-{round}"));
            std::fs::write(&keep, &m).unwrap();
            failed = Some((round, keep));
            break;
        }
    }
    std::panic::set_hook(hook);
    if let Some((round, keep)) = failed {
        panic!(
            "{name}: the reader panicked on mutation {round} (seed {seed}); input kept in {}",
            keep.display()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn potential(name: &str) -> PathBuf {
    Path::new("/usr/share/lammps/potentials").join(name)
}

#[test]
fn potential_readers_never_panic_on_damaged_files() {
    for (file, seed) in [
        ("Cu_u3.eam", 1),
        ("Cu_mishin1.eam.alloy", 2),
        ("Al_mm.eam.fs", 3),
    ] {
        let p = potential(file);
        assert!(
            p.exists(),
            "{} missing: install lammps-data (scripts/setup.sh)",
            p.display()
        );
        let src = std::fs::read(&p).unwrap();
        // the reader knows the format from the extension
        fuzz(file, &src, seed, |path| {
            let _ = md::potential::Eam::read(path);
        });
    }
}

#[test]
fn extxyz_reader_never_panics_on_damaged_files() {
    let src = "3\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=species:S:1:pos:R:3:velo:R:3 pbc=\"T T F\" energy=-3.5\n\
Cu 0 0 0 0.1 0.2 0.3\nCu 1.8 1.8 0 0 0 0\nAl 0 1.8 1.8 -1 2 3\n\
2\nProperties=species:S:1:pos:R:3\nCu 0 0 0\nCu 2 2 2\n";
    fuzz("c.xyz", src.as_bytes(), 4, |path| {
        let _ = md::io::extxyz::read_extxyz_frames(path);
        let _ = md::io::extxyz::read_extxyz(path);
    });
}

#[test]
fn cohesive_file_reader_never_panics_on_damaged_files() {
    let src = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/cohesive/al_al_111_2.5um.toml"),
    )
    .unwrap();
    fuzz("law.toml", &src, 5, |path| {
        if let Ok(cf) = bridge::cohesive_file::CohesiveFile::read(path) {
            for use_ in [None, Some("raw"), Some("scaled")] {
                let _ = cf.law(use_, None);
            }
        }
    });
}

#[test]
fn stl_reader_never_panics_on_damaged_meshes() {
    // a tetrahedron, ASCII STL
    let facet = |n: [f64; 3], a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
        format!(
            "facet normal {} {} {}\nouter loop\nvertex {} {} {}\nvertex {} {} {}\nvertex {} {} {}\nendloop\nendfacet\n",
            n[0], n[1], n[2], a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]
        )
    };
    let (o, x, y, z) = ([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    let src = format!(
        "solid t\n{}{}{}{}endsolid t\n",
        facet([0.0, 0.0, -1.0], o, y, x),
        facet([0.0, -1.0, 0.0], o, x, z),
        facet([-1.0, 0.0, 0.0], o, z, y),
        facet([1.0, 1.0, 1.0], x, y, z)
    );
    fuzz("tool.stl", src.as_bytes(), 6, |path| {
        let bytes = std::fs::read(path).unwrap();
        if let Ok(mut m) = sph::tool_mesh::TriMesh::from_stl(&bytes, 1e-3, Vector3::zeros()) {
            m.rebin(1e-4);
        }
    });
}

/// Run `splat` with `args`; it must end with exit code 0 or 1 and no panic, whatever the input.
fn no_panic(args: &[&str], what: &str, keep: &Path) {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_splat"))
        .args(args)
        .output()
        .expect("running splat");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        matches!(o.status.code(), Some(0 | 1)) && !err.contains("panicked"),
        "{what}: {:?}, input kept in {}:\n{err}",
        o.status,
        keep.display()
    );
}

const SCENE: &str = r#"
name = "fuzz"
[solver]
spacing = "1 um"
end_time = "0.2 ns"
symmetry = ["x", "y"]
[body.particle]
shape = { sphere = { center = ["0 um", "0 um", "4 um"], radius = "4 um" } }
material = "ofhc-cu"
velocity = ["0 m/s", "0 m/s", "-500 m/s"]
[body.substrate]
shape = { box = { min = ["0 um", "0 um", "-6 um"], max = ["8 um", "8 um", "0 um"] } }
material = "ofhc-cu"
fixed_bottom = "3 um"
[output]
interval = "0.1 ns"
checkpoint_interval = "0.1 ns"
figures = false
"#;

/// The scene reader (through `splat run`, the end time kept short) and the checkpoint reader
/// (through `splat run --resume` on a damaged `checkpoint.h5`): every mutation ends in a run or
/// a one-line refusal, never a panic.
#[test]
fn scene_and_checkpoint_readers_never_panic_on_damaged_files() {
    let dir = std::env::temp_dir().join(format!("splat-fuzz-{}-cli", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("s.toml");
    let out = dir.join("run");
    let mut rng = SplitMix64(7);
    for _ in 0..60 {
        std::fs::write(&scene, mutate(SCENE.as_bytes(), &mut rng)).unwrap();
        no_panic(
            &[
                "run",
                scene.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--quiet",
                "--set",
                "solver.end_time=\"0.05 ns\"",
                "--set",
                "output.figures=false",
            ],
            "scene",
            &scene,
        );
    }
    std::fs::write(&scene, SCENE).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    no_panic(
        &[
            "run",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ],
        "the valid scene",
        &scene,
    );
    let ck = out.join("checkpoint.h5");
    let good = std::fs::read(&ck).unwrap();
    for _ in 0..40 {
        let mut b = good.clone();
        // binary damage only: flips and truncation
        match rng.next_u64() % 2 {
            0 => {
                for _ in 0..1 + pick(&mut rng, 32) {
                    let i = pick(&mut rng, b.len());
                    b[i] = (rng.next_u64() & 0xff) as u8;
                }
            }
            _ => b.truncate(pick(&mut rng, b.len())),
        }
        std::fs::write(&ck, &b).unwrap();
        let _ = std::fs::remove_file(out.join("summary.json"));
        no_panic(
            &["run", "--resume", out.to_str().unwrap(), "--quiet"],
            "checkpoint",
            &ck,
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
