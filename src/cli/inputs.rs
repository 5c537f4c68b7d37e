//! A scene (TOML text) given where a recording (HDF5) belongs is said in so
//! many words instead of as the HDF5 library's own failure ("file signature
//! not found"). The other way round, a recording given as a scene, the scene
//! loader itself refuses (engine::scene).

use std::io::Read as _;
use std::path::Path;

use anyhow::{Context, bail};

/// The first eight bytes of an HDF5 file (without a user block, as rubble
/// writes them), fixed by the HDF5 format.
const HDF5_SIGNATURE: &[u8; 8] = b"\x89HDF\r\n\x1a\n";

fn starts_with_hdf5_signature(path: &Path) -> bool {
    let mut head = [0u8; 8];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok_and(|()| &head == HDF5_SIGNATURE)
}

/// Refuses a scene file given where a recording belongs.
pub fn check_recording(path: &Path) -> anyhow::Result<()> {
    if starts_with_hdf5_signature(path) {
        return Ok(());
    }
    let is_scene = path.extension().is_some_and(|e| e == "toml")
        || std::fs::read_to_string(path).is_ok_and(|t| t.contains("[scene]"));
    if is_scene {
        bail!(
            "{} is a scene (TOML), not a recording: simulate it first with \
             `rubble run {}`, then give the recording (.h5) it writes",
            path.display(),
            path.display()
        );
    }
    Ok(())
}

/// Opens the recording at `path` for the viewer (`follow`: one a running
/// `rubble run` is still writing), once [`super::recording_check::check`] has
/// read it safely in a child process.
pub fn open_store(path: &Path, follow: bool) -> anyhow::Result<viewer::store::FrameStore> {
    use super::recording_check::{Use, check};
    check(path, if follow { Use::Follow } else { Use::Read })?;
    let source = engine::record::RecordingSource::open(path, follow)
        .with_context(|| format!("opening {}", path.display()))?;
    Ok(viewer::store::FrameStore::new(Box::new(source)))
}
