//! Impact diagnostics of the moving bodies of a run (the impacting particles): the jetting
//! metrics of [`sph::analysis::jetting`] at every time-series sample, and at the end the
//! plastic-strain jump at the contact edge ([`sph::analysis::strain_jump`], Assadi et al. 2003).
//!
//! For each body moving at t = 0 (mass-centre velocity not zero):
//! - impact axis **a**: the solver's impact-axis direction, oriented along the body's initial
//!   velocity (from the particle towards the substrate), through the body's initial mass centre
//!   with its coordinates normal to the symmetry planes set onto the planes (so a quarter model's
//!   axis is the full model's);
//! - diameter D: the volume-equivalent diameter of the body at t = 0, (6V/π)^(1/3) in 3D and
//!   2√(A/π) in 2D, V (A) = particles × Δp^dim × 2^(symmetry planes): the sphere's diameter for a
//!   sphere, a size for any shape;
//! - impact speed v0: the initial mass-centre speed;
//! - substrate top: the highest point along −**a** of the bodies at rest at t = 0 plus Δp/2 (the
//!   surface of the lattice), fixed for the run (without a body at rest there is no jetting);
//! - contact distance [`CONTACT_FACTOR`]·d_c (d_c the solver's contact distance, Δp without
//!   contact), jet band [`BAND_FRACTION`]·D, plastic-strain threshold [`STRAIN_THRESHOLD`];
//! - the tracked material points (the *edge cohort*): the body's particles at radius
//!   [`COHORT_RADIUS`]·(D/2) ± Δp from the axis that lie within 1.5 Δp of the body's leading
//!   surface there (the lowest points of that ring at t = 0): on a sphere the ring 30° from the
//!   pole, material that reaches the contact edge early in the impact and is squeezed out along it,
//!   as the element Assadi et al. 2003 follow. The ring is fixed by the initial state (by particle
//!   id), so a resumed run follows the same points. The plastic-strain jump is detected on their
//!   mean strain from its own first loading ([`COHORT_ONSET`]).
//!
//! Every other body (the substrate and the other particles) counts as what the particle touches.
//!
//! The crater depth of each body at rest is measured under the first impacting body's axis, from
//! the tracked patch of its top layer within max([`CRATER_RADIUS`]·D/2, 3Δp) of that axis,
//! fitted on the axis ([`sph::analysis::crater`]).

use super::timeseries::{self, Column, TimeSeries};
use nalgebra::Vector3;
use sph::analysis::crater::{self, PatchInput, SurfacePatch};
use sph::analysis::jetting::{jetting_metrics, JettingInput, JettingMetrics};
use sph::analysis::strain_jump::{detect_strain_jump, JumpParams, StrainJump};
use sph::{Dim, Particles, SolverConfig};

/// Contact distance of the jetting metrics over the solver's contact distance d_c: particles in
/// contact sit at about d_c from each other, 1.5 d_c tolerates the lattice offsets.
pub const CONTACT_FACTOR: f64 = 1.5;
/// Jet band over the particle diameter: material beyond the contact radius and less than D/4
/// above the substrate top is jet.
pub const BAND_FRACTION: f64 = 0.25;
/// Plastic-strain threshold of `fraction_above_threshold`: ε_p > 1, material sheared beyond
/// 100 % (the severely deformed interface layer).
pub const STRAIN_THRESHOLD: f64 = 1.0;
/// Radius of the edge cohort's ring over the particle radius D/2 (sin 30°).
pub const COHORT_RADIUS: f64 = 0.5;
/// Radius of the crater's surface patch over the first impacting body's radius D/2 (at least 3Δp):
/// the middle of the crater, well inside the contact radius once the particle has landed.
pub const CRATER_RADIUS: f64 = 0.5;
/// Mean plastic strain of the edge cohort from which its history is searched for a jump (its own
/// first loading starts there).
pub const COHORT_ONSET: f64 = 0.01;

/// A jetting column of `timeseries.csv` (per impacting body, `<body>_<name>`): the value from the
/// body's metrics at the sample.
pub type ImpactColumn = Column<fn(&JettingMetrics) -> f64>;

/// Contact radius a_c.
pub const CONTACT_RADIUS: ImpactColumn = Column {
    name: "contact_radius_m",
    unit: "m",
    value: |m| m.contact_radius_m,
};
/// Jet extent beyond the contact radius.
pub const JET_EXTENT: ImpactColumn = Column {
    name: "jet_extent_m",
    unit: "m",
    value: |m| m.jet_extent_m,
};
/// Jet height above the substrate top.
pub const JET_HEIGHT: ImpactColumn = Column {
    name: "jet_height_m",
    unit: "m",
    value: |m| m.jet_height_m,
};
/// Mass of the particle's jet over its mass.
pub const JET_MASS_FRACTION: ImpactColumn = Column {
    name: "jet_mass_fraction",
    unit: "",
    value: |m| m.jet_mass_fraction,
};
/// Mass of the substrate's jet over the particle's mass.
pub const SUBSTRATE_JET_MASS_FRACTION: ImpactColumn = Column {
    name: "substrate_jet_mass_fraction",
    unit: "",
    value: |m| m.substrate_jet_mass_fraction,
};
/// Largest outward radial velocity.
pub const MAX_RADIAL_VELOCITY: ImpactColumn = Column {
    name: "max_radial_velocity_m_s",
    unit: "m/s",
    value: |m| m.max_radial_velocity_m_s,
};
/// Splat diameter over height (NaN for zero height).
pub const FLATTENING_RATIO: ImpactColumn = Column {
    name: "flattening_ratio",
    unit: "",
    value: |m| m.flattening_ratio.unwrap_or(f64::NAN),
};
/// Fraction of the particle's material above [`STRAIN_THRESHOLD`].
pub const FRACTION_ABOVE_THRESHOLD: ImpactColumn = Column {
    name: "fraction_above_threshold",
    unit: "",
    value: |m| m.fraction_above_threshold,
};
/// Mean plastic strain at the contact edge (NaN before contact).
pub const EDGE_PLASTIC_STRAIN: ImpactColumn = Column {
    name: "edge_plastic_strain",
    unit: "",
    value: |m| m.edge_plastic_strain.unwrap_or(f64::NAN),
};

/// Mean plastic strain of the edge cohort (NaN without one).
pub const COHORT_PLASTIC_STRAIN: ImpactColumn = Column {
    name: "edge_cohort_plastic_strain",
    unit: "",
    value: |m| m.tracked_plastic_strain.unwrap_or(f64::NAN),
};

/// The per-body columns this module adds to `timeseries.csv`, in file order.
pub const COLUMNS: [ImpactColumn; 10] = [
    CONTACT_RADIUS,
    JET_EXTENT,
    JET_HEIGHT,
    JET_MASS_FRACTION,
    SUBSTRATE_JET_MASS_FRACTION,
    MAX_RADIAL_VELOCITY,
    FLATTENING_RATIO,
    FRACTION_ABOVE_THRESHOLD,
    EDGE_PLASTIC_STRAIN,
    COHORT_PLASTIC_STRAIN,
];

/// One impacting body.
#[derive(Debug, Clone)]
pub struct ImpactBody {
    /// Body index and name.
    pub index: usize,
    pub name: String,
    /// Unit impact direction (from the particle towards the substrate).
    pub axis: Vector3<f64>,
    /// A point on its impact axis (m).
    pub point: Vector3<f64>,
    /// Volume-equivalent diameter (m).
    pub diameter: f64,
    /// Initial speed (m/s).
    pub speed: f64,
    /// Edge cohort: true for the particle ids of the tracked ring (indexed by id).
    pub cohort: Vec<bool>,
}

/// The impacting bodies of a run and the fixed parameters of their metrics.
#[derive(Debug, Clone)]
pub struct ImpactDiagnostics {
    pub bodies: Vec<ImpactBody>,
    /// Substrate top along −axis (m) per body (NaN without a body at rest).
    tops: Vec<f64>,
    /// Bodies at rest at t = 0 (the substrate of the jetting metrics), by body index.
    rest: Vec<bool>,
    /// Per body index: the crater's surface patch of a body at rest under the first impacting
    /// body's axis (None for a moving body, or without an impacting body).
    craters: Vec<Option<SurfacePatch>>,
    contact_distance: f64,
}

impl ImpactDiagnostics {
    /// From the particles at t = 0 (`initial`), the solver configuration and the body names.
    pub fn new(initial: &Particles, cfg: &SolverConfig, names: &[String]) -> Self {
        let nb = names.len();
        let mut mass = vec![0.0; nb];
        let mut mom = vec![Vector3::zeros(); nb];
        let mut com = vec![Vector3::zeros(); nb];
        let mut count = vec![0usize; nb];
        for i in 0..initial.len() {
            let b = initial.body[i] as usize;
            mass[b] += initial.m[i];
            mom[b] += initial.m[i] * initial.v[i];
            com[b] += initial.m[i] * initial.x[i];
            count[b] += 1;
        }
        let dir = {
            let d = cfg.impact_axis.direction;
            if d.norm() > 0.0 {
                d.normalize()
            } else {
                Vector3::z()
            }
        };
        let dim = cfg.dim.count();
        let mirrors = 2f64.powi(cfg.symmetry.len() as i32);
        let mut bodies = Vec::new();
        for b in 0..nb {
            if mass[b] <= 0.0 {
                continue;
            }
            let v = mom[b] / mass[b];
            if v.norm() == 0.0 {
                continue;
            }
            let axis = if v.dot(&dir) >= 0.0 { dir } else { -dir };
            let mut point = com[b] / mass[b];
            for s in &cfg.symmetry {
                point[s.axis.index()] = s.position;
            }
            let vol = count[b] as f64 * cfg.dx.powi(dim as i32) * mirrors;
            let diameter = if cfg.dim == Dim::Three {
                (6.0 * vol / std::f64::consts::PI).cbrt()
            } else {
                2.0 * (vol / std::f64::consts::PI).sqrt()
            };
            let cohort = edge_cohort(initial, b, axis, point, 0.5 * diameter, cfg.dx);
            bodies.push(ImpactBody {
                index: b,
                name: names[b].clone(),
                axis,
                point,
                diameter,
                speed: v.norm(),
                cohort,
            });
        }
        let rest: Vec<bool> = (0..nb)
            .map(|b| !bodies.iter().any(|x| x.index == b))
            .collect();
        let tops = bodies
            .iter()
            .map(|ib| {
                let up = -ib.axis;
                let top = (0..initial.len())
                    .filter(|&i| rest[initial.body[i] as usize])
                    .map(|i| initial.x[i].dot(&up))
                    .fold(f64::NEG_INFINITY, f64::max);
                if top.is_finite() {
                    top + 0.5 * cfg.dx
                } else {
                    f64::NAN
                }
            })
            .collect();
        let craters = (0..nb)
            .map(|k| {
                let first = bodies.first()?;
                if !rest[k] {
                    return None;
                }
                let radius = (CRATER_RADIUS * 0.5 * first.diameter).max(3.0 * cfg.dx);
                crater::surface_patch(&patch_input(initial, k, first), radius, cfg.dx)
            })
            .collect();
        let dc = cfg.contact.as_ref().map_or(cfg.dx, |c| c.distance);
        ImpactDiagnostics {
            bodies,
            tops,
            rest,
            craters,
            contact_distance: CONTACT_FACTOR * dc,
        }
    }

    /// Crater depth (m) of body `k` now (positive for a depression; see the module doc); None
    /// for a moving body, without an impacting body, or when its patch is empty.
    pub fn crater_depth(&self, p: &Particles, k: usize) -> Option<f64> {
        let patch = self.craters.get(k)?.as_ref()?;
        let first = self.bodies.first()?;
        crater::crater_depth(&patch_input(p, k, first), patch)
    }

    /// The time-series columns for these bodies.
    pub fn columns(&self) -> Vec<String> {
        self.bodies
            .iter()
            .flat_map(|b| COLUMNS.iter().map(move |c| c.of(&b.name)))
            .collect()
    }

    /// Jetting metrics of impacting body `k` (index into `bodies`) now; None without a substrate.
    pub fn metrics(&self, p: &Particles, k: usize) -> Option<JettingMetrics> {
        let b = &self.bodies[k];
        let top = self.tops[k];
        if !top.is_finite() {
            return None;
        }
        let mask: Vec<bool> = p.body.iter().map(|&x| x as usize == b.index).collect();
        let sub: Vec<bool> = p.body.iter().map(|&x| self.rest[x as usize]).collect();
        let tracked: Vec<bool> =
            p.id.iter()
                .map(|&id| b.cohort.get(id as usize).copied().unwrap_or(false))
                .collect();
        jetting_metrics(&JettingInput {
            positions: &p.x,
            velocities: &p.v,
            plastic_strain: &p.eps_p,
            is_particle: &mask,
            is_substrate: Some(&sub),
            masses: Some(&p.m),
            tracked: Some(&tracked),
            axis: b.axis,
            impact_point: b.point,
            diameter_m: b.diameter,
            impact_speed_m_s: b.speed,
            substrate_top_m: top,
            strain_threshold: STRAIN_THRESHOLD,
            contact_distance_m: self.contact_distance,
            band_m: BAND_FRACTION * b.diameter,
        })
        .ok()
    }

    /// The values of [`Self::columns`] now (NaN where a metric is undefined).
    pub fn row(&self, p: &Particles) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.bodies.len() * COLUMNS.len());
        for k in 0..self.bodies.len() {
            match self.metrics(p, k) {
                Some(m) => out.extend(COLUMNS.iter().map(|c| (c.value)(&m))),
                None => out.extend([f64::NAN; COLUMNS.len()]),
            }
        }
        out
    }
}

/// The crater patch input of body `k` under impacting body `b`'s axis (up: against the impact).
fn patch_input<'a>(p: &'a Particles, k: usize, b: &ImpactBody) -> PatchInput<'a> {
    PatchInput {
        positions: &p.x,
        masses: &p.m,
        ids: &p.id,
        bodies: &p.body,
        body: k as u32,
        origin: b.point,
        up: -b.axis,
    }
}

/// The edge cohort of body `b` (see the module doc), as a mask over particle ids: the particles
/// at distance r_c ± Δp from the axis (r_c = [`COHORT_RADIUS`]·`radius`) whose position along the
/// impact direction `axis` is within 1.5 Δp of the most advanced one of that ring.
fn edge_cohort(
    p: &Particles,
    b: usize,
    axis: Vector3<f64>,
    point: Vector3<f64>,
    radius: f64,
    dx: f64,
) -> Vec<bool> {
    let rc = COHORT_RADIUS * radius;
    let ring: Vec<(usize, f64)> = (0..p.len())
        .filter(|&i| p.body[i] as usize == b)
        .filter_map(|i| {
            let r = p.x[i] - point;
            let along = r.dot(&axis);
            let rho = (r - along * axis).norm();
            ((rho - rc).abs() <= dx).then_some((i, along))
        })
        .collect();
    let lead = ring
        .iter()
        .map(|&(_, a)| a)
        .fold(f64::NEG_INFINITY, f64::max);
    let size = p.id.iter().map(|&id| id as usize + 1).max().unwrap_or(0);
    let mut mask = vec![false; size];
    for &(i, a) in &ring {
        if a >= lead - 1.5 * dx {
            mask[p.id[i] as usize] = true;
        }
    }
    mask
}

/// History (time, values) of jetting column `c` of body `name`, or None when the series lacks it.
pub fn history(ts: &TimeSeries, c: &ImpactColumn, name: &str) -> Option<(Vec<f64>, Vec<f64>)> {
    let v = ts.body_series(c, name)?;
    Some((ts.series(&timeseries::TIME)?, v))
}

/// What the time series says about one impacting body, for `summary.json`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BodyHistory {
    /// The plastic-strain jump at the contact edge, if any.
    pub jump: Option<StrainJump>,
    /// Time of the first sample with contact (s).
    pub first_contact_s: Option<f64>,
    /// Largest jet extent (m) and outward radial velocity (m/s) over the samples.
    pub peak_jet_extent_m: Option<f64>,
    pub peak_radial_velocity_m_s: Option<f64>,
    /// Largest jet mass fraction over the samples.
    pub peak_jet_mass_fraction: Option<f64>,
}

/// Read [`BodyHistory`] of body `name` from the time series.
pub fn body_history(ts: &TimeSeries, name: &str) -> BodyHistory {
    let mut h = BodyHistory::default();
    if let Some((t, e)) = history(ts, &EDGE_PLASTIC_STRAIN, name) {
        h.first_contact_s = t
            .iter()
            .zip(&e)
            .find(|(_, e)| e.is_finite())
            .map(|(t, _)| *t);
        // The cohort's history counts from its own first loading, when its mean plastic strain
        // first passes COHORT_ONSET after the body's first contact: the ring touches down later
        // than the pole, and its first loading is not a jump.
        if let Some((_, c)) = history(ts, &COHORT_PLASTIC_STRAIN, name) {
            let from_contact: Vec<f64> = c
                .iter()
                .zip(&e)
                .scan(false, |seen, (c, e)| {
                    *seen |= e.is_finite() && *c > COHORT_ONSET;
                    Some(if *seen { *c } else { f64::NAN })
                })
                .collect();
            h.jump = detect_strain_jump(&t, &from_contact, &JumpParams::default())
                .ok()
                .flatten();
        }
    }
    let peak = |c: &ImpactColumn| {
        history(ts, c, name).and_then(|(_, v)| {
            v.into_iter()
                .filter(|x| x.is_finite())
                .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))))
        })
    };
    h.peak_jet_extent_m = peak(&JET_EXTENT);
    h.peak_radial_velocity_m_s = peak(&MAX_RADIAL_VELOCITY);
    h.peak_jet_mass_fraction = peak(&JET_MASS_FRACTION);
    h
}

/// Draw the per-body histories into `fd` (one figure per kind, one line per impacting body):
/// `displacement.png` and `elastic_energy.png` (as in the elongated-particle paper 2022, Figs. 8-9),
/// `max_plastic_strain.png` and `max_temperature.png` (Yin et al. 2010, Fig. 13; with the whole-system
/// maximum), `ke_ie_ratio.png` (log10, with the whole system), and the jetting histories
/// `contact_radius.png`, `jet_extent.png`, `jet_height.png` (over D), `jet_mass_fraction.png`,
/// `max_radial_velocity.png` (over v0), all against t·v0/D, and `flattening_ratio.png`,
/// `fraction_above_threshold.png`, `edge_plastic_strain.png` (contact edge and edge cohort, with
/// the detected jump times in the title). Without impacting bodies every body gets a line
/// in the first five.
pub fn draw_histories(
    fd: &std::path::Path,
    scene: &str,
    ts: &TimeSeries,
    imp: &ImpactDiagnostics,
    all_bodies: &[String],
) -> anyhow::Result<()> {
    use super::figures::{history, length_unit, si_prefix};
    let Some(t) = ts.series(&timeseries::TIME) else {
        return Ok(());
    };
    let names: Vec<String> = if imp.bodies.is_empty() {
        all_bodies.to_vec()
    } else {
        imp.bodies.iter().map(|b| b.name.clone()).collect()
    };
    // `c` is the name of a per-body column (of `timeseries` or of this module).
    let col = |b: &str, c: &str| ts.column(&format!("{b}_{c}"));
    let fig = |file: &str,
               series: Vec<(String, Vec<f64>)>,
               title: &str,
               ylabel: &str|
     -> anyhow::Result<()> {
        if series.is_empty() {
            return Ok(());
        }
        let s: Vec<(&str, Vec<f64>)> = series
            .iter()
            .map(|(n, v)| (n.as_str(), v.clone()))
            .collect();
        history(&fd.join(file), &t, &s, &format!("{scene}: {title}"), ylabel)
    };
    let per_body = |c: &str, scale: &dyn Fn(&str) -> f64| -> Vec<(String, Vec<f64>)> {
        names
            .iter()
            .filter_map(|b| {
                let f = scale(b);
                col(b, c).map(|v| (b.clone(), v.iter().map(|x| x * f).collect()))
            })
            .collect()
    };
    let absmax = |series: &[(String, Vec<f64>)]| {
        series
            .iter()
            .flat_map(|(_, v)| v.iter().copied())
            .filter(|x| x.is_finite())
            .fold(0.0f64, |m, x| m.max(x.abs()))
    };
    // Displacement along the impact axis.
    let raw = per_body(timeseries::DISPLACEMENT.name, &|_| 1.0);
    let (lf, lu) = length_unit(absmax(&raw));
    fig(
        "displacement.png",
        per_body(timeseries::DISPLACEMENT.name, &|_| lf),
        "mass-centre displacement along the impact axis",
        &format!("displacement ({lu})"),
    )?;
    let raw = per_body(timeseries::ELASTIC_ENERGY.name, &|_| 1.0);
    let (ef, ep) = si_prefix(absmax(&raw));
    fig(
        "elastic_energy.png",
        per_body(timeseries::ELASTIC_ENERGY.name, &|_| ef),
        "recoverable elastic strain energy",
        &format!(
            "elastic strain energy ({ep}{})",
            timeseries::ELASTIC_ENERGY.unit
        ),
    )?;
    let with_all = |mut s: Vec<(String, Vec<f64>)>, c: &timeseries::SystemColumn| {
        if let Some(v) = ts.series(c) {
            s.push(("all bodies".into(), v));
        }
        s
    };
    fig(
        "max_plastic_strain.png",
        with_all(
            per_body(timeseries::BODY_MAX_PLASTIC_STRAIN.name, &|_| 1.0),
            &timeseries::MAX_PLASTIC_STRAIN,
        ),
        "maximum effective plastic strain",
        "max effective plastic strain",
    )?;
    fig(
        "max_temperature.png",
        with_all(
            per_body(timeseries::BODY_MAX_TEMPERATURE.name, &|_| 1.0),
            &timeseries::MAX_TEMPERATURE,
        ),
        "maximum temperature",
        &format!(
            "max temperature ({})",
            timeseries::BODY_MAX_TEMPERATURE.unit
        ),
    )?;
    let log = |s: Vec<(String, Vec<f64>)>| -> Vec<(String, Vec<f64>)> {
        s.into_iter()
            .map(|(n, v)| {
                let l = v
                    .iter()
                    .map(|x| if *x > 0.0 { x.log10() } else { f64::NAN })
                    .collect();
                (n, l)
            })
            .collect()
    };
    let mut kie = per_body(timeseries::BODY_KE_IE_RATIO.name, &|_| 1.0);
    if let Some(v) = ts.series(&timeseries::KE_IE_RATIO) {
        kie.push(("whole system".into(), v));
    }
    fig(
        "ke_ie_ratio.png",
        log(kie),
        "kinetic over internal energy",
        "log10(KE/IE)",
    )?;
    if imp.bodies.is_empty() {
        return Ok(());
    }
    let per_d = |b: &str| {
        imp.bodies
            .iter()
            .find(|x| x.name == b)
            .map_or(1.0, |x| 1.0 / x.diameter)
    };
    let per_v0 = |b: &str| {
        imp.bodies.iter().find(|x| x.name == b).map_or(1.0, |x| {
            if x.speed > 0.0 {
                1.0 / x.speed
            } else {
                1.0
            }
        })
    };
    // The jetting histories against the non-dimensional time t·v0/D of the first impacting body
    // (the time a particle takes to travel its own diameter), as jetting is compared between
    // sizes and speeds.
    let b0 = &imp.bodies[0];
    let tau: Vec<f64> = t.iter().map(|t| t * b0.speed / b0.diameter).collect();
    let xlabel = if imp.bodies.len() > 1 {
        format!("t v0 / D (of {})", b0.name)
    } else {
        "t v0 / D".to_string()
    };
    let jfig = |file: &str,
                series: Vec<(String, Vec<f64>)>,
                title: &str,
                ylabel: &str|
     -> anyhow::Result<()> {
        if series.is_empty() {
            return Ok(());
        }
        let s: Vec<(&str, Vec<f64>)> = series
            .iter()
            .map(|(n, v)| (n.as_str(), v.clone()))
            .collect();
        super::figures::history_over(
            &fd.join(file),
            &tau,
            &xlabel,
            &s,
            &format!("{scene}: {title}"),
            ylabel,
        )
    };
    jfig(
        "contact_radius.png",
        per_body(CONTACT_RADIUS.name, &per_d),
        "contact radius",
        "contact radius / D",
    )?;
    jfig(
        "jet_extent.png",
        per_body(JET_EXTENT.name, &per_d),
        "jet extent beyond the contact core",
        "jet extent / D",
    )?;
    jfig(
        "jet_height.png",
        per_body(JET_HEIGHT.name, &per_d),
        "jet height above the substrate top",
        "jet height / D",
    )?;
    let mut jm = per_body(JET_MASS_FRACTION.name, &|_| 1.0);
    jm.extend(
        per_body(SUBSTRATE_JET_MASS_FRACTION.name, &|_| 1.0)
            .into_iter()
            .map(|(n, v)| (format!("substrate jet under {n}"), v)),
    );
    jfig(
        "jet_mass_fraction.png",
        jm,
        "jet mass (outward at v0 or more, or beyond the interface turn-up)",
        "jet mass / particle mass",
    )?;
    jfig(
        "max_radial_velocity.png",
        per_body(MAX_RADIAL_VELOCITY.name, &per_v0),
        "largest outward radial velocity",
        "max radial velocity / impact speed",
    )?;
    fig(
        "flattening_ratio.png",
        per_body(FLATTENING_RATIO.name, &|_| 1.0),
        "flattening ratio (splat diameter / height)",
        "diameter / height",
    )?;
    fig(
        "fraction_above_threshold.png",
        per_body(FRACTION_ABOVE_THRESHOLD.name, &|_| 1.0),
        &format!("fraction of particle material with plastic strain > {STRAIN_THRESHOLD}"),
        "fraction",
    )?;
    let (tf, tu) = super::figures::time_unit(t.last().copied().unwrap_or(0.0));
    let jumps: Vec<String> = names
        .iter()
        .map(|b| match body_history(ts, b).jump {
            Some(j) => format!("{b} {:.1} {tu}", j.time_s * tf),
            None => format!("{b} none"),
        })
        .collect();
    let mut edge = per_body(EDGE_PLASTIC_STRAIN.name, &|_| 1.0);
    edge.extend(
        per_body(COHORT_PLASTIC_STRAIN.name, &|_| 1.0)
            .into_iter()
            .map(|(n, v)| (format!("{n} edge cohort"), v)),
    );
    fig(
        "edge_plastic_strain.png",
        edge,
        &format!(
            "contact-edge and edge-cohort plastic strain; jump: {}",
            jumps.join(", ")
        ),
        "mean plastic strain",
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph::{Axis, SymmetryPlane};

    /// A quarter lattice sphere (radius 5 µm, centre 6 µm up, falling at 300 m/s) on a quarter
    /// box substrate, 1 µm spacing, symmetry planes x = 0 and y = 0.
    fn quarter_scene() -> (Particles, SolverConfig) {
        let dx = 1e-6;
        let mut p = Particles::new();
        for i in 0..12 {
            for j in 0..12 {
                for k in -6..12 {
                    let x = Vector3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * dx;
                    if k < 0 {
                        p.push(x, Vector3::zeros(), 1.0, 1.0, 298.0, 1, 0, false);
                    } else if (x - Vector3::new(0.0, 0.0, 6e-6)).norm() <= 5e-6 {
                        let v = Vector3::new(0.0, 0.0, -300.0);
                        p.push(x, v, 1.0, 1.0, 298.0, 0, 0, false);
                    }
                }
            }
        }
        let mut cfg = SolverConfig::new(Dim::Three, dx);
        cfg.symmetry = vec![
            SymmetryPlane {
                axis: Axis::X,
                position: 0.0,
            },
            SymmetryPlane {
                axis: Axis::Y,
                position: 0.0,
            },
        ];
        (p, cfg)
    }

    #[test]
    fn the_crater_patch_is_the_substrate_top_layer_near_the_axis_and_follows_its_material() {
        let (mut p, cfg) = quarter_scene();
        let imp = ImpactDiagnostics::new(&p, &cfg, &["particle".into(), "substrate".into()]);
        // the moving body has no crater; the substrate's patch is its top layer within
        // max(D/4, 3 dx) = 3 µm of the axis (D = 10 µm): the quarter disc of 1 µm columns
        assert!(imp.crater_depth(&p, 0).is_none());
        let patch = imp.craters[1].as_ref().unwrap();
        assert_eq!(patch.radius_m, 3e-6);
        let disc = (0..p.len())
            .filter(|&i| p.body[i] == 1 && p.x[i].z > -1e-6)
            .filter(|&i| p.x[i].x.hypot(p.x[i].y) <= 3e-6)
            .count();
        assert_eq!(patch.count, disc);
        assert_eq!(imp.crater_depth(&p, 1), Some(0.0));
        // sink the whole substrate by 2 µm and shuffle the particle order: the same material
        // is found by id
        for x in p.x.iter_mut().filter(|x| x.z < 0.0) {
            x.z -= 2e-6;
        }
        let n = p.len();
        p.x.swap(0, n - 1);
        p.id.swap(0, n - 1);
        p.body.swap(0, n - 1);
        let d = imp.crater_depth(&p, 1).unwrap();
        assert!((d - 2e-6).abs() < 1e-15, "{d}");
    }

    #[test]
    fn impacting_body_gets_axis_diameter_speed_and_the_substrate_top() {
        let (p, cfg) = quarter_scene();
        let imp = ImpactDiagnostics::new(&p, &cfg, &["particle".into(), "substrate".into()]);
        assert_eq!(imp.bodies.len(), 1);
        let b = &imp.bodies[0];
        assert_eq!(b.index, 0);
        // Oriented along the velocity (towards the substrate), through the axis of the full model.
        assert_eq!(b.axis, -Vector3::z());
        assert_eq!((b.point.x, b.point.y), (0.0, 0.0));
        assert!((b.point.z - 6e-6).abs() < 0.5e-6);
        // Volume-equivalent diameter of the four quarters: the sphere's 10 µm within a few %.
        assert!((b.diameter - 10e-6).abs() < 0.03 * 10e-6, "{}", b.diameter);
        assert_eq!(b.speed, 300.0);
        // Top lattice layer at −0.5 µm, surface Δp/2 above it: z = 0.
        assert!(imp.tops[0].abs() < 1e-15);
        // In flight: no contact, the columns are NaN-free except the edge strain.
        let row = imp.row(&p);
        assert_eq!(row.len(), COLUMNS.len());
        assert_eq!(row[0], 0.0);
        let at = |c: &ImpactColumn| COLUMNS.iter().position(|x| x.name == c.name).unwrap();
        assert!(row[at(&EDGE_PLASTIC_STRAIN)].is_nan());
        assert_eq!(row[at(&JET_MASS_FRACTION)], 0.0);
        // The cohort is there from the start (its strain is 0 in flight).
        assert_eq!(row[at(&COHORT_PLASTIC_STRAIN)], 0.0);
        assert_eq!(
            imp.columns(),
            COLUMNS
                .iter()
                .map(|c| format!("particle_{}", c.name))
                .collect::<Vec<_>>()
        );
    }

    #[test]
    fn the_edge_cohort_is_the_leading_surface_ring_thirty_degrees_from_the_pole() {
        // Sphere of radius 5 µm centred 6 µm up, moving along −z: the ring at ρ = R/2 on its
        // lower surface lies at a polar angle of 30° from the south pole (asin ½); on the 1 µm
        // lattice, the ring ρ = 2.5 ± 1 µm covers 17°-44° and its leading points lie within
        // about one spacing of the sphere's surface.
        let (p, cfg) = quarter_scene();
        let imp = ImpactDiagnostics::new(&p, &cfg, &["particle".into(), "substrate".into()]);
        let b = &imp.bodies[0];
        let centre = Vector3::new(0.0, 0.0, 6e-6);
        let members: Vec<usize> = (0..p.len())
            .filter(|&i| b.cohort.get(p.id[i] as usize).copied().unwrap_or(false))
            .collect();
        assert!(members.len() >= 4, "{} points", members.len());
        for &i in &members {
            assert_eq!(p.body[i], 0);
            let r = p.x[i] - centre;
            let polar = (r.xy().norm()).atan2(-r.z).to_degrees();
            assert!((12.0..=48.0).contains(&polar), "polar angle {polar}");
            assert!(r.norm() > 5e-6 - 2.0e-6, "depth {}", 5e-6 - r.norm());
        }
    }

    #[test]
    fn strain_jump_and_peaks_are_read_from_the_time_series() {
        let mut ts = TimeSeries {
            columns: vec![
                "time_s".into(),
                "p_edge_plastic_strain".into(),
                "p_edge_cohort_plastic_strain".into(),
                "p_jet_extent_m".into(),
                "p_max_radial_velocity_m_s".into(),
            ],
            rows: Vec::new(),
        };
        for k in 0..200 {
            let t = k as f64 * 0.2e-9;
            let e = if k < 10 {
                f64::NAN
            } else if k < 100 {
                0.002 * (k - 10) as f64
            } else {
                2.0 + 0.002 * (k - 10) as f64
            };
            // The cohort's strain follows the edge's from first contact (0 before).
            let c = if e.is_nan() { 0.0 } else { e };
            ts.push(vec![t, e, c, 1e-6 * (k % 7) as f64, 100.0 + k as f64]);
        }
        let h = body_history(&ts, "p");
        assert_eq!(h.first_contact_s, Some(10.0 * 0.2e-9));
        let j = h.jump.expect("the step of 2 at sample 100");
        assert!((j.time_s - 99.5 * 0.2e-9).abs() < 0.2e-9, "{}", j.time_s);
        assert!((j.jump - 2.0).abs() < 0.02, "{}", j.jump);
        assert_eq!(h.peak_jet_extent_m, Some(6e-6));
        assert_eq!(h.peak_radial_velocity_m_s, Some(299.0));
        assert_eq!(body_history(&ts, "q"), BodyHistory::default());
    }
}
