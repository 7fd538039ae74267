//! `probes.csv`: the history of every `[probe.NAME]` of an SPH scene (see `sph::probe` for the
//! interpolation and its Shepard normalisation). One row per probe per sample; a probe is sampled
//! at the first step and then whenever its interval (default: the time-series interval) has
//! elapsed, and at the end of the run. Columns:
//!
//! `time_s, step, probe, points, x_m, y_m, z_m, vx_m_s, vy_m_s, vz_m_s, temperature_K,
//! pressure_Pa, strain_rate_1_s, L_xx_1_s, L_xy_1_s, L_xz_1_s, L_yx_1_s, L_yy_1_s, L_yz_1_s,
//! L_zx_1_s, L_zy_1_s, L_zz_1_s, neighbours, kernel_sum, scheme`
//!
//! For a patch the values are the mean over its points that have particles within 2h (`points`
//! counts them; the strain rate is that of the mean velocity gradient); a probe with no particle
//! near any point gets `points = 0` and NaN values. `L_ab` = ∂v_a/∂x_b; `scheme` is `shepard` or
//! `linear`. Numbers are printed in the shortest form that reads back to the same float64.
//!
//! The probes' state (Lagrangian attachments, next sample times, rows so far) is saved beside the
//! checkpoint in `probes_state.json`, so a resumed run continues the same history.

use super::write_atomic;
use crate::scene::sph::probe::ProbeEntry;
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use sph::kernel::Kernel;
use sph::probe::{Interpolation, Probe, ProbeValue};
use sph::{Simulation, SolverConfig};
use std::path::Path;

/// Header of `probes.csv`.
pub const COLUMNS: [&str; 25] = [
    "time_s",
    "step",
    "probe",
    "points",
    "x_m",
    "y_m",
    "z_m",
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
    "temperature_K",
    "pressure_Pa",
    "strain_rate_1_s",
    "L_xx_1_s",
    "L_xy_1_s",
    "L_xz_1_s",
    "L_yx_1_s",
    "L_yy_1_s",
    "L_yz_1_s",
    "L_zx_1_s",
    "L_zy_1_s",
    "L_zz_1_s",
    "neighbours",
    "kernel_sum",
    "scheme",
];

/// State file name.
pub const STATE_FILE: &str = "probes_state.json";

/// The probes of a run and their rows.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ProbeRecorder {
    probes: Vec<Probe>,
    /// Sampling interval (s) and next sample time (s) of each probe.
    interval: Vec<f64>,
    next: Vec<f64>,
    /// Step of the last row of each probe (no duplicate rows for one step).
    last_step: Vec<Option<u64>>,
    rows: Vec<String>,
}

impl ProbeRecorder {
    /// Recorder for the scene's probes (`None` without probes); `ts_interval` (s) is the default
    /// interval.
    pub fn new(entries: &[ProbeEntry], ts_interval: f64) -> Option<ProbeRecorder> {
        if entries.is_empty() {
            return None;
        }
        Some(ProbeRecorder {
            probes: entries.iter().map(|e| Probe::new(e.spec.clone())).collect(),
            interval: entries
                .iter()
                .map(|e| e.interval.unwrap_or(ts_interval))
                .collect(),
            next: vec![0.0; entries.len()],
            last_step: vec![None; entries.len()],
            rows: Vec::new(),
        })
    }

    /// Continue from the state saved in `dir` (by [`ProbeRecorder::write`] at the checkpoint);
    /// rows after `time` (s) are dropped. Without probes in the scene, `None`.
    pub fn resume(
        dir: &Path,
        entries: &[ProbeEntry],
        ts_interval: f64,
        time: f64,
    ) -> Result<Option<ProbeRecorder>> {
        if entries.is_empty() {
            return Ok(None);
        }
        let path = dir.join(STATE_FILE);
        let Ok(text) = std::fs::read_to_string(&path) else {
            // a checkpoint from before the probes were added: start their history now
            return Ok(ProbeRecorder::new(entries, ts_interval));
        };
        let mut r: ProbeRecorder = serde_json::from_str(&text)
            .with_context(|| format!("{}: not a probe state file", path.display()))?;
        let same = r.probes.len() == entries.len()
            && r.probes.iter().zip(entries).all(|(p, e)| p.spec == e.spec);
        if !same {
            anyhow::bail!(
                "{}: the saved probes differ from the scene's [probe] tables",
                path.display()
            );
        }
        // the first field of a row is its time
        r.rows.retain(|row| {
            super::table::fields(row)
                .ok()
                .and_then(|f| f.first().and_then(|t| t.parse::<f64>().ok()))
                .is_some_and(|t| t <= time)
        });
        Ok(Some(r))
    }

    /// Sample the probes that are due (all of them when `force`).
    pub fn sample(&mut self, sim: &Simulation, force: bool) {
        let cfg: &SolverConfig = sim.config();
        let kernel = Kernel::new(cfg.kernel, cfg.dim, cfg.h);
        let t = sim.time();
        for k in 0..self.probes.len() {
            if !(force || t >= self.next[k]) || self.last_step[k] == Some(sim.step_count()) {
                continue;
            }
            let s = self.probes[k].sample(sim.particles(), &kernel, cfg.dim, &cfg.symmetry);
            let have = s.points.iter().flatten().count();
            let name = &self.probes[k].spec.name;
            let scheme = match self.probes[k].spec.interpolation {
                Interpolation::Shepard => "shepard",
                Interpolation::Linear => "linear",
            };
            self.rows.push(row(
                t,
                sim.step_count(),
                name,
                have,
                s.mean.as_ref(),
                scheme,
            ));
            self.last_step[k] = Some(sim.step_count());
            self.next[k] = super::schedule::next_after(self.next[k], t, self.interval[k]);
        }
    }

    /// Write `probes.csv` and the state file into `dir`.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let mut s =
            String::with_capacity(64 + self.rows.iter().map(|r| r.len() + 1).sum::<usize>());
        s.push_str(&super::table::record(&COLUMNS));
        s.push('\n');
        for r in &self.rows {
            s.push_str(r);
            s.push('\n');
        }
        write_atomic(&dir.join("probes.csv"), s.as_bytes())?;
        write_atomic(
            &dir.join(STATE_FILE),
            serde_json::to_string(self)
                .context("serialising the probe state")?
                .as_bytes(),
        )
    }
}

fn row(t: f64, step: u64, name: &str, have: usize, v: Option<&ProbeValue>, scheme: &str) -> String {
    let mut f = vec![
        format!("{t:?}"),
        step.to_string(),
        name.to_string(),
        have.to_string(),
    ];
    match v {
        Some(v) => {
            f.extend(
                v.position
                    .iter()
                    .chain(v.velocity.iter())
                    .map(|x| format!("{x:?}")),
            );
            f.extend([v.temperature, v.pressure, v.strain_rate].map(|x| format!("{x:?}")));
            for a in 0..3 {
                for b in 0..3 {
                    f.push(format!("{:?}", v.velocity_gradient[(a, b)]));
                }
            }
            f.extend([
                v.neighbours.to_string(),
                format!("{:?}", v.kernel_sum),
                scheme.to_string(),
            ]);
        }
        None => {
            f.extend((0..18).map(|_| "NaN".to_string()));
            f.extend(["0".to_string(), "0.0".to_string(), scheme.to_string()]);
        }
    }
    super::table::record(&f)
}
