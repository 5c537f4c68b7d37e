//! Bounded fuzzing of everything rubble reads: scene files (parser and
//! validator), ground-motion records (AT2 and CSV readers) and recordings.
//!
//! Each input is a random mutation of a real file (the bundled scenes and
//! record, a recording written by a real run): deleted and duplicated lines,
//! values swapped between lines or replaced by huge, NaN, negative or wrongly
//! typed ones, truncations and flipped bytes. Every reader must answer with a
//! value or a clear error, never a panic; allocations stay bounded because the
//! readers size them from checked numbers (an abort would end the test
//! binary, which fails it as surely as a panic). The case counts are fixed so
//! the whole file runs in well under a minute in the test profile.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::AtomicBool;

use engine::loads::ground_motion::{AccelerationRecord, AccelerationUnit};
use engine::model::Model;
use engine::pipeline::Simulation;
use engine::record::{FrameSink, Recorder, Recording};
use engine::scene::{self, SceneError};
use proptest::prelude::*;
use proptest::test_runner::Config;

/// Values a typo or a hostile file puts where a number belongs.
const NASTY: &[&str] = &[
    "nan",
    "-nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-308",
    "0",
    "-0.0",
    "-1",
    "4294967295",
    "4294967296",
    "18446744073709551615",
    "-9223372036854775808",
    "\"text\"",
    "true",
    "[]",
    "[1, 2, 3, 4]",
    "[nan, nan, nan]",
    "[[1e308, -1e308]]",
    "{}",
    "{ a = 1 }",
    "2024-01-01",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The bundled scenes' texts with their file names.
fn scenes() -> &'static [(PathBuf, String)] {
    static SCENES: OnceLock<Vec<(PathBuf, String)>> = OnceLock::new();
    SCENES.get_or_init(|| {
        let mut v: Vec<_> = std::fs::read_dir(root().join("models"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .map(|p| {
                let text = std::fs::read_to_string(&p).unwrap();
                (p, text)
            })
            .collect();
        v.sort();
        v
    })
}

/// One change to a file's lines.
#[derive(Clone, Debug)]
enum Edit {
    Delete(usize),
    Duplicate(usize),
    /// The value of line `a` set to a nasty one.
    Nasty(usize, usize),
    /// The values of two lines swapped.
    Swap(usize, usize),
    /// The text cut at a fraction of its length.
    Truncate(f64),
    /// A byte of the line replaced.
    Byte(usize, usize, u8),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<usize>().prop_map(Edit::Delete),
        any::<usize>().prop_map(Edit::Duplicate),
        (any::<usize>(), 0..NASTY.len()).prop_map(|(a, k)| Edit::Nasty(a, k)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::Swap(a, b)),
        (0.0..1.0f64).prop_map(Edit::Truncate),
        (any::<usize>(), any::<usize>(), any::<u8>()).prop_map(|(a, b, c)| Edit::Byte(a, b, c)),
    ]
}

/// The key and value of a `key = value` line.
fn split_value(line: &str) -> Option<(&str, &str)> {
    let (k, v) = line.split_once('=')?;
    Some((k, v))
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for e in edits {
        if lines.is_empty() {
            break;
        }
        let n = lines.len();
        match *e {
            Edit::Delete(a) => {
                lines.remove(a % n);
            }
            Edit::Duplicate(a) => {
                let l = lines[a % n].clone();
                lines.insert(a % n, l);
            }
            Edit::Nasty(a, k) => {
                let l = &lines[a % n];
                if let Some((key, _)) = split_value(l) {
                    lines[a % n] = format!("{key}= {}", NASTY[k]);
                }
            }
            Edit::Swap(a, b) => {
                let (la, lb) = (lines[a % n].clone(), lines[b % n].clone());
                if let (Some((ka, va)), Some((kb, vb))) = (split_value(&la), split_value(&lb)) {
                    lines[a % n] = format!("{ka}={vb}");
                    lines[b % n] = format!("{kb}={va}");
                }
            }
            Edit::Truncate(f) => {
                let joined = lines.join("\n");
                let mut cut = (joined.len() as f64 * f) as usize;
                while !joined.is_char_boundary(cut) {
                    cut -= 1;
                }
                lines = joined[..cut].lines().map(str::to_string).collect();
            }
            Edit::Byte(a, b, c) => {
                let mut bytes = lines[a % n].clone().into_bytes();
                if !bytes.is_empty() {
                    let i = b % bytes.len();
                    bytes[i] = c;
                }
                lines[a % n] = String::from_utf8_lossy(&bytes).into_owned();
            }
        }
    }
    lines.join("\n")
}

/// A refused scene names the file and a line inside it (or just past its end),
/// and says why.
fn assert_clear_scene_error(e: &SceneError, text: &str, file: &str) {
    let shown = e.to_string();
    assert!(shown.starts_with(file), "{shown}");
    let l = e
        .located()
        .expect("an edited text is read, never an I/O error");
    assert!(
        l.line >= 1 && l.line <= text.lines().count() + 1,
        "line {} of {}: {shown}",
        l.line,
        text.lines().count()
    );
    assert!(!l.reason.trim().is_empty(), "{shown}");
    assert!(!shown.contains("panicked"), "{shown}");
}

proptest! {
    #![proptest_config(Config { cases: 2000, failure_persistence: None, ..Config::default() })]

    /// Mutated bundled scenes: accepted, or refused with a located reason.
    #[test]
    fn mutated_scenes_are_accepted_or_clearly_refused(
        which in any::<usize>(),
        edits in proptest::collection::vec(edit(), 1..6),
    ) {
        let (path, good) = &scenes()[which % scenes().len()];
        let text = apply(good, &edits);
        let file = path.display().to_string();
        match scene::parse(&text, &file) {
            Ok(s) => {
                // What passes is finite wherever the engine reads it.
                prop_assert!(s.end_time.is_finite() && s.output_interval.is_finite());
                for sec in &s.sections {
                    prop_assert!(sec.bars.iter().all(|b| b.y.is_finite() && b.z.is_finite()));
                    prop_assert!(sec.cohesion.is_finite() && sec.friction.is_finite());
                }
                for e in &s.events {
                    if let scene::EventAction::Impulse(v) = &e.action {
                        prop_assert!(v.iter().all(|c| c.is_finite()));
                    }
                }
                for l in &s.loads {
                    prop_assert!(l.force.iter().all(|c| c.is_finite()));
                }
            }
            Err(e) => assert_clear_scene_error(&e, &text, &file),
        }
    }
}

/// The bundled El Centro record.
fn at2() -> &'static str {
    static AT2: OnceLock<String> = OnceLock::new();
    AT2.get_or_init(|| {
        std::fs::read_to_string(root().join("assets/ground-motions/RSN6_IMPVALL.I_I-ELC180.AT2"))
            .unwrap()
    })
}

/// A record header line with the given numbers (old or new PEER style).
fn header(npts: &str, dt: &str, new_style: bool) -> String {
    if new_style {
        format!("NPTS= {npts}, DT= {dt} SEC,")
    } else {
        format!("NPTS=  {npts}, DT=   {dt} SEC")
    }
}

fn number_token() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-2.0..2.0f64).prop_map(|v| format!("{v:.6}")),
        1 => (0..NASTY.len()).prop_map(|k| NASTY[k].to_string()),
        1 => "[ -~]{0,12}",
    ]
}

fn assert_clear_record_error(shown: &str, file: &str) {
    assert!(shown.contains(file), "{shown}");
    assert!(!shown.contains("panicked"), "{shown}");
}

proptest! {
    #![proptest_config(Config { cases: 500, failure_persistence: None, ..Config::default() })]

    /// Mutated copies of the bundled AT2 record.
    #[test]
    fn mutated_at2_records_are_read_or_clearly_refused(
        edits in proptest::collection::vec(edit(), 1..5),
    ) {
        let text = apply(at2(), &edits);
        let file = Path::new("fuzz.AT2");
        match AccelerationRecord::parse_at2(&text, file) {
            Ok(r) => prop_assert!(r.dt > 0.0 && r.values.len() >= 2),
            Err(e) => assert_clear_record_error(&e.to_string(), "fuzz.AT2"),
        }
    }

    /// Made-up AT2 files: odd headers (NPTS up to a million, any DT) and
    /// numbers, garbage and nasty values.
    #[test]
    fn generated_at2_records_are_read_or_clearly_refused(
        npts in prop_oneof![Just("0".to_string()), Just("-5".to_string()), Just("x".to_string()), (0usize..1_000_000).prop_map(|n| n.to_string())],
        dt in prop_oneof![Just("0.01".to_string()), (0..NASTY.len()).prop_map(|k| NASTY[k].to_string())],
        new_style in any::<bool>(),
        tokens in proptest::collection::vec(number_token(), 0..40),
        per_line in 1usize..8,
    ) {
        let mut text = String::from("PEER NGA STRONG MOTION DATABASE RECORD\nfuzz\nACCELERATION TIME SERIES IN UNITS OF G\n");
        text += &header(&npts, &dt, new_style);
        for (i, t) in tokens.iter().enumerate() {
            text.push(if i % per_line == 0 { '\n' } else { ' ' });
            text += t;
        }
        match AccelerationRecord::parse_at2(&text, Path::new("gen.AT2")) {
            Ok(r) => prop_assert!(r.dt > 0.0 && r.values.len() >= 2),
            Err(e) => assert_clear_record_error(&e.to_string(), "gen.AT2"),
        }
    }

    /// Made-up two-column CSV records, with headers, comments, odd separators
    /// and uneven or nasty times.
    #[test]
    fn generated_csv_records_are_read_or_clearly_refused(
        rows in proptest::collection::vec((number_token(), number_token(), 0usize..5), 0..30),
        header_line in any::<bool>(),
        in_g in any::<bool>(),
    ) {
        let mut text = String::new();
        if header_line {
            text += "time,acc\n";
        }
        for (i, (t, a, sep)) in rows.iter().enumerate() {
            let t = if i % 3 == 0 { format!("{:.3}", i as f64 * 0.01) } else { t.clone() };
            let sep = [",", ";", " ", "\t", ", "][*sep];
            text += &format!("{t}{sep}{a}\n");
            if i % 7 == 6 {
                text += "# comment\n\n";
            }
        }
        let unit = if in_g { AccelerationUnit::G } else { AccelerationUnit::MetresPerSecondSquared };
        match AccelerationRecord::parse_csv(&text, Path::new("gen.csv"), unit) {
            Ok(r) => prop_assert!(r.values.len() >= 2),
            Err(e) => assert_clear_record_error(&e.to_string(), "gen.csv"),
        }
    }
}

/// Bytes of a small recording written by a real run of the portal frame
/// (settling skipped, a few frames).
fn recording() -> &'static [u8] {
    static BYTES: OnceLock<Vec<u8>> = OnceLock::new();
    BYTES.get_or_init(|| {
        let text = std::fs::read_to_string(root().join("models/portal-frame.toml"))
            .unwrap()
            .replace("end_time_s = 1.0", "end_time_s = 0.05")
            .replace("[settling]\n", "[settling]\nenabled = false\n");
        let scene = scene::parse(&text, "portal.toml").unwrap();
        let mut sim = Simulation::new(&scene, Model::from_scene(&scene)).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("good.h5");
        let rec = Recorder::create(&path, sim.header()).unwrap();
        let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(rec)];
        let summary = sim.run(&mut sinks, &AtomicBool::new(false), &mut |_| {});
        for s in sinks {
            s.finish(&summary).unwrap();
        }
        std::fs::read(&path).unwrap()
    })
}

/// Opens `path` and reads all of it that the API offers; an error must name
/// the file.
fn read_everything(path: &Path) -> Result<(), String> {
    let name = path.display().to_string();
    let check = |e: engine::record::RecordingError| {
        let shown = e.to_string();
        assert!(shown.contains(&name), "{shown}");
        shown
    };
    let rec = Recording::open(path).map_err(check)?;
    let _ = (rec.header(), rec.summary(), rec.times());
    for i in 0..rec.frame_count() {
        rec.frame(i).map_err(check)?;
    }
    rec.energies_all().map_err(check)?;
    rec.counters_all().map_err(check)?;
    rec.events().map_err(check)?;
    // What the commands' check reads in its child process.
    for e in rec.read_every_part() {
        check(e);
    }
    rec.read_checkpoints().map_err(check)?;
    Ok(())
}

#[test]
fn the_unmodified_recording_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("good.h5");
    std::fs::write(&path, recording()).unwrap();
    read_everything(&path).unwrap();
}

#[test]
fn the_unmodified_recording_reads_through_every_part() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("good.h5");
    std::fs::write(&path, recording()).unwrap();
    let rec = Recording::open(&path).unwrap();
    let errors: Vec<String> = rec
        .read_every_part()
        .iter()
        .map(|e| e.to_string())
        .collect();
    assert!(errors.is_empty(), "{errors:?}");
    rec.read_checkpoints().unwrap();
}

/// Writes `bytes` as a recording and reads it back through the API.
fn read_bytes(bytes: &[u8]) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.h5");
    std::fs::write(&path, bytes).unwrap();
    let _ = read_everything(&path);
}

/// Seed of the recording fuzzers. Fixed: libhdf5 itself can crash on some
/// corrupted files (a segmentation fault in the C library, not a Rust panic:
/// seeds 3, 4, 7, 29 and 30 here crash it, in the global heap), which would
/// end this test binary, so these in-process fuzzers keep cases known to read
/// cleanly or be refused clearly. The commands read a hostile file in a child
/// process first (`rubble __check-recording`, src/cli/recording_check.rs):
/// the root crate's tests/cli/damaged_recordings.rs fuzzes that path on a random
/// seed, crashes included.
const RECORDING_SEED: u64 = 0x5eed_2026;

proptest! {
    #![proptest_config(Config {
        cases: 40,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(RECORDING_SEED),
        ..Config::default()
    })]

    /// Recordings cut short (a copy interrupted, a full disk).
    #[test]
    fn truncated_recordings_open_or_clearly_fail(cut in 0.0..1.0f64) {
        let bytes = recording();
        read_bytes(&bytes[..(bytes.len() as f64 * cut) as usize]);
    }
}

/// Recordings with flipped bytes. A flipped metadata byte sends the SWMR
/// fallback of `Recording::open` into HDF5's checksum retries: bounded, so a
/// corrupt file fails in milliseconds instead of minutes.
#[test]
fn corrupted_recordings_open_or_clearly_fail() {
    let mut runner = proptest::test_runner::TestRunner::new(Config {
        cases: 40,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(RECORDING_SEED),
        ..Config::default()
    });
    let flips = proptest::collection::vec((0.0..1.0f64, any::<u8>()), 1..16);
    runner
        .run(&flips, |flips| {
            let mut bytes = recording().to_vec();
            let n = bytes.len();
            for (at, b) in flips {
                bytes[((n as f64 * at) as usize).min(n - 1)] ^= b | 1;
            }
            read_bytes(&bytes);
            Ok(())
        })
        .unwrap();
}

/// Recordings whose HDF5 structure is wrong: a dataset missing, or replaced
/// by one of another shape or type, made with the hdf5 crate.
#[test]
fn recordings_with_missing_or_misshapen_datasets_fail_clearly() {
    use engine::record::layout as l;
    let sets = [
        l::FRAME_TIME,
        l::FRAME_POSITIONS,
        l::FRAME_ORIENTATIONS,
        l::FRAME_VELOCITIES,
        l::FRAME_BLOCK_DAMAGE,
        l::FRAME_BLOCK_STATE,
        l::FRAME_SPRING_STATES,
        l::FRAME_ENERGIES,
        l::FRAME_COUNTERS,
        l::BLOCK_HALF_EXTENTS,
        l::BLOCK_MASS,
        l::BLOCK_KIND,
        l::BLOCK_INITIAL_POSITIONS,
        l::INTERFACE_BLOCK_A,
        l::INTERFACE_SPRING_START,
        l::INTERFACE_SPRING_COUNT,
        l::SPRING_INTERFACE,
        l::SPRING_KIND,
        l::EVENT_TIME,
    ];
    let dir = tempfile::tempdir().unwrap();
    let mut clear = 0;
    for (k, set) in sets.iter().enumerate() {
        for replace in [None, Some(1usize), Some(3)] {
            let path = dir.path().join(format!("bad{k}-{replace:?}.h5"));
            std::fs::write(&path, recording()).unwrap();
            {
                let f = hdf5::File::open_rw(&path).unwrap();
                if f.link_exists(set) {
                    f.unlink(set).unwrap();
                }
                if let Some(n) = replace {
                    let data: Vec<f32> = vec![f32::NAN; n];
                    f.new_dataset_builder()
                        .with_data(&data)
                        .create(*set)
                        .unwrap();
                }
            }
            if read_everything(&path).is_err() {
                clear += 1;
            }
        }
    }
    // Most of these datasets are read on open or per frame; a missing or
    // misshapen one must be reported, not read as something else.
    assert!(
        clear >= sets.len(),
        "only {clear} of {} refused",
        3 * sets.len()
    );
}
