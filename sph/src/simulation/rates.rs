//! **rates** (pass 1), fused with the neighbour scan: continuity density rate, velocity
//! gradient (optionally with the Bonet & Lok 1999 corrected gradient, and then also the
//! correction matrix C_i = B_i^-T that pass 2 uses), XSPH velocity (Monaghan 1989), and the
//! neighbour lists that pass 2, contact and conduction use (`docs/sph.md`).

use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

use super::{Simulation, Stage, Visible};
use crate::config::KernelCorrection;
use crate::kernel::KernelShape;
use crate::particles::Particles;
use crate::physics::kernel_correction::correction_inverse;

impl Simulation {
    /// Pass 1, fused with the neighbour scan: per real particle, in a fixed order, the
    /// same-body neighbours (r < 2h) are stored with W'(r)/r for pass 2, other-body pairs closer
    /// than d_c go to the contact list, and dρ/dt = Σ m_j v_ij·∇W, L = −Σ V_j v_ij ⊗ ∇W (· B⁻¹)
    /// and the XSPH velocity are summed. The rates of the step over `dt` (s) take ∇W at the
    /// pair's mid-step separation x_ij − Δt/2 v_ij (v the half-step velocity), so that the
    /// internal work of the step matches the kinetic energy the two half kicks take to second
    /// order (at the end-of-step separation the mismatch is first order in Δt; docs/sph.md).
    /// With the conservative correction the weights are m_j/ρ_i and
    /// L = −(1/ρ_i) Σ m_j v_ij ⊗ C_i∇W, dρ/dt = −ρ_i tr L = Σ m_j v_ij·C_i∇W, C_i = B_i^-T
    /// (identity where B is not safely invertible). L takes B at mid-step like its ∇W; the C_i
    /// kept for pass 2 is built from the end-of-step geometry, where pass 2 evaluates ∇W, so
    /// that the forces at the two ends of a step average to the mid-step rates.
    pub(super) fn rates<K: KernelShape>(&mut self, dt: f64) {
        let half = 0.5 * dt;
        let kernel = self.kernel;
        let supp = kernel.support();
        let r2max = supp * supp;
        let contact = self.has(Stage::Contact);
        let dc2 = self.cfg.contact.as_ref().map_or(0.0, |c| {
            let reach = c.list_reach(self.cfg.h);
            reach * reach
        });
        let dim = self.cfg.dim;
        let corr = self.cfg.kernel_correction;
        let cons = corr == KernelCorrection::Conservative;
        let xsph = self.cfg.xsph;
        let n = self.p.len();
        self.lists.same.resize(n, Vec::new());
        self.lists.other.resize(n, Vec::new());
        let Particles {
            x: px,
            m: pm,
            rho,
            body: pbody,
            material: pmat,
            drho,
            l,
            xsph_dv,
            ..
        } = &mut self.p;
        let rho: &[f64] = rho;
        let Visible {
            x,
            m,
            rho: rho_e,
            body,
            ..
        } = self.ghosts.visible(px, pm, rho, pbody, pmat);
        let lists = &mut self.lists;
        lists.vol.resize(m.len(), 0.0);
        lists.corr.resize(n, Matrix3::identity());
        lists
            .vol
            .par_iter_mut()
            .enumerate()
            .for_each(|(j, vj)| *vj = m[j] / rho_e[j]);
        let vol = &lists.vol;
        let v = &self.ghosts.v;
        let grid = &lists.grid;
        drho.par_iter_mut()
            .zip(l.par_iter_mut())
            .zip(xsph_dv.par_iter_mut())
            .zip(lists.same.par_iter_mut())
            .zip(lists.other.par_iter_mut())
            .zip(lists.corr.par_iter_mut())
            .enumerate()
            .for_each(|(i, (((((drho, l), xs), nb), cn), ci))| {
                nb.clear();
                cn.clear();
                let xi = x[i];
                let vi = v[i];
                let bi = body[i];
                let rhoi = rho[i];
                let mut dr = 0.0;
                let mut lm = Matrix3::zeros();
                let mut b = Matrix3::zeros();
                let mut b_end = Matrix3::zeros();
                let mut xv = Vector3::zeros();
                grid.for_each_within(&xi, r2max, |j, d2| {
                    if j == i {
                        return;
                    }
                    if body[j] != bi {
                        if contact && d2 < dc2 {
                            cn.push(j as u32);
                        }
                        return;
                    }
                    let r = d2.sqrt();
                    let gf = kernel.grad_factor_of::<K>(r);
                    nb.push((j as u32, gf));
                    let vij = vi - v[j];
                    // the pair at mid-step, x^(n+1/2) = x^(n+1) − Δt/2 v^(n+1/2): the rates
                    // are centred in position as well as in velocity
                    let (xij, g) = if half > 0.0 {
                        let xm = xi - x[j] - half * vij;
                        (xm, xm * kernel.grad_factor_of::<K>(xm.norm()))
                    } else {
                        let xij = xi - x[j];
                        (xij, xij * gf)
                    };
                    dr += m[j] * vij.dot(&g);
                    let vj = if cons { m[j] } else { vol[j] };
                    lm -= (vj * vij) * g.transpose();
                    if corr != KernelCorrection::Off {
                        b -= (vj * xij) * g.transpose();
                    }
                    if cons {
                        // pass 2 applies C_i at the end-of-step positions: its B is built there
                        let xe = xi - x[j];
                        b_end -= (vj * xe) * (xe * gf).transpose();
                    }
                    if let Some(eps) = xsph {
                        xv -= (eps * 2.0 * m[j] / (rhoi + rho_e[j]) * kernel.w_of::<K>(r)) * vij;
                    }
                });
                match corr {
                    KernelCorrection::Off => *drho = dr,
                    KernelCorrection::VelocityGradient => {
                        if let Some(inv) = correction_inverse(&b, dim) {
                            lm *= inv;
                        }
                        *drho = dr;
                    }
                    KernelCorrection::Conservative => {
                        let inv_rho = 1.0 / rhoi;
                        lm *= inv_rho;
                        if let Some(inv) = correction_inverse(&(b * inv_rho), dim) {
                            lm *= inv;
                        }
                        *ci = correction_inverse(&(b_end * inv_rho), dim)
                            .map_or(Matrix3::identity(), |inv| inv.transpose());
                        *drho = -rhoi * lm.trace();
                    }
                }
                *l = lm;
                *xs = xv;
            });
        lists.pairs = lists.same.iter().map(|l| l.len() as u64).sum();
    }
}
