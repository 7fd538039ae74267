//! `splat md cna`: common neighbour analysis of an extxyz configuration (see `md::analysis::cna`).

use anyhow::{bail, Context};
use md::analysis::cna::{self, Mode, TYPE_NAMES};
use md::analysis::neighbors::SimBox;
use md::io::extxyz::{read_extxyz, write_extxyz, Values};
use std::path::PathBuf;

/// CNA mode on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum CnaMode {
    /// Adaptive CNA (Stukowski 2012): per-atom cutoffs, no parameter; right for hot or strained crystals.
    Adaptive,
    /// Conventional CNA with `--cutoff`: misreads hot crystals (near melting most solid atoms come out Other).
    Fixed,
}

/// Common neighbour analysis: writes `structure_type` (0 Other, 1 FCC, 2 HCP, 3 BCC, 4 ICO, OVITO's
/// numbering) per atom and prints the count and fraction of each type.
///
/// The fixed-cutoff mode misreads hot crystals: thermal vibration moves atoms across the cutoff, so
/// near melting it labels most solid atoms Other. Prefer the adaptive mode.
#[derive(clap::Args, Debug)]
pub struct CnaArgs {
    /// Input configuration: extxyz with an orthogonal `Lattice` and `pbc` (Å).
    pub config: PathBuf,
    /// Adaptive (default) or fixed-cutoff CNA.
    #[arg(long, value_enum, default_value_t = CnaMode::Adaptive)]
    pub mode: CnaMode,
    /// Cutoff radius in Å for `--mode fixed` (between the 1st and 2nd shells for fcc/hcp, 2nd and 3rd for bcc).
    #[arg(long)]
    pub cutoff: Option<f64>,
    /// Output extxyz: the input's columns plus `structure_type:I:1`.
    #[arg(short = 'o', long)]
    pub output: PathBuf,
}

/// Most neighbours per atom a fixed CNA cutoff may take (several times the first shell's 12-14).
const MAX_CNA_NEIGHBOURS: f64 = 200.0;

/// Run `splat md cna`.
pub fn cna_command(args: CnaArgs) -> anyhow::Result<()> {
    let mode = match (args.mode, args.cutoff) {
        (CnaMode::Adaptive, None) => Mode::Adaptive,
        (CnaMode::Adaptive, Some(_)) => {
            bail!("--cutoff is only used with --mode fixed (adaptive CNA has no parameter)")
        }
        (CnaMode::Fixed, Some(c)) if c.is_finite() && c > 0.0 => Mode::Fixed { cutoff: c },
        (CnaMode::Fixed, Some(c)) => bail!("--cutoff must be a positive length in Å, found {c}"),
        (CnaMode::Fixed, None) => bail!("--mode fixed needs --cutoff R (Å)"),
    };
    let mut frame = read_extxyz(&args.config)?;
    for d in 0..3 {
        if frame.pbc[d] && (frame.cell[d].is_nan() || frame.cell[d] <= 0.0) {
            bail!(
                "{}: axis {} is periodic but the Lattice has no positive length along it (found {})",
                args.config.display(),
                ["x", "y", "z"][d],
                frame.cell[d]
            );
        }
    }
    if let Mode::Fixed { cutoff } = mode {
        // the neighbours a cutoff takes, at the configuration's mean density (the cell, or the
        // atoms' bounding box along free axes): a CNA cutoff lies between the first and second
        // shells (12-14 neighbours), and a huge one would ask for ghosts and pairs without bound
        let n = frame.positions.len() as f64;
        let extent = |d: usize| {
            if frame.pbc[d] {
                frame.cell[d]
            } else {
                let (lo, hi) = frame
                    .positions
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                        (l.min(p[d]), h.max(p[d]))
                    });
                (hi - lo).max(1.0)
            }
        };
        let density = n / (extent(0) * extent(1) * extent(2));
        let neighbours = density * 4.0 / 3.0 * std::f64::consts::PI * cutoff.powi(3);
        if neighbours > MAX_CNA_NEIGHBOURS {
            let first = (MAX_CNA_NEIGHBOURS / (density * 4.0 / 3.0 * std::f64::consts::PI)).cbrt();
            bail!(
                "--cutoff {cutoff} Å takes about {neighbours:.3e} neighbours per atom in {}: a \
                 CNA cutoff lies between the first and second neighbour shells (12-14 \
                 neighbours); expected at most {first:.2} Å here",
                args.config.display()
            );
        }
    }
    let simbox = SimBox {
        origin: frame.origin,
        lengths: frame.cell,
        pbc: frame.pbc,
    };
    let t0 = std::time::Instant::now();
    let types = cna::classify(&frame.positions, &simbox, mode)
        .with_context(|| format!("{}", args.config.display()))?;
    let seconds = t0.elapsed().as_secs_f64();

    frame.set_array(
        "structure_type",
        1,
        Values::Int(types.iter().map(|&t| t as i64).collect()),
    );
    write_extxyz(&args.output, &frame)?;

    let counts = cna::counts(&types);
    let fractions = cna::fractions(&types);
    let label = match mode {
        Mode::Adaptive => "adaptive".to_string(),
        Mode::Fixed { cutoff } => format!("fixed cutoff {cutoff} Å"),
    };
    println!(
        "CNA ({label}) of {} atoms in {}:",
        types.len(),
        args.config.display()
    );
    println!("{:<8} {:>10} {:>10}", "type", "count", "fraction");
    for t in 0..5 {
        println!(
            "{:<8} {:>10} {:>10.6}",
            TYPE_NAMES[t], counts[t], fractions[t]
        );
    }
    println!(
        "analysis time {seconds:.3} s ({} threads); wrote {}",
        rayon::current_num_threads(),
        args.output.display()
    );
    Ok(())
}
