//! `splat convergence SCENE.toml --spacing "2 um,1.5 um,1 um" --cfl 0.2,0.3`: a resolution study.
//! Runs the grid of particle spacings × CFL numbers and judges each run against a converged
//! answer: per quantity, the three finest spacings at the smallest CFL give the observed order
//! of convergence, the Richardson-extrapolated value and Roache's grid convergence index
//! ([`super::richardson`]). A quantity in the asymptotic range is judged against its
//! extrapolated value; one that is not (oscillating, diverging, an order outside 0.5-4, a GCI
//! above 25 %, fewer than three spacings) is judged against the finest, smallest-CFL run and is
//! left out of the recommendation. The quantities: by default, per body moving at t = 0, the
//! maximum plastic strain and the flattening ratio, and per body at rest the crater depth; for a
//! scene without a body at rest (a Taylor bar on a mirror wall) the final length and radius of
//! the moving body and its maximum plastic strain. `--quantity BODY.KEY` (repeatable) picks any
//! number of the body's summary instead (`final_length_m` = `splat_height_m`, `final_radius_m` =
//! `max_radius_m`).
//!
//! The error of a run is the largest relative error of its converging quantities (of all of
//! them, against the finest run, when none converges); the Pareto front of wall time against
//! that error is marked, and the recommended setting is the cheapest run on the front, at one of
//! the three finest spacings (where the asymptotic range was established), whose error is within
//! `--tolerance` (default 5 %); there is none when no quantity converges or no such run is
//! within the tolerance. Writes `convergence.json`, `convergence.csv` and `convergence.png` (run
//! time against error). The JSON:
//!
//! ```text
//! {scene,
//!  runs: [{spacing_m, cfl, particles, steps, wall_s, completed, max_rel_error,
//!          quantities: {name: value}, rel_errors: {name: value}}],
//!  extrapolation: {name: {extrapolation: {behaviour, order, extrapolated, gci_fine, spread}
//!                         or null, judged_against, reference_value}},
//!  reference: {spacing_m, cfl}, pareto: [run indices], recommended: index or null}
//! ```

use super::plot::{self, Mark, Panel, Series};
use super::richardson::{three_grid, Extrapolation};
use super::variants::{self, parse_axis, RunnerArgs};
use super::{csv_num, Study};
use crate::cmd::values;
use crate::output::summary::{BodySummary, RunStatus};
use crate::scene::units::{parse_quantity, Kind};
use anyhow::{anyhow, bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Particle spacings: a comma list or a range of lengths, e.g. "2 um,1.5 um,1 um".
    #[arg(long)]
    pub spacing: String,
    /// CFL numbers: a comma list or a range (default: the scene's).
    #[arg(long)]
    pub cfl: Option<String>,
    /// A quantity BODY.KEY from the body's summary (repeatable; default: see the module doc).
    #[arg(long = "quantity", value_name = "BODY.KEY")]
    pub quantity: Vec<String>,
    /// Largest error (max over the converging quantities) of a recommendable setting, a
    /// fraction in (0, 1).
    #[arg(long, default_value_t = 0.05, value_parser = fraction)]
    pub tolerance: f64,
    /// Extra KEY=VALUE override applied to every run (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output folder (default: out/convergence-<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub runner: RunnerArgs,
}

/// A `--tolerance` value: a relative error strictly between 0 and 1.
fn fraction(s: &str) -> std::result::Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v < 1.0 => Ok(v),
        _ => Err(format!(
            "expected a relative error between 0 and 1 (e.g. 0.05), got {s}"
        )),
    }
}

/// The summary key of a quantity key: the Taylor-bar aliases resolved.
fn summary_key(key: &str) -> &str {
    match key {
        "final_length_m" => "splat_height_m",
        "final_radius_m" => "max_radius_m",
        k => k,
    }
}

/// The summary value of `key` of a body, with the Taylor-bar aliases.
fn quantity(body: &BodySummary, key: &str) -> Option<f64> {
    body.number(summary_key(key))
}

/// The (body, key) quantities of the study: `--quantity BODY.KEY`, else the defaults of the
/// module doc (a Taylor bar's length, radius and strain without a body at rest; the moving bodies'
/// strain and flattening and the resting bodies' crater depth otherwise).
fn quantities(
    given: &[String],
    moving: &[String],
    rest: &[String],
    label: &str,
) -> Result<Vec<(String, String)>> {
    let mut q = Vec::new();
    if given.is_empty() {
        if rest.is_empty() {
            for b in moving {
                q.push((b.clone(), "final_length_m".into()));
                q.push((b.clone(), "final_radius_m".into()));
                q.push((b.clone(), "max_plastic_strain".into()));
            }
        } else {
            for b in moving {
                q.push((b.clone(), "max_plastic_strain".into()));
                q.push((b.clone(), "flattening_ratio".into()));
            }
            for b in rest {
                q.push((b.clone(), "crater_depth_m".into()));
            }
        }
        return Ok(q);
    }
    for s in given {
        let (b, k) = s
            .split_once('.')
            .ok_or_else(|| anyhow!("--quantity {s}: expected BODY.KEY"))?;
        if !moving.iter().chain(rest).any(|m| m == b) {
            bail!("--quantity {s}: no body `{b}` in {label}");
        }
        let known: Vec<String> = BodySummary::keys()
            .chain(["final_length_m".into(), "final_radius_m".into()])
            .collect();
        if !known.iter().any(|x| x == summary_key(k)) {
            let near = known
                .iter()
                .min_by_key(|x| strsim::levenshtein(k, x))
                .map_or(String::new(), |x| format!(" (did you mean `{b}.{x}`?)"));
            bail!("--quantity {s}: `{k}` is not a number of a body's summary{near}");
        }
        q.push((b.to_string(), k.to_string()));
    }
    Ok(q)
}

/// Pareto front of (cost, error) points (both minimised), as indices in order of cost: a point is
/// on it when no other point is at least as good in both and strictly better in one.
pub fn pareto(points: &[(usize, f64, f64)]) -> Vec<usize> {
    let mut front = Vec::new();
    for &(i, c, e) in points {
        let dominated = points
            .iter()
            .any(|&(j, c2, e2)| j != i && c2 <= c && e2 <= e && (c2 < c || e2 < e));
        if !dominated {
            front.push((c, i));
        }
    }
    front.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    front.into_iter().map(|x| x.1).collect()
}

pub fn main(a: Args) -> Result<()> {
    let study = Study::open("convergence", &a.scene, &a.set, a.out.as_deref())?;
    let (label, base) = (&study.label, &study.base);
    let cfl = match &a.cfl {
        Some(c) => c.clone(),
        None => base
            .get("solver")
            .and_then(|s| s.get("cfl"))
            .map(|c| c.to_string())
            .unwrap_or_else(|| "0.3".into()),
    };
    let axes = vec![
        parse_axis(&format!("solver.spacing={}", a.spacing), base).context("--spacing")?,
        parse_axis(&format!("solver.cfl={cfl}"), base).context("--cfl")?,
    ];
    let dxs: Vec<f64> = axes[0]
        .points
        .iter()
        .map(|p| {
            parse_quantity(&p.text, Kind::Length).map_err(|e| anyhow!("--spacing {}: {e}", p.text))
        })
        .collect::<Result<_>>()?;
    for (i, d) in dxs.iter().enumerate() {
        if dxs[..i].iter().any(|e| (e - d).abs() <= 1e-9 * d.abs()) {
            bail!(
                "--spacing {}: spacing {} is given twice; expected distinct spacings",
                a.spacing,
                axes[0].points[i].text
            );
        }
    }
    let cfls: Vec<f64> = axes[1].points.iter().map(|p| p.value).collect();
    if cfls.iter().any(|c| !c.is_finite()) {
        bail!("--cfl: expected numbers");
    }
    let (moving, rest) = variants::moving_bodies(label, base)?;
    let quantities = quantities(&a.quantity, &moving, &rest, label)?;
    let qname = |q: &(String, String)| format!("{}.{}", q.0, q.1);
    let grid = variants::product(&a.set, &axes);
    let vars: Vec<_> = grid.iter().map(|g| g.1.clone()).collect();
    let runner = study.runner(&a.runner, vars.len())?;
    runner.check(&vars)?;
    let recs = study.run(
        &runner,
        &vars,
        &format!(
            "{} runs of {label} ({} spacings x {} CFL; {} at once, {} thread(s) each)",
            vars.len(),
            dxs.len(),
            cfls.len(),
            runner.jobs,
            runner.threads,
        ),
    )?;
    // Reference: finest spacing, then smallest CFL.
    let reference = grid
        .iter()
        .enumerate()
        .min_by(|(_, x), (_, y)| {
            dxs[x.0[0]]
                .total_cmp(&dxs[y.0[0]])
                .then(cfls[x.0[1]].total_cmp(&cfls[y.0[1]]))
        })
        .map(|(i, _)| i)
        .expect("at least one run");
    let values = |i: usize| -> Vec<Option<f64>> {
        quantities
            .iter()
            .map(|q| {
                recs[i]
                    .reached_end()
                    .then(|| recs[i].body(&q.0).and_then(|b| quantity(b, &q.1)))
                    .flatten()
            })
            .collect()
    };
    let vals: Vec<Vec<Option<f64>>> = (0..recs.len()).map(values).collect();
    let refv = &vals[reference];
    if !recs[reference].reached_end() {
        eprintln!(
            "splat convergence: the reference run ({}) did not complete: no errors computed",
            recs[reference].label
        );
    }
    // per quantity: the three finest spacings at the reference's (smallest) CFL
    let ref_cfl = grid[reference].0[1];
    let mut at_cfl: Vec<(f64, usize)> = grid
        .iter()
        .enumerate()
        .filter(|(_, g)| g.0[1] == ref_cfl)
        .map(|(i, g)| (dxs[g.0[0]], i))
        .collect();
    at_cfl.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut extrapolation = BTreeMap::new();
    for (k, q) in quantities.iter().enumerate() {
        let pts: Vec<(f64, f64)> = at_cfl
            .iter()
            .filter_map(|&(h, i)| Some((h, vals[i][k]?)))
            .collect();
        let x = (pts.len() >= 3)
            .then(|| {
                three_grid(
                    [pts[0].0, pts[1].0, pts[2].0],
                    [pts[0].1, pts[1].1, pts[2].1],
                )
            })
            .flatten();
        extrapolation.insert(qname(q), QuantityReference::new(x, refv[k]));
    }
    // with no quantity converging, a run's error is over all of them, against the finest run
    let any_converging = extrapolation.values().any(QuantityReference::converging);
    let counts = |q: &QuantityReference| !any_converging || q.converging();
    let mut runs = Vec::new();
    let mut errs = Vec::new();
    for (i, ((ix, _), r)) in grid.iter().zip(&recs).enumerate() {
        let v = &vals[i];
        let mut qm = BTreeMap::new();
        let mut em = BTreeMap::new();
        let mut worst: Option<f64> = None;
        for (q, x) in quantities.iter().zip(v) {
            let name = qname(q);
            qm.insert(name.clone(), *x);
            let qr = &extrapolation[&name];
            let e = match (x, qr.reference_value) {
                (Some(x), Some(x0)) if x0 != 0.0 => Some((x - x0).abs() / x0.abs()),
                _ => None,
            };
            em.insert(name, e);
            if let (true, Some(e)) = (counts(qr), e) {
                worst = Some(worst.map_or(e, |w| w.max(e)));
            }
        }
        // a converging quantity without a value leaves the run without an error
        if quantities.is_empty()
            || quantities
                .iter()
                .zip(v)
                .any(|(q, x)| x.is_none() && counts(&extrapolation[&qname(q)]))
        {
            worst = None;
        }
        errs.push(worst);
        runs.push(ConvergenceRun {
            spacing_m: dxs[ix[0]],
            cfl: cfls[ix[1]],
            particles: r.particles,
            steps: r.steps,
            wall_s: r.wall_s,
            threads: r.threads,
            particle_steps: r.particles.zip(r.steps).map(|(p, s)| p as f64 * s as f64),
            completed: r.completed(),
            status: r.status,
            error: r.error.clone(),
            quantities: qm,
            rel_errors: em,
            max_rel_error: worst,
            label: r.label.clone(),
            dir: r.dir.clone(),
            reused: r.reused,
        });
    }
    let pts: Vec<(usize, f64, f64)> = (0..runs.len())
        .filter_map(|i| Some((i, recs[i].wall_s?, errs[i]?)))
        .collect();
    let front = pareto(&pts);
    // the asymptotic range is established over the three finest spacings only: a coarser run
    // that lands near the extrapolated value does so by chance and is not recommended
    let finest_three = at_cfl.get(2).map_or(f64::INFINITY, |x| x.0);
    let recommended = front.iter().copied().find(|&i| {
        any_converging
            && dxs[grid[i].0[0]] <= finest_three * (1.0 + 1e-9)
            && errs[i].is_some_and(|e| e <= a.tolerance)
    });
    let doc = ConvergenceDoc {
        scene: label.clone(),
        quantities: quantities.iter().map(qname).collect(),
        tolerance: a.tolerance,
        runs,
        extrapolation,
        reference: Reference {
            spacing_m: dxs[grid[reference].0[0]],
            cfl: cfls[grid[reference].0[1]],
            index: reference,
        },
        pareto: front,
        recommended,
    };
    // through a JSON value: its keys in name order, as every study document writes them
    study.write_json("convergence.json", &serde_json::to_value(&doc)?)?;
    let (header, rows) = csv(&doc);
    study.write_csv("convergence.csv", &header, &rows)?;
    study.figure("convergence.png", |p| plot(p, &study.name, &doc));
    print!("{}", text_table(&doc));
    print!("{}", extrapolation_table(&doc));
    if doc.recommended.is_none() {
        println!(
            "no setting recommended: {}",
            if any_converging {
                "no run on the Pareto front at the three finest spacings is within the tolerance"
            } else {
                "no quantity is in the asymptotic range (a finer grid, or more spacings, is needed)"
            }
        );
    }
    Ok(())
}

/// The value a quantity's errors are taken against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JudgedAgainst {
    /// The Richardson-extrapolated value (the quantity converges).
    Richardson,
    /// The finest, smallest-CFL run (the quantity does not converge).
    FinestRun,
}

/// What a quantity's errors are measured against.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QuantityReference {
    /// The three-grid result (None with fewer than three spacings that have the value).
    pub extrapolation: Option<Extrapolation>,
    /// What the relative errors are taken against.
    pub judged_against: JudgedAgainst,
    /// The value the relative errors are taken against.
    pub reference_value: Option<f64>,
}

impl QuantityReference {
    fn new(x: Option<Extrapolation>, finest: Option<f64>) -> Self {
        match x.and_then(|x| x.extrapolated.map(|v| (x, v))) {
            Some((x, v)) => QuantityReference {
                extrapolation: Some(x),
                judged_against: JudgedAgainst::Richardson,
                reference_value: Some(v),
            },
            None => QuantityReference {
                extrapolation: x,
                judged_against: JudgedAgainst::FinestRun,
                reference_value: finest,
            },
        }
    }

    /// Whether the quantity converges (asymptotic range, or unchanged): it counts for the
    /// recommendation.
    pub fn converging(&self) -> bool {
        self.judged_against == JudgedAgainst::Richardson
    }
}

/// Markdown table of the extrapolation per quantity (also printed).
pub fn extrapolation_table(doc: &ConvergenceDoc) -> String {
    let mut s = String::from(
        "| quantity | behaviour | observed order | extrapolated | GCI (finest) | spread of 3 | errors against |\n| --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for q in &doc.quantities {
        let Some(r) = doc.extrapolation.get(q) else {
            continue;
        };
        let x = r.extrapolation;
        s.push_str(&format!(
            "| {q} | {} | {} | {} | {} | {} | {} |\n",
            x.map_or("fewer than 3 spacings", |x| x.behaviour.describe()),
            x.and_then(|x| x.order)
                .map_or("-".into(), |p| format!("{p:.2}")),
            x.and_then(|x| x.extrapolated)
                .map_or("-".into(), |v| format!("{v:.5e}")),
            x.and_then(|x| x.gci_fine)
                .map_or("-".into(), |g| format!("{:.2} %", 100.0 * g)),
            x.and_then(|x| x.spread)
                .map_or("-".into(), |g| format!("{:.2} %", 100.0 * g)),
            if r.converging() {
                "extrapolated value"
            } else {
                "finest run (not converging)"
            }
        ));
    }
    s
}

/// One run of the study as `convergence.json` gives it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceRun {
    /// Particle spacing (m) and CFL number.
    pub spacing_m: f64,
    pub cfl: f64,
    pub particles: Option<usize>,
    pub steps: Option<u64>,
    pub wall_s: Option<f64>,
    pub threads: Option<usize>,
    /// Particles × steps (the machine-independent cost).
    pub particle_steps: Option<f64>,
    pub completed: bool,
    /// The run's status: quantities are taken from runs that reached their end time, also
    /// those over the energy tolerance (`energy_tolerance_exceeded`), which this names.
    pub status: RunStatus,
    pub error: Option<String>,
    /// Each quantity `BODY.KEY` and its relative error against its reference value
    /// ([`QuantityReference`]).
    pub quantities: BTreeMap<String, Option<f64>>,
    pub rel_errors: BTreeMap<String, Option<f64>>,
    /// The largest relative error of the converging quantities (None when one is missing or
    /// none converges).
    pub max_rel_error: Option<f64>,
    pub label: String,
    pub dir: PathBuf,
    pub reused: bool,
}

/// The reference run: finest spacing, then smallest CFL.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    pub spacing_m: f64,
    pub cfl: f64,
    pub index: usize,
}

/// `convergence.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceDoc {
    pub scene: String,
    pub quantities: Vec<String>,
    pub tolerance: f64,
    pub runs: Vec<ConvergenceRun>,
    /// Per quantity, what its errors are measured against.
    pub extrapolation: BTreeMap<String, QuantityReference>,
    pub reference: Reference,
    /// Indices of the runs on the Pareto front, by cost.
    pub pareto: Vec<usize>,
    /// The recommended run (None: no quantity converges, or no run is within the tolerance).
    pub recommended: Option<usize>,
}

/// `null` where a count is missing (as the JSON document writes it).
fn or_null<T: ToString>(v: Option<T>) -> String {
    v.map_or("null".into(), |x| x.to_string())
}

fn csv(doc: &ConvergenceDoc) -> (Vec<String>, Vec<Vec<String>>) {
    let qs = &doc.quantities;
    let mut h = vec![
        "spacing_m".to_string(),
        "cfl".into(),
        "particles".into(),
        "steps".into(),
        "wall_s".into(),
        "particle_steps".into(),
        "completed".into(),
    ];
    for q in qs {
        h.push(q.clone());
        h.push(format!("rel_error {q}"));
    }
    h.extend(["max_rel_error", "pareto", "recommended", "error"].map(String::from));
    let mut rows = Vec::new();
    for (i, r) in doc.runs.iter().enumerate() {
        let mut row = vec![
            csv_num(Some(r.spacing_m)),
            csv_num(Some(r.cfl)),
            or_null(r.particles),
            or_null(r.steps),
            csv_num(r.wall_s),
            csv_num(r.particle_steps),
            r.completed.to_string(),
        ];
        for q in qs {
            row.push(csv_num(r.quantities.get(q).copied().flatten()));
            row.push(csv_num(r.rel_errors.get(q).copied().flatten()));
        }
        row.push(csv_num(r.max_rel_error));
        row.push(doc.pareto.contains(&i).to_string());
        row.push((Some(i) == doc.recommended).to_string());
        row.push(r.error.clone().unwrap_or_default());
        rows.push(row);
    }
    (h, rows)
}

/// Markdown table of a convergence document (also printed).
pub fn text_table(doc: &ConvergenceDoc) -> String {
    let qs = &doc.quantities;
    let mut s = String::from("| spacing (um) | CFL | particles | steps | wall (s) |");
    for q in qs {
        s.push_str(&format!(" {q} | err |"));
    }
    s.push_str(" max err | note |\n|");
    for _ in 0..(6 + 2 * qs.len()) {
        s.push_str(" --- |");
    }
    s.push('\n');
    let g = |v: Option<f64>| {
        v.map_or("-".to_string(), |x| {
            if x.abs() >= 1e-3 && x.abs() < 1e4 {
                format!("{x:.4}")
            } else {
                format!("{x:.4e}")
            }
        })
    };
    for (i, r) in doc.runs.iter().enumerate() {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} |",
            values::fmt_num(r.spacing_m * 1e6),
            g(Some(r.cfl)),
            or_null(r.particles),
            or_null(r.steps),
            r.wall_s.map_or("-".into(), |w| format!("{w:.1}")),
        ));
        for q in qs {
            s.push_str(&format!(
                " {} | {} |",
                g(r.quantities.get(q).copied().flatten()),
                r.rel_errors
                    .get(q)
                    .copied()
                    .flatten()
                    .map_or("-".into(), |e| format!("{:.2} %", 100.0 * e))
            ));
        }
        let mut note = Vec::new();
        if i == doc.reference.index {
            note.push("reference");
        }
        if doc.pareto.contains(&i) {
            note.push("Pareto");
        }
        if Some(i) == doc.recommended {
            note.push("RECOMMENDED");
        }
        if !r.completed {
            note.push("FAILED");
        }
        s.push_str(&format!(
            " {} | {} |\n",
            r.max_rel_error
                .map_or("-".into(), |e| format!("{:.2} %", 100.0 * e)),
            note.join(", ")
        ));
    }
    s
}

fn plot(path: &std::path::Path, name: &str, doc: &ConvergenceDoc) -> Result<()> {
    let runs = &doc.runs;
    let num = |x: Option<f64>| x.unwrap_or(f64::NAN);
    let mut cfls: Vec<f64> = runs.iter().map(|r| r.cfl).collect();
    cfls.sort_by(f64::total_cmp);
    cfls.dedup();
    let mut series: Vec<Series> = cfls
        .iter()
        .map(|&c| Series {
            name: format!("CFL {}", values::fmt_num(c)),
            points: runs
                .iter()
                .filter(|r| r.cfl == c)
                .map(|r| (num(r.wall_s), num(r.max_rel_error), Mark::Filled))
                .collect(),
            line: false,
        })
        .collect();
    series.push(Series {
        name: "Pareto front".into(),
        points: doc
            .pareto
            .iter()
            .map(|&i| (num(runs[i].wall_s), num(runs[i].max_rel_error), Mark::Open))
            .collect(),
        line: true,
    });
    if let Some(i) = doc.recommended {
        series.push(Series {
            name: "recommended".into(),
            points: vec![(
                num(runs[i].wall_s),
                num(runs[i].max_rel_error),
                Mark::Square,
            )],
            line: false,
        });
    }
    // The same against the machine-independent cost, particles x steps.
    let cost_series: Vec<Series> = cfls
        .iter()
        .map(|&c| Series {
            name: format!("CFL {}", values::fmt_num(c)),
            points: runs
                .iter()
                .filter(|r| r.cfl == c)
                .map(|r| (num(r.particle_steps), num(r.max_rel_error), Mark::Filled))
                .collect(),
            line: false,
        })
        .collect();
    let mut panels = vec![
        Panel {
            title: "run time against error (max over converging quantities)".into(),
            xlabel: "wall time (s)".into(),
            ylabel: "relative error vs converged".into(),
            log_x: true,
            log_y: true,
            series,
        },
        Panel {
            title: "cost (particles x steps) against error".into(),
            xlabel: "particle-steps".into(),
            ylabel: "relative error vs converged".into(),
            log_x: true,
            log_y: true,
            series: cost_series,
        },
    ];
    for q in &doc.quantities {
        panels.push(Panel {
            title: q.clone(),
            xlabel: "spacing (um)".into(),
            ylabel: String::new(),
            log_x: false,
            log_y: false,
            series: cfls
                .iter()
                .map(|&c| Series {
                    name: format!("CFL {}", values::fmt_num(c)),
                    points: runs
                        .iter()
                        .filter(|r| r.cfl == c)
                        .filter_map(|r| {
                            Some((
                                r.spacing_m * 1e6,
                                r.quantities.get(q).copied().flatten()?,
                                Mark::Filled,
                            ))
                        })
                        .collect(),
                    line: true,
                })
                .collect(),
        });
    }
    plot::panels(path, &format!("resolution study of {name}"), &panels, 2)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn pareto_front_keeps_undominated_points() {
        // (index, cost, error): 1 dominates 2; 0 and 3 trade off; 4 is the zero-error reference.
        let pts = [
            (0, 1.0, 0.3),
            (1, 2.0, 0.1),
            (2, 3.0, 0.2),
            (3, 5.0, 0.05),
            (4, 9.0, 0.0),
        ];
        assert_eq!(pareto(&pts), vec![0, 1, 3, 4]);
    }
}
