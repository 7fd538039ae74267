//! **material**: the constitutive update of every particle over Δt: density, Jaumann-rate
//! hypoelastic deviatoric stress, J2 radial return to the flow stress of the strength model
//! (plastic work), time-centred internal energy, the EOS pressure and the temperature of the new
//! state (`physics::thermal_state`; `docs/sph.md`).

use rayon::prelude::*;

use super::Simulation;
use crate::config::Dim;
use crate::material::FlowState;
use crate::particles::Particles;
use crate::physics::jaumann::deviatoric_rate;
use crate::physics::radial_return::radial_return;
use crate::physics::thermal_state::{updated_temperature, StoredEnergy};

/// At most this many fixed-point passes for the end-of-step pressure.
const PRESSURE_PASSES: u32 = 3;
/// A pass that moves the pressure by less than this fraction of |P(t)| + |P(t+Δt)| ends the
/// iteration (each pass shrinks the change by a factor of about Δt Γ ρ̇/ρ ≪ 1).
const PRESSURE_TOLERANCE: f64 = 1e-12;

impl Simulation {
    /// Integrate ρ, S and e over Δt with the rates of pass 1 (half-step velocities at the new
    /// positions): ρ ← ρ + Δt ρ̇; S ← S + Δt (2G ė' + ΩS − SΩ); radial return, plastic work and
    /// heating; e ← e + Δt (P̄/ρ̄² ρ̇ + S̄:ε̇/ρ̄) with P̄, S̄, ρ̄ the averages of the old and new
    /// values (time-centred, so the internal work matches the kinetic energy lost; the new P
    /// depends on the new e and is iterated to it); P = EOS(ρ, e);
    /// T from the new state (`physics::thermal_state`).
    pub(super) fn material_update(&mut self, dt: f64) {
        let (beta, model) = (self.cfg.taylor_quinney, self.cfg.temperature);
        let two_d = self.cfg.dim == Dim::Two;
        let mats = &self.mats;
        let materials = &self.materials;
        let Particles {
            rho,
            e,
            s,
            p,
            eps_p,
            eps_p_rate,
            temp,
            w_p,
            material,
            drho,
            de,
            l,
            t0,
            ..
        } = &mut self.p;
        rho.par_iter_mut()
            .zip(e.par_iter_mut())
            .zip(s.par_iter_mut())
            .zip(p.par_iter_mut())
            .zip(eps_p.par_iter_mut())
            .zip(eps_p_rate.par_iter_mut())
            .zip(temp.par_iter_mut())
            .zip(w_p.par_iter_mut())
            .zip(de.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((((((((rho, e), s), p), ep), epr), t), wp), de))| {
                let k = material[i] as usize;
                let mc = &mats[k];
                let mat = &materials[k];
                let (rho0, p0, s0) = (*rho, *p, *s);
                let mut heat = 0.0;
                *rho += dt * drho[i];
                let li = l[i];
                let d = 0.5 * (li + li.transpose());
                if mc.g > 0.0 {
                    let (ds, dev) = deviatoric_rate(&li, &s0, mc.g);
                    *s += dt * ds;
                    if two_d {
                        s[(0, 2)] = 0.0;
                        s[(1, 2)] = 0.0;
                        s[(2, 0)] = 0.0;
                        s[(2, 1)] = 0.0;
                    }
                    if !mc.elastic_only {
                        let rate = (2.0 / 3.0 * dev.component_mul(&dev).sum()).sqrt();
                        let st = FlowState {
                            eps_p: *ep,
                            strain_rate: rate,
                            temp: *t,
                        };
                        let sy = mat.strength.yield_stress(&st);
                        let slope = mat.strength.hardening_slope(&st);
                        let (dep, sy_new) = radial_return(s, sy, slope, mc.g);
                        *ep += dep;
                        *epr = dep / dt;
                        if dep > 0.0 {
                            let dw = 0.5 * (sy + sy_new) * dep / *rho;
                            *wp += dw;
                            heat = beta * dw;
                        }
                    }
                }
                let rho_mid = 0.5 * (rho0 + *rho);
                let s_mid = 0.5 * (s0 + *s);
                let dev_work = s_mid.component_mul(&d).sum() / rho_mid;
                let pdv = drho[i] / (rho_mid * rho_mid);
                // P̄ = ½(P(t) + P(ρ(t+Δt), e(t+Δt))) with e(t+Δt) itself depending on P̄: the
                // predictor P(ρ(t+Δt), e(t)) and up to three fixed-point passes (each divides
                // the mismatch by about Δt Γ ρ̇/ρ), stopping once the pressure no longer moves
                // (at the first pass for an EOS whose pressure does not depend on e), so the
                // pressure work matches the pressure the force pass uses
                let e_old = *e;
                let mut p_new = mat.eos.pressure(*rho, e_old);
                let mut rate_e;
                let mut passes = 0;
                loop {
                    rate_e = 0.5 * (p0 + p_new) * pdv + dev_work;
                    let p_next = mat.eos.pressure(*rho, e_old + dt * rate_e);
                    passes += 1;
                    let moved = (p_next - p_new).abs();
                    p_new = p_next;
                    if passes == PRESSURE_PASSES
                        || moved <= PRESSURE_TOLERANCE * (p_new.abs() + p0.abs())
                        || !moved.is_finite()
                    {
                        break;
                    }
                }
                *de = rate_e;
                *e = e_old + dt * rate_e;
                *p = p_new;
                *t = updated_temperature(model, *t, heat, mc.cp, || {
                    StoredEnergy::of(&mat.eos, *rho, s, *wp, mc.g, beta)
                        .temperature(*e, t0[i], mc.cp)
                });
            });
    }
}
