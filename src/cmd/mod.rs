//! The subcommands, grouped: `run` and `validate` at the top, the studies (`sweep`, `stress`,
//! `convergence`, `critical-velocity`) in `study/`, the scale bridge in `bridge/`, the MD tools in
//! `md/`, the benchmarks in `bench/`, the LAMMPS driver in `lammps`; what several of them share
//! here and in `values` (numbers with units on the command line).
pub mod bench;
pub mod bridge;
pub mod lammps;
pub mod md;
pub mod run;
pub mod signals;
pub mod study;
pub mod validate;
pub mod values;

use anyhow::{bail, Context, Result};

/// Most worker threads per core a `--threads` value may ask for: more only adds switching, and
/// a huge count would try to start that many OS threads.
pub const MAX_THREADS_PER_CORE: usize = 4;

/// Check a `--threads` value: at least 1 and at most [`MAX_THREADS_PER_CORE`] × the cores.
pub fn check_threads(threads: Option<usize>) -> Result<()> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let max = MAX_THREADS_PER_CORE * cores;
    match threads {
        Some(n) if n == 0 || n > max => bail!(
            "--threads: expected 1 to {max} ({MAX_THREADS_PER_CORE} per core on this machine's \
             {cores} cores), got {n}"
        ),
        _ => Ok(()),
    }
}

/// Run `f` on a rayon pool of `threads` workers (`None`: one per core), the `--threads` option of
/// every command that computes. Results never depend on the number: the solvers' reductions are
/// ordered independently of it.
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> Result<T> + Send,
) -> Result<T> {
    check_threads(threads)?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .context("setting up the thread pool")?
        .install(f)
}
