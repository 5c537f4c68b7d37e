//! Determinism is a promise: the same scene gives a bit-identical recording
//! whatever the number of threads and however often it is run. Parallel work
//! in the engine writes each block's or spring's result to its own slot and
//! sums in a fixed order, so no result depends on the thread schedule.

use std::path::{Path, PathBuf};

use crate::common::{rubble, succeed};
use crate::recording_bits;

/// A portal frame kicked hard enough to break springs and throw blocks into
/// each other and onto the ground, with contacts on.
fn scene(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/portal-frame.toml"
    ))
    .unwrap()
    .replace("end_time_s = 1.0", "end_time_s = 0.25")
    .replace("[settling]\n", "[settling]\nenabled = false\n")
    .replace(
        "spring_failure = true",
        "spring_failure = true\ncontacts = true",
    ) + "\n[[events]]\nat_s = 0.01\naction = \"impulse\"\nvelocity_m_s = [3.0, 0.0, -25.0]\nselect = { kind = \"beam\" }\n";
    let path = dir.join("kicked.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run(scene: &Path, out: &Path, threads: usize) {
    succeed(
        rubble()
            .env("RAYON_NUM_THREADS", threads.to_string())
            .args(["run", "-q"])
            .arg(scene)
            .arg("-o")
            .arg(out),
    );
}

#[test]
fn recordings_are_bit_identical_for_one_and_two_threads_and_repeated_runs() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene(dir.path());
    let runs = [(1, "one.h5"), (2, "two.h5"), (2, "two-again.h5")];
    for (threads, name) in runs {
        run(&scene, &dir.path().join(name), threads);
    }
    let one = dir.path().join("one.h5");
    let reference = recording_bits::datasets(&one);
    // The scene exercises what could make a run schedule-dependent.
    let counters = &reference
        .iter()
        .find(|(n, _)| n == "frames/counters")
        .expect("frames/counters")
        .1
        .values;
    let last = &counters[counters.len() - 3..];
    assert!(last[0] > 0, "springs broke: {last:?}");
    assert!(
        counters.chunks(3).any(|c| c[2] > 0),
        "blocks came into contact"
    );
    let measured: Vec<&str> = recording_bits::WALL_CLOCK
        .into_iter()
        .filter(|w| reference.iter().any(|(n, _)| n == w))
        .collect();
    for (_, name) in &runs[1..] {
        let compared = recording_bits::assert_identical(&one, &dir.path().join(name), &measured);
        assert!(compared > 40, "{name}: only {compared} datasets compared");
    }
}
