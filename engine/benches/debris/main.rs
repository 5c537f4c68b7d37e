//! Debris benchmark: N cuboids 0.3 × 0.3 × 1.0 m,
//! density 2500, dropped from 1.5–3 m in random orientations onto the ground and
//! each other, 3 s at Δt = 1 ms; through rubble's production step (a scene's
//! `[[cuboids.pile]]` run by `Simulation`, `engine::bench::debris`) and through
//! Rapier on the same blocks, in one run. Prints body-steps per second and the
//! same stability figures for both.
//!
//! `cargo bench -p engine --bench debris --features rapier` (sizes 1000 and
//! 5000; others with `-- 200 2000`; `DEBRIS_SECONDS=5` for a longer run).
//! Without the feature only rubble runs: Rapier is a heavy build that the
//! test suite, which runs this benchmark at a smoke size, does without.

use engine::bench::debris::{self, Outcome, Stability};

#[cfg(feature = "rapier")]
mod rapier;

/// Rubble's contact sweeps per island and step (`[contact] max_iterations`).
const SWEEPS: u32 = 50;

fn report(engine: &str, o: &Outcome) {
    let s: &Stability = &o.stability;
    println!(
        "{engine:<22} {:>6} {:>8.2} {:>12.0} {:>11.3e} {:>9.4} {:>9.4} {:>9.2e} {:>6} {:>6} {:>6}",
        o.blocks,
        o.wall,
        o.body_steps_per_second(),
        s.kinetic,
        s.below_ground,
        s.overlap,
        s.drift,
        s.asleep,
        o.cap_hits,
        o.cap_hits_at_rest,
    );
}

fn main() {
    let mut sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    if sizes.is_empty() {
        // `cargo bench` passes --bench; `cargo test --all-targets` runs a smoke size.
        let benching = std::env::args().any(|a| a == "--bench");
        sizes = if benching { vec![1000, 5000] } else { vec![50] };
    }
    let seconds = std::env::var("DEBRIS_SECONDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3.0);
    println!(
        "debris: cuboids {:?} m, density {}, {seconds} s at {} s (rubble: production step, \
         {SWEEPS} sweeps per island; rapier: default solver); rayon threads {}",
        debris::SIZE,
        debris::DENSITY,
        debris::DT,
        rayon::current_num_threads()
    );
    println!(
        "{:<22} {:>6} {:>8} {:>12} {:>11} {:>9} {:>9} {:>9} {:>6} {:>6} {:>6}",
        "engine",
        "blocks",
        "wall s",
        "body-steps/s",
        "KE end J",
        "ground m",
        "overlap m",
        "drift m",
        "asleep",
        "caps",
        "caps@rest"
    );
    for n in sizes {
        let ours = debris::run(n, seconds, SWEEPS);
        report("rubble (all threads)", &ours);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let single = pool.install(|| debris::run(n, seconds, SWEEPS));
        report("rubble (1 thread)", &single);
        compare(n, seconds, &ours, &single);
    }
}

/// Rapier on the same blocks, and the ratios of the two engines.
#[cfg(feature = "rapier")]
fn compare(n: usize, seconds: f64, ours: &Outcome, single: &Outcome) {
    let theirs = rapier::run(n, seconds);
    report("rapier3d-f64 0.36", &theirs);
    println!(
        "  throughput rubble/rapier: {:.2} (all threads), {:.2} (1 thread); second core {:.2}x; \
         final KE rubble/rapier {:.2}",
        theirs.wall / ours.wall,
        theirs.wall / single.wall,
        single.wall / ours.wall,
        ours.stability.kinetic / theirs.stability.kinetic.max(1e-300)
    );
}

/// Without Rapier: the second core's gain only.
#[cfg(not(feature = "rapier"))]
fn compare(_n: usize, _seconds: f64, ours: &Outcome, single: &Outcome) {
    println!(
        "  second core {:.2}x (Rapier's rows: `--features rapier`)",
        single.wall / ours.wall
    );
}
