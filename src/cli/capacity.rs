//! The capacity curve of a pushover at the end of `rubble run`: printed as a
//! table and written next to the recording as `NAME.capacity.csv` and
//! `NAME.capacity.png`.

use std::path::{Path, PathBuf};

use engine::pipeline::Simulation;
use engine::record::Overwrite;

use super::outputs;

/// `recording` with its extension replaced by `capacity.EXT`.
fn path(recording: &Path, ext: &str) -> PathBuf {
    recording.with_extension(format!("capacity.{ext}"))
}

/// The table and the plot a pushover run writes beside `recording`, checked
/// before the run like every output.
pub fn paths(recording: &Path) -> [PathBuf; 2] {
    [path(recording, "csv"), path(recording, "png")]
}

/// Prints and writes the curve; nothing for a run without a pushover.
pub fn report(
    sim: &Simulation,
    output: &Path,
    name: &str,
    overwrite: Overwrite,
) -> anyhow::Result<()> {
    let Some(curve) = sim.capacity() else {
        return Ok(());
    };
    println!("capacity curve (base shear against roof drift):");
    print!("{}", curve.table(11));
    let [csv, png] = paths(output);
    outputs::write_atomically(&csv, overwrite, |partial| {
        Ok(std::fs::write(partial, curve.csv())?)
    })?;
    outputs::write_atomically(&png, overwrite, |partial| {
        Ok(engine::pushover::draw(
            &curve,
            partial,
            &format!("Pushover: {name}"),
        )?)
    })?;
    println!("capacity curve {} and {}", csv.display(), png.display());
    Ok(())
}
