//! Where an output file goes and how it gets there without losing anything.
//!
//! Every output (recording, picture, debris map) is written beside its target
//! under a temporary name, `NAME.partial.EXT` (`out/run.partial.h5`), and moved
//! onto the target only once it is complete. A run that is killed leaves the
//! previous target untouched and its own work under the temporary name (a
//! partial recording stays readable: it is written in SWMR mode). An existing
//! target is replaced only when the caller says so ([`Overwrite::Replace`],
//! `--force` on the command line); without it the final move refuses to
//! replace a file that appeared meanwhile, so two runs writing one path never
//! both report success. Nothing here deletes a file it did not create, except a
//! leftover temporary file under [`Overwrite::Replace`].

use std::io;
use std::path::{Path, PathBuf};

/// What to do when the target already exists.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Overwrite {
    /// Refuse (the default): an existing output is never replaced silently.
    #[default]
    Refuse,
    /// Replace the target once the new file is complete (`--force`).
    Replace,
}

/// Why an output cannot be written where asked.
#[derive(Debug, thiserror::Error)]
pub enum TargetError {
    #[error(
        "{}: already exists; rubble does not overwrite an output unless told to \
         (--force), choose another path",
        path.display()
    )]
    Exists { path: PathBuf },
    #[error(
        "{}: exists and is not a regular file; outputs go to regular files only",
        path.display()
    )]
    NotAFile { path: PathBuf },
    #[error(
        "{}: exists: a run writing {} is under way, or one was killed and left it \
         (rubble inspect reads it); move it away, or pass --force to discard it",
        partial.display(),
        target.display()
    )]
    PartialExists { partial: PathBuf, target: PathBuf },
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: io::Error },
}

/// The temporary name of `target`: `NAME.partial.EXT` in the same folder (the
/// extension is kept so that tools that go by it still open the file).
pub fn partial_path(target: &Path) -> PathBuf {
    let stem = target
        .file_stem()
        .map_or_else(|| "output".into(), |s| s.to_string_lossy().into_owned());
    let name = match target.extension() {
        Some(ext) => format!("{stem}.partial.{}", ext.to_string_lossy()),
        None => format!("{stem}.partial"),
    };
    target.with_file_name(name)
}

/// Checks, before anything is written, that `target` may be written: it is a
/// regular file or absent, it exists only if `overwrite` allows replacing it,
/// and no temporary file of another run sits beside it (under
/// [`Overwrite::Replace`] such a leftover is removed).
pub fn prepare(target: &Path, overwrite: Overwrite) -> Result<(), TargetError> {
    check_target(target, overwrite)?;
    let partial = partial_path(target);
    match std::fs::symlink_metadata(&partial) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(source) => Err(TargetError::Io {
            path: partial,
            source,
        }),
        Ok(m) if overwrite == Overwrite::Replace && m.is_file() => std::fs::remove_file(&partial)
            .map_err(|source| TargetError::Io {
                path: partial,
                source,
            }),
        Ok(_) => Err(TargetError::PartialExists {
            partial,
            target: target.to_path_buf(),
        }),
    }
}

/// Whether `target` may be (re)written: absent, or a regular file that
/// `overwrite` allows replacing. Devices, folders and the like never are.
pub fn check_target(target: &Path, overwrite: Overwrite) -> Result<(), TargetError> {
    match std::fs::metadata(target) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(source) => Err(TargetError::Io {
            path: target.to_path_buf(),
            source,
        }),
        Ok(m) if !m.is_file() => Err(TargetError::NotAFile {
            path: target.to_path_buf(),
        }),
        Ok(_) if overwrite == Overwrite::Replace => Ok(()),
        Ok(_) => Err(TargetError::Exists {
            path: target.to_path_buf(),
        }),
    }
}

/// Moves the complete file `partial` onto `target`. Under [`Overwrite::Refuse`]
/// the move fails, leaving `partial` in place, if `target` exists by now
/// (another run finished first); under [`Overwrite::Replace`] it replaces it.
/// A symbolic link as target is followed: the file it names is replaced.
pub fn commit(partial: &Path, target: &Path, overwrite: Overwrite) -> Result<(), TargetError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| TargetError::Io { path, source }
    };
    let target = resolve_link(target);
    check_target(&target, overwrite)?;
    if overwrite == Overwrite::Replace {
        return std::fs::rename(partial, &target).map_err(io(&target));
    }
    // A hard link is created only if the name is free, atomically.
    match std::fs::hard_link(partial, &target) {
        Ok(()) => std::fs::remove_file(partial).map_err(io(partial)),
        Err(e) if e.kind() == io::ErrorKind::AlreadyExists => Err(TargetError::Exists {
            path: target.to_path_buf(),
        }),
        // A file system without hard links: check, then rename.
        Err(_) if !target.exists() => std::fs::rename(partial, &target).map_err(io(&target)),
        Err(e) => Err(io(&target)(e)),
    }
}

/// `path`, or the file it links to when it is a symbolic link.
fn resolve_link(path: &Path) -> PathBuf {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => std::fs::canonicalize(path).unwrap_or(path.into()),
        _ => path.to_path_buf(),
    }
}

/// Identity of an existing file (device and inode where there are such), to
/// tell later whether a name still holds the file this process created.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileIdentity(FileId);

#[cfg(unix)]
type FileId = (u64, u64);
#[cfg(not(unix))]
type FileId = PathBuf;

pub fn identity(path: &Path) -> Option<FileIdentity> {
    let m = std::fs::metadata(path).ok()?;
    Some(FileIdentity(file_id(&m, path)))
}

/// Whether `a` and `b` name the same existing file (through links, `..` or
/// another spelling); false when either does not exist.
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => file_id(&x, a) == file_id(&y, b),
        _ => false,
    }
}

#[cfg(unix)]
fn file_id(m: &std::fs::Metadata, _: &Path) -> (u64, u64) {
    use std::os::unix::fs::MetadataExt;
    (m.dev(), m.ino())
}

#[cfg(not(unix))]
fn file_id(_: &std::fs::Metadata, p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_temporary_name_keeps_the_folder_and_extension() {
        assert_eq!(
            partial_path(Path::new("out/run.h5")),
            Path::new("out/run.partial.h5")
        );
        assert_eq!(
            partial_path(Path::new("snap.png")),
            Path::new("snap.partial.png")
        );
        assert_eq!(partial_path(Path::new("a/b")), Path::new("a/b.partial"));
    }

    #[test]
    fn commit_refuses_a_target_that_appeared_and_keeps_the_partial_file() {
        let dir = tempfile::tempdir().unwrap();
        let (partial, target) = (dir.path().join("x.partial.h5"), dir.path().join("x.h5"));
        std::fs::write(&partial, "new").unwrap();
        std::fs::write(&target, "old").unwrap();
        let err = commit(&partial, &target, Overwrite::Refuse).unwrap_err();
        assert!(matches!(err, TargetError::Exists { .. }), "{err}");
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old");
        assert_eq!(std::fs::read_to_string(&partial).unwrap(), "new");
        commit(&partial, &target, Overwrite::Replace).unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        assert!(!partial.exists());
    }

    #[test]
    fn devices_and_folders_are_never_targets_even_with_replace() {
        let dir = tempfile::tempdir().unwrap();
        for t in [Path::new("/dev/null"), dir.path()] {
            let err = prepare(t, Overwrite::Replace).unwrap_err();
            assert!(matches!(err, TargetError::NotAFile { .. }), "{err}");
        }
        assert!(Path::new("/dev/null").exists());
    }

    #[test]
    fn a_leftover_partial_file_is_refused_unless_replacing() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("x.h5");
        std::fs::write(partial_path(&target), "left").unwrap();
        let err = prepare(&target, Overwrite::Refuse).unwrap_err();
        assert!(err.to_string().contains("x.partial.h5"), "{err}");
        prepare(&target, Overwrite::Replace).unwrap();
        assert!(!partial_path(&target).exists());
    }

    #[test]
    fn same_file_sees_through_other_spellings() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.toml");
        std::fs::write(&a, "x").unwrap();
        let other = dir.path().join(".").join("a.toml");
        assert!(same_file(&a, &other));
        assert!(!same_file(&a, &dir.path().join("b.toml")));
    }
}
