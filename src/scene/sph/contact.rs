//! `[solver] contact`: the inter-body interaction of particles of different bodies (a repulsive
//! penalty, optionally with a cohesive zone) and which touching pairs may bond. Keys:
//! `cases/README.md` ("`[solver]`", `contact`).

use crate::scene::reader::{Res, Table};
use crate::scene::units::Kind;
use sph::config::ContactConfig;
use sph::physics::bond_activation::BondActivation;
use sph::physics::cohesive_bilinear::Bilinear;
use sph::physics::cohesive_dugdale::Dugdale;
use sph::physics::cohesive_exponential::XuNeedleman;
use sph::physics::contact::{CohesiveLaw, InterBodyLaw};
use sph::SolverConfig;

/// The `contact` key of `[solver]` table `s`: `true` (default: `c`'s contact), `false` (none) or a
/// table. `c` is the configuration read so far (spacing, smoothing length, default contact).
pub(super) fn read(s: &Table, c: &SolverConfig) -> Res<Option<ContactConfig>> {
    match s.get("contact") {
        None | Some(toml::Value::Boolean(true)) => return Ok(c.contact.clone()),
        Some(toml::Value::Boolean(false)) => return Ok(None),
        Some(_) => {}
    }
    let ct = s.table("contact")?;
    ct.allow(&[
        "distance",
        "stiffness",
        "law",
        "sigma0",
        "delta_c",
        "sigma_max",
        "delta_0",
        "delta_n",
        "file",
        "use",
        "fit",
        "activation",
        "onset",
        "damping",
        "step_factor",
        "min_step_fraction",
    ])?;
    let mut cc = c
        .contact
        .clone()
        .unwrap_or(ContactConfig::new(c.dx, Default::default()));
    if let Some(d) = ct.opt_positive("distance", Kind::Length)? {
        if d > 2.0 * c.h {
            return Err(ct.err(
                "distance",
                format!(
                    "must not exceed the kernel support 2h = {:.4e} m",
                    2.0 * c.h
                ),
            ));
        }
        cc.distance = d;
    }
    let stiffness = ct
        .opt_positive("stiffness", Kind::Dimensionless)?
        .unwrap_or(1.0);
    cc.law = read_contact_law(&ct, stiffness)?;
    if let Some(x) = ct.opt_non_negative("onset", Kind::Dimensionless)? {
        if x > 1.0 {
            return Err(ct.err(
                "onset",
                format!("expected a fraction of the contact distance in [0, 1], got {x}"),
            ));
        }
        cc.onset = x;
    }
    if let Some(x) = ct.opt_non_negative("damping", Kind::Dimensionless)? {
        cc.damping = x;
    }
    if let Some(x) = ct.opt_positive("step_factor", Kind::Dimensionless)? {
        if x > 2.0 {
            return Err(ct.err(
                "step_factor",
                format!("expected a factor in (0, 2] (2 is the leapfrog stability limit), got {x}"),
            ));
        }
        cc.step_factor = x;
    }
    min_step_fraction(&ct)?;
    cc.activation = read_activation(&ct, cc.law.cohesion().is_some())?;
    let reach = cc.law.reach(cc.distance);
    if reach > 2.0 * c.h {
        return Err(ct.err(
            "law",
            format!(
                "distance + final opening = {reach:.4e} m must not exceed the kernel \
                 support 2h = {:.4e} m",
                2.0 * c.h
            ),
        ));
    }
    Ok(Some(cc))
}

/// Default of `min_step_fraction`: the smallest contact time step, estimated at set-up from the
/// cohesive law's stiffest tangent, that a scene may need, as a fraction of the CFL step.
pub const DEFAULT_MIN_STEP_FRACTION: f64 = 0.01;

/// `[solver] contact.min_step_fraction` (default [`DEFAULT_MIN_STEP_FRACTION`]).
fn min_step_fraction(ct: &Table) -> Res<f64> {
    let x = ct
        .opt_positive("min_step_fraction", Kind::Dimensionless)?
        .unwrap_or(DEFAULT_MIN_STEP_FRACTION);
    if x > 1.0 {
        return Err(ct.err(
            "min_step_fraction",
            format!("expected a fraction of the CFL step in (0, 1], got {x}"),
        ));
    }
    Ok(x)
}

/// Refuse a cohesive law stiffer than the time step can follow at this spacing: the contact
/// step C_k √(m/k) with k = Δp^(d−1) max dT/dδ (a pair with the whole face area, m = ρ0 Δp^d of
/// the lightest material) against the CFL step C h/c_max (c_max = √(M/ρ0), the fastest
/// material). Below `min_step_fraction` of it the scene is rejected with one line naming the
/// key, the stiffness ratio to the penalty and what to do; above it the step adapts during the
/// run (`docs/sph.md#time-step`). `s` is the `[solver]` table, `c` the solver configuration.
pub(super) fn check_stiffness(s: &Table, c: &SolverConfig, materials: &[sph::Material]) -> Res<()> {
    let Some(cc) = c.contact.as_ref() else {
        return Ok(());
    };
    let (Some(zone), InterBodyLaw::Cohesive { stiffness, .. }) = (cc.law.cohesion(), &cc.law)
    else {
        return Ok(());
    };
    let slope = zone.max_slope();
    if slope <= 0.0 || materials.is_empty() {
        return Ok(());
    }
    let fraction = match s.get("contact") {
        Some(toml::Value::Table(_)) => min_step_fraction(&s.table("contact")?)?,
        _ => DEFAULT_MIN_STEP_FRACTION,
    };
    let d = c.dim.count() as i32;
    let area = c.dx.powi(d - 1);
    let k_coh = area * slope;
    let rho_min = materials
        .iter()
        .map(|m| m.rho0)
        .fold(f64::INFINITY, f64::min);
    let c_max = materials
        .iter()
        .map(|m| (m.p_wave_modulus() / m.rho0).sqrt())
        .fold(0.0, f64::max);
    let m_max = materials
        .iter()
        .map(|m| m.p_wave_modulus())
        .fold(0.0, f64::max);
    let m_min = materials
        .iter()
        .map(|m| m.p_wave_modulus())
        .fold(f64::INFINITY, f64::min);
    let k_pen =
        stiffness * sph::physics::contact::penalty_modulus(m_max, m_min) * area / cc.distance;
    let dt_coh = cc.step_factor * (rho_min * c.dx.powi(d) / k_coh).sqrt();
    let dt_cfl = c.cfl * c.h / c_max;
    let ratio = dt_coh / dt_cfl;
    if ratio >= fraction {
        return Ok(());
    }
    let what = match (s.get("contact"), cc.law.cohesion()) {
        (Some(toml::Value::Table(t)), _) if t.get("file").is_some() => format!(
            "the cohesive law of {}",
            t.get("file").and_then(|f| f.as_str()).unwrap_or("the file")
        ),
        _ => "the cohesive law".to_string(),
    };
    Err(s.err(
        "contact.law",
        format!(
            "{what} is {:.0}x stiffer than the penalty (largest tangent {k_coh:.3e} N/m against \
             {k_pen:.3e} N/m): its stable step {dt_coh:.3e} s is {ratio:.2e} of the CFL step \
             {dt_cfl:.3e} s, below solver.contact.min_step_fraction = {fraction}; rescale the law \
             to this spacing (use = \"scaled\", or `splat bridge cohesive --spacing`) or accept \
             the cost with solver.contact.min_step_fraction = {:.0e}",
            k_coh / k_pen,
            (ratio * 0.5).max(1e-12)
        ),
    ))
}

/// `[solver] contact.law` and its parameters: the penalty alone, or the penalty plus a cohesive
/// zone (Dugdale with the cold-spray SPH slides' defaults σ0 = 10 MPa, δc = 10 nm; bilinear and exponential with
/// all parameters given; or a law from a cohesive parameter file of `splat bridge cohesive`).
fn read_contact_law(ct: &Table, stiffness: f64) -> Res<InterBodyLaw> {
    let laws = ["penalty", "dugdale", "bilinear", "exponential", "file"];
    let law = ct.opt_choice("law", &laws)?.unwrap_or("penalty");
    let only = |keys: &[&str]| -> Res<()> {
        let mut all = vec![
            "distance",
            "stiffness",
            "law",
            "activation",
            "onset",
            "damping",
            "step_factor",
            "min_step_fraction",
        ];
        all.extend_from_slice(keys);
        ct.allow(&all)
    };
    let zone = match law {
        "penalty" => {
            only(&[])?;
            return Ok(InterBodyLaw::Penalty { stiffness });
        }
        "file" => {
            only(&["file", "use", "fit"])?;
            read_law_file(ct)?
        }
        "dugdale" => {
            only(&["sigma0", "delta_c"])?;
            let d = Dugdale::default();
            CohesiveLaw::Dugdale(Dugdale {
                sigma0: ct
                    .opt_positive("sigma0", Kind::Pressure)?
                    .unwrap_or(d.sigma0),
                delta_c: ct
                    .opt_positive("delta_c", Kind::Length)?
                    .unwrap_or(d.delta_c),
            })
        }
        "bilinear" => {
            only(&["sigma_max", "delta_0", "delta_c"])?;
            let delta_0 = ct.positive("delta_0", Kind::Length)?;
            let delta_c = ct.positive("delta_c", Kind::Length)?;
            if delta_c <= delta_0 {
                return Err(ct.err("delta_c", "must exceed delta_0"));
            }
            CohesiveLaw::Bilinear(Bilinear {
                sigma_max: ct.positive("sigma_max", Kind::Pressure)?,
                delta_0,
                delta_c,
            })
        }
        _ => {
            only(&["sigma_max", "delta_n"])?;
            CohesiveLaw::Exponential(XuNeedleman {
                sigma_max: ct.positive("sigma_max", Kind::Pressure)?,
                delta_n: ct.positive("delta_n", Kind::Length)?,
            })
        }
    };
    Ok(InterBodyLaw::Cohesive { stiffness, zone })
}

/// `law = "file"`: a cohesive parameter file of `splat bridge cohesive` (`file`, relative to the
/// scene file), with its optional `use` (`"raw"` or `"scaled"`) and `fit`.
fn read_law_file(ct: &Table) -> Res<CohesiveLaw> {
    let f = ct.str("file")?;
    let path = std::path::Path::new(ct.file)
        .parent()
        .unwrap_or(std::path::Path::new(""))
        .join(f);
    let cf = bridge::cohesive_file::CohesiveFile::read(&path).map_err(|e| ct.err("file", e))?;
    crate::scene::deps::record_file(&path);
    let use_ = ct.opt_choice("use", &["raw", "scaled"])?;
    let fit = ct.opt_choice("fit", &["dugdale", "bilinear", "exponential"])?;
    cf.law(use_, fit)
        .map_err(|e| ct.err("file", format!("{}: {e}", path.display())))
}

/// `[solver] contact.activation`: which pairs in contact may bond. `"contact"` (the default,
/// the cold-spray SPH slides: every pair that touches) or `"shear_instability"` (only where a particle of the pair
/// is past adiabatic shear instability, `sph::physics::bond_activation`), optionally as a table
/// `{ criterion = "shear_instability", strain_rate = "1e8 /s" }`.
fn read_activation(ct: &Table, cohesive: bool) -> Res<BondActivation> {
    let choices = ["contact", "shear_instability"];
    let (criterion, rate) = match ct.get("activation") {
        None => return Ok(BondActivation::Contact),
        Some(toml::Value::String(_)) => (ct.opt_choice("activation", &choices)?.unwrap(), None),
        Some(toml::Value::Table(_)) => {
            let a = ct.table("activation")?;
            a.allow(&["criterion", "strain_rate"])?;
            let c = a.opt_choice("criterion", &choices)?.ok_or_else(|| {
                a.err(
                    "criterion",
                    "missing; expected \"contact\" or \"shear_instability\"",
                )
            })?;
            let r = a.opt_positive("strain_rate", Kind::StrainRate)?;
            if r.is_some() && c == "contact" {
                return Err(a.err(
                    "strain_rate",
                    "only for criterion = \"shear_instability\"",
                ));
            }
            (c, r)
        }
        Some(_) => {
            return Err(ct.err(
                "activation",
                "expected \"contact\", \"shear_instability\" or a table { criterion = ..., strain_rate = ... }",
            ))
        }
    };
    if !cohesive {
        return Err(ct.err(
            "activation",
            "needs a cohesive law (law = \"dugdale\", \"bilinear\", \"exponential\" or \"file\")",
        ));
    }
    Ok(match criterion {
        "contact" => BondActivation::Contact,
        _ => BondActivation::ShearInstability {
            strain_rate: rate.unwrap_or(sph::physics::bond_activation::DEFAULT_STRAIN_RATE),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::super::{scene_with, SphScene};
    use super::*;

    fn law(sc: &SphScene) -> InterBodyLaw {
        sc.config.contact.as_ref().unwrap().law.clone()
    }

    #[test]
    fn contact_laws_read_with_units_defaults_and_errors() {
        let sc = scene_with(
            "contact = { law = \"dugdale\", sigma0 = \"20 MPa\", delta_c = \"5 nm\" }",
            "",
        )
        .unwrap();
        match law(&sc) {
            InterBodyLaw::Cohesive {
                stiffness,
                zone: CohesiveLaw::Dugdale(d),
            } => {
                assert_eq!(stiffness, 1.0);
                assert!((d.sigma0 - 2e7).abs() < 1e-6 && (d.delta_c - 5e-9).abs() < 1e-24);
            }
            other => panic!("{other:?}"),
        }
        // the cold-spray SPH slides' defaults
        let sc = scene_with("contact = { law = \"dugdale\" }", "").unwrap();
        assert_eq!(
            law(&sc),
            InterBodyLaw::Cohesive {
                stiffness: 1.0,
                zone: CohesiveLaw::Dugdale(Dugdale::default())
            }
        );
        let sc = scene_with(
            "contact = { law = \"bilinear\", sigma_max = \"1 GPa\", delta_0 = \"1 nm\", delta_c = \"8 nm\", stiffness = 2 }",
            "",
        )
        .unwrap();
        assert!(matches!(
            law(&sc),
            InterBodyLaw::Cohesive { stiffness, zone: CohesiveLaw::Bilinear(b) }
                if stiffness == 2.0 && (b.delta_c - 8e-9).abs() < 1e-24
        ));
        let sc = scene_with(
            "contact = { law = \"exponential\", sigma_max = \"1 GPa\", delta_n = \"1 nm\" }",
            "",
        )
        .unwrap();
        assert!(matches!(
            law(&sc),
            InterBodyLaw::Cohesive {
                zone: CohesiveLaw::Exponential(_),
                ..
            }
        ));
        assert_eq!(
            law(&scene_with("contact = { stiffness = 3 }", "").unwrap()),
            InterBodyLaw::Penalty { stiffness: 3.0 }
        );
        for (bad, key) in [
            ("contact = { law = \"glue\" }", "solver.contact.law"),
            ("contact = { law = \"bilinear\", sigma_max = \"1 GPa\", delta_0 = \"1 nm\" }", "delta_c"),
            ("contact = { law = \"bilinear\", sigma_max = \"1 GPa\", delta_0 = \"2 nm\", delta_c = \"1 nm\" }", "delta_c"),
            ("contact = { law = \"dugdale\", sigma0 = \"10\" }", "sigma0"),
            ("contact = { law = \"dugdale\", delta_n = \"1 nm\" }", "delta_n"),
            ("contact = { law = \"penalty\", sigma0 = \"1 MPa\" }", "sigma0"),
            ("contact = { law = \"dugdale\", delta_c = \"2 um\" }", "solver.contact.law"),
            ("contact = { activation = \"shear_instability\" }", "solver.contact.activation"),
            ("contact = { law = \"dugdale\", activation = \"sticky\" }", "solver.contact.activation"),
            ("contact = { law = \"dugdale\", activation = { criterion = \"shear_instability\", strain_rate = \"-1 /s\" } }", "solver.contact.activation.strain_rate"),
            ("contact = { law = \"dugdale\", activation = { strain_rate = \"1e8 /s\" } }", "solver.contact.activation.criterion"),
            ("contact = { law = \"dugdale\", activation = 3 }", "solver.contact.activation"),
        ] {
            let e = scene_with(bad, "").err().unwrap_or_else(|| panic!("{bad} accepted"));
            assert!(e.contains(key), "{bad}: {e}");
        }
    }

    #[test]
    fn onset_damping_and_step_factor_read_with_defaults_and_errors() {
        let cc = |extra: &str| scene_with(extra, "").unwrap().config.contact.unwrap();
        let d = cc("contact = { law = \"penalty\" }");
        assert_eq!(
            (d.onset, d.damping, d.step_factor),
            (
                sph::physics::contact::DEFAULT_ONSET,
                sph::physics::contact::DEFAULT_DAMPING,
                sph::physics::contact::DEFAULT_STEP_FACTOR
            )
        );
        let c = cc("contact = { law = \"dugdale\", onset = 0, damping = 0.5, step_factor = 0.25 }");
        assert_eq!((c.onset, c.damping, c.step_factor), (0.0, 0.5, 0.25));
        for (bad, key) in [
            ("contact = { onset = 2 }", "solver.contact.onset"),
            ("contact = { damping = -1 }", "solver.contact.damping"),
            (
                "contact = { step_factor = 3 }",
                "solver.contact.step_factor",
            ),
            (
                "contact = { min_step_fraction = 0 }",
                "solver.contact.min_step_fraction",
            ),
            ("contact = { dampin = 1 }", "damping"),
        ] {
            let e = scene_with(bad, "")
                .err()
                .unwrap_or_else(|| panic!("{bad} accepted"));
            assert!(e.contains(key), "{bad}: {e}");
        }
        assert!(scene_with("energy_tolerance = 0.05", "").is_ok());
        let e = scene_with("energy_tolerance = -1", "").err().unwrap();
        assert!(e.contains("solver.energy_tolerance"), "{e}");
    }

    #[test]
    fn bond_activation_reads_as_a_word_or_a_table() {
        let act = |extra: &str| {
            scene_with(extra, "")
                .unwrap()
                .config
                .contact
                .unwrap()
                .activation
        };
        assert_eq!(
            act("contact = { law = \"dugdale\" }"),
            BondActivation::Contact
        );
        assert_eq!(
            act("contact = { law = \"dugdale\", activation = \"shear_instability\" }"),
            BondActivation::ShearInstability {
                strain_rate: sph::physics::bond_activation::DEFAULT_STRAIN_RATE
            }
        );
        assert_eq!(
            act("contact = { law = \"dugdale\", activation = { criterion = \"shear_instability\", strain_rate = \"1e7 /s\" } }"),
            BondActivation::ShearInstability { strain_rate: 1e7 }
        );
    }
}
