//! Output paths of the commands: default names that never clobber an earlier
//! run, no output over an existing file without `--force`, never an output on
//! top of an input, and pictures written under a temporary name and moved into
//! place when complete (the same rule as recordings, `engine::record::target`).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use engine::record::Overwrite;
use engine::record::target::{self, TargetError};

/// `--force` as the engine's overwrite rule.
pub fn overwrite(force: bool) -> Overwrite {
    if force {
        Overwrite::Replace
    } else {
        Overwrite::Refuse
    }
}

/// The first free name among `out/<stem>.h5`, `out/<stem>-2.h5`, `out/<stem>-3.h5`,
/// ...: free when neither the recording, its temporary file nor its debris map
/// exists, so a default run never replaces an earlier one.
pub fn numbered_recording(scene: &Path) -> PathBuf {
    let stem = scene
        .file_stem()
        .map_or("run".into(), |s| s.to_string_lossy().into_owned());
    let dir = PathBuf::from("out");
    let taken = |p: &Path| {
        [p.to_path_buf(), target::partial_path(p), debris_map_path(p)]
            .iter()
            .any(|q| q.symlink_metadata().is_ok())
    };
    let first = dir.join(format!("{stem}.h5"));
    if !taken(&first) {
        return first;
    }
    (2u64..)
        .map(|n| dir.join(format!("{stem}-{n}.h5")))
        .find(|p| !taken(p))
        .expect("some number is free")
}

/// The top-view debris map written next to a recording: `NAME-debris.png`.
pub fn debris_map_path(recording: &Path) -> PathBuf {
    recording.with_file_name(format!(
        "{}-debris.png",
        recording
            .file_stem()
            .map_or("run".into(), |s| s.to_string_lossy())
    ))
}

/// The files a scene reads: the scene itself and its ground-motion records.
pub fn scene_inputs(scene_file: &Path, scene: &engine::scene::Scene) -> Vec<PathBuf> {
    let mut inputs = vec![scene_file.to_path_buf()];
    if let Some(g) = &scene.ground_motion {
        inputs.extend(g.components.iter().flatten().cloned());
    }
    inputs
}

/// Refuses, before anything is computed, outputs that name an input file, that
/// exist (without `--force`) or that are not regular files, and outputs whose
/// temporary file is left by another run.
pub fn check(outputs: &[&Path], inputs: &[PathBuf], overwrite: Overwrite) -> anyhow::Result<()> {
    for out in outputs {
        if let Some(input) = inputs.iter().find(|i| target::same_file(out, i)) {
            bail!(
                "{}: this is an input of the run ({}); rubble never writes over its inputs, \
                 choose another output",
                out.display(),
                input.display()
            );
        }
        target::check_target(out, overwrite)?;
        if target::partial_path(out).symlink_metadata().is_ok() && overwrite == Overwrite::Refuse {
            return Err(TargetError::PartialExists {
                partial: target::partial_path(out),
                target: out.to_path_buf(),
            }
            .into());
        }
    }
    Ok(())
}

/// Writes `target` through `write`, which is given the temporary path to
/// write: the target appears only once `write` succeeded, and is replaced only
/// under [`Overwrite::Replace`]. A failed write removes the temporary file it
/// made (nothing else).
pub fn write_atomically<T>(
    target: &Path,
    overwrite: Overwrite,
    write: impl FnOnce(&Path) -> anyhow::Result<T>,
) -> anyhow::Result<T> {
    target::prepare(target, overwrite)?;
    let partial = target::partial_path(target);
    let written = write(&partial)
        .and_then(|value| {
            target::commit(&partial, target, overwrite)?;
            Ok(value)
        })
        .with_context(|| format!("writing {}", target.display()));
    if written.is_err() && partial.is_file() {
        // `prepare` left no such file: this write made it.
        let _ = std::fs::remove_file(&partial);
    }
    written
}

/// Images a series of one picture every `every` seconds over `range` holds,
/// refused when it is not a positive finite interval or when it would hold more
/// pictures than the recording has frames (each frame at most once).
pub fn series_length(
    range: (f64, f64),
    every: f64,
    frames: usize,
    interval: f64,
) -> anyhow::Result<usize> {
    if !(every.is_finite() && every > 0.0) {
        bail!("--every {every}: the interval must be a positive number of seconds");
    }
    // In floating point first: a tiny interval must not overflow the count
    // (at most one picture more than the whole steps: the end of the range).
    let bound = ((range.1 - range.0) / every + 1e-9).floor() + 2.0;
    if bound > frames as f64 + 1.0 {
        bail!(
            "--every {every} s would draw {bound:.0} pictures, but the recording holds \
             {frames} frames (one every {interval} s): use --every {interval} or more"
        );
    }
    // Then exactly the instants the series draws.
    Ok(viewer::offscreen::series_times(range, every)?.len())
}

/// Renders a series into a temporary folder `DIR/series.partial` and moves
/// each picture into `DIR` once all are drawn; refuses, before drawing, to
/// replace pictures already in `DIR` unless `--force`.
pub fn write_series(
    dir: &Path,
    names: &[String],
    overwrite: Overwrite,
    render: impl FnOnce(&Path) -> anyhow::Result<Vec<PathBuf>>,
) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    for name in names {
        target::check_target(&dir.join(name), overwrite)?;
    }
    let staging = dir.join("series.partial");
    if staging.symlink_metadata().is_ok() {
        bail!(
            "{}: exists: another series is being drawn here, or one was stopped; move it away",
            staging.display()
        );
    }
    std::fs::create_dir(&staging)
        .with_context(|| format!("cannot create {}", staging.display()))?;
    let result = render(&staging).and_then(|drawn| {
        let mut written = Vec::new();
        for file in drawn {
            let name = file.file_name().context("a drawn file has no name")?;
            let to = dir.join(name);
            target::commit(&file, &to, overwrite)?;
            written.push(to);
        }
        Ok(written)
    });
    // Only what this call drew is in there; an error leaves its pictures out.
    if let Ok(entries) = std::fs::read_dir(&staging) {
        for e in entries.flatten() {
            let _ = std::fs::remove_file(e.path());
        }
    }
    let _ = std::fs::remove_dir(&staging);
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_series_is_bounded_by_the_frames() {
        assert_eq!(series_length((0.0, 1.0), 0.5, 11, 0.1).unwrap(), 3);
        assert!(series_length((0.0, 1.0), 0.1, 11, 0.1).is_ok());
        for every in [1e-7, 1e-300, 0.0, -1.0, f64::NAN, f64::INFINITY] {
            let err = series_length((0.0, 1.0), every, 11, 0.1).unwrap_err();
            assert!(err.to_string().contains("--every"), "{err}");
        }
    }

    #[test]
    fn a_failed_write_leaves_the_target_as_it_was() {
        let dir = tempfile::tempdir().unwrap();
        let keep = dir.path().join("keep.png");
        std::fs::write(&keep, "old").unwrap();
        let r: anyhow::Result<()> = write_atomically(&keep, Overwrite::Replace, |p| {
            std::fs::write(p, "half")?;
            bail!("refused")
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read_to_string(&keep).unwrap(), "old");
        assert!(!target::partial_path(&keep).exists());
        let r = write_atomically(&keep, Overwrite::Refuse, |p| Ok(std::fs::write(p, "new")?));
        assert!(r.unwrap_err().to_string().contains("already exists"));
        write_atomically(&keep, Overwrite::Replace, |p| Ok(std::fs::write(p, "new")?)).unwrap();
        assert_eq!(std::fs::read_to_string(&keep).unwrap(), "new");
    }
}
