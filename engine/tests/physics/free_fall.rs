//! With damping off, a frame whose ground-storey columns are all removed falls
//! to the ground in sqrt(2h/g) (docs/validation.md: within 3 %).

use engine::study::{Settings, free_fall};

#[test]
fn storey_removed_frame_reaches_the_ground_in_free_fall_time() {
    let (expected_ms, measured_ms, _) = free_fall::run(&Settings::DEFAULT).unwrap();
    let err = measured_ms / expected_ms - 1.0;
    println!(
        "free fall: expected {expected_ms:.1} ms, measured {measured_ms:.1} ms ({:+.2} %)",
        err * 100.0
    );
    assert!(err.abs() < 0.03, "error {err}");
}

/// At the stable step itself (safety factor 1) the fall used to diverge: the
/// loop shortened the last settling step onto t = 0 and single steps onto
/// output instants, and a Verlet step whose length changes is no longer the
/// scheme the bound is for. At a constant step it falls in free-fall time.
#[test]
fn at_safety_factor_1_the_fall_runs_and_reaches_the_ground_in_time() {
    let settings = Settings {
        safety_factor: 1.0,
        blocks_per_member: 4,
        ..Settings::DEFAULT
    };
    let (expected_ms, measured_ms, steps) = free_fall::run(&settings).unwrap();
    let err = measured_ms / expected_ms - 1.0;
    println!(
        "free fall at safety factor 1: expected {expected_ms:.2} ms, measured {measured_ms:.2} ms ({:+.3} %), {steps} steps",
        err * 100.0
    );
    assert!(err.abs() < 0.01, "error {err}");
}
