//! The run of an MD scene (`splat run` on a scene with `kind = "md"`): velocity Verlet with the
//! scene's fixes, writing `thermo.csv` (a row every `thermo_every` steps), `traj.extxyz` (a frame
//! every `dump_every` steps, with the impact analysis's columns when the scene has an `[analysis]`
//! table), `final.extxyz`, `summary.json`, the analysis outputs, and a checkpoint
//! (`checkpoint.md`, [`crate::output::md_checkpoint`]) every `checkpoint_every` steps from which
//! `--resume` continues bit-identically. Units: metal (Å, ps, eV, K, bar).

use crate::output::md_checkpoint::{self, Checkpoint, Header};
use crate::output::md_figures;
use crate::scene::md::{build_fixes, load_text, out_dir, Scene};
use md::error::write_atomic;
use md::eval::result_frame;
use md::impact::Impact;
use md::io::extxyz::{format_frame, write_extxyz};
use md::sim::{Simulation, Thermo};
use md::{Error, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Run the scene given as text (e.g. the file with command-line overrides applied), stopping (as
/// if killed) after `stop_after` steps of this invocation with the last checkpoint left behind
/// (for tests of [`resume`]); returns the output folder. `path` names the scene in errors, anchors
/// relative potential paths and is recorded in checkpoints together with `text`.
pub fn run_text(
    path: &Path,
    text: &str,
    out: Option<&Path>,
    threads: Option<usize>,
    quiet: bool,
    stop_after: Option<u64>,
) -> Result<PathBuf> {
    let sc = load_text(path, text)?;
    let dir = out_dir(&sc.name, out, "")?;
    let _lock = crate::output::lock::lock(&dir).map_err(|e| Error::Invalid(format!("{e:#}")))?;
    crate::output::lock::clear_outputs(&dir, MD_OUTPUTS)
        .map_err(|e| Error::Invalid(format!("{e:#}")))?;
    in_pool(threads, || run_scene(sc, &dir, quiet, None, stop_after))?;
    Ok(dir)
}

/// Continue the run in `dir` from its last checkpoint (`checkpoint.md`), with the scene text it
/// was started with; the outputs end up identical to those of an uninterrupted run (wall times
/// aside).
pub fn resume(
    dir: &Path,
    threads: Option<usize>,
    quiet: bool,
    stop_after: Option<u64>,
) -> Result<PathBuf> {
    if !dir.is_dir() {
        return Err(Error::Invalid(format!(
            "{}: no such run folder to resume",
            dir.display()
        )));
    }
    let _lock = crate::output::lock::lock(dir).map_err(|e| Error::Invalid(format!("{e:#}")))?;
    let ck = Checkpoint::read(dir)?;
    if let Some((path, was, now)) = crate::scene::deps::changed(&ck.header.depends) {
        return Err(Error::Invalid(format!(
            "{path}: {} since the run in {} started (CRC-32 {was:08x}{}); resuming would mix two \
             versions of it in one run: restore it or start the run again",
            if now.is_some() { "changed" } else { "is gone" },
            dir.display(),
            now.map_or(String::new(), |c| format!(", now {c:08x}"))
        )));
    }
    let sc = load_text(&ck.header.scene_path, &ck.header.scene_text)?;
    in_pool(threads, || run_scene(sc, dir, quiet, Some(ck), stop_after))?;
    Ok(dir.to_path_buf())
}

fn in_pool(threads: Option<usize>, f: impl FnOnce() -> Result<()> + Send) -> Result<()> {
    crate::cmd::check_threads(threads).map_err(|e| Error::Invalid(e.to_string()))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::Invalid(format!("thread pool: {e}")))?;
    pool.install(f)
}

/// What an MD run writes into its folder besides the analysis files, removed from the folder of
/// an earlier run before a fresh one starts there.
const MD_OUTPUTS: &[&str] = &[
    md_checkpoint::FILE,
    TRAJ_PARTIAL,
    "traj.extxyz",
    "final.extxyz",
    "thermo.csv",
    "summary.json",
];

/// Name of the trajectory while the run is going (renamed to `traj.extxyz` at the end).
const TRAJ_PARTIAL: &str = "traj.extxyz.partial";

fn run_scene(
    sc: Scene,
    dir: &Path,
    quiet: bool,
    resume: Option<Checkpoint>,
    stop_after: Option<u64>,
) -> Result<()> {
    use std::io::{Seek, Write};
    let t0 = std::time::Instant::now();
    let n = sc.sys.len();
    let mut analysis = sc.analysis;
    let traj_path = dir.join(TRAJ_PARTIAL);
    let fixes = build_fixes(&sc.fixes);
    let (mut sim, mut csv, mut traj, wall0, th0) = match resume {
        Some(ck) => {
            let h = ck.header;
            if let (Some(a), false) = (analysis.as_mut(), h.analysis.is_null()) {
                a.restore_state(&h.analysis)?;
            }
            let sim = Simulation::resume(sc.sys, sc.eam, sc.nset, sc.dt, fixes, ck.state)?;
            let mut traj = std::fs::OpenOptions::new()
                .write(true)
                .open(&traj_path)
                .map_err(|e| Error::io(&traj_path, e))?;
            traj.set_len(h.traj_bytes)
                .and_then(|_| traj.seek(std::io::SeekFrom::End(0)))
                .map_err(|e| Error::io(&traj_path, e))?;
            let th0 = initial_thermo(&h.thermo_csv).ok_or_else(|| {
                Error::file(
                    &dir.join(md_checkpoint::FILE),
                    "the saved thermo rows have no valid first row",
                )
            })?;
            (sim, h.thermo_csv, traj, h.wall_s, Some(th0))
        }
        None => {
            let sim = Simulation::new(sc.sys, sc.eam, sc.nset, sc.dt, fixes)?;
            let traj = std::fs::File::create(&traj_path).map_err(|e| Error::io(&traj_path, e))?;
            let csv = String::from("step,time_ps,temp_K,pe_eV,ke_eV,etotal_eV,press_bar\n");
            (sim, csv, traj, 0.0, None)
        }
    };
    let resumed_at = (sim.step > 0).then_some(sim.step);
    let push_thermo = |csv: &mut String, sim: &Simulation| {
        let t = sim.thermo();
        let _ = writeln!(
            csv,
            "{},{:?},{:?},{:?},{:?},{:?},{:?}",
            t.step, t.time, t.temp, t.pe, t.ke, t.etotal, t.press
        );
        t
    };
    let frame = |sim: &Simulation, analysis: &mut Option<Impact>| -> Result<String> {
        let mut f = result_frame(&sim.sys, &sim.out);
        if let Some(a) = analysis.as_mut() {
            a.on_frame(sim, &mut f)?;
        }
        f.set_info("Time", format!("{:?}", sim.step as f64 * sim.dt));
        f.set_info("step", sim.step.to_string());
        format_frame(&f)
    };
    let append = |traj: &mut std::fs::File, s: &str| -> Result<()> {
        traj.write_all(s.as_bytes())
            .map_err(|e| Error::io(&traj_path, e))
    };
    let th0 = match th0 {
        Some(t) => t,
        None => {
            let t = push_thermo(&mut csv, &sim);
            let f0 = frame(&sim, &mut analysis)?;
            append(&mut traj, &f0)?;
            t
        }
    };
    if !quiet {
        println!(
            "{}: {} atoms, {} steps of {} fs{}",
            sc.name,
            n,
            sc.steps,
            sc.dt * 1e3,
            resumed_at
                .map(|k| format!(" (resumed at step {k})"))
                .unwrap_or_default()
        );
        println!(
            "{:>10} {:>10} {:>12} {:>18} {:>18} {:>14}",
            "step", "time_ps", "T_K", "PE_eV", "Etot_eV", "P_bar"
        );
    }
    // a checkpoint of the state now: the trajectory up to here, the thermo rows, the analysis
    let save = |sim: &Simulation,
                csv: &String,
                traj: &mut std::fs::File,
                analysis: &Option<Impact>|
     -> Result<()> {
        traj.sync_data().map_err(|e| Error::io(&traj_path, e))?;
        let traj_bytes = traj
            .stream_position()
            .map_err(|e| Error::io(&traj_path, e))?;
        let st = sim.state();
        Checkpoint {
            header: Header {
                // absolute: a resume from another directory resolves the potential the same way
                scene_path: std::fs::canonicalize(&sc.path).unwrap_or_else(|_| sc.path.clone()),
                scene_text: sc.text.clone(),
                depends: sc.depends.clone(),
                step: st.step,
                ago: st.ago,
                last_build: st.last_build,
                builds: st.builds,
                atoms: n,
                thermo_csv: csv.clone(),
                traj_bytes,
                analysis: analysis
                    .as_ref()
                    .map(|a| a.save_state())
                    .unwrap_or(serde_json::Value::Null),
                wall_s: wall0 + t0.elapsed().as_secs_f64(),
            },
            state: st,
        }
        .write(dir)
        .map(|_| ())
    };
    crate::cmd::signals::install().map_err(|e| Error::Invalid(format!("signal handlers: {e}")))?;
    let first = sim.step;
    while sim.step < sc.steps {
        if let Some(sig) = crate::cmd::signals::received() {
            // stop between two steps with a checkpoint of this state: `--resume` continues it
            // exactly, and summary.json says the run is not complete
            save(&sim, &csv, &mut traj, &analysis)?;
            write_atomic(&dir.join("thermo.csv"), csv.as_bytes())?;
            let what = crate::cmd::signals::name(sig);
            let summary = serde_json::json!({
                "name": sc.name,
                "kind": "md",
                "status": "interrupted",
                "error": format!("interrupted by {what}"),
                "steps": sc.steps,
                "step": sim.step,
                "wall_s": wall0 + t0.elapsed().as_secs_f64(),
            });
            write_atomic(
                &dir.join("summary.json"),
                serde_json::to_string_pretty(&summary)
                    .unwrap_or_default()
                    .as_bytes(),
            )?;
            return Err(Error::Invalid(format!(
                "{}: interrupted by {what} at step {} of {}; the checkpoint holds that state: \
                 continue with `splat run --resume {}`",
                sc.path.display(),
                sim.step,
                sc.steps,
                dir.display()
            )));
        }
        let next = sim.step + 1;
        sim.step_with(next % sc.dump_every == 0 || next == sc.steps);
        if sim.step % sc.thermo_every == 0 || sim.step == sc.steps {
            let t = push_thermo(&mut csv, &sim);
            if !quiet {
                let el = t0.elapsed().as_secs_f64();
                let eta = el / (sim.step - first) as f64 * (sc.steps - sim.step) as f64;
                println!(
                    "{:>10} {:>10.4} {:>12.3} {:>18.6} {:>18.6} {:>14.3}  (ETA {eta:.0} s)",
                    t.step, t.time, t.temp, t.pe, t.etotal, t.press
                );
            }
        }
        if sim.step % sc.dump_every == 0 && sim.step != 0 {
            let f = frame(&sim, &mut analysis)?;
            append(&mut traj, &f)?;
        }
        if sim.step % sc.checkpoint_every == 0 && sim.step < sc.steps {
            save(&sim, &csv, &mut traj, &analysis)?;
        }
        if stop_after.is_some_and(|k| sim.step - first >= k) && sim.step < sc.steps {
            if !quiet {
                println!(
                    "stopped after {} steps; continue with `splat run --resume {}`",
                    sim.step - first,
                    dir.display()
                );
            }
            return Ok(());
        }
    }
    drop(traj);
    let th = sim.thermo();
    if let Some(a) = &analysis {
        a.finish(dir)?;
        if sc.figures {
            md_figures::sections_png(&dir.join("cna_section.png"), &a.sections, a.z0)?;
            md_figures::fractions_png(&dir.join("cna_fractions.png"), &a.samples)?;
        }
    }
    write_atomic(&dir.join("thermo.csv"), csv.as_bytes())?;
    std::fs::rename(&traj_path, dir.join("traj.extxyz"))
        .map_err(|e| Error::io(&dir.join("traj.extxyz"), e))?;
    write_extxyz(&dir.join("final.extxyz"), &result_frame(&sim.sys, &sim.out))?;
    let summary = serde_json::json!({
        "name": sc.name,
        "description": sc.description,
        "kind": "md",
        "status": "completed",
        "units": "LAMMPS metal (A, ps, eV, g/mol, K, bar)",
        "atoms": n,
        "steps": sc.steps,
        "timestep_ps": sc.dt,
        "seed": sc.seed,
        "neighbor_builds": sim.nl.builds,
        "resumed_at_step": resumed_at,
        "initial": th0,
        "final": th,
        "etotal_change_eV_per_atom": (th.etotal - th0.etotal) / n.max(1) as f64,
        "wall_s": wall0 + t0.elapsed().as_secs_f64(),
    });
    write_atomic(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(&summary)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    if !quiet {
        println!("outputs in {}", dir.display());
    }
    Ok(())
}

/// The first thermo row of a thermo.csv text (for a resumed run's summary).
fn initial_thermo(csv: &str) -> Option<Thermo> {
    let row = csv.lines().nth(1)?;
    let v: Vec<&str> = row.split(',').collect();
    if v.len() != 7 {
        return None;
    }
    let f = |k: usize| v[k].parse::<f64>().ok();
    Some(Thermo {
        step: v[0].parse().ok()?,
        time: f(1)?,
        temp: f(2)?,
        pe: f(3)?,
        ke: f(4)?,
        etotal: f(5)?,
        press: f(6)?,
    })
}
