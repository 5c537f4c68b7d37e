//! The malformed-input corpus (tests/corpus/): every case is run through the
//! `rubble` binary and must end with its expected exit code and an error that
//! holds its expected fragments (file, line, field, reason), never a panic.

use std::path::{Path, PathBuf};

use crate::common::{rubble, run_to, succeed};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus")
}

/// One line of the manifest: arguments, exit code, fragments of stderr.
struct Case {
    args: Vec<String>,
    code: i32,
    fragments: Vec<String>,
}

fn cases() -> Vec<Case> {
    let text = std::fs::read_to_string(corpus().join("manifest.txt")).unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let parts: Vec<&str> = l.split(" | ").collect();
            assert_eq!(parts.len(), 3, "manifest line `{l}`");
            Case {
                args: parts[0].split_whitespace().map(str::to_string).collect(),
                code: parts[1].trim().parse().expect("exit code"),
                fragments: parts[2]
                    .split(" && ")
                    .map(|f| f.trim().to_string())
                    .filter(|f| !f.is_empty())
                    .collect(),
            }
        })
        .collect()
}

/// A small real recording, made once per test by a short run.
fn recording(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(corpus().join("../../models/portal-frame.toml"))
        .unwrap()
        .replace("end_time_s = 1.0", "end_time_s = 0.04")
        .replace("[settling]\n", "[settling]\nenabled = false\n");
    let scene = dir.join("short.toml");
    std::fs::write(&scene, text).unwrap();
    let out = dir.join("rec.h5");
    succeed(&mut run_to(&scene, &out));
    out
}

#[test]
fn every_malformed_input_gets_its_clear_error_and_exit_code() {
    let cases = cases();
    assert!(cases.len() >= 20, "{} cases", cases.len());
    let out = tempfile::tempdir().unwrap();
    let rec = recording(out.path());
    let mut failures = Vec::new();
    for case in &cases {
        let mut cmd = rubble();
        cmd.current_dir(corpus());
        for a in &case.args {
            if a == "{recording}" {
                cmd.arg(&rec);
            } else {
                cmd.arg(a.replace("{out}", &out.path().display().to_string()));
            }
        }
        if case.args[0] == "run" {
            cmd.arg("-q").arg("-o").arg(out.path().join("out.h5"));
        }
        let res = cmd.output().unwrap();
        let stderr = String::from_utf8_lossy(&res.stderr);
        let line = case.args.join(" ");
        if res.status.code() != Some(case.code) {
            failures.push(format!(
                "`{line}`: exit {:?}, expected {}\n{stderr}",
                res.status.code(),
                case.code
            ));
        } else if stderr.contains("panicked") {
            failures.push(format!("`{line}` panicked:\n{stderr}"));
        } else if let Some(f) = case.fragments.iter().find(|f| !stderr.contains(f.as_str())) {
            failures.push(format!("`{line}`: stderr lacks `{f}`:\n{stderr}"));
        }
        assert!(
            !out.path().join("out.h5").exists(),
            "`{line}` wrote a recording"
        );
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
