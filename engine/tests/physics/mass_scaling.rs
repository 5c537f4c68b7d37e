//! Selective mass scaling (`[time_step] mass_scaling`): the step it reaches,
//! the mass it reports against the masses' own difference, the weight the
//! foundations then carry, the cap per member kind, and the period of a
//! one-block cantilever against `√(m'/m)`.

use crate::common::{self, portal};
use engine::dynamics::mass_scaling::MassScalingReport;
use engine::pipeline::Simulation;
use engine::record::MemberKind;

/// The portal frame with mass scaling to `factor` times its own step and at
/// most `share` of a member kind's mass added.
fn scaled_portal(text: &str, factor: f64, share: f64) -> (Simulation, Simulation) {
    let plain = common::build(text);
    let target = factor * plain.time_step();
    let scaled = common::build(&format!(
        "{text}\n[time_step]\nmass_scaling = {{ target_step_s = {target:e}, max_added_share = {share} }}\n"
    ));
    (plain, scaled)
}

fn report(sim: &Simulation) -> &MassScalingReport {
    sim.mass_scaling().expect("mass scaling on")
}

fn dynamic_mass(sim: &Simulation, kind: Option<MemberKind>) -> f64 {
    let b = &sim.world.bodies.blocks;
    (0..b.len())
        .filter(|&i| !b.kinematic[i] && kind.is_none_or(|k| b.info[i].kind == k))
        .map(|i| b.mass[i])
        .sum()
}

/// At 1.3 times the portal's own step (the joints then get 69 % more mass,
/// within the share of 1 allowed), the step reached is the
/// target, the reported mass per kind is the masses' difference, only the
/// blocks whose step was short got mass, and the foundations carry the
/// scaled weight once the frame has settled.
#[test]
fn added_mass_is_the_masses_difference_and_the_foundations_carry_it() {
    let text = portal();
    let (plain, mut scaled) = scaled_portal(&text, 1.3, 1.0);
    let r = report(&scaled).clone();
    let target = 1.3 * plain.time_step();
    assert!((r.reached_step - target).abs() < 1e-12 * target, "{r:?}");
    assert!(
        (scaled.time_step() - target).abs() < 1e-9 * target,
        "step {} for target {target}",
        scaled.time_step()
    );
    assert!(r.added() > 0.0);
    for c in &r.classes {
        let diff = dynamic_mass(&scaled, Some(c.kind)) - dynamic_mass(&plain, Some(c.kind));
        assert!(
            (c.added - diff).abs() < 1e-9 * dynamic_mass(&plain, None),
            "{:?}: reported {} kg, masses differ by {diff} kg",
            c.kind,
            c.added
        );
        assert!((c.mass - dynamic_mass(&plain, Some(c.kind))).abs() < 1e-9 * c.mass);
    }
    // Rotational inertia in the same proportion, block by block.
    let (pb, sb) = (&plain.world.bodies.blocks, &scaled.world.bodies.blocks);
    for i in 0..pb.len() {
        let s = sb.mass[i] / pb.mass[i];
        assert!((sb.inertia[i] - pb.inertia[i] * s).norm() < 1e-9 * sb.inertia[i].norm());
    }
    // The figures reach the run summary.
    let stop = std::sync::atomic::AtomicBool::new(false);
    let summary = scaled.run(&mut Vec::new(), &stop, &mut |_| {});
    let metric = |name: &str| {
        summary
            .metrics
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
    };
    let total: f64 = MemberKind::ALL
        .iter()
        .filter_map(|k| metric(&format!("added_mass_{}_kg", k.name())))
        .sum();
    assert!((total - r.added()).abs() < 1e-9 * r.added());
    // Settled: the springs push the foundations down with the scaled weight,
    // which differs from the unscaled one by more than the tolerance.
    let b = &scaled.world.bodies.blocks;
    let reaction: f64 = (0..b.len())
        .filter(|&i| b.kinematic[i])
        .map(|i| b.force[i].z)
        .sum();
    let weight = dynamic_mass(&scaled, None) * engine::scene::G;
    let added = r.added() * engine::scene::G;
    println!("reaction {reaction} N, weight {weight} N, of which added {added} N");
    assert!(
        added > 0.01 * weight,
        "added weight {added} N of {weight} N"
    );
    assert!(
        (reaction + weight).abs() < 0.02 * added,
        "reaction {reaction} N, scaled weight {weight} N"
    );
}

/// With a small share allowed, the step stops short of the target where the
/// share is used up, and no kind gets more than it.
#[test]
fn added_mass_is_capped_at_its_share_per_member_kind() {
    let text = portal();
    let (plain, scaled) = scaled_portal(&text, 2.0, 0.01);
    let r = report(&scaled);
    let target = 2.0 * plain.time_step();
    assert!(
        r.reached_step < target && r.reached_step > plain.time_step(),
        "{r:?}"
    );
    let most = r.classes.iter().map(|c| c.share()).fold(0.0, f64::max);
    assert!(most <= 0.01 * (1.0 + 1e-9), "{r:?}");
    assert!(most > 0.01 * (1.0 - 1e-6), "the cap is reached: {r:?}");
    assert!((scaled.time_step() - r.reached_step).abs() < 1e-9 * r.reached_step);
}

/// A one-block cantilever on its foundation is a rigid body on springs:
/// scaling its mass and inertia by `s` lengthens every period by `√s`.
#[test]
fn cantilever_period_rises_by_the_square_root_of_the_mass_factor() {
    let period = |extra: &str| {
        let kick = engine::study::cantilever::first_mode_kick(1);
        let text =
            engine::study::cantilever::scene_text(1, 0.3, "", false, &format!("{kick}\n{extra}"));
        let mut sim = common::build(&text);
        let b = &sim.world.bodies.blocks;
        let dynamic: Vec<usize> = (0..b.len()).filter(|&i| !b.kinematic[i]).collect();
        assert_eq!(dynamic.len(), 1, "one block above the foundation");
        let top = dynamic[0];
        let x0 = b.position[top].x;
        let (mut last, mut t_last, mut crossings) = (0.0, 0.0, Vec::new());
        while sim.world.clock.time < 0.3 {
            sim.step().unwrap();
            let x = sim.world.bodies.blocks.position[top].x - x0;
            if last > 0.0 && x <= 0.0 {
                crossings.push(t_last + (sim.world.clock.time - t_last) * last / (last - x));
            }
            (last, t_last) = (x, sim.world.clock.time);
        }
        assert!(crossings.len() >= 3, "{crossings:?}");
        let t = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        let s = sim.mass_scaling().map_or(1.0, |r| {
            1.0 + r.added() / r.classes.iter().map(|c| c.mass).sum::<f64>()
        });
        (t, s, sim.time_step())
    };
    let (t0, _, dt0) = period("");
    let (t1, s, _) = period(&format!(
        "[time_step]\nmass_scaling = {{ target_step_s = {:e}, max_added_share = 1.0 }}\n",
        1.3 * dt0
    ));
    // 1.3 times the step: 1.69 times the mass, less what stiffness damping's
    // own shortening of the step leaves to do.
    assert!(s > 1.5 && s < 1.69 + 1e-9, "mass factor {s}");
    let expected = t0 * s.sqrt();
    assert!(
        (t1 - expected).abs() < 0.01 * expected,
        "period {t1} s, expected {expected} s from {t0} s"
    );
}
