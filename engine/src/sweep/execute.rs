//! One run of a sweep: its scene simulated with the sinks its `keep` mode
//! asks for (response histories always, the HDF5 recording on request), its
//! metrics gathered into a [`RunResult`] and written.

use std::io::Write as _;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

use super::plan::RunSpec;
use super::result::{self, RunResult};
use super::spec::Keep;
use crate::model::Model;
use crate::pipeline::Simulation;
use crate::record::{
    Event, Frame, FrameSink, Overwrite, Recorder, ResponseSample, RunStatus, RunSummary, SinkError,
};
use crate::scene::Scene;

/// How a run ended.
#[derive(Clone, Debug)]
pub enum Finished {
    Done(Box<RunResult>),
    /// Stopped by the stop flag: nothing saved, the run is redone on resume.
    Stopped,
}

/// Runs `spec` (whose validated scene is `scene`) into its folder; `progress`
/// gets the fraction of the run done.
pub fn execute(
    spec: &RunSpec,
    scene: &Scene,
    keep: Keep,
    stop: &AtomicBool,
    progress: &mut dyn FnMut(f64),
) -> Result<Finished, String> {
    let dir = &spec.dir;
    let io = |e: std::io::Error| format!("{}: {e}", dir.display());
    std::fs::create_dir_all(dir).map_err(io)?;
    // A result left by a different scene is stale: it goes first.
    match std::fs::remove_file(dir.join(result::RESULT_FILE)) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(io(e)),
        _ => {}
    }
    result::write_atomically(dir, result::SCENE_FILE, &spec.text).map_err(io)?;
    let mut sim = Simulation::new(scene, Model::from_scene(scene)).map_err(|e| e.to_string())?;
    let mut sinks: Vec<Box<dyn FrameSink>> = vec![Box::new(Histories {
        path: dir.join(result::HISTORIES_FILE),
        rows: Vec::new(),
    })];
    if keep == Keep::Recording {
        let r = Recorder::create_with(
            &dir.join(result::RECORDING_FILE),
            sim.header(),
            Overwrite::Replace,
        )
        .map_err(|e| e.to_string())?;
        sinks.push(Box::new(r));
    }
    let summary = sim.run(&mut sinks, stop, &mut |p| {
        let span = (p.end_time - p.start_time).max(1e-12);
        progress(((p.time - p.start_time) / span).clamp(0.0, 1.0));
    });
    for s in sinks {
        s.finish(&summary).map_err(|e| e.to_string())?;
    }
    match &summary.status {
        RunStatus::Completed => {}
        RunStatus::Interrupted { .. } => return Ok(Finished::Stopped),
        other => return Err(format!("run {}: {}", spec.label, other.label())),
    }
    let r = gather(spec, &sim, &summary);
    result::save(spec, &r).map_err(io)?;
    Ok(Finished::Done(Box::new(r)))
}

fn gather(spec: &RunSpec, sim: &Simulation, s: &RunSummary) -> RunResult {
    let (level_kind, level) = result::level_fields(spec.level);
    let pga_g = sim.header().ground_motion.as_ref().map_or(0.0, |g| {
        let h = g.pga_g[0].max(g.pga_g[1]);
        if h > 0.0 { h } else { g.pga_g[2] }
    });
    let c = sim.collapse();
    let mut r = RunResult {
        label: spec.label.clone(),
        record: spec.record.clone(),
        level_kind,
        level,
        values: spec.values.clone(),
        pga_g,
        collapsed: c.is_some_and(|c| c.collapsed),
        simulated_collapse: None,
        collapse_by: None,
        collapse_time_s: c.and_then(|c| c.collapse_time),
        peak_drift: c.map(|c| c.peaks.drift.clone()).unwrap_or_default(),
        debris_reach_m: sim.debris().map(|d| d.max_throw),
        roof_drop_m: c.map_or(0.0, |c| c.roof_drop),
        broken_springs: s.broken_springs,
        steps: s.steps,
        simulated_s: s.end_time,
        wall_s: s.wall_seconds,
    };
    r.classify(spec.collapse_drift);
    r
}

/// The response histories as CSV: one row per output frame of the main
/// phase, time, the ground acceleration, then each storey's floor
/// displacement and drift ratio in x and y.
struct Histories {
    path: PathBuf,
    rows: Vec<ResponseSample>,
}

impl FrameSink for Histories {
    fn frame(&mut self, _frame: Frame) -> Result<(), SinkError> {
        Ok(())
    }

    fn events(&mut self, _events: &[Event]) -> Result<(), SinkError> {
        Ok(())
    }

    fn response(&mut self, sample: &ResponseSample) -> Result<(), SinkError> {
        if sample.time >= 0.0 {
            self.rows.push(sample.clone());
        }
        Ok(())
    }

    fn finish(self: Box<Self>, _summary: &RunSummary) -> Result<(), SinkError> {
        let fail = |e: std::io::Error| SinkError::Recording {
            path: self.path.display().to_string(),
            message: e.to_string(),
        };
        let storeys = self.rows.first().map_or(0, |r| r.drift_ratio.len());
        let mut out = String::from("time_s,ground_acc_x_m_s2,ground_acc_y_m_s2,ground_acc_z_m_s2");
        for k in 1..=storeys {
            out.push_str(&format!(",floor_{k}_x_m,floor_{k}_y_m"));
        }
        for k in 1..=storeys {
            out.push_str(&format!(",drift_{k}_x,drift_{k}_y"));
        }
        out.push('\n');
        for r in &self.rows {
            let mut cells = vec![r.time];
            cells.extend(r.ground_acceleration);
            for k in 0..storeys {
                cells.extend(r.floor_displacement.get(k).copied().unwrap_or_default());
            }
            for k in 0..storeys {
                cells.extend(r.drift_ratio.get(k).copied().unwrap_or_default());
            }
            let line: Vec<String> = cells.iter().map(|v| format!("{v:.6e}")).collect();
            out.push_str(&line.join(","));
            out.push('\n');
        }
        let dir = self.path.parent().map(PathBuf::from).unwrap_or_default();
        let name = self
            .path
            .file_name()
            .map_or("histories.csv".into(), |n| n.to_string_lossy().into_owned());
        let mut f = std::fs::File::create(dir.join(format!("{name}.partial"))).map_err(fail)?;
        f.write_all(out.as_bytes()).map_err(fail)?;
        drop(f);
        std::fs::rename(dir.join(format!("{name}.partial")), &self.path).map_err(fail)
    }
}
