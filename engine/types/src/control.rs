//! Commands from a live viewer back to the simulation loop.

/// What the user asked for while a run is shown live. The simulation polls its
/// receiver between steps (`try_recv`, never blocking while running).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LiveCommand {
    /// Stop stepping until `Resume`; keep the state and the recording open.
    Pause,
    Resume,
    /// Remove these blocks now, as a scheduled `remove` event would: delete every
    /// interface touching them, take them out of the dynamics, and record it as an
    /// [`crate::Event`] with cause [`crate::EventCause::Removed`] at the current time.
    RemoveBlocks(Vec<u32>),
    /// End the run as Ctrl-C does (status `Interrupted`), flushing the recording.
    Stop,
}
