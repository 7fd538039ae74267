//! Studies over many runs of one scene: `sweep`, `stress`, `convergence` and `critical-velocity`,
//! with the variant runner and the figures they share, and here the scaffolding every study has:
//! the scene with its fixed overrides, the output folder, running the variants and writing the
//! JSON, CSV, Markdown and PNG results.
pub mod convergence;
pub mod critical_velocity;
pub mod plot;
pub mod richardson;
pub mod stress;
pub mod sweep;
pub mod variants;

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use variants::{effective_table, RunRecord, Runner, RunnerArgs, Variant};

/// A study of one scene: its text, the table with the overrides every variant gets, the scene's
/// name and the output folder.
pub struct Study {
    /// The command, for messages ("sweep", "stress", ...).
    pub command: &'static str,
    pub scene: PathBuf,
    /// The scene's path as messages show it.
    pub label: String,
    pub text: String,
    /// The scene table with the fixed overrides applied.
    pub base: toml::Table,
    /// The scene's `name` ("scene" when it has none).
    pub name: String,
    /// `--out`, default `out/<command>-<name>`.
    pub out: PathBuf,
}

impl Study {
    /// Read `scene`, apply `fixed`, and settle the output folder (`out`, or the default).
    pub fn open(
        command: &'static str,
        scene: &Path,
        fixed: &[String],
        out: Option<&Path>,
    ) -> Result<Study> {
        let label = scene.display().to_string();
        let text = std::fs::read_to_string(scene).with_context(|| format!("reading {label}"))?;
        let base = effective_table(&label, &text, fixed)?;
        let name = base
            .get("name")
            .and_then(|n| n.as_str())
            .unwrap_or("scene")
            .to_string();
        let out = out
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("out").join(format!("{command}-{name}")));
        Ok(Study {
            command,
            scene: scene.to_path_buf(),
            label,
            text,
            base,
            name,
            out,
        })
    }

    /// The scene table with `overrides` applied (instead of the fixed ones).
    pub fn table(&self, overrides: &[String]) -> Result<toml::Table> {
        effective_table(&self.label, &self.text, overrides)
    }

    /// The variant runner for up to `max_parallel` variants at once.
    pub fn runner(&self, a: &RunnerArgs, max_parallel: usize) -> Result<Runner> {
        Runner::new(&self.scene, &self.out, a, max_parallel)
    }

    /// Say what will run (`what`, e.g. "3 runs of ...") and run the variants (checked before
    /// with [`Runner::check`]).
    pub fn run(&self, runner: &Runner, vars: &[Variant], what: &str) -> Result<Vec<RunRecord>> {
        eprintln!(
            "splat {}: {what}; output in {}",
            self.command,
            self.out.display()
        );
        runner.run(vars)
    }

    /// Write `file` in the output folder: text.
    pub fn write_text(&self, file: &str, text: &str) -> Result<()> {
        crate::output::write_atomic(&self.out.join(file), text.as_bytes())
    }

    /// Write `file` in the output folder: pretty JSON.
    pub fn write_json(&self, file: &str, v: &serde_json::Value) -> Result<()> {
        self.write_text(file, &(serde_json::to_string_pretty(v)? + "\n"))
    }

    /// Write `file` in the output folder: a CSV table.
    pub fn write_csv<H: AsRef<[u8]>, S: AsRef<[u8]>>(
        &self,
        file: &str,
        header: &[H],
        rows: &[Vec<S>],
    ) -> Result<()> {
        self.write_text(file, &crate::output::table::text(header, rows))
    }

    /// Draw `file` in the output folder; a figure that fails is reported, not fatal.
    pub fn figure(&self, file: &str, draw: impl FnOnce(&Path) -> Result<()>) {
        if let Err(e) = draw(&self.out.join(file)) {
            eprintln!("splat {}: figure not drawn: {e:#}", self.command);
        }
    }
}

/// CSV text of an optional number (empty when absent or not finite).
pub fn csv_num(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x}"),
        _ => String::new(),
    }
}
