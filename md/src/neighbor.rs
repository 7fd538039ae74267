//! Neighbour lists: periodic images as ghost atoms (made axis by axis, as LAMMPS's
//! `Comm::borders`), bins at least half a neighbour cutoff wide and aligned with the periodic box,
//! and a half list (each pair once) found with a half stencil; on request also a full list (every
//! local atom lists all its neighbours, local or ghost, within cutoff + skin). The list is rebuilt
//! when any atom has moved more than half the skin since the last build (LAMMPS
//! `neigh_modify check yes`), optionally not before `delay` steps and only every `every` steps.
//!
//! The half list feeds the slab-coloured scatter kernel and the full list the gather kernel (see
//! `force::Kernel`); both make every per-atom sum in a fixed order, so results do not depend on the
//! thread count. Which end of a pair holds it depends only on integer bin indices and atom indices.
//!
//! Units: Å.

use crate::system::System;
use rayon::prelude::*;

/// Neighbour-list settings (LAMMPS `neighbor SKIN bin` and `neigh_modify every E delay D check yes`).
#[derive(Debug, Clone, Copy)]
pub struct NeighborSettings {
    /// Skin distance, Å.
    pub skin: f64,
    /// Check for a rebuild only every this many steps.
    pub every: u64,
    /// Do not rebuild before this many steps since the last build.
    pub delay: u64,
}

impl Default for NeighborSettings {
    fn default() -> Self {
        NeighborSettings {
            skin: 1.0,
            every: 1,
            delay: 0,
        }
    }
}

/// Ghost atoms plus a full neighbour list over local atoms.
#[derive(Debug, Clone, Default)]
pub struct NeighborList {
    /// Interaction cutoff plus skin, Å.
    pub cutneigh: f64,
    /// Local atoms then ghosts: positions used by the force loop, Å.
    pub xall: Vec<[f64; 3]>,
    /// Type of every local and ghost atom.
    pub tall: Vec<usize>,
    /// Owner (local index) of each ghost.
    pub ghost_owner: Vec<u32>,
    /// Periodic shift of each ghost, Å.
    pub ghost_shift: Vec<[f64; 3]>,
    /// Full list (only when `full` is set): `offsets[i]..offsets[i+1]` indexes `neigh` for local
    /// atom i.
    pub offsets: Vec<usize>,
    /// Neighbour indices into `xall`.
    pub neigh: Vec<u32>,
    /// Half list (each pair once: local j > i, or a ghost whose owner is > i, or a positive-shift
    /// image of i itself), `half_offsets[i]..half_offsets[i+1]` indexes `half_neigh`.
    pub half_offsets: Vec<usize>,
    pub half_neigh: Vec<u32>,
    /// Slab of every local and ghost atom along `slab_axis` (slabs one `cutneigh` wide, so a pair
    /// never spans more than two adjacent slabs).
    pub slab: Vec<u32>,
    pub slab_axis: usize,
    /// Local atoms of each slab, ascending.
    pub slab_atoms: Vec<Vec<u32>>,
    /// Also build the full list (`offsets`, `neigh`), needed by the gather kernel.
    pub full: bool,
    nlocal: usize,
    /// Positions at the last build, Å.
    xhold: Vec<[f64; 3]>,
    /// Step of the last build.
    pub last_build: u64,
    /// Number of builds so far.
    pub builds: u64,
}

impl NeighborList {
    /// Number of local atoms.
    pub fn nlocal(&self) -> usize {
        self.nlocal
    }

    /// Neighbours of local atom i.
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.neigh[self.offsets[i]..self.offsets[i + 1]]
    }

    /// The closest pair of the list among `n` local atoms: (local atom, owner of its neighbour,
    /// distance in Å); None without pairs. From the half list when there is one, else the full.
    pub fn closest_pair(&self, n: usize) -> Option<(usize, usize, f64)> {
        let (offsets, neigh) = if self.half_offsets.len() == n + 1 {
            (&self.half_offsets, &self.half_neigh)
        } else if self.offsets.len() == n + 1 {
            (&self.offsets, &self.neigh)
        } else {
            return None;
        };
        let mut best: Option<(usize, usize, f64)> = None;
        for i in 0..n {
            let xi = self.xall[i];
            for &j in &neigh[offsets[i]..offsets[i + 1]] {
                let xj = self.xall[j as usize];
                let d2: f64 = (0..3).map(|d| (xi[d] - xj[d]).powi(2)).sum();
                if best.is_none_or(|b| d2 < b.2 * b.2) {
                    let owner = if (j as usize) < n {
                        j as usize
                    } else {
                        self.ghost_owner[j as usize - n] as usize
                    };
                    best = Some((i, owner, d2.sqrt()));
                }
            }
        }
        best
    }

    /// Positions of the local atoms at the last build (Å), for checkpoints.
    pub fn held_positions(&self) -> &[[f64; 3]] {
        &self.xhold
    }

    /// True when an atom has moved more than half the skin since the last build (or the atom count
    /// changed).
    pub fn needs_rebuild(&self, sys: &System, skin: f64) -> bool {
        if self.xhold.len() != sys.len() {
            return true;
        }
        let trig = 0.25 * skin * skin;
        sys.x.par_iter().zip(self.xhold.par_iter()).any(|(a, b)| {
            let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > trig
        })
    }

    /// Copy local positions and refresh ghost positions (between builds).
    pub fn update_positions(&mut self, sys: &System) {
        let n = sys.len();
        self.xall[..n].copy_from_slice(&sys.x);
        let (loc, gh) = self.xall.split_at_mut(n);
        gh.par_iter_mut()
            .zip(self.ghost_owner.par_iter().zip(self.ghost_shift.par_iter()))
            .for_each(|(g, (&o, s))| {
                let x = loc[o as usize];
                *g = [x[0] + s[0], x[1] + s[1], x[2] + s[2]];
            });
    }

    /// Wrap atoms into the box, make ghosts and build the half list (and, when `full` is set, the
    /// full list) with cutoff `cutneigh` (Å).
    ///
    /// Bins at least `cutneigh`/2 wide, so neighbours lie within ±2 bins. Along a periodic axis the
    /// box is cut into a whole number of bins and a ghost's bin is its owner's bin shifted by whole
    /// box lengths (integer arithmetic, not its rounded position); so the bin offset of a pair seen
    /// from its two ends is exactly opposite. The half list keeps a pair at the end that sees the
    /// other in a bin ahead (z, then y, then x) or, within one bin, at the end with the smaller key
    /// (2·owner + [positive-shift ghost]): each pair exactly once, found by a half stencil (63 of the
    /// 125 bins within ±2, LAMMPS's `half/bin/newton` idea).
    pub fn build(&mut self, sys: &mut System, cutneigh: f64, step: u64) {
        sys.wrap();
        self.cutneigh = cutneigh;
        let n = sys.len();
        let len = sys.lengths();
        // bin grid: origin, width, bins per box length (periodic), index shift, bins per axis
        let wmin = 0.5 * cutneigh * (1.0 + 1e-9);
        let mut lo = [0.0; 3];
        let mut inv = [0.0; 3];
        let mut nbox = [1i64; 3];
        let mut off = [0i64; 3];
        let mut nb = [1usize; 3];
        for d in 0..3 {
            if sys.pbc[d] {
                let k = ((len[d] / wmin).floor() as i64).clamp(1, 1 << 9);
                let w = len[d] / k as f64;
                // ghosts reach cutneigh beyond the box; two spare bins for rounding
                let ng = (cutneigh / w).ceil() as i64 + 2;
                lo[d] = sys.lo[d];
                inv[d] = 1.0 / w;
                nbox[d] = k;
                off[d] = ng;
                nb[d] = (k + 2 * ng) as usize;
            } else {
                let (mut a, mut b) = (f64::INFINITY, f64::NEG_INFINITY);
                for x in &sys.x {
                    a = a.min(x[d]);
                    b = b.max(x[d]);
                }
                if n == 0 {
                    (a, b) = (0.0, 0.0);
                }
                let ext = b - a;
                let k = ((ext / wmin).floor() as i64).clamp(1, 1 << 9);
                let w = (ext / k as f64).max(wmin);
                lo[d] = a;
                inv[d] = 1.0 / w;
                nbox[d] = k;
                nb[d] = k as usize;
            }
        }
        let local_bin = |x: &[f64; 3]| -> [i64; 3] {
            let mut b = [0i64; 3];
            for d in 0..3 {
                let t = ((x[d] - lo[d]) * inv[d]).floor();
                // `as` saturates (NaN to 0), then clamp into the box's bins
                b[d] = (t as i64).clamp(0, nbox[d] - 1) + off[d];
            }
            b
        };
        let lbin: Vec<[i64; 3]> = sys.x.par_iter().map(local_bin).collect();

        // ghosts: every periodic image within cutneigh of the box, with its bin
        self.ghost_owner.clear();
        self.ghost_shift.clear();
        let mut nimg = [0i64; 3];
        for d in 0..3 {
            if sys.pbc[d] {
                nimg[d] = (cutneigh / len[d]).ceil() as i64;
            }
        }
        // axis by axis, as LAMMPS's Comm::borders: images along x of the atoms, then along y of the
        // atoms and their x images, then along z; the set is every image inside the box grown by
        // cutneigh on each periodic side
        let mut gimg: Vec<[i64; 3]> = Vec::new();
        for d in 0..3 {
            if !sys.pbc[d] {
                continue;
            }
            let (glo, ghi) = (sys.lo[d] - cutneigh, sys.hi[d] + cutneigh);
            let have = self.ghost_owner.len();
            for e in 0..n + have {
                let (o, s, img) = if e < n {
                    (e, [0.0; 3], [0i64; 3])
                } else {
                    let g = e - n;
                    (self.ghost_owner[g] as usize, self.ghost_shift[g], gimg[g])
                };
                for k in -nimg[d]..=nimg[d] {
                    if k == 0 {
                        continue;
                    }
                    let mut img = img;
                    img[d] = k;
                    let mut s = s;
                    s[d] = k as f64 * len[d];
                    let g = sys.x[o][d] + s[d];
                    if g >= glo && g < ghi {
                        self.ghost_owner.push(o as u32);
                        self.ghost_shift.push(s);
                        gimg.push(img);
                    }
                }
            }
        }
        let gbin: Vec<[i64; 3]> = self
            .ghost_owner
            .iter()
            .zip(&gimg)
            .map(|(&o, img)| {
                let b = lbin[o as usize];
                [
                    b[0] + img[0] * nbox[0],
                    b[1] + img[1] * nbox[1],
                    b[2] + img[2] * nbox[2],
                ]
            })
            .collect();
        self.xall.clear();
        self.xall.extend_from_slice(&sys.x);
        for (o, s) in self.ghost_owner.iter().zip(&self.ghost_shift) {
            let x = sys.x[*o as usize];
            self.xall.push([x[0] + s[0], x[1] + s[1], x[2] + s[2]]);
        }
        self.tall.clear();
        self.tall.extend_from_slice(&sys.types);
        self.tall
            .extend(self.ghost_owner.iter().map(|&o| sys.types[o as usize]));

        let nbins = nb[0] * nb[1] * nb[2];
        let flat = |b: [i64; 3]| -> usize {
            debug_assert!((0..3).all(|d| b[d] >= 0 && (b[d] as usize) < nb[d]));
            let c = |d: usize| b[d].clamp(0, nb[d] as i64 - 1) as usize;
            (c(2) * nb[1] + c(1)) * nb[0] + c(0)
        };
        let mut count = vec![0usize; nbins + 1];
        let bins: Vec<usize> = lbin.iter().chain(&gbin).map(|&b| flat(b)).collect();
        for &b in &bins {
            count[b + 1] += 1;
        }
        for b in 0..nbins {
            count[b + 1] += count[b];
        }
        let mut fill = count.clone();
        let mut sorted = vec![0u32; self.xall.len()];
        for (a, &b) in bins.iter().enumerate() {
            sorted[fill[b]] = a as u32;
            fill[b] += 1;
        }
        let cutsq = cutneigh * cutneigh;
        let xall = &self.xall;
        let positive = |s: &[f64; 3]| {
            s[0] > 0.0 || (s[0] == 0.0 && (s[1] > 0.0 || (s[1] == 0.0 && s[2] > 0.0)))
        };
        // positions and keys in bin order, so the candidate loop streams through memory
        let xs: Vec<[f64; 3]> = sorted.iter().map(|&a| xall[a as usize]).collect();
        let keys: Vec<u64> = sorted
            .iter()
            .map(|&a| {
                let a = a as usize;
                if a < n {
                    2 * a as u64
                } else {
                    2 * self.ghost_owner[a - n] as u64 + positive(&self.ghost_shift[a - n]) as u64
                }
            })
            .collect();
        let full = self.full;
        // segments of the stencil: contiguous runs of bins along x in one (y, z) row, with what the
        // half list does with them (0: never, 1: key test, 2: always)
        let segments = |b: [i64; 3]| -> ([(usize, usize, u8); 27], usize) {
            let mut seg = [(0usize, 0usize, 0u8); 27];
            let mut k = 0;
            for dz in -2i64..=2 {
                let bz = b[2] + dz;
                if bz < 0 || bz >= nb[2] as i64 {
                    continue;
                }
                for dy in -2i64..=2 {
                    let by = b[1] + dy;
                    if by < 0 || by >= nb[1] as i64 {
                        continue;
                    }
                    let x0 = (b[0] - 2).max(0);
                    let x1 = (b[0] + 2).min(nb[0] as i64 - 1);
                    let range =
                        |a: i64, c: i64| (count[flat([a, by, bz])], count[flat([c, by, bz]) + 1]);
                    if dz != 0 || dy != 0 {
                        let ahead = dz > 0 || (dz == 0 && dy > 0);
                        if ahead || full {
                            let (s0, s1) = range(x0, x1);
                            seg[k] = (s0, s1, if ahead { 2 } else { 0 });
                            k += 1;
                        }
                    } else {
                        if full && x0 < b[0] {
                            let (s0, s1) = range(x0, b[0] - 1);
                            seg[k] = (s0, s1, 0);
                            k += 1;
                        }
                        let (s0, s1) = range(b[0], b[0]);
                        seg[k] = (s0, s1, 1);
                        k += 1;
                        if x1 > b[0] {
                            let (s0, s1) = range(b[0] + 1, x1);
                            seg[k] = (s0, s1, 2);
                            k += 1;
                        }
                    }
                }
            }
            (seg, k)
        };
        // fixed-size chunks of atoms, independent of the thread count
        const CHUNK: usize = 256;
        type Lists = (Vec<usize>, Vec<u32>, Vec<usize>, Vec<u32>);
        let lbin = &lbin;
        let lists: Vec<Lists> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut hcounts = Vec::with_capacity(CHUNK);
                let mut hl: Vec<u32> = Vec::with_capacity(CHUNK * 48);
                let mut fcounts = Vec::new();
                let mut fl: Vec<u32> = Vec::new();
                for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let xi = xall[i];
                    let (seg, nseg) = segments(lbin[i]);
                    let seg = &seg[..nseg];
                    let ncand: usize = seg.iter().map(|s| s.1 - s.0).sum();
                    let ikey = 2 * i as u64;
                    // branch-free compaction: every candidate is written, the length advances
                    // only for a keeper
                    let h0 = hl.len();
                    hl.resize(h0 + ncand, 0);
                    let mut hk = h0;
                    let f0 = fl.len();
                    if full {
                        fl.resize(f0 + ncand, 0);
                    }
                    let mut fk = f0;
                    for &(s0, s1, mode) in seg {
                        let cand = sorted[s0..s1].iter().zip(&xs[s0..s1]).zip(&keys[s0..s1]);
                        let near = |xj: &[f64; 3]| {
                            let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                            d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < cutsq
                        };
                        if full {
                            for ((&j, xj), &kj) in cand {
                                let nr = near(xj);
                                let keep = match mode {
                                    2 => nr,
                                    1 => nr & (kj > ikey),
                                    _ => false,
                                };
                                hl[hk] = j;
                                hk += keep as usize;
                                fl[fk] = j;
                                fk += (nr & (j as usize != i)) as usize;
                            }
                        } else if mode == 2 {
                            for ((&j, xj), _) in cand {
                                hl[hk] = j;
                                hk += near(xj) as usize;
                            }
                        } else {
                            for ((&j, xj), &kj) in cand {
                                hl[hk] = j;
                                hk += (near(xj) & (kj > ikey)) as usize;
                            }
                        }
                    }
                    hl.truncate(hk);
                    fl.truncate(fk);
                    hcounts.push(hk - h0);
                    if full {
                        fcounts.push(fk - f0);
                    }
                }
                (hcounts, hl, fcounts, fl)
            })
            .collect();
        self.offsets.clear();
        self.offsets.push(0);
        self.neigh.clear();
        self.half_offsets.clear();
        self.half_offsets.push(0);
        self.half_neigh.clear();
        for (hc, hl, fc, fl) in lists {
            for c in hc {
                let last = *self.half_offsets.last().unwrap_or(&0);
                self.half_offsets.push(last + c);
            }
            self.half_neigh.extend_from_slice(&hl);
            for c in fc {
                let last = *self.offsets.last().unwrap_or(&0);
                self.offsets.push(last + c);
            }
            self.neigh.extend_from_slice(&fl);
        }
        if !full {
            self.offsets.clear();
        }
        self.nlocal = n;
        self.build_slabs(n);
        self.xhold.clear();
        self.xhold.extend_from_slice(&sys.x);
        self.last_build = step;
        self.builds += 1;
    }

    /// Slabs along the longest axis for the half-list kernel's colour phases.
    fn build_slabs(&mut self, n: usize) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for x in &self.xall {
            for d in 0..3 {
                lo[d] = lo[d].min(x[d]);
                hi[d] = hi[d].max(x[d]);
            }
        }
        let w = self.cutneigh;
        let mut axis = 0;
        for d in 0..3 {
            if hi[d] - lo[d] > hi[axis] - lo[axis] {
                axis = d;
            }
        }
        self.slab_axis = axis;
        let nslab = if self.xall.is_empty() {
            1
        } else {
            ((hi[axis] - lo[axis]) / w).floor() as usize + 1
        };
        self.slab.clear();
        self.slab.extend(
            self.xall
                .iter()
                .map(|x| (((x[axis] - lo[axis]) / w) as usize).min(nslab - 1) as u32),
        );
        self.slab_atoms = vec![Vec::new(); nslab];
        for i in 0..n {
            self.slab_atoms[self.slab[i] as usize].push(i as u32);
        }
        debug_assert!((0..n).all(|i| self
            .half_of(i)
            .iter()
            .all(|&j| self.slab[j as usize].abs_diff(self.slab[i]) <= 1)));
    }

    /// Half-list neighbours of local atom i.
    #[inline]
    pub fn half_of(&self, i: usize) -> &[u32] {
        &self.half_neigh[self.half_offsets[i]..self.half_offsets[i + 1]]
    }
}
