//! Hostile and careless input against the command line: each case asserts the exit code, one
//! clear line naming the file and key (or the option), no backtrace, and no output folder left
//! behind. One case per mechanism fixed so far: output schedules that cannot end or would write
//! without bound, thread and job counts that would start unbounded OS threads, a study search that
//! cannot end, and scene text that would reach a LAMMPS command.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("splat-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn splat(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_splat"))
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("running splat")
}

/// The command failed with exit code 1 and one line on stderr that contains every one of
/// `needles`, with no panic or backtrace, and `out` was not created.
fn refused(args: &[&str], needles: &[&str], out: &Path) -> String {
    let o = splat(args);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{args:?}: exit code; stderr:\n{err}"
    );
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: expected one line, got:\n{err}");
    for n in needles {
        assert!(
            lines[0].contains(n),
            "{args:?}: {n:?} not in {:?}",
            lines[0]
        );
    }
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{args:?}: {err}"
    );
    assert!(!out.exists(), "{args:?} left {}", out.display());
    lines[0].to_string()
}

#[test]
fn output_intervals_that_would_write_without_bound_are_refused_with_the_key() {
    let d = scratch("intervals");
    let out = d.join("run");
    let scene = root().join("cases/default.toml");
    let scene = scene.to_str().unwrap();
    for (key, needle) in [
        ("output.interval", "output.interval"),
        ("output.timeseries_interval", "output.timeseries_interval"),
        ("output.checkpoint_interval", "output.checkpoint_interval"),
    ] {
        let set = format!("{key}=\"1e-30 s\"");
        let o = out.to_str().unwrap();
        refused(
            &["run", scene, "--set", &set, "--out", o, "--quiet"],
            &["cases/default.toml", needle, "expected at most"],
            &out,
        );
    }
}

#[test]
fn thread_and_job_counts_beyond_the_machine_are_refused() {
    let d = scratch("threads");
    let out = d.join("run");
    let o = out.to_str().unwrap();
    let scene = root().join("cases/coldspray_cu_fast.toml");
    let scene = scene.to_str().unwrap();
    for n in ["0", "100000"] {
        refused(
            &["run", scene, "--threads", n, "--out", o, "--quiet"],
            &["--threads", "expected 1 to"],
            &out,
        );
    }
    refused(
        &[
            "sweep",
            scene,
            "--set",
            "solver.cfl=0.2,0.3",
            "--jobs",
            "100000",
            "--out",
            o,
        ],
        &["--jobs", "expected 1 to"],
        &out,
    );
}

#[test]
fn a_critical_velocity_search_that_cannot_end_is_refused_before_it_runs() {
    let d = scratch("cv");
    let out = d.join("cv");
    let o = out.to_str().unwrap();
    let scene = root().join("cases/coldspray_cu_fast.toml");
    let scene = scene.to_str().unwrap();
    refused(
        &[
            "critical-velocity",
            scene,
            "--tolerance",
            "0 m/s",
            "--out",
            o,
        ],
        &["--tolerance", "positive"],
        &out,
    );
    refused(
        &[
            "critical-velocity",
            scene,
            "--tolerance=-20 m/s",
            "--out",
            o,
        ],
        &["--tolerance", "positive"],
        &out,
    );
    refused(
        &[
            "critical-velocity",
            scene,
            "--tolerance",
            "1e-9 m/s",
            "--out",
            o,
        ],
        &["tolerance", "expected at least"],
        &out,
    );
}

/// A scene name and description are free text: a newline in them must not start a LAMMPS
/// command (`shell ...`) in the exported deck.
#[test]
fn scene_text_with_a_newline_stays_inside_the_deck_comment() {
    let d = scratch("deck");
    let text = std::fs::read_to_string(root().join("cases/md_al_sphere_impact_fast.toml")).unwrap();
    let text = text.replace(
        "description = \"",
        "description = \"x\\nshell touch pwned\\nrun 0\\n",
    );
    // the potential is named relative to the scene's folder or the LAMMPS potentials folder
    let scene = d.join("evil.toml");
    std::fs::write(&scene, text).unwrap();
    let out = d.join("deck");
    let o = splat(&[
        "lammps",
        "export",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let deck = std::fs::read_to_string(out.join("in.lmp")).unwrap();
    for l in deck.lines() {
        let w = l.split_whitespace().next().unwrap_or("");
        assert!(w != "shell", "deck line runs a shell command: {l}");
    }
    assert_eq!(deck.lines().filter(|l| l.starts_with("run ")).count(), 1);
    assert!(deck.contains("x shell touch pwned run 0"), "{deck}");
}

/// A closed stdout (`splat ... | head`) ends the process quietly, as SIGPIPE ends any Unix tool,
/// and never with a panic and backtrace.
#[test]
fn a_closed_stdout_ends_the_command_without_a_panic() {
    use std::os::unix::process::ExitStatusExt;
    let d = scratch("pipe");
    let out = d.join("c.xyz");
    let mut child = Command::new(env!("CARGO_BIN_EXE_splat"))
        .args([
            "md",
            "build",
            "--a",
            "3.615",
            "--species",
            "Cu:63.55:1",
            "--output",
        ])
        .arg(&out)
        .env("RUST_BACKTRACE", "1")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        o.status.success() || o.status.signal() == Some(13),
        "{:?}: {err}",
        o.status
    );
}

/// Names of bodies, tools, materials and probes become CSV columns, JSON keys and figure titles:
/// one with a comma, a newline, a quote, a slash or `..` is refused before anything is written.
#[test]
fn names_that_would_break_the_outputs_are_refused() {
    let d = scratch("names");
    let out = d.join("run");
    let base = r#"
name = "tiny"
[solver]
spacing = "1 um"
end_time = "1 ns"
symmetry = ["x", "y"]
[body.particle]
shape = { sphere = { center = ["0 um", "0 um", "4 um"], radius = "4 um" } }
material = "ofhc-cu"
velocity = ["0 m/s", "0 m/s", "-500 m/s"]
[body.substrate]
shape = { box = { min = ["0 um", "0 um", "-6 um"], max = ["8 um", "8 um", "0 um"] } }
material = "ofhc-cu"
"#;
    for bad in ["../../evil", "a,b", "new\\nline", "quo\\\"te", ""] {
        let text = base.replace("[body.particle]", &format!("[body.\"{bad}\"]"));
        let scene = d.join("s.toml");
        std::fs::write(&scene, text).unwrap();
        let line = refused(
            &[
                "run",
                scene.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--quiet",
            ],
            &["s.toml", "body name must be"],
            &out,
        );
        assert!(line.starts_with("error: "), "{line}");
    }
}

/// Negative MD times, skins, radii, lattice constants and absolute temperatures are refused with
/// the key, not run.
#[test]
fn md_values_of_the_wrong_sign_are_refused_with_the_key() {
    let d = scratch("md-sign");
    let out = d.join("run");
    let base = r#"
name = "m"
kind = "md"
potential = "Al_mm.eam.fs"
seed = 5
[run]
timestep = "1 fs"
duration = "0.1 ps"
skin = "1 A"
[box]
min = ["0 A", "0 A", "-5 A"]
max = ["16.18108 A", "16.18108 A", "30 A"]
pbc = [true, true, false]
[body.substrate]
element = "Al"
lattice = "fcc"
a = "4.04527 A"
shape = { block = { min = ["0 A", "0 A", "0 A"], max = ["16.18108 A", "16.18108 A", "12.1 A"] } }
temperature = "300 K"
"#;
    for (from, to, key) in [
        (
            "duration = \"0.1 ps\"",
            "duration = \"-0.1 ps\"",
            "run.duration",
        ),
        ("timestep = \"1 fs\"", "timestep = \"0 fs\"", "run.timestep"),
        ("skin = \"1 A\"", "skin = \"-1 A\"", "run.skin"),
        (
            "a = \"4.04527 A\"",
            "a = \"-4.04527 A\"",
            "body.substrate.a",
        ),
        (
            "temperature = \"300 K\"",
            "temperature = \"-300 K\"",
            "body.substrate.temperature",
        ),
    ] {
        let scene = d.join("m.toml");
        std::fs::write(&scene, base.replace(from, to)).unwrap();
        refused(
            &[
                "run",
                scene.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--quiet",
            ],
            &["m.toml", key, "expected"],
            &out,
        );
    }
}

/// A convergence study of a quantity no summary has is refused with the nearest known key, before
/// any run (it would otherwise recommend a setting judged on nothing).
#[test]
fn a_convergence_study_of_an_unknown_quantity_is_refused() {
    let d = scratch("conv");
    let out = d.join("cv");
    let scene = root().join("cases/default.toml");
    refused(
        &[
            "convergence",
            scene.to_str().unwrap(),
            "--spacing",
            "2 um,1.5 um",
            "--quantity",
            "particle.max_plastic_strian",
            "--out",
            out.to_str().unwrap(),
        ],
        &["--quantity", "did you mean `particle.max_plastic_strain`"],
        &out,
    );
    let o = splat(&[
        "convergence",
        scene.to_str().unwrap(),
        "--spacing",
        "2 um,1.5 um",
        "--tolerance=-0.05",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("between 0 and 1"));
    assert!(!out.exists());
}

/// Sizes taken from the input are estimated before anything is allocated: an SPH spacing of
/// 20 nm on the default impact (billions of particles) and an MD lattice constant of 0.01 Å are
/// refused with the estimate and the key; a file header asking for 1e14 atoms or 1e15 potential
/// values fails at the end of the file, not in the allocator.
#[test]
fn sizes_from_the_input_are_refused_or_bounded_before_they_are_allocated() {
    let d = scratch("sizes");
    let out = d.join("run");
    let o = out.to_str().unwrap();
    let scene = root().join("cases/default.toml");
    refused(
        &[
            "run",
            scene.to_str().unwrap(),
            "--set",
            "solver.spacing=\"20 nm\"",
            "--out",
            o,
            "--quiet",
        ],
        &[
            "solver.spacing",
            "particles",
            "expected a spacing of at least",
        ],
        &out,
    );
    let md = std::fs::read_to_string(root().join("cases/md_al_sphere_impact_fast.toml"))
        .unwrap()
        .replace("a = \"4.04527 A\"", "a = \"0.01 A\"");
    let md_scene = d.join("md.toml");
    std::fs::write(&md_scene, md).unwrap();
    refused(
        &["run", md_scene.to_str().unwrap(), "--out", o, "--quiet"],
        &["md.toml", "atoms", "expected at most"],
        &out,
    );
    let xyz = d.join("big.xyz");
    std::fs::write(
        &xyz,
        "100000000000000\nProperties=species:S:1:pos:R:3\nCu 0 0 0\n",
    )
    .unwrap();
    let pot = "/usr/share/lammps/potentials/Cu_u3.eam";
    let e = refused(
        &[
            "md",
            "eval",
            "--potential",
            pot,
            "--output",
            o,
            xyz.to_str().unwrap(),
        ],
        &["big.xyz", "file ends"],
        &out,
    );
    assert!(e.contains("100000000000000"), "{e}");
    let setfl = d.join("huge.eam.alloy");
    std::fs::write(
        &setfl,
        "c1\nc2\nc3\n1 Cu\n1000000000000000 0.01 10 0.1 5.0\n29 63.55 3.615 fcc\n1 2 3\n",
    )
    .unwrap();
    let cfg = d.join("c.xyz");
    std::fs::write(
        &cfg,
        "1\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=species:S:1:pos:R:3 pbc=\"T T T\"\nCu 0 0 0\n",
    )
    .unwrap();
    refused(
        &[
            "md",
            "eval",
            "--potential",
            setfl.to_str().unwrap(),
            "--output",
            o,
            cfg.to_str().unwrap(),
        ],
        &["huge.eam.alloy", "file ends"],
        &out,
    );
}

/// SPH bodies that overlap are refused with both names, before anything runs.
#[test]
fn overlapping_bodies_are_refused() {
    let d = scratch("overlap");
    let out = d.join("run");
    let text = r#"
name = "tiny"
[solver]
spacing = "1 um"
end_time = "1 ns"
symmetry = ["x", "y"]
[body.particle]
shape = { sphere = { center = ["0 um", "0 um", "2 um"], radius = "4 um" } }
material = "ofhc-cu"
velocity = ["0 m/s", "0 m/s", "-500 m/s"]
[body.substrate]
shape = { box = { min = ["0 um", "0 um", "-6 um"], max = ["8 um", "8 um", "0 um"] } }
material = "ofhc-cu"
"#;
    let scene = d.join("s.toml");
    std::fs::write(&scene, text).unwrap();
    refused(
        &[
            "run",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ],
        &[
            "s.toml",
            "overlaps body",
            "expected bodies that at most touch",
        ],
        &out,
    );
}

/// extxyz frames that say one thing and hold another are refused at the line: more atom lines
/// than the count, a non-finite coordinate, no atom; two atoms at one point are refused by name
/// before an energy is computed (it would be infinite), in `md eval` and in an MD scene whose
/// bodies overlap.
#[test]
fn inconsistent_configurations_are_refused_at_the_line_or_by_atom() {
    let d = scratch("xyz");
    let out = d.join("o.xyz");
    let o = out.to_str().unwrap();
    let pot = "/usr/share/lammps/potentials/Cu_u3.eam";
    let l = "Lattice=\"10 0 0 0 10 0 0 0 10\" Properties=species:S:1:pos:R:3 pbc=\"T T T\"";
    for (name, text, needles) in [
        (
            "fewer",
            format!("1\n{l}\nCu 0 0 0\nCu 1 1 1\n"),
            vec!["fewer.xyz:4", "declares 1 atoms"],
        ),
        (
            "nan",
            format!("2\n{l}\nCu nan 0 0\nCu 1 1 1\n"),
            vec!["nan.xyz:3", "finite"],
        ),
        (
            "inf",
            format!("2\n{l}\nCu 0 inf 0\nCu 1 1 1\n"),
            vec!["inf.xyz:3", "finite"],
        ),
        (
            "zero",
            format!("0\n{l}\n"),
            vec!["zero.xyz:1", "at least one atom"],
        ),
        (
            "dup",
            format!("2\n{l}\nCu 1 1 1\nCu 1 1 1\n"),
            vec!["dup.xyz", "atoms 1 and 2"],
        ),
    ] {
        let f = d.join(format!("{name}.xyz"));
        std::fs::write(&f, text).unwrap();
        refused(
            &[
                "md",
                "eval",
                "--potential",
                pot,
                "--output",
                o,
                f.to_str().unwrap(),
            ],
            &needles,
            &out,
        );
    }
    let md = std::fs::read_to_string(root().join("cases/md_al_sphere_impact_fast.toml")).unwrap();
    // the sphere's centre moved into the substrate: its lattice sites coincide with the block's
    let moved = md.replace(
        "center = [\"24.27162 A\", \"24.27162 A\", \"52.0 A\"]",
        "center = [\"24.27162 A\", \"24.27162 A\", \"20.0 A\"]",
    );
    assert_ne!(
        moved, md,
        "the case's sphere centre moved: update this test"
    );
    let md = moved;
    let scene = d.join("overlap.toml");
    std::fs::write(&scene, md).unwrap();
    let run = d.join("run");
    refused(
        &[
            "run",
            scene.to_str().unwrap(),
            "--out",
            run.to_str().unwrap(),
            "--quiet",
        ],
        &["apart", "overlapping bodies"],
        &run,
    );
}

/// A fixed CNA cutoff that would take millions of neighbours per atom (and ghosts without bound)
/// is refused with the largest sensible cutoff for the configuration.
#[test]
fn a_cna_cutoff_without_bound_is_refused() {
    let d = scratch("cna");
    let cfg = d.join("cu.xyz");
    let o = splat(&[
        "md",
        "build",
        "--a",
        "3.615",
        "--species",
        "Cu:63.55:1",
        "--reps",
        "3",
        "3",
        "3",
        "--output",
        cfg.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let out = d.join("cna.xyz");
    refused(
        &[
            "md",
            "cna",
            "--mode",
            "fixed",
            "--cutoff",
            "1e6",
            "--output",
            out.to_str().unwrap(),
            cfg.to_str().unwrap(),
        ],
        &["--cutoff", "neighbours per atom", "expected at most"],
        &out,
    );
}
