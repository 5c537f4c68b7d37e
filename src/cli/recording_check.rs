//! A recording a user hands rubble is first read through in a child process.
//!
//! The HDF5 C library can crash on a damaged file (a segmentation fault
//! inside libhdf5 on corrupted metadata: see `engine::record::probe`), and a
//! crash in the library ends the whole process: no Rust error, no message,
//! just a signal. So `rubble inspect`, `render`, `export`, `view` and
//! `run --resume` start this same executable again with the hidden
//! subcommand `__check-recording FILE`, which opens the file with the same
//! reader and reads every part of it that a command reads
//! ([`engine::record::Recording::read_every_part`]). If that child is killed
//! by a signal, the command refuses the file with [`CheckFailure::Crashed`]
//! (exit status [`EXIT_DAMAGED`]) and never opens it itself; so it does when
//! the child does not finish in time ([`CheckFailure::TimedOut`]: on some
//! damaged global heaps the library loops instead of crashing); if it finishes,
//! the command opens the file and reports any error of its own as before (the
//! child keeps none of what it read: which parts a command needs, and how it
//! words their errors, stays the command's business).
//!
//! The cost is one more open and a walk over the chunk indexes: about what
//! `rubble inspect` itself spends (docs/recording-format.md, "Damaged
//! files").

use std::fmt;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitCode, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use engine::record::Recording;
use signal_hook::consts::{SIGHUP, SIGINT, SIGPIPE, SIGTERM};

/// The hidden subcommand the child runs.
pub const SUBCOMMAND: &str = "__check-recording";

/// Exit status of a command refused because reading its recording crashed
/// the HDF5 library.
pub const EXIT_DAMAGED: u8 = 4;

/// Why a recording was refused without being opened.
#[derive(Debug)]
pub enum CheckFailure {
    /// Reading it killed the child: the file is damaged in a way that makes
    /// the HDF5 library crash.
    Crashed { path: PathBuf, signal: i32 },
    /// Reading it did not finish in the time allowed: the HDF5 library loops
    /// on some damaged files.
    TimedOut { path: PathBuf, seconds: f64 },
    /// The child was stopped from outside (Ctrl-C, `kill`) before it finished.
    Interrupted { path: PathBuf, signal: i32 },
}

impl CheckFailure {
    /// The exit status of the refused command.
    pub fn exit_status(&self) -> u8 {
        match self {
            CheckFailure::Crashed { .. } | CheckFailure::TimedOut { .. } => EXIT_DAMAGED,
            CheckFailure::Interrupted { signal, .. } => 128u8.saturating_add(*signal as u8),
        }
    }
}

/// "signal 11, SIGSEGV".
fn describe(signal: i32) -> String {
    match signal_hook::low_level::signal_name(signal) {
        Some(name) => format!("signal {signal}, {name}"),
        None => format!("signal {signal}"),
    }
}

impl fmt::Display for CheckFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckFailure::Crashed { path, signal } => write!(
                f,
                "{}: the recording is damaged: the HDF5 library crashed reading it ({}); \
                 rubble read it in a separate process and did not open it. A recording \
                 that rubble wrote and left in place reads cleanly: if this one was \
                 copied or downloaded, copy it again; `h5dump -H {}` shows where its \
                 structure breaks",
                path.display(),
                describe(*signal),
                path.display()
            ),
            CheckFailure::TimedOut { path, seconds } => write!(
                f,
                "{}: the recording is damaged: the HDF5 library did not finish reading it \
                 in {seconds} s (a sound recording is read in a fraction of that); rubble \
                 read it in a separate process, stopped it and did not open the file. \
                 {TIME_LIMIT_VAR} sets the limit",
                path.display()
            ),
            CheckFailure::Interrupted { path, signal } => write!(
                f,
                "{}: the check of the recording was stopped ({}) before it finished",
                path.display(),
                describe(*signal)
            ),
        }
    }
}

impl std::error::Error for CheckFailure {}

/// The exit status for an error of a command: [`CheckFailure::exit_status`]
/// for a refused recording, 1 for any other error.
pub fn exit_status_of(err: &anyhow::Error) -> ExitCode {
    match err.downcast_ref::<CheckFailure>() {
        Some(failure) => ExitCode::from(failure.exit_status()),
        None => ExitCode::FAILURE,
    }
}

/// How the command reads the recording, and so what the check reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Use {
    /// Reads it (`inspect`, `export`, `render`, `view`).
    Read,
    /// Follows a recording that a run may still be writing (`view --follow`):
    /// what it holds so far is read as a SWMR reader.
    Follow,
    /// Resumes the run it records (`run --resume`): its checkpoints are read too.
    Resume,
}

/// Refuses a scene given as a recording ([`super::inputs::check_recording`])
/// and a recording whose reading crashes the HDF5 library.
pub fn check(path: &Path, usage: Use) -> anyhow::Result<()> {
    super::inputs::check_recording(path)?;
    let limit = time_limit(path)?;
    let spawned = std::env::current_exe().and_then(|exe| {
        let mut cmd = Command::new(exe);
        cmd.arg(SUBCOMMAND);
        match usage {
            Use::Read => {}
            Use::Follow => {
                cmd.arg("--follow");
            }
            Use::Resume => {
                cmd.arg("--checkpoints");
            }
        }
        cmd.arg("--")
            .arg(path)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
    });
    let child = match spawned {
        Ok(child) => child,
        Err(e) => {
            // Rubble stays usable where it cannot start itself (no /proc, the
            // executable replaced meanwhile): the file is then read directly.
            eprintln!(
                "warning: {}: cannot check the recording in a separate process ({e}); \
                 reading it directly",
                path.display()
            );
            return Ok(());
        }
    };
    match finish(child, limit)? {
        Some((status, stderr)) => judge(path, status, &stderr),
        None => Err(CheckFailure::TimedOut {
            path: path.to_path_buf(),
            seconds: limit.as_secs_f64(),
        }
        .into()),
    }
}

/// Environment variable that sets the time limit of the check \[s\].
pub const TIME_LIMIT_VAR: &str = "RUBBLE_CHECK_TIMEOUT_S";

/// How long the check may take: 30 s, and 1 s more per 10 MB of file (the
/// check of a sound 17 MB recording takes a tenth of a second), or
/// [`TIME_LIMIT_VAR`] seconds.
fn time_limit(path: &Path) -> anyhow::Result<Duration> {
    if let Ok(text) = std::env::var(TIME_LIMIT_VAR) {
        return match text.trim().parse::<f64>() {
            Ok(s) if s.is_finite() && s > 0.0 => Ok(Duration::from_secs_f64(s.min(1e9))),
            _ => anyhow::bail!(
                "{TIME_LIMIT_VAR}={text}: the time limit of the recording check must be \
                 a positive number of seconds"
            ),
        };
    }
    let bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    Ok(Duration::from_secs(30 + bytes / 10_000_000))
}

/// Waits for `child` at most `limit`; its status and what it wrote to stderr,
/// or `None` (the child killed) when it took longer.
fn finish(mut child: Child, limit: Duration) -> anyhow::Result<Option<(ExitStatus, String)>> {
    // Read on a thread, so that a child writing much never blocks on the pipe.
    let stderr = child.stderr.take().map(|mut pipe| {
        std::thread::spawn(move || {
            let mut text = String::new();
            let _ = pipe.read_to_string(&mut text);
            text
        })
    });
    let start = Instant::now();
    let mut pause = Duration::from_millis(1);
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break Some(status);
        }
        if start.elapsed() >= limit {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(pause);
        pause = (pause * 2).min(Duration::from_millis(4));
    };
    let stderr = stderr
        .and_then(|reader| reader.join().ok())
        .unwrap_or_default();
    Ok(status.map(|s| (s, stderr)))
}

/// What the child's end says about the file.
fn judge(path: &Path, status: ExitStatus, stderr: &str) -> anyhow::Result<()> {
    if status.success() {
        return Ok(());
    }
    let path = path.to_path_buf();
    match signal_of(status) {
        Some(signal) if [SIGINT, SIGTERM, SIGHUP, SIGPIPE].contains(&signal) => {
            Err(CheckFailure::Interrupted { path, signal }.into())
        }
        Some(signal) => Err(CheckFailure::Crashed { path, signal }.into()),
        None => {
            let said = stderr.trim();
            let said = said.strip_prefix("error: ").unwrap_or(said);
            anyhow::bail!(
                "{}: the check of the recording failed ({status}){}{said}",
                path.display(),
                if said.is_empty() { "" } else { ": " }
            )
        }
    }
}

#[cfg(unix)]
fn signal_of(status: ExitStatus) -> Option<i32> {
    std::os::unix::process::ExitStatusExt::signal(&status)
}

#[cfg(not(unix))]
fn signal_of(_: ExitStatus) -> Option<i32> {
    None
}

/// The child: opens `path` as the commands do and reads every part of it
/// (with `checkpoints`, those too). Exits 0 whether or not the parts read
/// cleanly (the command then reports their errors itself); only a crash, or a
/// failure of the check itself, ends it otherwise.
pub fn run_child(path: &Path, follow: bool, checkpoints: bool) -> anyhow::Result<ExitCode> {
    let opened = if follow {
        Recording::open_follow(path)
    } else {
        Recording::open(path)
    };
    if let Ok(recording) = opened {
        let _ = recording.read_every_part();
        if checkpoints {
            let _ = recording.read_checkpoints();
        }
    }
    Ok(ExitCode::SUCCESS)
}
