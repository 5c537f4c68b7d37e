//! Tests of the contact solver on its own, without an integrator: the pair
//! filter decides which pairs are tested. The known-answer tests of the stage
//! (drops, slides, stacks, impacts) run the production step on scenes of loose
//! cuboids: engine/tests/physics/contact.rs.

use nalgebra::Vector3;

use super::*;
use crate::model::{BlockInfo, BlockSet};
use crate::record::MemberKind;

/// Adds a dynamic concrete block (density 2500) and returns its index.
fn add(blocks: &mut BlockSet, centre: [f64; 3], half: [f64; 3]) -> usize {
    let h = Vector3::from(half);
    let mass = 2500.0 * 8.0 * h.x * h.y * h.z;
    let info = BlockInfo {
        kind: MemberKind::Column,
        member: 0,
        storey: 0,
        grid: [0, 0],
    };
    blocks.push(Vector3::from(centre), h, mass, false, info)
}

/// While no interface has separated the stage does no work, even on overlapping blocks.
#[test]
fn inactive_filter_does_nothing() {
    let mut blocks = BlockSet::default();
    add(&mut blocks, [0.0, 0.0, 0.2], [0.5, 0.5, 0.25]);
    add(&mut blocks, [0.0, 0.0, 0.6], [0.5, 0.5, 0.25]);
    blocks.velocity[1].z = -1.0;
    let mut filter = PairFilter::new(2);
    filter.bond(0, 1);
    let mut solver = ContactSolver::new(ContactParams::default());
    let before = blocks.clone();
    let s = solver.step(&mut blocks, &filter, &GroundPlane::at(0.0), 1e-3);
    assert_eq!(s, ContactStats::default());
    assert_eq!(blocks.velocity, before.velocity);
    // Separated from its neighbour, the block is stopped by it and the ground.
    filter.separate(0, 1);
    let s = solver.step(&mut blocks, &filter, &GroundPlane::at(0.0), 1e-3);
    assert!(s.contacts > 0 && s.impacts > 0);
}

/// Bonded neighbours are never tested, even when they overlap.
#[test]
fn bonded_pairs_are_not_tested() {
    let mut blocks = BlockSet::default();
    add(&mut blocks, [0.0, 0.0, 2.0], [0.5, 0.5, 0.25]);
    add(&mut blocks, [0.0, 0.0, 2.45], [0.5, 0.5, 0.25]);
    add(&mut blocks, [5.0, 0.0, 2.0], [0.5, 0.5, 0.25]);
    let mut filter = PairFilter::new(3);
    filter.bond(0, 1);
    filter.activate();
    let mut solver = ContactSolver::new(ContactParams::default());
    let s = solver.step(&mut blocks, &filter, &GroundPlane::at(0.0), 1e-3);
    assert_eq!(s.contacts, 0);
    filter.separate(0, 1);
    let s = solver.step(&mut blocks, &filter, &GroundPlane::at(0.0), 1e-3);
    assert_eq!(s.contacts, 4);
}

/// A block still tied by springs never sleeps: two bonded blocks lying still
/// on the ground stay awake while a free one beside them falls asleep after
/// the sleep time.
#[test]
fn bonded_blocks_never_sleep() {
    let mut blocks = BlockSet::default();
    add(&mut blocks, [0.0, 0.0, 0.25], [0.5, 0.5, 0.25]);
    add(&mut blocks, [1.5, 0.0, 0.25], [0.5, 0.5, 0.25]);
    add(&mut blocks, [5.0, 0.0, 0.25], [0.5, 0.5, 0.25]);
    let mut filter = PairFilter::new(3);
    filter.bond(0, 1);
    filter.activate();
    let params = ContactParams::default();
    let mut solver = ContactSolver::new(params);
    let dt = 1e-3;
    let mut s = ContactStats::default();
    for _ in 0..(1.5 * params.sleep_time / dt) as usize {
        s = solver.step(&mut blocks, &filter, &GroundPlane::at(0.0), dt);
    }
    assert_eq!(s.asleep, 1);
    assert!(solver.is_asleep(2) && !solver.is_asleep(0) && !solver.is_asleep(1));
    // Once the bond is gone, they sleep too.
    filter.separate(0, 1);
    for _ in 0..(1.5 * params.sleep_time / dt) as usize {
        s = solver.step(&mut blocks, &filter, &GroundPlane::at(0.0), dt);
    }
    assert_eq!(s.asleep, 3);
}
