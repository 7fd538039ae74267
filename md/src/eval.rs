//! One-shot evaluation of a configuration: neighbour list plus EAM forces, energies and virial.

use crate::error::Result;
use crate::force::{EamForce, EvalOut};
use crate::io::extxyz::{Frame, Values};
use crate::neighbor::NeighborList;
use crate::potential::Eam;
use crate::system::System;

/// Build a system from an extxyz frame with masses from the potential.
pub fn system_from_frame(frame: &Frame, eam: &Eam) -> Result<System> {
    System::from_frame(frame, |s| eam.element_index(s).map(|e| eam.masses[e]))
}

/// Forces (into `sys.f`), energies and virial of `sys` with potential `eam`.
pub fn evaluate(sys: &mut System, eam: &Eam) -> Result<EvalOut> {
    let mut pot = EamForce::new(eam.clone(), &sys.species)?;
    let mut nl = NeighborList::default();
    nl.build(sys, eam.cut, 0);
    check_no_overlap(&nl, sys.len())?;
    Ok(pot.compute(sys, &nl))
}

/// Closest two atoms may be (Å) in a configuration given to splat: an EAM pair term diverges as
/// r → 0, and no solid or impact brings two nuclei this close.
pub const MIN_PAIR_DISTANCE: f64 = 0.5;

/// Refuse a configuration with two atoms closer than [`MIN_PAIR_DISTANCE`] (two atoms at one
/// point, overlapping bodies), naming them (1-based, as in the file).
pub fn check_no_overlap(nl: &NeighborList, n: usize) -> Result<()> {
    match nl.closest_pair(n) {
        Some((i, j, r)) if r < MIN_PAIR_DISTANCE => Err(crate::error::Error::Invalid(format!(
            "atoms {} and {} are {r:.3e} Å apart: expected at least {MIN_PAIR_DISTANCE} Å (two \
             atoms at one point, or overlapping bodies?)",
            i + 1,
            j + 1
        ))),
        _ => Ok(()),
    }
}

/// An extxyz frame of `sys` carrying `forces:R:3` (eV/Å), `energies:R:1` (eV) and, in the comment
/// line, `energy=` (eV) and `virial=` (9 components, eV, the ASE convention Σ r_ij⊗f_ij).
pub fn result_frame(sys: &System, out: &EvalOut) -> Frame {
    let mut f = sys.to_frame();
    f.set_real("forces", &sys.f);
    f.set_array("energies", 1, Values::Real(out.eatom.clone()));
    f.set_info("energy", format!("{:?}", out.energy));
    let w = out.virial;
    f.set_info(
        "virial",
        format!(
            "{:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
            w[0], w[3], w[4], w[3], w[1], w[5], w[4], w[5], w[2]
        ),
    );
    f
}
