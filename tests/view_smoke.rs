//! The window starts, draws frames and exits. Needs a display: `scripts/test.sh`
//! runs it under `xvfb-run`; without DISPLAY it does nothing.

use std::process::Command;

#[test]
fn window_draws_frames_and_exits() {
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        eprintln!("no display: window smoke test skipped (run it under xvfb-run)");
        return;
    }
    let out = Command::new(env!("CARGO_BIN_EXE_rubble"))
        .args(["view", "--demo", "--smoke-test", "5"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "rubble view failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
