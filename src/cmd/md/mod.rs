//! `splat md ...`: molecular-dynamics tools on extxyz configurations (LAMMPS metal units).
pub mod cna;
pub mod props;
pub mod run;
use anyhow::{Context, Result};
use md::build::{build, Recipe};
use md::io::extxyz::{read_extxyz, write_extxyz};
use md::lattice::{Lattice, Structure};
use md::potential::Eam;
use std::path::{Path, PathBuf};

#[derive(clap::Subcommand)]
pub enum Command {
    /// Energy, per-atom energies, forces and virial of a configuration (extxyz in, extxyz out with
    /// forces:R:3, energies:R:1, energy= and virial= as ASE reads them).
    Eval(EvalArgs),
    /// Build a crystal configuration (thermalised, strained, with a free surface, random alloy).
    Build(BuildArgs),
    /// Common neighbour analysis (adaptive or fixed cutoff) of an extxyz configuration.
    Cna(self::cna::CnaArgs),
    /// Material properties of a potential (a0, Ec, Cij, vacancy, surfaces, stacking fault), optionally vs LAMMPS.
    Props(self::props::PropsArgs),
    /// NVE energy drift against the time step (CSV and Markdown table).
    Drift(self::props::DriftArgs),
    /// a0, Ec and Cij of every element of every EAM file in a folder (default: Debian's
    /// lammps-data), optionally beside LAMMPS; unreadable files listed with the reason.
    Survey(self::props::SurveyArgs),
}

#[derive(clap::Args)]
pub struct EvalArgs {
    /// EAM potential file (.eam funcfl, .eam.alloy setfl, .eam.fs Finnis-Sinclair).
    #[arg(long)]
    pub potential: PathBuf,
    /// Configuration (extxyz, orthogonal cell).
    pub config: PathBuf,
    /// Output extxyz.
    #[arg(short, long)]
    pub output: PathBuf,
}

#[derive(clap::Args)]
pub struct BuildArgs {
    /// fcc, bcc or hcp.
    #[arg(long, default_value = "fcc")]
    pub lattice: String,
    /// Lattice constant, Å.
    #[arg(long)]
    pub a: f64,
    /// Repetitions of the cell along x y z.
    #[arg(long, num_args = 3, default_values_t = [5, 5, 5])]
    pub reps: Vec<usize>,
    /// Species as SYMBOL:MASS:FRACTION (mass g/mol), repeatable; e.g. Cu:63.55:1.
    #[arg(long, required = true)]
    pub species: Vec<String>,
    /// Uniform random displacement amplitude per component, Å.
    #[arg(long, default_value_t = 0.0)]
    pub rattle: f64,
    /// Maxwell-Boltzmann temperature, K.
    #[arg(long, default_value_t = 0.0)]
    pub temperature: f64,
    /// Diagonal strain εx εy εz.
    #[arg(long, num_args = 3, default_values_t = [0.0, 0.0, 0.0], allow_negative_numbers = true)]
    pub strain: Vec<f64>,
    /// Vacuum gap along z (makes z non-periodic), Å.
    #[arg(long, default_value_t = 0.0)]
    pub vacuum_z: f64,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output extxyz.
    #[arg(short, long)]
    pub output: PathBuf,
}

pub fn main(c: Command) -> Result<()> {
    match c {
        Command::Eval(a) => eval(&a),
        Command::Build(a) => build_cmd(&a),
        Command::Cna(a) => self::cna::cna_command(a),
        Command::Props(a) => self::props::props_command(a),
        Command::Drift(a) => self::props::drift_command(a),
        Command::Survey(a) => self::props::survey_command(a),
    }
}

fn eval(a: &EvalArgs) -> Result<()> {
    let eam = Eam::read(&a.potential)?;
    let frame = read_extxyz(&a.config)?;
    let mut sys = md::eval::system_from_frame(&frame, &eam)
        .with_context(|| format!("{}", a.config.display()))?;
    let out =
        md::eval::evaluate(&mut sys, &eam).with_context(|| format!("{}", a.config.display()))?;
    let mut f = md::eval::result_frame(&sys, &out);
    // keep the input's positions (unwrapped) and any further arrays
    f.positions = frame.positions.clone();
    write_extxyz(&a.output, &f)?;
    println!(
        "{} atoms  energy {:.12} eV  ({:.12} eV/atom)  virial diag {:.6} {:.6} {:.6} eV",
        sys.len(),
        out.energy,
        out.energy / sys.len() as f64,
        out.virial[0],
        out.virial[1],
        out.virial[2]
    );
    Ok(())
}

/// Parse SYMBOL:MASS:FRACTION.
fn parse_species(s: &str) -> Result<(String, f64, f64)> {
    let t: Vec<&str> = s.split(':').collect();
    if t.len() != 3 {
        anyhow::bail!("--species '{s}': expected SYMBOL:MASS:FRACTION, e.g. Cu:63.55:1");
    }
    let m: f64 = t[1]
        .parse()
        .with_context(|| format!("--species '{s}': mass '{}' is not a number", t[1]))?;
    let x: f64 = t[2]
        .parse()
        .with_context(|| format!("--species '{s}': fraction '{}' is not a number", t[2]))?;
    Ok((t[0].to_string(), m, x))
}

fn build_cmd(a: &BuildArgs) -> Result<()> {
    let st = Structure::parse(&a.lattice)
        .with_context(|| format!("--lattice '{}': expected fcc, bcc or hcp", a.lattice))?;
    let r = Recipe {
        lattice: Lattice::new(st, a.a),
        reps: [a.reps[0], a.reps[1], a.reps[2]],
        species: a
            .species
            .iter()
            .map(|s| parse_species(s))
            .collect::<Result<_>>()?,
        rattle: a.rattle,
        temperature: a.temperature,
        strain: [a.strain[0], a.strain[1], a.strain[2]],
        vacuum_z: a.vacuum_z,
        seed: a.seed,
    };
    let sys = build(&r)?;
    write_extxyz(&a.output, &sys.to_frame())?;
    println!("{} atoms written to {}", sys.len(), a.output.display());
    Ok(())
}

/// Run an MD scene (TOML with top-level `kind = "md"`), called by `splat run`.
pub fn run_scene(path: &Path, args: &crate::cmd::run::Args) -> Result<()> {
    let label = path.display().to_string();
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let text = if args.set.is_empty() {
        text
    } else {
        // the same KEY=VALUE overrides as for SPH scenes, applied to the TOML text
        let mut table = crate::scene::parse_toml(&label, &text)?;
        crate::scene::apply_overrides(&label, &mut table, &args.set)?;
        toml::to_string(&table).context("re-serialising the scene")?
    };
    self::run::run_text(
        path,
        &text,
        args.out.as_deref(),
        args.threads,
        args.quiet,
        args.stop_after_steps,
    )?;
    Ok(())
}

/// Continue an MD scene run from the checkpoint in `dir`, called by `splat run --resume DIR`.
pub fn resume(dir: &Path, args: &crate::cmd::run::Args) -> Result<()> {
    self::run::resume(dir, args.threads, args.quiet, args.stop_after_steps)?;
    Ok(())
}
