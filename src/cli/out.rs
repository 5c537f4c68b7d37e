//! Standard output that never panics. `print!` and `println!` in this crate
//! come here (see `main.rs`): when stdout is a pipe whose reader went away
//! (`rubble run ... | head -n 2`) or a file that cannot be written (a full
//! disk), printing stops quietly while the command carries on (a run still
//! finishes its recording), and the exit status says so at the end.

use std::fmt::Arguments;
use std::io::{ErrorKind, Write};
use std::sync::Mutex;

/// The first error writing stdout; nothing is printed once there is one.
static BROKEN: Mutex<Option<std::io::Error>> = Mutex::new(None);

/// Writes `args` (and a newline with `newline`) to stdout unless it broke.
pub fn print(args: Arguments<'_>, newline: bool) {
    let mut broken = BROKEN.lock().unwrap_or_else(|e| e.into_inner());
    if broken.is_some() {
        return;
    }
    let mut out = std::io::stdout().lock();
    let written = out
        .write_fmt(args)
        .and_then(|()| {
            if newline {
                out.write_all(b"\n")
            } else {
                Ok(())
            }
        })
        .and_then(|()| out.flush());
    if let Err(e) = written {
        *broken = Some(e);
    }
}

/// Exit status 141 (as for a process killed by SIGPIPE) when the reader of
/// stdout went away; 1 with a message on stderr for another stdout error;
/// `None` while stdout works.
pub fn failure() -> Option<u8> {
    let broken = BROKEN.lock().unwrap_or_else(|e| e.into_inner());
    let e = broken.as_ref()?;
    if e.kind() == ErrorKind::BrokenPipe {
        return Some(141);
    }
    eprintln!("error: cannot write to standard output: {e}");
    Some(1)
}
