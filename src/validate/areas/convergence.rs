//! Run time against error: `splat convergence` on the default cold-spray impact
//! (`cases/default.toml`) and on the Wilkins-Guinan Taylor bar (`cases/taylor_bar.toml`), a grid
//! of particle spacing × CFL number; each run's error against the converged answer (the
//! Richardson extrapolation of the three finest spacings, per quantity in the asymptotic range;
//! the finest run for the others), plotted against wall time with the Pareto front marked and the
//! recommended setting named, and per quantity its observed order and grid convergence index.

use super::read_json;
use crate::validate::plot::{self, Series};
use crate::validate::report::{num, pct, FreeTable, Row, Section};
use crate::validate::Ctx;
use anyhow::Result;
use serde_json::Value;

struct Study {
    name: &'static str,
    scene: &'static str,
    spacing: &'static str,
    cfl: &'static str,
    fig: &'static str,
}

pub fn run(ctx: &Ctx) -> Result<Section> {
    let mut s = Section::new("convergence", "Run time against error");
    let studies = if ctx.quick {
        [
            Study {
                name: "default cold-spray impact (20 µm Cu at 500 m/s)",
                scene: "cases/default.toml",
                spacing: "3 um,2.5 um,2 um",
                cfl: "0.3",
                fig: "convergence_default.png",
            },
            Study {
                name: "Wilkins-Guinan Taylor bar",
                scene: "cases/taylor_bar.toml",
                spacing: "0.8 mm,0.72 mm,0.64 mm",
                cfl: "0.4",
                fig: "convergence_taylor.png",
            },
        ]
    } else {
        [
            Study {
                name: "default cold-spray impact (20 µm Cu at 500 m/s)",
                scene: "cases/default.toml",
                spacing: "2.5 um,2 um,1.5 um",
                cfl: "0.2,0.3,0.4",
                fig: "convergence_default.png",
            },
            Study {
                name: "Wilkins-Guinan Taylor bar",
                scene: "cases/taylor_bar.toml",
                spacing: "0.8 mm,0.56 mm,0.4 mm",
                cfl: "0.2,0.3,0.4",
                fig: "convergence_taylor.png",
            },
        ]
    };
    s.intro = "`splat convergence SCENE --spacing ... --cfl ...`: every run's quantities (max plastic strain, flattening ratio, crater depth; for the Taylor bar final length, radius and max plastic strain) against the converged answer: per quantity, the three finest spacings at the smallest CFL give the observed order of convergence, the Richardson-extrapolated value and Roache's grid convergence index (Celik et al. 2008 procedure). A quantity that converges monotonically with an order in 0.5-4 is judged against its extrapolated value; the others are judged against the finest, smallest-CFL run and left out of a run's error and of the recommendation. A run's error is the largest relative error of its converging quantities (of all quantities, against the finest run, when none converges). Pareto front: no other run is both faster and more accurate. Recommended: the cheapest run on the front within the command's tolerance (5 %); none when no quantity converges.".into();
    let mut data = serde_json::Map::new();
    for st in &studies {
        let res = (|| -> Result<Value> {
            let dir = ctx.scratch(&format!("convergence-{}", st.fig.trim_end_matches(".png")))?;
            ctx.splat(&[
                "convergence".into(),
                ctx.root.join(st.scene).display().to_string(),
                "--spacing".into(),
                st.spacing.into(),
                "--cfl".into(),
                st.cfl.into(),
                "--out".into(),
                dir.display().to_string(),
                "--quiet".into(),
            ])?;
            read_json(&dir.join("convergence.json"))
        })();
        let v = match res {
            Ok(v) => v,
            Err(e) => {
                s.rows.push(Row::failed(
                    &format!("{}: convergence study", st.name),
                    "≤ 5 %",
                    "splat convergence",
                    &format!("{e:#}"),
                ));
                continue;
            }
        };
        let runs = v["runs"].as_array().cloned().unwrap_or_default();
        let pareto: Vec<usize> = v["pareto"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|x| x.as_u64().map(|x| x as usize))
                    .collect()
            })
            .unwrap_or_default();
        let rec = v["recommended"].as_u64().map(|x| x as usize);
        // A run's error: `max_rel_error` (the largest of its quantities' relative errors).
        let err_of = |r: &Value| r["max_rel_error"].as_f64().or_else(|| r["error"].as_f64());
        let mut qnames: Vec<String> = runs
            .first()
            .and_then(|r| r["quantities"].as_object())
            .map(|o| o.keys().cloned().collect())
            .unwrap_or_default();
        qnames.sort();
        let mut header = vec![
            "spacing".to_string(),
            "CFL".into(),
            "particles".into(),
            "steps".into(),
            "wall (s)".into(),
            "error".into(),
        ];
        header.extend(qnames.iter().cloned());
        header.push("".into());
        let mut t = FreeTable {
            caption: format!(
                "**{}** (`{}`, spacing {}, CFL {}):",
                st.name, st.scene, st.spacing, st.cfl
            ),
            header,
            rows: vec![],
        };
        let mut all = Vec::new();
        let mut front = Vec::new();
        for (i, r) in runs.iter().enumerate() {
            let sp = r["spacing_m"].as_f64().unwrap_or(f64::NAN);
            let unit = if sp < 1e-4 { (1e6, "µm") } else { (1e3, "mm") };
            let mut row = vec![
                format!("{} {}", num(sp * unit.0), unit.1),
                r["cfl"].as_f64().map(num).unwrap_or("—".into()),
                r["particles"].to_string(),
                r["steps"].to_string(),
                r["wall_s"]
                    .as_f64()
                    .map(|w| format!("{w:.1}"))
                    .unwrap_or("—".into()),
                if r["completed"].as_bool() == Some(false)
                    && r["status"].as_str() != Some("energy_tolerance_exceeded")
                {
                    format!("failed: {}", r["error"])
                } else {
                    err_of(r).map(pct).unwrap_or("—".into())
                },
            ];
            for q in &qnames {
                let val = r["quantities"][q].as_f64().map(num).unwrap_or("—".into());
                let e = r["rel_errors"][q]
                    .as_f64()
                    .map(|e| format!(" ({})", pct(e)))
                    .unwrap_or_default();
                row.push(format!("{val}{e}"));
            }
            let mut mark = Vec::new();
            if pareto.contains(&i) {
                mark.push("Pareto");
            }
            if Some(i) == rec {
                mark.push("**recommended**");
            }
            let is_ref = (sp - v["reference"]["spacing_m"].as_f64().unwrap_or(-1.0)).abs() < 1e-15
                && (r["cfl"].as_f64().unwrap_or(-1.0)
                    - v["reference"]["cfl"].as_f64().unwrap_or(-2.0))
                .abs()
                    < 1e-12;
            if is_ref {
                mark.push("reference");
            }
            row.push(mark.join(", "));
            t.rows.push(row);
            if let (Some(w), Some(e)) = (r["wall_s"].as_f64(), err_of(r)) {
                all.push((w, e.max(1e-6)));
                if pareto.contains(&i) {
                    front.push((w, e.max(1e-6)));
                }
            }
        }
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        s.tables.push(t);
        let mut xt = FreeTable {
            caption: format!(
                "**{}**: per quantity, the three finest spacings at the smallest CFL:",
                st.name
            ),
            header: [
                "quantity",
                "behaviour",
                "observed order",
                "extrapolated",
                "GCI (finest)",
                "spread of 3",
                "errors against",
            ]
            .map(String::from)
            .to_vec(),
            rows: vec![],
        };
        let mut converging = 0;
        for q in &qnames {
            let r = &v["extrapolation"][q];
            let x = &r["extrapolation"];
            let conv = r["judged_against"].as_str() == Some("richardson");
            converging += conv as usize;
            xt.rows.push(vec![
                q.clone(),
                x["behaviour"]
                    .as_str()
                    .map(|b| b.replace('_', " "))
                    .unwrap_or("fewer than 3 spacings".into()),
                x["order"]
                    .as_f64()
                    .map(|p| format!("{p:.2}"))
                    .unwrap_or("—".into()),
                x["extrapolated"].as_f64().map(num).unwrap_or("—".into()),
                x["gci_fine"].as_f64().map(pct).unwrap_or("—".into()),
                x["spread"].as_f64().map(pct).unwrap_or("—".into()),
                if conv {
                    "extrapolated value".into()
                } else {
                    "finest run (not converging)".into()
                },
            ]);
        }
        s.tables.push(xt);
        s.notes.push(format!(
            "{}: {converging} of {} quantities in the asymptotic range over {}.",
            st.name,
            qnames.len(),
            st.spacing
        ));
        if let Some(i) = rec {
            let r = &runs[i];
            let e = err_of(r).unwrap_or(f64::NAN);
            let name = format!(
                "spacing {} m, CFL {}",
                num(r["spacing_m"].as_f64().unwrap_or(f64::NAN)),
                num(r["cfl"].as_f64().unwrap_or(f64::NAN))
            );
            let is_ref = Some(i as u64) == v["reference"]["index"].as_u64();
            let mut row = Row::at_most(&format!("{}: recommended setting ({name}), largest relative error of the converging quantities against their extrapolated values", st.name), "", 0.05, "Richardson extrapolation of the three finest spacings (Roache 1994; Celik et al. 2008)", e, "discretisation error of the spacing × CFL study, at most the `splat convergence --tolerance` default (5 %)");
            if is_ref {
                row = row.note("the finest, smallest-CFL run itself is the cheapest within 5 %");
            }
            s.rows.push(row);
            s.notes.push(format!("{}: recommended setting **{name}**, {:.1} s wall against {:.1} s for the reference.", st.name, r["wall_s"].as_f64().unwrap_or(f64::NAN), runs.iter().map(|r| r["wall_s"].as_f64().unwrap_or(0.0)).fold(0.0, f64::max)));
        } else {
            s.rows.push(Row::check(
                &format!("{}: recommended setting", st.name),
                "one named",
                "splat convergence: a run within 5 % of the extrapolated values of the converging quantities",
                if converging == 0 {
                    "none: no quantity is in the asymptotic range"
                } else {
                    "none: no run on the Pareto front is within 5 %"
                },
                false,
                "discretisation error of the spacing × CFL study within 5 %",
            ));
        }
        let fig = ctx.fig_dir().join(st.fig);
        let series = vec![
            Series {
                name: "runs".into(),
                points: all,
                line: false,
                marker: 5,
            },
            Series {
                name: "Pareto front".into(),
                points: front,
                line: true,
                marker: 3,
            },
        ];
        match plot::xy(
            &fig,
            &format!("{}: error against run time", st.name),
            "wall time (s)",
            "largest relative error vs converged",
            &series,
            true,
            true,
        ) {
            Ok(()) => s.figures.push((
                format!("report/{}", st.fig),
                format!(
                    "{}: error against the converged answer vs wall time, Pareto front joined",
                    st.name
                ),
            )),
            Err(e) => s.notes.push(format!("figure {} not drawn: {e:#}", st.fig)),
        }
        data.insert(st.scene.into(), v);
    }
    s.data = data.into();
    Ok(s)
}
