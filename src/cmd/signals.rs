//! SIGINT and SIGTERM for the commands that can stop cleanly (`splat run`, SPH and MD): the
//! first signal sets a flag the time loop reads between steps, so the run writes a checkpoint of
//! the state it reached and a `summary.json` with status `interrupted`, and `--resume` continues
//! it exactly; a second signal of either kind ends the process at once (the default action), for
//! a run that does not get to its next step.
//!
//! The study commands start each run in a process group of its own, so a Ctrl-C at the terminal
//! reaches the study alone; the study then sends its running children one SIGTERM each
//! ([`terminate`]), waits for their checkpoints, and starts no new run.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

use signal_hook::consts::{SIGINT, SIGTERM};

static RECEIVED: OnceLock<Arc<AtomicUsize>> = OnceLock::new();

/// Install the handlers (once per process; later calls do nothing).
pub fn install() -> anyhow::Result<()> {
    if RECEIVED.get().is_some() {
        return Ok(());
    }
    let which = Arc::new(AtomicUsize::new(0));
    let stopping = Arc::new(AtomicBool::new(false));
    for sig in [SIGINT, SIGTERM] {
        // registered first, so it sees the flag as the previous signal left it: the second
        // signal terminates the process
        signal_hook::flag::register_conditional_default(sig, stopping.clone())?;
        signal_hook::flag::register(sig, stopping.clone())?;
        signal_hook::flag::register_usize(sig, which.clone(), sig as usize)?;
    }
    let _ = RECEIVED.set(which);
    Ok(())
}

/// The signal received since [`install`], if any.
pub fn received() -> Option<i32> {
    let v = RECEIVED.get()?.load(Ordering::SeqCst);
    (v != 0).then_some(v as i32)
}

/// The signal's name for messages.
pub fn name(sig: i32) -> &'static str {
    match sig {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

/// Ask child process `pid` to stop (SIGTERM): a `splat run` child checkpoints and exits.
pub fn terminate(pid: u32) {
    if let Ok(pid) = libc::pid_t::try_from(pid) {
        // SAFETY: kill(2) with a valid signal number has no memory-safety preconditions; the
        // pid is a child this process started and has not yet reaped
        unsafe {
            libc::kill(pid, libc::SIGTERM);
        }
    }
}
