//! MD scene checkpoints: a run stopped part-way (as if killed) and continued with
//! `splat run --resume DIR`, on a different thread count, ends with outputs identical byte for byte
//! to those of an uninterrupted run (trajectory, thermo, final frame, impact analysis); a damaged
//! checkpoint is refused with a message naming the file.

use std::path::{Path, PathBuf};
use std::process::Command;

fn splat() -> Command {
    Command::new(env!("CARGO_BIN_EXE_splat"))
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("splat-md-resume-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(c: &mut Command) -> String {
    let o = c.output().expect("running splat");
    let s = String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "splat failed: {s}");
    s
}

/// A small sphere impact with the CNA analysis (the fast impact case, shorter), checkpointing every
/// 100 steps.
const SCENE: &str = r#"
name = "md-resume"
kind = "md"
potential = "Al_mm.eam.fs"
seed = 5

[run]
timestep = "1 fs"
steps = 500
thermo_every = 50
dump_every = 100
checkpoint_every = 100
skin = "1 A"

[box]
min = ["0 A", "0 A", "-5 A"]
max = ["32.36216 A", "32.36216 A", "60 A"]
pbc = [true, true, false]

[body.substrate]
element = "Al"
lattice = "fcc"
a = "4.04527 A"
shape = { block = { min = ["0 A", "0 A", "0 A"], max = ["32.36216 A", "32.36216 A", "24.27 A"] } }
temperature = "300 K"

[body.particle]
element = "Al"
lattice = "fcc"
a = "4.04527 A"
shape = { sphere = { center = ["16.18108 A", "16.18108 A", "34.0 A"], radius = "7 A" } }
temperature = "300 K"
velocity = ["0 m/s", "0 m/s", "-1000 m/s"]

[[fix]]
kind = "freeze"
region = { max = ["1000 A", "1000 A", "7 A"] }

[[fix]]
kind = "langevin"
region = { min = ["-1000 A", "-1000 A", "7 A"], max = ["1000 A", "1000 A", "12 A"] }
temperature = "300 K"
damping = "0.1 ps"

[analysis]
cna = "adaptive"
interface_band = "6 A"
profile_bin = "4 A"
section_width = "8 A"
figures = false
"#;

fn read(d: &Path, f: &str) -> Vec<u8> {
    std::fs::read(d.join(f)).unwrap_or_else(|e| panic!("{}: {e}", d.join(f).display()))
}

#[test]
fn stopped_and_resumed_run_is_identical_to_an_uninterrupted_one() {
    let root = scratch("run");
    let scene = root.join("scene.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let (a, b) = (root.join("a"), root.join("b"));
    ok(splat()
        .args(["run", "--quiet", "--threads", "2", "--out"])
        .arg(&a)
        .arg(&scene));
    // stop at step 250: the last checkpoint is at step 200, so 50 steps are recomputed
    let s = ok(splat()
        .args([
            "run",
            "--threads",
            "2",
            "--stop-after-steps",
            "250",
            "--out",
        ])
        .arg(&b)
        .arg(&scene));
    assert!(s.contains("--resume"), "{s}");
    assert!(b.join("checkpoint.md").exists());
    assert!(
        !b.join("traj.extxyz").exists(),
        "no final trajectory before the end"
    );
    assert!(
        !b.join("summary.json").exists(),
        "no summary before the end"
    );
    // continue once more with a stop, then to the end, on one thread
    ok(splat()
        .args([
            "run",
            "--quiet",
            "--threads",
            "1",
            "--stop-after-steps",
            "150",
            "--resume",
        ])
        .arg(&b));
    ok(splat()
        .args(["run", "--quiet", "--threads", "1", "--resume"])
        .arg(&b));
    for f in [
        "thermo.csv",
        "traj.extxyz",
        "final.extxyz",
        "cna_fractions.csv",
        "flattening.csv",
        "temperature_profile.csv",
    ] {
        assert!(read(&a, f) == read(&b, f), "{f} differs after resume");
    }
    let sum = |d: &Path| -> serde_json::Value {
        serde_json::from_slice(&read(d, "summary.json")).unwrap()
    };
    let (sa, sb) = (sum(&a), sum(&b));
    for k in [
        "initial",
        "final",
        "neighbor_builds",
        "etotal_change_eV_per_atom",
    ] {
        assert_eq!(sa[k], sb[k], "summary.{k}");
    }
    assert_eq!(sb["resumed_at_step"], 300);
    assert!(sa["resumed_at_step"].is_null());

    // a damaged checkpoint is refused, naming the file
    let c = root.join("c");
    ok(splat()
        .args(["run", "--quiet", "--stop-after-steps", "120", "--out"])
        .arg(&c)
        .arg(&scene));
    let p = c.join("checkpoint.md");
    let bytes = std::fs::read(&p).unwrap();
    std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
    let o = splat().args(["run", "--resume"]).arg(&c).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("checkpoint.md") && err.contains("not a valid MD checkpoint"),
        "{err}"
    );
    // so is one with 20 bytes overwritten in its arrays: the checksum no longer matches
    let mut damaged = bytes.clone();
    let at = damaged.len() - 200;
    damaged[at..at + 20].copy_from_slice(&[0x11; 20]);
    std::fs::write(&p, &damaged).unwrap();
    let o = splat().args(["run", "--resume"]).arg(&c).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("checkpoint.md") && err.contains("checksum does not match"),
        "{err}"
    );
    std::fs::remove_dir_all(&root).ok();
}

/// SIGINT stops the run between two steps with a checkpoint of that step and a `summary.json` of
/// status `interrupted` (exit code 1); `--resume` continues it to outputs identical byte for byte
/// to an uninterrupted run's.
#[test]
fn an_interrupted_run_says_so_and_resumes_identically() {
    let root = scratch("sigint");
    let scene = root.join("scene.toml");
    std::fs::write(
        &scene,
        SCENE
            .replace("steps = 500", "steps = 1500")
            .replace("checkpoint_every = 100", "checkpoint_every = 1000"),
    )
    .unwrap();
    let (a, b) = (root.join("a"), root.join("b"));
    ok(splat()
        .args(["run", "--quiet", "--threads", "2", "--out"])
        .arg(&a)
        .arg(&scene));
    let child = splat()
        .args(["run", "--quiet", "--threads", "2", "--out"])
        .arg(&b)
        .arg(&scene)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // under way once the trajectory has its first frames
    let traj = b.join("traj.extxyz.partial");
    let t0 = std::time::Instant::now();
    while std::fs::metadata(&traj).map_or(0, |m| m.len()) == 0 {
        assert!(t0.elapsed().as_secs() < 120, "the run did not start");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    std::thread::sleep(std::time::Duration::from_millis(200));
    let k = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(k.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    let s: serde_json::Value =
        serde_json::from_slice(&read(&b, "summary.json")).expect("summary.json");
    assert_ne!(s["status"], "completed", "the run ended before the signal");
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("interrupted by SIGINT") && err.contains("--resume"),
        "{err}"
    );
    assert_eq!(s["status"], "interrupted");
    assert!(!b.join("traj.extxyz").exists());
    ok(splat()
        .args(["run", "--quiet", "--threads", "1", "--resume"])
        .arg(&b));
    for f in [
        "thermo.csv",
        "traj.extxyz",
        "final.extxyz",
        "cna_fractions.csv",
    ] {
        assert!(
            read(&a, f) == read(&b, f),
            "{f} differs after the interrupt and resume"
        );
    }
    let _ = std::fs::remove_dir_all(&root);
}
