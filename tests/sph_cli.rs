//! The `splat run` command on SPH scenes, driven as a user would: bad scenes give one-line errors
//! naming the key; runs write their outputs; a run killed mid-way resumes to the same numbers;
//! thread count does not change results; a run that blows up says when, where and which particle
//! and keeps what it wrote; and the default cold-spray scene conserves energy and stays under the
//! adiabatic temperature bound β v²/(2 c_p).

use hdf5_metno as hdf5;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn splat() -> Command {
    Command::new(env!("CARGO_BIN_EXE_splat"))
}

/// A fresh, empty scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("splat-sph-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    let out = splat().args(args).output().expect("running splat");
    out
}

fn ok(args: &[&str]) -> Output {
    let o = run(args);
    assert!(
        o.status.success(),
        "splat {args:?} failed:\nstdout: {}\nstderr: {}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// A quarter-model impact with a few hundred particles: a 4 µm-radius Cu sphere at 500 m/s on a
/// Cu block, checkpoints every ns.
const TINY: &str = r#"
name = "tiny"
[solver]
spacing = "1 um"
end_time = "4 ns"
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
interval = "1 ns"
checkpoint_interval = "1 ns"
figures = false
"#;

fn write_scene(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Run a scene expected to be rejected; return its one-line error and check nothing ran.
fn rejected(dir: &Path, text: &str) -> String {
    let scene = write_scene(dir, "bad.toml", text);
    let out = dir.join("out-bad");
    let o = run(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(!o.status.success(), "a bad scene was accepted");
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(err.trim_end().lines().count(), 1, "not one line: {err}");
    assert!(
        err.starts_with(&format!("error: {}: ", scene.display())),
        "error does not name the file: {err}"
    );
    assert!(!out.exists(), "something ran before the error: {err}");
    err
}

#[test]
fn bad_scenes_get_one_line_errors_naming_the_key() {
    let d = scratch("errors");
    // A typo in a key.
    let e = rejected(&d, &TINY.replace("velocity =", "velocty ="));
    assert!(
        e.contains(": body.particle.velocty: unknown key (did you mean `velocity`?)"),
        "{e}"
    );
    // A negative spacing.
    let e = rejected(
        &d,
        &TINY.replace("spacing = \"1 um\"", "spacing = \"-1 um\""),
    );
    assert!(e.contains(": solver.spacing: must be positive"), "{e}");
    assert!(e.contains("a length like \"20 um\""), "{e}");
    // An unknown material.
    let e = rejected(&d, &TINY.replacen("\"ofhc-cu\"", "\"unobtainium\"", 1));
    assert!(
        e.contains(": body.particle.material: unknown material \"unobtainium\""),
        "{e}"
    );
    assert!(
        e.contains("ofhc-cu"),
        "the known materials are not listed: {e}"
    );
    // A missing unit, in a vector and in a scalar.
    let e = rejected(&d, &TINY.replace("\"-500 m/s\"", "\"-500\""));
    assert!(
        e.contains(": body.particle.velocity[2]: expected a velocity like \"500 m/s\", got \"-500\" (the unit is missing)"),
        "{e}"
    );
    let e = rejected(&d, &TINY.replace("radius = \"4 um\"", "radius = 4"));
    assert!(
        e.contains(": body.particle.shape.sphere.radius: expected a length"),
        "{e}"
    );
    assert!(e.contains("the unit is missing"), "{e}");
    // A wrong dimension and a wrong type.
    let e = rejected(
        &d,
        &TINY.replace("end_time = \"4 ns\"", "end_time = \"4 um\""),
    );
    assert!(e.contains(": solver.end_time: expected a time"), "{e}");
    let e = rejected(&d, &TINY.replace("figures = false", "figures = \"no\""));
    assert!(
        e.contains(": output.figures: expected true or false"),
        "{e}"
    );
    // An unknown section.
    let e = rejected(&d, &format!("{TINY}\n[outputs]\ninterval = \"1 ns\"\n"));
    assert!(
        e.contains(": outputs: unknown key (did you mean `output`?)"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

fn summary(dir: &Path) -> Value {
    let s = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&s).unwrap()
}

/// The summary without what may differ between equal runs (wall time, thread count, resumed flag).
fn numbers(dir: &Path) -> Value {
    let mut s = summary(dir);
    let o = s.as_object_mut().unwrap();
    o.remove("wall_seconds");
    o.remove("threads");
    o.remove("resumed");
    s
}

/// Assert two texts are equal without printing them whole.
fn same_text(a: &str, b: &str, what: &str) {
    if a != b {
        let line = a.lines().zip(b.lines()).position(|(x, y)| x != y);
        panic!(
            "{what} differ (lengths {} and {}), first differing line {line:?}",
            a.len(),
            b.len()
        );
    }
}

fn read(dir: &Path, f: &str) -> String {
    std::fs::read_to_string(dir.join(f))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.join(f).display()))
}

#[test]
fn a_run_writes_its_outputs_and_paraview_can_follow_the_xdmf() {
    let d = scratch("outputs");
    let scene = write_scene(
        &d,
        "tiny.toml",
        &TINY.replace("figures = false", "figures = true"),
    );
    let out = d.join("out");
    let o = ok(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.stdout.is_empty(), "--quiet printed something");
    let s = summary(&out);
    assert_eq!(s["status"], "completed");
    assert_eq!(s["scene"], "tiny");
    let n = s["particles"].as_u64().unwrap();
    let per_body: u64 = s["bodies"]
        .as_object()
        .unwrap()
        .values()
        .map(|b| b["particles"].as_u64().unwrap())
        .sum();
    assert_eq!(n, per_body);
    assert!(s["time_s"].as_f64().unwrap() >= 4e-9);
    // Time series: header, one row per sample, final row at the summary's step and time.
    let ts = read(&out, "timeseries.csv");
    let header: Vec<&str> = ts.lines().next().unwrap().split(',').collect();
    for c in [
        "step",
        "time_s",
        "kinetic_J",
        "internal_J",
        "plastic_work_J",
        "total_J",
        "max_plastic_strain",
        "max_temperature_K",
        "particle_centre_height_m",
        "particle_velocity_m_s",
        "substrate_centre_height_m",
    ] {
        assert!(header.contains(&c), "timeseries.csv lacks {c}");
    }
    let last: Vec<f64> = ts
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(last[0] as u64, s["steps"].as_u64().unwrap());
    assert_eq!(last[1], s["time_s"].as_f64().unwrap());
    // The XDMF names only datasets that exist in fields.h5 with the sizes it states.
    let x = read(&out, "fields.xdmf");
    let f = hdf5::File::open(out.join("fields.h5")).unwrap();
    let mut refs = 0;
    for item in x.split("<DataItem ").skip(1) {
        let dims: Vec<usize> = item
            .split("Dimensions=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .split(' ')
            .map(|v| v.parse().unwrap())
            .collect();
        let path = item.split('>').nth(1).unwrap().split('<').next().unwrap();
        let ds_path = path.strip_prefix("fields.h5:").expect("HDF reference");
        let ds = f.dataset(ds_path).unwrap();
        assert_eq!(ds.shape(), dims, "{ds_path}");
        assert_eq!(dims[0] as u64, n);
        refs += 1;
    }
    let frames = x.matches("<Time Value=").count();
    assert!(
        frames >= 5,
        "expected frames at 0, 1, 2, 3, 4 ns, got {frames}"
    );
    assert_eq!(
        refs,
        frames * 9,
        "connectivity + position + 7 default fields per frame"
    );
    // Figures exist and are PNGs.
    for fig in [
        "section_plastic_strain.png",
        "section_temperature.png",
        "energy.png",
        "max_plastic_strain.png",
    ] {
        let b = std::fs::read(out.join("figures").join(fig)).unwrap();
        assert_eq!(&b[1..4], b"PNG", "{fig}");
    }
    // No temporary files left behind.
    for e in std::fs::read_dir(&out).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(
            !name.ends_with(".tmp") && !name.ends_with(".part"),
            "{name} left behind"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn one_and_two_threads_give_bit_identical_results() {
    let d = scratch("threads");
    let scene = write_scene(&d, "tiny.toml", TINY);
    let (a, b) = (d.join("t1"), d.join("t2"));
    ok(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        a.to_str().unwrap(),
        "--threads",
        "1",
        "--quiet",
    ]);
    ok(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
        "--threads",
        "2",
        "--quiet",
    ]);
    assert_eq!(summary(&a)["threads"], 1);
    assert_eq!(summary(&b)["threads"], 2);
    assert_eq!(numbers(&a), numbers(&b));
    same_text(
        &read(&a, "timeseries.csv"),
        &read(&b, "timeseries.csv"),
        "timeseries.csv",
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_stopped_run_resumes_to_the_same_numbers() {
    let d = scratch("resume");
    let scene = write_scene(&d, "tiny.toml", TINY);
    let (full, part) = (d.join("full"), d.join("part"));
    ok(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        full.to_str().unwrap(),
        "--quiet",
    ]);
    // Stop after 30 steps (past the 1 ns checkpoint, before the end), then resume.
    ok(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        part.to_str().unwrap(),
        "--quiet",
        "--stop-after-steps",
        "30",
    ]);
    assert!(
        !part.join("summary.json").exists(),
        "the stopped run finished"
    );
    assert!(part.join("checkpoint.h5").exists());
    ok(&["run", "--resume", part.to_str().unwrap(), "--quiet"]);
    assert_eq!(summary(&part)["resumed"], true);
    assert_eq!(numbers(&full), numbers(&part));
    same_text(
        &read(&full, "timeseries.csv"),
        &read(&part, "timeseries.csv"),
        "timeseries.csv",
    );
    same_text(
        &read(&full, "fields.xdmf"),
        &read(&part, "fields.xdmf"),
        "fields.xdmf",
    );
    // The last frame's fields agree bit for bit.
    let last = |dir: &Path| -> Vec<f64> {
        let f = hdf5::File::open(dir.join("fields.h5")).unwrap();
        let mut g = f.member_names().unwrap();
        g.retain(|n| n.starts_with("frame_"));
        g.sort();
        let grp = f.group(g.last().unwrap()).unwrap();
        let mut v = grp.dataset("position").unwrap().read_raw::<f64>().unwrap();
        v.extend(
            grp.dataset("temperature")
                .unwrap()
                .read_raw::<f64>()
                .unwrap(),
        );
        v
    };
    let (a, b) = (last(&full), last(&part));
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_killed_run_resumes_to_the_same_numbers() {
    let d = scratch("sigkill");
    // Longer than TINY so that the kill lands mid-run.
    let text = TINY
        .replace("end_time = \"4 ns\"", "end_time = \"30 ns\"")
        .replace(
            "checkpoint_interval = \"1 ns\"",
            "checkpoint_interval = \"2 ns\"",
        )
        .replace("interval = \"1 ns\"", "interval = \"5 ns\"");
    let scene = write_scene(&d, "tiny.toml", &text);
    let (full, killed) = (d.join("full"), d.join("killed"));
    ok(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        full.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
    ]);
    let mut child = splat()
        .args([
            "run",
            scene.to_str().unwrap(),
            "--out",
            killed.to_str().unwrap(),
            "--quiet",
            "--threads",
            "1",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Kill (SIGKILL) as soon as the second checkpoint has been written.
    let ck = killed.join("checkpoint.h5");
    let t0 = std::time::Instant::now();
    let mut seen = None;
    loop {
        if let Ok(m) = std::fs::metadata(&ck) {
            let t = m.modified().unwrap();
            match seen {
                None => seen = Some(t),
                Some(s) if t != s => break,
                _ => {}
            }
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        assert!(t0.elapsed().as_secs() < 120, "no checkpoint appeared");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let finished_by_itself = child.try_wait().unwrap().is_some();
    assert!(
        !finished_by_itself,
        "the run ended before it could be killed: lengthen the scene"
    );
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    assert!(
        !killed.join("summary.json").exists(),
        "the run ended before it was killed"
    );
    ok(&[
        "run",
        "--resume",
        killed.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
    ]);
    assert_eq!(numbers(&full), numbers(&killed));
    same_text(
        &read(&full, "timeseries.csv"),
        &read(&killed, "timeseries.csv"),
        "timeseries.csv",
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_blow_up_says_when_where_and_which_particle_and_keeps_the_outputs() {
    let d = scratch("blowup");
    // The particle flies upwards out of a domain box that ends 2 µm above it.
    let text = TINY
        .replace("\"-500 m/s\"", "\"500 m/s\"")
        .replace("end_time = \"4 ns\"", "end_time = \"20 ns\"")
        .replace(
            "symmetry = [\"x\", \"y\"]",
            "symmetry = [\"x\", \"y\"]\ndomain = { min = [\"-1 um\", \"-1 um\", \"-7 um\"], max = [\"9 um\", \"9 um\", \"10 um\"] }",
        );
    let scene = write_scene(&d, "up.toml", &text);
    let out = d.join("out");
    let o = run(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("blow-up at t = "), "{err}");
    assert!(err.contains("particle id "), "{err}");
    assert!(err.contains("left the domain box"), "{err}");
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    assert!(s["error"].as_str().unwrap().contains("left the domain box"));
    // Its top layer sits at 7.5 µm: 2.5 µm at 500 m/s is 5 ns; everything up to then is kept.
    let t = s["time_s"].as_f64().unwrap();
    assert!(t > 4e-9 && t < 6e-9, "failed at {t} s");
    let rows = read(&out, "timeseries.csv").lines().count() - 1;
    assert!(
        rows as u64 >= s["steps"].as_u64().unwrap() / 2,
        "time series lost"
    );
    assert!(out.join("fields.h5").exists() && out.join("fields.xdmf").exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// SIGINT and SIGTERM stop a run between two steps with a checkpoint of the state it reached and
/// status `interrupted` (exit code 1, one line saying how to resume); `--resume` then gives the
/// numbers and the time series of the run that was never stopped.
#[test]
fn an_interrupted_run_says_so_and_resumes_to_the_same_numbers() {
    let d = scratch("sigint");
    let text = TINY
        .replace("end_time = \"4 ns\"", "end_time = \"30 ns\"")
        .replace(
            "checkpoint_interval = \"1 ns\"",
            "checkpoint_interval = \"20 ns\"",
        )
        .replace("interval = \"1 ns\"", "interval = \"5 ns\"");
    let scene = write_scene(&d, "tiny.toml", &text);
    let full = d.join("full");
    ok(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        full.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
    ]);
    for sig in ["INT", "TERM"] {
        let stopped = d.join(format!("stopped-{sig}"));
        let child = splat()
            .args([
                "run",
                scene.to_str().unwrap(),
                "--out",
                stopped.to_str().unwrap(),
                "--quiet",
                "--threads",
                "1",
            ])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // signal once the run is under way: its first time-series row is written with the
        // first field frame
        let ts = stopped.join("timeseries.csv");
        let t0 = std::time::Instant::now();
        while !ts.exists() {
            assert!(t0.elapsed().as_secs() < 120, "the run did not start");
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
        let k = std::process::Command::new("kill")
            .args([&format!("-{sig}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(k.success());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        let s = summary(&stopped);
        assert_ne!(
            s["status"], "completed",
            "the run ended before the signal: lengthen the scene"
        );
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains(&format!("interrupted by SIG{sig}")) && err.contains("--resume"),
            "{err}"
        );
        assert_eq!(s["status"], "interrupted");
        assert!(s["time_s"].as_f64().unwrap() < 30e-9);
        ok(&[
            "run",
            "--resume",
            stopped.to_str().unwrap(),
            "--quiet",
            "--threads",
            "1",
        ]);
        assert_eq!(numbers(&full), numbers(&stopped), "SIG{sig}");
        same_text(
            &read(&full, "timeseries.csv"),
            &read(&stopped, "timeseries.csv"),
            "timeseries.csv",
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A study stopped by SIGINT forwards one SIGTERM to its running children (each in its own
/// process group), which stop with a checkpoint; the study exits 1 saying so, and the same
/// command then resumes the interrupted runs and reuses the finished ones, ending with the
/// numbers of a study that was never stopped.
#[test]
fn an_interrupted_study_stops_its_runs_and_the_same_command_finishes_it() {
    let d = scratch("sweep-sigint");
    let text = TINY
        .replace("end_time = \"4 ns\"", "end_time = \"30 ns\"")
        .replace(
            "checkpoint_interval = \"1 ns\"",
            "checkpoint_interval = \"20 ns\"",
        )
        .replace("interval = \"1 ns\"", "interval = \"5 ns\"");
    let scene = write_scene(&d, "tiny.toml", &text);
    let sweep = |out: &Path| {
        let mut c = splat();
        c.args([
            "sweep",
            scene.to_str().unwrap(),
            "--set",
            "solver.cfl=0.2,0.3",
            "--jobs",
            "2",
            "--threads",
            "1",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]);
        c
    };
    let (clean, stopped) = (d.join("clean"), d.join("stopped"));
    let o = sweep(&clean).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let child = sweep(&stopped)
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // once both runs are under way
    let t0 = std::time::Instant::now();
    loop {
        let started = std::fs::read_dir(stopped.join("runs"))
            .map(|r| {
                r.flatten()
                    .filter(|e| e.path().join("timeseries.csv").exists())
                    .count()
            })
            .unwrap_or(0);
        if started == 2 {
            break;
        }
        assert!(t0.elapsed().as_secs() < 120, "the runs did not start");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    std::thread::sleep(std::time::Duration::from_millis(50));
    let k = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(k.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("interrupted by SIGINT"), "{err}");
    let statuses: Vec<Value> = std::fs::read_dir(stopped.join("runs"))
        .unwrap()
        .flatten()
        .map(|e| summary(&e.path())["status"].clone())
        .collect();
    assert!(
        statuses.iter().any(|s| s == "interrupted"),
        "no run was stopped by the forwarded signal: {statuses:?}"
    );
    let o = sweep(&stopped).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for e in std::fs::read_dir(clean.join("runs")).unwrap().flatten() {
        let name = e.file_name();
        assert_eq!(
            numbers(&e.path()),
            numbers(&stopped.join("runs").join(&name)),
            "{name:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// One writer per output folder: a second run pointed at the folder of a running one is refused
/// at once and changes nothing there (the first completes with all its frames); a fresh run in
/// an old run's folder first removes the old run's outputs, so no old file is read with the new.
#[test]
fn a_running_folder_is_locked_and_a_fresh_run_replaces_an_old_one() {
    let d = scratch("lock");
    let long = TINY
        .replace("end_time = \"4 ns\"", "end_time = \"30 ns\"")
        .replace("interval = \"1 ns\"", "interval = \"5 ns\"");
    let scene = write_scene(&d, "tiny.toml", &long);
    let out = d.join("run");
    let mut first = splat()
        .args([
            "run",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--threads",
            "1",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while !out.join("timeseries.csv").exists() {
        assert!(t0.elapsed().as_secs() < 120, "the first run did not start");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let second = run(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let err = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(1), "{err}");
    assert!(err.contains("in use by another splat process"), "{err}");
    assert!(first.wait().unwrap().success());
    let s = summary(&out);
    assert_eq!(s["status"], "completed");
    let xdmf = read(&out, "fields.xdmf");
    assert_eq!(xdmf.matches("<Time Value=").count(), 7, "0, 5, ..., 30 ns");
    // a fresh, shorter run in the same folder: no frame, checkpoint or figure of the old one is left
    std::fs::create_dir_all(out.join("figures")).unwrap();
    std::fs::write(out.join("figures").join("old.png"), "x").unwrap();
    let short = write_scene(&d, "short.toml", TINY);
    ok(&[
        "run",
        short.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let xdmf = read(&out, "fields.xdmf");
    assert_eq!(xdmf.matches("<Time Value=").count(), 5, "0, 1, ..., 4 ns");
    assert!(!out.join("figures").join("old.png").exists());
    assert!(summary(&out)["time_s"].as_f64().unwrap() < 5e-9);
    let _ = std::fs::remove_dir_all(&d);
}

/// A checkpoint with 20 bytes overwritten is refused on resume (its checksum no longer matches),
/// in one line naming the file; the folder's other outputs are left as they were.
#[test]
fn a_damaged_checkpoint_is_refused_on_resume() {
    let d = scratch("damaged");
    let scene = write_scene(&d, "tiny.toml", TINY);
    let out = d.join("run");
    ok(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--stop-after-steps",
        "50",
    ]);
    let p = out.join("checkpoint.h5");
    let mut bytes = std::fs::read(&p).unwrap();
    let at = bytes.len() / 2;
    bytes[at..at + 20].copy_from_slice(&[0x11; 20]);
    std::fs::write(&p, &bytes).unwrap();
    let o = run(&["run", "--resume", out.to_str().unwrap(), "--quiet"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("checkpoint.h5") && err.contains("checksum does not match"),
        "{err}"
    );
    assert!(!out.join("summary.json").exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// The fast Al-12Si case and its cohesive-law file, copied into `d` (`s.toml`,
/// `cohesive/al_al_111_2.5um.toml`, which the scene names relative to itself); their paths.
fn scene_with_a_law_file(d: &Path) -> (PathBuf, PathBuf) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    std::fs::create_dir_all(d.join("cohesive")).unwrap();
    let law = d.join("cohesive/al_al_111_2.5um.toml");
    std::fs::copy(root.join("cohesive/al_al_111_2.5um.toml"), &law).unwrap();
    let scene = d.join("s.toml");
    std::fs::copy(root.join("seed000_al12si_mild_steel_fast.toml"), &scene).unwrap();
    (scene, law)
}

/// A resume refuses to continue when a file the scene read (here its cohesive-law file) changed
/// since the run started, naming the file; restored, the run resumes.
#[test]
fn a_resume_refuses_a_changed_law_file() {
    let d = scratch("deps");
    let (scene, law) = scene_with_a_law_file(&d);
    let out = d.join("run");
    ok(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--set",
        "solver.end_time=\"2 ns\"",
        "--set",
        "output.checkpoint_interval=\"0.05 ns\"",
        "--stop-after-steps",
        "40",
    ]);
    let original = std::fs::read_to_string(&law).unwrap();
    std::fs::write(&law, format!("{original}\n# edited\n")).unwrap();
    let o = run(&["run", "--resume", out.to_str().unwrap(), "--quiet"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("al_al_111_2.5um.toml") && err.contains("changed since the run"),
        "{err}"
    );
    std::fs::write(&law, original).unwrap();
    ok(&["run", "--resume", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(summary(&out)["status"], "completed");
    let _ = std::fs::remove_dir_all(&d);
}

/// A run started with a relative scene path resumes from any directory: the checkpoint keeps the
/// scene's absolute path, so the files it names relative to itself (a cohesive-law file) are found.
#[test]
fn a_run_started_from_a_relative_path_resumes_from_another_directory() {
    let d = scratch("relpath");
    scene_with_a_law_file(&d);
    let o = splat()
        .current_dir(&d)
        .args([
            "run",
            "s.toml",
            "--out",
            "run",
            "--quiet",
            "--set",
            "solver.end_time=\"2 ns\"",
            "--set",
            "output.checkpoint_interval=\"0.05 ns\"",
            "--stop-after-steps",
            "40",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = splat()
        .current_dir("/")
        .args([
            "run",
            "--resume",
            d.join("run").to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(summary(&d.join("run"))["status"], "completed");
    let _ = std::fs::remove_dir_all(&d);
}
