//! Wilkins-Guinan copper Taylor bar (Wilkins & Guinan, J. Appl. Phys. 44 (1973) 1200), 3D quarter
//! model: R0 3.2 mm, L0 32.4 mm, 227 m/s onto a rigid frictionless wall, ρ 8930, E 117 GPa,
//! ν 0.35, Y 0.4 GPa, linear hardening 0.1 GPa, 80 µs
//! (docs/references.md#benchmark-reference-values). FE literature: final length 21.4-21.7 mm, final
//! foot radius 6.9-7.2 mm. The setup is `sph::benchmarks::taylor::wilkins_guinan` (also run by
//! `splat validate`).
//!
//! Resolution study with these settings (final length / foot radius): dx = R0/8: 21.69 / 7.15 mm,
//! R0/10: 21.56 / 7.14 mm, R0/12: 21.48 / 7.10 mm; with α = β = 1 and no artificial stress, R0/8:
//! 22.33 / 7.29 mm.

use sph::benchmarks::taylor::{wilkins_guinan, wilkins_guinan_with, R0};
use sph::KernelCorrection;

/// Particles across the bar radius in the test.
const RESOLUTION: f64 = 10.0;

#[test]
fn wilkins_guinan_taylor_bar_lands_in_the_fe_range() {
    let dx = R0 / RESOLUTION;
    let r = wilkins_guinan(dx, 0.3).expect("stable");
    let (l, rad, e_err) = (r.length, r.foot_radius, r.energy_error);
    println!("Taylor bar: {} loose particles at the foot", r.loose);
    println!(
        "Taylor bar dx {:.3} mm: final length {:.2} mm (FE 21.4-21.7), foot radius {:.2} mm (FE 6.9-7.2), energy error {:.2} %",
        dx * 1e3,
        l * 1e3,
        rad * 1e3,
        100.0 * e_err
    );
    assert!(
        (21.4e-3..=21.7e-3).contains(&l),
        "final length {l} m outside FE 21.4-21.7 mm"
    );
    assert!(
        (6.9e-3..=7.2e-3).contains(&rad),
        "final radius {rad} m outside FE 6.9-7.2 mm"
    );
    // Kinetic energy becomes plastic work and heat; the balance must close.
    assert!(e_err < 0.02, "total energy error {e_err} (2 %)");
}

/// The conservative kernel correction (Bonet & Lok 1999; `docs/sph.md`, "Kernel correction")
/// keeps the internal work paired with the kinetic energy the stresses remove, so the energy
/// balance of the bar closes to the time-integration error (the velocity-gradient-only
/// correction, the earlier form, leaves 13.6 % at these settings).
///
/// The shape is printed, not asserted: with these settings the conservative form gives
/// 21.97 mm / 7.56 mm at R0/10, outside the FE range 21.4-21.7 / 6.9-7.2 mm, and refining to
/// R0/14 does not bring it in (the series and its dependence on the viscosity and the
/// artificial stress: `docs/sph.md`, "Kernel correction"), which is why the correction stays off
/// by default.
#[test]
fn taylor_bar_with_the_conservative_kernel_correction_keeps_its_energy() {
    let dx = R0 / RESOLUTION;
    let r = wilkins_guinan_with(dx, 0.3, KernelCorrection::Conservative).expect("stable");
    let (l, rad, e_err) = (r.length, r.foot_radius, r.energy_error);
    println!(
        "Taylor bar, conservative kernel correction, dx {:.3} mm: final length {:.2} mm (FE 21.4-21.7), foot radius {:.2} mm (FE 6.9-7.2), energy error {:.2} %, {} loose",
        dx * 1e3,
        l * 1e3,
        rad * 1e3,
        100.0 * e_err,
        r.loose
    );
    assert!(e_err < 0.01, "total energy error {e_err} (1 %)");
}
