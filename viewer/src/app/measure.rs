//! The distance measure: shift+click two blocks, read the distance between their
//! centres (in metres, with its x, y and z parts) at the time shown. The line and
//! the number follow the blocks as they move.

use glam::DVec3;

use crate::store::Snapshot;

/// Up to two blocks picked for measuring.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Measure {
    blocks: Vec<usize>,
}

/// The distance between the two measured blocks at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Distance {
    pub from: usize,
    pub to: usize,
    /// Centre of `from` and of `to` \[m\].
    pub a: DVec3,
    pub b: DVec3,
}

impl Distance {
    /// Straight-line distance between the centres \[m\].
    pub fn length(&self) -> f64 {
        self.a.distance(self.b)
    }

    /// Its x, y and z parts, `b − a` \[m\].
    pub fn delta(&self) -> DVec3 {
        self.b - self.a
    }
}

impl Measure {
    /// A shift+click on `block`: the first or second end; a third click starts a
    /// new measure from it. Clicking the first end again leaves it alone.
    pub fn click(&mut self, block: usize) {
        match self.blocks.as_slice() {
            [a] if *a == block => {}
            [_] => self.blocks.push(block),
            _ => self.blocks = vec![block],
        }
    }

    pub fn clear(&mut self) {
        self.blocks.clear();
    }

    /// The blocks picked so far (0, 1 or 2).
    pub fn blocks(&self) -> &[usize] {
        &self.blocks
    }

    /// The distance at `snapshot`, once both ends are picked.
    pub fn distance(&self, snapshot: &Snapshot) -> Option<Distance> {
        let &[from, to] = self.blocks.as_slice() else {
            return None;
        };
        let centre = |i: usize| snapshot.positions.get(i).map(|p| DVec3::from_array(*p));
        Some(Distance {
            from,
            to,
            a: centre(from)?,
            b: centre(to)?,
        })
    }
}

/// `3.42 m` to the centimetre, or to the millimetre under 1 m.
pub fn format_length(metres: f64) -> String {
    if metres.abs() < 1.0 {
        format!("{metres:.3} m")
    } else {
        format!("{metres:.2} m")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::tests::{frame, header};
    use crate::store::{FrameStore, MemorySource};

    #[test]
    fn two_clicks_measure_and_a_third_starts_over() {
        let mut m = Measure::default();
        m.click(4);
        m.click(4);
        assert_eq!(m.blocks(), &[4]);
        m.click(7);
        assert_eq!(m.blocks(), &[4, 7]);
        m.click(2);
        assert_eq!(m.blocks(), &[2]);
        m.clear();
        assert!(m.blocks().is_empty());
    }

    #[test]
    fn the_distance_is_between_centres_at_the_time_shown() {
        let frames = vec![
            frame(0.0, vec![[0.0, 0.0, 0.5], [3.0, 4.0, 0.5]]),
            frame(1.0, vec![[0.0, 0.0, 0.5], [3.0, 4.0, 12.5]]),
        ];
        let mut store = FrameStore::new(Box::new(MemorySource::new(header(2), frames)));
        let mut m = Measure::default();
        m.click(0);
        assert!(m.distance(&store.snapshot(0.0).unwrap()).is_none());
        m.click(1);
        let d = m.distance(&store.snapshot(0.0).unwrap()).unwrap();
        assert_eq!((d.from, d.to), (0, 1));
        assert!((d.length() - 5.0).abs() < 1e-12);
        assert_eq!(d.delta(), DVec3::new(3.0, 4.0, 0.0));
        // Half way the second block has risen 6 m: 3-4-6.
        let d = m.distance(&store.snapshot(0.5).unwrap()).unwrap();
        assert!((d.length() - 61f64.sqrt()).abs() < 1e-9);
        assert_eq!(format_length(d.length()), "7.81 m");
        assert_eq!(format_length(0.0421), "0.042 m");
        // A block the recording does not hold measures nothing.
        m.click(9);
        m.click(0);
        assert!(m.distance(&store.snapshot(0.0).unwrap()).is_none());
    }
}
