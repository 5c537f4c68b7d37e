//! Frames streamed from an engine thread through a channel (`ChannelSink`).

use std::sync::Arc;
use std::time::Duration;

use crossbeam_channel::{Receiver, RecvTimeoutError, TryRecvError};
use types::{Energies, Event, Frame, LiveMessage, RecordingHeader, RunSummary};

use super::{FrameSource, MemorySource, SourceError, StoreError};

/// A live run: everything received so far, in memory; [`FrameSource::refresh`]
/// drains the channel without blocking.
pub struct LiveSource {
    rx: Receiver<LiveMessage>,
    held: MemorySource,
    finished: bool,
    disconnected: bool,
}

/// Most messages taken per refresh, so a fast engine cannot starve the UI.
const MAX_MESSAGES_PER_REFRESH: usize = 256;

impl LiveSource {
    /// Waits up to `timeout` for the header, which the engine sends before frame 0.
    pub fn connect(rx: Receiver<LiveMessage>, timeout: Duration) -> Result<Self, StoreError> {
        let deadline = std::time::Instant::now() + timeout;
        let mut early_frames = Vec::new();
        loop {
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            match rx.recv_timeout(left) {
                Ok(LiveMessage::Header(header)) => {
                    let mut held = MemorySource::new(*header, Vec::new());
                    for f in early_frames {
                        held.push(f);
                    }
                    return Ok(LiveSource {
                        rx,
                        held,
                        finished: false,
                        disconnected: false,
                    });
                }
                Ok(LiveMessage::Frame(f)) => early_frames.push(*f),
                Ok(_) => {}
                Err(RecvTimeoutError::Timeout) => {
                    return Err(StoreError::Source(format!(
                        "no model from the live engine within {:.0} s",
                        timeout.as_secs_f64()
                    )));
                }
                Err(RecvTimeoutError::Disconnected) => return Err(StoreError::NoHeader),
            }
        }
    }

    /// Whether the engine has sent its summary (the run is over).
    pub fn is_finished(&self) -> bool {
        self.finished
    }
}

impl FrameSource for LiveSource {
    fn header(&self) -> &RecordingHeader {
        self.held.header()
    }

    fn times(&self) -> &[f64] {
        self.held.times()
    }

    fn frame(&mut self, index: usize) -> Result<Arc<Frame>, SourceError> {
        self.held.frame(index)
    }

    fn energies(&self) -> &[Energies] {
        self.held.energies()
    }

    fn events(&self) -> &[Event] {
        self.held.events()
    }

    fn summary(&self) -> Option<&RunSummary> {
        self.held.summary()
    }

    fn refresh(&mut self) -> Result<bool, SourceError> {
        let mut any = false;
        for _ in 0..MAX_MESSAGES_PER_REFRESH {
            match self.rx.try_recv() {
                Ok(LiveMessage::Frame(f)) => any |= self.held.push(*f),
                Ok(LiveMessage::Events(e)) => self.held.push_events(&e),
                Ok(LiveMessage::Finished(s)) => {
                    self.held.set_summary(*s);
                    self.finished = true;
                }
                // A second header means a restarted run; keep showing the first.
                Ok(LiveMessage::Header(_)) => {}
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => {
                    self.disconnected = true;
                    break;
                }
            }
        }
        Ok(any)
    }

    fn is_growing(&self) -> bool {
        !self.finished && !self.disconnected
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::tests::{frame, header};

    #[test]
    fn frames_arrive_through_refresh() {
        let (tx, rx) = crossbeam_channel::unbounded();
        tx.send(LiveMessage::Header(Box::new(header(1)))).unwrap();
        tx.send(LiveMessage::Frame(Box::new(frame(0.0, vec![[0.0; 3]]))))
            .unwrap();
        let mut live = LiveSource::connect(rx, Duration::from_secs(1)).unwrap();
        assert_eq!(live.frame_count(), 0);
        assert!(live.refresh().unwrap());
        assert_eq!(live.frame_count(), 1);
        tx.send(LiveMessage::Frame(Box::new(frame(0.1, vec![[1.0; 3]]))))
            .unwrap();
        assert!(live.refresh().unwrap());
        assert_eq!(live.times(), &[0.0, 0.1]);
        assert!(live.is_growing());
        drop(tx);
        assert!(!live.refresh().unwrap());
        assert!(!live.is_growing());
    }

    #[test]
    fn engine_gone_before_header_is_an_error() {
        let (tx, rx) = crossbeam_channel::unbounded::<LiveMessage>();
        drop(tx);
        assert!(matches!(
            LiveSource::connect(rx, Duration::from_secs(1)),
            Err(StoreError::NoHeader)
        ));
    }
}
