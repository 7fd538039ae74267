//! Studies over many runs through the `splat` command, on the fast cold-spray case
//! (`cases/coldspray_cu_fast.toml`: 10 µm OFHC Cu on Cu, quarter model, 1 µm spacing):
//! - `splat sweep` runs the variants of a velocity range, writes the table and reuses the finished
//!   runs on a second call;
//! - `splat critical-velocity` brackets a change of the adhesion verdict (rebound at the low end,
//!   adhered at the high end, both checked in the runs it records);
//! - the empirical critical velocities against the numbers the formulas give for Cu
//!   (docs/references.md#benchmark-reference-values): Schmidt et
//!   al. 2006 about 490-506 m/s for σ_TS 220-250 MPa, Assadi et al. 2003 about 640 m/s;
//! - `splat stress` (2 × 2 grid) and `splat convergence` (3 spacings, so that the Richardson extrapolation applies) write their JSON with the
//!   keys of the interface documented in cases/README.md ("Studies over many runs").

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("splat-studies-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn case() -> PathBuf {
    root().join("cases").join("coldspray_cu_fast.toml")
}

/// Run `splat ARGS`; panics with its output on failure; returns stdout.
fn splat(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_splat"))
        .args(args)
        .output()
        .expect("running splat");
    assert!(
        o.status.success(),
        "splat {args:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn json(path: &Path) -> Value {
    let text =
        std::fs::read_to_string(path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

fn has_keys(v: &Value, keys: &[&str], what: &str) {
    for k in keys {
        assert!(v.get(*k).is_some(), "{what} lacks `{k}`: {v}");
    }
}

#[test]
fn sweep_runs_the_range_writes_the_table_and_reuses_finished_runs() {
    let out = scratch("sweep");
    let o = out.to_str().unwrap();
    let c = case();
    let args = [
        "sweep",
        c.to_str().unwrap(),
        "--set",
        "body.particle.velocity=200..600/400",
        "--set",
        "solver.end_time=\"40 ns\"",
        "--out",
        o,
        "--quiet",
    ];
    splat(&args);
    let doc = json(&out.join("sweep.json"));
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for (r, v) in runs.iter().zip([200.0, 600.0]) {
        assert_eq!(r["status"], "completed", "{r}");
        assert_eq!(r["values"]["body.particle.velocity"].as_f64(), Some(v));
        assert_eq!(r["reused"], false);
        // The override reached the run: its summary's impact velocity (downward along z).
        let s = json(&PathBuf::from(r["dir"].as_str().unwrap()).join("summary.json"));
        assert_eq!(
            s["bodies"]["particle"]["impact_velocity_m_s"].as_f64(),
            Some(-v)
        );
        assert!(
            r["bodies"]["particle"]["max_plastic_strain"]
                .as_f64()
                .unwrap()
                > 0.0
        );
        assert!(r["bodies"]["substrate"]["crater_depth_m"]
            .as_f64()
            .is_some());
    }
    // A faster impact deforms more.
    let eps = |i: usize| {
        runs[i]["bodies"]["particle"]["max_plastic_strain"]
            .as_f64()
            .unwrap()
    };
    assert!(eps(1) > eps(0), "{} vs {}", eps(1), eps(0));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    assert!(
        lines[0].starts_with("body.particle.velocity (m/s),status"),
        "{}",
        lines[0]
    );
    for col in [
        "particle.verdict",
        "particle.coefficient_of_restitution",
        "particle.flattening_ratio",
        "substrate.crater_depth_m",
        "particle.max_plastic_strain",
    ] {
        assert!(
            lines[0].contains(col),
            "sweep.csv lacks {col}: {}",
            lines[0]
        );
    }
    assert!(out.join("sweep.png").exists());
    // Second call: nothing runs again.
    splat(&args);
    let doc2 = json(&out.join("sweep.json"));
    for (a, b) in doc2["runs"].as_array().unwrap().iter().zip(runs) {
        assert_eq!(a["reused"], true, "{a}");
        assert_eq!(a["bodies"], b["bodies"]);
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn critical_velocity_brackets_a_change_of_verdict() {
    let out = scratch("vcr");
    let c = case();
    // coldspray_cu_fast has the penalty contact only: the command switches the Dugdale zone of the
    // cold-spray SPH slides on. Rebound at 200 m/s and adhesion at 700 m/s are checked by
    // tests/coldspray_impact.rs; here the bisection must keep a bracket with both.
    splat(&[
        "critical-velocity",
        c.to_str().unwrap(),
        "--lo",
        "200 m/s",
        "--hi",
        "700 m/s",
        "--scan",
        "2",
        "--tolerance",
        "200 m/s",
        "--jobs",
        "2",
        "--threads",
        "1",
        "--set",
        "solver.end_time=\"50 ns\"",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let doc = json(&out.join("critical_velocity.json"));
    has_keys(
        &doc,
        &[
            "v_cr_m_s",
            "bracket",
            "runs",
            "strain_jump_estimate_m_s",
            "assadi_2003_m_s",
            "schmidt_2006_m_s",
            "sources",
        ],
        "critical_velocity.json",
    );
    let b: Vec<f64> = doc["bracket"]
        .as_array()
        .unwrap_or_else(|| panic!("no bracket: {doc}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(b[0] >= 200.0 && b[1] <= 700.0 && b[1] > b[0], "{b:?}");
    assert!(
        b[1] - b[0] <= 200.0,
        "bracket {b:?} wider than the tolerance"
    );
    assert!(
        doc["runs"].as_array().unwrap().len() >= 4,
        "no bisection step ran"
    );
    let verdict_at = |v: f64| -> String {
        let r = doc["runs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| (r["velocity_m_s"].as_f64().unwrap() - v).abs() < 1e-6)
            .unwrap_or_else(|| panic!("no run at {v} m/s"));
        assert_eq!(r["status"], "completed");
        // Read the verdict from the run's own summary, not from the command's table.
        let s = json(&PathBuf::from(r["dir"].as_str().unwrap()).join("summary.json"));
        s["bodies"]["particle"]["verdict"]
            .as_str()
            .unwrap()
            .to_string()
    };
    assert_eq!(verdict_at(b[0]), "rebound");
    assert_eq!(verdict_at(b[1]), "adhered");
    let v = doc["v_cr_m_s"].as_f64().unwrap();
    assert!((v - 0.5 * (b[0] + b[1])).abs() < 1e-9);
    // The strain-jump estimate is a velocity of the scan or null with a reason.
    if doc["strain_jump_estimate_m_s"].is_null() {
        assert!(!doc["strain_jump_note"].as_str().unwrap().is_empty());
    }
    assert!(std::fs::read_to_string(out.join("critical_velocity.md"))
        .unwrap()
        .contains("Schmidt"));
    let _ = std::fs::remove_dir_all(&out);
}

fn empirical(tensile: &str) -> Value {
    let c = case();
    let text = splat(&[
        "critical-velocity",
        c.to_str().unwrap(),
        "--empirical-only",
        "--set",
        "body.particle.temperature=\"293 K\"",
        "--set",
        &format!("critical_velocity.tensile_strength=\"{tensile}\""),
    ]);
    serde_json::from_str(&text).unwrap()
}

#[test]
fn empirical_critical_velocities_match_the_published_cu_numbers() {
    // docs/references.md#benchmark-reference-values: Schmidt et al. 2006 give about 490-506 m/s for
    // Cu with σ_TS 220-250 MPa; Assadi et al. 2003's fit gives about 640 m/s for Cu. Impact at
    // T_R = 293 K. OFHC Cu of the library: ρ 8960, c_p 383, T_m 1356 K.
    let lo = empirical("220 MPa");
    let hi = empirical("250 MPa");
    let s_lo = lo["schmidt_2006_m_s"].as_f64().unwrap();
    let s_hi = hi["schmidt_2006_m_s"].as_f64().unwrap();
    assert!((s_lo - 490.0).abs() < 3.0, "Schmidt at 220 MPa: {s_lo}");
    assert!((s_hi - 506.0).abs() < 3.0, "Schmidt at 250 MPa: {s_hi}");
    let a = lo["assadi_2003_m_s"].as_f64().unwrap();
    assert!((a - 640.0).abs() < 5.0, "Assadi at 220 MPa: {a}");
    assert_eq!(lo["inputs"]["density_kg_m3"].as_f64(), Some(8960.0));
    assert_eq!(lo["inputs"]["melting_temperature_k"].as_f64(), Some(1356.0));
}

#[test]
fn stress_grid_and_convergence_write_the_plan_keys() {
    let out = scratch("stress");
    let c = case();
    splat(&[
        "stress",
        c.to_str().unwrap(),
        "--velocities",
        "300,700 m/s",
        "--spacings",
        "1.5 um,1 um",
        "--cfl",
        "0.3",
        "--set",
        "solver.end_time=\"30 ns\"",
        "--out",
        out.join("stress").to_str().unwrap(),
        "--quiet",
    ]);
    let doc = json(&out.join("stress").join("stress.json"));
    has_keys(&doc, &["scene", "runs"], "stress.json");
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for r in runs {
        has_keys(
            r,
            &[
                "velocity_m_s",
                "spacing_m",
                "cfl",
                "completed",
                "failure",
                "energy_error",
                "max_density_ratio",
                "min_dt_s",
                "max_plastic_strain",
                "wall_s",
            ],
            "stress run",
        );
        assert_eq!(r["completed"], true, "{r}");
        assert!(r["failure"].is_null());
        let d = r["max_density_ratio"].as_f64().unwrap();
        assert!(d > 1.0 && d < 1.5, "density ratio {d}");
        assert!(r["min_dt_s"].as_f64().unwrap() > 0.0);
        assert!(r["energy_error"].as_f64().unwrap() < 0.05);
    }
    // The faster impact compresses more (Hugoniot: ρ/ρ0 grows with the particle velocity).
    let d = |v: f64, dx: f64| {
        runs.iter()
            .find(|r| {
                r["velocity_m_s"] == v && (r["spacing_m"].as_f64().unwrap() - dx).abs() < 1e-12
            })
            .unwrap()["max_density_ratio"]
            .as_f64()
            .unwrap()
    };
    assert!(d(700.0, 1e-6) > d(300.0, 1e-6));
    assert!(out.join("stress").join("stress.csv").exists());
    assert!(out.join("stress").join("stress.png").exists());

    splat(&[
        "convergence",
        c.to_str().unwrap(),
        "--spacing",
        "2 um,1.5 um,1 um",
        "--cfl",
        "0.3",
        "--set",
        "solver.end_time=\"30 ns\"",
        "--out",
        out.join("conv").to_str().unwrap(),
        "--quiet",
    ]);
    let doc = json(&out.join("conv").join("convergence.json"));
    has_keys(
        &doc,
        &[
            "scene",
            "runs",
            "extrapolation",
            "reference",
            "pareto",
            "recommended",
        ],
        "convergence.json",
    );
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    for r in runs {
        has_keys(
            r,
            &[
                "spacing_m",
                "cfl",
                "particles",
                "steps",
                "wall_s",
                "completed",
                "error",
                "quantities",
                "rel_errors",
            ],
            "convergence run",
        );
        for q in [
            "particle.max_plastic_strain",
            "particle.flattening_ratio",
            "substrate.crater_depth_m",
        ] {
            assert!(r["quantities"][q].as_f64().is_some(), "{q} missing: {r}");
        }
    }
    assert_eq!(doc["reference"]["spacing_m"].as_f64(), Some(1e-6));
    assert_eq!(doc["reference"]["cfl"].as_f64(), Some(0.3));
    let rf = doc["reference"]["index"].as_u64().unwrap() as usize;
    let q = |i: usize, name: &str| runs[i]["quantities"][name].as_f64().unwrap();
    // Every error is the distance from the quantity's reference value: the Richardson
    // extrapolation where the quantity converges, else the finest run's value.
    let mut converging = 0;
    for (name, x) in doc["extrapolation"].as_object().unwrap() {
        let v0 = x["reference_value"].as_f64().unwrap();
        match x["judged_against"].as_str().unwrap() {
            "richardson" => {
                converging += 1;
                let ex = &x["extrapolation"];
                assert_eq!(ex["extrapolated"].as_f64(), Some(v0), "{x}");
                let p = ex["order"].as_f64();
                assert!(
                    p.is_none_or(|p| (0.5..=4.0).contains(&p)),
                    "{name}: order {p:?}"
                );
            }
            "finest_run" => assert_eq!(v0, q(rf, name), "{name}"),
            other => panic!("{name}: judged against {other}"),
        }
        for (i, r) in runs.iter().enumerate() {
            let e = r["rel_errors"][name].as_f64().unwrap();
            assert!(
                (e - (q(i, name) - v0).abs() / v0.abs()).abs() < 1e-12,
                "{name} {i}"
            );
        }
    }
    // a setting is recommended only for converging quantities
    if converging == 0 {
        assert!(doc["recommended"].is_null(), "{doc}");
    }
    if let Some(i) = doc["recommended"].as_u64() {
        assert!(doc["pareto"]
            .as_array()
            .unwrap()
            .iter()
            .any(|x| x.as_u64() == Some(i)));
        assert!(runs[i as usize]["max_rel_error"].as_f64().unwrap() <= 0.05);
    }
    assert!(runs[0]["particles"].as_u64() < runs[1]["particles"].as_u64());
    assert!(out.join("conv").join("convergence.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_failing_variant_is_recorded_and_the_study_goes_on() {
    // The particle is sent upward at 200 m/s, away from the substrate, with two values of
    // solver.domain: a box holding everything, and one whose top is at z = 12 µm. The particle's
    // top lattice layer is at z = 10.5 µm, so it leaves that box after 1.5 µm / 200 m/s = 7.5 ns:
    // that run must fail there, with the solver's reason, and the other complete.
    let out = scratch("fail");
    let c = case();
    splat(&[
        "sweep",
        c.to_str().unwrap(),
        "--set",
        "solver.end_time=\"10 ns\"",
        "--set",
        "body.particle.velocity=[\"0 m/s\",\"0 m/s\",\"200 m/s\"]",
        "--vary",
        "solver.domain={min = [\"0 um\", \"0 um\", \"-20 um\"], max = [\"30 um\", \"30 um\", \"30 um\"]},\
         {min = [\"0 um\", \"0 um\", \"-20 um\"], max = [\"30 um\", \"30 um\", \"12 um\"]}",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let doc = json(&out.join("sweep.json"));
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["status"], "completed", "{}", runs[0]);
    assert_eq!(runs[1]["status"], "failed", "{}", runs[1]);
    let why = runs[1]["error"].as_str().unwrap_or("");
    assert!(
        why.contains("blow-up at t =") && why.contains("left the domain"),
        "failure reason: {why}"
    );
    let t = runs[1]["time_s"].as_f64().unwrap();
    assert!(
        (t - 7.5e-9).abs() < 0.2e-9,
        "failed at t = {t} s, expected about 7.5 ns"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn seed000_velocity_range_fast_cases_run_and_close_energy() {
    // Analyses 2 (Al-12Si on mild steel) and 4 (Al on Al) of the cold-spray SPH slides, fast
    // variants, as a sweep over the two ends of the slides' range 500-1000 m/s: every run
    // completes, energy closes with the cohesive work included, and the faster impact flattens the
    // particle more.
    for case in [
        "seed000_al12si_mild_steel_fast.toml",
        "seed000_al_al_velocity_range_fast.toml",
    ] {
        let out = scratch(case);
        let c = root().join("cases").join(case);
        splat(&[
            "sweep",
            c.to_str().unwrap(),
            "--set",
            "body.particle.velocity=500..1000/500",
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        let doc = json(&out.join("sweep.json"));
        let runs = doc["runs"].as_array().unwrap();
        assert_eq!(runs.len(), 2);
        for r in runs {
            assert_eq!(r["status"], "completed", "{case}: {r}");
            let e = r["energy_error"].as_f64().unwrap();
            assert!(e < 0.01, "{case}: energy error {e}");
        }
        let flat = |i: usize| {
            runs[i]["bodies"]["particle"]["flattening_ratio"]
                .as_f64()
                .unwrap()
        };
        assert!(
            flat(1) > flat(0) && flat(0) > 1.0,
            "{case}: {} {}",
            flat(0),
            flat(1)
        );
        // Empirical estimates from the case's material: recomputed here from the inputs the
        // command reports (Assadi 2003 in g/cm3, degC, MPa; Schmidt 2006 in SI).
        let text = splat(&["critical-velocity", c.to_str().unwrap(), "--empirical-only"]);
        let emp: Value = serde_json::from_str(&text).unwrap();
        let i = &emp["inputs"];
        let (rho, tm, ti) = (
            i["density_kg_m3"].as_f64().unwrap(),
            i["melting_temperature_k"].as_f64().unwrap(),
            i["impact_temperature_k"].as_f64().unwrap(),
        );
        let (su, st, cp) = (
            i["ultimate_strength_pa"].as_f64().unwrap(),
            i["tensile_strength_pa"].as_f64().unwrap(),
            i["specific_heat_j_kg_k"].as_f64().unwrap(),
        );
        let assadi =
            667.0 - 14.0 * rho / 1e3 + 0.08 * (tm - 273.15) + 0.1 * su / 1e6 - 0.4 * (ti - 273.15);
        let schmidt = (1.2 * 4.0 * st * (1.0 - (ti - 293.0) / (tm - 293.0)) / rho
            + 0.3 * cp * (tm - ti))
            .sqrt();
        assert!((emp["assadi_2003_m_s"].as_f64().unwrap() - assadi).abs() < 1e-6);
        assert!((emp["schmidt_2006_m_s"].as_f64().unwrap() - schmidt).abs() < 1e-6);
        let _ = std::fs::remove_dir_all(&out);
    }
}

#[test]
fn shear_instability_activation_gives_the_deposition_window_a_lower_end() {
    // Analysis 2 of the cold-spray SPH slides, fast variant (10 µm Al-12Si on mild steel,
    // MD-calibrated Al/Al bond). A cohesive zone of constant strength holds the particle at any
    // speed once it holds it at one, so it cannot give a critical velocity; with the bond activated
    // only where the interface material is past adiabatic shear instability
    // (sph/src/physics/bond_activation.rs) the slow impact rebounds and the fast one stays bonded,
    // while the same zone activated on every contact holds the slow particle too.
    let c = root()
        .join("cases")
        .join("seed000_al12si_mild_steel_fast.toml");
    let run = |tag: &str, v: f64, extra: &[&str]| -> Value {
        let out = scratch(tag);
        let vel = format!("body.particle.velocity=[\"0 m/s\", \"0 m/s\", \"-{v} m/s\"]");
        let mut args = vec![
            "run",
            c.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--set",
            &vel,
        ];
        args.extend_from_slice(extra);
        splat(&args);
        let s = json(&out.join("summary.json"));
        let _ = std::fs::remove_dir_all(&out);
        s
    };
    let verdict = |s: &Value| {
        s["bodies"]["particle"]["verdict"]
            .as_str()
            .unwrap()
            .to_string()
    };
    let slow = run("act-slow", 250.0, &[]);
    let fast = run("act-fast", 700.0, &[]);
    let every_contact = run(
        "act-contact",
        250.0,
        &[
            "--set",
            // The sharp penalty onset: with the default smooth onset (0.1 d_c) this slow
            // contact-activated bond releases (21 pairs, rebound); that sensitivity of the bond
            // to the onset is open (docs/sph.md, contact onset).
            "solver.contact={law=\"file\", file=\"cohesive/al_al_111_2.5um.toml\", activation=\"contact\", onset=0}",
        ],
    );
    assert_eq!(verdict(&slow), "rebound", "{}", slow["bodies"]["particle"]);
    assert_eq!(verdict(&fast), "adhered", "{}", fast["bodies"]["particle"]);
    assert_eq!(
        verdict(&every_contact),
        "adhered",
        "{}",
        every_contact["bodies"]["particle"]
    );
    // the fast impact has bonds holding at the end; the slow one none
    assert_eq!(
        slow["energy"]["cohesive_pairs_active"], 0,
        "{}",
        slow["energy"]
    );
    assert!(fast["energy"]["cohesive_pairs_active"].as_u64().unwrap() > 0);
    // energy closes with the cohesive work included
    for s in [&slow, &fast, &every_contact] {
        let e = s["energy"]["max_abs_total_error"].as_f64().unwrap();
        assert!(e < 0.01, "energy error {e}");
    }
}
