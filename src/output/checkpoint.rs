//! `checkpoint.h5`: everything a run needs to continue bit-identically — the solver state (all
//! particle arrays in their current order, rates included; time, step, last and first Δt, contact
//! energy), the scene text it was started from, and the run's own bookkeeping (time-series rows,
//! next output times, frames written, reference energy, wall time so far). All floats are stored
//! as float64 datasets or attributes, so they read back exactly. Written to `checkpoint.h5.tmp`
//! and renamed.
//!
//! Layout: `/scene` (u8 text of the effective scene TOML), `/scene_file` (u8 text), group
//! `/particles` with one dataset per array (vectors N×3, tensors N×9 row-major, flags u8), group
//! `/clock` with attributes `time`, `step`, `dt`, `dt_initial`, `contact_energy`,
//! `cohesive_energy`, `contact_damping_heat` (absent in older checkpoints: 0), group `/cohesive` with the cohesive pair histories (datasets `id_a`, `id_b`
//! (u32), `mirror`, `released` (u8), `area`, `delta_max` (f64), one entry per pair in key order;
//! empty without a cohesive law), and group `/run` with the bookkeeping.
//!
//! Integrity: every dataset and attribute is checksummed as it is written (CRC-32 of its path and
//! bytes); the CRC-32 of those, in path order, is the root attribute `checksum`. Reading
//! recomputes it from what it read and refuses a checkpoint whose checksum is missing or differs
//! (a damaged or edited file), so a resume never continues from other numbers than were saved.

use super::tmp_name;
use anyhow::{bail, Context, Result};
use hdf5_metno as hdf5;
use nalgebra::{Matrix3, Vector3};
use sph::{CohesivePair, Particles, SimState};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::Path;

thread_local! {
    /// The checksums of the items written or read so far by this thread's checkpoint write or
    /// read (path → CRC-32); `None` outside one.
    static SUMS: RefCell<Option<BTreeMap<String, u32>>> = const { RefCell::new(None) };
}

/// The bytes of a slice of plain numbers (f64, u64, u32, u8), for the checksum.
fn bytes_of<T: hdf5::H5Type + Copy>(d: &[T]) -> &[u8] {
    // SAFETY: the H5Type numbers stored here have no padding and every bit pattern is a valid u8;
    // the slice lives as long as `d`
    unsafe { std::slice::from_raw_parts(d.as_ptr().cast::<u8>(), std::mem::size_of_val(d)) }
}

/// Record the checksum of item `name` of group `g` (a no-op outside a checkpoint write or read).
fn sum(g: &hdf5::Group, name: &str, bytes: &[u8]) {
    SUMS.with(|s| {
        if let Some(m) = s.borrow_mut().as_mut() {
            let path = format!("{}/{name}", g.name());
            let mut h = crc32fast::Hasher::new();
            h.update(path.as_bytes());
            h.update(bytes);
            m.insert(path, h.finalize());
        }
    });
}

/// Start collecting checksums.
fn sums_begin() {
    SUMS.with(|s| *s.borrow_mut() = Some(BTreeMap::new()));
}

/// Stop collecting; the checksum of everything recorded.
fn sums_end() -> u32 {
    let m = SUMS.with(|s| s.borrow_mut().take()).unwrap_or_default();
    let mut h = crc32fast::Hasher::new();
    for (k, v) in &m {
        h.update(k.as_bytes());
        h.update(&v.to_le_bytes());
    }
    h.finalize()
}

/// The run's bookkeeping saved with the solver state.
#[derive(Debug, Clone, PartialEq)]
pub struct RunState {
    pub timeseries_columns: Vec<String>,
    pub timeseries_rows: Vec<Vec<f64>>,
    pub next_timeseries: f64,
    pub next_frame: f64,
    pub next_checkpoint: f64,
    pub frames_written: u64,
    /// Total energy at t = 0 (J).
    pub initial_energy: f64,
    /// max |E(t) − E(0)|/E(0) so far.
    pub max_abs_energy_error: f64,
    /// Wall seconds spent so far.
    pub wall_seconds: f64,
    /// Smallest time step so far (s; +inf before the first step) and largest density ratio ρ/ρ0
    /// of any particle so far.
    pub min_dt: f64,
    pub max_density_ratio: f64,
    /// Per body: largest distance from the impact axis and height at t = 0 (m).
    pub initial_radius: Vec<f64>,
    pub initial_height: Vec<f64>,
    /// Per body: mass-centre coordinate along the impact axis at t = 0 (m).
    pub initial_centre: Vec<f64>,
    /// Per body: top of the body at the impact axis at t = 0 (m; NaN if no particle near it).
    pub initial_top: Vec<f64>,
}

/// A checkpoint: the scene, the solver state and the run's bookkeeping.
#[derive(Debug, Clone)]
pub struct Checkpoint {
    /// The effective scene (overrides applied), as TOML text.
    pub scene: String,
    /// The scene file it came from (for messages).
    pub scene_file: String,
    /// The files the scene read besides itself, with their checksums when the run started
    /// (`scene::deps`; empty in checkpoints of versions without it).
    pub depends: Vec<crate::scene::deps::Dependency>,
    pub state: SimState,
    pub run: RunState,
}

fn vec3_flat(v: &[Vector3<f64>]) -> Vec<f64> {
    v.iter().flat_map(|x| [x.x, x.y, x.z]).collect()
}

fn mat3_flat(v: &[Matrix3<f64>]) -> Vec<f64> {
    v.iter()
        .flat_map(|m| {
            let mut a = [0.0; 9];
            for r in 0..3 {
                for c in 0..3 {
                    a[3 * r + c] = m[(r, c)];
                }
            }
            a
        })
        .collect()
}

fn put_f64(g: &hdf5::Group, name: &str, data: &[f64], cols: usize) -> Result<()> {
    let rows = data.len().checked_div(cols).unwrap_or(0);
    let ds = if cols == 1 {
        g.new_dataset::<f64>().shape(data.len()).create(name)?
    } else {
        g.new_dataset::<f64>().shape((rows, cols)).create(name)?
    };
    ds.write_raw(data)?;
    sum(g, name, bytes_of(data));
    Ok(())
}

fn put<T: hdf5::H5Type + Copy>(g: &hdf5::Group, name: &str, data: &[T]) -> Result<()> {
    let ds = g.new_dataset::<T>().shape(data.len()).create(name)?;
    ds.write_raw(data)?;
    sum(g, name, bytes_of(data));
    Ok(())
}

fn attr_f64(g: &hdf5::Group, name: &str, v: f64) -> Result<()> {
    g.new_attr::<f64>().create(name)?.write_scalar(&v)?;
    sum(g, name, &v.to_le_bytes());
    Ok(())
}

fn attr_u64(g: &hdf5::Group, name: &str, v: u64) -> Result<()> {
    g.new_attr::<u64>().create(name)?.write_scalar(&v)?;
    sum(g, name, &v.to_le_bytes());
    Ok(())
}

fn get<T: hdf5::H5Type + Copy>(g: &hdf5::Group, name: &str) -> Result<Vec<T>> {
    let v = g
        .dataset(name)
        .with_context(|| format!("dataset `{name}` missing"))?
        .read_raw::<T>()
        .with_context(|| format!("reading dataset `{name}`"))?;
    sum(g, name, bytes_of(&v));
    Ok(v)
}

fn get_vec3(g: &hdf5::Group, name: &str, n: usize) -> Result<Vec<Vector3<f64>>> {
    let f = get::<f64>(g, name)?;
    if f.len() != 3 * n {
        bail!(
            "dataset `{name}` has {} values, expected {}",
            f.len(),
            3 * n
        );
    }
    Ok(f.chunks(3)
        .map(|c| Vector3::new(c[0], c[1], c[2]))
        .collect())
}

fn get_mat3(g: &hdf5::Group, name: &str, n: usize) -> Result<Vec<Matrix3<f64>>> {
    let f = get::<f64>(g, name)?;
    if f.len() != 9 * n {
        bail!(
            "dataset `{name}` has {} values, expected {}",
            f.len(),
            9 * n
        );
    }
    Ok(f.chunks(9).map(Matrix3::from_row_slice).collect())
}

fn get_n<T: hdf5::H5Type + Copy>(g: &hdf5::Group, name: &str, n: usize) -> Result<Vec<T>> {
    let v = get::<T>(g, name)?;
    if v.len() != n {
        bail!("dataset `{name}` has {} values, expected {n}", v.len());
    }
    Ok(v)
}

fn a_f64(g: &hdf5::Group, name: &str) -> Result<f64> {
    let v = g
        .attr(name)
        .with_context(|| format!("attribute `{name}` missing"))?
        .read_scalar::<f64>()?;
    sum(g, name, &v.to_le_bytes());
    Ok(v)
}

fn a_u64(g: &hdf5::Group, name: &str) -> Result<u64> {
    let v = g
        .attr(name)
        .with_context(|| format!("attribute `{name}` missing"))?
        .read_scalar::<u64>()?;
    sum(g, name, &v.to_le_bytes());
    Ok(v)
}

impl Checkpoint {
    /// Write `dir/checkpoint.h5` (through a temporary name).
    pub fn write(&self, dir: &Path) -> Result<()> {
        let path = dir.join("checkpoint.h5");
        let tmp = tmp_name(&path);
        {
            let f =
                hdf5::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
            sums_begin();
            put::<u8>(&f, "scene", self.scene.as_bytes())?;
            put::<u8>(&f, "scene_file", self.scene_file.as_bytes())?;
            let depends = serde_json::to_string(&self.depends)?;
            put::<u8>(&f, "depends_json", depends.as_bytes())?;
            // tools, body force, thermal boundaries (sph::tool::ProcessState) as JSON: floats
            // round-trip exactly
            let process = serde_json::to_string(&self.state.process)?;
            put::<u8>(&f, "process_json", process.as_bytes())?;
            let p = &self.state.particles;
            let g = f.create_group("particles")?;
            put_f64(&g, "x", &vec3_flat(&p.x), 3)?;
            put_f64(&g, "v", &vec3_flat(&p.v), 3)?;
            put_f64(&g, "m", &p.m, 1)?;
            put_f64(&g, "rho", &p.rho, 1)?;
            put_f64(&g, "e", &p.e, 1)?;
            put_f64(&g, "s", &mat3_flat(&p.s), 9)?;
            put_f64(&g, "p", &p.p, 1)?;
            put_f64(&g, "eps_p", &p.eps_p, 1)?;
            put_f64(&g, "eps_p_rate", &p.eps_p_rate, 1)?;
            put_f64(&g, "temp", &p.temp, 1)?;
            put_f64(&g, "w_p", &p.w_p, 1)?;
            put_f64(&g, "q_visc", &p.q_visc, 1)?;
            put::<u32>(&g, "body", &p.body)?;
            put::<u32>(&g, "material", &p.material)?;
            let fixed: Vec<u8> = p.fixed.iter().map(|&b| b as u8).collect();
            put::<u8>(&g, "fixed", &fixed)?;
            put::<u32>(&g, "id", &p.id)?;
            put_f64(&g, "a", &vec3_flat(&p.a), 3)?;
            put_f64(&g, "drho", &p.drho, 1)?;
            put_f64(&g, "de", &p.de, 1)?;
            let dv: Vec<f64> = p.de_visc.iter().flatten().copied().collect();
            put_f64(&g, "de_visc", &dv, 2)?;
            put_f64(&g, "l", &mat3_flat(&p.l), 9)?;
            put_f64(&g, "xsph_dv", &vec3_flat(&p.xsph_dv), 3)?;
            put_f64(&g, "visc_alpha", &p.visc_alpha, 1)?;
            put_f64(&g, "visc_mu_max", &p.visc_mu_max, 1)?;
            put_f64(&g, "t0", &p.t0, 1)?;
            put_f64(&g, "k_contact", &p.k_contact, 1)?;
            put_f64(&g, "dt_approach", &p.dt_approach, 1)?;
            let c = f.create_group("clock")?;
            attr_f64(&c, "time", self.state.time)?;
            attr_u64(&c, "step", self.state.step)?;
            attr_f64(&c, "dt", self.state.dt)?;
            attr_f64(&c, "dt_initial", self.state.dt_initial)?;
            attr_f64(&c, "contact_energy", self.state.contact_energy)?;
            attr_f64(&c, "cohesive_energy", self.state.cohesive_energy)?;
            attr_f64(&c, "contact_damping_heat", self.state.contact_damping_heat)?;
            let cp = &self.state.cohesive_pairs;
            let g = f.create_group("cohesive")?;
            put::<u32>(&g, "id_a", &cp.iter().map(|c| c.id_a).collect::<Vec<_>>())?;
            put::<u32>(&g, "id_b", &cp.iter().map(|c| c.id_b).collect::<Vec<_>>())?;
            put::<u8>(
                &g,
                "mirror",
                &cp.iter().map(|c| c.mirror).collect::<Vec<_>>(),
            )?;
            put::<u8>(
                &g,
                "released",
                &cp.iter().map(|c| c.released as u8).collect::<Vec<_>>(),
            )?;
            put_f64(
                &g,
                "area",
                &cp.iter().map(|c| c.area).collect::<Vec<_>>(),
                1,
            )?;
            put_f64(
                &g,
                "delta_max",
                &cp.iter().map(|c| c.delta_max).collect::<Vec<_>>(),
                1,
            )?;
            let r = f.create_group("run")?;
            let run = &self.run;
            put::<u8>(
                &r,
                "timeseries_columns",
                super::table::record(&run.timeseries_columns).as_bytes(),
            )?;
            let ncol = run.timeseries_columns.len();
            let flat: Vec<f64> = run.timeseries_rows.iter().flatten().copied().collect();
            let ds = r
                .new_dataset::<f64>()
                .shape((run.timeseries_rows.len(), ncol))
                .create("timeseries_rows")?;
            ds.write_raw(&flat[..])?;
            sum(&r, "timeseries_rows", bytes_of(&flat));
            attr_f64(&r, "next_timeseries", run.next_timeseries)?;
            attr_f64(&r, "next_frame", run.next_frame)?;
            attr_f64(&r, "next_checkpoint", run.next_checkpoint)?;
            attr_u64(&r, "frames_written", run.frames_written)?;
            attr_f64(&r, "initial_energy", run.initial_energy)?;
            attr_f64(&r, "max_abs_energy_error", run.max_abs_energy_error)?;
            attr_f64(&r, "min_dt", run.min_dt)?;
            attr_f64(&r, "max_density_ratio", run.max_density_ratio)?;
            attr_f64(&r, "wall_seconds", run.wall_seconds)?;
            put_f64(&r, "initial_radius", &run.initial_radius, 1)?;
            put_f64(&r, "initial_height", &run.initial_height, 1)?;
            put_f64(&r, "initial_centre", &run.initial_centre, 1)?;
            put_f64(&r, "initial_top", &run.initial_top, 1)?;
            let checksum = sums_end();
            f.new_attr::<u32>()
                .create("checksum")?
                .write_scalar(&checksum)?;
            f.flush()?;
        }
        std::fs::rename(&tmp, &path)
            .with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))
    }

    /// Read `dir/checkpoint.h5`.
    pub fn read(dir: &Path) -> Result<Checkpoint> {
        let path = dir.join("checkpoint.h5");
        if !path.exists() {
            bail!(
                "{}: no checkpoint to resume from (a run writes one every \
                 output.checkpoint_interval and at its end)",
                path.display()
            );
        }
        Self::read_file(&path).with_context(|| format!("reading checkpoint {}", path.display()))
    }

    fn read_file(path: &Path) -> Result<Checkpoint> {
        sums_begin();
        let read = Self::read_items(path);
        let got = sums_end();
        let (ck, stored) = read?;
        match stored {
            Some(s) if s == got => Ok(ck),
            Some(_) => bail!(
                "its checksum does not match its content: the file is damaged or was edited \
                 (start the run again)"
            ),
            None => bail!(
                "it has no checksum (written by an older splat, or damaged): start the run again"
            ),
        }
    }

    /// The checkpoint's content and its stored checksum (None when absent), with the checksums
    /// of what was read recorded.
    fn read_items(path: &Path) -> Result<(Checkpoint, Option<u32>)> {
        let f = hdf5::File::open(path)?;
        let stored = f
            .attr("checksum")
            .ok()
            .and_then(|a| a.read_scalar::<u32>().ok());
        let text = |name: &str| -> Result<String> {
            String::from_utf8(get::<u8>(&f, name)?)
                .with_context(|| format!("`{name}` is not UTF-8"))
        };
        let scene = text("scene")?;
        let scene_file = text("scene_file")?;
        let depends = if f.link_exists("depends_json") {
            serde_json::from_str(&text("depends_json")?)
                .context("`depends_json` is not a list of files")?
        } else {
            Vec::new()
        };
        let g = f.group("particles")?;
        let n = get::<f64>(&g, "m")?.len();
        let p = Particles {
            x: get_vec3(&g, "x", n)?,
            v: get_vec3(&g, "v", n)?,
            m: get_n(&g, "m", n)?,
            rho: get_n(&g, "rho", n)?,
            e: get_n(&g, "e", n)?,
            s: get_mat3(&g, "s", n)?,
            p: get_n(&g, "p", n)?,
            eps_p: get_n(&g, "eps_p", n)?,
            eps_p_rate: get_n(&g, "eps_p_rate", n)?,
            temp: get_n(&g, "temp", n)?,
            w_p: get_n(&g, "w_p", n)?,
            q_visc: get_n(&g, "q_visc", n)?,
            body: get_n(&g, "body", n)?,
            material: get_n(&g, "material", n)?,
            fixed: get_n::<u8>(&g, "fixed", n)?
                .into_iter()
                .map(|b| b != 0)
                .collect(),
            id: get_n(&g, "id", n)?,
            a: get_vec3(&g, "a", n)?,
            drho: get_n(&g, "drho", n)?,
            de: get_n(&g, "de", n)?,
            // absent in checkpoints of versions that booked the viscous heat at the step's end
            de_visc: if g.link_exists("de_visc") {
                let f = get_n::<f64>(&g, "de_visc", 2 * n)?;
                f.chunks(2).map(|c| [c[0], c[1]]).collect()
            } else {
                vec![[0.0; 2]; n]
            },
            l: get_mat3(&g, "l", n)?,
            xsph_dv: get_vec3(&g, "xsph_dv", n)?,
            visc_alpha: get_n(&g, "visc_alpha", n)?,
            visc_mu_max: get_n(&g, "visc_mu_max", n)?,
            t0: get_n(&g, "t0", n)?,
            // absent in checkpoints of versions without the contact time-step limit
            k_contact: if g.link_exists("k_contact") {
                get_n(&g, "k_contact", n)?
            } else {
                vec![0.0; n]
            },
            dt_approach: if g.link_exists("dt_approach") {
                get_n(&g, "dt_approach", n)?
            } else {
                vec![f64::INFINITY; n]
            },
        };
        let c = f.group("clock")?;
        let g = f.group("cohesive")?;
        let np = get::<u32>(&g, "id_a")?.len();
        let (ia, ib) = (get_n::<u32>(&g, "id_a", np)?, get_n::<u32>(&g, "id_b", np)?);
        let (mi, rel) = (
            get_n::<u8>(&g, "mirror", np)?,
            get_n::<u8>(&g, "released", np)?,
        );
        let (ar, dm) = (
            get_n::<f64>(&g, "area", np)?,
            get_n::<f64>(&g, "delta_max", np)?,
        );
        let cohesive_pairs = (0..np)
            .map(|k| CohesivePair {
                id_a: ia[k],
                id_b: ib[k],
                mirror: mi[k],
                area: ar[k],
                delta_max: dm[k],
                released: rel[k] != 0,
            })
            .collect();
        let state = SimState {
            particles: p,
            time: a_f64(&c, "time")?,
            step: a_u64(&c, "step")?,
            dt: a_f64(&c, "dt")?,
            dt_initial: a_f64(&c, "dt_initial")?,
            contact_energy: a_f64(&c, "contact_energy")?,
            cohesive_pairs,
            cohesive_energy: a_f64(&c, "cohesive_energy")?,
            contact_damping_heat: if c.attr("contact_damping_heat").is_ok() {
                a_f64(&c, "contact_damping_heat")?
            } else {
                0.0
            },
            process: if f.link_exists("process_json") {
                serde_json::from_str(&text("process_json")?)
                    .context("`process_json` is not a process state")?
            } else {
                Default::default()
            },
        };
        let r = f.group("run")?;
        let cols = String::from_utf8(get::<u8>(&r, "timeseries_columns")?)?;
        let columns = super::table::fields(&cols)?;
        let flat = get::<f64>(&r, "timeseries_rows")?;
        let rows = if columns.is_empty() {
            Vec::new()
        } else {
            flat.chunks(columns.len()).map(|c| c.to_vec()).collect()
        };
        let run = RunState {
            timeseries_columns: columns,
            timeseries_rows: rows,
            next_timeseries: a_f64(&r, "next_timeseries")?,
            next_frame: a_f64(&r, "next_frame")?,
            next_checkpoint: a_f64(&r, "next_checkpoint")?,
            frames_written: a_u64(&r, "frames_written")?,
            initial_energy: a_f64(&r, "initial_energy")?,
            max_abs_energy_error: a_f64(&r, "max_abs_energy_error")?,
            min_dt: a_f64(&r, "min_dt")?,
            max_density_ratio: a_f64(&r, "max_density_ratio")?,
            wall_seconds: a_f64(&r, "wall_seconds")?,
            initial_radius: get::<f64>(&r, "initial_radius")?,
            initial_height: get::<f64>(&r, "initial_height")?,
            initial_centre: get::<f64>(&r, "initial_centre")?,
            initial_top: get::<f64>(&r, "initial_top")?,
        };
        Ok((
            Checkpoint {
                scene,
                scene_file,
                depends,
                state,
                run,
            },
            stored,
        ))
    }
}
