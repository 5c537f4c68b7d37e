//! Outputs are never lost: no silent overwrite, no output over an input, a
//! complete recording for SIGINT, SIGTERM and SIGHUP, write failures reported
//! as such, a closed stdout, bounded render series and model sizes.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use crate::common::{rubble, run_to, send_signal, spawn_run, succeed, wait_for_frame_after};
use engine::record::target::partial_path;
use engine::record::{Recording, RunStatus};

fn model(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(name)
}

/// The portal frame, simulated for `end` seconds, written into `dir`.
fn portal(dir: &Path, end: f64) -> PathBuf {
    let text = std::fs::read_to_string(model("portal-frame.toml"))
        .unwrap()
        .replace("end_time_s = 1.0", &format!("end_time_s = {end:?}"));
    let scene = dir.join("portal.toml");
    std::fs::write(&scene, text).unwrap();
    scene
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn outputs_are_never_written_over_inputs_or_earlier_runs_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let scene = portal(dir.path(), 0.05);
    let before = std::fs::read(&scene).unwrap();
    for force in [false, true] {
        let mut cmd = rubble();
        cmd.args(["run", "-q"]).arg(&scene).arg("-o").arg(&scene);
        if force {
            cmd.arg("--force");
        }
        let out = cmd.output().unwrap();
        assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
        assert!(stderr(&out).contains("input"), "{}", stderr(&out));
        assert_eq!(
            std::fs::read(&scene).unwrap(),
            before,
            "the scene was touched"
        );
    }
    // An existing recording is kept; --force replaces it with a complete one.
    let rec = dir.path().join("run.h5");
    succeed(&mut run_to(&scene, &rec));
    let first = std::fs::read(&rec).unwrap();
    let out = run_to(&scene, &rec).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("--force"), "{}", stderr(&out));
    assert_eq!(std::fs::read(&rec).unwrap(), first);
    succeed(
        rubble()
            .args(["run", "-q", "--force"])
            .arg(&scene)
            .arg("-o")
            .arg(&rec),
    );
    assert!(Recording::open(&rec).unwrap().summary().is_some());
    assert!(!partial_path(&rec).exists());
    // Default names are numbered.
    for _ in 0..2 {
        succeed(
            rubble()
                .current_dir(dir.path())
                .args(["run", "-q"])
                .arg(&scene),
        );
    }
    for name in ["out/portal.h5", "out/portal-2.h5"] {
        assert!(Recording::open(&dir.path().join(name)).is_ok(), "{name}");
    }
    // A device is never an output.
    let out = rubble()
        .args(["run", "-q", "--force"])
        .arg(&scene)
        .args(["-o", "/dev/null"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(Path::new("/dev/null").exists());
}

#[test]
fn every_stop_signal_ends_with_a_complete_recording_and_its_exit_status() {
    let dir = tempfile::tempdir().unwrap();
    let scene = portal(dir.path(), 600.0);
    for (signal, code) in [("INT", 130), ("TERM", 143), ("HUP", 129)] {
        let out = dir.path().join(format!("{signal}.h5"));
        let child = spawn_run(&scene, &out);
        wait_for_frame_after(&out, 0.0);
        send_signal(&child, signal);
        let res = child.wait_with_output().unwrap();
        assert_eq!(
            res.status.code(),
            Some(code),
            "SIG{signal}: {}",
            stderr(&res)
        );
        let rec = Recording::open(&out).unwrap();
        assert!(
            matches!(
                rec.summary().map(|s| s.status),
                Some(RunStatus::Interrupted { .. })
            ),
            "SIG{signal}"
        );
        // Readable by the HDF5 tools too, without clearing any flag.
        let dump = Command::new("h5dump")
            .args(["-d", "/summary/status"])
            .arg(&out)
            .output();
        if let Ok(dump) = dump {
            assert!(dump.status.success(), "h5dump: {}", stderr(&dump));
        }
    }
}

#[test]
fn a_closed_or_full_stdout_ends_quietly_and_the_recording_is_finished() {
    let dir = tempfile::tempdir().unwrap();
    let scene = portal(dir.path(), 0.05);
    let out = dir.path().join("piped.h5");
    // The reader goes away at once, as `| head -n 0` does.
    let mut child = spawn_run(&scene, &out);
    drop(child.stdout.take());
    let res = child.wait_with_output().unwrap();
    assert!(!stderr(&res).contains("panicked"), "{}", stderr(&res));
    assert_eq!(res.status.code(), Some(141), "{}", stderr(&res));
    assert!(Recording::open(&out).unwrap().summary().is_some());

    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let out = dir.path().join("full.h5");
        let res = run_to(&scene, &out).stdout(full).output().unwrap();
        assert!(!stderr(&res).contains("panicked"), "{}", stderr(&res));
        assert_eq!(res.status.code(), Some(1));
        assert!(stderr(&res).contains("standard output"), "{}", stderr(&res));
        assert!(Recording::open(&out).unwrap().summary().is_some());
    }
}

/// A real full disk: a 1 MiB tmpfs (needs the right to mount; skipped without).
#[test]
fn a_full_disk_is_reported_as_such_and_what_was_written_stays_readable() {
    let dir = tempfile::tempdir().unwrap();
    let mnt = dir.path().join("small");
    std::fs::create_dir(&mnt).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=1m", "tmpfs"])
        .arg(&mnt)
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("skipped: cannot mount a tmpfs here");
        return;
    }
    let scene = portal(dir.path(), 600.0);
    let out = mnt.join("run.h5");
    let res = run_to(&scene, &out).output().unwrap();
    let partial = partial_path(&out);
    let readable = Recording::open(&partial).map(|r| r.frame_count());
    let _ = Command::new("umount").arg(&mnt).status();
    let err = stderr(&res);
    assert_eq!(res.status.code(), Some(3), "{err}");
    assert!(err.contains("no space left on device"), "{err}");
    assert!(err.contains("run.partial.h5"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        readable.unwrap() > 0,
        "frames committed before the disk filled"
    );
}

#[test]
fn render_validates_before_touching_outputs_and_bounds_series() {
    let dir = tempfile::tempdir().unwrap();
    let scene = portal(dir.path(), 0.05);
    let rec = dir.path().join("run.h5");
    succeed(&mut run_to(&scene, &rec));
    let keep = dir.path().join("keep.png");
    std::fs::write(&keep, "precious").unwrap();
    for args in [
        vec!["--width", "0", "--force"],
        vec!["--time", "99", "--force"],
        vec![],
    ] {
        let res = rubble()
            .arg("render")
            .arg(&rec)
            .arg("--out")
            .arg(&keep)
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(res.status.code(), Some(1), "{args:?}: {}", stderr(&res));
        assert!(!stderr(&res).contains("panicked"), "{}", stderr(&res));
        assert_eq!(
            std::fs::read_to_string(&keep).unwrap(),
            "precious",
            "{args:?}"
        );
    }
    let res = rubble()
        .arg("render")
        .arg(&rec)
        .arg("--out")
        .arg(&rec)
        .arg("--force")
        .output()
        .unwrap();
    assert!(stderr(&res).contains("input"), "{}", stderr(&res));
    assert!(Recording::open(&rec).is_ok());
    for every in ["1e-300", "1e-7"] {
        let frames = dir.path().join(format!("frames-{every}"));
        let res = rubble()
            .arg("render")
            .arg(&rec)
            .args(["--every", every, "--out-dir"])
            .arg(&frames)
            .output()
            .unwrap();
        assert_eq!(res.status.code(), Some(1), "{}", stderr(&res));
        assert!(stderr(&res).contains("frames"), "{}", stderr(&res));
        assert!(!stderr(&res).contains("panicked"));
    }
}

#[test]
fn a_model_too_large_is_refused_with_its_memory_before_generation() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(model("portal-frame.toml"))
        .unwrap()
        .replace(
            "bays_x_m = [6.0]",
            &format!("bays_x_m = {:?}\nbays_y_m = {:?}", [6.0; 20], [6.0; 20]),
        )
        .replace(
            "storeys_m = [3.6]",
            &format!("storeys_m = {:?}", [3.6; 200]),
        );
    let scene = dir.path().join("tower.toml");
    std::fs::write(&scene, text).unwrap();
    let res = rubble()
        .args(["run", "-q"])
        .arg(&scene)
        .arg("-o")
        .arg(dir.path().join("tower.h5"))
        .output()
        .unwrap();
    let err = stderr(&res);
    assert_eq!(res.status.code(), Some(1), "{err}");
    assert!(
        err.contains("GB of memory") && err.contains("blocks"),
        "{err}"
    );
    assert!(!dir.path().join("tower.h5").exists());
}

/// Exports and study reports follow the rule of recordings and pictures:
/// nothing an earlier command left is replaced without `--force`, every file
/// is checked before the first is written, and no temporary file stays.
#[test]
fn exports_and_reports_are_never_written_over_earlier_ones_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let scene = portal(dir.path(), 0.05);
    let rec = dir.path().join("run.h5");
    succeed(&mut run_to(&scene, &rec));
    let (csv, pv) = (dir.path().join("csv"), dir.path().join("pv"));
    let export = |extra: &[&str]| {
        rubble()
            .arg("export")
            .arg(&rec)
            .arg("--csv")
            .arg(&csv)
            .arg("--paraview")
            .arg(&pv)
            .args(extra)
            .output()
            .unwrap()
    };
    assert!(export(&[]).status.success());
    // One file of the ParaView series already there: the CSV files are not
    // touched either, since every name is checked first.
    std::fs::write(csv.join("events.csv"), "mine").unwrap();
    std::fs::remove_file(csv.join("summary.csv")).unwrap();
    let out = export(&[]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("--force"), "{}", stderr(&out));
    assert_eq!(
        std::fs::read_to_string(csv.join("events.csv")).unwrap(),
        "mine"
    );
    assert!(
        !csv.join("summary.csv").exists(),
        "written before the refusal"
    );
    assert!(export(&["--force"]).status.success());
    assert!(
        std::fs::read_to_string(csv.join("events.csv"))
            .unwrap()
            .starts_with("time")
    );
    for folder in [&csv, &pv] {
        for e in std::fs::read_dir(folder).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(
                !name.contains(".partial"),
                "{name} left in {}",
                folder.display()
            );
        }
    }
    // A study report already in its folder is kept, before any case runs.
    let study = dir.path().join("study");
    std::fs::create_dir(&study).unwrap();
    std::fs::write(study.join("README.md"), "earlier study").unwrap();
    let out = rubble()
        .args(["study", "accuracy", "--quick", "-q", "-o"])
        .arg(&study)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("--force"), "{}", stderr(&out));
    assert!(
        String::from_utf8_lossy(&out.stdout).is_empty(),
        "no case ran"
    );
    assert_eq!(
        std::fs::read_to_string(study.join("README.md")).unwrap(),
        "earlier study"
    );
}
