//! Friction-stir outputs: extra `timeseries.csv` columns for tools, external energy and the
//! KE/IE ratio, `tracers.csv` (tracer particles over time), the `process` object of
//! `summary.json` with the KE/IE warning, and the figures of tool force and tracer temperature.
//!
//! Columns added to `timeseries.csv` when a scene has tools, conduction, a body force, scaling or
//! tracers (after all other columns): `process_time_s` (S × time with process-time scaling S),
//! `external_J` (energy delivered from outside: tool work and frictional heat, body-force work,
//! boundary heat; `total_J` already subtracts it), `ke_peak_ie_ratio` (kinetic energy over the
//! largest internal energy so far, the FSSW SPH paper's Fig. 5 measure), then per tool `<tool>_force_x_N`,
//! `_force_y_N`, `_force_z_N` (reaction force on the tool), `_torque_x_N_m`, `_torque_y_N_m`,
//! `_torque_z_N_m` (about its current axis point), `_plunge_depth_m`, `_contacts`,
//! `_friction_power_W`, `_heat_power_W` (frictional heat into the workpiece).
//!
//! `tracers.csv`: `time_s`, `process_time_s`, then per tracer `<name>_id`, `<name>_x_m`,
//! `<name>_y_m`, `<name>_z_m`, `<name>_temperature_K`, `<name>_plastic_strain`, one row per
//! time-series sample. Tracers are the particles nearest to the given points at t = 0 (their
//! positions over time are the material-flow paths).

use super::figures;
use super::timeseries::{self, Column, TimeSeries};
use super::write_atomic;
use crate::scene::sph::tracer::resolve_tracers;
use crate::scene::sph::SphScene;
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use sph::tool::ToolReport;
use sph::Simulation;
use std::collections::BTreeMap;
use std::path::Path;

/// Whether a scene uses any friction-stir feature (then the extra columns are written).
pub fn active(sc: &SphScene) -> bool {
    let c = &sc.config;
    !c.tools.is_empty()
        || c.thermal.is_some()
        || c.gravity.is_some()
        || !c.non_reflecting.is_empty()
        || !sc.process.tracers.is_empty()
        || sc.process.mass_scaling != 1.0
        || sc.process.time_scaling != 1.0
}

/// What a sample gives the process columns.
pub struct ProcessSample<'a> {
    /// Simulated time (s) and the process-time scaling S.
    pub time: f64,
    pub time_scaling: f64,
    pub energies: &'a sph::Energies,
    /// The largest internal energy so far (J).
    pub peak_internal: f64,
}

/// A process column of the whole system.
pub type ProcessColumn = Column<fn(&ProcessSample) -> f64>;
/// A column per tool (`<tool>_<name>`), from the tool's report.
pub type ToolColumn = Column<fn(&ToolReport) -> f64>;

/// S × time.
pub const PROCESS_TIME: ProcessColumn = Column {
    name: "process_time_s",
    unit: "s",
    value: |s| s.time_scaling * s.time,
};
/// Energy delivered from outside (`total_J` already subtracts it).
pub const EXTERNAL: ProcessColumn = Column {
    name: "external_J",
    unit: "J",
    value: |s| s.energies.external,
};
/// Kinetic energy over the largest internal energy so far (NaN before any).
pub const KE_PEAK_IE_RATIO: ProcessColumn = Column {
    name: "ke_peak_ie_ratio",
    unit: "",
    value: |s| {
        if s.peak_internal > 0.0 {
            s.energies.kinetic / s.peak_internal
        } else {
            f64::NAN
        }
    },
};

/// The process columns of the whole system, in file order.
pub const PROCESS_COLUMNS: [ProcessColumn; 3] = [PROCESS_TIME, EXTERNAL, KE_PEAK_IE_RATIO];

pub const FORCE_X: ToolColumn = Column {
    name: "force_x_N",
    unit: "N",
    value: |r| r.force[0],
};
pub const FORCE_Y: ToolColumn = Column {
    name: "force_y_N",
    unit: "N",
    value: |r| r.force[1],
};
/// Reaction force on the tool along z.
pub const FORCE_Z: ToolColumn = Column {
    name: "force_z_N",
    unit: "N",
    value: |r| r.force[2],
};
pub const TORQUE_X: ToolColumn = Column {
    name: "torque_x_N_m",
    unit: "N m",
    value: |r| r.torque[0],
};
pub const TORQUE_Y: ToolColumn = Column {
    name: "torque_y_N_m",
    unit: "N m",
    value: |r| r.torque[1],
};
/// Torque about z through the tool's current axis point.
pub const TORQUE_Z: ToolColumn = Column {
    name: "torque_z_N_m",
    unit: "N m",
    value: |r| r.torque[2],
};
pub const PLUNGE_DEPTH: ToolColumn = Column {
    name: "plunge_depth_m",
    unit: "m",
    value: |r| r.plunge_depth,
};
/// Particles in contact with the tool.
pub const CONTACTS: ToolColumn = Column {
    name: "contacts",
    unit: "",
    value: |r| r.contacts as f64,
};
pub const FRICTION_POWER: ToolColumn = Column {
    name: "friction_power_W",
    unit: "W",
    value: |r| r.friction_power,
};
/// Frictional heat into the workpiece.
pub const HEAT_POWER: ToolColumn = Column {
    name: "heat_power_W",
    unit: "W",
    value: |r| r.heat_power,
};

/// The per-tool columns, in file order.
pub const TOOL_COLUMNS: [ToolColumn; 10] = [
    FORCE_X,
    FORCE_Y,
    FORCE_Z,
    TORQUE_X,
    TORQUE_Y,
    TORQUE_Z,
    PLUNGE_DEPTH,
    CONTACTS,
    FRICTION_POWER,
    HEAT_POWER,
];

/// A column of `tracers.csv` per tracer (`<tracer>_<name>`): the value of particle `k` (index in
/// the current order) whose id is `id`.
pub type TracerColumn = Column<fn(&sph::Particles, usize, u32) -> f64>;

pub const TRACER_ID: TracerColumn = Column {
    name: "id",
    unit: "",
    value: |_, _, id| id as f64,
};
pub const TRACER_X: TracerColumn = Column {
    name: "x_m",
    unit: "m",
    value: |p, k, _| p.x[k].x,
};
pub const TRACER_Y: TracerColumn = Column {
    name: "y_m",
    unit: "m",
    value: |p, k, _| p.x[k].y,
};
pub const TRACER_Z: TracerColumn = Column {
    name: "z_m",
    unit: "m",
    value: |p, k, _| p.x[k].z,
};
pub const TRACER_TEMPERATURE: TracerColumn = Column {
    name: "temperature_K",
    unit: "K",
    value: |p, k, _| p.temp[k],
};
pub const TRACER_PLASTIC_STRAIN: TracerColumn = Column {
    name: "plastic_strain",
    unit: "",
    value: |p, k, _| p.eps_p[k],
};

/// Positions of `time_s` and `process_time_s` in `tracers.csv` (the first two columns).
const TRACER_TIME: usize = 0;
const TRACER_PROCESS_TIME: usize = 1;

/// The per-tracer columns of `tracers.csv` (after `time_s`, `process_time_s`), in file order.
pub const TRACER_COLUMNS: [TracerColumn; 6] = [
    TRACER_ID,
    TRACER_X,
    TRACER_Y,
    TRACER_Z,
    TRACER_TEMPERATURE,
    TRACER_PLASTIC_STRAIN,
];

/// The extra time-series columns (empty for a scene without friction-stir features).
pub fn columns(sc: &SphScene) -> Vec<String> {
    if !active(sc) {
        return Vec::new();
    }
    let mut c: Vec<String> = PROCESS_COLUMNS.iter().map(|c| c.name.to_string()).collect();
    for t in &sc.config.tools {
        c.extend(TOOL_COLUMNS.iter().map(|q| q.of(&t.name)));
    }
    c
}

/// Tracer recorder and the running peak of the internal energy.
pub struct ProcessRecorder {
    active: bool,
    time_scaling: f64,
    names: Vec<String>,
    /// Particle id of each tracer (None: its body has no particle).
    ids: Vec<Option<u32>>,
    rows: Vec<Vec<f64>>,
    peak_ie: f64,
    next: f64,
    interval: f64,
}

impl ProcessRecorder {
    /// A recorder for `sc`; `x`, `body` are the particles at t = 0 in id order (as built).
    pub fn new(sc: &SphScene, x: &[nalgebra::Vector3<f64>], body: &[u32]) -> Self {
        let ids = resolve_tracers(&sc.process.tracers, x, body)
            .into_iter()
            .map(|o| o.map(|i| i as u32))
            .collect();
        ProcessRecorder {
            active: active(sc),
            time_scaling: sc.process.time_scaling,
            names: sc.process.tracers.iter().map(|t| t.name.clone()).collect(),
            ids,
            rows: Vec::new(),
            peak_ie: 0.0,
            next: 0.0,
            interval: sc.output.timeseries_interval,
        }
    }

    /// Continue after a resume: the peak internal energy from the time series so far, the tracer
    /// rows of `dir/tracers.csv` up to time `t`.
    pub fn resume(mut self, dir: &Path, ts: &TimeSeries, t: f64) -> Result<Self> {
        if let Some(ie) = ts.series(&timeseries::INTERNAL) {
            self.peak_ie = ie.into_iter().fold(0.0, f64::max);
        }
        let path = dir.join("tracers.csv");
        if !self.names.is_empty() && path.exists() {
            let text = std::fs::read_to_string(&path)
                .with_context(|| format!("reading {}", path.display()))?;
            let (_, lines) =
                super::table::read(&text).with_context(|| format!("parsing {}", path.display()))?;
            for line in &lines {
                let r: Vec<f64> = line
                    .iter()
                    .map(|x| x.parse::<f64>())
                    .collect::<Result<_, _>>()
                    .with_context(|| format!("parsing {}", path.display()))?;
                if r[TRACER_TIME] <= t {
                    self.rows.push(r);
                }
            }
            self.next = super::schedule::next_after(self.next, t, self.interval);
        }
        Ok(self)
    }

    /// The extra time-series values (same order as [`columns`]); also updates the peak IE.
    pub fn row(&mut self, sim: &Simulation) -> Vec<f64> {
        if !self.active {
            return Vec::new();
        }
        let e = sim.energies();
        self.peak_ie = self.peak_ie.max(e.internal);
        let sample = ProcessSample {
            time: sim.time(),
            time_scaling: self.time_scaling,
            energies: &e,
            peak_internal: self.peak_ie,
        };
        let mut r: Vec<f64> = PROCESS_COLUMNS.iter().map(|c| (c.value)(&sample)).collect();
        for rep in sim.tool_reports() {
            r.extend(TOOL_COLUMNS.iter().map(|c| (c.value)(rep)));
        }
        r
    }

    /// The values of column `c` of tracer `k` over the recorded rows.
    fn tracer_series(&self, k: usize, c: &TracerColumn) -> Vec<f64> {
        let q = TRACER_COLUMNS
            .iter()
            .position(|x| x.name == c.name)
            .expect("a tracer column");
        let i = 2 + TRACER_COLUMNS.len() * k + q;
        self.rows.iter().map(|r| r[i]).collect()
    }

    /// Record the tracers if due (or if `force`).
    pub fn sample(&mut self, sim: &Simulation, force: bool) {
        if self.names.is_empty() {
            return;
        }
        let t = sim.time();
        if !force && t < self.next {
            return;
        }
        if self.rows.last().is_some_and(|r| r[TRACER_TIME] == t) {
            return;
        }
        self.next = super::schedule::next_after(self.next, t, self.interval);
        let p = sim.particles();
        let mut at = vec![usize::MAX; p.len()];
        for (k, &id) in p.id.iter().enumerate() {
            at[id as usize] = k;
        }
        let mut row = vec![t, self.time_scaling * t];
        for id in &self.ids {
            match id {
                Some(id) => {
                    let k = at[*id as usize];
                    row.extend(TRACER_COLUMNS.iter().map(|c| (c.value)(p, k, *id)));
                }
                None => row.extend([f64::NAN; TRACER_COLUMNS.len()]),
            }
        }
        self.rows.push(row);
    }

    /// Write `dir/tracers.csv` (nothing without tracers).
    pub fn write(&self, dir: &Path) -> Result<()> {
        if self.names.is_empty() {
            return Ok(());
        }
        let mut header = vec!["time_s".to_string(), "process_time_s".to_string()];
        for n in &self.names {
            header.extend(TRACER_COLUMNS.iter().map(|q| q.of(n)));
        }
        let mut w = super::table::Writer::new();
        w.row(&header);
        for r in &self.rows {
            w.row(r.iter().map(|v| format!("{v:e}")));
        }
        write_atomic(&dir.join("tracers.csv"), w.finish().as_bytes())
    }

    /// The `process` object of summary.json from the finished time series.
    pub fn summary(&self, sc: &SphScene, ts: &TimeSeries) -> Option<ProcessSummary> {
        if !self.active {
            return None;
        }
        let max_of = |v: Option<Vec<f64>>| {
            v.map(|v| v.into_iter().filter(|x| x.is_finite()).fold(0.0, f64::max))
        };
        let ke_ie = max_of(ts.series(&timeseries::KE_IE_RATIO));
        let ke_peak = max_of(ts.series(&KE_PEAK_IE_RATIO));
        let limit = sc.process.ke_ie_limit;
        let worst = ke_peak.unwrap_or(0.0);
        let warning = (worst > limit).then(|| {
            format!(
                "the kinetic energy reached {:.1} % of the peak internal energy (limit {:.0} %, \
                 the FSSW SPH paper): inertia from mass scaling ({}) or process-time scaling ({}) may spoil \
                 forces and temperatures",
                100.0 * worst,
                100.0 * limit,
                sc.process.mass_scaling,
                sc.process.time_scaling
            )
        });
        let mut tools = BTreeMap::new();
        for t in &sc.config.tools {
            let series = |c: &ToolColumn| ts.body_series(c, &t.name).unwrap_or_default();
            let f = series(&FORCE_Z);
            let tq = series(&TORQUE_Z);
            let n = f.len();
            // mean over the last 10 % of the samples (at least one): the end-of-plunge load
            let tail = (n / 10).max(1).min(n);
            let mean_tail = |v: &[f64]| {
                if v.is_empty() {
                    0.0
                } else {
                    v[n - tail..].iter().sum::<f64>() / tail as f64
                }
            };
            tools.insert(
                t.name.clone(),
                ToolSummary {
                    peak_force_z_n: f.iter().fold(0.0f64, |m, x| m.max(x.abs())),
                    final_force_z_n: mean_tail(&f),
                    final_torque_z_n_m: mean_tail(&tq),
                    plunge_depth_m: series(&PLUNGE_DEPTH).last().copied().unwrap_or(0.0),
                },
            );
        }
        let mut tracers = BTreeMap::new();
        for (k, name) in self.names.iter().enumerate() {
            let temps = self.tracer_series(k, &TRACER_TEMPERATURE);
            tracers.insert(
                name.clone(),
                TracerSummary {
                    id: self.ids[k],
                    initial_temperature_k: temps.first().copied().unwrap_or(f64::NAN),
                    final_temperature_k: temps.last().copied().unwrap_or(f64::NAN),
                    max_temperature_k: temps.iter().copied().fold(f64::NAN, f64::max),
                    final_plastic_strain: self
                        .tracer_series(k, &TRACER_PLASTIC_STRAIN)
                        .last()
                        .copied()
                        .unwrap_or(f64::NAN),
                },
            );
        }
        Some(ProcessSummary {
            mass_scaling: sc.process.mass_scaling,
            time_scaling: sc.process.time_scaling,
            process_time_s: sc.process.time_scaling * ts.last(&timeseries::TIME).unwrap_or(0.0),
            max_ke_ie_ratio: ke_ie,
            max_ke_peak_ie_ratio: ke_peak,
            ke_ie_limit: limit,
            warning,
            tools,
            tracers,
        })
    }
}

/// Print the process part of a summary (tool loads, tracers, KE/IE).
pub fn print(s: &super::summary::Summary) {
    let Some(p) = &s.process else {
        return;
    };
    println!(
        "  process: time {:.4} s (time scaling {}, mass scaling {}), max KE/peak IE {:.2} %",
        p.process_time_s,
        p.time_scaling,
        p.mass_scaling,
        100.0 * p.max_ke_peak_ie_ratio.unwrap_or(0.0)
    );
    for (name, t) in &p.tools {
        println!(
            "  tool {name}: plunge {:.3} mm, reaction force z {:.1} N at the end (peak {:.1} N), torque z {:.3} N m",
            t.plunge_depth_m * 1e3,
            t.final_force_z_n,
            t.peak_force_z_n,
            t.final_torque_z_n_m
        );
    }
    for (name, t) in &p.tracers {
        println!(
            "  tracer {name}: temperature {:.1} K -> {:.1} K (max {:.1} K), plastic strain {:.3}",
            t.initial_temperature_k,
            t.final_temperature_k,
            t.max_temperature_k,
            t.final_plastic_strain
        );
    }
}

/// Load on a tool.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ToolSummary {
    /// Largest |reaction force along z| over the samples (N).
    pub peak_force_z_n: f64,
    /// Mean reaction force along z over the last 10 % of the samples (N).
    pub final_force_z_n: f64,
    /// Mean torque about z over the last 10 % of the samples (N m).
    pub final_torque_z_n_m: f64,
    /// Plunge distance at the end (m).
    pub plunge_depth_m: f64,
}

/// A tracer particle's temperature history in brief.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TracerSummary {
    pub id: Option<u32>,
    pub initial_temperature_k: f64,
    pub final_temperature_k: f64,
    pub max_temperature_k: f64,
    pub final_plastic_strain: f64,
}

/// The `process` object of summary.json.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ProcessSummary {
    pub mass_scaling: f64,
    pub time_scaling: f64,
    /// Process time reached (s): S × simulated time.
    pub process_time_s: f64,
    /// Largest kinetic/internal energy ratio over the samples.
    pub max_ke_ie_ratio: Option<f64>,
    /// Largest kinetic energy over the peak internal energy so far (the FSSW SPH paper's measure).
    pub max_ke_peak_ie_ratio: Option<f64>,
    /// The limit of the warning (0.1).
    pub ke_ie_limit: f64,
    /// Set when `max_ke_peak_ie_ratio` exceeds the limit.
    pub warning: Option<String>,
    pub tools: BTreeMap<String, ToolSummary>,
    pub tracers: BTreeMap<String, TracerSummary>,
}

/// Figures: reaction force (and plunge depth) of each tool, tracer temperatures, KE/IE ratio.
pub fn draw(dir: &Path, sc: &SphScene, ts: &TimeSeries, rec: &ProcessRecorder) -> Result<()> {
    if !rec.active {
        return Ok(());
    }
    let fd = dir.join("figures");
    std::fs::create_dir_all(&fd)?;
    let Some(t) = ts.series(&PROCESS_TIME) else {
        return Ok(());
    };
    for tool in &sc.config.tools {
        let mut series = Vec::new();
        for (q, label) in [(FORCE_X, "F_x"), (FORCE_Y, "F_y"), (FORCE_Z, "F_z")] {
            if let Some(v) = ts.body_series(&q, &tool.name) {
                series.push((label, v.iter().map(|x| x * 1e-3).collect()));
            }
        }
        figures::history(
            &fd.join(format!("tool_force_{}.png", tool.name)),
            &t,
            &series,
            &format!("{}: reaction force on tool {}", sc.name, tool.name),
            &format!("force (k{})", FORCE_Z.unit),
        )?;
    }
    if let Some(v) = ts.series(&KE_PEAK_IE_RATIO) {
        figures::history(
            &fd.join("ke_ie_ratio.png"),
            &t,
            &[("KE / peak IE", v.iter().map(|x| 100.0 * x).collect())],
            &format!("{}: kinetic over peak internal energy", sc.name),
            "KE/IE (%)",
        )?;
    }
    if !rec.names.is_empty() {
        let tt: Vec<f64> = rec.rows.iter().map(|r| r[TRACER_PROCESS_TIME]).collect();
        let series: Vec<(&str, Vec<f64>)> = rec
            .names
            .iter()
            .enumerate()
            .map(|(k, n)| (n.as_str(), rec.tracer_series(k, &TRACER_TEMPERATURE)))
            .collect();
        figures::history(
            &fd.join("tracer_temperature.png"),
            &tt,
            &series,
            &format!("{}: temperature at the tracers", sc.name),
            &format!("temperature ({})", TRACER_TEMPERATURE.unit),
        )?;
    }
    Ok(())
}
