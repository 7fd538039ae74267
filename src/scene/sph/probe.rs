//! `[probe.NAME]` tables of an SPH scene: points or patches where kernel-interpolated velocity,
//! temperature, pressure and strain rate are recorded over time into `probes.csv`
//! (`sph::probe` for the interpolation, `crate::output::probes` for the file).
//!
//! ```toml
//! [probe.edge]
//! point = ["6 um", "0 um", "0.5 um"]           # or:
//! # patch = { center = ["6 um", "0 um", "0.5 um"], normal = [0, 0, 1], radius = "1 um", n = 7 }
//! follow = "material"        # "material" (Lagrangian, default) or "space" (fixed point)
//! interpolation = "shepard"  # "shepard" (default) or "linear" (first-order MLS)
//! bodies = ["particle"]      # only these bodies' particles contribute (default: all)
//! interval = "1 ns"          # sampling interval (default: [output] timeseries_interval)
//! ```

use super::v3;
use crate::scene::reader::{Res, Table};
use crate::scene::units::Kind;
use nalgebra::Vector3;
use sph::probe::{Follow, Interpolation, ProbeSpec};
use sph::Dim;

/// A probe with its sampling interval (s).
#[derive(Debug, Clone)]
pub struct ProbeEntry {
    pub spec: ProbeSpec,
    /// Simulated time between samples (s); `None`: the time-series interval.
    pub interval: Option<f64>,
}

/// Read the optional `[probe]` table; `bodies` are the scene's body names in index order.
pub fn read(root: &Table, dim: usize, bodies: &[String]) -> Res<Vec<ProbeEntry>> {
    let Some(pt) = root.opt_table("probe")? else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for (key, v) in pt.t.iter() {
        let toml::Value::Table(tt) = v else {
            return Err(pt.err(key, "expected a table describing a probe ([probe.NAME])"));
        };
        pt.name_key(key, "probe")?;
        let p = Table {
            file: pt.file,
            path: pt.key_path(key),
            t: tt,
        };
        out.push(read_probe(&p, key, dim, bodies)?);
    }
    Ok(out)
}

/// One `[probe.NAME]` table.
fn read_probe(p: &Table, key: &str, dim: usize, bodies: &[String]) -> Res<ProbeEntry> {
    p.allow(&[
        "point",
        "patch",
        "follow",
        "interpolation",
        "bodies",
        "interval",
    ])?;
    let points = read_points(p, dim)?;
    let follow = match p.opt_choice("follow", &["material", "space"])? {
        None | Some("material") => Follow::Material,
        _ => Follow::Space,
    };
    let interpolation = match p.opt_choice("interpolation", &["shepard", "linear"])? {
        None | Some("shepard") => Interpolation::Shepard,
        _ => Interpolation::Linear,
    };
    let names: Vec<&str> = bodies.iter().map(|s| s.as_str()).collect();
    let body_idx = match p.opt_str_list("bodies", Some(&names))? {
        None => None,
        Some(list) if list.is_empty() => {
            return Err(p.err("bodies", "expected at least one body name"))
        }
        Some(list) => Some(
            list.iter()
                .map(|b| bodies.iter().position(|x| x == b).unwrap_or(0) as u32)
                .collect(),
        ),
    };
    let interval = p.opt_positive("interval", Kind::Time)?;
    Ok(ProbeEntry {
        spec: ProbeSpec {
            name: key.to_string(),
            points,
            follow,
            interpolation,
            bodies: body_idx,
        },
        interval,
    })
}

/// `point` (one point) or `patch` (points on a disc), exactly one of them.
fn read_points(p: &Table, dim: usize) -> Res<Vec<Vector3<f64>>> {
    match (p.has("point"), p.has("patch")) {
        (true, false) => Ok(vec![v3(&p.vector("point", Kind::Length, dim)?)]),
        (false, true) => {
            let pa = p.table("patch")?;
            pa.allow(&["center", "normal", "radius", "n"])?;
            let c = v3(&pa.vector("center", Kind::Length, dim)?);
            let nrm = v3(&pa.vector("normal", Kind::Dimensionless, dim)?);
            if nrm.norm().partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                return Err(pa.err("normal", "expected a non-zero direction"));
            }
            let r = pa.positive("radius", Kind::Length)?;
            let n = pa.opt_u64("n")?.unwrap_or(7);
            if n == 0 || n > 10_000 {
                return Err(pa.err("n", format!("expected 1 to 10000 points, got {n}")));
            }
            let d = if dim == 2 { Dim::Two } else { Dim::Three };
            Ok(ProbeSpec::patch_points(d, c, nrm, r, n as usize))
        }
        _ => Err(p.err(
            "point",
            "give exactly one of `point = [x, y(, z)]` or `patch = { center, normal, radius, n }`",
        )),
    }
}
