//! Particle arrays (structure of arrays). Together with the clock of [`crate::SimState`] they
//! determine the next step exactly (the rate fields `drho`, `de`, `l` are diagnostics of the last
//! step; everything else is needed to resume).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// All particles of a simulation, structure of arrays. Units SI.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Particles {
    /// Position (m).
    pub x: Vec<Vector3<f64>>,
    /// Velocity (m/s).
    pub v: Vec<Vector3<f64>>,
    /// Mass (kg; in 2D kg per metre of depth).
    pub m: Vec<f64>,
    /// Density (kg/m³).
    pub rho: Vec<f64>,
    /// Specific internal energy (J/kg), plastic work and viscous heating included.
    pub e: Vec<f64>,
    /// Deviatoric stress S (Pa).
    pub s: Vec<Matrix3<f64>>,
    /// Pressure (Pa), from the EOS.
    pub p: Vec<f64>,
    /// Effective plastic strain.
    pub eps_p: Vec<f64>,
    /// Effective plastic strain rate Δε_p/Δt of the last step (1/s).
    pub eps_p_rate: Vec<f64>,
    /// Temperature (K), a function of the state: T = T_s(ρ) + (e − e_s(ρ) − e_el − (1 − β) w_p)/c_p
    /// (`physics::thermal_state`), recomputed wherever e or ρ change.
    pub temp: Vec<f64>,
    /// Specific plastic work (J/kg) accumulated.
    pub w_p: Vec<f64>,
    /// Specific viscous heat (J/kg) accumulated: ∫ ½ Σ_j m_j Π_ij v_ij·∇_iW_ij dt, the heat of the
    /// artificial viscosity alone (inside `e`; the artificial-stress work is not in it).
    pub q_visc: Vec<f64>,
    /// Body index.
    pub body: Vec<u32>,
    /// Material index.
    pub material: Vec<u32>,
    /// Fixed particles keep zero velocity and still take part in all sums.
    pub fixed: Vec<bool>,
    /// Original index (outputs are reported by id; arrays are reordered spatially).
    pub id: Vec<u32>,
    /// Acceleration (m/s²) at the current state (needed to resume).
    pub a: Vec<Vector3<f64>>,
    /// Density rate (kg/(m³ s)) of the last step (diagnostic).
    pub drho: Vec<f64>,
    /// Specific internal energy rate (W/kg) of the last step, viscous heating included
    /// (diagnostic).
    pub de: Vec<f64>,
    /// Velocity gradient L = ∂v/∂x (1/s) of the last step (diagnostic).
    pub l: Vec<Matrix3<f64>>,
    /// XSPH velocity correction (m/s) applied in the next drift (needed to resume; zero when XSPH
    /// is off).
    pub xsph_dv: Vec<Vector3<f64>>,
    /// Artificial-viscosity coefficient α_i (needed to resume): constant α, or the
    /// time-dependent value of the Morris & Monaghan 1997 switch (`config::ViscositySwitch`).
    /// [`Particles::push`] gives 0; `Simulation::new` sets the configuration's starting value.
    pub visc_alpha: Vec<f64>,
    /// max_j |μ_ij| (m/s) of the last force pass, the viscous signal speed of the time step
    /// (Monaghan 1992; needed to resume).
    pub visc_mu_max: Vec<f64>,
    /// Reference temperature T0 (K) of the particle's isentrope through (ρ0, T0, e = 0)
    /// (`physics::thermal_state`); set from the initial temperature when a simulation starts
    /// (needed to resume).
    #[serde(default)]
    pub t0: Vec<f64>,
    /// Sum of the tangent stiffnesses Σ_j k_ij (N/m; N/m² in 2D) of the particle's contact and
    /// cohesive pairs in the last contact pass: the contact time-step limit of the next step
    /// (needed to resume; zero without contact).
    #[serde(default)]
    pub k_contact: Vec<f64>,
    /// Approach limit of the next step (s): the least (r − d_c + δ_s/2)/w over the particle's
    /// other-body pairs not yet touching that close at speed w > 0 in the last contact pass, so
    /// that no pair enters contact deeper than half the onset in one step (needed to resume;
    /// infinite without such pairs).
    #[serde(default)]
    pub dt_approach: Vec<f64>,
    /// Heating rates (W/kg) of the last force pass: of the artificial viscosity and artificial
    /// stress together, and of the viscosity alone. The heat of a step is booked with the
    /// trapezoidal rule over the rates at its two ends (needed to resume).
    #[serde(default)]
    pub de_visc: Vec<[f64; 2]>,
}

impl Particles {
    /// No particles.
    pub fn new() -> Self {
        Particles::default()
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Append a particle at rest stress, zero internal energy and plastic strain; `id` is its
    /// index. Position (m), velocity (m/s), mass (kg), density (kg/m³), temperature (K).
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        x: Vector3<f64>,
        v: Vector3<f64>,
        m: f64,
        rho: f64,
        temp: f64,
        body: u32,
        material: u32,
        fixed: bool,
    ) {
        let id = self.x.len() as u32;
        self.x.push(x);
        self.v.push(if fixed { Vector3::zeros() } else { v });
        self.m.push(m);
        self.rho.push(rho);
        self.e.push(0.0);
        self.s.push(Matrix3::zeros());
        self.p.push(0.0);
        self.eps_p.push(0.0);
        self.eps_p_rate.push(0.0);
        self.temp.push(temp);
        self.w_p.push(0.0);
        self.q_visc.push(0.0);
        self.body.push(body);
        self.material.push(material);
        self.fixed.push(fixed);
        self.id.push(id);
        self.a.push(Vector3::zeros());
        self.drho.push(0.0);
        self.de.push(0.0);
        self.de_visc.push([0.0; 2]);
        self.l.push(Matrix3::zeros());
        self.xsph_dv.push(Vector3::zeros());
        self.visc_alpha.push(0.0);
        self.visc_mu_max.push(0.0);
        self.t0.push(temp);
        self.k_contact.push(0.0);
        self.dt_approach.push(f64::INFINITY);
    }

    /// Check that every array has the same length; returns the name of the first that does not.
    pub fn check_lengths(&self) -> Result<(), &'static str> {
        let n = self.x.len();
        let lens = [
            ("v", self.v.len()),
            ("m", self.m.len()),
            ("rho", self.rho.len()),
            ("e", self.e.len()),
            ("s", self.s.len()),
            ("p", self.p.len()),
            ("eps_p", self.eps_p.len()),
            ("eps_p_rate", self.eps_p_rate.len()),
            ("temp", self.temp.len()),
            ("w_p", self.w_p.len()),
            ("q_visc", self.q_visc.len()),
            ("body", self.body.len()),
            ("material", self.material.len()),
            ("fixed", self.fixed.len()),
            ("id", self.id.len()),
            ("a", self.a.len()),
            ("drho", self.drho.len()),
            ("de", self.de.len()),
            ("de_visc", self.de_visc.len()),
            ("l", self.l.len()),
            ("xsph_dv", self.xsph_dv.len()),
            ("visc_alpha", self.visc_alpha.len()),
            ("visc_mu_max", self.visc_mu_max.len()),
            ("t0", self.t0.len()),
            ("k_contact", self.k_contact.len()),
            ("dt_approach", self.dt_approach.len()),
        ];
        for (name, l) in lens {
            if l != n {
                return Err(name);
            }
        }
        Ok(())
    }

    /// Reorder every array so that new index k holds old index `perm[k]`.
    pub fn permute(&mut self, perm: &[u32]) {
        fn ap<T: Copy>(v: &mut Vec<T>, perm: &[u32]) {
            let n: Vec<T> = perm.iter().map(|&k| v[k as usize]).collect();
            *v = n;
        }
        ap(&mut self.x, perm);
        ap(&mut self.v, perm);
        ap(&mut self.m, perm);
        ap(&mut self.rho, perm);
        ap(&mut self.e, perm);
        ap(&mut self.s, perm);
        ap(&mut self.p, perm);
        ap(&mut self.eps_p, perm);
        ap(&mut self.eps_p_rate, perm);
        ap(&mut self.temp, perm);
        ap(&mut self.w_p, perm);
        ap(&mut self.q_visc, perm);
        ap(&mut self.body, perm);
        ap(&mut self.material, perm);
        ap(&mut self.fixed, perm);
        ap(&mut self.id, perm);
        ap(&mut self.a, perm);
        ap(&mut self.drho, perm);
        ap(&mut self.de, perm);
        ap(&mut self.de_visc, perm);
        ap(&mut self.l, perm);
        ap(&mut self.xsph_dv, perm);
        ap(&mut self.visc_alpha, perm);
        ap(&mut self.visc_mu_max, perm);
        ap(&mut self.t0, perm);
        ap(&mut self.k_contact, perm);
        ap(&mut self.dt_approach, perm);
    }
}
