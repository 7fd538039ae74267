//! `[body.NAME]`: a shape (`scene::shape`) filled with particles of one material, its initial
//! velocity and temperature, a fixed bottom layer or a release delay, non-reflecting faces.
//! Keys: `cases/README.md` ("`[body.NAME]`").

use super::material::{library_names, MaterialSet};
use super::to3;
use crate::scene::reader::{Res, Table};
use crate::scene::shape::Shape;
use crate::scene::units::Kind;
use sph::physics::viscous_boundary::{DashpotFace, FaceSide};
use sph::{Axis, SolverConfig};

/// A body: a shape filled with particles of one material.
#[derive(Debug, Clone)]
pub struct BodySpec {
    pub name: String,
    pub shape: Shape,
    /// Index into [`super::SphScene::materials`].
    pub material: usize,
    /// Initial velocity (m/s).
    pub velocity: [f64; 3],
    /// Initial temperature (K).
    pub temperature: f64,
    /// Thickness (m) of the fixed layer at the body's bottom (lowest along the impact axis).
    pub fixed_bottom: Option<f64>,
    /// Release delay τ (s): the body is filled at its shape's position and then moved back along
    /// its velocity by v·τ, so in free flight it reaches the given position τ after t = 0.
    pub delay: f64,
    /// Faces of the body's bounding box that carry viscous non-reflecting dashpots
    /// (Lysmer & Kuhlemeyer 1969), in the order given.
    pub non_reflecting: Vec<(Axis, FaceSide)>,
}

/// Face names of `non_reflecting` in 3D (the first four in 2D).
const FACES: [&str; 6] = ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"];

/// The `[body.*]` tables of `root` (at least one), in key order; library materials they name
/// directly are appended to `materials`. Each shape is checked against the symmetry planes of
/// `config`.
pub(super) fn read_bodies(
    root: &Table,
    dim: usize,
    config: &SolverConfig,
    materials: &mut MaterialSet,
) -> Res<Vec<BodySpec>> {
    let bt = root.table("body")?;
    if bt.t.is_empty() {
        return Err(root.err("body", "expected at least one [body.NAME] table"));
    }
    let mut bodies = Vec::new();
    for (key, v) in bt.t.iter() {
        let toml::Value::Table(tt) = v else {
            return Err(bt.err(key, "expected a table describing a body"));
        };
        bt.name_key(key, "body")?;
        let b = Table {
            file: root.file,
            path: bt.key_path(key),
            t: tt,
        };
        bodies.push(read_body(&b, key, dim, materials)?);
    }
    let sym: Vec<usize> = config.symmetry.iter().map(|s| s.axis.index()).collect();
    for b in &bodies {
        let key = format!("body.{}.shape", b.name);
        b.shape
            .check_symmetry(root.file, &key, dim, config.dx, &sym)?;
    }
    Ok(bodies)
}

fn read_body(b: &Table, key: &str, dim: usize, materials: &mut MaterialSet) -> Res<BodySpec> {
    b.allow(&[
        "shape",
        "material",
        "velocity",
        "temperature",
        "fixed_bottom",
        "delay",
        "non_reflecting",
    ])?;
    let shape = Shape::read(b, dim)?;
    let material = read_body_material(b, materials)?;
    let velocity = to3(b
        .opt_vector("velocity", Kind::Velocity, dim)?
        .unwrap_or(vec![0.0; dim]));
    let temperature = b
        .opt_positive("temperature", Kind::Temperature)?
        .unwrap_or(298.0);
    let fixed_bottom = b.opt_positive("fixed_bottom", Kind::Length)?;
    let delay = b.opt_non_negative("delay", Kind::Time)?.unwrap_or(0.0);
    if delay > 0.0 && fixed_bottom.is_some() {
        return Err(b.err(
            "delay",
            "a body with fixed_bottom does not move; give delay only to moving bodies",
        ));
    }
    let non_reflecting = read_non_reflecting(b, dim)?;
    if delay > 0.0 && !non_reflecting.is_empty() {
        return Err(b.err(
            "non_reflecting",
            "non-reflecting faces stay where the body is at t = 0; give them to bodies without delay",
        ));
    }
    Ok(BodySpec {
        name: key.to_string(),
        shape,
        material,
        velocity,
        temperature,
        fixed_bottom,
        delay,
        non_reflecting,
    })
}

/// `non_reflecting`: faces of the body's bounding box, `"x_min"` .. `"z_max"` (no `z` in 2D),
/// each at most once.
fn read_non_reflecting(b: &Table, dim: usize) -> Res<Vec<(Axis, FaceSide)>> {
    let names = &FACES[..2 * dim];
    let Some(list) = b.opt_str_list("non_reflecting", Some(names))? else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for (i, f) in list.iter().enumerate() {
        let k = FACES
            .iter()
            .position(|n| n == f)
            .expect("checked against FACES");
        let axis = [Axis::X, Axis::Y, Axis::Z][k / 2];
        let side = if k % 2 == 0 {
            FaceSide::Min
        } else {
            FaceSide::Max
        };
        if out.contains(&(axis, side)) {
            return Err(b.err(&format!("non_reflecting[{i}]"), "face listed twice"));
        }
        out.push((axis, side));
    }
    Ok(out)
}

/// The dashpot faces of every body with `non_reflecting`, at its bounding box on the lattice
/// of spacing `dx` (the outermost particles are Δp/2 inside each face); a face on a symmetry
/// plane of `config` is refused (a mirror plane reflects by construction).
pub(super) fn dashpot_faces(
    root: &Table,
    bodies: &[BodySpec],
    dim: usize,
    config: &SolverConfig,
) -> Res<Vec<DashpotFace>> {
    let dx = config.dx;
    let sym: Vec<usize> = config.symmetry.iter().map(|s| s.axis.index()).collect();
    let mut out = Vec::new();
    for (bi, b) in bodies.iter().enumerate() {
        if b.non_reflecting.is_empty() {
            continue;
        }
        let pts = b.shape.fill(dim, dx, &sym);
        for (k, &(axis, side)) in b.non_reflecting.iter().enumerate() {
            let a = axis.index();
            let position = match side {
                FaceSide::Min => pts.iter().map(|q| q[a]).fold(f64::INFINITY, f64::min) - 0.5 * dx,
                FaceSide::Max => {
                    pts.iter().map(|q| q[a]).fold(f64::NEG_INFINITY, f64::max) + 0.5 * dx
                }
            };
            let key = format!("body.{}.non_reflecting[{k}]", b.name);
            if !position.is_finite() {
                return Err(root.err(&key, "the body's shape holds no lattice point"));
            }
            let face = DashpotFace {
                body: bi as u32,
                axis,
                side,
                position,
            };
            if face.validate("", config).is_err() {
                return Err(root.err(
                    &key,
                    format!(
                        "the face at {} = {position:.4e} m is on a symmetry plane, which reflects                          by construction; give only outer faces",
                        ["x", "y", "z"][a]
                    ),
                ));
            }
            out.push(face);
        }
    }
    Ok(out)
}

/// `material`: a `[material.NAME]` of the scene or a library material; its index.
fn read_body_material(b: &Table, materials: &mut MaterialSet) -> Res<usize> {
    let mname = b.str("material")?;
    if let Some(i) = materials.resolve(mname) {
        return Ok(i);
    }
    let declared = if materials.keys.is_empty() {
        "none declared".to_string()
    } else {
        materials.keys.join(", ")
    };
    Err(b.err(
        "material",
        format!(
            "unknown material \"{mname}\": expected a [material.NAME] of this scene \
             ({declared}) or a library material ({})",
            library_names().join(", ")
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::super::SphScene;

    #[test]
    fn a_delayed_body_starts_behind_by_velocity_times_delay() {
        let base = "name = \"x\"\n[solver]\nspacing = \"1 um\"\nend_time = \"1 ns\"\n\
                    [body.p]\nshape = { sphere = { center = [\"0 um\", \"0 um\", \"10 um\"], radius = \"3 um\" } }\n\
                    material = \"ofhc-cu\"\nvelocity = [\"0 m/s\", \"0 m/s\", \"-500 m/s\"]\n";
        let build = |extra: &str| {
            let text = format!("{base}{extra}");
            let t = crate::scene::parse_toml("d.toml", &text).unwrap();
            SphScene::from_table("d.toml", &t)
                .map_err(|e| e.to_string())
                .map(|sc| sc.build_particles("d.toml").unwrap())
        };
        let p0 = build("").unwrap();
        let p1 = build("delay = \"10 ns\"\n").unwrap();
        assert_eq!(p0.len(), p1.len());
        for (a, b) in p0.x.iter().zip(&p1.x) {
            // 500 m/s × 10 ns = 5 µm further up, nothing else changed
            assert!((b.z - a.z - 5e-6).abs() < 1e-15 && a.x == b.x && a.y == b.y);
        }
        assert!(build("delay = \"-1 ns\"\n")
            .unwrap_err()
            .contains("body.p.delay"));
        assert!(build("delay = \"1 ns\"\nfixed_bottom = \"1 um\"\n")
            .unwrap_err()
            .contains("body.p.delay"));
    }

    /// `non_reflecting` faces sit at the body's lattice bounding box; a face on a symmetry plane,
    /// an unknown or repeated face, and faces of a delayed body are refused.
    #[test]
    fn non_reflecting_faces_at_the_bounding_box() {
        use sph::physics::viscous_boundary::FaceSide;
        use sph::Axis;
        let scene = |solver: &str, extra: &str| {
            let text = format!(
                "name = \"x\"\n[solver]\nspacing = \"1 um\"\nend_time = \"1 ns\"\n{solver}\n\
                 [body.s]\nshape = {{ box = {{ min = [\"0 um\", \"0 um\", \"-6 um\"], max = [\"8 um\", \"8 um\", \"0 um\"] }} }}\n\
                 material = \"ofhc-cu\"\n{extra}\n"
            );
            let t = crate::scene::parse_toml("d.toml", &text).unwrap();
            SphScene::from_table("d.toml", &t).map_err(|e| e.to_string())
        };
        let sc = scene(
            "symmetry = [\"x\", \"y\"]",
            "non_reflecting = [\"x_max\", \"y_max\", \"z_min\"]\nfixed_bottom = \"2 um\"",
        )
        .unwrap();
        let f = &sc.config.non_reflecting;
        assert_eq!(f.len(), 3);
        assert_eq!((f[0].axis, f[0].side), (Axis::X, FaceSide::Max));
        assert!((f[0].position - 8e-6).abs() < 1e-15, "{}", f[0].position);
        assert!((f[1].position - 8e-6).abs() < 1e-15);
        assert_eq!((f[2].axis, f[2].side), (Axis::Z, FaceSide::Min));
        assert!((f[2].position + 6e-6).abs() < 1e-15, "{}", f[2].position);
        let e = scene("symmetry = [\"x\", \"y\"]", "non_reflecting = [\"x_min\"]").unwrap_err();
        assert!(
            e.contains("body.s.non_reflecting[0]") && e.contains("symmetry"),
            "{e}"
        );
        let e = scene("", "non_reflecting = [\"z_bottom\"]").unwrap_err();
        assert!(e.contains("body.s.non_reflecting[0]"), "{e}");
        let e = scene("", "non_reflecting = [\"z_min\", \"z_min\"]").unwrap_err();
        assert!(e.contains("listed twice"), "{e}");
        let e = scene("", "non_reflecting = [\"z_min\"]\ndelay = \"1 ns\"\nvelocity = [\"0 m/s\", \"0 m/s\", \"1 m/s\"]")
            .unwrap_err();
        assert!(e.contains("body.s.non_reflecting"), "{e}");
    }
}
