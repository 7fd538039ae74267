//! `splat run [SCENE.toml]`: read a scene, run it with a progress bar, write the outputs
//! (`summary.json`, `timeseries.csv`, `fields.h5` + `fields.xdmf`, `figures/`, `checkpoint.h5`)
//! and print a short summary. Without a file the embedded default scene runs (`cases/default.toml`:
//! a 20 µm Cu particle at 500 m/s on Cu, quarter model). `--resume DIR` continues a run from its
//! checkpoint and ends with the same numbers as an uninterrupted run.
//!
//! Exit code: 1 when the run failed (blow-up, rejected scene), 0 otherwise. A run that reached
//! its end with an energy error over `solver.energy_tolerance` (status
//! `energy_tolerance_exceeded`) or was stopped by `solver.max_steps` (status `max_steps`) has
//! complete outputs: it exits 0 and says so in a `splat: warning: status ...` line and in
//! `summary.json`.

use crate::output::checkpoint::{Checkpoint, RunState};
use crate::output::colormap::{INFERNO, VIRIDIS};
use crate::output::fields::{Field, FieldsWriter, Frame, Values};
use crate::output::figures::{self, SectionPoint};
use crate::output::impact::{self, ImpactDiagnostics};
use crate::output::schedule::next_after;
use crate::output::style;
use crate::output::summary::{BodySummary, EnergySummary, RunStatus, Summary, Verdict};
use crate::output::timeseries::{self, TimeSeries};
use crate::scene::sph::SphScene;
use crate::scene::{self, SceneKind};
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use plotters::style::RGBColor;
use sph::{BodyStats, Simulation};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The embedded default scene.
pub const DEFAULT_SCENE: &str = include_str!("../../cases/default.toml");

#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// Scene file (TOML). Without it, the embedded default scene runs.
    pub scene: Option<PathBuf>,
    /// Output folder (default: out/<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Resume the run whose output folder is DIR from its last checkpoint.
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// No progress bar (for tests and logs).
    #[arg(long)]
    pub quiet: bool,
    /// Override a scene key before it is read, e.g. --set solver.spacing="2 um" (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Stop (as if killed) after this many steps of this invocation, leaving the last checkpoint
    /// behind. For tests of --resume.
    #[arg(long, hide = true)]
    pub stop_after_steps: Option<u64>,
}

pub fn main(a: Args) -> Result<()> {
    crate::cmd::with_threads(a.threads, || run(&a))
}

fn run(a: &Args) -> Result<()> {
    if let Some(dir) = &a.resume {
        if a.scene.is_some() || !a.set.is_empty() || a.out.is_some() {
            bail!(
                "--resume DIR continues the run in DIR with its own scene: give no scene file, \
                 --set or --out"
            );
        }
        if dir.join(crate::output::md_checkpoint::FILE).exists()
            && !dir.join("checkpoint.h5").exists()
        {
            return crate::cmd::md::resume(dir, a);
        }
        let ck = Checkpoint::read(dir)?;
        if let Some((path, was, now)) = crate::scene::deps::changed(&ck.depends) {
            bail!(
                "{path}: {} since the run in {} started (CRC-32 {was:08x}{}); resuming would mix \
                 two versions of it in one run: restore it or start the run again",
                if now.is_some() { "changed" } else { "is gone" },
                dir.display(),
                now.map_or(String::new(), |c| format!(", now {c:08x}"))
            );
        }
        let table = scene::parse_toml(&ck.scene_file, &ck.scene)?;
        let sc = SphScene::from_table(&ck.scene_file, &table)?;
        let (text, file) = (ck.scene.clone(), ck.scene_file.clone());
        return run_sph(sc, text, file, dir.clone(), Some(ck), a);
    }
    let (label, text) = match &a.scene {
        Some(p) => (
            p.display().to_string(),
            std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
        ),
        None => (
            "default scene (cases/default.toml)".to_string(),
            DEFAULT_SCENE.to_string(),
        ),
    };
    if scene::scene_kind(&label, &text)? == SceneKind::Md {
        let Some(path) = &a.scene else {
            bail!("the default scene is an SPH scene");
        };
        return crate::cmd::md::run_scene(path, a);
    }
    let mut table = scene::parse_toml(&label, &text)?;
    scene::apply_overrides(&label, &mut table, &a.set)?;
    let sc = SphScene::from_table(&label, &table)?;
    let effective = toml::to_string(&table).context("re-serialising the scene")?;
    let dir = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&sc.name));
    run_sph(sc, effective, label, dir, None, a)
}

/// Per-particle fields in original (id) order for output.
fn make_frame(sim: &Simulation, fields: &[String]) -> Frame {
    let p = sim.particles();
    let n = p.len();
    let mut order = vec![0usize; n];
    for (k, &id) in p.id.iter().enumerate() {
        order[id as usize] = k;
    }
    let position: Vec<f64> = order
        .iter()
        .flat_map(|&k| [p.x[k].x, p.x[k].y, p.x[k].z])
        .collect();
    let scalar =
        |f: &dyn Fn(usize) -> f64| -> Values { Values::F64(order.iter().map(|&k| f(k)).collect()) };
    let mut out = Vec::new();
    for name in fields {
        let (name, comps, values): (&'static str, usize, Values) = match name.as_str() {
            "velocity" => (
                "velocity",
                3,
                Values::F64(
                    order
                        .iter()
                        .flat_map(|&k| [p.v[k].x, p.v[k].y, p.v[k].z])
                        .collect(),
                ),
            ),
            "density" => ("density", 1, scalar(&|k| p.rho[k])),
            "pressure" => ("pressure", 1, scalar(&|k| p.p[k])),
            "von_mises" => ("von_mises", 1, scalar(&|k| von_mises(&p.s[k]))),
            "plastic_strain" => ("plastic_strain", 1, scalar(&|k| p.eps_p[k])),
            "temperature" => ("temperature", 1, scalar(&|k| p.temp[k])),
            "mass" => ("mass", 1, scalar(&|k| p.m[k])),
            "internal_energy" => ("internal_energy", 1, scalar(&|k| p.e[k])),
            "body" => (
                "body",
                1,
                Values::I32(order.iter().map(|&k| p.body[k] as i32).collect()),
            ),
            _ => (
                "material",
                1,
                Values::I32(order.iter().map(|&k| p.material[k] as i32).collect()),
            ),
        };
        out.push(Field {
            name,
            components: comps,
            values,
        });
    }
    Frame {
        time: sim.time(),
        step: sim.step_count(),
        n,
        position,
        fields: out,
    }
}

/// A number with at most 6 significant digits and no trailing zeros (for messages).
fn short(x: f64) -> String {
    let s = format!(
        "{:.*}",
        (5 - x.abs().log10().floor().clamp(-10.0, 5.0) as i32).max(0) as usize,
        x
    );
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Von Mises equivalent stress √(3/2 S:S) (Pa) of a deviatoric stress.
pub fn von_mises(s: &nalgebra::Matrix3<f64>) -> f64 {
    (1.5 * s.component_mul(s).sum()).sqrt()
}

fn height(b: &BodyStats, vert: usize) -> f64 {
    b.bbox_max[vert] - b.bbox_min[vert]
}

fn timeseries_row(
    sim: &Simulation,
    e: &sph::Energies,
    vert: usize,
    initial_centre: &[f64],
    initial_total: f64,
    impact: &ImpactDiagnostics,
) -> Vec<f64> {
    let stats = sim.body_stats();
    let mut row = timeseries::row(&timeseries::Sample {
        step: sim.step_count(),
        time: sim.time(),
        energies: e,
        bodies: &stats,
        vert,
        initial_centre,
        initial_total,
    });
    row.extend(impact.row(sim.particles()));
    row
}

/// Top of body `k` at the impact axis: the highest particle within Δp of the axis (NaN if none).
fn axial_top(sim: &Simulation, k: usize) -> f64 {
    sim.axial_top(k as u32, sim.config().dx).unwrap_or(f64::NAN)
}

/// Everything about a run that is not solver state.
struct Run<'a> {
    sc: &'a SphScene,
    dir: PathBuf,
    scene_text: String,
    scene_file: String,
    ts: TimeSeries,
    rs: RunState,
    fields: FieldsWriter,
    resumed: bool,
    impact: ImpactDiagnostics,
    probes: Option<crate::output::probes::ProbeRecorder>,
    /// Friction-stir columns, tracers and summary (`output::process`).
    process: crate::output::process::ProcessRecorder,
    /// What process scaling changed in the scene as written (`[scaling]`), if anything.
    scaling: Option<crate::scene::sph::ProcessScaling>,
}

impl Run<'_> {
    fn checkpoint(&mut self, sim: &Simulation, wall: f64) -> Result<()> {
        self.rs.timeseries_rows = self.ts.rows.clone();
        self.rs.frames_written = self.fields.frames() as u64;
        self.rs.wall_seconds = wall;
        if let Some(p) = &self.probes {
            p.write(&self.dir)?;
        }
        self.process.write(&self.dir)?;
        Checkpoint {
            scene: self.scene_text.clone(),
            // absolute, so that a resume from another directory finds the files the scene
            // names relative to itself
            scene_file: std::fs::canonicalize(&self.scene_file)
                .map_or_else(|_| self.scene_file.clone(), |p| p.display().to_string()),
            depends: self.sc.depends.clone(),
            state: sim.state(),
            run: self.rs.clone(),
        }
        .write(&self.dir)
    }

    /// Sample the time series and fields if due.
    fn sample(&mut self, sim: &Simulation, force: bool) -> Result<()> {
        if let Some(p) = self.probes.as_mut() {
            p.sample(sim, force);
        }
        self.process.sample(sim, force);
        let t = sim.time();
        let o = &self.sc.output;
        if force || t >= self.rs.next_timeseries {
            let en = sim.energies();
            let mut row = timeseries_row(
                sim,
                &en,
                self.sc.vertical(),
                &self.rs.initial_centre,
                self.rs.initial_energy,
                &self.impact,
            );
            row.extend(self.process.row(sim));
            let e0 = self.rs.initial_energy;
            if let Some(err) = energy_error(&en, e0) {
                self.rs.max_abs_energy_error = self.rs.max_abs_energy_error.max(err.abs());
            }
            if self.ts.last(&timeseries::STEP) != Some(sim.step_count() as f64) {
                self.ts.push(row);
            }
            self.rs.next_timeseries = next_after(self.rs.next_timeseries, t, o.timeseries_interval);
        }
        if force || t >= self.rs.next_frame {
            if self.fields.last_step() != Some(sim.step_count()) {
                self.fields.write(&make_frame(sim, &o.fields))?;
                self.ts.write(&self.dir)?;
            }
            self.rs.next_frame = next_after(self.rs.next_frame, t, o.interval);
        }
        Ok(())
    }
}

/// The solver and the run's state, outputs and time series: from the checkpoint when resuming
/// (checked against the columns this version writes), else from the scene at t = 0.
fn start(
    sc: &SphScene,
    scene_file: &str,
    dir: &Path,
    resume: Option<Checkpoint>,
    names: &[String],
    impact: &ImpactDiagnostics,
) -> Result<(Simulation, RunState, FieldsWriter, TimeSeries)> {
    Ok(match resume {
        Some(ck) => {
            let keep = ck.run.frames_written as usize;
            let sim = Simulation::from_state(
                ck.state,
                sc.materials.clone(),
                names.to_vec(),
                sc.config.clone(),
            )
            .map_err(|e| anyhow::anyhow!("{scene_file}: checkpoint rejected by the solver: {e}"))?;
            let fields = FieldsWriter::resume(dir, keep)?;
            let ts = TimeSeries {
                columns: ck.run.timeseries_columns.clone(),
                rows: ck.run.timeseries_rows.clone(),
            };
            if ts.columns
                != TimeSeries::new(names)
                    .with_columns(impact.columns())
                    .with_columns(crate::output::process::columns(sc))
                    .columns
            {
                bail!(
                    "{}: its checkpoint has other timeseries.csv columns than this version of \
                     splat writes; rerun the scene instead of resuming",
                    dir.display()
                );
            }
            (sim, ck.run, fields, ts)
        }
        None => {
            let particles = sc.build_particles(scene_file)?;
            let sim = Simulation::new(
                particles,
                sc.materials.clone(),
                names.to_vec(),
                sc.config.clone(),
            )
            .map_err(|e| anyhow::anyhow!("{scene_file}: rejected by the solver: {e}"))?;
            let stats = sim.body_stats();
            let vert = sc.vertical();
            let rs = RunState {
                timeseries_columns: Vec::new(),
                timeseries_rows: Vec::new(),
                next_timeseries: 0.0,
                next_frame: 0.0,
                next_checkpoint: sc.output.checkpoint_interval,
                frames_written: 0,
                initial_energy: sim.energies().total,
                max_abs_energy_error: 0.0,
                wall_seconds: 0.0,
                min_dt: f64::INFINITY,
                max_density_ratio: crate::cmd::study::variants::density_ratio(&sim),
                initial_radius: stats.iter().map(|b| b.max_radius).collect(),
                initial_height: stats.iter().map(|b| height(b, vert)).collect(),
                initial_centre: stats.iter().map(|b| b.com[vert]).collect(),
                initial_top: (0..stats.len()).map(|k| axial_top(&sim, k)).collect(),
            };
            // A summary left by an earlier run in this folder is not this run's.
            let _ = std::fs::remove_file(dir.join("summary.json"));
            let ts = TimeSeries::new(names)
                .with_columns(impact.columns())
                .with_columns(crate::output::process::columns(sc));
            let mut rs = rs;
            rs.timeseries_columns = ts.columns.clone();
            (sim, rs, FieldsWriter::create(dir)?, ts)
        }
    })
}

/// The line printed when a run starts.
fn banner(sc: &SphScene, sim: &Simulation, dir: &Path, threads: usize, resumed: bool) {
    let n = sim.particles().len();
    let (tf, tu) = figures::time_unit(sc.end_time);
    eprintln!(
        "splat: {} — {} particles ({}D, spacing {:.4} µm), to {} {tu} on {} thread{}; output in {}{}",
        sc.name,
        n,
        sc.dim,
        sc.config.dx * 1e6,
        short(sc.end_time * tf),
        threads,
        if threads == 1 { "" } else { "s" },
        dir.display(),
        if resumed {
            format!(
                " (resumed at step {}, t = {:.3} {tu})",
                sim.step_count(),
                sim.time() * tf
            )
        } else {
            String::new()
        }
    );
}

/// The progress bar (hidden with `--quiet`).
fn progress_bar(quiet: bool) -> ProgressBar {
    if quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(1000);
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40.cyan/blue} {percent:>3}% {msg}  ETA {eta}",
            )
            .expect("valid progress template")
            .progress_chars("=> "),
        );
        b
    }
}

fn run_sph(
    sc: SphScene,
    scene_text: String,
    scene_file: String,
    dir: PathBuf,
    resume: Option<Checkpoint>,
    a: &Args,
) -> Result<()> {
    // The scene as written becomes the scene that runs (`[scaling]`; stated in the echo below and
    // in summary.json).
    let (sc, scaling) = crate::scene::sph::apply_scaling(sc);
    let names = sc.body_names();
    // The impacting bodies and their axes, from the configuration at t = 0 (rebuilt from the
    // scene when resuming). Building the particles checks the run's size, so a scene too large
    // for this machine is refused before its folder exists.
    let impact = ImpactDiagnostics::new(&sc.build_particles(&scene_file)?, &sc.config, &names);
    // one writer per folder, taken before anything in it is touched; a fresh run first removes
    // what an earlier run of the folder wrote under the names a run writes
    let _lock = crate::output::lock::lock(&dir)?;
    if resume.is_none() {
        crate::output::lock::clear_outputs(&dir, SPH_OUTPUTS)?;
    }
    let resumed = resume.is_some();
    let (mut sim, rs, fields, ts) = start(&sc, &scene_file, &dir, resume, &names, &impact)?;
    let wall0 = rs.wall_seconds;
    let process = {
        let built = sc.build_particles(&scene_file)?;
        let rec = crate::output::process::ProcessRecorder::new(&sc, &built.x, &built.body);
        if resumed {
            rec.resume(&dir, &ts, sim.time())?
        } else {
            rec
        }
    };
    let mut run = Run {
        sc: &sc,
        dir: dir.clone(),
        scene_text,
        scene_file: scene_file.clone(),
        ts,
        rs,
        fields,
        resumed,
        impact,
        probes: if resumed {
            crate::output::probes::ProbeRecorder::resume(
                &dir,
                &sc.probes,
                sc.output.timeseries_interval,
                sim.time(),
            )?
        } else {
            crate::output::probes::ProbeRecorder::new(&sc.probes, sc.output.timeseries_interval)
        },
        process,
        scaling,
    };
    let threads = rayon::current_num_threads();
    let (tf, tu) = figures::time_unit(sc.end_time);
    if !a.quiet {
        banner(&sc, &sim, &dir, threads, resumed);
        for line in run.scaling.iter().flat_map(|p| p.echo()) {
            eprintln!("splat:   {line}");
        }
    }
    crate::cmd::signals::install()?;
    let bar = progress_bar(a.quiet);
    let start = Instant::now();
    let mut steps_here = 0u64;
    let progress = |sim: &Simulation| {
        let frac = (sim.time() / sc.end_time).clamp(0.0, 1.0);
        bar.set_position((frac * 1000.0) as u64);
        bar.set_message(format!(
            "step {} t = {:.2}/{} {tu} dt = {:.2e} s",
            sim.step_count(),
            sim.time() * tf,
            short(sc.end_time * tf),
            sim.dt()
        ));
    };
    let outcome: Result<(), sph::SphError> = loop {
        if let Err(e) = run.sample(&sim, false) {
            bar.finish_and_clear();
            return Err(e);
        }
        let done = sim.time() >= sc.end_time || sc.max_steps.is_some_and(|m| sim.step_count() >= m);
        if done {
            break Ok(());
        }
        if let Some(sig) = crate::cmd::signals::received() {
            bar.finish_and_clear();
            let wall = wall0 + start.elapsed().as_secs_f64();
            return interrupted(run, &sim, wall, threads, sig);
        }
        if sim.time() >= run.rs.next_checkpoint {
            run.rs.next_checkpoint = next_after(
                run.rs.next_checkpoint,
                sim.time(),
                sc.output.checkpoint_interval,
            );
            let wall = wall0 + start.elapsed().as_secs_f64();
            if let Err(e) = run.checkpoint(&sim, wall) {
                bar.finish_and_clear();
                return Err(e);
            }
        }
        if a.stop_after_steps.is_some_and(|s| steps_here >= s) {
            bar.finish_and_clear();
            // this run's own checkpoint, not a file an earlier run may have left in the folder:
            // one was read (resume) or written (the next one is past the first interval)
            if run.resumed || run.rs.next_checkpoint > sc.output.checkpoint_interval {
                eprintln!(
                    "splat: stopped after {steps_here} steps (--stop-after-steps) at t = {:.4e} s; \
                     continue from the last checkpoint with `splat run --resume {}`",
                    sim.time(),
                    dir.display()
                );
            } else {
                eprintln!(
                    "splat: stopped after {steps_here} steps (--stop-after-steps) at t = {:.4e} s, \
                     before the first checkpoint (output.checkpoint_interval): there is nothing to \
                     resume from",
                    sim.time()
                );
            }
            return Ok(());
        }
        if let Err(e) = sim.step() {
            break Err(e);
        }
        steps_here += 1;
        run.rs.min_dt = run.rs.min_dt.min(sim.dt());
        run.rs.max_density_ratio = run
            .rs
            .max_density_ratio
            .max(crate::cmd::study::variants::density_ratio(&sim));
        if steps_here.is_multiple_of(8) {
            progress(&sim);
        }
    };
    progress(&sim);
    bar.finish_and_clear();
    let wall = wall0 + start.elapsed().as_secs_f64();
    let failed = outcome.as_ref().err().map(|e| e.to_string());
    finish(run, &sim, wall, threads, failed, a)
}

/// A run stopped by SIGINT or SIGTERM between two steps: a checkpoint of the state it reached
/// (from which `--resume` continues exactly: no sample is added at the stop, so the outputs
/// continue as if it had not stopped), `timeseries.csv` and the probes up to the last sample,
/// and `summary.json` with status `interrupted`; then the error that says so.
fn interrupted(mut run: Run, sim: &Simulation, wall: f64, threads: usize, sig: i32) -> Result<()> {
    let (sc, dir) = (run.sc, run.dir.clone());
    let what = crate::cmd::signals::name(sig);
    run.checkpoint(sim, wall)?;
    run.ts.write(&dir)?;
    let mut summary = make_summary(sc, sim, &run, wall, threads, None);
    summary.status = RunStatus::Interrupted;
    summary.error = Some(format!("interrupted by {what}"));
    summary.min_dt_s = run.rs.min_dt.is_finite().then_some(run.rs.min_dt);
    summary.max_density_ratio = run
        .rs
        .max_density_ratio
        .is_finite()
        .then_some(run.rs.max_density_ratio);
    summary.write(&dir)?;
    bail!(
        "{}: interrupted by {what} at t = {:.4e} s (step {}); the checkpoint holds that state: \
         continue with `splat run --resume {}`",
        run.scene_file,
        sim.time(),
        sim.step_count(),
        dir.display()
    )
}

/// What a run writes into its folder (files and folders), removed from the folder of an earlier
/// run before a fresh one starts there.
const SPH_OUTPUTS: &[&str] = &[
    "checkpoint.h5",
    "fields.h5",
    "fields.h5.part",
    "fields.xdmf",
    "fields_last.xdmf",
    "summary.json",
    "timeseries.csv",
    "probes.csv",
    crate::output::probes::STATE_FILE,
    "tracers.csv",
    "figures",
];

/// The end of a run (completed or failed): the final sample in every output, the checkpoint of
/// a completed run, `summary.json`, the figures and the printed summary; an error when the run
/// failed.
fn finish(
    mut run: Run,
    sim: &Simulation,
    wall: f64,
    threads: usize,
    failed: Option<String>,
    a: &Args,
) -> Result<()> {
    let (sc, dir, scene_file) = (run.sc, run.dir.clone(), run.scene_file.clone());
    // Keep everything written so far; record the final state in every output.
    run.sample(sim, true)?;
    run.ts.write(&dir)?;
    if let Some(p) = &run.probes {
        p.write(&dir)?;
    }
    if failed.is_none() {
        run.checkpoint(sim, wall)?;
    }
    run.process.write(&dir)?;
    let mut summary = make_summary(sc, sim, &run, wall, threads, failed.clone());
    summary.process = run.process.summary(sc, &run.ts);
    summary.process_scaling = run.scaling.clone();
    summary.min_dt_s = run.rs.min_dt.is_finite().then_some(run.rs.min_dt);
    summary.max_density_ratio = run
        .rs
        .max_density_ratio
        .is_finite()
        .then_some(run.rs.max_density_ratio);
    summary.write(&dir)?;
    if let Some(w) = summary.process.as_ref().and_then(|p| p.warning.as_ref()) {
        eprintln!("splat: warning: {w}");
    }
    if let Some(w) = status_warning(&summary, sc) {
        eprintln!("splat: warning: {w}");
    }
    let Run {
        fields,
        impact,
        process: recorder,
        ..
    } = run;
    fields.finish()?;
    let mut fig_note = String::new();
    if sc.output.figures {
        match draw_figures(sc, sim, &summary, &dir, &impact) {
            Ok(()) => fig_note = format!(" figures/ ({})", dir.join("figures").display()),
            Err(e) => fig_note = format!(" (figures failed: {e:#})"),
        }
        let drawn = TimeSeries::read(&dir)
            .and_then(|ts| crate::output::process::draw(&dir, sc, &ts, &recorder));
        if let Err(e) = drawn {
            fig_note.push_str(&format!(" (process figures failed: {e:#})"));
        }
    }
    if !a.quiet || failed.is_some() {
        print_summary(&summary, &dir, &fig_note);
        crate::output::process::print(&summary);
    }
    if let Some(e) = failed {
        bail!(
            "{}: the run failed: {e}; outputs up to that point are in {}",
            scene_file,
            dir.display()
        );
    }
    Ok(())
}

/// The warning printed at the end of a run that did not fail but is not `completed` (its exit
/// code stays 0: the outputs are complete; `summary.json` has the status).
fn status_warning(s: &Summary, sc: &SphScene) -> Option<String> {
    match s.status {
        RunStatus::MaxSteps => Some(format!(
            "status max_steps: the run stopped at solver.max_steps = {} (t = {:.4e} s) before \
             solver.end_time = {:.4e} s",
            s.steps, s.time_s, sc.end_time
        )),
        RunStatus::EnergyToleranceExceeded => Some(format!(
            "status energy_tolerance_exceeded: the largest energy balance error {:.3} % exceeds \
             solver.energy_tolerance = {} %; reduce the time step (solver.cfl, \
             solver.contact.step_factor) or the contact stiffness",
            100.0 * s.energy.max_abs_total_error,
            100.0 * sc.energy_tolerance
        )),
        _ => None,
    }
}

/// Energy error of state `e` against the initial total `e0` (J), relative to the energy scale
/// max(|E0|, KE + |IE| + |W_ext|): E0 for an impact, the energy the tool has put in for a scene
/// that starts at rest (FSSW), where E0 is 0. None while that scale is 0.
fn energy_error(e: &sph::Energies, e0: f64) -> Option<f64> {
    timeseries::energy_error(e, e0)
}

fn make_summary(
    sc: &SphScene,
    sim: &Simulation,
    run: &Run,
    wall: f64,
    threads: usize,
    error: Option<String>,
) -> Summary {
    let e = sim.energies();
    let e0 = run.rs.initial_energy;
    let vert = sc.vertical();
    let stats = sim.body_stats();
    let mut bodies = BTreeMap::new();
    for (k, b) in stats.iter().enumerate() {
        let r0 = run.rs.initial_radius[k];
        let h0 = run.rs.initial_height[k];
        let v0 = sc.bodies[k].velocity[vert];
        let moving = v0 != 0.0;
        let gap = sim.gap_to_others(k as u32);
        let v = b.com_velocity[vert];
        // a body held by an open cohesive bond is not separated from what it is bonded to
        let separated = !sim.bonded_to_others(k as u32) && gap.is_none_or(|g| g > 0.0);
        let verdict = moving.then(|| Verdict::judge(separated, v, v0));
        let crater = if moving {
            None
        } else {
            run.impact.crater_depth(sim.particles(), k)
        };
        let hgt = height(b, vert);
        let ik = run.impact.bodies.iter().position(|x| x.index == k);
        let jetting = ik.and_then(|i| run.impact.metrics(sim.particles(), i));
        let hist = ik
            .map(|_| impact::body_history(&run.ts, &b.name))
            .unwrap_or_default();
        let speed = ik.map_or(0.0, |i| run.impact.bodies[i].speed);
        bodies.insert(
            b.name.clone(),
            BodySummary {
                particles: b.particles,
                mass_kg: b.mass,
                centre_m: b.com.into(),
                velocity_m_s: b.com_velocity.into(),
                extent_min_m: b.bbox_min.into(),
                extent_max_m: b.bbox_max.into(),
                max_radius_m: b.max_radius,
                flattening_ratio: if r0 > 0.0 { b.max_radius / r0 } else { 1.0 },
                height_ratio: if h0 > 0.0 { height(b, vert) / h0 } else { 1.0 },
                max_plastic_strain: b.max_eps_p,
                max_temperature_k: b.max_temp,
                mean_temperature_k: b.mean_temp,
                displacement_m: b.com[vert] - run.rs.initial_centre[k],
                impact_velocity_m_s: v0,
                verdict,
                coefficient_of_restitution: moving.then(|| -v / v0),
                gap_m: gap,
                elastic_energy_j: b.elastic_energy,
                elastic_energy_deviatoric_j: b.elastic_energy_deviatoric,
                kinetic_j: b.kinetic,
                internal_j: b.internal,
                ke_ie_ratio: (b.internal > 0.0).then(|| b.kinetic / b.internal),
                splat_diameter_m: 2.0 * b.max_radius,
                splat_height_m: hgt,
                diameter_height_ratio: if hgt > 0.0 {
                    2.0 * b.max_radius / hgt
                } else {
                    0.0
                },
                crater_depth_m: crater,
                peak_von_mises_pa: run
                    .ts
                    .body_series(&timeseries::BODY_MAX_VON_MISES, &b.name)
                    .map_or(b.max_von_mises, |v| {
                        v.into_iter().fold(b.max_von_mises, f64::max)
                    }),
                jetting,
                plastic_strain_jump_time_s: hist.jump.map(|j| j.time_s),
                plastic_strain_jump: hist.jump.map(|j| j.jump),
                first_contact_time_s: hist.first_contact_s,
                peak_jet_extent_m: hist.peak_jet_extent_m,
                peak_radial_velocity_m_s: hist.peak_radial_velocity_m_s,
                peak_radial_velocity_per_v0: hist
                    .peak_radial_velocity_m_s
                    .filter(|_| speed > 0.0)
                    .map(|v| v / speed),
                peak_jet_mass_fraction: hist.peak_jet_mass_fraction,
            },
        );
    }
    Summary {
        scene: sc.name.clone(),
        description: sc.description.clone(),
        status: if error.is_some() {
            RunStatus::Failed
        } else {
            RunStatus::of_finished_run(
                sim.time(),
                sc.end_time,
                run.rs.max_abs_energy_error,
                sc.energy_tolerance,
            )
        },
        error,
        dim: sc.dim,
        particles: sim.particles().len(),
        steps: sim.step_count(),
        time_s: sim.time(),
        wall_seconds: wall,
        threads,
        resumed: run.resumed,
        energy: EnergySummary {
            initial_total_j: e0,
            final_kinetic_j: e.kinetic,
            final_internal_j: e.internal,
            final_plastic_work_j: e.plastic_work,
            final_contact_j: e.contact,
            final_cohesive_j: e.cohesive,
            cohesive_pairs_active: sim.cohesive_pair_counts().0,
            cohesive_pairs_released: sim.cohesive_pair_counts().1,
            final_total_j: e.total,
            total_error: energy_error(&e, e0).unwrap_or(0.0),
            max_abs_total_error: run.rs.max_abs_energy_error,
            final_elastic_deviatoric_j: e.elastic_deviatoric,
            final_elastic_volumetric_j: e.elastic_volumetric,
            final_plastic_heat_j: e.plastic_heat,
            final_cold_work_j: e.cold_work,
            final_viscous_heat_j: e.viscous_heat,
            final_other_heat_j: e.other_heat,
            final_external_j: e.external,
            viscous_fraction_of_dissipation: e.viscous_fraction_of_dissipation(),
            energy_tolerance: Some(sc.energy_tolerance),
            contact_damping_heat_j: e.contact_damping_heat,
        },
        min_dt_s: None,
        max_density_ratio: None,
        bodies,
        process: None,
        process_scaling: None,
    }
}

fn print_summary(s: &Summary, dir: &Path, figs: &str) {
    let (tf, tu) = figures::time_unit(s.time_s);
    println!(
        "splat run {}: {} — {} particles, {} steps to t = {:.2} {tu} in {:.1} s wall on {} thread{}",
        s.scene,
        s.status,
        s.particles,
        s.steps,
        s.time_s * tf,
        s.wall_seconds,
        s.threads,
        if s.threads == 1 { "" } else { "s" }
    );
    if let Some(e) = &s.error {
        println!("  error: {e}");
    }
    for (name, b) in &s.bodies {
        println!(
            "  {name:<12} max plastic strain {:.3}, max temperature {:.0} K (mean {:.0} K), flattening ratio {:.3}, mass-centre velocity {:.1} m/s",
            b.max_plastic_strain,
            b.max_temperature_k,
            b.mean_temperature_k,
            b.flattening_ratio,
            b.velocity_m_s[s.dim - 1],
        );
        if let (Some(v), Some(e)) = (&b.verdict, b.coefficient_of_restitution) {
            println!(
                "  {:<12} {v}: coefficient of restitution {e:.3}, diameter/height {:.3}, elastic energy {:.3e} J",
                "", b.diameter_height_ratio, b.elastic_energy_j
            );
        }
        if let Some(c) = b.crater_depth_m {
            println!("  {:<12} crater depth {:.3} µm", "", c * 1e6);
        }
    }
    println!(
        "  total energy error {:+.3} % (largest {:.3} %); kinetic {:.3e} J -> {:.3e} J, plastic work {:.3e} J",
        100.0 * s.energy.total_error,
        100.0 * s.energy.max_abs_total_error,
        s.energy.initial_total_j,
        s.energy.final_kinetic_j,
        s.energy.final_plastic_work_j
    );
    let en = &s.energy;
    println!(
        "  energy partition: elastic {:.3e} J (deviatoric {:.3e}, volumetric {:.3e}), cold work {:.3e} J, heat: plastic {:.3e} J, viscous {:.3e} J, other {:.3e} J; viscous share of dissipation {}",
        en.final_elastic_deviatoric_j + en.final_elastic_volumetric_j,
        en.final_elastic_deviatoric_j,
        en.final_elastic_volumetric_j,
        en.final_cold_work_j,
        en.final_plastic_heat_j,
        en.final_viscous_heat_j,
        en.final_other_heat_j,
        en.viscous_fraction_of_dissipation
            .map_or("-".to_string(), |f| format!("{:.1} %", 100.0 * f)),
    );
    if s.energy.contact_damping_heat_j != 0.0 {
        println!(
            "  contact damping heat {:.3e} J (inside the internal energy)",
            s.energy.contact_damping_heat_j
        );
    }
    println!(
        "  outputs in {}: summary.json timeseries.csv fields.xdmf (+ fields.h5) checkpoint.h5{figs}",
        dir.display()
    );
}

fn draw_figures(
    sc: &SphScene,
    sim: &Simulation,
    s: &Summary,
    dir: &Path,
    imp: &ImpactDiagnostics,
) -> Result<()> {
    let fd = dir.join("figures");
    std::fs::create_dir_all(&fd)?;
    let p = sim.particles();
    let dx = sc.config.dx;
    let dim = sc.dim;
    let sym: Vec<usize> = sc.config.symmetry.iter().map(|q| q.axis.index()).collect();
    // In 3D: the x-z section through the impact axis, i.e. particles within dx of y = 0 (one
    // layer beside a y symmetry plane, both layers otherwise); mirrored across x = 0 when x is a
    // symmetry plane. In 2D: all particles, mirrored likewise.
    let (ax, ay) = if dim == 3 { (0usize, 2usize) } else { (0, 1) };
    let mut sel = Vec::new();
    for i in 0..p.len() {
        if dim == 3 {
            let y = p.x[i].y;
            let inside = if sym.contains(&1) {
                y < dx
            } else {
                y.abs() < dx
            };
            if !inside {
                continue;
            }
        }
        sel.push(i);
    }
    let (tf, tunit) = figures::time_unit(sim.time());
    let t_now = format!("{:.1} {tunit}", sim.time() * tf);
    let draw = |file: &str, title: &str, label: &str, val: &dyn Fn(usize) -> f64, cm| {
        let mut pts = Vec::new();
        for &i in &sel {
            let (x, y, v) = (p.x[i][ax], p.x[i][ay], val(i));
            pts.push(SectionPoint { x, y, value: v });
            if sym.contains(&ax) {
                pts.push(SectionPoint { x: -x, y, value: v });
            }
        }
        figures::cross_section(
            &fd.join(file),
            &pts,
            dx,
            if dim == 3 { ("x", "z") } else { ("x", "y") },
            title,
            label,
            cm,
            None,
        )
    };
    draw(
        "section_plastic_strain.png",
        &format!("{}: effective plastic strain at t = {t_now}", sc.name),
        "effective plastic strain",
        &|i| p.eps_p[i],
        VIRIDIS,
    )?;
    draw(
        "section_temperature.png",
        &format!("{}: temperature at t = {t_now}", sc.name),
        "temperature (K)",
        &|i| p.temp[i],
        INFERNO,
    )?;
    // Histories from the time series (read back from the CSV so figures show the file).
    let ts = TimeSeries::read(dir)?;
    let col = |c: &timeseries::SystemColumn| ts.series(c).unwrap_or_default();
    let t = col(&timeseries::TIME);
    let energies = [
        ("kinetic", &timeseries::KINETIC),
        ("internal", &timeseries::INTERNAL),
        ("plastic work", &timeseries::PLASTIC_WORK),
        ("contact", &timeseries::CONTACT),
        ("total", &timeseries::TOTAL),
    ];
    let emax = energies
        .iter()
        .flat_map(|(_, c)| col(c))
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let (f, pre) = figures::si_prefix(emax);
    let quarter = match sym.len() {
        0 => "",
        1 => " (modelled half)",
        _ => " (modelled quarter)",
    };
    let series: Vec<(&str, Vec<f64>)> = energies
        .iter()
        .map(|(name, c)| (*name, col(c).iter().map(|x| x * f).collect()))
        .collect();
    figures::history(
        &fd.join("energy.png"),
        &t,
        &series,
        &format!(
            "{}: energies{quarter}, total error {:+.2} %",
            s.scene,
            100.0 * s.energy.total_error
        ),
        &format!(
            "energy ({pre}{}{})",
            timeseries::TOTAL.unit,
            if dim == 2 { "/m" } else { "" }
        ),
    )?;
    // The partition of the total energy (docs/sph.md#energy-partition), stacked: the bands sum
    // to total + external work.
    let p = style::PALETTE;
    let sum2 = |a: &timeseries::SystemColumn, b: &timeseries::SystemColumn| -> Vec<f64> {
        col(a).iter().zip(col(b)).map(|(x, y)| x + y).collect()
    };
    let raw: [(&str, RGBColor, Vec<f64>); 8] = [
        ("kinetic", p[0], col(&timeseries::KINETIC)),
        (
            "elastic, deviatoric",
            p[1],
            col(&timeseries::ELASTIC_DEVIATORIC),
        ),
        (
            "elastic, volumetric",
            p[2],
            col(&timeseries::ELASTIC_VOLUMETRIC),
        ),
        ("cold work", p[7], col(&timeseries::COLD_WORK)),
        ("plastic heat", p[4], col(&timeseries::PLASTIC_HEAT)),
        ("viscous heat", p[5], col(&timeseries::VISCOUS_HEAT)),
        ("other heat", p[6], col(&timeseries::OTHER_HEAT)),
        (
            "contact + cohesive",
            style::SAMPLE_GREY,
            sum2(&timeseries::CONTACT, &timeseries::COHESIVE),
        ),
    ];
    let total = col(&timeseries::TOTAL);
    let pmax = (0..t.len())
        .map(|k| {
            raw.iter()
                .map(|b| b.2.get(k).copied().unwrap_or(0.0))
                .sum::<f64>()
                .abs()
        })
        .chain(total.iter().map(|x| x.abs()))
        .filter(|x| x.is_finite())
        .fold(0.0f64, f64::max);
    let (f, pre) = figures::si_prefix(pmax);
    let bands: Vec<(&str, RGBColor, Vec<f64>)> = raw
        .into_iter()
        .map(|(n, c, v)| (n, c, v.iter().map(|x| x * f).collect()))
        .collect();
    let total: Vec<f64> = total.iter().map(|x| x * f).collect();
    let share = s
        .energy
        .viscous_fraction_of_dissipation
        .map_or(String::new(), |v| {
            format!(", viscous {:.0} % of dissipation", 100.0 * v)
        });
    figures::stacked_history(
        &fd.join("energy_partition.png"),
        &t,
        &bands,
        ("total (bands − external work)", &total),
        &format!("{}: energy partition{quarter}{share}", s.scene),
        &format!(
            "energy ({pre}{}{})",
            timeseries::TOTAL.unit,
            if dim == 2 { "/m" } else { "" }
        ),
    )?;
    impact::draw_histories(&fd, &s.scene, &ts, imp, &sc.body_names())?;
    Ok(())
}
