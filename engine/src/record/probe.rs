//! Reading every part of a recording once, keeping nothing: the check that
//! `rubble` makes in a child process before it opens a recording a user hands
//! it (the root crate's `cli::recording_check`).
//!
//! Why a child process: the HDF5 C library can crash on some damaged files (a
//! segmentation fault inside libhdf5, which no error handling can catch). The
//! crash seen in practice is a variable-length string (the scene text) whose
//! length is read from the global heap, the one part of the file that carries
//! no checksum: a flipped byte there makes the library copy far past its
//! buffer (other flips there make it loop). Metadata with checksums (object
//! headers, the chunk indexes of the growing datasets) fails with an error
//! instead. So every part a command may read is read here, in a process that
//! can die (or be stopped) without taking the command with it.

use hdf5::{Dataset, Group};

use super::{Recording, RecordingError, checkpoint};

impl Recording {
    /// Reads every part of the recording that rubble's readers read and
    /// returns the errors met, in order. Already read at open: the format
    /// attributes, the scene text and name, the model, the ground motion, the
    /// frame times and the summary. Read here: the events, the histories
    /// (energies, counters, balance errors, response), the first and the last
    /// frame, and the chunk index of every dataset in the file, which locates
    /// every chunk of every frame (a frame in between is then one chunk per
    /// dataset, inflated: a damaged chunk fails the inflate, with an error).
    /// The checkpoints, which only a resumed run reads, are
    /// [`Recording::read_checkpoints`].
    ///
    /// Reading goes on past an error: which parts a command needs is its own
    /// business, and it reports their errors itself; the point here is only
    /// that reading them does not crash.
    pub fn read_every_part(&self) -> Vec<RecordingError> {
        let mut errors = Vec::new();
        let mut note = |r: Result<(), RecordingError>| {
            if let Err(e) = r {
                errors.push(e);
            }
        };
        note(self.events().map(drop));
        note(self.energies_all().map(drop));
        note(self.counters_all().map(drop));
        note(self.balance_errors_all().map(drop));
        note(self.response().map(drop));
        let last = self.frame_count().checked_sub(1);
        for index in [Some(0), last].into_iter().flatten() {
            note(self.frame(index).map(drop));
        }
        note(walk(self.file()).map_err(|e| self.hdf5_error(e)));
        errors
    }

    /// Reads the checkpoint slots as `rubble run --resume` does (a slot that
    /// fails its hash is a note there, not an error here).
    pub fn read_checkpoints(&self) -> Result<(), RecordingError> {
        let read = || -> hdf5::Result<()> {
            if let Some(sets) = checkpoint::open(self.file())? {
                sets.scene_sha256()?;
                for k in 0..checkpoint::SLOTS.len() {
                    let _ = sets.read(k)?;
                }
            }
            Ok(())
        };
        read().map_err(|e| self.hdf5_error(e))
    }

    fn hdf5_error(&self, source: hdf5::Error) -> RecordingError {
        RecordingError::Hdf5 {
            path: self.path().to_path_buf(),
            source,
        }
    }
}

/// Opens every group and dataset below `group` and walks each chunked
/// dataset's chunk index (counting its chunks visits every index block).
fn walk(group: &Group) -> hdf5::Result<()> {
    for ds in group.datasets()? {
        chunk_index(&ds)?;
    }
    for g in group.groups()? {
        walk(&g)?;
    }
    Ok(())
}

fn chunk_index(ds: &Dataset) -> hdf5::Result<()> {
    let _ = (ds.shape(), ds.dtype()?);
    if ds.is_chunked() && ds.num_chunks().is_none() {
        return Err(format!("{}: its chunk index cannot be read", ds.name()).into());
    }
    Ok(())
}
