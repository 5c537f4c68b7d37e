//! A sweep file validated: every problem is reported with the file, line and
//! field, as scene errors are.

use std::path::{Path, PathBuf};

use toml_edit::Document;

use super::edit::{Seg, parse_path};
use super::file::{RawIntensity, RawRecords, RawSweep};
use super::ida::Hunt;
use crate::scene::locate::{line_col, offset_of, path_string};
use crate::scene::{Origin, SceneError};

/// Spring updates per second of one core assumed for the cost estimates
/// when the sweep file gives none (`[cost] spring_updates_per_s`; measure a
/// machine's with `rubble bench`).
pub const DEFAULT_RATE: f64 = 2.0e7;

/// What each run leaves behind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Keep {
    /// Its result (metrics) and response histories (CSV).
    Summary,
    /// Those and its full HDF5 recording.
    Recording,
}

/// One ground-motion record of the records axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Its file's stem (`acc_1`, `RSN6_IMPVALL.I_I-ELC180`).
    pub name: String,
    pub file: PathBuf,
    /// Its time file, for records given as a column of values.
    pub time: Option<PathBuf>,
    /// Its strong-motion window, played instead of it (`[records] window_s`).
    pub window: Option<super::window::Window>,
}

/// The intensity axis.
#[derive(Clone, Debug, PartialEq)]
pub enum Intensity {
    /// The base scene's own amplitude.
    Base,
    /// Target peak ground accelerations \[g\].
    Pga(Vec<f64>),
    /// Factors on the records.
    Scale(Vec<f64>),
    /// Incremental dynamic analysis: hunt up to collapse, then bisect.
    Ida(Hunt),
}

/// A scene key set in every run.
#[derive(Clone, Debug)]
pub struct Setting {
    pub path: Vec<Seg>,
    pub value: toml::Value,
    pub origin: Origin,
}

/// A scene key taking each of its values in turn.
#[derive(Clone, Debug)]
pub struct Axis {
    /// Column title in the results.
    pub name: String,
    pub path: Vec<Seg>,
    /// Each value with its label (its own text unless `labels` gives one).
    pub values: Vec<(String, toml::Value)>,
    pub origin: Origin,
}

/// Resources of a Slurm job array.
#[derive(Clone, Debug, PartialEq)]
pub struct Slurm {
    pub partition: Option<String>,
    pub time: String,
    pub cpus_per_task: u32,
    pub mem: Option<String>,
    /// Tasks of the sweep run by one array task.
    pub runs_per_task: u32,
    pub extra: Vec<String>,
}

/// A validated sweep.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub name: String,
    /// The sweep file.
    pub file: PathBuf,
    /// The base scene and its text.
    pub scene: PathBuf,
    pub scene_text: String,
    pub output: PathBuf,
    pub keep: Keep,
    /// Peak storey drift ratio from which a run counts as a collapse
    /// (sidesway), `None` when only a simulated collapse counts.
    pub collapse_drift: Option<f64>,
    pub set: Vec<Setting>,
    /// Empty: the base scene's own ground motion.
    pub records: Vec<Record>,
    /// `x`, `y` or `z`: the component the records drive.
    pub axis: String,
    pub units: Option<String>,
    pub dt: Option<f64>,
    pub intensity: Intensity,
    pub vary: Vec<Axis>,
    pub slurm: Slurm,
    /// Spring updates per second and core, for the estimates.
    pub rate: f64,
    /// Where the base scene is named, for errors of the runs' scenes.
    pub scene_origin: Origin,
    /// Where the intensity axis is, for errors of its levels.
    pub intensity_origin: Origin,
}

/// Peak storey drift ratio from which a run counts as a sidesway collapse
/// unless the sweep file says otherwise: the 10 % of Vamvatsikos and Cornell's
/// IDA (2002), past which an RC frame has lost its lateral stability even
/// where a run ends before it has come down.
pub const DEFAULT_COLLAPSE_DRIFT: f64 = 0.10;

/// Reads and validates a sweep file.
pub fn load(path: &Path) -> Result<Sweep, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError::Io {
        file: path.display().to_string(),
        message: e.to_string(),
    })?;
    parse(&text, path)
}

struct Checker<'a> {
    file: &'a Path,
    /// The `[sweep] output` folder as written.
    output: String,
    text: &'a str,
    doc: Document<String>,
}

impl Checker<'_> {
    fn origin(&self, p: &[Seg]) -> Origin {
        let (line, column) = offset_of(&self.doc, p)
            .map(|o| line_col(self.text, o))
            .unwrap_or((1, 1));
        Origin {
            file: self.file.display().to_string(),
            line,
            column,
            field: path_string(p),
        }
    }

    fn err(&self, p: &[Seg], reason: impl Into<String>) -> SceneError {
        self.origin(p).error(reason)
    }

    /// A path of the sweep file resolved against its folder.
    /// Absolute, so that runs started elsewhere (a Slurm node) find it.
    fn resolve(&self, rel: &str) -> PathBuf {
        let base = self.file.parent().unwrap_or(Path::new(""));
        let p = base.join(rel);
        std::path::absolute(&p).unwrap_or(p)
    }
}

fn key(parts: &[&str]) -> Vec<Seg> {
    parts.iter().map(|p| Seg::Key(p.to_string())).collect()
}

/// Validates sweep text read from `file` (paths in it are relative to `file`).
pub fn parse(text: &str, file: &Path) -> Result<Sweep, SceneError> {
    let raw: RawSweep = toml::from_str(text).map_err(|e| {
        let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((1, 1));
        Origin {
            file: file.display().to_string(),
            line,
            column,
            field: String::new(),
        }
        .error(e.message().trim().to_string())
    })?;
    let doc = Document::parse(text.to_string()).map_err(|e| SceneError::Io {
        file: file.display().to_string(),
        message: e.to_string(),
    })?;
    let c = Checker {
        file,
        output: raw.sweep.output.clone(),
        text,
        doc,
    };

    let keep = match raw.sweep.keep.as_deref() {
        None | Some("summary") => Keep::Summary,
        Some("recording") => Keep::Recording,
        Some(other) => {
            return Err(c.err(
                &key(&["sweep", "keep"]),
                format!("`{other}` is not \"summary\" or \"recording\""),
            ));
        }
    };
    let collapse_drift = match raw.sweep.collapse_drift {
        None => Some(DEFAULT_COLLAPSE_DRIFT),
        Some(0.0) => None,
        Some(d) if d.is_finite() && d > 0.0 && d < 1.0 => Some(d),
        Some(d) => {
            return Err(c.err(
                &key(&["sweep", "collapse_drift"]),
                format!("must be a drift ratio between 0 and 1 (0 turns it off), got {d}"),
            ));
        }
    };
    if raw.sweep.output.trim().is_empty() {
        return Err(c.err(&key(&["sweep", "output"]), "must name a folder"));
    }
    let scene = c.resolve(&raw.sweep.scene);
    let scene_origin = c.origin(&key(&["sweep", "scene"]));
    let scene_text = std::fs::read_to_string(&scene).map_err(|e| {
        scene_origin.error(format!(
            "cannot read the base scene {}: {e}",
            scene.display()
        ))
    })?;

    let mut set = Vec::new();
    flatten(&c, &raw.set, &mut Vec::new(), &mut set)?;

    let mut vary = Vec::new();
    for (i, v) in raw.vary.iter().enumerate() {
        let at = |k: &str| vec![Seg::Key("vary".into()), Seg::Index(i), Seg::Key(k.into())];
        let path = parse_path(&v.key)
            .ok_or_else(|| c.err(&at("key"), format!("`{}` is not a dotted key path", v.key)))?;
        if v.values.is_empty() {
            return Err(c.err(&at("values"), "needs at least one value"));
        }
        if let Some(l) = &v.labels
            && l.len() != v.values.len()
        {
            return Err(c.err(
                &at("labels"),
                format!("{} labels for {} values", l.len(), v.values.len()),
            ));
        }
        let values = v
            .values
            .iter()
            .enumerate()
            .map(|(k, value)| {
                let label = v
                    .labels
                    .as_ref()
                    .map_or_else(|| label_of(value), |l| l[k].clone());
                (label, value.clone())
            })
            .collect();
        vary.push(super::spec::Axis {
            name: v.name.clone().unwrap_or_else(|| v.key.clone()),
            path,
            values,
            origin: c.origin(&at("key")),
        });
    }

    let (records, axis, units, dt) = match &raw.records {
        None => (Vec::new(), "x".to_string(), None, None),
        Some(r) => records(&c, r)?,
    };
    let intensity_origin = c.origin(&key(&["intensity"]));
    let intensity = match &raw.intensity {
        None => Intensity::Base,
        Some(i) => intensity(&c, i)?,
    };

    let s = &raw.slurm;
    if s.cpus_per_task == 0 {
        return Err(c.err(&key(&["slurm", "cpus_per_task"]), "must be at least 1"));
    }
    if s.runs_per_task == 0 {
        return Err(c.err(&key(&["slurm", "runs_per_task"]), "must be at least 1"));
    }
    if s.time.trim().is_empty() {
        return Err(c.err(
            &key(&["slurm", "time"]),
            "must give a time limit, e.g. \"01:00:00\"",
        ));
    }
    let rate = raw.cost.spring_updates_per_s;
    if !(rate.is_finite() && rate > 0.0) {
        return Err(c.err(
            &key(&["cost", "spring_updates_per_s"]),
            format!("must be a positive number, got {rate}"),
        ));
    }
    Ok(Sweep {
        name: raw.sweep.name.clone(),
        file: file.to_path_buf(),
        scene,
        scene_text,
        output: c.resolve(&raw.sweep.output),
        keep,
        collapse_drift,
        set,
        records,
        axis,
        units,
        dt,
        intensity,
        vary,
        slurm: Slurm {
            partition: s.partition.clone(),
            time: s.time.clone(),
            cpus_per_task: s.cpus_per_task,
            mem: s.mem.clone(),
            runs_per_task: s.runs_per_task,
            extra: s.extra.clone(),
        },
        rate,
        scene_origin,
        intensity_origin,
    })
}

/// A value's own text, for labels and folder names (strings without quotes).
pub fn label_of(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The `[set]` table's leaves with their dotted paths (a key may itself be a
/// quoted path such as `"events[0].at_s"`).
fn flatten(
    c: &Checker,
    t: &toml::Table,
    at: &mut Vec<String>,
    out: &mut Vec<Setting>,
) -> Result<(), SceneError> {
    for (k, v) in t {
        at.push(k.clone());
        let mut here = vec![Seg::Key("set".into())];
        here.extend(at.iter().map(|k| Seg::Key(k.clone())));
        match v {
            toml::Value::Table(inner) => flatten(c, inner, at, out)?,
            _ => {
                let text = at.join(".");
                let path = parse_path(&text)
                    .ok_or_else(|| c.err(&here, format!("`{text}` is not a dotted key path")))?;
                out.push(Setting {
                    path,
                    value: v.clone(),
                    origin: c.origin(&here),
                });
            }
        }
        at.pop();
    }
    Ok(())
}

type Records = (Vec<Record>, String, Option<String>, Option<f64>);

fn records(c: &Checker, r: &RawRecords) -> Result<Records, SceneError> {
    let at = |k: &str| key(&["records", k]);
    let axis = r.axis.clone().unwrap_or_else(|| "x".into());
    if !["x", "y", "z"].contains(&axis.as_str()) {
        return Err(c.err(
            &at("axis"),
            format!("`{axis}` is not \"x\", \"y\" or \"z\""),
        ));
    }
    if let Some(dt) = r.dt_s
        && !(dt.is_finite() && dt > 0.0)
    {
        return Err(c.err(&at("dt_s"), format!("must be a positive number, got {dt}")));
    }
    let list = match (&r.files, &r.folder) {
        (Some(_), Some(_)) => {
            return Err(c.err(&at("folder"), "give either `files` or `folder`, not both"));
        }
        (None, None) => {
            return Err(c.err(&key(&["records"]), "give `files` (a list) or `folder`"));
        }
        (Some(files), None) => {
            if r.time_pattern.is_some() || r.pattern.is_some() {
                return Err(c.err(
                    &at("pattern"),
                    "`pattern` and `time_pattern` go with `folder`",
                ));
            }
            if files.is_empty() {
                return Err(c.err(&at("files"), "needs at least one record"));
            }
            let mut out = Vec::new();
            for (i, f) in files.iter().enumerate() {
                let path = c.resolve(f);
                if !path.is_file() {
                    let mut p = at("files");
                    p.push(Seg::Index(i));
                    return Err(c.err(&p, format!("{} is not a file", path.display())));
                }
                out.push(Record {
                    name: stem(&path),
                    file: path,
                    time: None,
                    window: None,
                });
            }
            out
        }
        (None, Some(folder)) => folder_records(c, r, folder)?,
    };
    let mut list = list;
    if let Some(w) = r.window_s {
        if !(w.is_finite() && w > 0.0) {
            return Err(c.err(
                &at("window_s"),
                format!("must be a positive number, got {w}"),
            ));
        }
        let dir = c.resolve(&c.output).join("records");
        for rec in &mut list {
            let win = super::window::write(
                &rec.file,
                rec.time.as_deref(),
                r.units.as_deref(),
                r.dt_s,
                w,
                &dir,
                &rec.name,
            )
            .map_err(|e| c.err(&at("window_s"), e))?;
            rec.window = Some(win);
        }
    }
    let mut names: Vec<&str> = list.iter().map(|r| r.name.as_str()).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        return Err(c.err(
            &key(&["records"]),
            format!("two records are named `{}`", w[0]),
        ));
    }
    Ok((list, axis, r.units.clone(), r.dt_s))
}

fn stem(p: &Path) -> String {
    p.file_stem().map_or_else(
        || p.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

/// The records of a folder: files matching `pattern`, naturally ordered
/// (`acc_2` before `acc_10`), each with its time file when asked for.
fn folder_records(c: &Checker, r: &RawRecords, folder: &str) -> Result<Vec<Record>, SceneError> {
    let at = |k: &str| key(&["records", k]);
    let dir = c.resolve(folder);
    let pattern = r.pattern.clone().unwrap_or_else(|| "*.AT2".into());
    let Some((pre, post)) = split_star(&pattern) else {
        return Err(c.err(
            &at("pattern"),
            format!("`{pattern}` must hold exactly one `*`"),
        ));
    };
    let time = match &r.time_pattern {
        None => None,
        Some(t) => Some(split_star(t).ok_or_else(|| {
            c.err(
                &at("time_pattern"),
                format!("`{t}` must hold exactly one `*`"),
            )
        })?),
    };
    let entries = std::fs::read_dir(&dir)
        .map_err(|e| c.err(&at("folder"), format!("cannot read {}: {e}", dir.display())))?;
    let mut found = Vec::new();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.len() >= pre.len() + post.len()
            && name.starts_with(pre)
            && name.ends_with(post)
            && e.path().is_file()
        {
            let star = name[pre.len()..name.len() - post.len()].to_string();
            found.push((star, e.path()));
        }
    }
    if found.is_empty() {
        return Err(c.err(
            &at("folder"),
            format!("no file in {} matches `{pattern}`", dir.display()),
        ));
    }
    found.sort_by(|a, b| natural(&a.0).cmp(&natural(&b.0)).then(a.0.cmp(&b.0)));
    let mut out = Vec::new();
    for (star, path) in found {
        let time = match time {
            None => None,
            Some((tp, ts)) => {
                let t = dir.join(format!("{tp}{star}{ts}"));
                if !t.is_file() {
                    return Err(c.err(
                        &at("time_pattern"),
                        format!(
                            "{} has no time file: {} is missing",
                            path.display(),
                            t.display()
                        ),
                    ));
                }
                Some(t)
            }
        };
        out.push(Record {
            name: stem(&path),
            file: path,
            time,
            window: None,
        });
    }
    Ok(out)
}

fn split_star(p: &str) -> Option<(&str, &str)> {
    let (a, b) = p.split_once('*')?;
    (!b.contains('*')).then_some((a, b))
}

/// Sort key: runs of digits by value, the text between them as text
/// (`acc_2` before `acc_10`).
fn natural(s: &str) -> Vec<(String, u64)> {
    let mut out = Vec::new();
    let mut text = String::new();
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        if c.is_ascii_digit() {
            let mut n = u64::from(c as u8 - b'0');
            while let Some(d) = chars.peek().copied().filter(char::is_ascii_digit) {
                n = n
                    .saturating_mul(10)
                    .saturating_add(u64::from(d as u8 - b'0'));
                chars.next();
            }
            out.push((std::mem::take(&mut text), n));
        } else {
            text.push(c);
        }
    }
    out.push((text, 0));
    out
}

fn intensity(c: &Checker, i: &RawIntensity) -> Result<Intensity, SceneError> {
    let at = |k: &str| key(&["intensity", k]);
    let given = [i.pga_g.is_some(), i.scale.is_some(), i.ida.is_some()];
    if given.iter().filter(|&&g| g).count() != 1 {
        return Err(c.err(
            &key(&["intensity"]),
            "give exactly one of `pga_g` (a list), `scale` (a list) or `ida` (a hunt-and-fill rule)",
        ));
    }
    let list = |v: &Vec<f64>, k: &str| -> Result<Vec<f64>, SceneError> {
        if v.is_empty() {
            return Err(c.err(&at(k), "needs at least one level"));
        }
        for (n, x) in v.iter().enumerate() {
            if !(x.is_finite() && *x > 0.0) {
                let mut p = at(k);
                p.push(Seg::Index(n));
                return Err(c.err(&p, format!("must be a positive number, got {x}")));
            }
        }
        Ok(v.clone())
    };
    if let Some(v) = &i.pga_g {
        return Ok(Intensity::Pga(list(v, "pga_g")?));
    }
    if let Some(v) = &i.scale {
        return Ok(Intensity::Scale(list(v, "scale")?));
    }
    let h = i.ida.as_ref().expect("one of the three is given");
    let ida = |k: &str| key(&["intensity", "ida", k]);
    for (k, v) in [
        ("start_g", h.start_g),
        ("step_g", h.step_g),
        ("max_g", h.max_g),
        ("tolerance_g", h.tolerance_g),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(c.err(&ida(k), format!("must be a positive number, got {v}")));
        }
    }
    if !(h.step_growth.is_finite() && h.step_growth >= 1.0) {
        return Err(c.err(
            &ida("step_growth"),
            format!(
                "must be 1 or more (steps that shrink never reach collapse), got {}",
                h.step_growth
            ),
        ));
    }
    if h.max_g < h.start_g {
        return Err(c.err(
            &ida("max_g"),
            format!("{} g is below start_g = {} g", h.max_g, h.start_g),
        ));
    }
    if h.tolerance_g >= h.step_g {
        return Err(c.err(
            &ida("tolerance_g"),
            format!(
                "{} g is not finer than step_g = {} g: the bisection would have nothing to do",
                h.tolerance_g, h.step_g
            ),
        ));
    }
    Ok(Intensity::Ida(Hunt {
        start: h.start_g,
        step: h.step_g,
        growth: h.step_growth,
        max: h.max_g,
        tolerance: h.tolerance_g,
    }))
}
