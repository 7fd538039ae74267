//! The time loop: velocity Verlet (Swope, Andersen, Berens & Wilson, J. Chem. Phys. 76 (1982) 637)
//! in the stage order of a LAMMPS `run` with `fix nve`, so trajectories agree with LAMMPS. Every
//! stage but the neighbour decision and the forces is a hook of the fixes ([`crate::fix`]), called
//! in list order, the integration itself being the [`Nve`] fix at the head of the list:
//!
//! 1. initial integrate: v += ½Δt·f/m, x += Δt·v (frozen atoms stay, set-velocity atoms move at
//!    their velocity);
//! 2. neighbour decision: rebuild (with wrap into the box) when allowed and any atom moved more
//!    than half the skin, else refresh ghost positions;
//! 3. forces (EAM), then post-force fixes (Langevin forces; zero force on frozen/set-velocity atoms);
//! 4. final integrate: v += ½Δt·f/m;
//! 5. end of step: Berendsen rescaling, momentum zeroing.
//!
//! Units: metal (Å, ps, eV, g/mol, K, bar).

use crate::error::Result;
use crate::fix::{Fix, Nve, StepInfo};
use crate::force::{EamForce, EvalOut};
use crate::neighbor::{NeighborList, NeighborSettings};
use crate::potential::Eam;
use crate::system::System;
use crate::units::{MVV2E, NKTV2P};
use crate::velocity::{kinetic_energy, temperature};

/// Thermodynamic output of one step.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct Thermo {
    pub step: u64,
    /// Simulated time, ps.
    pub time: f64,
    /// Temperature (dof 3N−3), K.
    pub temp: f64,
    /// Potential, kinetic and total energy, eV.
    pub pe: f64,
    pub ke: f64,
    pub etotal: f64,
    /// Pressure from kinetic and virial terms, bar.
    pub press: f64,
}

/// The dynamic state of a run (see [`Simulation::state`]). Units: Å, Å/ps.
#[derive(Debug, Clone, PartialEq)]
pub struct MdState {
    /// Steps taken.
    pub step: u64,
    /// Steps since the last neighbour build.
    pub ago: u64,
    /// Step of the last neighbour build and the number of builds so far.
    pub last_build: u64,
    pub builds: u64,
    /// Positions and velocities now (Å, Å/ps).
    pub x: Vec<[f64; 3]>,
    pub v: Vec<[f64; 3]>,
    /// Forces of the last step, fixes included (eV/Å).
    pub f: Vec<[f64; 3]>,
    /// Positions at the last neighbour build (wrapped into the box).
    pub xhold: Vec<[f64; 3]>,
}

/// A running MD simulation.
pub struct Simulation {
    pub sys: System,
    pub pot: EamForce,
    pub nl: NeighborList,
    pub nset: NeighborSettings,
    /// Time step, ps.
    pub dt: f64,
    pub step: u64,
    /// Energies and virials of the last force evaluation.
    pub out: EvalOut,
    /// The fixes in the order their hooks run: [`Nve`] first, then those given to
    /// [`Simulation::new`].
    fixes: Vec<Box<dyn Fix>>,
    /// Whether [`Simulation::step`] computes per-atom energies and virials (default true).
    pub per_atom: bool,
    ago: u64,
    /// Atoms velocity Verlet integrates (no fix excludes them).
    mobile: Vec<bool>,
}

/// The fix list of a run: the integration, then the given fixes; and the atoms it integrates.
fn with_nve(n: usize, fixes: Vec<Box<dyn Fix>>) -> (Vec<Box<dyn Fix>>, Vec<bool>) {
    let mobile = (0..n)
        .map(|i| !fixes.iter().any(|f| f.excludes(i)))
        .collect();
    let mut all: Vec<Box<dyn Fix>> = Vec::with_capacity(fixes.len() + 1);
    all.push(Box::new(Nve));
    all.extend(fixes);
    (all, mobile)
}

impl Simulation {
    /// Set up: bind the potential, build the list, compute the initial forces (LAMMPS `setup`).
    pub fn new(
        mut sys: System,
        eam: Eam,
        nset: NeighborSettings,
        dt: f64,
        fixes: Vec<Box<dyn Fix>>,
    ) -> Result<Simulation> {
        let mut pot = EamForce::new(eam, &sys.species)?;
        let mut nl = NeighborList::default();
        nl.build(&mut sys, pot.cutoff() + nset.skin, 0);
        crate::eval::check_no_overlap(&nl, sys.len())?;
        let out = pot.compute(&mut sys, &nl);
        let (fixes, mobile) = with_nve(sys.len(), fixes);
        let mut s = Simulation {
            sys,
            pot,
            nl,
            nset,
            dt,
            step: 0,
            out,
            fixes,
            per_atom: true,
            ago: 0,
            mobile,
        };
        s.post_force();
        for f in &mut s.fixes {
            f.setup(&mut s.sys);
        }
        Ok(s)
    }

    /// The dynamic state a checkpoint needs to continue bit-identically (the scene supplies the
    /// rest: potential, fixes, time step).
    pub fn state(&self) -> MdState {
        MdState {
            step: self.step,
            ago: self.ago,
            last_build: self.nl.last_build,
            builds: self.nl.builds,
            x: self.sys.x.clone(),
            v: self.sys.v.clone(),
            f: self.sys.f.clone(),
            xhold: self.nl.held_positions().to_vec(),
        }
    }

    /// Continue from a saved state. The neighbour list is rebuilt from the positions held at its
    /// last build, so it is the list the interrupted run was using; the energies are recomputed
    /// from the current positions with it, and the forces are the saved ones (they include the
    /// thermostat forces drawn from the half-step velocities, which a recomputation could not
    /// reproduce): the next step gives the same numbers, bit for bit, as the uninterrupted run.
    /// `sys` is the scene's system (box, types, masses).
    pub fn resume(
        mut sys: System,
        eam: Eam,
        nset: NeighborSettings,
        dt: f64,
        fixes: Vec<Box<dyn Fix>>,
        st: MdState,
    ) -> Result<Simulation> {
        let n = sys.len();
        if st.x.len() != n || st.v.len() != n || st.f.len() != n || st.xhold.len() != n {
            return Err(crate::Error::Invalid(format!(
                "checkpoint holds {} atoms, the scene builds {n}",
                st.x.len()
            )));
        }
        let mut pot = EamForce::new(eam, &sys.species)?;
        let mut nl = NeighborList::default();
        sys.x = st.xhold;
        nl.build(&mut sys, pot.cutoff() + nset.skin, st.last_build);
        nl.builds = st.builds;
        sys.x = st.x;
        sys.v = st.v;
        nl.update_positions(&sys);
        let out = pot.compute(&mut sys, &nl);
        sys.f = st.f;
        let (fixes, mobile) = with_nve(sys.len(), fixes);
        Ok(Simulation {
            sys,
            pot,
            nl,
            nset,
            dt,
            step: st.step,
            out,
            fixes,
            per_atom: true,
            ago: st.ago,
            mobile,
        })
    }

    /// The `k`-th fix of type `T` (counting from 0 in the order given to [`Simulation::new`]), to
    /// read it or change its parameters between steps.
    pub fn fix_mut<T: Fix + 'static>(&mut self, k: usize) -> Option<&mut T> {
        self.fixes
            .iter_mut()
            .filter_map(|f| (**f).as_any_mut().downcast_mut::<T>())
            .nth(k)
    }

    /// The `k`-th fix of type `T` (see [`Simulation::fix_mut`]).
    pub fn fix<T: Fix + 'static>(&self, k: usize) -> Option<&T> {
        self.fixes
            .iter()
            .filter_map(|f| (**f).as_any().downcast_ref::<T>())
            .nth(k)
    }

    /// Choose the force kernel; rebuilds the neighbour list (the gather kernel needs a full list)
    /// and recomputes the forces.
    pub fn set_kernel(&mut self, k: crate::force::Kernel) {
        self.pot.kernel = k;
        self.nl.full = k == crate::force::Kernel::Gather;
        self.nl
            .build(&mut self.sys, self.pot.cutoff() + self.nset.skin, self.step);
        self.ago = 0;
        self.out = self.pot.compute(&mut self.sys, &self.nl);
        self.post_force();
    }

    /// Advance one step; per-atom energies and virials are computed when `self.per_atom` is set.
    pub fn step(&mut self) {
        let pa = self.per_atom;
        self.step_with(pa);
    }

    /// Advance one step, computing per-atom energies and virials (`out.eatom`, `out.vatom`) only
    /// when `per_atom` is true (totals are always computed).
    pub fn step_with(&mut self, per_atom: bool) {
        self.pot.per_atom = per_atom;
        self.step += 1;
        self.ago += 1;
        self.hook(|f, sys, at| f.initial_integrate(sys, at));
        let check = self.ago >= self.nset.delay && self.ago.is_multiple_of(self.nset.every.max(1));
        if check && self.nl.needs_rebuild(&self.sys, self.nset.skin) {
            self.nl
                .build(&mut self.sys, self.pot.cutoff() + self.nset.skin, self.step);
            self.ago = 0;
        } else {
            self.nl.update_positions(&self.sys);
        }
        self.out = self.pot.compute(&mut self.sys, &self.nl);
        self.post_force();
        self.hook(|f, sys, at| f.final_integrate(sys, at));
        self.hook(|f, sys, at| f.end_of_step(sys, at));
    }

    /// Call one hook of every fix, in list order.
    fn hook(&mut self, mut h: impl FnMut(&mut dyn Fix, &mut System, &StepInfo)) {
        let at = StepInfo {
            step: self.step,
            dt: self.dt,
            mobile: &self.mobile,
        };
        for f in &mut self.fixes {
            h(f.as_mut(), &mut self.sys, &at);
        }
    }

    fn post_force(&mut self) {
        self.hook(|f, sys, at| f.post_force(sys, at));
    }

    /// Thermodynamic state now.
    pub fn thermo(&self) -> Thermo {
        let ke = kinetic_energy(&self.sys, None);
        let temp = temperature(&self.sys, None);
        let w = self.out.virial;
        let press = (2.0 * ke + w[0] + w[1] + w[2]) / (3.0 * self.sys.volume()) * NKTV2P;
        Thermo {
            step: self.step,
            time: self.step as f64 * self.dt,
            temp,
            pe: self.out.energy,
            ke,
            etotal: self.out.energy + ke,
            press,
        }
    }

    /// Per-atom stress·volume as LAMMPS `compute stress/atom NULL` reports it (xx yy zz xy xz yz),
    /// bar·Å³: −(m v⊗v·mvv2e + W_i)·nktv2p. Empty when the last step computed no per-atom virials.
    pub fn stress_atom(&self) -> Vec<[f64; 6]> {
        (0..self.out.vatom.len())
            .map(|i| {
                let m = MVV2E * self.sys.mass(i);
                let v = self.sys.v[i];
                let w = self.out.vatom[i];
                let k = [
                    v[0] * v[0],
                    v[1] * v[1],
                    v[2] * v[2],
                    v[0] * v[1],
                    v[0] * v[2],
                    v[1] * v[2],
                ];
                let mut s = [0.0; 6];
                for d in 0..6 {
                    s[d] = -(m * k[d] + w[d]) * NKTV2P;
                }
                s
            })
            .collect()
    }
}
