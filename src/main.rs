//! `splat`: the command-line program. Each subcommand lives in its own file under `cmd/`.

mod cmd;
mod output;
mod scene;
mod validate;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "splat",
    version,
    about = "Solid-state high-velocity impact: SPH, EAM MD, and the bridge"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene (SPH or MD); without a file, the embedded default cold-spray impact.
    Run(cmd::run::Args),
    // The groups' summaries end with their subcommands' names, read from the subcommand enums.
    #[command(
        subcommand,
        about = with_subcommands::<cmd::bench::Which>("Benchmarks against peer codes measured in the same run")
    )]
    Bench(cmd::bench::Which),
    #[command(
        subcommand,
        about = with_subcommands::<cmd::md::Command>("Molecular-dynamics tools")
    )]
    Md(cmd::md::Command),
    #[command(
        subcommand,
        about = with_subcommands::<cmd::lammps::Command>("Drive LAMMPS on the same system")
    )]
    Lammps(cmd::lammps::Command),
    #[command(
        subcommand,
        about = with_subcommands::<cmd::bridge::Command>("MD <-> SPH bridge")
    )]
    Bridge(cmd::bridge::Command),
    /// Run every validation case, benchmark and peer comparison; write validation/REPORT.md.
    Validate(cmd::validate::Args),
    /// Run a scene over ranges of keys (cartesian product); table and plot of the outcomes.
    Sweep(cmd::study::sweep::Args),
    /// Numerical stress test: impact velocity x particle spacing x CFL grid.
    Stress(cmd::study::stress::Args),
    /// Resolution study: spacing x CFL grid, errors against the finest, run time against error.
    Convergence(cmd::study::convergence::Args),
    /// Critical velocity by bisection on the adhesion verdict, beside empirical estimates.
    CriticalVelocity(cmd::study::critical_velocity::Args),
}

/// `what (a, b, c)`: a command group's summary followed by the names of its subcommands, taken from
/// the subcommand enum `S` so that the list is never typed twice.
fn with_subcommands<S: clap::Subcommand>(what: &str) -> String {
    let group = S::augment_subcommands(clap::Command::new("group"));
    let names: Vec<&str> = group.get_subcommands().map(|c| c.get_name()).collect();
    format!("{what} ({})", names.join(", "))
}

fn main() {
    // A closed stdout (`splat ... | head`) ends the process quietly, as it does any Unix tool,
    // instead of a panic at the next print: restore the default action of SIGPIPE, which the Rust
    // runtime sets to ignore. Files are always complete before their summary is printed.
    // SAFETY: signal(2) with SIG_DFL, before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(a) => cmd::run::main(a),
        Command::Bench(w) => cmd::bench::main(w),
        Command::Md(c) => cmd::md::main(c),
        Command::Lammps(c) => cmd::lammps::main(c),
        Command::Bridge(c) => cmd::bridge::main(c),
        Command::Validate(a) => cmd::validate::main(a),
        Command::Sweep(a) => cmd::study::sweep::main(a),
        Command::Stress(a) => cmd::study::stress::main(a),
        Command::Convergence(a) => cmd::study::convergence::main(a),
        Command::CriticalVelocity(a) => cmd::study::critical_velocity::main(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
