//! The time cursor: play, pause, speed, frame step, loop and follow-latest, as in
//! Rerun's `TimeControl`. UI widgets send it commands; it owns no frames.

/// Speeds offered in the UI: simulated seconds per wall-clock second.
pub const SPEEDS: [f64; 9] = [0.01, 0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0];

#[derive(Clone, Debug, PartialEq)]
pub struct TimeControl {
    time: f64,
    playing: bool,
    speed: f64,
    looping: bool,
    /// Stick to the newest frame of a growing source.
    follow: bool,
}

impl Default for TimeControl {
    fn default() -> Self {
        TimeControl {
            time: 0.0,
            playing: false,
            speed: 1.0,
            looping: false,
            follow: false,
        }
    }
}

impl TimeControl {
    pub fn new(start: f64) -> Self {
        TimeControl {
            time: start,
            ..Self::default()
        }
    }

    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn is_playing(&self) -> bool {
        self.playing
    }
    pub fn speed(&self) -> f64 {
        self.speed
    }
    pub fn is_looping(&self) -> bool {
        self.looping
    }
    pub fn is_following(&self) -> bool {
        self.follow
    }

    pub fn play(&mut self) {
        self.playing = true;
    }
    pub fn pause(&mut self) {
        self.playing = false;
    }
    pub fn toggle_play(&mut self) {
        self.playing = !self.playing;
    }
    pub fn set_looping(&mut self, looping: bool) {
        self.looping = looping;
    }
    pub fn set_speed(&mut self, speed: f64) {
        if speed.is_finite() && speed > 0.0 {
            self.speed = speed;
        }
    }
    pub fn set_follow(&mut self, follow: bool) {
        self.follow = follow;
    }

    /// Moves the cursor to `time` (a drag on the timeline); stops following.
    pub fn scrub(&mut self, time: f64, range: Option<(f64, f64)>) {
        self.follow = false;
        self.time = clamp(time, range);
    }

    /// Advances by `wall_dt` seconds of wall clock; returns the new cursor.
    /// `growing`: more frames may come, so reaching the end waits instead of stopping.
    pub fn update(&mut self, wall_dt: f64, range: Option<(f64, f64)>, growing: bool) -> f64 {
        let Some((start, end)) = range else {
            return self.time;
        };
        if self.follow {
            self.time = end;
            return self.time;
        }
        if self.playing && wall_dt > 0.0 {
            let t = self.time + wall_dt * self.speed;
            if t > end {
                if self.looping && end > start && !growing {
                    self.time = start + (t - end) % (end - start);
                } else {
                    self.time = end;
                    if !growing {
                        self.playing = false;
                    }
                }
            } else {
                self.time = t;
            }
        }
        self.time = clamp(self.time, range);
        self.time
    }

    /// Jumps to the next (`forward`) or previous frame time and pauses.
    pub fn step(&mut self, times: &[f64], forward: bool) {
        self.playing = false;
        self.follow = false;
        let eps = 1e-12 * self.time.abs().max(1.0);
        let target = if forward {
            let i = times.partition_point(|&t| t <= self.time + eps);
            times.get(i).or(times.last())
        } else {
            let i = times.partition_point(|&t| t < self.time - eps);
            i.checked_sub(1)
                .and_then(|i| times.get(i))
                .or(times.first())
        };
        if let Some(&t) = target {
            self.time = t;
        }
    }
}

fn clamp(t: f64, range: Option<(f64, f64)>) -> f64 {
    match range {
        Some((a, b)) if t.is_finite() => t.clamp(a, b),
        Some((a, _)) => a,
        None => t,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: Option<(f64, f64)> = Some((0.0, 2.0));

    #[test]
    fn playing_advances_at_speed_and_stops_at_the_end() {
        let mut tc = TimeControl::new(0.0);
        tc.set_speed(0.5);
        tc.play();
        assert_eq!(tc.update(1.0, R, false), 0.5);
        tc.update(10.0, R, false);
        assert_eq!(tc.time(), 2.0);
        assert!(!tc.is_playing());
    }

    #[test]
    fn looping_wraps_to_the_start() {
        let mut tc = TimeControl::new(1.5);
        tc.set_looping(true);
        tc.play();
        let t = tc.update(1.0, R, false);
        assert!((t - 0.5).abs() < 1e-12);
        assert!(tc.is_playing());
    }

    #[test]
    fn paused_cursor_does_not_move() {
        let mut tc = TimeControl::new(1.0);
        assert_eq!(tc.update(5.0, R, false), 1.0);
    }

    #[test]
    fn follow_sticks_to_the_newest_frame_until_scrubbed() {
        let mut tc = TimeControl::new(0.0);
        tc.set_follow(true);
        assert_eq!(tc.update(0.0, Some((0.0, 3.0)), true), 3.0);
        assert_eq!(tc.update(0.0, Some((0.0, 4.0)), true), 4.0);
        tc.scrub(1.0, Some((0.0, 4.0)));
        assert!(!tc.is_following());
        assert_eq!(tc.update(0.0, Some((0.0, 5.0)), true), 1.0);
    }

    #[test]
    fn playing_a_growing_source_waits_at_its_end() {
        let mut tc = TimeControl::new(0.0);
        tc.play();
        tc.update(10.0, R, true);
        assert_eq!(tc.time(), 2.0);
        assert!(tc.is_playing());
        assert_eq!(tc.update(0.5, Some((0.0, 3.0)), true), 2.5);
    }

    #[test]
    fn scrub_clamps_to_the_range() {
        let mut tc = TimeControl::new(0.0);
        tc.scrub(7.0, R);
        assert_eq!(tc.time(), 2.0);
        tc.scrub(f64::NAN, R);
        assert_eq!(tc.time(), 0.0);
    }

    #[test]
    fn step_moves_one_frame_either_way() {
        let times = [0.0, 0.1, 0.2, 0.3];
        let mut tc = TimeControl::new(0.15);
        tc.play();
        tc.step(&times, true);
        assert_eq!(tc.time(), 0.2);
        assert!(!tc.is_playing());
        tc.step(&times, true);
        assert_eq!(tc.time(), 0.3);
        tc.step(&times, true);
        assert_eq!(tc.time(), 0.3);
        tc.step(&times, false);
        assert_eq!(tc.time(), 0.2);
        tc.step(&times, false);
        tc.step(&times, false);
        tc.step(&times, false);
        assert_eq!(tc.time(), 0.0);
    }

    #[test]
    fn bad_speed_is_ignored() {
        let mut tc = TimeControl::default();
        tc.set_speed(-1.0);
        tc.set_speed(f64::INFINITY);
        assert_eq!(tc.speed(), 1.0);
    }
}
