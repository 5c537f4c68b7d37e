//! Recording throughput and seek time on a large recording.
//!
//! `cargo bench -p engine --bench recording` writes a recording of 5000 blocks,
//! 100 000 springs and 2000 frames (about 1 GB of frame data before compression)
//! to a temporary directory, reports the write rate and file size, then measures
//! reading one frame chosen at random, as the viewer's timeline does.
//! `RUBBLE_BENCH_BLOCKS` and `RUBBLE_BENCH_FRAMES` change the size. Run as a test
//! (`cargo test --benches`) it uses a tiny recording.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use engine::record::{
    BlockRecord, Counters, Energies, Frame, FrameSink, InterfaceRecord, MemberKind, MemberRecord,
    ModelRecord, Recorder, Recording, RecordingHeader, RunStatus, RunSummary, SpringKind,
    SpringRecord,
};

const SPRINGS_PER_INTERFACE: usize = 20;

fn env_or(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// A tower of `n` blocks, each tied to the one below.
fn header(n: usize) -> RecordingHeader {
    let blocks = (0..n)
        .map(|i| BlockRecord {
            half_extents: [0.25, 0.25, 0.5],
            mass: 1000.0,
            kind: if i == 0 {
                MemberKind::Foundation
            } else {
                MemberKind::Column
            },
            member: i as u32,
            storey: i as u32,
            grid: [0, 0],
            kinematic: i == 0,
        })
        .collect();
    let interfaces: Vec<InterfaceRecord> = (1..n)
        .map(|i| InterfaceRecord {
            block_a: i as u32 - 1,
            block_b: i as u32,
            spring_start: ((i - 1) * SPRINGS_PER_INTERFACE) as u32,
            spring_count: SPRINGS_PER_INTERFACE as u32,
        })
        .collect();
    let springs = (0..interfaces.len() * SPRINGS_PER_INTERFACE)
        .map(|s| SpringRecord {
            interface: (s / SPRINGS_PER_INTERFACE) as u32,
            kind: SpringKind::ALL[s % 3],
            local: [0.1, 0.1],
            area: 1e-3,
        })
        .collect();
    RecordingHeader {
        scene_name: "bench tower".into(),
        scene_text: String::new(),
        model: ModelRecord {
            blocks,
            interfaces,
            springs,
            members: vec![MemberRecord {
                kind: MemberKind::Column,
                label: "tower".into(),
            }],
            initial_positions: (0..n).map(|i| [0.0, 0.0, i as f64]).collect(),
        },
        output_interval: 0.01,
        ground_motion: None,
    }
}

/// Smooth motion plus round-off-sized noise, like simulated state.
fn frame(header: &RecordingHeader, k: usize, seed: &mut u64) -> Frame {
    let mut noise = || {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64 * 1e-9
    };
    let t = k as f64 * header.output_interval;
    let n = header.model.blocks.len();
    let s = header.model.springs.len();
    let sway = |i: usize| 0.01 * i as f64 * (7.0 * t).sin();
    Frame {
        time: t,
        positions: (0..n)
            .map(|i| [sway(i) + noise(), noise(), i as f64 - 0.001 * t + noise()])
            .collect(),
        orientations: (0..n)
            .map(|i| {
                let a = 0.5 * 0.01 * (7.0 * t).sin() + noise() + 1e-6 * i as f64;
                [0.0, a.sin(), 0.0, a.cos()]
            })
            .collect(),
        velocities: (0..n)
            .map(|i| {
                [
                    0.07 * i as f64 * (7.0 * t).cos() + noise(),
                    noise(),
                    noise(),
                ]
            })
            .collect(),
        block_damage: (0..n)
            .map(|i| if i * 2000 < k * n { 0.1 } else { 0.0 })
            .collect(),
        block_state: (0..n).map(|i| u8::from(i * 2000 < k * n)).collect(),
        spring_states: (0..s).map(|j| u8::from(j * 2000 < k * s) * 4).collect(),
        energies: Energies::from_array([t; 8]),
        counters: Counters::default(),
        balance_error: 1e-6 * t,
    }
}

fn bench(c: &mut Criterion) {
    // `cargo test --all-targets` runs benches once without `--bench`: keep it small.
    let benching = std::env::args().any(|a| a == "--bench");
    let blocks = env_or("RUBBLE_BENCH_BLOCKS", if benching { 5000 } else { 20 });
    let frames = env_or("RUBBLE_BENCH_FRAMES", if benching { 2000 } else { 5 });
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("bench.h5");
    let header = header(blocks);

    let start = Instant::now();
    let mut recorder = Recorder::create(&path, &header).expect("create");
    let mut seed = 1;
    let mut raw_bytes = 0usize;
    for k in 0..frames {
        let f = frame(&header, k, &mut seed);
        raw_bytes += f.positions.len() * 80 + f.block_state.len() * 5 + f.spring_states.len();
        recorder.frame(f).expect("frame");
    }
    let summary = RunSummary {
        status: RunStatus::Completed,
        steps: frames as u64,
        wall_seconds: 0.0,
        time_step: 1e-5,
        end_time: frames as f64 * header.output_interval,
        broken_springs: 0,
        separations: 0,
        energy_error: 0.0,
        stages: vec![],
        metrics: vec![],
        debris: None,
    };
    Box::new(recorder).finish(&summary).expect("finish");
    let seconds = start.elapsed().as_secs_f64();
    let size = std::fs::metadata(&path).expect("size").len();
    eprintln!(
        "recording: {blocks} blocks, {} springs, {frames} frames; {:.0} MB of frame data \
         written in {seconds:.1} s ({:.0} frames/s, {:.0} MB/s); file {:.0} MB ({:.0} % of raw)",
        header.model.springs.len(),
        raw_bytes as f64 / 1e6,
        frames as f64 / seconds,
        raw_bytes as f64 / 1e6 / seconds,
        size as f64 / 1e6,
        100.0 * size as f64 / raw_bytes as f64
    );

    let start = Instant::now();
    let recording = Recording::open(&path).expect("open");
    eprintln!("open: {:.1} ms", start.elapsed().as_secs_f64() * 1e3);
    let mut pick = 12345u64;
    c.bench_function("seek a random frame", |b| {
        b.iter(|| {
            pick = pick.wrapping_mul(6364136223846793005).wrapping_add(1);
            let k = (pick >> 33) as usize % frames;
            black_box(recording.frame(k).expect("frame"))
        })
    });
    c.bench_function("energies of every frame", |b| {
        b.iter(|| black_box(recording.energies_all().expect("energies")))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = bench
}
criterion_main!(benches);
