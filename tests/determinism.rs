//! Determinism is a promise: the same scene gives a bit-identical recording
//! whatever the number of threads and however often it is run. Parallel work
//! in the engine writes each block's or spring's result to its own slot and
//! sums in a fixed order, so no result depends on the thread schedule.

mod common;

use std::path::{Path, PathBuf};

use common::{rubble, succeed};
use hdf5::types::{FloatSize, TypeDescriptor};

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

/// Every dataset of the `frames` and `events` groups as raw bits, by name.
fn bits(path: &Path) -> Vec<(String, Vec<u64>)> {
    let f = hdf5::File::open(path).unwrap();
    let mut out = Vec::new();
    for group in ["frames", "events"] {
        let Ok(g) = f.group(group) else { continue };
        let mut names = g.member_names().unwrap();
        names.sort();
        for name in names {
            let Ok(ds) = g.dataset(&name) else { continue };
            let desc = ds.dtype().unwrap().to_descriptor().unwrap();
            let data: Vec<u64> = match desc {
                TypeDescriptor::Float(FloatSize::U8) => ds
                    .read_raw::<f64>()
                    .unwrap()
                    .iter()
                    .map(|v| v.to_bits())
                    .collect(),
                TypeDescriptor::Float(FloatSize::U4) => ds
                    .read_raw::<f32>()
                    .unwrap()
                    .iter()
                    .map(|v| v.to_bits() as u64)
                    .collect(),
                TypeDescriptor::Integer(_) => ds
                    .read_raw::<i64>()
                    .unwrap()
                    .iter()
                    .map(|&v| v as u64)
                    .collect(),
                TypeDescriptor::Unsigned(_) | TypeDescriptor::Boolean => {
                    ds.read_raw::<u64>().unwrap()
                }
                other => panic!("{group}/{name}: dataset of type {other:?} not compared"),
            };
            out.push((format!("{group}/{name}"), data));
        }
    }
    out
}

#[test]
fn recordings_are_bit_identical_for_one_and_two_threads_and_repeated_runs() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene(dir.path());
    let runs = [(1, "one.h5"), (2, "two.h5"), (2, "two-again.h5")];
    for (threads, name) in runs {
        run(&scene, &dir.path().join(name), threads);
    }
    let reference = bits(&dir.path().join("one.h5"));
    // The scene exercises what could make a run schedule-dependent.
    let counters = &reference
        .iter()
        .find(|(n, _)| n == "frames/counters")
        .expect("frames/counters")
        .1;
    let last = &counters[counters.len() - 3..];
    assert!(last[0] > 0, "springs broke: {last:?}");
    assert!(
        counters.chunks(3).any(|c| c[2] > 0),
        "blocks came into contact"
    );
    assert!(reference.iter().any(|(n, _)| n == "frames/positions"));
    for (_, name) in &runs[1..] {
        let other = bits(&dir.path().join(name));
        assert_eq!(
            reference.iter().map(|(n, _)| n).collect::<Vec<_>>(),
            other.iter().map(|(n, _)| n).collect::<Vec<_>>(),
            "{name}: the same datasets"
        );
        for ((set, a), (_, b)) in reference.iter().zip(&other) {
            assert_eq!(a.len(), b.len(), "{name}: {set} has as many values");
            if let Some(i) = a.iter().zip(b).position(|(x, y)| x != y) {
                panic!("{name}: {set} differs from the one-thread run at value {i}");
            }
        }
    }
}
