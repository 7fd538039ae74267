//! MD scenes: TOML files with top-level `kind = "md"` (format documented in `cases/README_md.md`).
//! Values carry units (`"3.615 A"`, `"1 fs"`, `"800 m/s"`, `"300 K"`) parsed at the edge by the
//! shared unit parser ([`crate::scene::units`], in its metal system) into metal units (Å, ps,
//! Å/ps, K). Unknown keys are errors that name the key; bad values name the key path and what was
//! expected.
//!
//! A scene builds bodies (lattice blocks and spheres), gives each its temperature and
//! centre-of-mass velocity, and gives fixes (freeze, set_velocity, langevin, berendsen,
//! zero_momentum) to groups given by a region or a body. The run (`crate::cmd::md::run`) integrates
//! it with velocity Verlet and writes `thermo.csv`, `traj.extxyz`, `final.extxyz` and
//! `summary.json`; `crate::output::md_lammps` writes the same system as a LAMMPS data file and
//! input deck.

pub mod analysis;
#[cfg(test)]
mod tests;

use crate::scene::units::{parse_quantity_in, Kind, UnitSystem};
use md::fix::{Berendsen, Fix, Freeze, Langevin, SetVelocity, ZeroMomentum};
use md::lattice::{Lattice, Structure};
use md::neighbor::NeighborSettings;
use md::potential::Eam;
use md::system::System;
use md::{Error, Result};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    name: String,
    kind: String,
    #[serde(default)]
    description: String,
    potential: String,
    #[serde(default = "one")]
    seed: u64,
    run: RunSec,
    #[serde(rename = "box")]
    bbox: BoxSec,
    body: BTreeMap<String, BodySec>,
    #[serde(default)]
    fix: Vec<FixSec>,
    #[serde(default)]
    analysis: Option<analysis::AnalysisSec>,
}

fn one() -> u64 {
    1
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RunSec {
    timestep: String,
    duration: Option<String>,
    steps: Option<u64>,
    #[serde(default = "hundred")]
    thermo_every: u64,
    dump_every: Option<u64>,
    skin: Option<String>,
    #[serde(default)]
    neighbor_delay: u64,
    checkpoint_every: Option<u64>,
}

fn hundred() -> u64 {
    100
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxSec {
    min: [String; 3],
    max: [String; 3],
    pbc: [bool; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BodySec {
    element: String,
    lattice: String,
    a: String,
    c_over_a: Option<f64>,
    orient: Option<[[i64; 3]; 3]>,
    shape: ShapeSec,
    #[serde(default)]
    temperature: Option<String>,
    #[serde(default)]
    velocity: Option<[String; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum ShapeSec {
    Block { min: [String; 3], max: [String; 3] },
    Sphere { center: [String; 3], radius: String },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RegionSec {
    min: Option<[String; 3]>,
    max: Option<[String; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FixSec {
    kind: String,
    region: Option<RegionSec>,
    body: Option<String>,
    temperature: Option<String>,
    damping: Option<String>,
    tau: Option<String>,
    velocity: Option<[String; 3]>,
    every: Option<u64>,
}

/// A quantity's unit family.
#[derive(Clone, Copy)]
enum Dim {
    Length,
    Time,
    Velocity,
    Temperature,
}

/// Most rows of `thermo.csv` and frames of the trajectory a run may write.
pub const MAX_THERMO_ROWS: u64 = 1_000_000;
pub const MAX_DUMP_FRAMES: u64 = 10_000;

/// Parse "value unit" into metal units (Å, ps, Å/ps, K); `key` names the key path in errors.
/// Every time of a scene (time step, duration, damping, τ) must be positive and every
/// temperature (absolute) not negative; lengths and velocities may have either sign.
fn quantity(file: &Path, key: &str, s: &str, dim: Dim) -> Result<f64> {
    let v = signed_quantity(file, key, s, dim)?;
    let sign_err = |what: &str| {
        Err(Error::file(
            file,
            format!("{key}: expected {what}, found \"{s}\""),
        ))
    };
    match dim {
        Dim::Time if v <= 0.0 => sign_err("a positive time"),
        Dim::Temperature if v < 0.0 => sign_err("an absolute temperature (not negative)"),
        _ => Ok(v),
    }
}

/// A length that must be positive (`lattice a`, a radius) or, with `zero_ok`, not negative.
fn positive_length(file: &Path, key: &str, s: &str, zero_ok: bool) -> Result<f64> {
    let v = quantity(file, key, s, Dim::Length)?;
    if v > 0.0 || (zero_ok && v == 0.0) {
        Ok(v)
    } else {
        Err(Error::file(
            file,
            format!(
                "{key}: expected a {} length, found \"{s}\"",
                if zero_ok { "non-negative" } else { "positive" }
            ),
        ))
    }
}

fn signed_quantity(file: &Path, key: &str, s: &str, dim: Dim) -> Result<f64> {
    let (expect, example, kind) = match dim {
        Dim::Length => ("a length", "3.615 A", Kind::Length),
        Dim::Time => ("a time", "1 fs", Kind::Time),
        Dim::Velocity => ("a velocity", "800 m/s", Kind::Velocity),
        Dim::Temperature => ("a temperature", "300 K", Kind::Temperature),
    };
    let bad = || {
        Error::file(
            file,
            format!("{key}: expected {expect} with a unit like \"{example}\", found \"{s}\""),
        )
    };
    match parse_quantity_in(s, kind, UnitSystem::Metal) {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(bad()),
    }
}

fn vec3(file: &Path, key: &str, s: &[String; 3], dim: Dim) -> Result<[f64; 3]> {
    Ok([
        quantity(file, &format!("{key}[0]"), &s[0], dim)?,
        quantity(file, &format!("{key}[1]"), &s[1], dim)?,
        quantity(file, &format!("{key}[2]"), &s[2], dim)?,
    ])
}

/// Group of one body's atoms.
struct BodyAtoms {
    name: String,
    range: std::ops::Range<usize>,
}

/// A fix of the scene as its `[[fix]]` table gives it (the engine's fix with its parameters in
/// metal units): what the run builds its fix list from and the LAMMPS export translates.
#[derive(Debug, Clone)]
pub enum FixSpec {
    Freeze(Freeze),
    SetVelocity(SetVelocity),
    Langevin(Langevin),
    Berendsen(Berendsen),
    ZeroMomentum(ZeroMomentum),
}

impl FixSpec {
    /// The engine's fix.
    pub fn build(&self) -> Box<dyn Fix> {
        match self {
            FixSpec::Freeze(f) => Box::new(f.clone()),
            FixSpec::SetVelocity(f) => Box::new(f.clone()),
            FixSpec::Langevin(f) => Box::new(f.clone()),
            FixSpec::Berendsen(f) => Box::new(f.clone()),
            FixSpec::ZeroMomentum(f) => Box::new(f.clone()),
        }
    }
}

/// The engine's fixes of a scene, in scene order.
pub fn build_fixes(specs: &[FixSpec]) -> Vec<Box<dyn Fix>> {
    specs.iter().map(FixSpec::build).collect()
}

/// A scene ready to run.
pub struct Scene {
    /// The files the scene read besides itself (the potential), with their checksums.
    pub depends: Vec<crate::scene::deps::Dependency>,
    pub name: String,
    pub description: String,
    pub eam: Eam,
    pub sys: System,
    /// The fixes, in scene order.
    pub fixes: Vec<FixSpec>,
    pub dt: f64,
    pub steps: u64,
    pub thermo_every: u64,
    pub dump_every: u64,
    pub nset: NeighborSettings,
    pub seed: u64,
    /// Impact analysis on the output frames (the `[analysis]` table), when the scene asks for it.
    pub analysis: Option<md::impact::Impact>,
    /// Whether the run draws the analysis figures (`analysis.figures`, default true).
    pub figures: bool,
    /// A checkpoint every this many steps.
    pub checkpoint_every: u64,
    /// The scene file and its text (kept in checkpoints).
    pub path: PathBuf,
    pub text: String,
}

/// Parse and build a scene.
pub fn load(path: &Path) -> Result<Scene> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    load_text(path, &text)
}

/// Parse and build a scene from its text; `path` names it in errors and anchors relative
/// potential paths.
pub fn load_text(path: &Path, text: &str) -> Result<Scene> {
    let sf: SceneFile = toml::from_str(text).map_err(|e| Error::file(path, e.to_string()))?;
    if sf.kind != "md" {
        return Err(Error::file(
            path,
            format!("kind: expected \"md\", found \"{}\"", sf.kind),
        ));
    }
    let pot = crate::scene::potential::resolve(path, &sf.potential);
    let eam = Eam::read(&pot).map_err(|e| Error::file(path, format!("potential: {e}")))?;
    let depends = crate::scene::deps::collect(|| crate::scene::deps::record_file(&pot)).1;
    let dt = quantity(path, "run.timestep", &sf.run.timestep, Dim::Time)?;
    if dt <= 0.0 {
        return Err(Error::file(path, "run.timestep: must be positive"));
    }
    let steps = match (&sf.run.duration, sf.run.steps) {
        (Some(d), None) => (quantity(path, "run.duration", d, Dim::Time)? / dt).round() as u64,
        (None, Some(n)) => n,
        _ => {
            return Err(Error::file(
                path,
                "run: give exactly one of `duration` (e.g. \"2 ps\") or `steps`",
            ))
        }
    };
    let skin = match &sf.run.skin {
        Some(s) => positive_length(path, "run.skin", s, true)?,
        None => 1.0,
    };
    let lo = vec3(path, "box.min", &sf.bbox.min, Dim::Length)?;
    let hi = vec3(path, "box.max", &sf.bbox.max, Dim::Length)?;
    if (0..3).any(|d| hi[d] <= lo[d]) {
        return Err(Error::file(path, "box: every max must exceed min"));
    }
    let mut sys = System {
        lo,
        hi,
        pbc: sf.bbox.pbc,
        ..Default::default()
    };
    let mut bodies = Vec::new();
    let mut planned_atoms = 0.0;
    for (k, (name, b)) in sf.body.iter().enumerate() {
        let key = format!("body.{name}");
        let ok = !name.is_empty()
            && name.len() <= 64
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_".contains(c));
        if !ok {
            return Err(Error::file(
                path,
                format!(
                    "{key:?}: a body name must be 1 to 64 letters, digits, '-' or '_' (it names \
                     columns and keys of the outputs)"
                ),
            ));
        }
        let e = eam.element_index(&b.element).ok_or_else(|| {
            Error::file(
                path,
                format!(
                    "{key}.element: \"{}\" is not in the potential (it has {})",
                    b.element,
                    eam.elements.join(", ")
                ),
            )
        })?;
        let mut st = Structure::parse(&b.lattice).ok_or_else(|| {
            Error::file(
                path,
                format!(
                    "{key}.lattice: expected fcc, bcc or hcp, found \"{}\"",
                    b.lattice
                ),
            )
        })?;
        if let (Structure::Hcp { .. }, Some(c)) = (st, b.c_over_a) {
            st = Structure::Hcp { c_over_a: c };
        }
        let a = positive_length(path, &format!("{key}.a"), &b.a, false)?;
        let lat = Lattice::oriented(st, a, b.orient.unwrap_or([[1, 0, 0], [0, 1, 0], [0, 0, 1]]))
            .map_err(|err| Error::file(path, format!("{key}.orient: {err}")))?;
        // the atoms this body adds, before they are made (`scene::size`): its volume at the
        // close-packed density √2/d_nn³, the most any lattice holds
        let density = 2f64.sqrt() / st.nearest(a).powi(3);
        let volume = match &b.shape {
            ShapeSec::Block { min, max } => {
                let bl = vec3(path, &format!("{key}.shape.block.min"), min, Dim::Length)?;
                let bh = vec3(path, &format!("{key}.shape.block.max"), max, Dim::Length)?;
                (0..3).map(|d| (bh[d] - bl[d]).max(0.0)).product::<f64>()
            }
            ShapeSec::Sphere { radius, .. } => {
                let r =
                    positive_length(path, &format!("{key}.shape.sphere.radius"), radius, false)?;
                4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
            }
        };
        planned_atoms += volume * density;
        let max_atoms = crate::scene::size::max_items(crate::scene::size::MD_BYTES_PER_ATOM);
        if planned_atoms.is_nan() || planned_atoms > max_atoms {
            return Err(Error::file(
                path,
                format!(
                    "{key}: the bodies up to this one hold about {planned_atoms:.3e} atoms ({}), \
                     over the {} this machine has free: expected at most {max_atoms:.3e} atoms \
                     (a smaller body or a lattice constant near the element's, here {a} Å)",
                    crate::scene::size::bytes(
                        planned_atoms * crate::scene::size::MD_BYTES_PER_ATOM
                    ),
                    crate::scene::size::bytes(crate::scene::size::available_bytes())
                ),
            ));
        }
        let pts = match &b.shape {
            ShapeSec::Block { min, max } => {
                let bl = vec3(path, &format!("{key}.shape.block.min"), min, Dim::Length)?;
                let bh = vec3(path, &format!("{key}.shape.block.max"), max, Dim::Length)?;
                lat.points_in(bl, bh)
            }
            ShapeSec::Sphere { center, radius } => {
                let c = vec3(
                    path,
                    &format!("{key}.shape.sphere.center"),
                    center,
                    Dim::Length,
                )?;
                let r =
                    positive_length(path, &format!("{key}.shape.sphere.radius"), radius, false)?;
                lat.sphere(c, r)
            }
        };
        if pts.is_empty() {
            return Err(Error::file(
                path,
                format!("{key}.shape: holds no lattice site"),
            ));
        }
        let t = sys.type_of(&b.element, eam.masses[e]);
        let start = sys.len();
        for p in pts {
            sys.push(p, [0.0; 3], t);
        }
        let range = start..sys.len();
        let mask: Vec<bool> = (0..sys.len()).map(|i| range.contains(&i)).collect();
        let temp = match &b.temperature {
            Some(s) => quantity(path, &format!("{key}.temperature"), s, Dim::Temperature)?,
            None => 0.0,
        };
        let v = match &b.velocity {
            Some(v) => vec3(path, &format!("{key}.velocity"), v, Dim::Velocity)?,
            None => [0.0; 3],
        };
        // seed per body: scene seed and body order
        let mut full = mask.clone();
        full.resize(sys.len(), false);
        md::velocity::maxwell_boltzmann(
            &mut sys,
            Some(&full),
            temp,
            sf.seed.wrapping_add(1000 * k as u64 + 1),
            v,
        );
        bodies.push(BodyAtoms {
            name: name.clone(),
            range,
        });
    }
    // atoms outside the box along periodic axes are wrapped; along free axes they are allowed
    sys.wrap();
    let n = sys.len();
    let mut fixes = Vec::new();
    for (k, f) in sf.fix.iter().enumerate() {
        let key = format!("fix[{k}]");
        let mask: Vec<bool> = match (&f.region, &f.body) {
            (Some(r), None) => {
                let rl = match &r.min {
                    Some(m) => vec3(path, &format!("{key}.region.min"), m, Dim::Length)?,
                    None => [f64::NEG_INFINITY; 3],
                };
                let rh = match &r.max {
                    Some(m) => vec3(path, &format!("{key}.region.max"), m, Dim::Length)?,
                    None => [f64::INFINITY; 3],
                };
                sys.x
                    .iter()
                    .map(|x| (0..3).all(|d| x[d] >= rl[d] && x[d] < rh[d]))
                    .collect()
            }
            (None, Some(b)) => {
                let body = bodies.iter().find(|x| &x.name == b).ok_or_else(|| {
                    Error::file(path, format!("{key}.body: no body named \"{b}\""))
                })?;
                (0..n).map(|i| body.range.contains(&i)).collect()
            }
            (None, None) if f.kind == "zero_momentum" => vec![true; n],
            _ => {
                return Err(Error::file(
                    path,
                    format!("{key}: give exactly one of `region` or `body`"),
                ))
            }
        };
        if f.kind != "zero_momentum" && !mask.iter().any(|&m| m) {
            return Err(Error::file(
                path,
                format!("{key}: the group selects no atom"),
            ));
        }
        let need = |v: &Option<String>, what: &str, dim: Dim| -> Result<f64> {
            match v {
                Some(s) => quantity(path, &format!("{key}.{what}"), s, dim),
                None => Err(Error::file(
                    path,
                    format!("{key}: kind \"{}\" needs `{what}`", f.kind),
                )),
            }
        };
        match f.kind.as_str() {
            "freeze" => fixes.push(FixSpec::Freeze(Freeze { mask })),
            "set_velocity" => {
                let v = match &f.velocity {
                    Some(v) => vec3(path, &format!("{key}.velocity"), v, Dim::Velocity)?,
                    None => return Err(Error::file(path, format!("{key}: kind \"set_velocity\" needs `velocity`"))),
                };
                fixes.push(FixSpec::SetVelocity(SetVelocity { mask, v }));
            }
            "langevin" => {
                let t = need(&f.temperature, "temperature", Dim::Temperature)?;
                let damp = need(&f.damping, "damping", Dim::Time)?;
                let seed = sf.seed.wrapping_add(77 + k as u64);
                fixes.push(FixSpec::Langevin(Langevin {
                    mask,
                    t,
                    damp,
                    seed,
                }));
            }
            "berendsen" => {
                let t = need(&f.temperature, "temperature", Dim::Temperature)?;
                let tau = need(&f.tau, "tau", Dim::Time)?;
                fixes.push(FixSpec::Berendsen(Berendsen { mask, t, tau }));
            }
            "zero_momentum" => {
                let every = f.every.unwrap_or(100).max(1);
                fixes.push(FixSpec::ZeroMomentum(ZeroMomentum { every }));
            }
            other => {
                return Err(Error::file(
                    path,
                    format!("{key}.kind: expected freeze, set_velocity, langevin, berendsen or zero_momentum, found \"{other}\""),
                ))
            }
        }
    }
    let (analysis, figures) = match &sf.analysis {
        Some(a) => {
            let groups: Vec<(String, std::ops::Range<usize>)> = bodies
                .iter()
                .map(|b| (b.name.clone(), b.range.clone()))
                .collect();
            let imp = analysis::impact(path, a, &sf.body, &groups, &sys, &fixes)?;
            (Some(imp), a.figures.unwrap_or(true))
        }
        None => (None, false),
    };
    // two atoms at one point (bodies cut from one lattice that overlap): refused here, before
    // the run's folder exists, not by the first force evaluation
    {
        let mut probe = sys.clone();
        let mut nl = md::neighbor::NeighborList::default();
        nl.build(&mut probe, eam.cut, 0);
        md::eval::check_no_overlap(&nl, probe.len())
            .map_err(|e| Error::file(path, format!("bodies: {e}")))?;
    }
    // the outputs' size: rows of thermo.csv and frames of the trajectory
    let thermo_every = sf.run.thermo_every;
    let dump_every = sf.run.dump_every.unwrap_or(steps.max(1));
    for (key, every, max, what) in [
        (
            "run.thermo_every",
            thermo_every,
            MAX_THERMO_ROWS,
            "thermo rows",
        ),
        (
            "run.dump_every",
            dump_every,
            MAX_DUMP_FRAMES,
            "trajectory frames",
        ),
    ] {
        if every == 0 {
            return Err(Error::file(
                path,
                format!("{key}: expected a positive number of steps"),
            ));
        }
        if steps / every > max {
            return Err(Error::file(
                path,
                format!(
                    "{key}: {every} over {steps} steps would write {} {what}; expected at most \
                     {max} (every {} steps or more)",
                    steps / every,
                    steps.div_ceil(max)
                ),
            ));
        }
    }
    Ok(Scene {
        depends,
        name: sf.name,
        description: sf.description,
        eam,
        sys,
        fixes,
        dt,
        steps,
        thermo_every,
        dump_every,
        nset: NeighborSettings {
            skin,
            every: 1,
            delay: sf.run.neighbor_delay,
        },
        seed: sf.seed,
        analysis,
        figures,
        checkpoint_every: match sf.run.checkpoint_every {
            Some(0) => {
                return Err(Error::file(
                    path,
                    "run.checkpoint_every: expected a positive number of steps",
                ))
            }
            Some(k) => k,
            None => steps.div_ceil(10).max(1),
        },
        path: path.to_path_buf(),
        text: text.to_string(),
    })
}

/// The output folder of a scene's run (`suffix` "") or export ("-lammps"): `out`, or
/// `out/<scene name><suffix>`; created.
pub fn out_dir(scene_name: &str, out: Option<&Path>, suffix: &str) -> Result<PathBuf> {
    let d = match out {
        Some(o) => o.to_path_buf(),
        None => PathBuf::from("out").join(format!("{scene_name}{suffix}")),
    };
    std::fs::create_dir_all(&d).map_err(|e| Error::io(&d, e))?;
    Ok(d)
}
