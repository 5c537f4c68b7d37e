//! Shared pieces of the end-to-end tests of the `rubble` command.

#![allow(dead_code)]

use std::path::Path;
use std::process::{Child, Command, Output, Stdio};

/// The `rubble` binary under test.
pub fn rubble() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rubble"))
}

/// Runs `cmd`, fails the test with its output unless it succeeds, and returns
/// its standard output.
pub fn succeed(cmd: &mut Command) -> String {
    let res: Output = cmd.output().unwrap();
    let stdout = String::from_utf8_lossy(&res.stdout).into_owned();
    assert!(
        res.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&res.stderr)
    );
    stdout
}

/// [`succeed`], returning standard output and standard error.
pub fn succeed_both(cmd: &mut Command) -> (String, String) {
    let res: Output = cmd.output().unwrap();
    let stdout = String::from_utf8_lossy(&res.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&res.stderr).into_owned();
    assert!(res.status.success(), "{stdout}\n{stderr}");
    (stdout, stderr)
}

/// `rubble run -q SCENE -o OUT`, to add options to and run.
pub fn run_to(scene: impl AsRef<std::ffi::OsStr>, out: impl AsRef<std::ffi::OsStr>) -> Command {
    let mut cmd = rubble();
    cmd.args(["run", "-q"]).arg(scene).arg("-o").arg(out);
    cmd
}

/// Starts `rubble run -q SCENE -o OUT` with its output piped, to be stopped or
/// read while it runs.
pub fn spawn_run(scene: &Path, out: &Path) -> Child {
    run_to(scene, out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits (at most two minutes) until the recording a run is writing to `out`
/// holds a frame later than `time`.
pub fn wait_for_frame_after(out: &Path, time: f64) {
    let t0 = std::time::Instant::now();
    loop {
        std::thread::sleep(std::time::Duration::from_millis(100));
        if let Ok(rec) = engine::record::Recording::open_follow(out)
            && rec.times().last().is_some_and(|&t| t > time)
        {
            return;
        }
        assert!(t0.elapsed().as_secs() < 120, "run made no progress");
    }
}

/// Sends `SIG<signal>` (e.g. "INT") to `child`.
pub fn send_signal(child: &Child, signal: &str) {
    let sent = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(sent.success(), "kill -{signal} failed");
}
