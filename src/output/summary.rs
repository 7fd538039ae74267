//! `summary.json`: what a run did and where it ended. SI units, named in the keys.

use super::write_atomic;
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use sph::analysis::jetting::JettingMetrics;
use std::collections::BTreeMap;
use std::path::Path;

/// What became of a body that moved at t = 0, judged at the end of the run from its mass-centre
/// velocity v along the impact axis (against its initial v0) and its gap to the other bodies
/// (`gap_m`; separated when it is > 0 or nothing is within the kernel support 2h, and no active
/// cohesive pair joins it to another body).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// `"rebound"`: separated and moving back (v v0 < 0).
    Rebound,
    /// `"no_contact"`: separated and still moving along v0 (it has not arrived).
    NoContact,
    /// `"adhered"`: anything else (in contact, or separated at rest).
    Adhered,
}

impl Verdict {
    /// The verdict of a moving body: `separated` from every other body, mass-centre velocity `v`
    /// now and `v0` at t = 0 along the impact axis.
    pub fn judge(separated: bool, v: f64, v0: f64) -> Verdict {
        if separated && v * v0 < 0.0 {
            Verdict::Rebound
        } else if separated && v * v0 > 0.0 {
            // still moving on towards the other bodies without touching any
            Verdict::NoContact
        } else {
            Verdict::Adhered
        }
    }

    /// The name written in `summary.json` (`rebound`, `no_contact`, `adhered`).
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Rebound => "rebound",
            Verdict::NoContact => "no_contact",
            Verdict::Adhered => "adhered",
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// How a run ended, as `summary.json` and the study records give it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// `"completed"`: the run reached its end time with its energy balance within
    /// `solver.energy_tolerance`.
    Completed,
    /// `"energy_tolerance_exceeded"`: the run reached its end time, but the largest energy
    /// balance error over the sampled steps (`energy.max_abs_total_error`) exceeded
    /// `solver.energy_tolerance`; the outputs are complete, the numbers are suspect.
    EnergyToleranceExceeded,
    /// `"max_steps"`: the run was stopped by `solver.max_steps` before its end time; the outputs
    /// are complete up to there.
    MaxSteps,
    /// `"interrupted"`: stopped by SIGINT or SIGTERM before its end time; a checkpoint of the
    /// state it reached is in the folder and `splat run --resume` continues it exactly.
    Interrupted,
    /// `"failed"`: the solver stopped it (blow-up, a particle out of the domain, ...); `error`
    /// says where and why, and the outputs hold everything up to then.
    Failed,
    /// `"error"`: no summary at all (the scene was rejected or the process died). Only the study
    /// runner records this; a run's own `summary.json` never holds it.
    Error,
}

impl RunStatus {
    /// The name written in the JSON files (`completed`, `energy_tolerance_exceeded`,
    /// `max_steps`, `interrupted`, `failed`, `error`).
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Completed => "completed",
            RunStatus::EnergyToleranceExceeded => "energy_tolerance_exceeded",
            RunStatus::MaxSteps => "max_steps",
            RunStatus::Interrupted => "interrupted",
            RunStatus::Failed => "failed",
            RunStatus::Error => "error",
        }
    }
}

impl RunStatus {
    /// The run reached its end time and wrote every output (completed, or completed with an
    /// energy error above the tolerance).
    pub fn reached_end(self) -> bool {
        matches!(
            self,
            RunStatus::Completed | RunStatus::EnergyToleranceExceeded
        )
    }

    /// The status of a run that did not fail: `max_steps` when it stopped before `end_time`
    /// (s) at `time` (s), else `energy_tolerance_exceeded` when the largest energy error
    /// `max_error` passed `tolerance`, else `completed`.
    pub fn of_finished_run(time: f64, end_time: f64, max_error: f64, tolerance: f64) -> RunStatus {
        if time < end_time {
            RunStatus::MaxSteps
        } else if max_error > tolerance {
            RunStatus::EnergyToleranceExceeded
        } else {
            RunStatus::Completed
        }
    }
}

impl std::fmt::Display for RunStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Per-body statistics at the end of the run.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct BodySummary {
    pub particles: usize,
    pub mass_kg: f64,
    /// Mass-centre position (m).
    pub centre_m: [f64; 3],
    /// Mass-centre velocity (m/s).
    pub velocity_m_s: [f64; 3],
    /// Bounding box of the body's particle positions (m); in a symmetric model, of the modelled part.
    pub extent_min_m: [f64; 3],
    pub extent_max_m: [f64; 3],
    /// Largest distance of a particle from the impact axis (m).
    pub max_radius_m: f64,
    /// `max_radius_m` over its value at t = 0: the flattening ratio for an impacting particle.
    pub flattening_ratio: f64,
    /// Height along the impact axis now over at t = 0 (extent along z in 3D, y in 2D).
    pub height_ratio: f64,
    pub max_plastic_strain: f64,
    pub max_temperature_k: f64,
    /// Mass-weighted mean temperature (K).
    pub mean_temperature_k: f64,
    /// Mass-centre displacement along the impact axis since t = 0 (m).
    #[serde(default)]
    pub displacement_m: f64,
    /// Initial mass-centre velocity along the impact axis (m/s).
    #[serde(default)]
    pub impact_velocity_m_s: f64,
    /// For a body that moved at t = 0: the [`Verdict`] (rebound, adhered or no contact). None for
    /// bodies initially at rest.
    #[serde(default)]
    pub verdict: Option<Verdict>,
    /// −v(end)/v(0) of the mass centre along the impact axis (moving bodies only).
    #[serde(default)]
    pub coefficient_of_restitution: Option<f64>,
    /// Smallest particle distance to another body minus the contact distance (m); None when
    /// nothing is within the kernel support 2h.
    #[serde(default)]
    pub gap_m: Option<f64>,
    /// Recoverable elastic strain energy Σ m [S:S/(4Gρ) + P²/(2Kρ)] (J).
    #[serde(default)]
    pub elastic_energy_j: f64,
    /// Its deviatoric part Σ m S:S/(4Gρ) (J).
    #[serde(default)]
    pub elastic_energy_deviatoric_j: f64,
    /// Σ ½ m v² (J).
    #[serde(default)]
    pub kinetic_j: f64,
    /// Σ m e (J).
    #[serde(default)]
    pub internal_j: f64,
    /// kinetic / internal (None if internal ≤ 0).
    #[serde(default)]
    pub ke_ie_ratio: Option<f64>,
    /// 2 × `max_radius_m` (m).
    #[serde(default)]
    pub splat_diameter_m: f64,
    /// Extent along the impact axis (m).
    #[serde(default)]
    pub splat_height_m: f64,
    /// Splat diameter / height (the flattening ratio of the elongated-particle paper 2022, Table 2).
    #[serde(default)]
    pub diameter_height_ratio: f64,
    /// For a body at rest at t = 0 (a substrate): the depth of its surface on the first impacting
    /// body's axis, at t = 0 minus now (m; positive for a depression), from the tracked top-layer
    /// patch within max(D/4, 3Δp) of the axis fitted on the axis (`sph::analysis::crater`);
    /// None without an impacting body.
    #[serde(default)]
    pub crater_depth_m: Option<f64>,
    /// Largest von Mises stress of the body over the sampled steps (Pa).
    #[serde(default)]
    pub peak_von_mises_pa: f64,
    /// Bodies moving at t = 0: jetting metrics at the end (`sph::analysis::jetting`; axis,
    /// diameter and parameters in `output::impact`); None for bodies at rest.
    #[serde(default)]
    pub jetting: Option<JettingMetrics>,
    /// Time (s) of the plastic-strain jump at the contact edge (Assadi et al. 2003; detection rule
    /// in `sph::analysis::strain_jump`); None when there is none (or the body was at rest).
    #[serde(default)]
    pub plastic_strain_jump_time_s: Option<f64>,
    /// Size of that jump (rise of the contact-edge plastic strain over the burst).
    #[serde(default)]
    pub plastic_strain_jump: Option<f64>,
    /// Time (s) of the first sample with the body in contact (moving bodies).
    #[serde(default)]
    pub first_contact_time_s: Option<f64>,
    /// Largest jet extent (m) and outward radial velocity (m/s, and over the impact speed) over
    /// the sampled steps (moving bodies).
    #[serde(default)]
    pub peak_jet_extent_m: Option<f64>,
    #[serde(default)]
    pub peak_radial_velocity_m_s: Option<f64>,
    #[serde(default)]
    pub peak_radial_velocity_per_v0: Option<f64>,
    /// Largest jet mass over the body's mass over the sampled steps (moving bodies).
    #[serde(default)]
    pub peak_jet_mass_fraction: Option<f64>,
}

/// Energy balance (J). In a symmetric model, of the modelled part.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct EnergySummary {
    pub initial_total_j: f64,
    pub final_kinetic_j: f64,
    pub final_internal_j: f64,
    pub final_plastic_work_j: f64,
    /// Penalty contact potential at the end (J).
    #[serde(default)]
    pub final_contact_j: f64,
    /// Work of separation absorbed by cohesive zones (J).
    #[serde(default)]
    pub final_cohesive_j: f64,
    /// Cohesive pairs active (activated, not released) and released at the end.
    #[serde(default)]
    pub cohesive_pairs_active: usize,
    #[serde(default)]
    pub cohesive_pairs_released: usize,
    pub final_total_j: f64,
    /// (E_total(end) − E_total(0)) / max(|E_total(0)|, KE + |IE| + |W_ext|) (the second term is
    /// the scale of scenes that start at rest, e.g. FSSW, whose E_total(0) is 0).
    pub total_error: f64,
    /// max over sampled steps of |E_total(t) − E_total(0)| over the same scale at t.
    pub max_abs_total_error: f64,
    /// The partition of the final energy (`sph::Energies`, docs/sph.md#energy-partition):
    /// deviatoric elastic energy Σ m S:S/(4Gρ) (J).
    #[serde(default)]
    pub final_elastic_deviatoric_j: f64,
    /// Volumetric (cold compression) energy Σ m e_s(ρ) (J).
    #[serde(default)]
    pub final_elastic_volumetric_j: f64,
    /// Plastic heat Σ m β w_p (J).
    #[serde(default)]
    pub final_plastic_heat_j: f64,
    /// Stored cold work Σ m (1 − β) w_p (J).
    #[serde(default)]
    pub final_cold_work_j: f64,
    /// Viscous heat Σ m q_visc (J).
    #[serde(default)]
    pub final_viscous_heat_j: f64,
    /// The rest of the heat: artificial-stress work, friction, conduction (J).
    #[serde(default)]
    pub final_other_heat_j: f64,
    /// Energy delivered from outside (tools, body force, thermal boundaries; J).
    #[serde(default)]
    pub final_external_j: f64,
    /// Viscous heat / (viscous heat + plastic work + other heat); None without dissipation.
    #[serde(default)]
    pub viscous_fraction_of_dissipation: Option<f64>,
    /// `solver.energy_tolerance`: the largest `max_abs_total_error` of a completed run.
    #[serde(default)]
    pub energy_tolerance: Option<f64>,
    /// Heat made by the contact dashpot (J), already inside the internal energy.
    #[serde(default)]
    pub contact_damping_heat_j: f64,
}

/// The whole summary.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    pub scene: String,
    #[serde(default)]
    pub description: String,
    pub status: RunStatus,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub error: Option<String>,
    pub dim: usize,
    pub particles: usize,
    pub steps: u64,
    /// Simulated time reached (s).
    pub time_s: f64,
    pub wall_seconds: f64,
    pub threads: usize,
    /// Whether the run was resumed from a checkpoint at some point.
    pub resumed: bool,
    pub energy: EnergySummary,
    /// Smallest time step taken (s; over the steps of this invocation when resumed).
    #[serde(default)]
    pub min_dt_s: Option<f64>,
    /// Largest density ratio ρ/ρ0 of any particle over the steps (same caveat as `min_dt_s`).
    #[serde(default)]
    pub max_density_ratio: Option<f64>,
    pub bodies: BTreeMap<String, BodySummary>,
    /// Friction-stir process: scaling, KE/IE ratio and its warning, tool loads, tracers (absent
    /// for scenes without tools, conduction, scaling or tracers; `output::process`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub process: Option<super::process::ProcessSummary>,
    /// What `[scaling]` changed in the scene, as written and as run (absent without mass or
    /// process-time scaling; `scene::sph::process`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub process_scaling: Option<crate::scene::sph::ProcessScaling>,
}

impl Summary {
    /// Write `summary.json` into `dir` atomically.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let mut s = serde_json::to_string_pretty(self)?;
        s.push('\n');
        write_atomic(&dir.join("summary.json"), s.as_bytes())
    }

    /// Read `summary.json` from `dir` (a number written as `null`, i.e. NaN, reads back as NaN).
    pub fn read(dir: &Path) -> Result<Summary> {
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        super::json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
    }
}

/// One value of a body's summary as study tables show it: a name, an integer or a number.
#[derive(Debug, Clone, PartialEq)]
pub enum Field {
    Text(String),
    Int(u64),
    Num(f64),
}

impl Field {
    /// The value as a number (text has none).
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Field::Text(_) => None,
            Field::Int(i) => Some(*i as f64),
            Field::Num(x) => Some(*x),
        }
    }

    /// The value as JSON (numbers exactly as `summary.json` writes them).
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Field::Text(s) => serde_json::Value::String(s.clone()),
            Field::Int(i) => serde_json::Value::from(*i),
            Field::Num(x) => serde_json::Value::from(*x),
        }
    }

    /// The value as table text: a number in the shortest form that reads back to the same float
    /// (as in `summary.json`).
    pub fn to_text(&self) -> String {
        match self {
            Field::Text(s) => s.clone(),
            Field::Int(i) => i.to_string(),
            Field::Num(x) => {
                serde_json::Number::from_f64(*x).map_or(String::new(), |n| n.to_string())
            }
        }
    }
}

/// A number of a summary, None when it is absent or not finite (JSON writes those as `null`).
fn num(x: f64) -> Option<Field> {
    x.is_finite().then_some(Field::Num(x))
}

fn opt(x: Option<f64>) -> Option<Field> {
    x.and_then(num)
}

/// A key of a summary object and how to read its value from `T`.
pub type Key<T> = (&'static str, fn(&T) -> Option<Field>);

/// The scalar keys of [`BodySummary`] (as in `summary.json`) and how to read each.
pub const BODY_KEYS: &[Key<BodySummary>] = &[
    ("particles", |b| Some(Field::Int(b.particles as u64))),
    ("mass_kg", |b| num(b.mass_kg)),
    ("max_radius_m", |b| num(b.max_radius_m)),
    ("flattening_ratio", |b| num(b.flattening_ratio)),
    ("height_ratio", |b| num(b.height_ratio)),
    ("max_plastic_strain", |b| num(b.max_plastic_strain)),
    ("max_temperature_k", |b| num(b.max_temperature_k)),
    ("mean_temperature_k", |b| num(b.mean_temperature_k)),
    ("displacement_m", |b| num(b.displacement_m)),
    ("impact_velocity_m_s", |b| num(b.impact_velocity_m_s)),
    ("verdict", |b| b.verdict.map(|v| Field::Text(v.to_string()))),
    ("coefficient_of_restitution", |b| {
        opt(b.coefficient_of_restitution)
    }),
    ("gap_m", |b| opt(b.gap_m)),
    ("elastic_energy_j", |b| num(b.elastic_energy_j)),
    ("elastic_energy_deviatoric_j", |b| {
        num(b.elastic_energy_deviatoric_j)
    }),
    ("kinetic_j", |b| num(b.kinetic_j)),
    ("internal_j", |b| num(b.internal_j)),
    ("ke_ie_ratio", |b| opt(b.ke_ie_ratio)),
    ("splat_diameter_m", |b| num(b.splat_diameter_m)),
    ("splat_height_m", |b| num(b.splat_height_m)),
    ("diameter_height_ratio", |b| num(b.diameter_height_ratio)),
    ("crater_depth_m", |b| opt(b.crater_depth_m)),
    ("peak_von_mises_pa", |b| num(b.peak_von_mises_pa)),
    ("plastic_strain_jump_time_s", |b| {
        opt(b.plastic_strain_jump_time_s)
    }),
    ("plastic_strain_jump", |b| opt(b.plastic_strain_jump)),
    ("first_contact_time_s", |b| opt(b.first_contact_time_s)),
    ("peak_jet_extent_m", |b| opt(b.peak_jet_extent_m)),
    ("peak_radial_velocity_m_s", |b| {
        opt(b.peak_radial_velocity_m_s)
    }),
    ("peak_radial_velocity_per_v0", |b| {
        opt(b.peak_radial_velocity_per_v0)
    }),
    ("peak_jet_mass_fraction", |b| opt(b.peak_jet_mass_fraction)),
];

/// The keys of the `jetting` object of a body (`sph::analysis::jetting::JettingMetrics`), in the
/// order `summary.json` writes them (by name), and how to read each.
pub const JETTING_KEYS: &[Key<JettingMetrics>] = &[
    ("contact_points", |m| {
        Some(Field::Int(m.contact_points as u64))
    }),
    ("contact_radius_m", |m| num(m.contact_radius_m)),
    ("contact_radius_per_d", |m| num(m.contact_radius_per_d)),
    ("core_radius_m", |m| num(m.core_radius_m)),
    ("edge_plastic_strain", |m| opt(m.edge_plastic_strain)),
    ("edge_points", |m| Some(Field::Int(m.edge_points as u64))),
    ("flattening_ratio", |m| opt(m.flattening_ratio)),
    ("fraction_above_threshold", |m| {
        num(m.fraction_above_threshold)
    }),
    ("jet_extent_m", |m| num(m.jet_extent_m)),
    ("jet_extent_per_d", |m| num(m.jet_extent_per_d)),
    ("jet_height_m", |m| num(m.jet_height_m)),
    ("jet_height_per_d", |m| num(m.jet_height_per_d)),
    ("jet_mass_fraction", |m| num(m.jet_mass_fraction)),
    ("jet_points", |m| Some(Field::Int(m.jet_points as u64))),
    (
        "max_radial_velocity_m_s",
        |m| num(m.max_radial_velocity_m_s),
    ),
    ("max_radial_velocity_per_v0", |m| {
        opt(m.max_radial_velocity_per_v0)
    }),
    ("particle_points", |m| {
        Some(Field::Int(m.particle_points as u64))
    }),
    ("splat_diameter_m", |m| num(m.splat_diameter_m)),
    ("splat_height_m", |m| num(m.splat_height_m)),
    ("strain_threshold", |m| num(m.strain_threshold)),
    ("substrate_jet_mass_fraction", |m| {
        num(m.substrate_jet_mass_fraction)
    }),
    ("substrate_jet_points", |m| {
        Some(Field::Int(m.substrate_jet_points as u64))
    }),
    ("tracked_plastic_strain", |m| opt(m.tracked_plastic_strain)),
    ("turn_up_radius_m", |m| opt(m.turn_up_radius_m)),
];

impl BodySummary {
    /// The value of `key`: a key of [`BODY_KEYS`] or `jetting.NAME` with NAME a key of
    /// [`JETTING_KEYS`]. None when the key is unknown, the value absent or not finite.
    pub fn field(&self, key: &str) -> Option<Field> {
        match key.split_once('.') {
            Some(("jetting", k)) => {
                let m = self.jetting.as_ref()?;
                JETTING_KEYS.iter().find(|(n, _)| *n == k)?.1(m)
            }
            Some(_) => None,
            None => BODY_KEYS.iter().find(|(n, _)| *n == key)?.1(self),
        }
    }

    /// Every key [`Self::field`] reads: the [`BODY_KEYS`] and `jetting.` + the [`JETTING_KEYS`].
    pub fn keys() -> impl Iterator<Item = String> {
        BODY_KEYS
            .iter()
            .map(|(n, _)| n.to_string())
            .chain(JETTING_KEYS.iter().map(|(n, _)| format!("jetting.{n}")))
    }

    /// The number at `key` (see [`Self::field`]; None for text).
    pub fn number(&self, key: &str) -> Option<f64> {
        self.field(key)?.as_f64()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body() -> BodySummary {
        BodySummary {
            particles: 12,
            mass_kg: 1e-12,
            centre_m: [0.0; 3],
            velocity_m_s: [0.0, 0.0, 50.0],
            extent_min_m: [0.0; 3],
            extent_max_m: [1e-6; 3],
            max_radius_m: 5e-6,
            flattening_ratio: 1.25,
            height_ratio: 0.8,
            max_plastic_strain: 0.3,
            max_temperature_k: 400.0,
            mean_temperature_k: f64::NAN,
            displacement_m: -1e-6,
            impact_velocity_m_s: -200.0,
            verdict: Some(Verdict::Rebound),
            coefficient_of_restitution: Some(0.25),
            gap_m: None,
            elastic_energy_j: 1e-9,
            elastic_energy_deviatoric_j: 5e-10,
            kinetic_j: 2e-9,
            internal_j: 3e-9,
            ke_ie_ratio: Some(2.0 / 3.0),
            splat_diameter_m: 1e-5,
            splat_height_m: 8e-6,
            diameter_height_ratio: 1.25,
            crater_depth_m: None,
            peak_von_mises_pa: 1e8,
            jetting: None,
            plastic_strain_jump_time_s: None,
            plastic_strain_jump: None,
            first_contact_time_s: Some(1e-9),
            peak_jet_extent_m: None,
            peak_radial_velocity_m_s: None,
            peak_jet_mass_fraction: None,
            peak_radial_velocity_per_v0: None,
        }
    }

    #[test]
    fn the_key_tables_name_every_scalar_as_summary_json_does() {
        let b = body();
        let v = serde_json::to_value(&b).unwrap();
        let obj = v.as_object().unwrap();
        // Every scalar key of the JSON object has an entry, and reads the same value.
        for (k, x) in obj {
            if x.is_array() || x.is_object() || k == "jetting" {
                continue;
            }
            let f = b.field(k);
            assert!(BODY_KEYS.iter().any(|(n, _)| n == k), "BODY_KEYS lacks {k}");
            match f {
                None => assert!(x.is_null(), "{k}: {x}"),
                Some(f) => assert_eq!(f.to_json(), *x, "{k}"),
            }
        }
        assert_eq!(
            BODY_KEYS.len(),
            obj.values()
                .filter(|x| !x.is_array() && !x.is_object())
                .count()
                - 1
        );
        assert_eq!(b.field("verdict"), Some(Field::Text("rebound".into())));
        assert_eq!(b.number("particles"), Some(12.0));
        assert_eq!(b.number("mean_temperature_k"), None);
        assert_eq!(b.number("no_such_key"), None);
        assert_eq!(b.number("jetting.jet_extent_m"), None);
        assert_eq!(Field::Num(1e-7).to_text(), "1e-7");
        assert_eq!(Field::Num(0.1 + 0.2).to_text(), "0.30000000000000004");
        // The jetting keys are those of JettingMetrics, in its JSON (name) order.
        let names: Vec<&str> = JETTING_KEYS.iter().map(|k| k.0).collect();
        let mut sorted = names.clone();
        sorted.sort();
        assert_eq!(names, sorted);
        let m: JettingMetrics = serde_json::from_value(serde_json::json!({
            "particle_points": 10, "contact_points": 3, "edge_points": 1, "jet_points": 0,
            "contact_radius_m": 1e-6, "contact_radius_per_d": 0.1, "jet_extent_m": 0.0,
            "jet_extent_per_d": 0.0, "jet_height_m": 0.0, "jet_height_per_d": 0.0,
            "max_radial_velocity_m_s": 10.0, "max_radial_velocity_per_v0": 0.05,
            "splat_diameter_m": 1e-5, "splat_height_m": 9e-6, "flattening_ratio": 1.1,
            "strain_threshold": 1.0, "fraction_above_threshold": 0.0, "edge_plastic_strain": null
        }))
        .unwrap();
        let v = serde_json::to_value(&m).unwrap();
        let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
        assert_eq!(keys, names);
        let b = BodySummary {
            jetting: Some(m),
            ..body()
        };
        assert_eq!(b.number("jetting.contact_points"), Some(3.0));
        assert_eq!(b.number("jetting.edge_plastic_strain"), None);
    }

    #[test]
    fn verdicts_and_statuses_keep_their_names() {
        for (v, s) in [
            (Verdict::Rebound, "\"rebound\""),
            (Verdict::Adhered, "\"adhered\""),
            (Verdict::NoContact, "\"no_contact\""),
        ] {
            assert_eq!(serde_json::to_string(&v).unwrap(), s);
            assert_eq!(format!("\"{v}\""), s);
        }
        for (v, s) in [
            (RunStatus::Completed, "\"completed\""),
            (
                RunStatus::EnergyToleranceExceeded,
                "\"energy_tolerance_exceeded\"",
            ),
            (RunStatus::MaxSteps, "\"max_steps\""),
            (RunStatus::Failed, "\"failed\""),
            (RunStatus::Error, "\"error\""),
        ] {
            assert_eq!(serde_json::to_string(&v).unwrap(), s);
            assert_eq!(format!("\"{v}\""), s);
        }
        // a run that stopped before its end is max_steps whatever its energy error; one that
        // reached it is completed within the tolerance and energy_tolerance_exceeded beyond
        assert_eq!(
            RunStatus::of_finished_run(1e-9, 2e-9, 0.5, 0.01),
            RunStatus::MaxSteps
        );
        assert_eq!(
            RunStatus::of_finished_run(2e-9, 2e-9, 0.02, 0.01),
            RunStatus::EnergyToleranceExceeded
        );
        assert_eq!(
            RunStatus::of_finished_run(2e-9, 2e-9, 0.005, 0.01),
            RunStatus::Completed
        );
        assert!(
            RunStatus::EnergyToleranceExceeded.reached_end() && !RunStatus::MaxSteps.reached_end()
        );
        assert_eq!(Verdict::judge(true, 10.0, -100.0), Verdict::Rebound);
        assert_eq!(Verdict::judge(true, -10.0, -100.0), Verdict::NoContact);
        assert_eq!(Verdict::judge(false, 10.0, -100.0), Verdict::Adhered);
        assert_eq!(Verdict::judge(true, 0.0, -100.0), Verdict::Adhered);
    }
}
