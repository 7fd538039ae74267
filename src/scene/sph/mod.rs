//! The SPH scene schema, read from TOML into the solver's types (SI) and a particle set filled on
//! the scene's lattice. One file per table of the scene file, every key documented in
//! `cases/README.md`:
//!
//! | table | file |
//! | --- | --- |
//! | top level (`name`, `kind`, `description`) | this file |
//! | `[solver]` | [`solver`]; its `contact` in [`contact`] |
//! | `[material.NAME]` | [`material`] (with `eos`); `strength` in [`strength`] |
//! | `[body.NAME]` | [`body`]; shapes in `scene::shape` |
//! | `[output]` | [`output`] |
//! | `[probe.NAME]` | [`probe`] |
//! | `[tool.NAME]`, `[thermal]`, `[tracer.NAME]` (friction stir) | [`tool`], [`thermal`], [`tracer`] |
//! | `[scaling]` | [`process`] |
//!
//! Anything unknown, mistyped, negative where it must be positive, or missing its unit is reported
//! with its key path before anything runs.
//!
//! [`SphScene::from_table`] gives the scene *as written*: real densities, process times. A scene
//! with `[scaling]` becomes the scene that runs through one explicit step,
//! [`process::apply_scaling`], which returns the scaled scene and a record of every quantity it
//! changed; `splat run` calls it, prints the record with the scene and writes it to
//! `summary.json`.

pub mod body;
pub mod contact;
pub mod material;
pub mod output;
pub mod probe;
pub mod process;
pub mod solver;
pub mod strength;
pub mod thermal;
pub mod tool;
pub mod tracer;

pub use body::BodySpec;
pub use material::{library_material, library_names};
pub use output::OutputSpec;
pub use process::{apply_scaling, ProcessScaling, ProcessSpec};

use super::reader::{Res, SceneError, Table};
use super::size;
use nalgebra::Vector3;
use sph::{Material, Particles, SolverConfig};

/// A complete SPH scene, in SI.
#[derive(Debug, Clone)]
pub struct SphScene {
    /// The files the scene read besides itself, with their checksums (`scene::deps`).
    pub depends: Vec<crate::scene::deps::Dependency>,
    pub name: String,
    pub description: String,
    /// 2 or 3.
    pub dim: usize,
    pub config: SolverConfig,
    /// End of the run (s).
    pub end_time: f64,
    /// Optional cap on the number of steps.
    pub max_steps: Option<u64>,
    /// `solver.energy_tolerance`: the largest energy balance error (fraction of the reference
    /// energy, as `energy.max_abs_total_error`) of a run that counts as completed.
    pub energy_tolerance: f64,
    pub materials: Vec<Material>,
    pub bodies: Vec<BodySpec>,
    pub output: OutputSpec,
    /// `[probe.NAME]` tables (see [`probe`]).
    pub probes: Vec<probe::ProbeEntry>,
    /// `[scaling]` and `[tracer.*]` (see [`process`], [`tracer`]; tools, thermal and gravity
    /// themselves go into `config`).
    pub process: ProcessSpec,
}

/// Axis names by index.
const AXES: [&str; 3] = ["x", "y", "z"];

/// A vector of 2 or 3 components as three, the missing ones 0.
fn to3(v: Vec<f64>) -> [f64; 3] {
    let mut a = [0.0; 3];
    a[..v.len()].copy_from_slice(&v);
    a
}

/// A vector of 2 or 3 components as a [`Vector3`], the missing ones 0.
fn v3(v: &[f64]) -> Vector3<f64> {
    let mut a = [0.0; 3];
    a[..v.len()].copy_from_slice(v);
    Vector3::from(a)
}

/// Top-level keys of an SPH scene.
const TOP_LEVEL: &[&str] = &[
    "name",
    "kind",
    "description",
    "solver",
    "material",
    "body",
    "output",
    // Read by `splat critical-velocity` (src/cmd/study/critical_velocity/), ignored by runs.
    "critical_velocity",
    "probe",
    // friction-stir keys ([`tool`], [`thermal`], [`process`], [`tracer`])
    "tool",
    "thermal",
    "scaling",
    "tracer",
];

impl SphScene {
    /// Read a scene from a parsed TOML table; `file` names it in errors. The scene is as written:
    /// `[scaling]` is recorded in [`SphScene::process`] but not applied (that is
    /// [`process::apply_scaling`]).
    pub fn from_table(file: &str, t: &toml::Table) -> Res<SphScene> {
        let (scene, depends) = crate::scene::deps::collect(|| Self::from_table_reading(file, t));
        let mut scene = scene?;
        scene.depends = depends;
        Ok(scene)
    }

    fn from_table_reading(file: &str, t: &toml::Table) -> Res<SphScene> {
        let root = Table::root(file, t);
        root.allow(TOP_LEVEL)?;
        let (name, description) = read_header(&root)?;
        let solver_table = root.table("solver")?;
        let solver = solver::read_solver(&solver_table)?;
        let dim = solver.dim;
        let mut config = solver.config;
        let mut materials = material::MaterialSet::read(&root)?;
        let bodies = body::read_bodies(&root, dim, &config, &mut materials)?;
        config.non_reflecting = body::dashpot_faces(&root, &bodies, dim, &config)?;
        let used: Vec<Material> = bodies
            .iter()
            .map(|b| materials.materials[b.material].clone())
            .collect();
        contact::check_stiffness(&solver_table, &config, &used)?;
        let names: Vec<String> = bodies.iter().map(|b| b.name.clone()).collect();
        let probes = probe::read(&root, dim, &names)?;
        let output = output::read(&root, solver.end_time)?;
        if let Some(g) = solver::read_gravity(&solver_table, dim)? {
            config.gravity = Some(g);
        }
        let mut process = process::read_scaling(&root)?;
        config.tools = tool::read_tools(&root, dim, &config)?;
        if let Some(th) = thermal::read(&root, dim, &names)? {
            config.thermal = Some(th);
        }
        process.tracers = tracer::read(&root, dim, &names)?;
        let scene = SphScene {
            depends: Vec::new(),
            name,
            description,
            dim,
            config,
            end_time: solver.end_time,
            max_steps: solver.max_steps,
            energy_tolerance: solver.energy_tolerance,
            materials: materials.materials,
            bodies,
            output,
            probes,
            process,
        };
        scene.check_against_solver(file)?;
        Ok(scene)
    }

    /// Let the solver check its own inputs, reporting its complaint against the scene file.
    fn check_against_solver(&self, file: &str) -> Res<()> {
        let wrap = |e: sph::SphError| SceneError {
            file: file.to_string(),
            key: String::new(),
            message: format!("rejected by the solver: {e}"),
        };
        self.config.validate().map_err(wrap)?;
        for (i, m) in self.materials.iter().enumerate() {
            m.validate(&format!("material[{i}] ({})", m.name))
                .map_err(wrap)?;
        }
        Ok(())
    }

    /// Body names in index order.
    pub fn body_names(&self) -> Vec<String> {
        self.bodies.iter().map(|b| b.name.clone()).collect()
    }

    /// Index of the impact axis (the last coordinate: z in 3D, y in 2D).
    pub fn vertical(&self) -> usize {
        self.dim - 1
    }

    /// Fill every body's shape on the lattice; `file` names the scene in errors (a body whose
    /// shape holds no lattice point).
    pub fn build_particles(&self, file: &str) -> Res<Particles> {
        let dx = self.config.dx;
        let d = self.dim;
        let sym: Vec<usize> = self
            .config
            .symmetry
            .iter()
            .map(|s| s.axis.index())
            .collect();
        // the run's size before anything is allocated (`scene::size`)
        let est: Vec<f64> = self
            .bodies
            .iter()
            .map(|b| {
                let (lo, hi) = b.shape.bounds();
                size::lattice_points([hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]], dx, d)
            })
            .collect();
        let total: f64 = est.iter().sum();
        let max = size::max_items(size::SPH_BYTES_PER_PARTICLE);
        if total.is_nan() || total > max {
            let dx_min = dx * (total / max).powf(1.0 / d as f64);
            return Err(SceneError {
                file: file.to_string(),
                key: "solver.spacing".into(),
                message: format!(
                    "{dx:.4e} m gives up to {total:.3e} particles (the bodies' bounding boxes at \
                     this spacing), {} at {} KB each, over the {} this machine has free: expected \
                     a spacing of at least {dx_min:.3e} m",
                    size::bytes(total * size::SPH_BYTES_PER_PARTICLE),
                    size::SPH_BYTES_PER_PARTICLE / 1024.0,
                    size::bytes(size::available_bytes())
                ),
            });
        }
        let mut p = Particles::new();
        let vert = self.vertical();
        for (bi, b) in self.bodies.iter().enumerate() {
            let pts = b.shape.fill(d, dx, &sym);
            if pts.is_empty() {
                return Err(SceneError {
                    file: file.to_string(),
                    key: format!("body.{}.shape", b.name),
                    message: format!(
                        "holds no lattice point at spacing {:.4e} m (shape too small or on the \
                         mirrored side of a symmetry plane)",
                        dx
                    ),
                });
            }
            let mat = &self.materials[b.material];
            let mass = mat.rho0 * dx.powi(d as i32);
            let shift: Vec<f64> = b.velocity.iter().map(|v| -v * b.delay).collect();
            let pts: Vec<[f64; 3]> = pts
                .iter()
                .map(|q| [q[0] + shift[0], q[1] + shift[1], q[2] + shift[2]])
                .collect();
            let zmin = pts.iter().map(|q| q[vert]).fold(f64::MAX, f64::min);
            for q in pts {
                let fixed = b
                    .fixed_bottom
                    .map(|t| q[vert] < zmin + t - 1e-9 * dx)
                    .unwrap_or(false);
                p.push(
                    Vector3::new(q[0], q[1], q[2]),
                    Vector3::new(b.velocity[0], b.velocity[1], b.velocity[2]),
                    mass,
                    mat.rho0,
                    b.temperature,
                    bi as u32,
                    b.material as u32,
                    fixed,
                );
            }
        }
        self.check_no_overlap(file, &p)?;
        Ok(p)
    }

    /// Refuse bodies whose particles overlap: two particles of different bodies closer than half
    /// a spacing (bodies that touch sit a spacing apart), which the contact would meet with a
    /// penetration it was never meant to resolve.
    fn check_no_overlap(&self, file: &str, p: &Particles) -> Res<()> {
        let dx = self.config.dx;
        let mut grid = sph::neighbour::CellGrid::default();
        grid.build(&p.x, dx, self.config.dim);
        let r2 = 0.25 * dx * dx;
        for i in 0..p.len() {
            let mut other = None;
            grid.for_each_within(&p.x[i], r2, |j, d2| {
                if p.body[j] != p.body[i] && d2 < r2 && other.is_none() {
                    other = Some(j);
                }
            });
            if let Some(j) = other {
                let (a, b) = (
                    &self.bodies[p.body[i] as usize],
                    &self.bodies[p.body[j] as usize],
                );
                let x = p.x[i];
                return Err(SceneError {
                    file: file.to_string(),
                    key: format!("body.{}.shape", b.name),
                    message: format!(
                        "overlaps body {} (particles {:.3e} m apart near ({:.4e}, {:.4e}, \
                         {:.4e}) m): expected bodies that at most touch",
                        a.name,
                        (p.x[j] - x).norm(),
                        x.x,
                        x.y,
                        x.z
                    ),
                });
            }
        }
        Ok(())
    }
}

/// `name`, `kind` and `description`.
fn read_header(root: &Table) -> Res<(String, String)> {
    let name = root.str("name")?.to_string();
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
    {
        return Err(root.err(
            "name",
            format!(
                "expected a name of letters, digits, '-', '_' or '.' (it names the output \
                 folder), got \"{name}\""
            ),
        ));
    }
    if let Some(k) = root.opt_choice("kind", &["sph", "md"])? {
        if k != "sph" {
            return Err(root.err("kind", "this reader takes SPH scenes (kind = \"sph\")"));
        }
    }
    let description = root.opt_str("description")?.unwrap_or("").to_string();
    Ok((name, description))
}

/// A scene of one aluminium box with `solver_extra` in `[solver]` and `strength_rate` appended
/// to its Johnson-Cook strength table, read (for the tests of the table readers).
#[cfg(test)]
fn scene_with(solver_extra: &str, strength_rate: &str) -> Result<SphScene, String> {
    let text = format!(
        "name = \"x\"\n[solver]\nspacing = \"1 um\"\nend_time = \"1 ns\"\n{solver_extra}\n\
         [material.al]\ndensity = \"2700 kg/m^3\"\nyoungs_modulus = \"69 GPa\"\n\
         poisson_ratio = 0.33\nspecific_heat = \"896 J/(kg K)\"\n\
         eos = {{ type = \"linear\" }}\n\
         strength = {{ type = \"johnson_cook\", a = \"324 MPa\", b = \"114 MPa\", n = 0.42, \
         c = 0.002, m = 1.34, melting_temperature = \"925 K\" {strength_rate} }}\n\
         [body.b]\nshape = {{ box = {{ min = [\"0 um\", \"0 um\", \"0 um\"], \
         max = [\"2 um\", \"2 um\", \"2 um\"] }} }}\nmaterial = \"al\"\n"
    );
    let t = crate::scene::parse_toml("t.toml", &text).map_err(|e| e.to_string())?;
    SphScene::from_table("t.toml", &t).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph::Strength;

    /// The inline OFHC Cu example of cases/README.md reads to the same numbers as the library
    /// set `ofhc-cu` (both from Yin et al. 2010, Table 1), and the scene files in cases/ all read.
    #[test]
    fn readme_inline_material_matches_the_library_and_cases_read() {
        let readme = include_str!("../../../cases/README.md");
        let start = readme
            .find("[material.cu]\nsource")
            .expect("example in README");
        let end = start + readme[start..].find("```").unwrap();
        let scene = format!(
            "name = \"x\"\n[solver]\nspacing = \"1 um\"\nend_time = \"1 ns\"\n{}\n\
             [body.b]\nshape = {{ box = {{ min = [\"0 um\", \"0 um\", \"0 um\"], max = [\"2 um\", \"2 um\", \"2 um\"] }} }}\n\
             material = \"cu\"\n",
            &readme[start..end]
        );
        let t = crate::scene::parse_toml("README", &scene).unwrap();
        let sc = SphScene::from_table("README", &t).unwrap_or_else(|e| panic!("{e}"));
        let inline = &sc.materials[0];
        let lib = library_material("ofhc-cu").unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        assert!(close(inline.rho0, lib.rho0));
        assert!(close(inline.shear_modulus, lib.shear_modulus));
        assert!(close(inline.cp, lib.cp));
        assert_eq!(inline.eos, lib.eos);
        match (&inline.strength, &lib.strength) {
            (Strength::JohnsonCook(a), Strength::JohnsonCook(b)) => {
                for (x, y) in [
                    (a.a, b.a),
                    (a.b, b.b),
                    (a.n, b.n),
                    (a.c, b.c),
                    (a.m, b.m),
                    (a.t_melt, b.t_melt),
                    (a.t_ref, b.t_ref),
                    (a.eps_rate0, b.eps_rate0),
                ] {
                    assert!(close(x, y), "{x} vs {y}");
                }
            }
            other => panic!("expected Johnson-Cook on both sides, got {other:?}"),
        }
        for (name, text) in [
            ("default.toml", include_str!("../../../cases/default.toml")),
            (
                "bench_impact.toml",
                include_str!("../../../cases/bench_impact.toml"),
            ),
            (
                "pysph_taylor_bar.toml",
                include_str!("../../../cases/pysph_taylor_bar.toml"),
            ),
            (
                "coldspray_cu_fast.toml",
                include_str!("../../../cases/coldspray_cu_fast.toml"),
            ),
            (
                "seed003_al6061_jc_fast.toml",
                include_str!("../../../cases/seed003_al6061_jc_fast.toml"),
            ),
            (
                "coldspray_two_particles_fast.toml",
                include_str!("../../../cases/coldspray_two_particles_fast.toml"),
            ),
        ] {
            let t = crate::scene::parse_toml(name, text).unwrap();
            let sc = SphScene::from_table(name, &t).unwrap_or_else(|e| panic!("{e}"));
            let p = sc.build_particles(name).unwrap();
            assert!(p.len() > 100, "{name}");
        }
    }
}
