//! Interactions between particles of different bodies.
//!
//! Bodies do not share density, velocity-gradient or stress sums; pairs of particles from
//! different bodies closer than the contact distance d_c interact through an [`InterBodyLaw`]
//! instead. The built-in law is a repulsive penalty derived from a pair potential, so it conserves
//! energy (the potential is reported as contact energy) and lets bodies separate again:
//!
//! φ(r) = ½ k (d_c − r)² for r < d_c, force on i: k (d_c − r) x̂_ij, with
//! k = κ M̄ Δp^(d−1)/d_c and M̄ the harmonic mean of the two materials' P-wave moduli ρ0c_L² =
//! K + 4G/3. Scaling by ρc² and the particle face area Δp^(d−1) makes the contact pressure at a given
//! relative overlap independent of resolution (the non-dimensional ρ0c0² scaling of SPHinXsys'
//! contact, Wang, Zhang & Hu, J. Comput. Phys. 2023, and the penalty of Monaghan 2000 §5 in spirit).
//!
//! # Cohesion (the cold-spray SPH slides' interface reaction model)
//!
//! [`InterBodyLaw::Cohesive`] keeps the penalty for overlap (r < d_c) and adds a cohesive
//! traction T(δ) on the opening δ = r − d_c, from one of the traction-separation laws
//! [`CohesiveLaw`] (Dugdale-Barenblatt, bilinear, Xu-Needleman exponential; one file each). A pair
//! is *activated only upon contact*: when a particle pair of two different bodies first comes
//! closer than d_c, it gets a [`CohesivePair`] history entry holding its share of the interface
//! area, A_ij = Δp^(d−1)/max(n_i, n_j) with n_i the number of other-body particles within d_c of
//! i at that moment (fixed for the pair's life, so the force has a potential), and the largest
//! opening reached δmax. The force on i along x̂_ij is k·max(d_c − r, 0) − A_ij T(δ, δmax). Once
//! δmax reaches the law's final opening the pair is *released for good*. Unloading past the
//! peak opening follows the secant to the origin, so the cohesive energy
//! E(δ, δmax) = Φ(δmax) − ½ T(δmax) δmax + ½ T(δmax) δ²/δmax (Φ the envelope work) satisfies
//! ∂E/∂δ = T; it is the work of separation absorbed so far (stored in active pairs plus
//! dissipated by released ones, A_ij Φ(δ_final) = A_ij G each) and enters the energy balance as
//! `Energies::cohesive`. Pairs are keyed by (smaller id, larger id, mirror code) so the history is
//! independent of the particle order and of the thread count.

use crate::physics::cohesive_bilinear::Bilinear;
use crate::physics::cohesive_dugdale::Dugdale;
use crate::physics::cohesive_exponential::XuNeedleman;
use crate::SphError;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Default onset overlap δ_s/d_c of the penalty (`docs/sph.md#contact-between-bodies`): wider
/// than the distance a pair closes in the one step it takes before its stiffness enters the
/// time step (v C h/c ≈ 0.07 Δp at 900 m/s in Cu), so a pair never jumps from no stiffness to
/// the full one within a step (κ sweep: 0.02 gives 1.9 % energy error at κ = 30, 0.1 gives 0.4 %).
pub const DEFAULT_ONSET: f64 = 0.1;

/// Default ζ of the contact dashpot (`docs/sph.md#contact-damping`): off. With the contact
/// time-step limit the energy balance closes without it (κ sweep, `tests/contact_time_step.rs`),
/// and a dashpot lowers the rebound of slow impacts (coefficient of restitution).
pub const DEFAULT_DAMPING: f64 = 0.0;

/// Default C_k of the contact time-step limit (`docs/sph.md#time-step`): the κ sweep of the
/// 900 m/s Cu impact keeps its energy error below 0.5 % up to κ = 30 with 0.5 (1.8 % with 1).
pub const DEFAULT_STEP_FACTOR: f64 = 0.5;

/// What a pair law sees about a pair (i, j) of particles of different bodies.
#[derive(Debug, Clone, Copy)]
pub struct PairContext {
    /// Distance |x_i − x_j| (m).
    pub r: f64,
    /// x_i − x_j (m).
    pub xij: Vector3<f64>,
    /// v_i − v_j (m/s).
    pub vij: Vector3<f64>,
    /// Masses (kg).
    pub mi: f64,
    /// Mass of j (kg).
    pub mj: f64,
    /// P-wave moduli K + 4G/3 of the two materials (Pa).
    pub modulus_i: f64,
    /// P-wave modulus of j's material (Pa).
    pub modulus_j: f64,
    /// Original ids.
    pub id_i: u32,
    /// Original id of j (of its source particle for a mirror ghost).
    pub id_j: u32,
    /// Contact distance d_c (m).
    pub distance: f64,
    /// Initial spacing Δp (m).
    pub dx: f64,
    /// 2 or 3.
    pub dim: usize,
    /// Onset overlap δ_s (m) over which the penalty force rises smoothly from zero (0: the sharp
    /// onset, force k (d_c − r) from the first overlap).
    pub onset: f64,
    /// Overlap the pair gains over one step at its present closing speed (m, ≥ 0): the last
    /// Δt times max(0, −v_ij·x̂_ij). A pair inside the onset is given the stiffness it reaches
    /// there, so the time step is bounded before the pair stiffens, not one step after.
    pub closing: f64,
}

/// The result of a pair law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairForce {
    /// Force magnitude along x̂_ij on i (N; N/m in 2D); positive pushes the particles apart.
    pub force: f64,
    /// Potential energy stored in the pair (J; J/m in 2D), shared half and half.
    pub energy: f64,
    /// Stiffness for the time step (N/m; N/m² in 2D): the tangent −dF/dr at this distance, or
    /// inside the onset the larger tangent the pair reaches over the next step
    /// ([`PairContext::closing`]).
    pub stiffness: f64,
}

/// An inter-body pair law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum InterBodyLaw {
    /// Repulsive penalty from the potential ½k(d_c − r)², k = κ M̄ Δp^(d−1)/d_c.
    Penalty {
        /// κ, the non-dimensional stiffness (1 gives a contact pressure of about ρc² times the
        /// relative overlap per pair).
        stiffness: f64,
    },
    /// The same penalty for overlap plus a cohesive traction between bodies that have touched.
    Cohesive {
        /// κ of the penalty.
        stiffness: f64,
        /// The traction-separation law.
        zone: CohesiveLaw,
    },
}

/// A traction-separation law for the opening δ = r − d_c of an activated pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case")]
pub enum CohesiveLaw {
    /// Constant traction σ0 up to δc (the cold-spray SPH slides).
    Dugdale(Dugdale),
    /// Linear rise to σmax at δ0, linear fall to zero at δc.
    Bilinear(Bilinear),
    /// Xu-Needleman exponential law.
    Exponential(XuNeedleman),
}

impl CohesiveLaw {
    /// Envelope traction (Pa) at opening δ (m).
    pub fn envelope(&self, delta: f64) -> f64 {
        match self {
            CohesiveLaw::Dugdale(l) => l.envelope(delta),
            CohesiveLaw::Bilinear(l) => l.envelope(delta),
            CohesiveLaw::Exponential(l) => l.envelope(delta),
        }
    }

    /// Envelope work Φ(δ) = ∫0^δ T (J/m²).
    pub fn envelope_work(&self, delta: f64) -> f64 {
        match self {
            CohesiveLaw::Dugdale(l) => l.envelope_work(delta),
            CohesiveLaw::Bilinear(l) => l.envelope_work(delta),
            CohesiveLaw::Exponential(l) => l.envelope_work(delta),
        }
    }

    /// Opening of the peak traction (m); unloading from beyond it follows the secant.
    pub fn peak_opening(&self) -> f64 {
        match self {
            CohesiveLaw::Dugdale(l) => l.peak_opening(),
            CohesiveLaw::Bilinear(l) => l.peak_opening(),
            CohesiveLaw::Exponential(l) => l.peak_opening(),
        }
    }

    /// Opening at which a pair is released for good (m).
    pub fn final_opening(&self) -> f64 {
        match self {
            CohesiveLaw::Dugdale(l) => l.final_opening(),
            CohesiveLaw::Bilinear(l) => l.final_opening(),
            CohesiveLaw::Exponential(l) => l.final_opening(),
        }
    }

    /// Work of separation up to release, G = Φ(δ_final) (J/m²).
    pub fn fracture_energy(&self) -> f64 {
        self.envelope_work(self.final_opening())
    }

    /// Traction T (Pa) and cohesive energy per area E (J/m²) at opening δ (m) for a pair whose
    /// largest opening so far is `delta_max` (m, already including δ): on the envelope while
    /// δ ≥ δmax or δmax ≤ peak opening, on the secant to the origin otherwise; T = 0 for δ ≤ 0.
    pub fn traction(&self, delta: f64, delta_max: f64) -> (f64, f64) {
        let d = delta.max(0.0);
        if delta_max <= self.peak_opening() || d >= delta_max {
            (self.envelope(d), self.envelope_work(d))
        } else {
            let tm = self.envelope(delta_max);
            let ks = tm / delta_max;
            let e = self.envelope_work(delta_max) - 0.5 * tm * delta_max + 0.5 * ks * d * d;
            (ks * d, e)
        }
    }

    /// Slope dT/dδ of the loading envelope (Pa/m) at opening δ (m).
    pub fn envelope_slope(&self, delta: f64) -> f64 {
        match self {
            CohesiveLaw::Dugdale(l) => l.envelope_slope(delta),
            CohesiveLaw::Bilinear(l) => l.envelope_slope(delta),
            CohesiveLaw::Exponential(l) => l.envelope_slope(delta),
        }
    }

    /// Largest positive envelope slope over all openings (Pa/m): the stiffest the law gets, for
    /// the set-up estimate of the time step it needs.
    pub fn max_slope(&self) -> f64 {
        match self {
            CohesiveLaw::Dugdale(_) => 0.0,
            CohesiveLaw::Bilinear(l) => l.sigma_max / l.delta_0,
            // e σmax/δn at δ = 0, falling to zero at the peak
            CohesiveLaw::Exponential(l) => std::f64::consts::E * l.sigma_max / l.delta_n,
        }
    }

    /// Tangent stiffness per area (Pa/m) of a pair at opening δ with largest opening `delta_max`
    /// (as [`Self::traction`]): the envelope slope where it is positive, the secant
    /// T(δmax)/δmax while unloading below a δmax past the peak, 0 for δ ≤ 0. What bounds the
    /// time step (`docs/sph.md#time-step`).
    pub fn tangent(&self, delta: f64, delta_max: f64) -> f64 {
        if delta <= 0.0 {
            return 0.0;
        }
        if delta_max <= self.peak_opening() || delta >= delta_max {
            self.envelope_slope(delta).max(0.0)
        } else {
            (self.envelope(delta_max) / delta_max).max(0.0)
        }
    }

    fn validate(&self, field: &str) -> Result<(), SphError> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        let bad = |k: &str, what: &str| Err(SphError::invalid(format!("{field}.{k}"), what));
        match *self {
            CohesiveLaw::Dugdale(l) => {
                if !pos(l.sigma0) {
                    return bad("sigma0", "a positive traction in Pa");
                }
                if !pos(l.delta_c) {
                    return bad("delta_c", "a positive critical opening in m");
                }
            }
            CohesiveLaw::Bilinear(l) => {
                if !pos(l.sigma_max) {
                    return bad("sigma_max", "a positive traction in Pa");
                }
                if !pos(l.delta_0) {
                    return bad("delta_0", "a positive peak opening in m");
                }
                if !(pos(l.delta_c) && l.delta_c > l.delta_0) {
                    return bad("delta_c", "a final opening in m larger than delta_0");
                }
            }
            CohesiveLaw::Exponential(l) => {
                if !pos(l.sigma_max) {
                    return bad("sigma_max", "a positive traction in Pa");
                }
                if !pos(l.delta_n) {
                    return bad("delta_n", "a positive characteristic opening in m");
                }
            }
        }
        Ok(())
    }
}

/// History of one cohesive pair, keyed by (`id_a` < `id_b`, `mirror`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CohesivePair {
    /// Smaller original id.
    pub id_a: u32,
    /// Larger original id.
    pub id_b: u32,
    /// Bit a set when the partner is the image through the symmetry plane normal to axis a.
    pub mirror: u8,
    /// Share of the interface area A_ij (m²; m in 2D).
    pub area: f64,
    /// Largest opening reached δmax (m); 0 while overlapping.
    pub delta_max: f64,
    /// Released for good.
    pub released: bool,
}

impl CohesivePair {
    /// Sort key.
    pub fn key(&self) -> (u32, u32, u8) {
        (self.id_a, self.id_b, self.mirror)
    }
}

impl Default for InterBodyLaw {
    fn default() -> Self {
        InterBodyLaw::Penalty { stiffness: 1.0 }
    }
}

impl InterBodyLaw {
    /// The cohesive law, if any.
    pub fn cohesion(&self) -> Option<&CohesiveLaw> {
        match self {
            InterBodyLaw::Penalty { .. } => None,
            InterBodyLaw::Cohesive { zone, .. } => Some(zone),
        }
    }

    /// Distance up to which other-body pairs must be found: d_c plus the final opening.
    pub fn reach(&self, distance: f64) -> f64 {
        distance + self.cohesion().map_or(0.0, |z| z.final_opening())
    }

    /// Penalty force and potential of one pair (zero for r ≥ d_c), with the smooth onset of
    /// [`penalty`] over the overlap `c.onset`.
    #[inline]
    pub fn pair_force(&self, c: &PairContext) -> PairForce {
        match *self {
            InterBodyLaw::Penalty { stiffness } | InterBodyLaw::Cohesive { stiffness, .. } => {
                let k = stiffness
                    * penalty_modulus(c.modulus_i, c.modulus_j)
                    * c.dx.powi(c.dim as i32 - 1)
                    / c.distance;
                let d = c.distance - c.r;
                let mut pf = penalty(k, d, c.onset);
                if d > 0.0 && d < c.onset && c.closing > 0.0 {
                    pf.stiffness = k * ((d + c.closing) / c.onset).min(1.0);
                }
                pf
            }
        }
    }

    /// Cohesive part for a pair with history `hist` (None: not yet activated) at context `c`; a
    /// pair in contact without history activates only when `may_activate` (the scene's
    /// [`crate::physics::bond_activation::BondActivation`] criterion holds for i or j):
    /// returns the force along x̂_ij on i (N, negative = attraction), the cohesive energy of the
    /// pair (J) and the pair's new history; None when the pair has no cohesion (never touched,
    /// or released before this step).
    pub fn cohesive_force(
        zone: &CohesiveLaw,
        c: &PairContext,
        hist: Option<&CohesivePair>,
        n_max: u32,
        mirror: u8,
        may_activate: bool,
    ) -> Option<(f64, f64, CohesivePair)> {
        let delta = c.r - c.distance;
        let (id_a, id_b) = (c.id_i.min(c.id_j), c.id_i.max(c.id_j));
        let h = match hist {
            Some(h) if h.released => return None,
            Some(h) => *h,
            None if delta < 0.0 && may_activate => CohesivePair {
                id_a,
                id_b,
                mirror,
                area: c.dx.powi(c.dim as i32 - 1) / n_max.max(1) as f64,
                delta_max: 0.0,
                released: false,
            },
            None => return None,
        };
        let dmax = h.delta_max.max(delta);
        let mut new = CohesivePair {
            delta_max: dmax,
            ..h
        };
        if dmax >= zone.final_opening() {
            new.released = true;
            return Some((0.0, h.area * zone.fracture_energy(), new));
        }
        let (t, e) = zone.traction(delta, dmax);
        Some((-h.area * t, h.area * e, new))
    }

    pub(crate) fn validate(&self, field: &str) -> Result<(), SphError> {
        let stiffness = match *self {
            InterBodyLaw::Penalty { stiffness } => stiffness,
            InterBodyLaw::Cohesive { stiffness, zone } => {
                zone.validate(&format!("{field}.zone"))?;
                stiffness
            }
        };
        if !(stiffness.is_finite() && stiffness > 0.0) {
            return Err(SphError::invalid(
                format!("{field}.stiffness"),
                "a positive non-dimensional stiffness",
            ));
        }
        Ok(())
    }
}

/// M̄ = 2 M_i M_j/(M_i + M_j), the harmonic mean of two P-wave moduli (Pa).
#[inline]
pub fn penalty_modulus(mi: f64, mj: f64) -> f64 {
    2.0 * mi * mj / (mi + mj)
}

/// The penalty pair law of spring constant `k` (N/m) at overlap δ = d_c − r (m), rising smoothly
/// over the onset overlap δ_s = `onset` (m) (docs/sph.md#contact-between-bodies). Its potential is
/// cubic, then quadratic:
///
/// φ(δ) = k δ³/(6 δ_s) for 0 ≤ δ < δ_s,   k (δ²/2 − δ_s δ/2 + δ_s²/6) beyond,
///
/// so the force F = φ′ = k δ²/(2 δ_s), then k (δ − δ_s/2), is zero at first contact and its slope
/// k min(δ/δ_s, 1) is continuous. δ_s = 0 is the sharp law φ = ½ k δ². Nothing for δ ≤ 0.
#[inline]
pub fn penalty(k: f64, overlap: f64, onset: f64) -> PairForce {
    if overlap <= 0.0 {
        return PairForce {
            force: 0.0,
            energy: 0.0,
            stiffness: 0.0,
        };
    }
    let (d, s) = (overlap, onset);
    if d < s {
        PairForce {
            force: k * d * d / (2.0 * s),
            energy: k * d * d * d / (6.0 * s),
            stiffness: k * d / s,
        }
    } else {
        PairForce {
            force: k * (d - 0.5 * s),
            energy: k * (0.5 * d * d - 0.5 * s * d + s * s / 6.0),
            stiffness: k,
        }
    }
}

/// Acoustic impedance Z = √(M ρ0) = ρ0 c_L (Pa s/m) of a material of P-wave modulus M (Pa) and
/// reference density ρ0 (kg/m³).
#[inline]
pub fn impedance(modulus: f64, rho0: f64) -> f64 {
    (modulus * rho0).sqrt()
}

/// The impulse (N s along x̂_ij on i; N s/m in 2D) of the contact dashpot −c v_n over a step Δt
/// for a pair of reduced mass μ (kg) and normal relative velocity v_n = v_ij·x̂_ij (m/s): the
/// exact solution of μ v̇_n = −c v_n for the isolated pair, J = −μ v_n (1 − e^(−c Δt/μ)), which is
/// −c v_n Δt for c Δt ≪ μ and never reverses v_n (docs/sph.md#contact-damping).
#[inline]
pub fn dashpot_impulse(c: f64, reduced_mass: f64, vn: f64, dt: f64) -> f64 {
    -reduced_mass * vn * (-(-c * dt / reduced_mass).exp_m1())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn penalty_force_is_minus_gradient_of_potential() {
        let law = InterBodyLaw::default();
        let mk = |r: f64| PairContext {
            r,
            xij: Vector3::new(r, 0.0, 0.0),
            vij: Vector3::zeros(),
            mi: 1.0,
            mj: 1.0,
            modulus_i: 1.9e11,
            modulus_j: 1.0e11,
            id_i: 0,
            id_j: 1,
            distance: 1e-6,
            dx: 1e-6,
            dim: 3,
            onset: 0.0,
            closing: 0.0,
        };
        let r = 0.9e-6;
        let d = 1e-12;
        let fd =
            -(law.pair_force(&mk(r + d)).energy - law.pair_force(&mk(r - d)).energy) / (2.0 * d);
        let f = law.pair_force(&mk(r)).force;
        assert!((fd - f).abs() < 1e-6 * f, "{fd} {f}");
        assert_eq!(law.pair_force(&mk(1.1e-6)).force, 0.0);
    }

    fn ctx(r: f64) -> PairContext {
        PairContext {
            r,
            xij: Vector3::new(r, 0.0, 0.0),
            vij: Vector3::zeros(),
            mi: 1.0,
            mj: 1.0,
            modulus_i: 1.9e11,
            modulus_j: 1.9e11,
            id_i: 7,
            id_j: 3,
            distance: 1e-6,
            dx: 1e-6,
            dim: 3,
            onset: 0.0,
            closing: 0.0,
        }
    }

    #[test]
    fn a_closing_pair_inside_the_onset_gets_the_stiffness_it_reaches_in_the_next_step() {
        let law = InterBodyLaw::Penalty { stiffness: 1.0 };
        let (dc, s) = (1e-6, 1e-7);
        let k = 1.9e11 * 1e-12 / dc;
        let at = |d: f64, closing: f64| {
            let mut c = ctx(dc - d);
            c.onset = s;
            c.closing = closing;
            law.pair_force(&c)
        };
        // at rest, or opening: the tangent k δ/δ_s
        let rest = at(0.2 * s, 0.0);
        assert!((rest.stiffness - 0.2 * k).abs() < 1e-12 * k);
        // closing by 0.3 δ_s over a step: the tangent at 0.5 δ_s; past the onset: k
        assert!((at(0.2 * s, 0.3 * s).stiffness - 0.5 * k).abs() < 1e-12 * k);
        assert_eq!(at(0.2 * s, 2.0 * s).stiffness, k);
        // the force and energy are those of the potential whatever the closing speed
        assert_eq!(at(0.2 * s, 0.3 * s).force, rest.force);
        assert_eq!(at(0.2 * s, 0.3 * s).energy, rest.energy);
        // not touching: nothing (the approach limit bounds that step)
        assert_eq!(at(-0.1 * s, 0.3 * s).stiffness, 0.0);
    }

    #[test]
    fn cohesive_energy_is_the_potential_of_the_traction_on_and_off_the_envelope() {
        let laws = [
            CohesiveLaw::Dugdale(Dugdale::default()),
            CohesiveLaw::Bilinear(Bilinear {
                sigma_max: 1e8,
                delta_0: 2e-9,
                delta_c: 1e-8,
            }),
            CohesiveLaw::Exponential(XuNeedleman {
                sigma_max: 1e8,
                delta_n: 1e-9,
            }),
        ];
        for z in laws {
            let tref = z
                .envelope(0.999 * z.peak_opening())
                .max(z.envelope(z.peak_opening()));
            for &dmax in &[0.5e-9, 3e-9, 6e-9] {
                for &d in &[0.2e-9, 1.0e-9, 2.9e-9] {
                    if d >= dmax {
                        continue;
                    }
                    let h = 1e-13;
                    let fd = (z.traction(d + h, dmax).1 - z.traction(d - h, dmax).1) / (2.0 * h);
                    let t = z.traction(d, dmax).0;
                    assert!((fd - t).abs() < 1e-5 * tref, "{z:?} {d} {dmax}");
                }
                // continuous where unloading meets the envelope
                let (t1, e1) = z.traction(dmax, dmax);
                let (t2, e2) = z.traction(dmax * (1.0 - 1e-12), dmax);
                assert!((t1 - t2).abs() < 1e-6 * t1.max(1.0) && (e1 - e2).abs() < 1e-9 * e1);
            }
            // the energy of a fully opened pair is G
            let (_, e) = z.traction(z.final_opening(), z.final_opening());
            assert!((e - z.fracture_energy()).abs() < 1e-12 * e);
        }
    }

    #[test]
    fn cohesion_is_activated_only_upon_contact_and_released_for_good() {
        let z = CohesiveLaw::Dugdale(Dugdale::default());
        // never touched: no cohesion even within reach
        assert!(InterBodyLaw::cohesive_force(&z, &ctx(1.000_000_5e-6), None, 1, 0, true).is_none());
        // touching but the activation criterion does not hold: no pair
        assert!(InterBodyLaw::cohesive_force(&z, &ctx(0.99e-6), None, 2, 0, false).is_none());
        // touching: activated, with the area share dx²/n
        let (f, e, h) = InterBodyLaw::cohesive_force(&z, &ctx(0.99e-6), None, 2, 0, true).unwrap();
        assert_eq!((f, e), (0.0, 0.0));
        assert_eq!((h.id_a, h.id_b, h.released), (3, 7, false));
        assert!((h.area - 0.5e-12).abs() < 1e-27);
        // opened by 5 nm: traction σ0 over the share of area, energy σ0 A δ
        let (f, e, h2) =
            InterBodyLaw::cohesive_force(&z, &ctx(1.005e-6), Some(&h), 2, 0, true).unwrap();
        assert!((f + 1e7 * 0.5e-12).abs() < 1e-12 * 1e-5, "{f}");
        assert!((e - 1e7 * 0.5e-12 * 5e-9).abs() < 1e-9 * e, "{e}");
        // beyond δc: released, energy G A; then no force for good, even back in contact
        let (f, e, h3) =
            InterBodyLaw::cohesive_force(&z, &ctx(1.011e-6), Some(&h2), 2, 0, true).unwrap();
        assert_eq!(f, 0.0);
        assert!(h3.released && (e - 0.1 * 0.5e-12).abs() < 1e-12 * e);
        assert!(InterBodyLaw::cohesive_force(&z, &ctx(0.9e-6), Some(&h3), 2, 0, true).is_none());
    }
}
