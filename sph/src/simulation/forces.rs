//! **stress_prep** and **forces** (pass 2): the symmetric momentum equation with Monaghan
//! (1992) artificial viscosity and Gray, Monaghan & Swift (2001) artificial stress, and the
//! viscous heating that goes with them (`docs/sph.md`).

use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

use super::{Simulation, Visible};
use crate::config::KernelCorrection;
use crate::config::ViscosityLimiter;
use crate::kernel::KernelShape;
use crate::particles::Particles;
use crate::physics::artificial_stress::artificial_stress;
use crate::physics::artificial_viscosity::{monaghan_mu, monaghan_pi_of_mu};
use crate::physics::balsara_limiter::balsara_factor;
use crate::physics::thermal_state::{updated_temperature, StoredEnergy};
use crate::physics::viscosity_switch::morris_monaghan_step;

impl Simulation {
    /// σ/ρ², sound speed and artificial stress per particle; copied with mirror signs to ghosts.
    /// Then the viscosity terms over `dt` (s): [`Simulation::viscosity_prep`].
    pub(super) fn stress_prep(&mut self, dt: f64) {
        let n = self.p.len();
        let ntot = n + self.ghosts.src.len().saturating_sub(n);
        let st = &mut self.stress;
        let gh = &mut self.ghosts;
        st.sr2.resize(ntot, Matrix3::zeros());
        st.c.resize(ntot, 0.0);
        let art = self.cfg.artificial_stress;
        let dim = self.cfg.dim;
        if art.is_some() {
            st.r.resize(ntot, Matrix3::zeros());
        }
        let cons = self.cfg.kernel_correction == KernelCorrection::Conservative;
        let p = &self.p;
        let mats = &self.mats;
        let materials = &self.materials;
        st.sr2[..n]
            .par_iter_mut()
            .zip(st.c[..n].par_iter_mut())
            .enumerate()
            .for_each(|(i, (sr2, c))| {
                let k = p.material[i] as usize;
                let rho = p.rho[i];
                let kb = materials[k].eos.tangent_bulk_modulus(rho);
                *c = ((kb + 4.0 / 3.0 * mats[k].g) / rho).sqrt();
                let mut sig = p.s[i];
                sig[(0, 0)] -= p.p[i];
                sig[(1, 1)] -= p.p[i];
                sig[(2, 2)] -= p.p[i];
                *sr2 = sig / (rho * rho);
            });
        if let Some(a) = art {
            st.r[..n].par_iter_mut().enumerate().for_each(|(i, r)| {
                let rho = p.rho[i];
                *r = artificial_stress(&(st.sr2[i] * (rho * rho)), rho, a.epsilon, dim);
            });
        }
        if cons {
            // σ_i/ρ_i² C_i of the momentum equation (Bonet & Lok 1999); an image's C is the
            // mirror flip of its source's, and so is the product.
            st.sc.resize(ntot, Matrix3::zeros());
            let corr = &self.lists.corr;
            st.sc[..n]
                .par_iter_mut()
                .zip(st.sr2[..n].par_iter())
                .zip(corr[..n].par_iter())
                .for_each(|((sc, sr2), c)| *sc = sr2 * c);
        }
        if ntot > n {
            // densities were updated by the material stage; mirrors follow their sources
            for k in 0..ntot {
                gh.rho[k] = p.rho[gh.src[k] as usize];
            }
        }
        for g in n..ntot {
            let src = gh.src[g] as usize;
            let f = gh.flip[g];
            let flip = |t: &Matrix3<f64>| {
                let mut o = *t;
                for a in 0..3 {
                    for b in 0..3 {
                        o[(a, b)] *= f[a] * f[b];
                    }
                }
                o
            };
            st.sr2[g] = flip(&st.sr2[src]);
            st.c[g] = st.c[src];
            if art.is_some() {
                st.r[g] = flip(&st.r[src]);
            }
            if cons {
                st.sc[g] = flip(&st.sc[src]);
            }
        }
        // the velocity the viscous force and its heat see: the end of the step predicted with the
        // last acceleration, so that the heat booked matches the kinetic energy the two half kicks
        // of the force remove (at the half-step velocity the mismatch is first order in Δt)
        let half = 0.5 * dt;
        let gv = &gh.v;
        let src = |k: usize| if k < n { k } else { gh.src[k] as usize };
        st.v_pred.resize(ntot, Vector3::zeros());
        st.v_pred.par_iter_mut().enumerate().for_each(|(k, vp)| {
            let i = src(k);
            *vp = if p.fixed[i] {
                Vector3::zeros()
            } else if k < n {
                gv[k] + half * p.a[i]
            } else {
                gv[k] + half * p.a[i].component_mul(&gh.flip[k])
            };
        });
        self.viscosity_prep(dt);
    }

    /// The per-particle factors of the artificial viscosity (`docs/sph.md`, "Artificial
    /// viscosity"): with the Morris & Monaghan (1997) switch, α_i is advanced over `dt` (s) with
    /// ∇·v = tr L of pass 1 and the sound speed of this step (exactly, `physics::viscosity_switch`);
    /// with the Balsara (1995) limiter, f_i from L. Both are copied to the mirror images (scalars,
    /// unchanged by a reflection).
    fn viscosity_prep(&mut self, dt: f64) {
        let n = self.p.len();
        let visc = self.cfg.viscosity;
        let h = self.cfg.h;
        let super::StressTerms {
            c,
            visc_f,
            visc_alpha: alpha_all,
            ..
        } = &mut self.stress;
        let ntot = c.len();
        let src = &self.ghosts.src;
        let Particles { l, visc_alpha, .. } = &mut self.p;
        if let Some(w) = visc.switch {
            visc_alpha.par_iter_mut().enumerate().for_each(|(i, a)| {
                *a = morris_monaghan_step(
                    *a,
                    l[i].trace(),
                    c[i],
                    h,
                    w.alpha_min,
                    visc.alpha,
                    w.decay,
                    dt,
                );
            });
        }
        alpha_all.clear();
        alpha_all.extend_from_slice(visc_alpha);
        alpha_all.extend((n..ntot).map(|g| visc_alpha[src[g] as usize]));
        visc_f.clear();
        if visc.limiter == ViscosityLimiter::Balsara {
            visc_f.resize(ntot, 1.0);
            visc_f[..n]
                .par_iter_mut()
                .enumerate()
                .for_each(|(i, f)| *f = balsara_factor(&l[i], c[i], h));
            for g in n..ntot {
                visc_f[g] = visc_f[src[g] as usize];
            }
        }
    }

    /// Pass 2: dv/dt = Σ m_j (σ_i/ρ_i² + σ_j/ρ_j² − Π_ij I + f_ij^n (R_i + R_j))·∇W and the viscous
    /// heating ½ Σ m_j Π_ij v_ij·∇W, with v the predicted end-of-step velocity, added to e over
    /// `dt` (s) as the mean of this rate and the last pass's (P and T are then updated from the
    /// state) and, its viscous part, to `q_visc`; max_j |μ_ij| is kept for the time step. With
    /// the conservative kernel correction the stress term is (σ_i/ρ_i² C_i + σ_j/ρ_j² C_j)·∇W.
    pub(super) fn forces<K: KernelShape>(&mut self, dt: f64) {
        let Particles {
            x: px,
            m: pm,
            rho: prho,
            body: pbody,
            a,
            de,
            e,
            p: pres,
            material,
            q_visc,
            de_visc,
            visc_mu_max,
            temp,
            s: dev_stress,
            w_p,
            t0,
            ..
        } = &mut self.p;
        let materials = &self.materials;
        let (mats, beta, model) = (&self.mats, self.cfg.taylor_quinney, self.cfg.temperature);
        let Visible { x, m, rho, .. } = self.ghosts.visible(px, pm, prho, pbody, material);
        let st = &self.stress;
        let v = &st.v_pred;
        let kernel = self.kernel;
        let h = self.cfg.h;
        let visc = self.cfg.viscosity;
        let eta2 = (visc.eta * h) * (visc.eta * h);
        // β_ij = (β/α_max) α_ij with the switch; β itself with a constant α
        let beta_per_alpha = match visc.switch {
            Some(_) if visc.alpha > 0.0 => Some(visc.beta / visc.alpha),
            _ => None,
        };
        let (valpha, vf) = (&st.visc_alpha, &st.visc_f);
        let limiter = !vf.is_empty();
        let art = self.cfg.artificial_stress.map(|a| (a.n, 1.0 / self.w_dp));
        let nbr = &self.lists.same;
        let cons = self.cfg.kernel_correction == KernelCorrection::Conservative;
        a.par_iter_mut()
            .zip(de.par_iter_mut())
            .zip(e.par_iter_mut())
            .zip(pres.par_iter_mut())
            .zip(q_visc.par_iter_mut())
            .zip(de_visc.par_iter_mut())
            .zip(visc_mu_max.par_iter_mut())
            .zip(temp.par_iter_mut())
            .enumerate()
            .for_each(|(i, (((((((ai, dei), ei), pi_out), qi), dvi), mui), ti))| {
                let xi = x[i];
                let vi = v[i];
                let sri = st.sr2[i];
                let ci = st.c[i];
                let rhoi = rho[i];
                let mut acc = Vector3::zeros();
                let mut dvisc = 0.0;
                let mut dq = 0.0;
                let mut mu_max: f64 = 0.0;
                for &(j, gf) in &nbr[i] {
                    let j = j as usize;
                    let xij = xi - x[j];
                    let r2 = xij.norm_squared();
                    let g = xij * gf;
                    let vij = vi - v[j];
                    let mut t = if cons {
                        Matrix3::zeros()
                    } else {
                        sri + st.sr2[j]
                    };
                    let mu = monaghan_mu(vij.dot(&xij), r2, h, eta2);
                    mu_max = mu_max.max(mu.abs());
                    let alpha_ij = 0.5 * (valpha[i] + valpha[j]);
                    let beta_ij = beta_per_alpha.map_or(visc.beta, |b| b * alpha_ij);
                    let mut pi = monaghan_pi_of_mu(
                        mu,
                        0.5 * (ci + st.c[j]),
                        0.5 * (rhoi + rho[j]),
                        alpha_ij,
                        beta_ij,
                    );
                    if limiter {
                        pi *= 0.5 * (vf[i] + vf[j]);
                    }
                    if pi != 0.0 {
                        t[(0, 0)] -= pi;
                        t[(1, 1)] -= pi;
                        t[(2, 2)] -= pi;
                        let q = 0.5 * m[j] * pi * vij.dot(&g);
                        dvisc += q;
                        dq += q;
                    }
                    if let Some((n, inv_wdp)) = art {
                        let q = kernel.w_of::<K>(r2.sqrt()) * inv_wdp;
                        // n is 4 in practice (GMS 2001): an integer power avoids powf per pair.
                        let f = if n == 4.0 {
                            let q2 = q * q;
                            q2 * q2
                        } else {
                            q.powf(n)
                        };
                        let rij = f * (st.r[i] + st.r[j]);
                        t += rij;
                        // The artificial stress acts like an extra stress/ρ²; its work goes into
                        // e in the same symmetric split as the viscous term, so the energy
                        // balance stays closed: ė_i −= ½ Σ m_j v_ij·(R_ij ∇W).
                        dvisc -= 0.5 * m[j] * vij.dot(&(rij * g));
                    }
                    let mut f = t * g;
                    if cons {
                        f += (st.sc[i] + st.sc[j]) * g;
                    }
                    acc += m[j] * f;
                }
                *ai = acc;
                *mui = mu_max;
                // trapezoidal rule over the step: the heating rates at its start and its end
                let [prev, prev_q] = std::mem::replace(dvi, [dvisc, dq]);
                let (heat, heat_q) = (0.5 * (prev + dvisc), 0.5 * (prev_q + dq));
                if dt > 0.0 {
                    *qi += dt * heat_q;
                }
                if heat != 0.0 && dt > 0.0 {
                    *dei += heat;
                    *ei += dt * heat;
                    let k = material[i] as usize;
                    let eos = &materials[k].eos;
                    *pi_out = eos.pressure(rho[i], *ei);
                    let cp = mats[k].cp;
                    *ti = updated_temperature(model, *ti, 0.0, cp, || {
                        StoredEnergy::of(eos, rho[i], &dev_stress[i], w_p[i], mats[k].g, beta)
                            .temperature(*ei, t0[i], cp)
                    });
                }
            });
    }
}
