//! A portal frame settles to static equilibrium under gravity (docs/validation.md).

use crate::common;
use engine::record::MemberKind;

use crate::common::portal;

#[test]
fn portal_frame_settles_to_static_equilibrium_without_drift() {
    let mut sim = common::build(&portal());
    let stop = std::sync::atomic::AtomicBool::new(false);
    let weight: f64 = {
        let b = &sim.world.bodies.blocks;
        (0..b.len())
            .filter(|&i| !b.kinematic[i])
            .map(|i| b.mass[i])
            .sum::<f64>()
            * engine::scene::G
    };
    // Settle, then record the pose at t = 0 and run on for 1 s.
    let text = portal().replace("end_time_s = 1.0", "end_time_s = 0.02");
    let mut settled = common::build(&text);
    settled.run(&mut Vec::new(), &stop, &mut |_| {});
    let pose0 = settled.world.bodies.blocks.position.clone();
    sim.run(&mut Vec::new(), &stop, &mut |_| {});
    let b = &sim.world.bodies.blocks;
    let drift = (0..b.len())
        .map(|i| (b.position[i] - pose0[i]).norm())
        .fold(0.0, f64::max);
    // Reactions: the springs push the foundations down with the whole weight.
    let reaction: f64 = (0..b.len())
        .filter(|&i| b.kinematic[i])
        .map(|i| b.force[i].z)
        .sum();
    let beam_mid = (0..b.len())
        .filter(|&i| b.info[i].kind == MemberKind::Beam)
        .map(|i| b.position[i].z - sim.header().model.initial_positions[i][2])
        .fold(0.0, f64::min);
    println!(
        "weight {weight:.1} N, reaction {reaction:.1} N, drift {drift:.2e} m, beam sag {beam_mid:.3e} m, KE {:.2e}",
        sim.world.kinetic_energy()
    );
    assert!(drift < 1e-4, "drift {drift}");
    assert!(
        (reaction + weight).abs() < 0.01 * weight,
        "reaction {reaction} vs weight {weight}"
    );
    assert!(sim.world.kinetic_energy() < 1e-3, "at rest");
    assert_eq!(sim.world.log.counters.broken_springs, 0);
}
