//! **contact**: the inter-body pair forces. A penalty pair potential keeps bodies apart (with
//! its contact energy); with a cohesive law (Dugdale, bilinear, Xu & Needleman 1993), activated
//! pairs carry a traction with a history, and with a bond-activation criterion (adiabatic shear
//! instability after Recht 1964 and Bai & Dodd 1992) only particles past it may activate a pair
//! (`docs/sph.md`).

use nalgebra::Vector3;
use rayon::prelude::*;

use super::{chunked_sum, Simulation, Visible};
use crate::particles::Particles;
use crate::physics::bond_activation::{Adiabat, BondActivation};
use crate::physics::contact::{
    dashpot_impulse, impedance, CohesivePair, InterBodyLaw, PairContext,
};

impl Simulation {
    /// Inter-body pair forces: penalty (pair potential, contact energy) and, with a cohesive
    /// law, the cohesive traction of activated pairs and their history update.
    pub(super) fn contact(&mut self) {
        let criterion =
            self.cfg.contact.as_ref().is_some_and(|c| {
                c.law.cohesion().is_some() && c.activation != BondActivation::Contact
            });
        if criterion {
            self.update_bondable();
        }
        let Some(cc) = self.cfg.contact.as_ref() else {
            return;
        };
        let ghosts = self.ghosts.any();
        let Particles {
            x: px,
            m: pm,
            rho: prho,
            body: pbody,
            material: pmat,
            a,
            id,
            k_contact,
            dt_approach,
            ..
        } = &mut self.p;
        let Visible { x, m, mat, .. } = self.ghosts.visible(px, pm, prho, pbody, pmat);
        let v = &self.ghosts.v;
        let src = &self.ghosts.src;
        let flip = &self.ghosts.flip;
        let mats = &self.mats;
        let cnbr = &self.lists.other;
        let dim = self.cfg.dim.count();
        let dx = self.cfg.dx;
        let id = &*id;
        let n = a.len();
        self.inter.energy.resize(n, 0.0);
        k_contact.resize(n, 0.0);
        dt_approach.resize(n, f64::INFINITY);
        let onset = cc.onset * cc.distance;
        let dt_last = self.dt;
        let zone = cc.law.cohesion().copied();
        if zone.is_some() {
            // other-body partners within d_c, for the area share of newly activated pairs
            let dc2 = cc.distance * cc.distance;
            self.inter.partners.resize(n, 0);
            self.inter
                .partners
                .par_iter_mut()
                .enumerate()
                .for_each(|(i, c)| {
                    *c = cnbr[i]
                        .iter()
                        .filter(|&&j| (x[i] - x[j as usize]).norm_squared() < dc2)
                        .count() as u32;
                });
            self.inter.records.resize(n, Vec::new());
        }
        let ncount = &self.inter.partners;
        // without an activation criterion every touching pair may bond: no per-particle test
        let bondable: Option<&[bool]> = criterion.then_some(&self.inter.bondable[..]);
        let hist = &self.cohesive_pairs;
        let mut crec_empty: Vec<Vec<(CohesivePair, f64)>> = Vec::new();
        let crec = if zone.is_some() {
            &mut self.inter.records
        } else {
            &mut crec_empty
        };
        let law = &cc.law;
        let body = |i: usize,
                    ai: &mut Vector3<f64>,
                    eci: &mut f64,
                    kci: &mut (f64, f64),
                    rec: Option<&mut Vec<_>>| {
            let mut f = Vector3::zeros();
            let mut en = 0.0;
            let mut ksum = 0.0;
            let mut tapp = f64::INFINITY;
            let mut rec = rec;
            if let Some(r) = rec.as_deref_mut() {
                r.clear();
            }
            for &j in &cnbr[i] {
                let j = j as usize;
                let xij = x[i] - x[j];
                let r = xij.norm();
                let sj = if ghosts { src[j] as usize } else { j };
                let idj = id[sj];
                let vij = v[i] - v[j];
                // closing speed of the pair
                let w = if r > 0.0 { -vij.dot(&xij) / r } else { 0.0 };
                let ctx = PairContext {
                    r,
                    xij,
                    vij,
                    mi: m[i],
                    mj: m[j],
                    modulus_i: mats[mat[i] as usize].p_wave,
                    modulus_j: mats[mat[j] as usize].p_wave,
                    id_i: id[i],
                    id_j: idj,
                    distance: cc.distance,
                    dx,
                    dim,
                    onset,
                    closing: w.max(0.0) * dt_last,
                };
                if onset > 0.0 && r >= cc.distance && r > 0.0 {
                    // a pair not yet touching
                    if w > 0.0 {
                        tapp = tapp.min((r - cc.distance + 0.5 * onset) / w);
                    }
                }
                let pf = law.pair_force(&ctx);
                let mut fr = pf.force;
                en += 0.5 * pf.energy;
                ksum += pf.stiffness;
                if let Some(z) = zone.as_ref() {
                    let mirror = if ghosts {
                        (0..3).fold(0u8, |c, a| c | (((flip[j][a] < 0.0) as u8) << a))
                    } else {
                        0
                    };
                    let key = (id[i].min(idj), id[i].max(idj), mirror);
                    let old = hist
                        .binary_search_by(|p| p.key().cmp(&key))
                        .ok()
                        .map(|k| &hist[k]);
                    let nmax = ncount[i].max(ncount[sj]);
                    let may_bond = bondable.is_none_or(|b| b[i] || b[sj]);
                    if let Some((fc, ecoh, new)) =
                        InterBodyLaw::cohesive_force(z, &ctx, old, nmax, mirror, may_bond)
                    {
                        fr += fc;
                        if !new.released {
                            ksum += new.area * z.tangent(r - cc.distance, new.delta_max);
                        }
                        if id[i] < idj {
                            if let Some(r) = rec.as_deref_mut() {
                                r.push((new, ecoh));
                            }
                        }
                    }
                }
                if r > 0.0 {
                    f += (fr / r) * xij;
                }
            }
            *ai += f / m[i];
            *eci = en;
            *kci = (ksum, tapp);
        };
        let mut kd = vec![(0.0, f64::INFINITY); n];
        if zone.is_some() {
            a.par_iter_mut()
                .zip(self.inter.energy.par_iter_mut())
                .zip(kd.par_iter_mut())
                .zip(crec.par_iter_mut())
                .enumerate()
                .for_each(|(i, (((ai, eci), kci), rec))| body(i, ai, eci, kci, Some(rec)));
        } else {
            a.par_iter_mut()
                .zip(self.inter.energy.par_iter_mut())
                .zip(kd.par_iter_mut())
                .enumerate()
                .for_each(|(i, ((ai, eci), kci))| body(i, ai, eci, kci, None));
        }
        for (i, (k, t)) in kd.into_iter().enumerate() {
            k_contact[i] = k;
            dt_approach[i] = t;
        }
        self.contact_energy = chunked_sum(&self.inter.energy);
        if let Some(z) = zone {
            self.merge_cohesive_history(z.fracture_energy());
        }
    }

    /// The contact limits of the time step from the last contact pass: C_k min_i √(m_i/Σ_j k_ij)
    /// over free particles with active pairs (`Particles::k_contact`), and the approach limit
    /// min_i `Particles::dt_approach` (pairs about to touch enter at most half the onset deep);
    /// infinite without any.
    pub(super) fn contact_time_step(&self) -> f64 {
        let Some(cc) = self.cfg.contact.as_ref() else {
            return f64::INFINITY;
        };
        let p = &self.p;
        let (w, ta) = (0..p.len().min(p.k_contact.len()).min(p.dt_approach.len()))
            .into_par_iter()
            .map(|i| {
                let k = p.k_contact[i];
                if p.fixed[i] {
                    (f64::INFINITY, f64::INFINITY)
                } else if k <= 0.0 {
                    (f64::INFINITY, p.dt_approach[i])
                } else {
                    (p.m[i] / k, p.dt_approach[i])
                }
            })
            .reduce(
                || (f64::INFINITY, f64::INFINITY),
                |a, b| (a.0.min(b.0), a.1.min(b.1)),
            );
        (cc.step_factor * w.sqrt()).min(ta)
    }

    /// The contact dashpot (impedance damping, after Wang, Zhang & Hu 2023): after the last kick,
    /// every overlapping pair of different bodies (r < d_c, at x^(n+1)) gets the impulse of
    /// [`dashpot_impulse`] with c = ζ Z̄ Δp^(d−1), computed from the velocities v^(n+1) of
    /// all pairs at once. The kinetic energy it removes is put into e (and T) exactly: particle
    /// i receives −½ Σ_j J_ij x̂_ij·v_ij − ½ m_i |Δv_i|², whose sum over the particles is the
    /// kinetic energy lost to round-off, and which is Galilean invariant (`docs/sph.md`).
    pub(super) fn contact_damping(&mut self, dt: f64) {
        let Some(cc) = self.cfg.contact.as_ref() else {
            return;
        };
        if cc.damping <= 0.0 || dt <= 0.0 {
            return;
        }
        let n = self.p.len();
        let ghosts = self.ghosts.any();
        let dim = self.cfg.dim.count();
        let area = self.cfg.dx.powi(dim as i32 - 1);
        let (zeta, dc) = (cc.damping, cc.distance);
        let Particles {
            x: px,
            v,
            m: pm,
            rho: prho,
            body: pbody,
            material: pmat,
            fixed,
            e,
            temp,
            p: pres,
            ..
        } = &mut self.p;
        let Visible { x, m, mat, .. } = self.ghosts.visible(px, pm, prho, pbody, pmat);
        let (src, flip) = (&self.ghosts.src, &self.ghosts.flip);
        let cnbr = &self.lists.other;
        let mats = &self.mats;
        let materials = &self.materials;
        let vr: &[Vector3<f64>] = v;
        let fixed_r: &[bool] = fixed;
        // velocity and fixedness of a visible particle (an image: its source's, mirrored)
        let vel = |j: usize| -> (Vector3<f64>, bool) {
            if ghosts && j >= n {
                let s = src[j] as usize;
                (vr[s].component_mul(&flip[j]), fixed_r[s])
            } else {
                (vr[j], fixed_r[j])
            }
        };
        // per real particle: velocity change and the energy (J) it receives
        let upd: Vec<(Vector3<f64>, f64)> = (0..n)
            .into_par_iter()
            .map(|i| {
                let (vi, fi) = (vr[i], fixed_r[i]);
                let mut dv = Vector3::zeros();
                let mut work = 0.0;
                for &j in &cnbr[i] {
                    let j = j as usize;
                    let xij = x[i] - x[j];
                    let r = xij.norm();
                    if r >= dc || r == 0.0 {
                        continue;
                    }
                    let (vj, fj) = vel(j);
                    if fi && fj {
                        continue;
                    }
                    let xh = xij / r;
                    let vij = vi - vj;
                    let vn = vij.dot(&xh);
                    let (mi, mj) = (m[i], m[j]);
                    let mu = match (fi, fj) {
                        (true, _) => mj,
                        (_, true) => mi,
                        _ => mi * mj / (mi + mj),
                    };
                    let (ka, kb) = (&mats[mat[i] as usize], &mats[mat[j] as usize]);
                    let za = impedance(ka.p_wave, materials[mat[i] as usize].rho0);
                    let zb = impedance(kb.p_wave, materials[mat[j] as usize].rho0);
                    let c = zeta * 2.0 * za * zb / (za + zb) * area;
                    let jn = dashpot_impulse(c, mu, vn, dt);
                    work += 0.5 * jn * vn;
                    if !fi {
                        dv += (jn / mi) * xh;
                    }
                }
                let heat = -(work + 0.5 * m[i] * dv.norm_squared());
                (dv, heat)
            })
            .collect();
        let heat: Vec<f64> = upd.iter().map(|u| u.1).collect();
        v.par_iter_mut()
            .zip(e.par_iter_mut())
            .zip(temp.par_iter_mut())
            .zip(pres.par_iter_mut())
            .enumerate()
            .for_each(|(i, (((vi, ei), ti), pi))| {
                let (dv, q) = upd[i];
                if q == 0.0 && dv == Vector3::zeros() {
                    return;
                }
                *vi += dv;
                let k = pmat[i] as usize;
                let de = q / pm[i];
                *ei += de;
                *ti += de / mats[k].cp;
                *pi = materials[k].eos.pressure(prho[i], *ei);
            });
        self.contact_damping_heat += chunked_sum(&heat);
    }

    /// Which real particles may activate a cohesive pair under
    /// [`BondActivation::ShearInstability`]: those past adiabatic shear instability at their own
    /// state ([`Adiabat::is_unstable`]).
    fn update_bondable(&mut self) {
        let Some(BondActivation::ShearInstability { strain_rate }) =
            self.cfg.contact.as_ref().map(|c| c.activation)
        else {
            return;
        };
        let beta = self.cfg.taylor_quinney;
        let (mats, materials, p) = (&self.mats, &self.materials, &self.p);
        self.inter.bondable.resize(p.len(), false);
        self.inter
            .bondable
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, b)| {
                let k = p.material[i] as usize;
                let ad = Adiabat {
                    strain_rate,
                    rho: p.rho[i],
                    cp: mats[k].cp,
                    beta,
                };
                *b = ad.is_unstable(&materials[k].strength, p.eps_p[i], p.temp[i]);
            });
    }

    /// New cohesive history: this step's records (owner side, id_i < id_j), previously released
    /// pairs, and previously active pairs not seen any more (beyond reach: released). The
    /// cohesive energy is summed in key order.
    fn merge_cohesive_history(&mut self, g: f64) {
        let mut rec: Vec<(CohesivePair, f64)> =
            self.inter.records.iter().flatten().copied().collect();
        rec.sort_unstable_by_key(|r| r.0.key());
        let old = std::mem::take(&mut self.cohesive_pairs);
        let mut out = Vec::with_capacity(old.len() + rec.len());
        let mut energy = 0.0;
        let (mut a, mut b) = (0, 0);
        while a < old.len() || b < rec.len() {
            if b < rec.len() && (a >= old.len() || rec[b].0.key() <= old[a].key()) {
                if a < old.len() && old[a].key() == rec[b].0.key() {
                    a += 1;
                }
                energy += rec[b].1;
                out.push(rec[b].0);
                b += 1;
            } else {
                let mut o = old[a];
                o.released = true;
                energy += o.area * g;
                out.push(o);
                a += 1;
            }
        }
        self.cohesive_pairs = out;
        self.cohesive_energy = energy;
    }
}
