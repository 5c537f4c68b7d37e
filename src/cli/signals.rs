//! Stop requests from outside: Ctrl-C (SIGINT), a scheduler or `kill`
//! (SIGTERM) and a closed terminal (SIGHUP). Each raises one flag that the
//! simulation polls between steps, so the run ends at the next step with its
//! summary written; the exit status then says which signal it was (128 + its
//! number, as a shell reports a process the signal killed). A second signal
//! while the first is being handled gets the default action (ends the process
//! at once; the recording then stays under its temporary name).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

struct Handlers {
    stop: Arc<AtomicBool>,
    /// The last signal received, 0 before any.
    signal: Arc<AtomicUsize>,
}

static HANDLERS: OnceLock<Handlers> = OnceLock::new();

fn handlers() -> &'static Handlers {
    HANDLERS.get_or_init(|| {
        let stop = Arc::new(AtomicBool::new(false));
        let signal = Arc::new(AtomicUsize::new(0));
        for sig in [SIGINT, SIGTERM, SIGHUP] {
            // Registration order is call order: the second signal finds the
            // flag raised by the first and falls through to the default.
            let _ = signal_hook::flag::register_conditional_default(sig, stop.clone());
            let _ = signal_hook::flag::register_usize(sig, signal.clone(), sig as usize);
            let _ = signal_hook::flag::register(sig, stop.clone());
        }
        Handlers { stop, signal }
    })
}

/// The flag SIGINT, SIGTERM and SIGHUP raise (handlers installed on first use).
pub fn stop_flag() -> Arc<AtomicBool> {
    handlers().stop.clone()
}

/// The signal that stopped the run, if one did.
pub fn received() -> Option<i32> {
    let sig = HANDLERS.get()?.signal.load(Ordering::Relaxed);
    (sig != 0).then_some(sig as i32)
}

/// Exit status of an interrupted run: 128 + the signal (130 for Ctrl-C, also
/// when the stop came from elsewhere, e.g. a live window's stop button).
pub fn exit_status() -> u8 {
    128 + received().unwrap_or(SIGINT) as u8
}
