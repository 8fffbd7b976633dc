//! Graceful interruption: the first SIGINT (Ctrl-C) or SIGTERM sets a process-wide stop
//! flag, which the runner reads before starting each case and each running case reads
//! before each step (it then writes its last good state and ends `interrupted`); a second
//! signal ends the process at once with exit code [`EXIT_INTERRUPTED`].

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Exit code of a run stopped by a signal (128 + SIGINT, as shells report it).
pub const EXIT_INTERRUPTED: u8 = 130;

/// A flag that asks a run to stop; cloning shares it.
#[derive(Clone, Debug, Default)]
pub struct StopFlag(Arc<AtomicBool>);

impl StopFlag {
    /// True once a stop was asked for.
    pub fn is_set(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// Asks the run to stop (what the signal handler does).
    pub fn set(&self) {
        self.0.store(true, Ordering::Relaxed)
    }
}

/// A new flag that SIGINT and SIGTERM set from now on (the command line calls this once).
pub fn on_signals() -> std::io::Result<StopFlag> {
    let flag = StopFlag::default();
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // Registered first, so it sees the flag as the previous signal left it: the second
        // signal exits, the first only sets the flag.
        signal_hook::flag::register_conditional_shutdown(signal, EXIT_INTERRUPTED.into(), Arc::clone(&flag.0))?;
        signal_hook::flag::register(signal, Arc::clone(&flag.0))?;
    }
    Ok(flag)
}
