//! Conservation and reproducibility of the solver: a two-body head-on elastic collision
//! (momentum to round-off, energy within 1 %), bit-identical results with 1 and 2 threads, and
//! exact checkpoint/restart.

mod core_support;

use core_support::{elastic_steel, fill_box};
use nalgebra::Vector3;
use sph::{Dim, Particles, Simulation, SolverConfig};

const DX: f64 = 1.0e-4;

/// Block A (8×8×8) at 100 m/s towards block B (8×8×6) at rest, gap 1.5 dx.
fn collision() -> Simulation {
    let mut p = Particles::new();
    let l = 8.0 * DX;
    fill_box(
        &mut p,
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(l, l, l),
        DX,
        7800.0,
        Vector3::new(0.0, 0.0, 100.0),
        0,
        0,
        false,
    );
    let z0 = l + 1.5 * DX;
    fill_box(
        &mut p,
        Vector3::new(0.0, 0.0, z0),
        Vector3::new(l, l, z0 + 6.0 * DX),
        DX,
        7800.0,
        Vector3::zeros(),
        1,
        0,
        false,
    );
    let mut cfg = SolverConfig::new(Dim::Three, DX);
    cfg.reorder_every = 7;
    Simulation::new(p, vec![elastic_steel()], vec!["a".into(), "b".into()], cfg).unwrap()
}

#[test]
fn head_on_elastic_collision_conserves_momentum_and_energy() {
    let mut sim = collision();
    let p0 = sim.momentum();
    let e0 = sim.energies();
    let scale: f64 = {
        let p = sim.particles();
        (0..p.len()).map(|i| p.m[i] * p.v[i].norm()).sum()
    };
    let mut max_contact: f64 = 0.0;
    // c_L ≈ 5800 m/s: the blocks meet after ~1 µs and separate after a wave round trip.
    let t_end = 4.0e-6;
    while sim.time() < t_end {
        sim.step().unwrap();
        max_contact = max_contact.max(sim.energies().contact);
        let dp = (sim.momentum() - p0).norm();
        assert!(
            dp <= 1e-12 * scale,
            "momentum drift {dp} at step {}",
            sim.step_count()
        );
    }
    let e = sim.energies();
    assert!(max_contact > 0.0, "the bodies never touched");
    assert!(
        ((e.total - e0.total) / e0.total).abs() < 0.01,
        "energy {} -> {} ({:?})",
        e0.total,
        e.total,
        e
    );
    // The bodies separated again: B moves away faster than A (elastic rebound).
    let b = sim.body_stats();
    assert!(b[1].com_velocity.z > b[0].com_velocity.z, "{:?}", b);
    assert_eq!(e.contact, 0.0, "still in contact at the end");
}

fn run_steps(n: usize) -> Particles {
    let mut sim = collision();
    for _ in 0..n {
        sim.step().unwrap();
    }
    sim.particles().clone()
}

#[test]
fn one_and_two_threads_are_bit_identical() {
    let pool1 = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let pool2 = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let a = pool1.install(|| run_steps(120));
    let b = pool2.install(|| run_steps(120));
    assert!(a == b, "particle arrays differ between 1 and 2 threads");
}

#[test]
fn checkpoint_restart_is_bit_identical() {
    let mut full = collision();
    for _ in 0..150 {
        full.step().unwrap();
    }
    let mut first = collision();
    for _ in 0..61 {
        first.step().unwrap();
    }
    let state = first.state();
    let (mats, names, cfg) = (
        first.materials().to_vec(),
        first.body_names().to_vec(),
        first.config().clone(),
    );
    drop(first);
    let mut resumed = Simulation::from_state(state, mats, names, cfg).unwrap();
    for _ in 61..150 {
        resumed.step().unwrap();
    }
    assert!(resumed.state() == full.state(), "resumed run differs");
}

/// The energy partition of a plastic impact (OFHC Cu, Johnson-Cook with a Mie-Grüneisen EOS,
/// block at 300 m/s onto a block at rest, no artificial stress, tools or conduction): kinetic +
/// elastic (deviatoric and volumetric) + cold work + heat + contact − external equals the total
/// kinetic + internal + contact + cohesive − external to round-off at every step; the heat is the
/// plastic heat β w_p plus the viscous heat Σ m q_visc, with the rest ("other heat", here only the
/// time-integration error of the stored terms) small beside them.
#[test]
fn energy_partition_sums_to_the_total_energy_and_heat_is_plastic_plus_viscous() {
    let cu = sph::material::library::builtin("ofhc-cu").expect("built-in OFHC Cu");
    let mut p = Particles::new();
    let l = 8.0 * DX;
    fill_box(
        &mut p,
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(l, l, l),
        DX,
        cu.rho0,
        Vector3::new(0.0, 0.0, 300.0),
        0,
        0,
        false,
    );
    let z0 = l + 1.5 * DX;
    fill_box(
        &mut p,
        Vector3::new(0.0, 0.0, z0),
        Vector3::new(l, l, z0 + 6.0 * DX),
        DX,
        cu.rho0,
        Vector3::zeros(),
        1,
        0,
        false,
    );
    let cfg = SolverConfig::new(Dim::Three, DX);
    let mut sim = Simulation::new(p, vec![cu], vec!["a".into(), "b".into()], cfg).unwrap();
    let e0 = sim.energies();
    assert_eq!(e0.partition_total(), e0.total);
    while sim.time() < 2.0e-6 {
        sim.step().unwrap();
        let e = sim.energies();
        let scale = e.kinetic + e.internal.abs() + e.contact;
        assert!(
            (e.partition_total() - e.total).abs() <= 1e-12 * scale,
            "step {}: partition {} vs total {}",
            sim.step_count(),
            e.partition_total(),
            e.total
        );
    }
    let e = sim.energies();
    let dissipated = e.plastic_heat + e.viscous_heat;
    println!(
        "kinetic {:.4e} -> {:.4e} J; elastic dev {:.4e}, vol {:.4e}, cold work {:.4e}, plastic heat {:.4e}, viscous heat {:.4e}, other heat {:.4e}, contact {:.4e} J",
        e0.kinetic,
        e.kinetic,
        e.elastic_deviatoric,
        e.elastic_volumetric,
        e.cold_work,
        e.plastic_heat,
        e.viscous_heat,
        e.other_heat,
        e.contact
    );
    assert!(e.plastic_heat > 0.0 && e.viscous_heat > 0.0, "{e:?}");
    assert!(
        (e.plastic_heat - 0.9 * e.plastic_work).abs() <= 1e-12 * e.plastic_work,
        "β w_p"
    );
    assert!(
        e.other_heat.abs() < 0.05 * dissipated,
        "other heat {} vs plastic + viscous {}",
        e.other_heat,
        dissipated
    );
}

/// Largest |E(t) − E0|/E0 of one Cu body whose two halves meet head-on at ±200 m/s (no contact:
/// a single body, so only the bulk SPH terms act; plastic flow, a shock and its release) over
/// 0.4 µs at the CFL number `cfl`, with the Monaghan viscosity α = β = `alpha`.
fn bulk_impact_energy_error(cfl: f64, alpha: f64) -> f64 {
    let cu = sph::material::library::builtin("ofhc-cu").expect("built-in OFHC Cu");
    let mut p = Particles::new();
    let l = 8.0 * DX;
    for (z0, vz) in [(0.0, 200.0), (l, -200.0)] {
        fill_box(
            &mut p,
            Vector3::new(0.0, 0.0, z0),
            Vector3::new(l, l, z0 + l),
            DX,
            cu.rho0,
            Vector3::new(0.0, 0.0, vz),
            0,
            0,
            false,
        );
    }
    let mut cfg = SolverConfig::new(Dim::Three, DX);
    cfg.cfl = cfl;
    cfg.viscosity = sph::ViscosityConfig::constant(alpha, alpha, 0.1);
    let mut sim = Simulation::new(p, vec![cu], vec!["block".into()], cfg).unwrap();
    let e0 = sim.energies().total;
    let mut worst: f64 = 0.0;
    while sim.time() < 0.4e-6 {
        sim.step().unwrap();
        worst = worst.max(((sim.energies().total - e0) / e0).abs());
    }
    worst
}

/// The time discretisation conserves energy at second order in the step (`docs/sph.md`, "Time
/// integration"): the rates of a step are taken at the pairs' mid-step separation, the pressure
/// work with the end-of-step pressure the force pass uses, and the viscous heat from the
/// predicted end-of-step velocity by the trapezoidal rule. Measured (largest error at CFL
/// 0.4 / 0.2 / 0.1):
/// - without viscosity 0.40 / 0.10 / 0.026 % (order 2.0);
/// - with α = β = 1: 0.25 / 0.083 / 0.033 % (order 1.6, 1.35).
///
/// With any of the three terms at first order (the predictor pressure P(ρ(t+Δt), e(t)) in the
/// pressure work, or the viscous heat booked at the half-step velocity) the observed order falls
/// to about 1, below the bounds asserted here.
#[test]
fn energy_error_of_a_plastic_impact_falls_at_second_order_in_the_time_step() {
    let order = |a: f64, b: f64| (a / b).log2();
    for (alpha, min_order, max_error) in [(0.0, 1.8, 0.005), (1.0, 1.2, 0.004)] {
        let e: Vec<f64> = [0.4, 0.2, 0.1]
            .iter()
            .map(|&c| bulk_impact_energy_error(c, alpha))
            .collect();
        let (p1, p2) = (order(e[0], e[1]), order(e[1], e[2]));
        println!(
            "alpha = beta = {alpha}: energy error {:.3e} / {:.3e} / {:.3e} at CFL 0.4 / 0.2 / 0.1; observed orders {p1:.2}, {p2:.2}",
            e[0], e[1], e[2]
        );
        assert!(e[0] < max_error, "energy error {} at CFL 0.4", e[0]);
        assert!(
            p1 > min_order && p2 > min_order,
            "alpha {alpha}: observed orders {p1:.2}, {p2:.2} (at least {min_order} expected)"
        );
    }
}
