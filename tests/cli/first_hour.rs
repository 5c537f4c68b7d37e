//! What a new user meets in the first hour: the setup script's toolchain check,
//! the demo's closing hint, progress in a log, clean stderr on a render, one
//! spelling of the output flag, negative times, times at the output interval's
//! precision, and clear errors for a recording given as a scene and back.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::common::{rubble, succeed, succeed_both};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn setup_with_path(path: &Path) -> Output {
    Command::new("/bin/bash")
        .arg(Path::new(ROOT).join("scripts/setup.sh"))
        .env("PATH", path)
        .output()
        .unwrap()
}

#[test]
fn setup_says_which_toolchain_is_needed_when_cargo_is_missing_or_old() {
    let empty = tempfile::tempdir().unwrap();
    let res = setup_with_path(empty.path());
    assert!(!res.status.success());
    let err = String::from_utf8_lossy(&res.stderr);
    assert!(
        err.contains("cargo not found") && err.contains(">= 1.85") && err.contains("rustup"),
        "{err}"
    );

    // Debian 12's own cargo, stood in for by a script that says its version.
    let old = tempfile::tempdir().unwrap();
    let cargo = old.path().join("cargo");
    std::fs::write(&cargo, "#!/bin/sh\necho 'cargo 1.63.0'\n").unwrap();
    use std::os::unix::fs::PermissionsExt as _;
    std::fs::set_permissions(&cargo, std::fs::Permissions::from_mode(0o755)).unwrap();
    for tool in ["awk", "sort", "head"] {
        let found = ["/usr/bin", "/bin"]
            .iter()
            .map(|d| Path::new(d).join(tool))
            .find(|p| p.exists())
            .unwrap();
        std::os::unix::fs::symlink(found, old.path().join(tool)).unwrap();
    }
    let res = setup_with_path(old.path());
    assert!(!res.status.success());
    let err = String::from_utf8_lossy(&res.stderr);
    assert!(
        err.contains("cargo 1.63.0 is too old") && err.contains(">= 1.85"),
        "{err}"
    );
}

#[test]
fn demo_ends_by_saying_how_to_run_rubble() {
    let demo = std::fs::read_to_string(Path::new(ROOT).join("scripts/demo.sh")).unwrap();
    // What it builds is what it names.
    assert!(
        demo.contains("cargo build --release --bin rubble"),
        "{demo}"
    );
    let tail: Vec<&str> = demo.lines().rev().take(2).collect();
    assert!(
        tail.iter().any(|l| l.contains("./target/release/rubble"))
            && tail.iter().any(|l| l.contains("cargo install --path .")),
        "{tail:?}"
    );
    let readme = std::fs::read_to_string(Path::new(ROOT).join("README.md")).unwrap();
    assert!(readme.contains("./target/release/rubble"));
    assert!(readme.contains("1.85"), "the README states the toolchain");
}

/// A short portal-frame run (settling from t = -1 s, to 0.1 s).
fn short_run(dir: &Path) -> (PathBuf, PathBuf, String) {
    let text = std::fs::read_to_string(Path::new(ROOT).join("models/portal-frame.toml"))
        .unwrap()
        .replace("end_time_s = 1.0", "end_time_s = 0.1");
    let scene = dir.join("portal.toml");
    std::fs::write(&scene, text).unwrap();
    let h5 = dir.join("portal.h5");
    let (_, stderr) = succeed_both(rubble().arg("run").arg(&scene).arg("-o").arg(&h5));
    (scene, h5, stderr)
}

fn fails(cmd: &mut Command) -> String {
    let res = cmd.output().unwrap();
    assert!(!res.status.success());
    String::from_utf8_lossy(&res.stderr).into_owned()
}

#[test]
fn a_first_session_prints_progress_clean_stderr_and_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, h5, progress) = short_run(dir.path());
    // Stderr is a pipe: plain progress lines, at the interval's precision.
    let lines: Vec<&str> = progress.lines().filter(|l| l.starts_with("run ")).collect();
    assert!(lines.len() >= 2, "{progress}");
    let (last, updates) = lines.split_last().unwrap();
    assert!(last.starts_with("run      done in "), "{progress}");
    assert!(
        updates
            .iter()
            .all(|l| l.contains(" %  t = ") && l.contains("  step ") && l.contains("eta")),
        "{progress}"
    );
    // At the output interval's precision (0.02 s): two decimals.
    let time = updates[0]
        .split("t = ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap();
    assert_eq!(time.split('.').nth(1).map(str::len), Some(2), "{progress}");

    // A render with no XDG_RUNTIME_DIR (a login without a session) says
    // nothing on stderr, and -o / --time with a negative value work.
    let png = dir.path().join("settling.png");
    let res = rubble()
        .arg("render")
        .arg(&h5)
        .args(["--time", "-0.5", "-o"])
        .arg(&png)
        .args(["--width", "64", "--height", "48"])
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .unwrap();
    let (out, err) = (
        String::from_utf8_lossy(&res.stdout),
        String::from_utf8_lossy(&res.stderr),
    );
    assert!(res.status.success(), "{out}\n{err}");
    assert!(!err.to_lowercase().contains("error"), "{err}");
    assert!(out.contains("(t = -0.50 s)"), "{out}");
    assert!(png.is_file());

    // A recording where a scene belongs, and a scene where a recording does.
    let err = fails(rubble().arg("run").arg(&h5));
    assert!(
        err.contains("HDF5 file (a recording?), not a scene") && !err.contains("UTF-8"),
        "{err}"
    );
    let commands: [&[&str]; 3] = [&["render"], &["inspect"], &["export", "--csv", "csv"]];
    for args in commands {
        let err = fails(rubble().args(&args[..1]).arg(&scene).args(&args[1..]));
        assert!(
            err.contains("is a scene") && err.contains("rubble run"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn studies_write_under_out_by_default() {
    let help = succeed(rubble().args(["study", "accuracy", "--help"]));
    assert!(help.contains("-o, --output <OUT>"), "{help}");
    assert!(help.contains("[default: out/accuracy-cost]"), "{help}");
    let help = succeed(rubble().args(["study", "intensity", "--help"]));
    assert!(help.contains("-o, --output <DIR>"), "{help}");
    assert!(help.contains("[default: out]"), "{help}");
    let help = succeed(rubble().args(["render", "--help"]));
    assert!(help.contains("-o, --output <OUT>"), "{help}");
    assert!(
        !help.contains("--out <"),
        "the old spelling is a hidden alias: {help}"
    );
}
