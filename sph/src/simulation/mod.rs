//! The time loop: a [`Simulation`] owns the particles and advances them one step at a time
//! through the stages of [`Stage::ALL`], in that order (the crate documentation gives the
//! algorithm). One file per stage group:
//!
//! - `neighbourhood.rs`: **reorder**, **mirror**, **neighbours** (and the real/image choice of
//!   the arrays that neighbours see);
//! - `integrate.rs`: **timestep**, **kick_drift**, **kick**, **check**;
//! - `rates.rs`: **rates** (pass 1);
//! - `material_update.rs`: **material**;
//! - `forces.rs`: **stress_prep** and **forces** (pass 2);
//! - `contact.rs`: **contact** (penalty contact, cohesive zones, bond activation);
//! - `tools.rs`: **body_force** and **tools**;
//! - `non_reflecting.rs`: **non_reflecting** (viscous dashpots on chosen faces);
//! - `conduction.rs`: **conduction**;
//! - `diagnostics.rs`: energies, momentum and body statistics of the current state.
//!
//! The scratch arrays of a step are grouped by the stage that fills them: [`Ghosts`]
//! (mirror, kick_drift), [`Lists`] (neighbours, rates), [`StressTerms`] (stress_prep) and
//! [`InterBody`] (contact).

use std::time::Instant;

use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::config::{Dim, SolverConfig};
use crate::kernel::{CubicSpline, Kernel, KernelKind, WendlandC2};
use crate::material::Material;
use crate::neighbour::CellGrid;
use crate::particles::Particles;
use crate::physics::contact::CohesivePair;
use crate::SphError;

mod conduction;
mod contact;
mod diagnostics;
mod forces;
mod integrate;
mod material_update;
mod neighbourhood;
mod non_reflecting;
mod rates;
mod stages;
mod tools;

pub use stages::Stage;

/// Chunk length of all reductions over particles: fixed, so sums do not depend on thread count.
const CHUNK: usize = 4096;

/// Everything needed to resume a run bit-identically (together with the materials, body names and
/// configuration it was started with).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimState {
    /// Particle arrays in their current (spatially reordered) order, rates included.
    pub particles: Particles,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// Last time step (s); 0 before the first step.
    pub dt: f64,
    /// First time step (s), the reference for the collapse check; 0 before the first step.
    pub dt_initial: f64,
    /// Contact potential energy at the current state (J).
    pub contact_energy: f64,
    /// Cohesive pair histories sorted by key (empty without a cohesive law).
    #[serde(default)]
    pub cohesive_pairs: Vec<CohesivePair>,
    /// Cohesive energy at the current state (J): work of separation stored in active pairs
    /// plus that dissipated by released ones.
    #[serde(default)]
    pub cohesive_energy: f64,
    /// Heat made by the contact dashpot so far (J), already inside the internal energy.
    #[serde(default)]
    pub contact_damping_heat: f64,
    /// Tools, body force and thermal boundaries: external energy and tool state
    /// (`tool::ProcessState`; empty without them).
    #[serde(default)]
    pub process: crate::tool::ProcessState,
}

/// Derived per-material constants.
#[derive(Debug, Clone)]
struct MatConst {
    g: f64,
    cp: f64,
    p_wave: f64,
    elastic_only: bool,
}

/// Mirror images and the velocities neighbours see (filled by **mirror** and **kick_drift**).
/// With symmetry planes, `x` .. `flip` hold the real particles 0..n followed by their images;
/// without, they are empty and the real arrays are used ([`Ghosts::visible`]).
#[derive(Debug, Default)]
struct Ghosts {
    x: Vec<Vector3<f64>>,
    m: Vec<f64>,
    rho: Vec<f64>,
    body: Vec<u32>,
    mat: Vec<u32>,
    /// Real particle each entry stands for.
    src: Vec<u32>,
    /// Sign of each axis in the image (+1 for real particles).
    flip: Vec<Vector3<f64>>,
    /// Half-step velocities (m/s) of real particles then images; always filled.
    v: Vec<Vector3<f64>>,
}

/// The arrays a neighbour sees, real particles followed by mirror images when there are any.
struct Visible<'a> {
    x: &'a [Vector3<f64>],
    m: &'a [f64],
    rho: &'a [f64],
    body: &'a [u32],
    mat: &'a [u32],
}

impl Ghosts {
    /// Whether mirror images exist this step.
    fn any(&self) -> bool {
        !self.src.is_empty()
    }

    /// The one place where the neighbour-visible arrays are chosen: the image arrays when there
    /// are mirror images, the real particles' arrays (given) otherwise.
    fn visible<'a>(
        &'a self,
        x: &'a [Vector3<f64>],
        m: &'a [f64],
        rho: &'a [f64],
        body: &'a [u32],
        mat: &'a [u32],
    ) -> Visible<'a> {
        if self.any() {
            Visible {
                x: &self.x,
                m: &self.m,
                rho: &self.rho,
                body: &self.body,
                mat: &self.mat,
            }
        } else {
            Visible {
                x,
                m,
                rho,
                body,
                mat,
            }
        }
    }
}

/// Cell list and neighbour lists (filled by **neighbours** and **rates**).
#[derive(Debug, Default)]
struct Lists {
    grid: CellGrid,
    /// Same-body neighbours of each real particle with W'(r)/r (1/m²).
    same: Vec<Vec<(u32, f64)>>,
    /// Other-body particles within the contact reach of each real particle.
    other: Vec<Vec<u32>>,
    /// Volume m/ρ (m³) of every visible particle.
    vol: Vec<f64>,
    /// Number of (directed) same-body pairs.
    pairs: u64,
    /// Kernel-correction matrix C_i = B_i^-T of each real particle (with the conservative
    /// correction; identity where B is not safely invertible).
    corr: Vec<Matrix3<f64>>,
}

/// Per-particle terms of pass 2 for real particles then images (filled by **stress_prep**).
#[derive(Debug, Default)]
struct StressTerms {
    /// σ/ρ² (Pa m⁶/kg²).
    sr2: Vec<Matrix3<f64>>,
    /// Artificial stress R (Pa m⁶/kg², with artificial stress only).
    r: Vec<Matrix3<f64>>,
    /// Sound speed √((K + 4G/3)/ρ) (m/s).
    c: Vec<f64>,
    /// σ/ρ² · C (Pa m⁶/kg², with the conservative kernel correction only).
    sc: Vec<Matrix3<f64>>,
    /// Shear-limiter factor f of the artificial viscosity (Balsara 1995; 1 without limiter).
    visc_f: Vec<f64>,
    /// Artificial-viscosity coefficient α_i (copy of `Particles::visc_alpha`, images included).
    visc_alpha: Vec<f64>,
    /// End-of-step velocity predicted for the velocity-dependent terms of the force pass,
    /// v^(n+½) + Δt/2 a^n (m/s; images included).
    v_pred: Vec<Vector3<f64>>,
}

/// Scratch of the **contact** stage.
#[derive(Debug, Default)]
struct InterBody {
    /// Contact energy per real particle (J).
    energy: Vec<f64>,
    /// Other-body partners within d_c per real particle (for the area share of new bonds).
    partners: Vec<u32>,
    /// This step's cohesive pair records (owner side) with their energies (J).
    records: Vec<Vec<(CohesivePair, f64)>>,
    /// Per real particle: may activate a cohesive pair (only with an activation criterion).
    bondable: Vec<bool>,
}

/// An SPH solid-mechanics simulation.
pub struct Simulation {
    p: Particles,
    materials: Vec<Material>,
    mats: Vec<MatConst>,
    body_names: Vec<String>,
    cfg: SolverConfig,
    kernel: Kernel,
    w_dp: f64,
    /// The stages this configuration runs, in step order, with their accumulated wall time (s).
    stages: Vec<(Stage, f64)>,
    time: f64,
    step: u64,
    dt: f64,
    dt_initial: f64,
    contact_energy: f64,
    cohesive_pairs: Vec<CohesivePair>,
    cohesive_energy: f64,
    contact_damping_heat: f64,
    process: crate::tool::ProcessState,
    ghosts: Ghosts,
    lists: Lists,
    stress: StressTerms,
    inter: InterBody,
}

impl Simulation {
    /// Set up a simulation from particles at rest stress (pressure is computed from the EOS), the
    /// materials indexed by `Particles::material`, the body names indexed by `Particles::body`.
    pub fn new(
        mut particles: Particles,
        materials: Vec<Material>,
        body_names: Vec<String>,
        config: SolverConfig,
    ) -> Result<Simulation, SphError> {
        if particles.t0.is_empty() && particles.q_visc.is_empty() {
            // arrays filled field by field rather than by `Particles::push`: T0 is set below
            particles.t0 = vec![0.0; particles.len()];
            particles.q_visc = vec![0.0; particles.len()];
        }
        Self::validate(&particles, &materials, &body_names, &config)?;
        for i in 0..particles.len() {
            let mat = &materials[particles.material[i] as usize];
            particles.p[i] = mat.eos.pressure(particles.rho[i], particles.e[i]);
            if particles.fixed[i] {
                particles.v[i] = Vector3::zeros();
            }
        }
        // α_i starts at α_min with the Morris & Monaghan switch (no compression yet), else α.
        let alpha0 = config
            .viscosity
            .switch
            .map_or(config.viscosity.alpha, |w| w.alpha_min);
        particles.visc_alpha.iter_mut().for_each(|a| *a = alpha0);
        let mut sim = Self::assemble(particles, materials, body_names, config);
        sim.process_init();
        sim.init_reference_temperatures();
        let v = sim.p.v.clone();
        sim.ghosts.v.clear();
        sim.ghosts.v.extend_from_slice(&v);
        sim.evaluate_initial();
        Ok(sim)
    }

    /// Resume from a saved state; the next `step()` gives bit-identical results to the run that
    /// produced the state.
    pub fn from_state(
        mut state: SimState,
        materials: Vec<Material>,
        body_names: Vec<String>,
        config: SolverConfig,
    ) -> Result<Simulation, SphError> {
        let resume_old = state.particles.t0.is_empty() && !state.particles.is_empty();
        if state.particles.q_visc.is_empty() {
            state.particles.q_visc = vec![0.0; state.particles.len()];
        }
        if resume_old {
            state.particles.t0 = state.particles.temp.clone();
        }
        Self::validate(&state.particles, &materials, &body_names, &config)?;
        for (k, &t) in [
            state.time,
            state.dt,
            state.dt_initial,
            state.contact_energy,
            state.cohesive_energy,
            state.contact_damping_heat,
        ]
        .iter()
        .enumerate()
        {
            if !t.is_finite() {
                let name = [
                    "time",
                    "dt",
                    "dt_initial",
                    "contact_energy",
                    "cohesive_energy",
                    "contact_damping_heat",
                ][k];
                return Err(SphError::invalid(
                    format!("state.{name}"),
                    "a finite number",
                ));
            }
        }
        let mut sim = Self::assemble(state.particles, materials, body_names, config);
        if sim.cfg.viscosity.switch.is_none() {
            // constant α: the configuration's, whatever the state carried
            let alpha = sim.cfg.viscosity.alpha;
            sim.p.visc_alpha.iter_mut().for_each(|a| *a = alpha);
        }
        if resume_old {
            // a state saved before the reference temperature existed: the isentrope through
            // the current temperature
            sim.init_reference_temperatures();
        }
        sim.time = state.time;
        sim.step = state.step;
        sim.dt = state.dt;
        sim.dt_initial = state.dt_initial;
        if sim.has(Stage::Contact) {
            sim.contact_energy = state.contact_energy;
        }
        let mut pairs = state.cohesive_pairs;
        if !pairs.windows(2).all(|w| w[0].key() < w[1].key())
            || pairs
                .iter()
                .any(|c| !(c.area.is_finite() && c.area > 0.0 && c.delta_max.is_finite()))
        {
            return Err(SphError::invalid(
                "state.cohesive_pairs",
                "pairs sorted by (id_a, id_b, mirror) without repeats, with positive areas",
            ));
        }
        if sim
            .cfg
            .contact
            .as_ref()
            .and_then(|c| c.law.cohesion())
            .is_none()
        {
            pairs.clear();
        }
        sim.cohesive_pairs = pairs;
        sim.cohesive_energy = state.cohesive_energy;
        sim.contact_damping_heat = state.contact_damping_heat;
        sim.process = state.process;
        if sim.process.tool_force.is_empty() {
            sim.process_init();
        }
        Ok(sim)
    }

    /// The full solver state (a copy), for checkpoints.
    pub fn state(&self) -> SimState {
        SimState {
            particles: self.p.clone(),
            time: self.time,
            step: self.step,
            dt: self.dt,
            dt_initial: self.dt_initial,
            contact_energy: self.contact_energy,
            cohesive_pairs: self.cohesive_pairs.clone(),
            cohesive_energy: self.cohesive_energy,
            contact_damping_heat: self.contact_damping_heat,
            process: self.process.clone(),
        }
    }

    fn validate(
        p: &Particles,
        materials: &[Material],
        body_names: &[String],
        cfg: &SolverConfig,
    ) -> Result<(), SphError> {
        cfg.validate()?;
        if materials.is_empty() {
            return Err(SphError::invalid("materials", "at least one material"));
        }
        for (k, m) in materials.iter().enumerate() {
            m.validate(&format!("materials[{k}] ({})", m.name))?;
        }
        if let Err(name) = p.check_lengths() {
            return Err(SphError::invalid(
                format!("particles.{name}"),
                "the same length as particles.x",
            ));
        }
        if p.is_empty() {
            return Err(SphError::invalid("particles", "at least one particle"));
        }
        if p.len() >= u32::MAX as usize {
            return Err(SphError::invalid(
                "particles",
                "fewer than 2^32 - 1 particles",
            ));
        }
        let fin3 = |v: &Vector3<f64>| v.iter().all(|c| c.is_finite());
        for i in 0..p.len() {
            let at = |f: &str| format!("particles.{f}[{i}] (id {})", p.id[i]);
            if !fin3(&p.x[i]) {
                return Err(SphError::invalid(at("x"), "a finite position in m"));
            }
            if cfg.dim == Dim::Two && (p.x[i].z != 0.0 || p.v[i].z != 0.0) {
                return Err(SphError::invalid(at("x"), "z = 0 and v_z = 0 in 2D"));
            }
            if !fin3(&p.v[i]) {
                return Err(SphError::invalid(at("v"), "a finite velocity in m/s"));
            }
            if !(p.m[i].is_finite() && p.m[i] > 0.0) {
                return Err(SphError::invalid(at("m"), "a positive mass in kg"));
            }
            if !(p.rho[i].is_finite() && p.rho[i] > 0.0) {
                return Err(SphError::invalid(at("rho"), "a positive density in kg/m^3"));
            }
            if !(p.temp[i].is_finite() && p.temp[i] >= 0.0) {
                return Err(SphError::invalid(at("temp"), "a temperature in K"));
            }
            if !p.e[i].is_finite() || !p.s[i].iter().all(|v| v.is_finite()) {
                return Err(SphError::invalid(at("e/s"), "finite energy and stress"));
            }
            if p.body[i] as usize >= body_names.len() {
                return Err(SphError::invalid(
                    at("body"),
                    format!(
                        "a body index below {} (the number of body names)",
                        body_names.len()
                    ),
                ));
            }
            if p.material[i] as usize >= materials.len() {
                return Err(SphError::invalid(
                    at("material"),
                    format!("a material index below {}", materials.len()),
                ));
            }
        }
        for (k, sp) in cfg.symmetry.iter().enumerate() {
            let a = sp.axis.index();
            let below = p.x.iter().any(|x| x[a] < sp.position);
            let above = p.x.iter().any(|x| x[a] > sp.position);
            if below && above {
                return Err(SphError::invalid(
                    format!("config.symmetry[{k}]"),
                    "all particles on one side of the symmetry plane",
                ));
            }
        }
        for (k, f) in cfg.non_reflecting.iter().enumerate() {
            if f.body as usize >= body_names.len() {
                return Err(SphError::invalid(
                    format!("config.non_reflecting[{k}].body"),
                    format!("a body index below {}", body_names.len()),
                ));
            }
        }
        if let Some((lo, hi)) = &cfg.domain {
            if let Some(i) =
                (0..p.len()).find(|&i| (0..3).any(|a| p.x[i][a] < lo[a] || p.x[i][a] > hi[a]))
            {
                return Err(SphError::invalid(
                    format!("particles.x[{i}] (id {})", p.id[i]),
                    "a position inside config.domain",
                ));
            }
        }
        Ok(())
    }

    fn assemble(
        p: Particles,
        materials: Vec<Material>,
        body_names: Vec<String>,
        cfg: SolverConfig,
    ) -> Simulation {
        let kernel = Kernel::new(cfg.kernel, cfg.dim, cfg.h);
        let mats = materials
            .iter()
            .map(|m| MatConst {
                g: m.shear_modulus,
                cp: m.cp,
                p_wave: m.p_wave_modulus(),
                elastic_only: !m.strength.is_plastic(),
            })
            .collect();
        let nbodies = {
            let mut seen = vec![false; body_names.len()];
            for &b in &p.body {
                seen[b as usize] = true;
            }
            seen.iter().filter(|&&s| s).count()
        };
        let stages = Stage::ALL
            .into_iter()
            .filter(|s| s.needed(&cfg, nbodies))
            .map(|s| (s, 0.0))
            .collect();
        let n = p.len();
        let w_dp = kernel.w(cfg.dx);
        Simulation {
            p,
            materials,
            mats,
            body_names,
            kernel,
            w_dp,
            stages,
            time: 0.0,
            step: 0,
            dt: 0.0,
            dt_initial: 0.0,
            contact_energy: 0.0,
            cohesive_pairs: Vec::new(),
            cohesive_energy: 0.0,
            contact_damping_heat: 0.0,
            process: Default::default(),
            ghosts: Ghosts::default(),
            lists: Lists {
                same: vec![Vec::new(); n],
                other: vec![Vec::new(); n],
                ..Default::default()
            },
            stress: StressTerms::default(),
            inter: InterBody {
                energy: vec![0.0; n],
                ..Default::default()
            },
            cfg,
        }
    }

    /// Set each particle's reference temperature T0 so that its temperature of state
    /// (`physics::thermal_state`) is its current temperature: a particle may start preheated,
    /// compressed or with internal energy.
    fn init_reference_temperatures(&mut self) {
        let beta = self.cfg.taylor_quinney;
        let p = &mut self.p;
        for i in 0..p.len() {
            let k = p.material[i] as usize;
            let st = crate::physics::thermal_state::StoredEnergy::of(
                &self.materials[k].eos,
                p.rho[i],
                &p.s[i],
                p.w_p[i],
                self.mats[k].g,
                beta,
            );
            p.t0[i] = st.reference_temperature(p.temp[i], p.e[i], self.mats[k].cp);
        }
    }

    fn has(&self, s: Stage) -> bool {
        self.stages.iter().any(|t| t.0 == s)
    }

    /// Advance one time step: every stage of [`Simulation::stages`] in order, each timed.
    pub fn step(&mut self) -> Result<(), SphError> {
        let mut dt = 0.0;
        for k in 0..self.stages.len() {
            let stage = self.stages[k].0;
            let t0 = Instant::now();
            let r = self.run_stage(stage, &mut dt);
            self.stages[k].1 += t0.elapsed().as_secs_f64();
            r?;
        }
        Ok(())
    }

    /// Accelerations and contact of the initial state: the stages that are
    /// [`Stage::in_initial_evaluation`], with Δt = 0.
    fn evaluate_initial(&mut self) {
        let mut dt = 0.0;
        for k in 0..self.stages.len() {
            let stage = self.stages[k].0;
            if stage.in_initial_evaluation() {
                let t0 = Instant::now();
                // none of these stages can fail
                let _ = self.run_stage(stage, &mut dt);
                self.stages[k].1 += t0.elapsed().as_secs_f64();
            }
        }
    }

    /// Run one stage; `dt` is the step's Δt (s), set by [`Stage::TimeStep`].
    fn run_stage(&mut self, stage: Stage, dt: &mut f64) -> Result<(), SphError> {
        let dt_now = *dt;
        match stage {
            Stage::Reorder => {
                if self.step.is_multiple_of(self.cfg.reorder_every) {
                    self.reorder();
                }
            }
            Stage::TimeStep => *dt = self.time_step()?,
            Stage::KickDrift => self.kick_drift(dt_now),
            Stage::Mirror => self.mirror(),
            Stage::Neighbours => self.neighbours(),
            Stage::Rates => match self.cfg.kernel {
                KernelKind::CubicSpline => self.rates::<CubicSpline>(dt_now),
                KernelKind::WendlandC2 => self.rates::<WendlandC2>(dt_now),
            },
            Stage::Material => self.material_update(dt_now),
            Stage::StressPrep => self.stress_prep(dt_now),
            Stage::Forces => match self.cfg.kernel {
                KernelKind::CubicSpline => self.forces::<CubicSpline>(dt_now),
                KernelKind::WendlandC2 => self.forces::<WendlandC2>(dt_now),
            },
            Stage::Contact => self.contact(),
            Stage::BodyForce => self.body_force(dt_now),
            Stage::NonReflecting => self.non_reflecting(dt_now),
            Stage::Tools => self.tools_stage(self.time + dt_now, dt_now),
            Stage::Conduction => self.conduction(dt_now),
            Stage::Kick => {
                self.time += dt_now;
                self.step += 1;
                self.dt = dt_now;
                self.kick(dt_now);
                if self.has(Stage::Contact) {
                    self.contact_damping(dt_now);
                }
            }
            Stage::Check => self.check()?,
        }
        Ok(())
    }

    // ---------------------------------------------------------------- accessors

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }
    /// Last time step (s), 0 before the first step.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// The particles (current, spatially reordered order; use `id` to identify them).
    pub fn particles(&self) -> &Particles {
        &self.p
    }
    /// The configuration.
    pub fn config(&self) -> &SolverConfig {
        &self.cfg
    }
    /// The materials.
    pub fn materials(&self) -> &[Material] {
        &self.materials
    }
    /// The body names.
    pub fn body_names(&self) -> &[String] {
        &self.body_names
    }
    /// The stages this simulation runs, in order.
    pub fn stages(&self) -> Vec<Stage> {
        self.stages.iter().map(|t| t.0).collect()
    }
    /// Accumulated wall time per stage (stage name, seconds) in stage order.
    pub fn stage_times(&self) -> Vec<(&'static str, f64)> {
        self.stages.iter().map(|(s, t)| (s.name(), *t)).collect()
    }
    /// Reset the stage timers.
    pub fn reset_stage_times(&mut self) {
        for t in &mut self.stages {
            t.1 = 0.0;
        }
    }
    /// Number of (directed) same-body neighbour pairs in the last neighbour build.
    pub fn neighbour_pairs(&self) -> u64 {
        self.lists.pairs
    }
}

/// Sum over fixed-size chunks combined in order: the same result for any thread count.
fn chunked_sum(v: &[f64]) -> f64 {
    let parts: Vec<f64> = v.par_chunks(CHUNK).map(|c| c.iter().sum()).collect();
    parts.iter().sum()
}
