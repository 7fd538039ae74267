//! Crater depth of a body at rest (a substrate) under an impact axis, from a tracked patch of
//! its surface rather than from one particle.
//!
//! At t = 0 the patch is the body's top layer (within Δp/2 of its highest point) inside a disc
//! of radius R around the axis; it is fixed by particle id, so it follows the same material
//! points through the run and across a resume. The height of the surface on the axis is the
//! constant a of the mass-weighted least-squares fit h = a + b r² over the patch (h the height
//! along the outward normal `up`, r the distance from the axis): a crater is smooth at its
//! bottom, so its profile is even in r and the fit is exact to O(r⁴). The crater depth is the
//! fitted height at t = 0 minus the fitted height now (positive for a depression). With fewer
//! than three patch particles at distinct radii the fit falls back to the mass-weighted mean
//! height.
//!
//! Against the highest particle within Δp of the axis (the measure this replaces) the fit averages
//! over every particle of the disc, so one particle pushed down alone does not set the depth,
//! and the disc is a fixed fraction of the impactor's size, the same material at every
//! resolution.

use nalgebra::Vector3;

/// A tracked surface patch: a mask over particle ids and the fitted height on the axis at t = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfacePatch {
    /// True for the patch's particle ids (indexed by id).
    pub members: Vec<bool>,
    /// Number of particles in the patch.
    pub count: usize,
    /// Radius of the disc (m).
    pub radius_m: f64,
    /// Fitted surface height on the axis at t = 0 (m, along `up` from `origin`).
    pub initial_height_m: f64,
}

/// Particle data the patch needs: positions (m), masses (kg), ids and body indices of the
/// particles, and the body measured.
pub struct PatchInput<'a> {
    pub positions: &'a [Vector3<f64>],
    pub masses: &'a [f64],
    pub ids: &'a [u32],
    pub bodies: &'a [u32],
    pub body: u32,
    /// A point of the axis (m).
    pub origin: Vector3<f64>,
    /// Unit vector out of the body's surface along the axis.
    pub up: Vector3<f64>,
}

/// The top-layer patch of the body within `radius` (m) of the axis, `dx` the particle spacing
/// (m); None when no particle of the body lies in the disc.
pub fn surface_patch(inp: &PatchInput, radius: f64, dx: f64) -> Option<SurfacePatch> {
    let disc: Vec<(usize, f64)> = (0..inp.positions.len())
        .filter(|&i| inp.bodies[i] == inp.body)
        .filter_map(|i| {
            let (h, r) = height_and_radius(inp, i);
            (r <= radius).then_some((i, h))
        })
        .collect();
    let top = disc
        .iter()
        .map(|&(_, h)| h)
        .fold(f64::NEG_INFINITY, f64::max);
    if !top.is_finite() {
        return None;
    }
    let size = inp.ids.iter().map(|&id| id as usize + 1).max().unwrap_or(0);
    let mut members = vec![false; size];
    let mut count = 0;
    for &(i, h) in &disc {
        if h >= top - 0.5 * dx {
            members[inp.ids[i] as usize] = true;
            count += 1;
        }
    }
    let mut patch = SurfacePatch {
        members,
        count,
        radius_m: radius,
        initial_height_m: f64::NAN,
    };
    patch.initial_height_m = height_on_axis(inp, &patch)?;
    Some(patch)
}

/// The fitted surface height (m) of `patch` on the axis now; None when none of its particles is
/// left.
pub fn height_on_axis(inp: &PatchInput, patch: &SurfacePatch) -> Option<f64> {
    // Σ w, Σ w s, Σ w s², Σ w h, Σ w s h with s = r²
    let (mut w, mut ws, mut wss, mut wh, mut wsh) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut n = 0usize;
    for i in 0..inp.positions.len() {
        if inp.bodies[i] != inp.body
            || !patch
                .members
                .get(inp.ids[i] as usize)
                .copied()
                .unwrap_or(false)
        {
            continue;
        }
        let (h, r) = height_and_radius(inp, i);
        let (m, s) = (inp.masses[i], r * r);
        w += m;
        ws += m * s;
        wss += m * s * s;
        wh += m * h;
        wsh += m * s * h;
        n += 1;
    }
    if n == 0 || w <= 0.0 {
        return None;
    }
    let mean = wh / w;
    // normal equations of h = a + b s; the determinant is w² times the weighted variance of s
    let det = w * wss - ws * ws;
    let scale = w * wss;
    if n < 3 || det.is_nan() || det <= 1e-9 * scale {
        return Some(mean);
    }
    let a = (wss * wh - ws * wsh) / det;
    a.is_finite().then_some(a).or(Some(mean))
}

/// Crater depth (m) of `patch` now: its fitted height on the axis at t = 0 minus now.
pub fn crater_depth(inp: &PatchInput, patch: &SurfacePatch) -> Option<f64> {
    height_on_axis(inp, patch).map(|h| patch.initial_height_m - h)
}

fn height_and_radius(inp: &PatchInput, i: usize) -> (f64, f64) {
    let d = inp.positions[i] - inp.origin;
    let h = d.dot(&inp.up);
    (h, (d - h * inp.up).norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A block of particles at spacing `dx` with its top face at z = 0 (quarter: x, y > 0).
    fn block(dx: f64, n: i32, layers: i32) -> (Vec<Vector3<f64>>, Vec<f64>, Vec<u32>) {
        let mut x = Vec::new();
        for k in 0..layers {
            for j in 0..n {
                for i in 0..n {
                    x.push(Vector3::new(
                        (i as f64 + 0.5) * dx,
                        (j as f64 + 0.5) * dx,
                        -(k as f64 + 0.5) * dx,
                    ));
                }
            }
        }
        let m = vec![1.0; x.len()];
        let ids = (0..x.len() as u32).collect();
        (x, m, ids)
    }

    #[test]
    fn a_paraboloid_dent_is_measured_exactly_and_one_sunken_particle_does_not_set_it() {
        let dx = 1e-6;
        let (mut x, m, ids) = block(dx, 12, 3);
        let bodies = vec![0; x.len()];
        let x0 = x.clone();
        let p0 = PatchInput {
            positions: &x0,
            masses: &m,
            ids: &ids,
            bodies: &bodies,
            body: 0,
            origin: Vector3::zeros(),
            up: Vector3::z(),
        };
        let patch = surface_patch(&p0, 5e-6, dx).unwrap();
        // the top layer inside r <= 5 um of the quarter disc
        let expect = x0
            .iter()
            .filter(|p| p.z > -dx && (p.x * p.x + p.y * p.y).sqrt() <= 5e-6)
            .count();
        assert_eq!(patch.count, expect);
        assert!((patch.initial_height_m + 0.5 * dx).abs() < 1e-18);
        // dent every particle by a paraboloid of depth 3 um at the axis
        let depth = 3e-6;
        for p in x.iter_mut() {
            let r2 = p.x * p.x + p.y * p.y;
            p.z -= depth * (1.0 - r2 / (20e-6 * 20e-6)).max(0.0);
        }
        let run = PatchInput {
            positions: &x,
            ..p0
        };
        let d = crater_depth(&run, &patch).unwrap();
        assert!((d - depth).abs() < 1e-12, "depth {d}");
        // one particle near the axis pushed 5 um further down moves the depth by a fraction
        let k = x
            .iter()
            .position(|p| p.z > -dx - depth && p.x < dx && p.y < dx)
            .unwrap();
        x[k].z -= 5e-6;
        let run = PatchInput {
            positions: &x,
            ..p0
        };
        let d1 = crater_depth(&run, &patch).unwrap();
        assert!(d1 > depth && d1 - depth < 0.5 * 5e-6, "depth {d1}");
    }

    #[test]
    fn no_particle_in_the_disc_gives_none_and_a_single_one_its_own_height() {
        let dx = 1e-6;
        let (x, m, ids) = block(dx, 4, 1);
        let bodies = vec![0; x.len()];
        let far = PatchInput {
            positions: &x,
            masses: &m,
            ids: &ids,
            bodies: &bodies,
            body: 0,
            origin: Vector3::new(1.0, 1.0, 0.0),
            up: Vector3::z(),
        };
        assert!(surface_patch(&far, 5e-6, dx).is_none());
        let one = PatchInput {
            origin: Vector3::zeros(),
            ..far
        };
        let patch = surface_patch(&one, 0.8 * dx, dx).unwrap();
        assert_eq!(patch.count, 1);
        assert_eq!(crater_depth(&one, &patch), Some(0.0));
    }
}
