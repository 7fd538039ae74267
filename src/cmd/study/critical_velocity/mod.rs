//! `splat critical-velocity SCENE.toml`: the critical velocity of a cold-spray scene, found by
//! bisection on the adhesion verdict of `summary.json` with the cohesive model on (the
//! Dugdale-Barenblatt zone of the cold-spray SPH slides is switched on when the scene has no cohesive law), and,
//! beside it, three estimates:
//!
//! - the plastic-strain-jump estimate: the lowest velocity of a coarse scan at which the summary's
//!   `plastic_strain_jump_time_s` is not null (Assadi et al. 2003: the onset of adiabatic shear
//!   instability at the contact edge marks bonding);
//! - Assadi, Gärtner, Stoltenhoff & Kreye, Acta Mater. 51 (2003) 4379, their empirical fit
//!   v_cr = 667 − 14 ρ + 0.08 T_m + 0.1 σ_u − 0.4 T_i (ρ in g/cm³, T_m and T_i in °C, σ_u in MPa);
//! - Schmidt, Gärtner, Assadi & Kreye, Acta Mater. 54 (2006) 729:
//!   v_cr = √(F1 · 4 σ_TS (1 − (T_i − T_R)/(T_m − T_R))/ρ + F2 c_p (T_m − T_i)), F1 = 1.2,
//!   F2 = 0.3, T_R = 293 K (SI units).
//!
//! ρ and c_p are the particle material's, T_m its Johnson-Cook melting temperature, T_i the
//! particle's initial temperature. The strengths σ_TS (tensile) and σ_u (ultimate; default σ_TS)
//! come from the scene's `[critical_velocity]` table or, for library materials, from
//! [`library_strength`] (with sources). The scan also lists every verdict change it saw (a
//! second change from adhered back to rebound is the "maximum velocity" of the cold-spray SPH slides, analysis 2).
//!
//! Writes `critical_velocity.json` (`{v_cr_m_s, bracket:[lo,hi], runs:[...],
//! strain_jump_estimate_m_s, assadi_2003_m_s, schmidt_2006_m_s, sources:{...}}` and more),
//! `critical_velocity.md` (a table) and `critical_velocity.png`.

use super::plot::{self, Mark, Panel, Series};
use super::variants::{parse_axis, RunnerArgs, Variant};
use super::Study;
use crate::cmd::values;
use crate::output::summary::{RunStatus, Verdict};
use crate::scene::sph::SphScene;
use crate::scene::units::Kind;
use anyhow::{anyhow, bail, Result};
use empirical::{cohesion, empirical, read_cv_table, CvTable};
use search::{search, Plan, Point, Search};
use serde_json::{json, Value};
use std::path::PathBuf;

pub mod empirical;
pub mod search;

#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// The impacting body (default: the only body moving at t = 0).
    #[arg(long)]
    pub body: Option<String>,
    /// Lower end of the bracket (velocity; default `[critical_velocity] bracket` or 200 m/s).
    #[arg(long)]
    pub lo: Option<String>,
    /// Upper end of the bracket (default `[critical_velocity] bracket` or 1200 m/s).
    #[arg(long)]
    pub hi: Option<String>,
    /// Stop when the bracket is this narrow (default `[critical_velocity] tolerance` or 20 m/s).
    #[arg(long)]
    pub tolerance: Option<String>,
    /// Points of the coarse scan over the bracket, ends included (default `[critical_velocity]
    /// scan` or 6; at least 2).
    #[arg(long)]
    pub scan: Option<usize>,
    /// Only compute the empirical estimates (Assadi 2003, Schmidt 2006); run nothing.
    #[arg(long)]
    pub empirical_only: bool,
    /// Extra KEY=VALUE override applied to every run (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output folder (default: out/critical-velocity-<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub runner: RunnerArgs,
}

fn velocity_arg(name: &str, s: &str) -> Result<f64> {
    let v = crate::scene::units::parse_quantity(s, Kind::Velocity)
        .map_err(|e| anyhow!("--{name} {s}: {e}; expected a velocity like \"600 m/s\""))?;
    if !(v > 0.0 && v.is_finite()) {
        bail!("--{name} {s}: expected a positive speed like \"600 m/s\"");
    }
    Ok(v)
}

/// The narrowest bracket the search may ask for, as a share of the initial bracket: about 13
/// bisection rounds from it (a tolerance of 0 would bisect forever).
const MIN_TOLERANCE_SHARE: f64 = 1e-4;

pub fn main(a: Args) -> Result<()> {
    let study = Study::open("critical-velocity", &a.scene, &a.set, a.out.as_deref())?;
    let label = &study.label;
    let cv = read_cv_table(label, &study.base)?;
    let (coh_sets, coh_note) = cohesion(&study.base)?;
    let mut fixed = a.set.clone();
    fixed.extend(coh_sets);
    let base = study.table(&fixed)?;
    let sc = SphScene::from_table(label, &base)?;
    let body =
        super::stress::impacting_body(label, &base, a.body.as_deref().or(cv.body.as_deref()))?;
    let emp = empirical(&sc, &body, &cv);
    if a.empirical_only {
        let doc = json!({"scene": label, "body": body,
            "assadi_2003_m_s": emp["assadi_2003_m_s"], "schmidt_2006_m_s": emp["schmidt_2006_m_s"],
            "adiabatic_instability_strain": emp["adiabatic_instability_strain"],
            "adiabatic_instability_strain_rate_1_s": emp["adiabatic_instability_strain_rate_1_s"],
            "inputs": emp["inputs"], "sources": emp["sources"], "notes": emp["notes"]});
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    let plan = plan(&a, &cv)?;
    let (lo, hi, tol, nscan) = (plan.lo, plan.hi, plan.tolerance, plan.scan);
    let variant = |v: f64| -> Result<Variant> {
        let ax = parse_axis(
            &format!("body.{body}.velocity={} m/s", values::fmt_num(v)),
            &base,
        )?;
        let mut o = fixed.clone();
        o.push(ax.points[0].set.clone());
        Ok(Variant {
            label: format!("v={} m/s", values::fmt_num(v)),
            overrides: o,
        })
    };
    let mut runner = study.runner(&a.runner, nscan)?;
    runner.check(&[variant(lo)?, variant(hi)?])?;
    eprintln!(
        "splat critical-velocity: {label}, body {body}, bracket {lo}-{hi} m/s, scan of {nscan}, \
         tolerance {tol} m/s; cohesion: {coh_note}; output in {}",
        study.out.display()
    );
    let found = search(&mut runner, &variant, &body, &plan)?;
    let doc = document(label, &body, &plan, &found, &emp, &coh_note, &fixed)?;
    std::fs::create_dir_all(&study.out)?;
    study.write_json("critical_velocity.json", &doc)?;
    let md = markdown(&doc);
    study.write_text("critical_velocity.md", &md)?;
    study.figure("critical_velocity.png", |p| plot(p, &study.name, &doc));
    print!("{md}");
    Ok(())
}

/// The bracket, tolerance and scan: the options, else the scene's `[critical_velocity]` table,
/// else 200-1200 m/s, 20 m/s, 6 points.
fn plan(a: &Args, cv: &CvTable) -> Result<Plan> {
    let (mut lo, mut hi) = cv.bracket.unwrap_or((200.0, 1200.0));
    if let Some(s) = &a.lo {
        lo = velocity_arg("lo", s)?;
    }
    if let Some(s) = &a.hi {
        hi = velocity_arg("hi", s)?;
    }
    if !(hi > lo && lo > 0.0) {
        bail!("bracket [{lo}, {hi}] m/s: expected 0 < lo < hi");
    }
    let tolerance = match &a.tolerance {
        Some(s) => velocity_arg("tolerance", s)?,
        None => cv.tolerance.unwrap_or(20.0),
    };
    let min_tol = MIN_TOLERANCE_SHARE * (hi - lo);
    if tolerance < min_tol {
        bail!(
            "tolerance {tolerance} m/s: expected at least {min_tol} m/s ({MIN_TOLERANCE_SHARE} of \
             the bracket {lo}-{hi} m/s)"
        );
    }
    let scan = a.scan.or(cv.scan.map(|s| s as usize)).unwrap_or(6);
    if scan < 2 {
        bail!("--scan {scan}: expected at least 2 points (the bracket's ends)");
    }
    Ok(Plan {
        lo,
        hi,
        tolerance,
        scan,
    })
}

/// `critical_velocity.json`: the search, the runs by velocity, the empirical estimates.
fn document(
    label: &str,
    body: &str,
    plan: &Plan,
    found: &Search,
    emp: &Value,
    coh_note: &str,
    fixed: &[String],
) -> Result<Value> {
    let mut runs: Vec<&Point> = found.points.iter().collect();
    runs.sort_by(|a, b| a.v.total_cmp(&b.v));
    let runs_json: Vec<Value> = runs
        .iter()
        .map(|p| {
            let b = p.rec.body(body);
            json!({
                "velocity_m_s": p.v, "stage": p.stage, "status": p.rec.status,
                "verdict": p.verdict(body),
                "coefficient_of_restitution": b.and_then(|b| b.number("coefficient_of_restitution")),
                "plastic_strain_jump_time_s": b.and_then(|b| b.number("plastic_strain_jump_time_s")),
                "max_plastic_strain": b.and_then(|b| b.number("max_plastic_strain")),
                "flattening_ratio": b.and_then(|b| b.number("flattening_ratio")),
                "error": p.rec.error, "wall_s": p.rec.wall_s, "reused": p.rec.reused,
                "dir": p.rec.dir,
            })
        })
        .collect();
    // velocities whose verdict came from a run over the energy tolerance (still used)
    let over: Vec<f64> = runs
        .iter()
        .filter(|p| p.rec.status == RunStatus::EnergyToleranceExceeded)
        .map(|p| p.v)
        .collect();
    let mut sources = emp["sources"].clone();
    sources["cohesion"] = json!(coh_note);
    let bracket = found.bracket;
    Ok(json!({
        "scene": label,
        "body": body,
        "v_cr_m_s": found.v_cr,
        "bracket": bracket.map(|(l, h)| vec![l, h]),
        "bracket_verdicts": bracket.map(|_| vec![Verdict::Rebound, Verdict::Adhered]),
        "tolerance_m_s": plan.tolerance,
        "search_bracket_m_s": [plan.lo, plan.hi],
        "note": found.note,
        "energy_tolerance_exceeded_m_s": over,
        "scan_transitions": serde_json::to_value(&found.scan_transitions)?,
        "strain_jump_estimate_m_s": found.jump,
        "strain_jump_note": found.jump_note,
        "assadi_2003_m_s": emp["assadi_2003_m_s"],
        "schmidt_2006_m_s": emp["schmidt_2006_m_s"],
        "adiabatic_instability_strain": emp["adiabatic_instability_strain"],
        "adiabatic_instability_strain_rate_1_s": emp["adiabatic_instability_strain_rate_1_s"],
        "inputs": emp["inputs"],
        "notes": emp["notes"],
        "sources": sources,
        "fixed_overrides": fixed,
        "runs": runs_json,
    }))
}

fn ms(v: &Value) -> String {
    v.as_f64().map_or("-".into(), |x| format!("{x:.0}"))
}

/// The result as a Markdown table (also printed).
pub fn markdown(doc: &Value) -> String {
    let mut s = format!(
        "# Critical velocity of {} (body `{}`)\n\n| estimate | v (m/s) | how |\n| --- | --- | --- |\n",
        doc["scene"].as_str().unwrap_or(""),
        doc["body"].as_str().unwrap_or("")
    );
    let br = doc["bracket"]
        .as_array()
        .map(|b| {
            format!(
                "bracket {}-{} m/s (rebound / adhered)",
                ms(&b[0]),
                ms(&b[1])
            )
        })
        .unwrap_or_else(|| doc["note"].as_str().unwrap_or("").to_string());
    s.push_str(&format!(
        "| SPH bisection on the verdict | {} | {br}; {} |\n",
        ms(&doc["v_cr_m_s"]),
        doc["sources"]["cohesion"].as_str().unwrap_or("")
    ));
    s.push_str(&format!(
        "| plastic-strain jump (scan) | {} | {} |\n",
        ms(&doc["strain_jump_estimate_m_s"]),
        doc["strain_jump_note"].as_str().unwrap_or("")
    ));
    s.push_str(&format!(
        "| Assadi et al. 2003 fit | {} | Acta Mater. 51:4379 |\n",
        ms(&doc["assadi_2003_m_s"])
    ));
    s.push_str(&format!(
        "| Schmidt et al. 2006 | {} | Acta Mater. 54:729, F1 1.2, F2 0.3 |\n\n",
        ms(&doc["schmidt_2006_m_s"])
    ));
    let i = &doc["inputs"];
    s.push_str(&format!(
        "Inputs: {} rho {} kg/m^3, Tm {} K, cp {} J/(kg K), sigma_TS {} MPa, sigma_u {} MPa, \
         Ti {} K. Strength source: {}.\n\n",
        i["material"].as_str().unwrap_or(""),
        i["density_kg_m3"],
        i["melting_temperature_k"],
        i["specific_heat_j_kg_k"],
        i["tensile_strength_pa"]
            .as_f64()
            .map_or("-".into(), |x| format!("{}", x / 1e6)),
        i["ultimate_strength_pa"]
            .as_f64()
            .map_or("-".into(), |x| format!("{}", x / 1e6)),
        i["impact_temperature_k"],
        doc["sources"]["strength"].as_str().unwrap_or("none"),
    ));
    if let Some(e) = doc["adiabatic_instability_strain"].as_f64() {
        s.push_str(&format!(
            "Adiabatic shear instability of the particle material from Ti at {:e} 1/s \
             (sph/src/physics/bond_activation.rs): plastic strain {e:.3}.\n\n",
            doc["adiabatic_instability_strain_rate_1_s"]
                .as_f64()
                .unwrap_or(f64::NAN)
        ));
    }
    if let Some(v) = doc["energy_tolerance_exceeded_m_s"]
        .as_array()
        .filter(|v| !v.is_empty())
    {
        let list: Vec<String> = v.iter().map(ms).collect();
        s.push_str(&format!(
            "Runs over the energy tolerance (status energy_tolerance_exceeded; their verdicts \
             are used): {} m/s.\n\n",
            list.join(", ")
        ));
    }
    s.push_str("| v (m/s) | stage | status | verdict | COR | max eps_p | strain jump t (ns) |\n| --- | --- | --- | --- | --- | --- | --- |\n");
    let empty = Vec::new();
    for r in doc["runs"].as_array().unwrap_or(&empty) {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            values::fmt_num(r["velocity_m_s"].as_f64().unwrap_or(f64::NAN)),
            r["stage"].as_str().unwrap_or(""),
            r["status"].as_str().unwrap_or(""),
            r["verdict"].as_str().unwrap_or("-"),
            r["coefficient_of_restitution"]
                .as_f64()
                .map_or("-".into(), |x| format!("{x:.3}")),
            r["max_plastic_strain"]
                .as_f64()
                .map_or("-".into(), |x| format!("{x:.2}")),
            r["plastic_strain_jump_time_s"]
                .as_f64()
                .map_or("-".into(), |x| format!("{:.1}", x * 1e9)),
        ));
    }
    if let Some(t) = doc["scan_transitions"].as_array() {
        for x in t {
            s.push_str(&format!(
                "\nScan: {} -> {} between {} and {} m/s.",
                x["from"].as_str().unwrap_or(""),
                x["to"].as_str().unwrap_or(""),
                ms(&x["between_m_s"][0]),
                ms(&x["between_m_s"][1])
            ));
        }
        if !t.is_empty() {
            s.push('\n');
        }
    }
    s
}

fn plot(path: &std::path::Path, name: &str, doc: &Value) -> Result<()> {
    let empty = Vec::new();
    let runs = doc["runs"].as_array().unwrap_or(&empty);
    let pts: Vec<(f64, f64, Mark)> = runs
        .iter()
        .map(|r| {
            let v = r["velocity_m_s"].as_f64().unwrap_or(f64::NAN);
            match (
                r["verdict"].as_str(),
                r["coefficient_of_restitution"].as_f64(),
            ) {
                (Some(s), Some(c)) if s == Verdict::Rebound.as_str() => (v, c, Mark::Open),
                (Some(_), Some(c)) => (v, c, Mark::Filled),
                _ => (v, 0.0, Mark::Cross),
            }
        })
        .collect();
    let mut series = vec![Series {
        name: "runs (filled adhered, open rebound, x failed)".into(),
        points: pts,
        line: false,
    }];
    for (key, what) in [
        ("v_cr_m_s", "SPH v_cr"),
        ("strain_jump_estimate_m_s", "strain jump"),
        ("assadi_2003_m_s", "Assadi 2003"),
        ("schmidt_2006_m_s", "Schmidt 2006"),
    ] {
        if let Some(v) = doc[key].as_f64() {
            series.push(Series {
                name: format!("{what} {v:.0} m/s"),
                points: vec![(v, 0.0, Mark::Square)],
                line: false,
            });
        }
    }
    plot::panels(
        path,
        &format!("critical velocity of {name}"),
        &[Panel {
            title: "coefficient of restitution against impact velocity".into(),
            xlabel: "impact velocity (m/s)".into(),
            ylabel: "coefficient of restitution".into(),
            log_x: false,
            log_y: false,
            series,
        }],
        1,
    )
}
