//! `[output]`: how often fields, time-series rows and checkpoints are written, which fields, and
//! whether figures are drawn. Keys: `cases/README.md` ("`[output]`").

use crate::scene::reader::{Res, Table};
use crate::scene::units::Kind;

/// What to write and how often.
#[derive(Debug, Clone)]
pub struct OutputSpec {
    /// Simulated time between field frames (s).
    pub interval: f64,
    /// Simulated time between time-series rows (s).
    pub timeseries_interval: f64,
    /// Simulated time between checkpoints (s).
    pub checkpoint_interval: f64,
    /// Per-particle fields written to `fields.h5`.
    pub fields: Vec<String>,
    /// Whether to draw `figures/`.
    pub figures: bool,
}

/// Fields that `[output] fields` may list.
pub const OUTPUT_FIELDS: &[&str] = crate::output::fields::FIELD_NAMES;

/// The optional `[output]` table of `root`; defaults from `end_time` (s).
pub(super) fn read(root: &Table, end_time: f64) -> Res<OutputSpec> {
    match root.opt_table("output")? {
        Some(o) => read_output(&o, end_time),
        None => Ok(default_output(end_time)),
    }
}

/// Frames every end_time/20, time-series rows every end_time/400, checkpoints every end_time/4;
/// all fields but `mass`, `internal_energy` and `material`; figures.
fn default_output(end_time: f64) -> OutputSpec {
    OutputSpec {
        interval: end_time / 20.0,
        timeseries_interval: end_time / 400.0,
        checkpoint_interval: end_time / 4.0,
        fields: [
            "velocity",
            "density",
            "pressure",
            "von_mises",
            "plastic_strain",
            "temperature",
            "body",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        figures: true,
    }
}

/// Most field frames, time-series rows and checkpoints a run may write (end_time / interval).
pub const MAX_FRAMES: f64 = 1e4;
pub const MAX_TIMESERIES_ROWS: f64 = 1e6;
pub const MAX_CHECKPOINTS: f64 = 1e4;

fn read_output(o: &Table, end_time: f64) -> Res<OutputSpec> {
    o.allow(&[
        "interval",
        "timeseries_interval",
        "checkpoint_interval",
        "fields",
        "figures",
    ])?;
    let mut d = default_output(end_time);
    // each interval bounds how many outputs the run writes: refuse one that would write more
    // than the bound (a field frame holds every particle; a checkpoint rewrites the state)
    let bounded = |key: &str, max: f64| -> Res<Option<f64>> {
        match o.opt_positive(key, Kind::Time)? {
            Some(x) if end_time / x > max => Err(o.err(
                key,
                format!(
                    "{x:.4e} s over solver.end_time = {end_time:.4e} s would write {:.3e} \
                     outputs; expected at most {max:e} (an interval of at least {:.4e} s)",
                    end_time / x,
                    end_time / max
                ),
            )),
            other => Ok(other),
        }
    };
    if let Some(x) = bounded("interval", MAX_FRAMES)? {
        d.interval = x;
    }
    if let Some(x) = bounded("timeseries_interval", MAX_TIMESERIES_ROWS)? {
        d.timeseries_interval = x;
    }
    if let Some(x) = bounded("checkpoint_interval", MAX_CHECKPOINTS)? {
        d.checkpoint_interval = x;
    }
    if let Some(f) = o.opt_str_list("fields", Some(OUTPUT_FIELDS))? {
        d.fields = f;
    }
    if let Some(b) = o.opt_bool("figures")? {
        d.figures = b;
    }
    Ok(d)
}
