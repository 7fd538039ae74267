//! Post-processing of particle (or atom) sets: functions over plain slices, with no solver state,
//! so they run on SPH particles and, through the bridge, on MD atoms converted to SI.
//!
//! - [`jetting`]: jet extent and height beyond the contact radius, largest outward radial
//!   velocity, flattening ratio, fraction above a plastic-strain threshold, plastic strain at the
//!   contact edge.
//! - [`crater`]: crater depth of a substrate under the impact axis, from a tracked surface patch
//!   fitted on the axis.
//! - [`strain_jump`]: the abrupt rise of the contact-edge plastic strain over time, the
//!   shear-instability signature of Assadi et al. (Acta Mater 51 (2003) 4379).

pub mod crater;
pub mod jetting;
pub mod strain_jump;
