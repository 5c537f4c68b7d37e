//! `rubble run SCENE --resume FILE`: a run stopped by `--stop-at` or killed
//! outright (SIGKILL) continues from its checkpoint into the same recording,
//! which then equals the uninterrupted run's bit for bit; recordings that
//! cannot be resumed are refused with the reason.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use crate::common::{rubble, succeed, wait_for_frame_after};
use crate::recording_bits as bits;

/// The portal frame, settled, shaken by El Centro and kicked at 0.05 s so that
/// springs break and blocks hit each other and the ground.
fn scene(dir: &Path, name: &str, end: f64) -> PathBuf {
    let record = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/ground-motions/RSN6_IMPVALL.I_I-ELC180.AT2"
    );
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/portal-frame.toml"
    ))
    .unwrap()
    .replace("end_time_s = 1.0", &format!("end_time_s = {end}"))
    .replace("output_interval_s = 0.02", "output_interval_s = 0.01")
    .replace("duration_s = 1.0", "duration_s = 0.04")
    .replace("ramp_s = 0.4", "ramp_s = 0.02")
    .replace(
        "spring_failure = true",
        "spring_failure = true\ncontacts = true",
    ) + &format!(
        "\n[ground_motion]\nx = \"{record}\"\ntarget_pga_g = 0.5\n\
         \n[[events]]\nat_s = 0.05\naction = \"impulse\"\n\
         velocity_m_s = [3.0, 0.0, -25.0]\nselect = {{ kind = \"beam\" }}\n"
    );
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn run(scene: &Path) -> Command {
    let mut cmd = rubble();
    cmd.args(["run", "-q", "--checkpoint-every", "3"])
        .arg(scene);
    cmd
}

/// Runs `cmd`, which must fail; returns its standard error.
fn refused(cmd: &mut Command) -> String {
    let out: Output = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "succeeded: {stderr}");
    stderr
}

/// Starts a run to `out` and kills it (SIGKILL) once it has recorded a frame
/// after `after` seconds; returns the temporary file it leaves.
fn kill_after(mut cmd: Command, out: &Path, after: f64) -> PathBuf {
    let mut child = cmd
        .arg("-o")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for_frame_after(out, after);
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!out.exists(), "the run finished before it was killed");
    let partial = engine::record::target::partial_path(out);
    assert!(partial.exists());
    partial
}

#[test]
fn stopped_and_killed_runs_resume_to_the_uninterrupted_recording() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene(dir.path(), "shaken.toml", 0.5);
    let whole = dir.path().join("whole.h5");
    succeed(run(&scene).arg("-o").arg(&whole));

    // Stopped on the command line between two frames, then resumed.
    let stopped = dir.path().join("stopped.h5");
    let said = succeed(
        run(&scene)
            .arg("-o")
            .arg(&stopped)
            .args(["--stop-at", "0.137"]),
    );
    assert!(said.contains("continue with: rubble run"), "{said}");
    let rec = engine::record::Recording::open(&stopped).unwrap();
    assert!(matches!(
        rec.summary().unwrap().status,
        engine::record::RunStatus::Interrupted { .. }
    ));
    drop(rec);
    let said = succeed(run(&scene).arg("--resume").arg(&stopped));
    assert!(said.contains("resuming"), "{said}");
    bits::assert_identical(&whole, &stopped, &bits::WALL_CLOCK);

    // Killed outright: resumed from the last periodic checkpoint, through
    // the temporary file it left.
    let killed = dir.path().join("killed.h5");
    let partial = kill_after(run(&scene), &killed, 0.1);
    succeed(run(&scene).arg("--resume").arg(&partial));
    assert!(!partial.exists(), "the temporary file was moved into place");
    bits::assert_identical(&whole, &killed, &bits::WALL_CLOCK);
}

#[test]
fn recordings_that_cannot_be_resumed_are_refused_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_with(
        &scene(dir.path(), "short0.toml", 0.03),
        "short.toml",
        "at_s = 0.05",
        "at_s = 0.01",
    );
    let other = scene_with(
        &scene,
        "other.toml",
        "target_pga_g = 0.5",
        "target_pga_g = 0.4",
    );

    let complete = dir.path().join("complete.h5");
    succeed(run(&scene).arg("-o").arg(&complete));
    let e = refused(run(&scene).arg("--resume").arg(&complete));
    assert!(e.contains("the run is complete"), "{e}");

    let stopped = dir.path().join("stopped.h5");
    succeed(
        run(&scene)
            .arg("-o")
            .arg(&stopped)
            .args(["--stop-at", "0.01"]),
    );
    let e = refused(run(&other).arg("--resume").arg(&stopped));
    assert!(e.contains("was recorded from another scene"), "{e}");
    let e = refused(
        run(&scene)
            .arg("--resume")
            .arg(&stopped)
            .arg("-o")
            .arg(&complete),
    );
    assert!(e.contains("cannot be used with"), "{e}");

    {
        let f = hdf5::File::open_rw(&stopped).unwrap();
        for slot in ["periodic_0", "periodic_1", "last"] {
            let ds = f.dataset(&format!("checkpoint/state_{slot}")).unwrap();
            let mut bytes = ds.read_raw::<u8>().unwrap();
            if let Some(b) = bytes.get_mut(10) {
                *b ^= 0xff;
                ds.write(&bytes[..]).unwrap();
            }
        }
    }
    let e = refused(run(&scene).arg("--resume").arg(&stopped));
    assert!(e.contains("its checkpoint is corrupt"), "{e}");

    // Killed before any checkpoint: only one at the end was asked for.
    let long = scene_with(&scene, "long.toml", "end_time_s = 0.03", "end_time_s = 5.0");
    let mut bare = rubble();
    bare.args(["run", "-q", "--checkpoint-every", "0"])
        .arg(&long);
    let partial = kill_after(bare, &dir.path().join("bare.h5"), -0.035);
    let e = refused(run(&long).arg("--resume").arg(&partial));
    assert!(e.contains("has no checkpoint"), "{e}");
}

/// A copy of `scene` named `name` with `from` replaced by `to`.
fn scene_with(scene: &Path, name: &str, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(scene).unwrap();
    assert!(text.contains(from));
    let path = scene.with_file_name(name);
    std::fs::write(&path, text.replace(from, to)).unwrap();
    path
}
