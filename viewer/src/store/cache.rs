//! A small least-recently-used cache of decoded frames, so that scrubbing back and
//! forth over a few frames does not re-read them from disk.

use std::sync::Arc;

use types::Frame;

/// Frames keyed by index; evicts the least recently used beyond `capacity`.
#[derive(Debug)]
pub struct FrameCache {
    capacity: usize,
    /// Most recently used last. A handful of entries: a linear scan is cheapest.
    entries: Vec<(usize, Arc<Frame>)>,
}

impl FrameCache {
    pub fn new(capacity: usize) -> Self {
        FrameCache {
            capacity: capacity.max(1),
            entries: Vec::with_capacity(capacity.max(1)),
        }
    }

    pub fn get(&mut self, index: usize) -> Option<Arc<Frame>> {
        let pos = self.entries.iter().position(|(i, _)| *i == index)?;
        let entry = self.entries.remove(pos);
        let frame = entry.1.clone();
        self.entries.push(entry);
        Some(frame)
    }

    pub fn insert(&mut self, index: usize, frame: Arc<Frame>) {
        self.entries.retain(|(i, _)| *i != index);
        if self.entries.len() == self.capacity {
            self.entries.remove(0);
        }
        self.entries.push((index, frame));
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    pub fn clear(&mut self) {
        self.entries.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(t: f64) -> Arc<Frame> {
        Arc::new(Frame {
            time: t,
            ..Frame::default()
        })
    }

    #[test]
    fn evicts_least_recently_used() {
        let mut cache = FrameCache::new(2);
        cache.insert(0, frame(0.0));
        cache.insert(1, frame(1.0));
        assert!(cache.get(0).is_some()); // 0 is now the most recent
        cache.insert(2, frame(2.0));
        assert!(cache.get(1).is_none());
        assert_eq!(cache.get(0).unwrap().time, 0.0);
        assert_eq!(cache.get(2).unwrap().time, 2.0);
        assert_eq!(cache.len(), 2);
    }

    #[test]
    fn reinserting_does_not_duplicate() {
        let mut cache = FrameCache::new(3);
        cache.insert(5, frame(0.0));
        cache.insert(5, frame(1.0));
        assert_eq!(cache.len(), 1);
        assert_eq!(cache.get(5).unwrap().time, 1.0);
    }
}
