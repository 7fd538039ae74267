//! `[tool.NAME]`: rigid tools with prescribed rotation and plunge (friction stir), a union of
//! cylinders, threaded cylinders, boxes and STL surfaces. Keys: `cases/README.md` ("Rigid tools,
//! heat conduction, scaling, tracers"). Times and speeds are read as written (process time);
//! process-time scaling sets each tool's `time_scale` in [`super::process::apply_scaling`].

use super::{v3, AXES};
use crate::scene::reader::{type_name, Res, Table};
use crate::scene::units::Kind;
use nalgebra::Vector3;
use sph::tool::{RigidTool, ToolShape};
use sph::tool_mesh::TriMesh;
use sph::SolverConfig;
use std::path::Path;

/// The `[tool.*]` tables of `root`, in key order; `config` gives the spacing and smoothing length.
/// STL files are found relative to the scene file.
pub(super) fn read_tools(root: &Table, dim: usize, config: &SolverConfig) -> Res<Vec<RigidTool>> {
    let scene_dir = Path::new(root.file)
        .parent()
        .map(|p| p.to_path_buf())
        .unwrap_or_default();
    let mut tools = Vec::new();
    if let Some(tt) = root.opt_table("tool")? {
        for (key, v) in tt.t.iter() {
            let toml::Value::Table(inner) = v else {
                return Err(tt.err(key, "expected a table describing a rigid tool"));
            };
            tt.name_key(key, "tool")?;
            let t = Table {
                file: root.file,
                path: tt.key_path(key),
                t: inner,
            };
            tools.push(read_tool(&t, key, dim, config, &scene_dir)?);
        }
    }
    Ok(tools)
}

/// `axis = "x" | "y" | "z" | "-x" | ...` or three plain numbers, normalised.
fn read_direction(t: &Table, key: &str) -> Res<Option<Vector3<f64>>> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::String(s)) => {
            let (sign, name) = match s.strip_prefix('-') {
                Some(r) => (-1.0, r),
                None => (1.0, s.strip_prefix('+').unwrap_or(s)),
            };
            let a = AXES.iter().position(|x| *x == name).ok_or_else(|| {
                t.err(
                    key,
                    format!("expected \"x\", \"y\", \"z\" (or \"-x\" ...) or three numbers, got \"{s}\""),
                )
            })?;
            let mut v = Vector3::zeros();
            v[a] = sign;
            Ok(Some(v))
        }
        Some(_) => {
            let v = v3(&t.vector(key, Kind::Dimensionless, 3)?);
            if !(v.norm() > 0.0 && v.iter().all(|c| c.is_finite())) {
                return Err(t.err(key, "expected a non-zero direction"));
            }
            Ok(Some(v.normalize()))
        }
    }
}

/// One entry of `shapes`: exactly one of `cylinder`, `threaded_cylinder`, `box`, `stl`.
fn read_shape(s: &Table, dim: usize, dx: f64, scene_dir: &Path) -> Res<ToolShape> {
    let kinds = ["cylinder", "threaded_cylinder", "box", "stl"];
    s.allow(&kinds)?;
    if s.t.len() != 1 {
        return Err(s.err(
            "",
            "expected exactly one of cylinder, threaded_cylinder, box, stl",
        ));
    }
    if let Some(b) = s.opt_table("box")? {
        return read_box(&b, dim);
    }
    if dim != 3 {
        return Err(s.err("", "cylinders and meshes need dim = 3 (use box in 2D)"));
    }
    if let Some(m) = s.opt_table("stl")? {
        return read_stl(&m, dx, scene_dir);
    }
    match s.opt_table("cylinder")? {
        Some(c) => {
            c.allow(&["base", "radius", "height", "axis"])?;
            read_cylinder(&c, false)
        }
        None => {
            let c = s.table("threaded_cylinder")?;
            c.allow(&["base", "radius", "height", "axis", "pitch", "depth", "hand"])?;
            read_cylinder(&c, true)
        }
    }
}

/// `box = { min, max }`; in 2D it spans z in [-1, 1].
fn read_box(b: &Table, dim: usize) -> Res<ToolShape> {
    b.allow(&["min", "max"])?;
    let (mut min, mut max) = (
        v3(&b.vector("min", Kind::Length, dim)?),
        v3(&b.vector("max", Kind::Length, dim)?),
    );
    if dim == 2 {
        min.z = -1.0;
        max.z = 1.0;
    }
    if (0..dim).any(|a| max[a].is_nan() || min[a].is_nan() || max[a] <= min[a]) {
        return Err(b.err("max", "each component must exceed `min`'s"));
    }
    Ok(ToolShape::Box { min, max })
}

/// `stl = { file, unit, offset }`: a closed STL surface, binned at the spacing `dx` (m).
fn read_stl(m: &Table, dx: f64, scene_dir: &Path) -> Res<ToolShape> {
    m.allow(&["file", "unit", "offset"])?;
    let file = m.str("file")?;
    let path = scene_dir.join(file);
    let scale = match m.opt_str("unit")? {
        None => 1.0,
        Some(u) => crate::scene::units::parse_quantity(&format!("1 {u}"), Kind::Length)
            .map_err(|e| m.err("unit", format!("expected a length unit like \"mm\": {e}")))?,
    };
    let offset = v3(&m
        .opt_vector("offset", Kind::Length, 3)?
        .unwrap_or(vec![0.0; 3]));
    let bytes = std::fs::read(&path)
        .map_err(|e| m.err("file", format!("cannot read {}: {e}", path.display())))?;
    crate::scene::deps::record(&path, &bytes);
    let mut mesh = TriMesh::from_stl(&bytes, scale, offset)
        .map_err(|e| m.err("file", format!("{}: {e}", path.display())))?;
    mesh.rebin(dx);
    Ok(ToolShape::Mesh(Box::new(mesh)))
}

/// `cylinder = { base, radius, height, axis }`, or with `threaded` also `pitch`, `depth`, `hand`.
fn read_cylinder(c: &Table, threaded: bool) -> Res<ToolShape> {
    let base = v3(&c.vector("base", Kind::Length, 3)?);
    let radius = c.positive("radius", Kind::Length)?;
    let height = c.positive("height", Kind::Length)?;
    let axis = read_direction(c, "axis")?.unwrap_or(Vector3::z());
    if !threaded {
        return Ok(ToolShape::Cylinder {
            base,
            axis,
            radius,
            height,
        });
    }
    let pitch = c.positive("pitch", Kind::Length)?;
    let depth = c.positive("depth", Kind::Length)?;
    if depth >= radius {
        return Err(c.err("depth", "must be smaller than the radius"));
    }
    let hand = c.opt_choice("hand", &["right", "left"])?.unwrap_or("right");
    Ok(ToolShape::ThreadedCylinder {
        base,
        axis,
        radius,
        height,
        pitch,
        depth,
        left_handed: hand == "left",
    })
}

/// `shapes`: a non-empty array of shape tables.
fn read_shapes(t: &Table, dim: usize, dx: f64, scene_dir: &Path) -> Res<Vec<ToolShape>> {
    let Some(toml::Value::Array(list)) = t.get("shapes") else {
        return Err(t.err(
            "shapes",
            "missing; expected an array of shapes like [{ cylinder = { base, radius, height } }]",
        ));
    };
    let mut shapes = Vec::new();
    for (k, v) in list.iter().enumerate() {
        let toml::Value::Table(tt) = v else {
            return Err(t.err(
                &format!("shapes[{k}]"),
                format!("expected a table, got {}", type_name(v)),
            ));
        };
        let st = Table {
            file: t.file,
            path: t.key_path(&format!("shapes[{k}]")),
            t: tt,
        };
        shapes.push(read_shape(&st, dim, dx, scene_dir)?);
    }
    if shapes.is_empty() {
        return Err(t.err("shapes", "expected at least one shape"));
    }
    Ok(shapes)
}

/// The plunge-speed schedule: `plunge` (`[time, speed]` pairs) or a constant `plunge_speed`
/// (default 0), as (s, m/s) pairs.
fn read_plunge(t: &Table) -> Res<Vec<(f64, f64)>> {
    let Some(v) = t.get("plunge") else {
        return Ok(vec![(
            0.0,
            t.opt_quantity("plunge_speed", Kind::Velocity)?
                .unwrap_or(0.0),
        )]);
    };
    if t.has("plunge_speed") {
        return Err(t.err(
            "plunge_speed",
            "give either plunge_speed or plunge, not both",
        ));
    }
    let toml::Value::Array(pts) = v else {
        return Err(t.err(
            "plunge",
            "expected an array of [time, speed] pairs like [[\"0 s\", \"2 mm/s\"], [\"1 s\", \"0 mm/s\"]]",
        ));
    };
    let mut out = Vec::new();
    for (k, p) in pts.iter().enumerate() {
        let key = format!("plunge[{k}]");
        let toml::Value::Array(pair) = p else {
            return Err(t.err(&key, "expected a [time, speed] pair"));
        };
        if pair.len() != 2 {
            return Err(t.err(&key, "expected a [time, speed] pair"));
        }
        let tt = t.value_quantity(&format!("{key}[0]"), &pair[0], Kind::Time)?;
        let vv = t.value_quantity(&format!("{key}[1]"), &pair[1], Kind::Velocity)?;
        if tt < 0.0 || out.last().is_some_and(|l: &(f64, f64)| tt <= l.0) {
            return Err(t.err(&key, "times must be >= 0 and strictly increasing"));
        }
        out.push((tt, vv));
    }
    if out.is_empty() {
        return Err(t.err("plunge", "expected at least one [time, speed] pair"));
    }
    Ok(out)
}

/// One `[tool.NAME]` table.
fn read_tool(
    t: &Table,
    name: &str,
    dim: usize,
    config: &SolverConfig,
    scene_dir: &Path,
) -> Res<RigidTool> {
    t.allow(&[
        "shapes",
        "axis_point",
        "axis",
        "rpm",
        "plunge_direction",
        "plunge_speed",
        "plunge",
        "friction",
        "heat_fraction",
        "contact_distance",
        "stiffness",
        "stick_factor",
        "shear_limit",
    ])?;
    let shapes = read_shapes(t, dim, config.dx, scene_dir)?;
    let axis = read_direction(t, "axis")?.unwrap_or(Vector3::z());
    let plunge_direction = read_direction(t, "plunge_direction")?.unwrap_or(-axis);
    let plunge = read_plunge(t)?;
    let friction = t
        .opt_non_negative("friction", Kind::Dimensionless)?
        .unwrap_or(0.0);
    let stick_factor = t
        .opt_positive("stick_factor", Kind::Dimensionless)?
        .unwrap_or(0.5);
    if stick_factor >= 1.0 {
        return Err(t.err("stick_factor", "expected a factor in (0, 1)"));
    }
    let contact_distance = read_contact_distance(t, config)?;
    Ok(RigidTool {
        name: name.to_string(),
        shapes,
        axis_point: v3(&t
            .opt_vector("axis_point", Kind::Length, dim)?
            .unwrap_or(vec![0.0; dim])),
        axis,
        rpm: t.opt_quantity("rpm", Kind::Dimensionless)?.unwrap_or(0.0),
        plunge_direction,
        plunge,
        friction,
        heat_fraction: read_fraction(t, "heat_fraction", 1.0)?,
        contact_distance,
        stiffness: t
            .opt_positive("stiffness", Kind::Dimensionless)?
            .unwrap_or(1.0),
        stick_factor,
        shear_limit: t.opt_bool("shear_limit")?.unwrap_or(true),
        time_scale: 1.0,
    })
}

/// An optional fraction in [0, 1] at `k`, default `d`.
fn read_fraction(t: &Table, k: &str, d: f64) -> Res<f64> {
    let x = t.opt_quantity(k, Kind::Dimensionless)?.unwrap_or(d);
    if !(0.0..=1.0).contains(&x) {
        return Err(t.err(k, format!("expected a fraction in [0, 1], got {x}")));
    }
    Ok(x)
}

/// `contact_distance` (m), default Δp/2, at most the kernel support 2h.
fn read_contact_distance(t: &Table, config: &SolverConfig) -> Res<f64> {
    let contact_distance = t
        .opt_positive("contact_distance", Kind::Length)?
        .unwrap_or(0.5 * config.dx);
    if contact_distance > 2.0 * config.h {
        return Err(t.err(
            "contact_distance",
            format!(
                "must not exceed the kernel support 2h = {:.4e} m",
                2.0 * config.h
            ),
        ));
    }
    Ok(contact_distance)
}
