//! SPH solid mechanics for high-velocity impact. SI units throughout (m, kg, s, K, Pa, J).
//!
//! # One step
//!
//! The state is the particle arrays ([`Particles`], the current acceleration included) plus the
//! clock. A step of length Δt is kick-drift-kick leapfrog with one neighbour search and two
//! neighbour passes; the material update is centred on the half-step velocity. The stages, in
//! the order [`Stage::ALL`] runs them (one file each under `simulation/`):
//!
//! 1. **reorder** (every `reorder_every` steps): sort particles along a Morton curve of cells.
//! 2. **timestep**: Δt = C·min_i h/(c_i + 0.6(α_i c_i + β_i max_j|μ_ij|)) (Monaghan 1992; μ of
//!    the last force pass), c_i = √((K_i + 4G/3)/ρ_i), Δt ≤ 0.25√(h/|a|max), with conduction
//!    Δt ≤ C_th·min ρ c_p h²/k, with contact Δt ≤ C_k·min √(m_i/Σ_j k_ij) (the tangent
//!    stiffnesses of the last contact pass) and the approach limit of pairs about to touch.
//! 3. **kick_drift**: v ← v + ½Δt a (half-step velocity); x ← x + Δt (v + v_XSPH).
//! 4. **mirror** (with symmetry planes): image particles within 2h of each plane.
//! 5. **neighbours**: cell list over real and image particles.
//! 6. **rates** (pass 1, fused with the neighbour scan; same body only): neighbour list with
//!    W'(r)/r; ρ̇ = Σ m_j v_ij·∇W; L = −Σ (m_j/ρ_j) v_ij ⊗ ∇W, ∇W at the mid-step separation
//!    x_ij − ½Δt v_ij (optionally ·B⁻¹, Bonet & Lok
//!    1999; with the conservative correction ∇W → C_i∇W, C_i = B_i^-T, and weights m_j/ρ_i);
//!    XSPH; other-body pairs within the contact reach go to the contact list.
//! 7. **material**: ρ ← ρ + Δt ρ̇; S ← S + Δt (2G ė' + ΩS − SΩ) (Jaumann); J2 radial return to
//!    σ_y(ε_p, ε̇, T); ε_p, plastic work w_p;
//!    e ← e + Δt (P̄/ρ̄² ρ̇ + S̄:ε̇/ρ̄) (bars: mean of old and new, the new P iterated with the
//!    new e); P = EOS(ρ, e);
//!    T = T_s(ρ) + (e − e_s(ρ) − S:S/(4Gρ) − (1 − β) w_p)/c_p (`physics::thermal_state`).
//! 8. **stress_prep**: σ/ρ², sound speed, artificial stress R (and σ/ρ² C with the conservative
//!    kernel correction); the viscosity coefficient α_i (Morris & Monaghan 1997 switch, from
//!    tr L) and the Balsara 1995 shear limiter f_i; copied to mirrors.
//! 9. **forces** (pass 2, same body): a = Σ m_j (σ_i/ρ_i² + σ_j/ρ_j² − Π_ij I + f_ij^n(R_i+R_j))·∇W
//!    (σ_i/ρ_i² C_i + σ_j/ρ_j² C_j with the conservative correction);
//!    e += Δt ½ Σ m_j Π_ij v_ij·∇W (viscous heat, also into q_visc) minus the work of the
//!    artificial stress, with v the predicted end-of-step velocity v + ½Δt a^n and the rate the
//!    mean of this pass's and the last; P and T from the new e; max_j |μ_ij| for the next step.
//! 10. **contact** (two or more bodies): pair-potential repulsion between bodies, contact energy;
//!     with a cohesive law, the cohesive traction of activated pairs (on contact, or once a
//!     particle is past adiabatic shear instability) and their history (`physics::contact`).
//! 11. **body_force** (with gravity): a += g on free particles; its work is external energy.
//! 12. **non_reflecting** (with non-reflecting faces): viscous dashpots (Lysmer & Kuhlemeyer
//!     1969) on the outer particle layer of chosen body faces, F = −Δp^(d−1) (ρc_p v_n n +
//!     ρc_s v_t); their (negative) work is external energy (`physics::viscous_boundary`).
//! 13. **tools** (with rigid tools): penalty contact and Coulomb friction of each tool at its
//!     pose at t + Δt, frictional heat into e (T follows), reaction force and torque; the work is
//!     external energy (`tool`).
//! 14. **conduction** (with a thermal configuration): Cleary-Monaghan heat conduction over the
//!     pass-1 neighbour lists into e (T follows), fixed-temperature regions held through e and
//!     convection; boundary heat is
//!     external energy (`physics::heat_conduction`).
//! 15. **kick**: t ← t + Δt; v ← v + ½Δt a; with contact damping, the dashpot impulses of the
//!     overlapping inter-body pairs, their lost kinetic energy into e (`physics::contact`).
//! 16. **check**: NaN/inf, ρ ≤ 0, leaving the domain, collapsing Δt → [`SphError::BlowUp`].
//!
//! Stages that a configuration does not need are not in the step at all ([`Stage::needed`],
//! [`Simulation::stages`]); [`Simulation::stage_times`] reports the wall time of each. The
//! initial state is evaluated by the stages marked [`Stage::in_initial_evaluation`] with Δt = 0.
//!
//! All sums are gathered per particle over a neighbour list in a fixed order, and reductions run
//! over fixed chunks, so results are bit-identical for any thread count. [`Simulation::state`]
//! and [`Simulation::from_state`] give exact checkpoints.

pub mod analysis;
pub mod benchmarks;
pub mod config;
pub mod diagnostics;
pub mod eos;
mod error;
pub mod kernel;
pub mod material;
pub mod neighbour;
pub mod particles;
pub mod physics;
pub mod probe;
pub mod process_scaling;
pub mod simulation;
pub mod tool;
pub mod tool_mesh;

pub use config::{
    ArtificialStressConfig, Axis, ContactConfig, Dim, ImpactAxis, KernelCorrection, SolverConfig,
    SymmetryPlane, TemperatureModel, ViscosityConfig,
};
pub use diagnostics::{BodyStats, Energies};
pub use eos::Eos;
pub use error::SphError;
pub use kernel::KernelKind;
pub use material::{Material, Strength};
pub use particles::Particles;
pub use physics::contact::{CohesiveLaw, CohesivePair, InterBodyLaw};
pub use simulation::{SimState, Simulation, Stage};
