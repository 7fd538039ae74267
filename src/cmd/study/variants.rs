//! The variant runner shared by `splat sweep`, `critical-velocity`, `stress` and `convergence`:
//! a scene file plus, per variant, a list of `--set KEY=VALUE` overrides (the mechanism of
//! `splat run --set`, see `cases/README.md`). Each variant runs as its own `splat run` process in
//! its own output folder, so a blow-up (or even a crash) of one variant is recorded with where and
//! why it failed and the study goes on.
//!
//! - **Reuse**: a variant folder holds `variant.json` (the scene text and the overrides it was run
//!   with); when that matches and the folder holds a `summary.json`, the finished run (completed or
//!   failed: the solver is deterministic) is reused instead of run again. Files the scene refers to
//!   (e.g. a cohesive parameter file) are not part of the comparison: delete the folder after
//!   changing them.
//! - **Parallel**: the cores are split: J variants run at once, each with a rayon pool of
//!   cores/J threads (`--jobs`, `--threads`). Results do not depend on this: the solver's
//!   reductions are thread-count independent.
//! - **Values**: [`parse_axis`] turns a range (`200..1000/50`, units optional, or the quoted form
//!   `"200 m/s".."1000 m/s"/"50 m/s"`) or a list (`0.2,0.3,0.4`) into the per-variant overrides;
//!   a scalar value for a vector key such as `body.particle.velocity` is the speed along the
//!   impact axis (the sign of the scene's component kept), `KEY[i]=...` sets one component.

use crate::cmd::values::{fmt_num, split_number, split_top};
use crate::output::summary::{BodySummary, RunStatus, Summary};
use crate::scene::{self, sph::SphScene};
use anyhow::{anyhow, bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Options shared by every study command (flattened into their clap arguments).
#[derive(clap::Args, Debug, Clone)]
pub struct RunnerArgs {
    /// Variants run at once (default: as many as cores, at most the number of variants).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Threads of each variant's rayon pool (default: cores / jobs, at least 1).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run every variant again even when its folder holds a finished run of the same scene
    /// and overrides.
    #[arg(long)]
    pub no_reuse: bool,
    /// Keep each run's figures (by default the runner adds --set output.figures=false).
    #[arg(long)]
    pub figures: bool,
    /// No per-variant progress lines.
    #[arg(long)]
    pub quiet: bool,
}

/// One variant of a scene: a label (for tables and folder names) and its overrides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variant {
    pub label: String,
    /// `KEY.PATH=VALUE` overrides, applied in order (VALUE in TOML syntax).
    pub overrides: Vec<String>,
}

/// What became of one variant.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunRecord {
    pub index: usize,
    pub label: String,
    pub overrides: Vec<String>,
    /// Output folder of the run.
    pub dir: PathBuf,
    /// Completed, energy_tolerance_exceeded (reached the end with a larger energy error than
    /// `solver.energy_tolerance`), max_steps (cut by `solver.max_steps`), failed (the run
    /// stopped: blow-up, particle out of the domain, ...) or error (no summary: the scene was
    /// rejected or the process died).
    pub status: RunStatus,
    /// Why it failed, with where (simulated time, step, particle) for a blow-up.
    pub error: Option<String>,
    /// Simulated time reached (s).
    pub time_s: Option<f64>,
    /// Steps taken.
    pub steps: Option<u64>,
    /// Particles.
    pub particles: Option<usize>,
    /// Wall time of the run itself (s, from its summary; of the original run when reused).
    pub wall_s: Option<f64>,
    /// Threads the run used.
    pub threads: Option<usize>,
    /// True when a finished run was reused.
    pub reused: bool,
    /// The run's `summary.json`, when it wrote one.
    #[serde(skip)]
    pub summary: Option<Summary>,
}

impl RunRecord {
    /// Completed: reached its end time within the energy tolerance.
    pub fn completed(&self) -> bool {
        self.status == RunStatus::Completed
    }
    /// Reached its end time, within the energy tolerance or not (`RunStatus::reached_end`):
    /// what the sweep, convergence and critical-velocity studies take results from, with the
    /// status shown beside them.
    pub fn reached_end(&self) -> bool {
        self.status.reached_end()
    }
    /// Summary of body `name`, if present.
    pub fn body(&self, name: &str) -> Option<&BodySummary> {
        self.summary.as_ref()?.bodies.get(name)
    }
    /// The largest total-energy error over the run (`energy.max_abs_total_error`).
    pub fn energy_error(&self) -> Option<f64> {
        finite(self.summary.as_ref()?.energy.max_abs_total_error)
    }
    /// The largest density ratio ρ/ρ0 over the run.
    pub fn max_density_ratio(&self) -> Option<f64> {
        self.summary.as_ref()?.max_density_ratio.and_then(finite)
    }
    /// The smallest time step of the run (s).
    pub fn min_dt_s(&self) -> Option<f64> {
        self.summary.as_ref()?.min_dt_s.and_then(finite)
    }
}

/// `x` when it is finite (what JSON can hold), else None.
pub fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// What `variant.json` records about a run in a folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct VariantFile {
    scene_file: String,
    scene_text: String,
    overrides: Vec<String>,
}

/// The runner: scene, output root and the split of the cores.
pub struct Runner {
    pub scene: PathBuf,
    pub scene_text: String,
    pub out: PathBuf,
    pub jobs: usize,
    pub threads: usize,
    pub reuse: bool,
    /// Overrides appended to every variant (output settings, not physics).
    pub extra: Vec<String>,
    pub quiet: bool,
}

/// Available cores.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

impl Runner {
    /// Set up a runner for `scene`, writing variant folders under `out/runs/`. `max_parallel` is
    /// the largest useful number of variants at once (e.g. the number of variants).
    pub fn new(scene: &Path, out: &Path, a: &RunnerArgs, max_parallel: usize) -> Result<Runner> {
        let scene_text = std::fs::read_to_string(scene)
            .with_context(|| format!("reading {}", scene.display()))?;
        let c = cores();
        let max_jobs = crate::cmd::MAX_THREADS_PER_CORE * c;
        let jobs = match a.jobs {
            Some(j) if j == 0 || j > max_jobs => bail!(
                "--jobs: expected 1 to {max_jobs} ({} per core on this machine's {c} cores), got {j}",
                crate::cmd::MAX_THREADS_PER_CORE
            ),
            Some(j) => j,
            None => c.min(max_parallel.max(1)),
        };
        crate::cmd::check_threads(a.threads)?;
        let threads = a.threads.unwrap_or((c / jobs).max(1));
        let mut extra = Vec::new();
        if !a.figures {
            extra.push("output.figures=false".to_string());
        }
        Ok(Runner {
            scene: scene.to_path_buf(),
            scene_text,
            out: out.to_path_buf(),
            jobs,
            threads,
            reuse: !a.no_reuse,
            extra,
            quiet: a.quiet,
        })
    }

    /// Check that every variant gives a valid scene (so a misspelt key stops the study before
    /// anything runs, naming the key).
    pub fn check(&self, variants: &[Variant]) -> Result<()> {
        let label = self.scene.display().to_string();
        for v in variants {
            let t = effective_table(&label, &self.scene_text, &v.overrides)?;
            SphScene::from_table(&label, &t).map_err(|e| anyhow!("variant {}: {e}", v.label))?;
        }
        Ok(())
    }

    /// Folder of a variant: a readable slug of its overrides plus a hash of them.
    pub fn dir_of(&self, v: &Variant) -> PathBuf {
        let all = v.overrides.join(" ");
        let mut slug: String = all
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        while slug.contains("__") {
            slug = slug.replace("__", "_");
        }
        let slug: String = slug.trim_matches('_').chars().take(60).collect();
        let slug = if slug.is_empty() { "base".into() } else { slug };
        self.out
            .join("runs")
            .join(format!("{slug}-{:08x}", fnv1a(all.as_bytes()) as u32))
    }

    /// Run all variants (reusing finished ones), `jobs` at a time; records in variant order.
    pub fn run(&self, variants: &[Variant]) -> Result<Vec<RunRecord>> {
        // one study per folder (each variant's own run locks its folder as well)
        let _lock = crate::output::lock::lock(&self.out)?;
        std::fs::create_dir_all(self.out.join("runs"))
            .with_context(|| format!("creating {}", self.out.join("runs").display()))?;
        crate::cmd::signals::install()?;
        let next = AtomicUsize::new(0);
        let done = AtomicUsize::new(0);
        let records: Mutex<Vec<Option<RunRecord>>> = Mutex::new(vec![None; variants.len()]);
        let n = variants.len();
        std::thread::scope(|s| {
            for _ in 0..self.jobs.min(n.max(1)) {
                s.spawn(|| loop {
                    if crate::cmd::signals::received().is_some() {
                        break;
                    }
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= n {
                        break;
                    }
                    let r = self.run_one(i, &variants[i]);
                    let k = done.fetch_add(1, Ordering::SeqCst) + 1;
                    if !self.quiet {
                        eprintln!(
                            "[{k}/{n}] {}: {}{}{}",
                            r.label,
                            r.status,
                            r.wall_s.map_or(String::new(), |w| format!(" ({w:.1} s)")),
                            if r.reused { ", reused" } else { "" }
                        );
                        if let Some(e) = &r.error {
                            eprintln!("        {e}");
                        }
                    }
                    records.lock().expect("records lock")[i] = Some(r);
                });
            }
        });
        let records = records.into_inner().expect("records lock");
        if let Some(sig) = crate::cmd::signals::received() {
            let finished = records
                .iter()
                .flatten()
                .filter(|r| r.status != RunStatus::Interrupted && r.status != RunStatus::Error)
                .count();
            bail!(
                "{}: interrupted by {}: {finished} of {n} runs finished, the running ones stopped \
                 with a checkpoint; the same command continues (finished runs are reused, \
                 interrupted ones resumed)",
                self.scene.display(),
                crate::cmd::signals::name(sig)
            );
        }
        Ok(records
            .into_iter()
            .map(|r| r.expect("every variant ran"))
            .collect())
    }

    fn run_one(&self, index: usize, v: &Variant) -> RunRecord {
        let dir = self.dir_of(v);
        let mut overrides = v.overrides.clone();
        overrides.extend(self.extra.iter().cloned());
        let vf = VariantFile {
            scene_file: self.scene.display().to_string(),
            scene_text: self.scene_text.clone(),
            overrides: overrides.clone(),
        };
        let mut rec = RunRecord {
            index,
            label: v.label.clone(),
            overrides: v.overrides.clone(),
            dir: dir.clone(),
            status: RunStatus::Error,
            error: None,
            time_s: None,
            steps: None,
            particles: None,
            wall_s: None,
            threads: None,
            reused: false,
            summary: None,
        };
        if self.reuse {
            if let Some(s) = finished(&dir, &vf) {
                rec.reused = true;
                fill(&mut rec, s);
                return rec;
            }
        }
        // a run of this variant stopped by a signal continues from its checkpoint
        let resume = self.reuse && interrupted(&dir, &vf);
        if let Err(e) = self.launch(&dir, &vf, resume) {
            rec.error = Some(format!("{e:#}"));
            return rec;
        }
        match read_summary(&dir) {
            Ok(Some(s)) => fill(&mut rec, s),
            Err(e) => rec.error = Some(format!("{e:#}")),
            Ok(None) => {
                let log = std::fs::read_to_string(dir.join("run.log")).unwrap_or_default();
                let last = log
                    .lines()
                    .rev()
                    .find(|l| !l.trim().is_empty())
                    .unwrap_or("no output")
                    .trim()
                    .to_string();
                rec.error = Some(format!("no summary.json; the run said: {last}"));
            }
        }
        rec
    }

    fn launch(&self, dir: &Path, vf: &VariantFile, resume: bool) -> Result<()> {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        // A summary without a matching variant.json must never be taken for this run's.
        let _ = std::fs::remove_file(dir.join("summary.json"));
        let text = serde_json::to_string_pretty(vf)? + "\n";
        crate::output::write_atomic(&dir.join("variant.json"), text.as_bytes())?;
        let log = std::fs::File::create(dir.join("run.log"))
            .with_context(|| format!("creating {}", dir.join("run.log").display()))?;
        let exe = std::env::current_exe().context("locating the splat executable")?;
        let mut c = Command::new(exe);
        if resume {
            c.arg("run").arg("--resume").arg(dir);
        } else {
            c.arg("run").arg(&self.scene).arg("--out").arg(dir);
            for o in &vf.overrides {
                c.arg("--set").arg(o);
            }
        }
        c.arg("--quiet")
            .arg("--threads")
            .arg(self.threads.to_string());
        c.stdout(log.try_clone()?).stderr(log).stdin(Stdio::null());
        // its own process group: a Ctrl-C at the terminal reaches the study, which forwards one
        // SIGTERM (a second signal would end the child before its checkpoint)
        std::os::unix::process::CommandExt::process_group(&mut c, 0);
        let mut child = c.spawn().context("starting splat run")?;
        let mut forwarded = false;
        loop {
            if child.try_wait().context("waiting for splat run")?.is_some() {
                return Ok(());
            }
            if !forwarded && crate::cmd::signals::received().is_some() {
                crate::cmd::signals::terminate(child.id());
                forwarded = true;
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
    }
}

/// The summary of a finished run in `dir` made from the same scene text and overrides.
fn finished(dir: &Path, vf: &VariantFile) -> Option<Summary> {
    let text = std::fs::read_to_string(dir.join("variant.json")).ok()?;
    let old: VariantFile = serde_json::from_str(&text).ok()?;
    if old.scene_text != vf.scene_text || old.overrides != vf.overrides {
        return None;
    }
    // an interrupted run is not finished: it is resumed from its checkpoint
    read_summary(dir)
        .ok()
        .flatten()
        .filter(|s| s.status != RunStatus::Interrupted)
}

/// Whether `dir` holds a run of the same scene text and overrides that a signal interrupted
/// (status `interrupted`, with its checkpoint).
fn interrupted(dir: &Path, vf: &VariantFile) -> bool {
    let same = std::fs::read_to_string(dir.join("variant.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<VariantFile>(&t).ok())
        .is_some_and(|old| old.scene_text == vf.scene_text && old.overrides == vf.overrides);
    same && dir.join("checkpoint.h5").exists()
        && read_summary(dir)
            .ok()
            .flatten()
            .is_some_and(|s| s.status == RunStatus::Interrupted)
}

/// The run's `summary.json`; None when there is none, an error when it does not read.
fn read_summary(dir: &Path) -> Result<Option<Summary>> {
    if !dir.join("summary.json").exists() {
        return Ok(None);
    }
    Summary::read(dir).map(Some)
}

fn fill(rec: &mut RunRecord, s: Summary) {
    rec.status = s.status;
    rec.error = s.error.clone();
    rec.time_s = finite(s.time_s);
    rec.steps = Some(s.steps);
    rec.particles = Some(s.particles);
    rec.wall_s = finite(s.wall_seconds);
    rec.threads = Some(s.threads);
    rec.summary = Some(s);
}

/// 64-bit FNV-1a hash (stable across platforms and releases, for folder names).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100_0000_01b3);
    }
    h
}

/// The scene table with `overrides` applied.
pub fn effective_table(label: &str, text: &str, overrides: &[String]) -> Result<toml::Table> {
    let mut t = scene::parse_toml(label, text)?;
    scene::apply_overrides(label, &mut t, overrides)?;
    Ok(t)
}

/// Largest ρ/ρ0 over the particles (a max: independent of the order of reduction).
pub fn density_ratio(sim: &sph::Simulation) -> f64 {
    use rayon::prelude::*;
    let p = sim.particles();
    let mats = sim.materials();
    p.rho
        .par_iter()
        .zip(p.material.par_iter())
        .map(|(r, m)| r / mats[*m as usize].rho0)
        .reduce(|| f64::NEG_INFINITY, f64::max)
}

// ------------------------------------------------------------------ values, ranges and lists

/// One value of a varied key.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisPoint {
    /// The number in the axis unit (NaN for a non-numeric TOML value).
    pub value: f64,
    /// As shown in labels, e.g. `600 m/s`.
    pub text: String,
    /// The override that sets it.
    pub set: String,
}

/// A varied key and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The key as written (`body.particle.velocity`, `body.particle.velocity[2]`).
    pub key: String,
    /// Unit of the values ("" for plain numbers).
    pub unit: String,
    pub points: Vec<AxisPoint>,
}

impl Axis {
    /// Column name, e.g. `body.particle.velocity (m/s)`.
    pub fn column(&self) -> String {
        if self.unit.is_empty() {
            self.key.clone()
        } else {
            format!("{} ({})", self.key, self.unit)
        }
    }
}

/// Scale factor of `unit` to SI ("" → 1), and its dimension text.
fn unit_scale(unit: &str) -> Result<f64> {
    if unit.is_empty() {
        return Ok(1.0);
    }
    if unit == "degC" || unit == "°C" {
        bail!("degC cannot be used in a range; give temperatures in K");
    }
    let (f, _) = crate::scene::units::parse_unit(unit).map_err(|e| anyhow!("unit {unit}: {e}"))?;
    Ok(f)
}

fn same_dimension(a: &str, b: &str) -> bool {
    if a.is_empty() || b.is_empty() {
        return a.is_empty() && b.is_empty();
    }
    match (
        crate::scene::units::parse_unit(a),
        crate::scene::units::parse_unit(b),
    ) {
        (Ok((_, da)), Ok((_, db))) => da == db,
        _ => false,
    }
}

/// True when a `--set` value asks for several values: a range `A..B/STEP` (outside quotes) or a
/// list with a top-level comma.
pub fn is_multi(value: &str) -> bool {
    let mut quote = false;
    let b: Vec<char> = value.chars().collect();
    for i in 0..b.len() {
        if b[i] == '"' {
            quote = !quote;
        }
        if !quote && b[i] == '.' && i + 1 < b.len() && b[i + 1] == '.' {
            return true;
        }
    }
    split_top(value).len() > 1
}

/// Numbers of a range `A..B/STEP` with a unit: endpoints and step in one unit (the quoted form
/// `"200 m/s".."1000 m/s"/"50 m/s"` may give each its own unit of the same dimension; the values
/// are then expressed in A's unit). Returns (values, unit); `unit` is empty when none was given.
pub fn parse_range(spec: &str) -> Result<(Vec<f64>, String)> {
    let spec = spec.trim();
    let bad = || {
        anyhow!(
            "expected a range A..B/STEP [UNIT] (e.g. 200..1000/50 m/s, or \"200 m/s\"..\"1000 m/s\"/\"50 m/s\"), got `{spec}`"
        )
    };
    let (a, b, step, unit) = if spec.starts_with('"') {
        let parts: Vec<&str> = spec.split('"').collect();
        // ["", A, "..", B, "/", STEP, ""]
        if parts.len() != 7 || parts[2].trim() != ".." || parts[4].trim() != "/" {
            return Err(bad());
        }
        let q = |t: &str| -> Result<(f64, String)> {
            let (v, u) = split_number(t).ok_or_else(bad)?;
            Ok((v, u.to_string()))
        };
        let (a, ua) = q(parts[1])?;
        let (b, ub) = q(parts[3])?;
        let (s, us) = q(parts[5])?;
        if !same_dimension(&ua, &ub) || !same_dimension(&ua, &us) {
            bail!("range `{spec}`: the two ends and the step need units of the same kind");
        }
        let fa = unit_scale(&ua)?;
        (a, b * unit_scale(&ub)? / fa, s * unit_scale(&us)? / fa, ua)
    } else {
        let (a, rest) = spec.split_once("..").ok_or_else(bad)?;
        let (b, su) = rest.split_once('/').ok_or_else(bad)?;
        let a: f64 = a.trim().parse().map_err(|_| bad())?;
        let b: f64 = b.trim().parse().map_err(|_| bad())?;
        let (s, u) = split_number(su).ok_or_else(bad)?;
        if !u.is_empty() {
            unit_scale(u)?;
        }
        (a, b, s, u.to_string())
    };
    if !(a.is_finite() && b.is_finite() && step.is_finite()) || step == 0.0 {
        bail!("range `{spec}`: the step must be a non-zero number");
    }
    let step = step.abs() * if b >= a { 1.0 } else { -1.0 };
    let n = ((b - a) / step + 1e-9).floor() as i64 + 1;
    if !(1..=10_000).contains(&n) {
        bail!("range `{spec}` gives {n} values (1 to 10000 allowed)");
    }
    Ok(((0..n).map(|k| a + k as f64 * step).collect(), unit))
}

/// The value at a dotted key path of a table (array elements with `[i]` on the last key).
fn lookup<'a>(t: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut cur = t;
    let keys: Vec<&str> = key.split('.').collect();
    for (i, k) in keys.iter().enumerate() {
        let v = cur.get(*k)?;
        if i + 1 == keys.len() {
            return Some(v);
        }
        cur = v.as_table()?;
    }
    None
}

/// Unit of a quantity string ("" for a bare number or a non-string).
fn unit_of(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => split_number(s).map_or(String::new(), |(_, u)| u.to_string()),
        _ => String::new(),
    }
}

/// TOML text of a number with a unit (a string) or without (a number).
fn toml_quantity(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        let s = fmt_num(v);
        if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
            s
        } else {
            format!("{s}.0")
        }
    } else {
        format!("\"{} {unit}\"", fmt_num(v))
    }
}

/// Parse one varied key `KEY=VALUES` (VALUES a range or a comma list) against the scene table
/// `t` (the scene with the fixed overrides applied; it gives the unit when none is written and the
/// other components of a vector). `dim` is the scene's dimension (impact axis = last coordinate).
pub fn parse_axis(spec: &str, t: &toml::Table) -> Result<Axis> {
    let (key, values) = spec
        .split_once('=')
        .ok_or_else(|| anyhow!("`{spec}`: expected KEY=VALUES"))?;
    let key = key.trim().to_string();
    let values = values.trim();
    // KEY[i]: one component of an array.
    let (base, index) = match key.strip_suffix(']').and_then(|k| k.split_once('[')) {
        Some((b, i)) => {
            let i: usize = i
                .trim()
                .parse()
                .map_err(|_| anyhow!("`{key}`: expected KEY[INDEX] with INDEX 0, 1 or 2"))?;
            (b.to_string(), Some(i))
        }
        None => (key.clone(), None),
    };
    let dim = t
        .get("solver")
        .and_then(|s| s.get("dim"))
        .and_then(|d| d.as_integer())
        .unwrap_or(3) as usize;
    let existing = lookup(t, &base);
    let array = existing.and_then(|v| v.as_array());
    // The element the value replaces (for its unit and, along the impact axis, its sign).
    let comp = match (array, index) {
        (Some(a), Some(i)) => Some(
            a.get(i)
                .ok_or_else(|| anyhow!("`{key}`: {base} has {} components", a.len()))?,
        ),
        (Some(a), None) => a.get(dim.saturating_sub(1)),
        (None, Some(_)) => bail!("`{key}`: {base} is not an array in the scene"),
        (None, None) => existing,
    };
    let scene_unit = comp.map(unit_of).unwrap_or_default();
    // The numbers (with the unit given, or the scene's).
    let (nums, unit, raw): (Vec<f64>, String, Vec<String>) = if is_range(values) {
        let (v, u) = parse_range(values).with_context(|| format!("`{spec}`"))?;
        let u = if u.is_empty() { scene_unit.clone() } else { u };
        (v, u, Vec::new())
    } else {
        let items: Vec<String> = split_top(values)
            .into_iter()
            .map(|s| s.trim().to_string())
            .collect();
        if items.iter().any(|s| s.is_empty()) {
            bail!("`{spec}`: empty value in the list");
        }
        // A trailing unit on the last item applies to bare numbers before it (`500,600 m/s`).
        let parsed: Vec<Option<(f64, String)>> = items
            .iter()
            .map(|s| {
                split_number(s.trim_matches('"'))
                    .filter(|(_, u)| u.is_empty() || unit_scale(u).is_ok())
                    .map(|(v, u)| (v, u.to_string()))
            })
            .collect();
        if parsed.iter().all(|p| p.is_some()) {
            let last_unit = parsed
                .iter()
                .rev()
                .flatten()
                .map(|p| p.1.clone())
                .find(|u| !u.is_empty());
            let unit = last_unit.unwrap_or(scene_unit.clone());
            let mut v = Vec::new();
            for (p, s) in parsed.iter().flatten().zip(&items) {
                let x = if p.1.is_empty() || p.1 == unit {
                    p.0
                } else if same_dimension(&p.1, &unit) {
                    p.0 * unit_scale(&p.1)? / unit_scale(&unit)?
                } else {
                    bail!("`{spec}`: `{s}` is not in units of {unit}")
                };
                v.push(x);
            }
            (v, unit, Vec::new())
        } else {
            (Vec::new(), String::new(), items)
        }
    };
    if !raw.is_empty() {
        // Non-numeric TOML values, passed through as written.
        let points = raw
            .into_iter()
            .map(|r| AxisPoint {
                value: f64::NAN,
                text: r.clone(),
                set: format!("{key}={r}"),
            })
            .collect();
        if index.is_some() {
            bail!("`{spec}`: KEY[INDEX] takes numbers");
        }
        return Ok(Axis {
            key,
            unit: String::new(),
            points,
        });
    }
    let mut points = Vec::new();
    for x in nums {
        let text = if unit.is_empty() {
            fmt_num(x)
        } else {
            format!("{} {unit}", fmt_num(x))
        };
        let set = match array {
            Some(a) => {
                let i = index.unwrap_or(dim.saturating_sub(1));
                // Without an index the value is the speed along the impact axis: the sign of the
                // scene's component (negative when it is zero: moving down onto the substrate).
                let x_set = if index.is_some() {
                    x
                } else {
                    let s = a.get(i).and_then(|c| match c {
                        toml::Value::String(s) => split_number(s).map(|p| p.0),
                        toml::Value::Float(f) => Some(*f),
                        toml::Value::Integer(k) => Some(*k as f64),
                        _ => None,
                    });
                    let sign = match s {
                        Some(s) if s > 0.0 => 1.0,
                        _ => -1.0,
                    };
                    sign * x.abs()
                };
                let comps: Vec<String> = a
                    .iter()
                    .enumerate()
                    .map(|(k, c)| {
                        if k == i {
                            toml_quantity(x_set, &unit)
                        } else {
                            c.to_string()
                        }
                    })
                    .collect();
                format!("{base}=[{}]", comps.join(", "))
            }
            None => format!("{base}={}", toml_quantity(x, &unit)),
        };
        points.push(AxisPoint {
            value: x,
            text,
            set,
        });
    }
    Ok(Axis { key, unit, points })
}

fn is_range(v: &str) -> bool {
    let mut quote = false;
    let b: Vec<char> = v.chars().collect();
    (0..b.len()).any(|i| {
        if b[i] == '"' {
            quote = !quote;
        }
        !quote && b[i] == '.' && i + 1 < b.len() && b[i + 1] == '.'
    })
}

/// The cartesian product of axes (the first axis varies slowest) as variants, each with the
/// fixed overrides first.
pub fn product(fixed: &[String], axes: &[Axis]) -> Vec<(Vec<usize>, Variant)> {
    let mut out = vec![(Vec::new(), Vec::<String>::new(), Vec::<String>::new())];
    for ax in axes {
        let mut next = Vec::new();
        for (idx, labels, sets) in &out {
            for (k, p) in ax.points.iter().enumerate() {
                let mut i = idx.clone();
                i.push(k);
                let mut l = labels.clone();
                l.push(format!("{}={}", short_key(&ax.key), p.text));
                let mut s = sets.clone();
                s.push(p.set.clone());
                next.push((i, l, s));
            }
        }
        out = next;
    }
    out.into_iter()
        .map(|(i, l, s)| {
            let mut overrides = fixed.to_vec();
            overrides.extend(s);
            (
                i,
                Variant {
                    label: if l.is_empty() {
                        "base".into()
                    } else {
                        l.join(" ")
                    },
                    overrides,
                },
            )
        })
        .collect()
}

/// Last component of a key path (`body.particle.velocity[2]` → `velocity[2]`).
pub fn short_key(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}

/// Names of the bodies that move at t = 0 and of those at rest, from a scene table (after
/// overrides), read through the scene schema.
pub fn moving_bodies(label: &str, t: &toml::Table) -> Result<(Vec<String>, Vec<String>)> {
    let sc = SphScene::from_table(label, t)?;
    let vert = sc.vertical();
    let mut moving = Vec::new();
    let mut rest = Vec::new();
    for b in &sc.bodies {
        if b.velocity[vert] != 0.0 {
            moving.push(b.name.clone());
        } else {
            rest.push(b.name.clone());
        }
    }
    Ok((moving, rest))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> toml::Table {
        scene::parse_toml(
            "s.toml",
            "[solver]\ndim = 3\ncfl = 0.3\nspacing = \"1 um\"\n[body.p]\nvelocity = [\"0 m/s\", \"0 m/s\", \"-500 m/s\"]\n",
        )
        .unwrap()
    }

    #[test]
    fn ranges_with_and_without_units() {
        let (v, u) = parse_range("200..1000/200").unwrap();
        assert_eq!(v, vec![200.0, 400.0, 600.0, 800.0, 1000.0]);
        assert_eq!(u, "");
        let (v, u) = parse_range("0.1..0.3/0.1").unwrap();
        assert_eq!(
            v.iter().map(|x| fmt_num(*x)).collect::<Vec<_>>(),
            ["0.1", "0.2", "0.3"]
        );
        assert_eq!(u, "");
        let (v, u) = parse_range("\"1 um\"..\"500 nm\"/\"250 nm\"").unwrap();
        assert_eq!(u, "um");
        assert_eq!(
            v.iter().map(|x| fmt_num(*x)).collect::<Vec<_>>(),
            ["1", "0.75", "0.5"]
        );
        let (v, u) = parse_range("-200..-600/200 m/s").unwrap();
        assert_eq!((v, u.as_str()), (vec![-200.0, -400.0, -600.0], "m/s"));
        assert!(parse_range("1..2/0").is_err());
        assert!(parse_range("\"1 um\"..\"2 ns\"/\"1 um\"").is_err());
    }

    #[test]
    fn vector_keys_take_the_speed_along_the_impact_axis() {
        let t = scene();
        let ax = parse_axis("body.particle.velocity=200..400/200", &{
            let mut t = t.clone();
            let p = t["body"]["p"].clone();
            t["body"]
                .as_table_mut()
                .unwrap()
                .insert("particle".into(), p);
            t
        })
        .unwrap();
        assert_eq!(ax.unit, "m/s");
        assert_eq!(
            ax.points[0].set,
            "body.particle.velocity=[\"0 m/s\", \"0 m/s\", \"-200 m/s\"]"
        );
        let ax = parse_axis("body.p.velocity[0]=1,2 m/s", &t).unwrap();
        assert_eq!(
            ax.points[1].set,
            "body.p.velocity=[\"2 m/s\", \"0 m/s\", \"-500 m/s\"]"
        );
        let ax = parse_axis("solver.cfl=0.2,0.4", &t).unwrap();
        assert_eq!(ax.points[0].set, "solver.cfl=0.2");
        let ax = parse_axis("solver.spacing=2..1/0.5", &t).unwrap();
        assert_eq!(ax.points[2].set, "solver.spacing=\"1 um\"");
        // Every override is valid TOML through the scene's override mechanism.
        let mut t2 = t.clone();
        scene::apply_overrides("s.toml", &mut t2, &[ax.points[1].set.clone()]).unwrap();
        assert_eq!(t2["solver"]["spacing"].as_str(), Some("1.5 um"));
    }

    #[test]
    fn multi_values_are_recognised() {
        assert!(is_multi("200..1000/50"));
        assert!(is_multi("0.2,0.3"));
        assert!(!is_multi("[\"0 m/s\", \"0 m/s\", \"-600 m/s\"]"));
        assert!(!is_multi("{law = \"dugdale\", sigma0 = \"10 MPa\"}"));
        assert!(!is_multi("0.5"));
    }
}
