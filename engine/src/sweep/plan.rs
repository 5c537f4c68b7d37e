//! The tasks a sweep implies and the scene of each run: the base scene's text
//! with the sweep's keys set, the record and the intensity put in, validated
//! as any scene is.

use std::collections::HashMap;
use std::path::PathBuf;

use toml_edit::DocumentMut;

use super::edit::{self, Seg, to_edit};
use super::ida::Hunt;
use super::spec::{Intensity, Sweep};
use crate::model::Model;
use crate::pipeline::Simulation;
use crate::scene::{Scene, SceneError};

/// The intensity of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Level {
    /// The base scene's own amplitude.
    Base,
    /// Target peak ground acceleration \[g\].
    Pga(f64),
    /// Factor on the record.
    Scale(f64),
}

impl Level {
    /// Folder name and label: `pga-0.4000g`, `scale-1.5`, `base`.
    pub fn label(&self) -> String {
        match self {
            Level::Base => "base".into(),
            Level::Pga(x) => format!("pga-{x:.4}g"),
            Level::Scale(s) => format!("scale-{s}"),
        }
    }
}

/// What a task runs: one run, or the chain of runs of an IDA.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Work {
    One(Level),
    Ida(Hunt),
}

/// A unit of a sweep that runs on its own (in parallel with the others, or
/// as one Slurm array task): one record and one value of each varied key.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    pub index: usize,
    /// Index into the sweep's records; `None` for the base's ground motion.
    pub record: Option<usize>,
    /// Index of the value of each varied key.
    pub values: Vec<usize>,
    pub work: Work,
}

/// One run: its place in the results and its scene.
#[derive(Clone, Debug)]
pub struct RunSpec {
    pub task: usize,
    /// The record's name (`base` for the scene's own motion).
    pub record: String,
    pub level: Level,
    /// Label of the value of each varied key.
    pub values: Vec<String>,
    /// `record / values / level`, as in the progress lines.
    pub label: String,
    /// Its folder under the sweep's output.
    pub dir: PathBuf,
    /// Its scene text.
    pub text: String,
    /// The sweep's sidesway collapse drift ([`super::Sweep::collapse_drift`]).
    pub collapse_drift: Option<f64>,
}

/// The cost of a task, estimated before it runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Runs (the most an IDA can take).
    pub runs: usize,
    pub blocks: u64,
    pub springs: u64,
    /// Steps of one run (settling and main phase at the first step size).
    pub steps: u64,
    /// Seconds of one core per run at the sweep's rate.
    pub seconds_per_run: f64,
}

impl Estimate {
    pub fn seconds(&self) -> f64 {
        self.seconds_per_run * self.runs as f64
    }
}

/// The sweep's tasks: records x varied values x (for lists) levels.
pub type Plan = Vec<Task>;

impl Sweep {
    /// Every task, records outermost, then the varied keys, then the levels.
    pub fn plan(&self) -> Plan {
        let records: Vec<Option<usize>> = if self.records.is_empty() {
            vec![None]
        } else {
            (0..self.records.len()).map(Some).collect()
        };
        let mut combos: Vec<Vec<usize>> = vec![Vec::new()];
        for axis in &self.vary {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    (0..axis.values.len()).map(move |k| {
                        let mut c = c.clone();
                        c.push(k);
                        c
                    })
                })
                .collect();
        }
        let works: Vec<Work> = match &self.intensity {
            Intensity::Base => vec![Work::One(Level::Base)],
            Intensity::Pga(v) => v.iter().map(|&x| Work::One(Level::Pga(x))).collect(),
            Intensity::Scale(v) => v.iter().map(|&x| Work::One(Level::Scale(x))).collect(),
            Intensity::Ida(h) => vec![Work::Ida(*h)],
        };
        let mut out = Vec::new();
        for &record in &records {
            for values in &combos {
                for &work in &works {
                    out.push(Task {
                        index: out.len(),
                        record,
                        values: values.clone(),
                        work,
                    });
                }
            }
        }
        out
    }

    /// The run of `task` at `level` and its validated scene.
    pub fn run(&self, task: &Task, level: Level) -> Result<(RunSpec, Scene), SceneError> {
        let record = task
            .record
            .map_or_else(|| "base".to_string(), |r| self.records[r].name.clone());
        let values: Vec<String> = task
            .values
            .iter()
            .zip(&self.vary)
            .map(|(&k, a)| a.values[k].0.clone())
            .collect();
        let mut parts = vec![record.clone()];
        parts.extend(
            self.vary
                .iter()
                .zip(&values)
                .map(|(a, v)| format!("{}={v}", a.name)),
        );
        parts.push(level.label());
        let label = parts.join(" / ");
        let dir = parts
            .iter()
            .fold(self.output.join("runs"), |d, p| d.join(folder_name(p)));
        let text = self.scene_text_of(task, level, &label)?;
        let scene = crate::scene::parse(&text, &self.scene.display().to_string()).map_err(|e| {
            self.scene_origin
                .error(format!("the scene of run {label} is refused: {e}"))
        })?;
        let spec = RunSpec {
            task: task.index,
            record,
            level,
            values,
            label,
            dir,
            text,
            collapse_drift: self.collapse_drift,
        };
        Ok((spec, scene))
    }

    fn scene_text_of(&self, task: &Task, level: Level, label: &str) -> Result<String, SceneError> {
        let mut doc: DocumentMut = self.scene_text.parse().map_err(|e| {
            self.scene_origin
                .error(format!("the base scene is not TOML: {e}"))
        })?;
        for s in &self.set {
            edit::set(&mut doc, &s.path, to_edit(&s.value)).map_err(|e| s.origin.error(e))?;
        }
        for (axis, &k) in self.vary.iter().zip(&task.values) {
            edit::set(&mut doc, &axis.path, to_edit(&axis.values[k].1))
                .map_err(|e| axis.origin.error(e))?;
        }
        let gm = |k: &str| vec![Seg::Key("ground_motion".into()), Seg::Key(k.into())];
        let put = |doc: &mut DocumentMut, k: &str, v: toml_edit::Value| {
            edit::set(doc, &gm(k), v).map_err(|e| self.scene_origin.error(e))
        };
        if let Some(r) = task.record.map(|r| &self.records[r]) {
            for k in ["x", "y", "z", "x_time", "y_time", "z_time", "dt_s"] {
                edit::remove(&mut doc, "ground_motion", k);
            }
            if let Some(w) = &r.window {
                // The window is written in m/s², one value per line.
                put(&mut doc, &self.axis, w.file.display().to_string().into())?;
                put(&mut doc, "units", "m/s2".into())?;
                put(&mut doc, "dt_s", w.dt.into())?;
            } else {
                put(&mut doc, &self.axis, r.file.display().to_string().into())?;
                if let Some(t) = &r.time {
                    put(
                        &mut doc,
                        &format!("{}_time", self.axis),
                        t.display().to_string().into(),
                    )?;
                }
                if let Some(u) = &self.units {
                    put(&mut doc, "units", u.as_str().into())?;
                }
                if let Some(dt) = self.dt {
                    put(&mut doc, "dt_s", dt.into())?;
                }
            }
        }
        if level != Level::Base {
            if doc.get("ground_motion").is_none() {
                return Err(self
                    .intensity_origin
                    .error("the base scene has no [ground_motion] to scale: name records or use a scene with one"));
            }
            for k in ["scale", "target_pga_g", "levels_g", "rest_s"] {
                edit::remove(&mut doc, "ground_motion", k);
            }
            match level {
                Level::Pga(x) => put(&mut doc, "target_pga_g", x.into())?,
                Level::Scale(s) => put(&mut doc, "scale", s.into())?,
                Level::Base => {}
            }
        }
        let name = doc
            .get("scene")
            .and_then(|s| s.get("name"))
            .and_then(|n| n.as_str())
            .unwrap_or("scene")
            .to_string();
        let named = vec![Seg::Key("scene".into()), Seg::Key("name".into())];
        edit::set(&mut doc, &named, format!("{name} — {label}").into())
            .map_err(|e| self.scene_origin.error(e))?;
        Ok(doc.to_string())
    }

    /// The first run of a task (its lowest level for an IDA).
    pub fn first_run(&self, task: &Task) -> Result<(RunSpec, Scene), SceneError> {
        let level = match task.work {
            Work::One(l) => l,
            Work::Ida(h) => Level::Pga(h.start),
        };
        self.run(task, level)
    }

    /// Checks every task's scene (an IDA's at its lowest and highest levels)
    /// and estimates each task's cost from its model size and time step.
    pub fn estimate(&self, plan: &[Task]) -> Result<Vec<Estimate>, SceneError> {
        // Models differ only by their structural keys: one simulation built
        // per distinct scene without its ground motion.
        let mut steps_of: HashMap<String, (u64, u64, u64)> = HashMap::new();
        let mut out = Vec::new();
        for task in plan {
            let (spec, scene) = self.first_run(task)?;
            self.check_motion(&spec, &scene)?;
            let runs = match task.work {
                Work::One(_) => 1,
                Work::Ida(h) => {
                    let (top, top_scene) = self.run(task, Level::Pga(h.max))?;
                    self.check_motion(&top, &top_scene)?;
                    h.most_runs()
                }
            };
            let mut doc: DocumentMut = spec.text.parse().expect("a scene that parsed");
            doc.remove("ground_motion");
            doc.remove("scene");
            let key = doc.to_string();
            let (blocks, springs, steps) = match steps_of.get(&key) {
                Some(&v) => v,
                None => {
                    let size = crate::model::size::estimate(&scene);
                    let sim = Simulation::new(&scene, Model::from_scene(&scene)).map_err(|e| {
                        self.scene_origin
                            .error(format!("the scene of run {} is refused: {e}", spec.label))
                    })?;
                    let settle = scene.settling.map_or(0.0, |s| s.duration);
                    let steps = ((settle + scene.end_time) / sim.time_step()).ceil() as u64;
                    let v = (size.blocks, size.springs, steps);
                    steps_of.insert(key, v);
                    v
                }
            };
            out.push(Estimate {
                runs,
                blocks,
                springs,
                steps,
                seconds_per_run: springs as f64 * steps as f64 / self.rate,
            });
        }
        Ok(out)
    }
}

impl Sweep {
    /// Reads the run's records and builds its ground motion, as the run will.
    fn check_motion(&self, spec: &RunSpec, scene: &Scene) -> Result<(), SceneError> {
        match &scene.ground_motion {
            Some(g) => crate::loads::applied::build(g).map(|_| ()).map_err(|e| {
                self.scene_origin
                    .error(format!("the scene of run {} is refused: {e}", spec.label))
            }),
            None => Ok(()),
        }
    }
}

/// A label as a folder name: letters, digits and `.-_=` kept, the rest `_`.
pub fn folder_name(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || ".-_=".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}
