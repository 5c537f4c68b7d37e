//! Checkpoint and restart: a run stopped and resumed from its checkpoint
//! writes the recording of the uninterrupted run, bit for bit; recordings that
//! cannot be resumed are refused with the reason.

use crate::common;
use crate::common::recording_bits as bits;
use std::path::Path;
use std::sync::atomic::AtomicBool;

use engine::model::Model;
use engine::pipeline::Simulation;
use engine::record::resume::{ResumeError, latest_checkpoint};
use engine::record::{FrameSink, Recorder, RunStatus, RunSummary};

/// Frames between periodic checkpoints in these runs.
const EVERY: u64 = 4;

/// The portal frame settling under gravity, shaken by El Centro, kicked hard
/// enough at 0.05 s that springs break and blocks hit each other and the
/// ground: every kind of state a checkpoint must carry.
fn scene_text() -> String {
    let record = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/ground-motions/RSN6_IMPVALL.I_I-ELC180.AT2"
    );
    common::portal()
        .replace("end_time_s = 1.0", "end_time_s = 0.2")
        .replace("output_interval_s = 0.02", "output_interval_s = 0.01")
        .replace("duration_s = 1.0", "duration_s = 0.04")
        .replace("ramp_s = 0.4", "ramp_s = 0.02")
        .replace(
            "spring_failure = true",
            "spring_failure = true\ncontacts = true",
        )
        + &format!(
            "\n[ground_motion]\nx = \"{record}\"\ntarget_pga_g = 0.5\n\
             \n[[events]]\nat_s = 0.05\naction = \"impulse\"\n\
             velocity_m_s = [3.0, 0.0, -25.0]\nselect = {{ kind = \"beam\" }}\n"
        )
}

fn build(text: &str) -> Simulation {
    let scene = engine::scene::parse(text, "resume.toml").unwrap_or_else(|e| panic!("{e}"));
    let mut sim = Simulation::new(&scene, Model::from_scene(&scene)).unwrap();
    sim.enable_checkpoints(EVERY);
    sim
}

fn run_into(mut sim: Simulation, recorder: Recorder, stop_at: Option<f64>) -> RunSummary {
    if let Some(t) = stop_at {
        sim.stop_at(t);
    }
    let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(recorder)];
    let summary = sim.run(&mut sinks, &AtomicBool::new(false), &mut |_| {});
    for s in sinks {
        s.finish(&summary).unwrap();
    }
    summary
}

/// A fresh run of `text` to `path`, stopped at `stop_at` if given.
fn fresh(text: &str, path: &Path, stop_at: Option<f64>) -> RunSummary {
    let sim = build(text);
    let recorder = Recorder::create(path, sim.header()).unwrap();
    run_into(sim, recorder, stop_at)
}

/// Resumes the recording at `path` with the scene `text`, stopped again at
/// `stop_at` if given.
fn resume(text: &str, path: &Path, stop_at: Option<f64>) -> RunSummary {
    let mut sim = build(text);
    let (saved, notes) = latest_checkpoint(path, &sim.scene_sha256()).unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    sim.restore(&saved.state, &saved.wall).unwrap();
    let recorder = Recorder::resume(path, sim.header(), &saved, Default::default()).unwrap();
    run_into(sim, recorder, stop_at)
}

/// Runs `text` whole and, to `split`, stopped while settling and at 0.123 s
/// and resumed twice; asserts the two recordings are the same bit for bit.
fn stopped_twice_equals_whole(text: &str, whole: &Path, split: &Path) {
    let done = fresh(text, whole, None);
    assert_eq!(done.status, RunStatus::Completed);

    // Stopped while settling, then between two frames of the main phase
    // (after the kick and the first broken springs), then run to the end.
    let first = fresh(text, split, Some(-0.013));
    assert!(matches!(first.status, RunStatus::Interrupted { time } if time < 0.0));
    let second = resume(text, split, Some(0.123));
    assert!(
        matches!(second.status, RunStatus::Interrupted { time } if (time - 0.123).abs() < 1e-3),
        "{:?}",
        second.status
    );
    let last = resume(text, split, None);
    assert_eq!(last.status, RunStatus::Completed);
    assert_eq!(last.steps, done.steps);

    let compared = bits::assert_identical(whole, split, &bits::WALL_CLOCK);
    assert!(compared > 40, "{compared} datasets compared");
}

/// With the contact solve at its own step (`[contact] max_step_s`), the
/// countdown to the next solve travels with the checkpoint: a run stopped
/// between two solves resumes on the same steps.
#[test]
fn a_run_with_the_longer_contact_step_resumes_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let text = scene_text() + "\n[contact]\nmax_step_s = 1e-3\n";
    let whole = dir.path().join("whole.h5");
    stopped_twice_equals_whole(&text, &whole, &dir.path().join("split.h5"));
    let rec = engine::record::Recording::open(&whole).unwrap();
    let counters = rec.counters_all().unwrap();
    assert!(counters.iter().any(|c| c.contacts > 0), "contacts happened");
}

#[test]
fn a_run_stopped_twice_and_resumed_equals_the_uninterrupted_run_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let text = scene_text();
    let whole = dir.path().join("whole.h5");
    let split = dir.path().join("split.h5");
    stopped_twice_equals_whole(&text, &whole, &split);

    // The scene did exercise what a checkpoint must carry, on both sides of
    // the stop at 0.123 s: broken springs, contacts, events, ground motion.
    let rec = engine::record::Recording::open(&whole).unwrap();
    let times = rec.times().to_vec();
    let counters = rec.counters_all().unwrap();
    let at = |t: f64| times.iter().position(|&x| x >= t).unwrap();
    let (mid, end) = (at(0.12), times.len() - 1);
    assert!(
        counters[mid].broken_springs > 0,
        "springs broke before the stop"
    );
    assert!(
        counters[end].broken_springs > counters[mid].broken_springs,
        "and after it"
    );
    assert!(
        counters[..mid].iter().any(|c| c.contacts > 0),
        "contacts before"
    );
    assert!(
        counters[mid..].iter().any(|c| c.contacts > 0),
        "contacts after"
    );
    assert!(!rec.events().unwrap().is_empty());
    let response = rec.response().unwrap().unwrap();
    assert!(
        response
            .samples
            .iter()
            .any(|s| s.ground_acceleration[0].abs() > 0.01),
        "the ground shook"
    );
}

/// A recording with a damaged state, the hash no longer matching.
fn corrupt(path: &Path, slot: &str) {
    let f = hdf5::File::open_rw(path).unwrap();
    let ds = f.dataset(&format!("checkpoint/state_{slot}")).unwrap();
    let mut bytes = ds.read_raw::<u8>().unwrap();
    if bytes.is_empty() {
        return;
    }
    let k = bytes.len() / 2;
    bytes[k] ^= 0x5a;
    ds.write(&bytes[..]).unwrap();
}

#[test]
fn recordings_that_cannot_be_resumed_are_refused_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let text = scene_text();
    let sha = build(&text).scene_sha256();
    let reason = |path: &Path, scene: &[u8; 32]| -> String {
        match latest_checkpoint(path, scene) {
            Ok(_) => panic!("{}: resumable", path.display()),
            Err(e) => e.to_string(),
        }
    };

    // A short run to its end.
    let short = text
        .replace("end_time_s = 0.2", "end_time_s = 0.02")
        .replace("at_s = 0.05", "at_s = 0.01");
    let complete = dir.path().join("complete.h5");
    fresh(&short, &complete, None);
    let short_sha = build(&short).scene_sha256();
    let e = reason(&complete, &short_sha);
    assert!(e.contains("the run is complete"), "{e}");

    // Stopped, then resumed with another scene (or other records).
    let stopped = dir.path().join("stopped.h5");
    fresh(&short, &stopped, Some(0.005));
    assert!(latest_checkpoint(&stopped, &short_sha).is_ok());
    let e = reason(&stopped, &sha);
    assert!(e.contains("was recorded from another scene"), "{e}");

    // Its checkpoints damaged.
    for slot in ["periodic_0", "periodic_1", "last"] {
        corrupt(&stopped, slot);
    }
    let e = reason(&stopped, &short_sha);
    assert!(
        e.contains("its checkpoint is corrupt") && e.contains("SHA-256"),
        "{e}"
    );

    // Recorded without checkpoints.
    let bare = dir.path().join("bare.h5");
    let scene = engine::scene::parse(&short, "resume.toml").unwrap();
    let mut sim = Simulation::new(&scene, Model::from_scene(&scene)).unwrap();
    sim.stop_at(0.005);
    let recorder = Recorder::create(&bare, sim.header()).unwrap();
    let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(recorder)];
    let summary = sim.run(&mut sinks, &AtomicBool::new(false), &mut |_| {});
    for s in sinks {
        s.finish(&summary).unwrap();
    }
    let e = reason(&bare, &short_sha);
    assert!(e.contains("has no checkpoint"), "{e}");
    assert!(matches!(
        latest_checkpoint(&bare, &short_sha),
        Err(ResumeError::NoCheckpoint { .. })
    ));

    // A state that passes its hash but is not a state of this scene.
    let stopped = dir.path().join("stopped-again.h5");
    fresh(&short, &stopped, Some(0.005));
    let (mut saved, _) = latest_checkpoint(&stopped, &short_sha).unwrap();
    saved.state.truncate(saved.state.len() / 2);
    let mut sim = build(&short);
    let e = sim
        .restore(&saved.state, &saved.wall)
        .unwrap_err()
        .to_string();
    assert!(e.contains("the checkpoint cannot be read"), "{e}");
}

/// A periodic checkpoint half-written when the run died is passed over, and
/// the other one taken.
#[test]
fn a_damaged_periodic_checkpoint_falls_back_to_the_other() {
    let dir = tempfile::tempdir().unwrap();
    let text = scene_text().replace("end_time_s = 0.2", "end_time_s = 0.06");
    let path = dir.path().join("run.h5");
    // Frames at -0.04 .. 0.06 every 0.01: 11; checkpoints after frames 4 and 8.
    fresh(&text, &path, Some(0.055));
    let sha = build(&text).scene_sha256();
    corrupt(&path, "last");
    corrupt(&path, "periodic_0");
    let (saved, notes) = latest_checkpoint(&path, &sha).unwrap();
    assert_eq!((saved.slot, saved.rows.frames), (1, 4), "{notes:?}");
    assert_eq!(notes.len(), 2, "{notes:?}");
}

/// Loose cuboids that fall asleep before the stop and are hit after it: the
/// resumed run takes back which blocks sleep, their groups and still times,
/// and equals the uninterrupted one bit for bit (a sleeper woken by the
/// restore, or a still time restarted, would move differently).
#[test]
fn sleeping_debris_resumes_asleep_bit_for_bit() {
    let half = [0.5, 0.5, 0.25];
    let cuboid = |z: f64, x: f64| {
        format!(
            "[[cuboids.block]]\nsize_m = [{:?}, {:?}, {:?}]\nposition_m = [{x:?}, 0.0, {z:?}]\n",
            2.0 * half[0],
            2.0 * half[1],
            2.0 * half[2]
        )
    };
    let text = format!(
        "[scene]\nname = \"sleeping debris\"\nend_time_s = 1.5\noutput_interval_s = 0.05\n\n\
         [effects]\ngravity = true\nspring_failure = false\ncontacts = true\n\n\
         [settling]\nenabled = false\n\n[time_step]\nstep_s = 0.001\n\n{}{}{}",
        cuboid(half[2], 0.0),
        cuboid(3.0 * half[2], 0.0),
        cuboid(5.0, 0.1)
    );
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole.h5");
    let split = dir.path().join("split.h5");
    assert_eq!(fresh(&text, &whole, None).status, RunStatus::Completed);
    // Stopped at 0.6 s: the stack has slept since 0.3 s, the third block is
    // still falling (it hits at about 0.9 s).
    let first = fresh(&text, &split, Some(0.6));
    assert!(matches!(first.status, RunStatus::Interrupted { .. }));
    let mut probe = build(&text);
    let (saved, _) = latest_checkpoint(&split, &probe.scene_sha256()).unwrap();
    probe.restore(&saved.state, &saved.wall).unwrap();
    probe.step().unwrap();
    assert_eq!(
        probe.world.contact.step.asleep, 2,
        "asleep after the restore"
    );
    assert_eq!(resume(&text, &split, None).status, RunStatus::Completed);
    bits::assert_identical(&whole, &split, &bits::WALL_CLOCK);
    let rec = engine::record::Recording::open(&whole).unwrap();
    let counters = rec.counters_all().unwrap();
    assert!(counters.last().unwrap().contacts > 0, "the hit happened");
}
