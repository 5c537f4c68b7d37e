//! With damping off, a frame whose ground-storey columns are all removed falls
//! to the ground in sqrt(2h/g) (DESIGN §7; issue: within 3 %).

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
