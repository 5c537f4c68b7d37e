//! Commands of a live viewer reach the simulation loop: removal of blocks while
//! the run goes on (recorded like a scheduled `remove`), pause and resume, stop.

use crate::common;
use std::sync::atomic::AtomicBool;
use std::thread;
use std::time::Duration;

use engine::pipeline::Simulation;
use engine::record::{
    BlockState, ChannelSink, EventCause, FrameSink, LiveCommand, LiveMessage, MemberKind,
    RunStatus, RunSummary,
};

/// The portal frame with a short settling and run, so the tests run in a moment.
fn portal() -> Simulation {
    let text = common::portal()
        .replace("duration_s = 1.0", "duration_s = 0.3")
        .replace("ramp_s = 0.4", "ramp_s = 0.1")
        .replace("end_time_s = 1.0", "end_time_s = 0.3");
    common::build(&text)
}

/// Blocks of the left ground-storey column.
fn left_column(sim: &Simulation) -> Vec<u32> {
    let model = &sim.header().model;
    (0..model.blocks.len() as u32)
        .filter(|&b| {
            let r = &model.blocks[b as usize];
            r.kind == MemberKind::Column && r.grid == [0, 0] && !r.kinematic
        })
        .collect()
}

fn run(sim: &mut Simulation, sinks: Vec<Box<dyn FrameSink>>) -> RunSummary {
    let mut sinks = sinks;
    let stop = AtomicBool::new(false);
    let summary = sim.run(&mut sinks, &stop, &mut |_| {});
    for s in sinks {
        let _ = s.finish(&summary);
    }
    summary
}

#[test]
fn blocks_removed_live_are_recorded_and_fall() {
    let mut sim = portal();
    let column = left_column(&sim);
    assert!(!column.is_empty());
    let (frames_tx, frames_rx) = crossbeam_channel::unbounded();
    let (commands_tx, commands_rx) = crossbeam_channel::unbounded();
    sim.listen(commands_rx);
    let sink = ChannelSink::new(frames_tx, sim.header()).unwrap();
    // The "viewer": removes the column once it has seen t >= 0.1 s.
    let removal = column.clone();
    let viewer = thread::spawn(move || {
        let mut sent = false;
        let mut removed_events = Vec::new();
        let mut last_state = Vec::new();
        for m in frames_rx {
            match m {
                LiveMessage::Frame(f) => {
                    if !sent && f.time >= 0.1 {
                        commands_tx
                            .send(LiveCommand::RemoveBlocks(removal.clone()))
                            .unwrap();
                        sent = true;
                    }
                    last_state = f.block_state.clone();
                }
                LiveMessage::Events(events) => removed_events.extend(
                    events
                        .into_iter()
                        .filter(|e| e.cause == EventCause::Removed)
                        .map(|e| e.time),
                ),
                LiveMessage::Header(_) | LiveMessage::Finished(_) => {}
            }
        }
        (removed_events, last_state)
    });
    let summary = run(&mut sim, vec![Box::new(sink)]);
    assert_eq!(summary.status, RunStatus::Completed, "{summary:?}");
    let (removed_events, last_state) = viewer.join().unwrap();
    assert!(!removed_events.is_empty(), "no removal was recorded");
    assert!(
        removed_events.iter().all(|&t| (0.1..0.3).contains(&t)),
        "{removed_events:?}"
    );
    for &b in &column {
        assert!(sim.world.bodies.removed[b as usize]);
        assert_eq!(last_state[b as usize], BlockState::Removed as u8);
    }
    // Without its left column the beam's left end has nothing under it: it sags.
    let beam_left = sim
        .header()
        .model
        .blocks
        .iter()
        .zip(&sim.header().model.initial_positions)
        .enumerate()
        .filter(|(_, (r, _))| r.kind == MemberKind::Beam)
        .min_by(|a, b| a.1.1[0].total_cmp(&b.1.1[0]))
        .map(|(i, _)| i)
        .unwrap();
    let drop = sim.header().model.initial_positions[beam_left][2]
        - sim.world.bodies.blocks.position[beam_left].z;
    assert!(drop > 0.01, "left end of the beam dropped only {drop} m");
}

#[test]
fn pause_holds_the_run_until_resume() {
    let mut sim = portal();
    let (tx, rx) = crossbeam_channel::unbounded();
    sim.listen(rx);
    tx.send(LiveCommand::Pause).unwrap();
    let handle = thread::spawn(move || {
        let summary = run(&mut sim, Vec::new());
        (summary, sim.world.clock.step)
    });
    thread::sleep(Duration::from_millis(300));
    // Paused before the first step: still waiting.
    assert!(!handle.is_finished());
    tx.send(LiveCommand::Resume).unwrap();
    let (summary, steps) = handle.join().unwrap();
    assert_eq!(summary.status, RunStatus::Completed);
    assert!(steps > 0);
}

#[test]
fn stop_or_a_closed_viewer_ends_the_run_as_interrupted() {
    let mut sim = portal();
    let (tx, rx) = crossbeam_channel::unbounded();
    sim.listen(rx);
    tx.send(LiveCommand::Stop).unwrap();
    let summary = run(&mut sim, Vec::new());
    assert!(matches!(summary.status, RunStatus::Interrupted { .. }));
    assert_eq!(summary.steps, 0);

    // Paused, then the viewer goes away: the run must not hang.
    let mut sim = portal();
    let (tx, rx) = crossbeam_channel::unbounded();
    sim.listen(rx);
    tx.send(LiveCommand::Pause).unwrap();
    drop(tx);
    let summary = run(&mut sim, Vec::new());
    assert!(matches!(summary.status, RunStatus::Interrupted { .. }));

    // The frame channel's receiver dropped (window closed): interrupted, not failed.
    let mut sim = portal();
    let (frames_tx, frames_rx) = crossbeam_channel::unbounded();
    let sink = ChannelSink::new(frames_tx, sim.header()).unwrap();
    drop(frames_rx);
    let summary = run(&mut sim, vec![Box::new(sink)]);
    assert!(
        matches!(summary.status, RunStatus::Interrupted { .. }),
        "{summary:?}"
    );
}
