//! `rubble` on damaged recordings: every command that reads a recording a
//! user hands it reads it, refuses it with a clear error naming the file
//! (exit 1), or, where the HDF5 library itself crashes on the file, refuses it
//! as damaged (exit 4, `src/cli/recording_check.rs`). Never a signal, never a
//! panic.
//!
//! The damage is random: byte flips anywhere, byte flips in the HDF5 global
//! heap (the strings of the file's attributes, the one part of the format
//! without a checksum, where a flip makes libhdf5 crash) and truncations, on a
//! seed printed with the results; `RUBBLE_FUZZ_SEED=N` repeats a run.

use crate::common;
use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::{rubble, run_to};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use rayon::prelude::*;

/// Exit status of a recording refused because reading it crashed the HDF5
/// library or did not finish (README, "exit status").
const EXIT_DAMAGED: i32 = 4;

/// The bundled portal frame, short and without settling: a few frames.
fn scene_text() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(root.join("models/portal-frame.toml"))
        .unwrap()
        .replace("end_time_s = 1.0", "end_time_s = 0.05")
        .replace("[settling]\n", "[settling]\nenabled = false\n")
}

/// A folder with the scene and a real recording of it, `good.h5`.
struct Fixture {
    dir: tempfile::TempDir,
    scene: PathBuf,
    good: Vec<u8>,
}

fn fixture() -> Fixture {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("portal.toml");
    std::fs::write(&scene, scene_text()).unwrap();
    let good = dir.path().join("good.h5");
    common::succeed(&mut run_to(&scene, &good));
    let good = std::fs::read(&good).unwrap();
    Fixture { dir, scene, good }
}

/// How a command ended on a damaged file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Outcome {
    Read,
    Refused,
    /// Refused as damaged: the check's child process crashed.
    Crashed,
    /// Refused as damaged: the check's child process did not finish in time
    /// (libhdf5 looping on the damaged file).
    Looped,
}

#[cfg(unix)]
fn signal(out: &Output) -> Option<i32> {
    std::os::unix::process::ExitStatusExt::signal(&out.status)
}

/// Fails unless `out` is a read, a clear refusal naming `file`, or the
/// documented refusal of a damaged file; `case` says how to repeat it.
fn judge(out: &Output, file: &Path, case: &str) -> Outcome {
    let stderr = String::from_utf8_lossy(&out.stderr);
    let name = file.display().to_string();
    assert_eq!(signal(out), None, "{case}: killed by a signal\n{stderr}");
    assert!(!stderr.contains("panicked"), "{case}: a panic\n{stderr}");
    match out.status.code() {
        Some(0) => Outcome::Read,
        Some(1) => {
            assert!(
                stderr.starts_with("error: ") && stderr.contains(&name),
                "{case}: an error that does not name the file\n{stderr}"
            );
            Outcome::Refused
        }
        Some(EXIT_DAMAGED) => {
            let damaged = format!("{name}: the recording is damaged: the HDF5 library ");
            if stderr.contains(&format!("{damaged}crashed reading it (signal ")) {
                Outcome::Crashed
            } else if stderr.contains(&format!("{damaged}did not finish reading it in "))
                && stderr.contains("RUBBLE_CHECK_TIMEOUT_S")
            {
                Outcome::Looped
            } else {
                panic!("{case}: exit {EXIT_DAMAGED} without the message\n{stderr}")
            }
        }
        code => panic!("{case}: exit status {code:?}\n{stderr}"),
    }
}

/// Where a global heap collection of `bytes` starts and ends (HDF5 file
/// format, "Global Heap": the signature "GCOL", version 1, three reserved
/// bytes, then the collection's size in eight bytes).
fn global_heap(bytes: &[u8]) -> std::ops::Range<usize> {
    let at = bytes
        .windows(5)
        .position(|w| w == b"GCOL\x01")
        .expect("a recording keeps its attribute strings in a global heap");
    let size = u64::from_le_bytes(bytes[at + 8..at + 16].try_into().unwrap()) as usize;
    at..(at + size).min(bytes.len())
}

/// Byte `index` of the object with heap index `object` in the global heap
/// (each object: index and reference count in two bytes each, four reserved,
/// its size in eight, then the data padded to eight bytes).
fn heap_object(bytes: &[u8], object: u16) -> usize {
    let heap = global_heap(bytes);
    let mut at = heap.start + 16;
    loop {
        let index = u16::from_le_bytes(bytes[at..at + 2].try_into().unwrap());
        let size = u64::from_le_bytes(bytes[at + 8..at + 16].try_into().unwrap()) as usize;
        if index == object {
            return at;
        }
        assert!(index != 0 && at < heap.end, "no heap object {object}");
        at += 16 + size.div_ceil(8) * 8;
    }
}

/// `good` with the size of the heap object holding the scene text (the
/// longest string) set far past the end of the file.
fn scene_text_too_long(good: &[u8]) -> Vec<u8> {
    let text = scene_text();
    let data = good
        .windows(text.len())
        .position(|w| w == text.as_bytes())
        .expect("the scene text is in the file");
    let mut bad = good.to_vec();
    let object = (1..)
        .map(|k| heap_object(good, k))
        .find(|&at| at + 16 == data)
        .unwrap();
    bad[object + 8..object + 16].copy_from_slice(&(1u64 << 40).to_le_bytes());
    bad
}

/// The commands that read a recording, on `file`; `out` is a folder for their
/// outputs.
fn commands(fx: &Fixture, file: &Path, out: &Path) -> Vec<(String, std::process::Command)> {
    let mut v = Vec::new();
    let mut add = |name: &str, args: &[&std::ffi::OsStr]| {
        let mut cmd = rubble();
        cmd.args(args);
        v.push((name.to_string(), cmd));
    };
    let f = file.as_os_str();
    add("inspect", &["inspect".as_ref(), f]);
    let csv = out.join("csv");
    add(
        "export --csv",
        &["export".as_ref(), f, "--csv".as_ref(), csv.as_os_str()],
    );
    let pv = out.join("pv");
    add(
        "export --paraview",
        &["export".as_ref(), f, "--paraview".as_ref(), pv.as_os_str()],
    );
    let png = out.join("snap.png");
    add(
        "render",
        &[
            "render".as_ref(),
            f,
            "--out".as_ref(),
            png.as_os_str(),
            "--width".as_ref(),
            "64".as_ref(),
            "--height".as_ref(),
            "36".as_ref(),
        ],
    );
    add(
        "view",
        &["view".as_ref(), f, "--smoke-test".as_ref(), "1".as_ref()],
    );
    add(
        "run --resume",
        &[
            "run".as_ref(),
            fx.scene.as_os_str(),
            "--resume".as_ref(),
            f,
            "-q".as_ref(),
        ],
    );
    v
}

/// The damage that made libhdf5 crash in the engine's in-process fuzzer (a
/// string's length in the global heap) crashes the reader for certain; every
/// command refuses the file with exit 4 and the message instead.
#[test]
fn a_recording_that_crashes_the_hdf5_library_is_refused_by_every_command() {
    let fx = fixture();
    let bad = fx.dir.path().join("bad.h5");
    std::fs::write(&bad, scene_text_too_long(&fx.good)).unwrap();
    // The reader itself, as every command ran it before: killed by a signal.
    let child = rubble()
        .args(["__check-recording"])
        .arg(&bad)
        .output()
        .unwrap();
    assert!(
        signal(&child).is_some(),
        "reading the file in process no longer crashes: {:?}",
        child.status
    );
    for (name, mut cmd) in commands(&fx, &bad, &fx.dir.path().join("out")) {
        let out = cmd.output().unwrap();
        assert_eq!(
            judge(&out, &bad, &name),
            Outcome::Crashed,
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // Nothing was written from it.
    assert!(!fx.dir.path().join("out").exists());
}

/// The check passes a sound recording: the commands read it as before.
#[test]
fn an_undamaged_recording_is_read_by_every_command() {
    let fx = fixture();
    let good = fx.dir.path().join("good.h5");
    let mut commands = commands(&fx, &good, &fx.dir.path().join("out"));
    // Not the window (no display needed here) nor a resume (the run is complete).
    commands.truncate(4);
    for (name, mut cmd) in commands {
        let out = cmd.output().unwrap();
        assert_eq!(judge(&out, &good, &name), Outcome::Read, "{name}");
    }
}

/// Strings in a damaged file need not be UTF-8: a member label with a byte
/// that is not (the case a random seed found: the CSV export then built an
/// invalid `str` from it and aborted) is read as text with a replacement
/// character by every command.
#[test]
fn a_label_that_is_not_utf8_is_read_by_every_command() {
    let fx = fixture();
    let mut bytes = fx.good.clone();
    let heap = global_heap(&bytes);
    let at = heap.start
        + bytes[heap.clone()]
            .windows(22)
            .position(|w| w == b"column C(0,0) storey 1")
            .expect("the member labels are in the global heap");
    bytes[at + 1] = 0xFF;
    let bad = fx.dir.path().join("label.h5");
    std::fs::write(&bad, &bytes).unwrap();
    let out_dir = fx.dir.path().join("out");
    let mut commands = commands(&fx, &bad, &out_dir);
    commands.truncate(4);
    for (name, mut cmd) in commands {
        let out = cmd.output().unwrap();
        assert_eq!(judge(&out, &bad, &name), Outcome::Read, "{name}");
    }
    let events = std::fs::read_to_string(out_dir.join("csv/events.csv")).unwrap();
    assert!(events.contains("c\u{FFFD}lumn"), "{events}");
}

/// A check that does not finish in its time limit is stopped, and the file
/// refused as damaged: what a file on which libhdf5 loops gets (one case in
/// about 200 of the global-heap flips below).
#[test]
fn a_check_that_does_not_finish_in_time_refuses_the_file() {
    let fx = fixture();
    let good = fx.dir.path().join("good.h5");
    let out = rubble()
        .arg("inspect")
        .arg(&good)
        .env("RUBBLE_CHECK_TIMEOUT_S", "0.001")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(EXIT_DAMAGED), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "{}: the recording is damaged: the HDF5 library did not finish reading it in 0.001 s",
            good.display()
        )),
        "{stderr}"
    );
    let bad = rubble()
        .arg("inspect")
        .arg(&good)
        .env("RUBBLE_CHECK_TIMEOUT_S", "soon")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("RUBBLE_CHECK_TIMEOUT_S=soon"), "{stderr}");
}

/// The hidden check is not offered to users.
#[test]
fn the_check_is_hidden_from_help() {
    let help = common::succeed(rubble().arg("--help"));
    assert!(!help.contains("check-recording"), "{help}");
}

/// A seed from the environment, or a new one.
fn seed() -> u64 {
    match std::env::var("RUBBLE_FUZZ_SEED") {
        Ok(s) => s
            .trim()
            .parse()
            .expect("RUBBLE_FUZZ_SEED must be an integer"),
        Err(_) => {
            use std::hash::{BuildHasher, Hasher};
            let mut h = std::collections::hash_map::RandomState::new().build_hasher();
            h.write_u128(
                std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .unwrap()
                    .as_nanos(),
            );
            h.finish()
        }
    }
}

/// One damaged copy of the recording.
#[derive(Clone, Debug)]
enum Damage {
    /// Bytes anywhere XORed with a nonzero mask, at fractions of the length.
    Flips(Vec<(f64, u8)>),
    /// Bytes of the global heap XORed.
    HeapFlips(Vec<(f64, u8)>),
    /// The file cut at a fraction of its length.
    Truncate(f64),
}

fn damage() -> impl Strategy<Value = Damage> {
    let flips = || proptest::collection::vec((0.0..1.0f64, 1..=255u8), 1..16);
    prop_oneof![
        3 => flips().prop_map(Damage::Flips),
        2 => flips().prop_map(Damage::HeapFlips),
        1 => (0.0..1.0f64).prop_map(Damage::Truncate),
    ]
}

fn apply(good: &[u8], damage: &Damage) -> Vec<u8> {
    let mut bytes = good.to_vec();
    let flip = |bytes: &mut [u8], range: std::ops::Range<usize>, flips: &[(f64, u8)]| {
        for &(at, mask) in flips {
            let i = range.start + (range.len() as f64 * at) as usize;
            bytes[i.min(range.end - 1)] ^= mask;
        }
    };
    match damage {
        Damage::Flips(f) => flip(&mut bytes, 0..good.len(), f),
        Damage::HeapFlips(f) => flip(&mut bytes, global_heap(good), f),
        Damage::Truncate(cut) => bytes.truncate((good.len() as f64 * cut) as usize),
    }
    bytes
}

/// Cases per run: `rubble inspect` on each, and on every tenth the other
/// commands too (export, render, resume); about 15 s on two busy cores.
const CASES: usize = 120;

#[test]
fn randomly_damaged_recordings_are_read_or_clearly_refused() {
    let seed = seed();
    println!("damaged recordings: seed {seed} (RUBBLE_FUZZ_SEED={seed} repeats these cases)");
    let fx = fixture();
    let mut runner = TestRunner::new(Config {
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    });
    let strategy = damage();
    let cases: Vec<Damage> = (0..CASES)
        .map(|_| strategy.new_tree(&mut runner).unwrap().current())
        .collect();
    let outcomes: Vec<Outcome> = cases
        .par_iter()
        .enumerate()
        .flat_map_iter(|(k, damage)| {
            let file = fx.dir.path().join(format!("case{k}.h5"));
            std::fs::write(&file, apply(&fx.good, damage)).unwrap();
            let out = fx.dir.path().join(format!("out{k}"));
            let mut all = commands(&fx, &file, &out);
            // Some damage makes libhdf5 loop: a short limit keeps such a case
            // to seconds (the check of this small file takes milliseconds).
            for (_, cmd) in &mut all {
                cmd.env("RUBBLE_CHECK_TIMEOUT_S", "10");
            }
            // Every tenth case through every command but the window (which
            // reads as render does, and needs a display once the file passes).
            all.retain(|(name, _)| name != "view");
            all.truncate(if k % 10 == 0 { 5 } else { 1 });
            let case = format!("seed {seed}, case {k} ({damage:?})");
            let judged: Vec<Outcome> = all
                .into_iter()
                .map(|(name, mut cmd)| {
                    judge(&cmd.output().unwrap(), &file, &format!("{case}, {name}"))
                })
                .collect();
            judged.into_iter()
        })
        .collect();
    let count = |o| outcomes.iter().filter(|&&x| x == o).count();
    println!(
        "damaged recordings: {} runs of {CASES} cases: {} read, {} refused with an error, \
         {} refused as damaged (libhdf5 crashed: {}, looped: {}); no signal, no panic",
        outcomes.len(),
        count(Outcome::Read),
        count(Outcome::Refused),
        count(Outcome::Crashed) + count(Outcome::Looped),
        count(Outcome::Crashed),
        count(Outcome::Looped)
    );
}
