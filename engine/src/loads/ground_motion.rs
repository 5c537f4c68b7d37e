//! Earthquake ground motion: acceleration records (read by
//! [`super::record`]), up to three components mapped to x, y, z, scaled to a
//! target PGA and in time for reduced-scale models, integrated with a baseline
//! correction to the displacement and velocity of the ground.
//!
//! Between samples the acceleration is linear, and velocity and displacement are its
//! exact integrals (quadratic and cubic), so `acceleration`, `velocity` and
//! `displacement` agree at any time, not only at the samples.

use std::path::Path;

use nalgebra::Vector3;

use crate::contact::GroundPlane;

pub use super::record::{
    AccelerationRecord, AccelerationUnit, MAX_PLAUSIBLE_PGA_G, MAX_SAMPLES, RecordFormat,
    RecordInput, STANDARD_GRAVITY,
};
pub use super::record_error::GroundMotionError;

/// World axis a component acts along (the model's axes).
pub use crate::model::build::Axis;

/// Baseline correction of the integrated motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Baseline {
    /// Integrate as recorded.
    None,
    /// Subtract the acceleration `2c₂ + 6c₃t` (displacement `c₂t² + c₃t³`) that brings
    /// the ground to rest at its starting place at the end of the record: a record
    /// integrates to a small residual velocity and drift from noise and offsets in
    /// the acceleration, and the foundation of a building does not wander off. Keeps
    /// the ground at rest at zero at t = 0.
    #[default]
    EndAtRest,
}

/// How the records become the ground motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundMotionOptions {
    /// Scale all components together so that the largest horizontal peak (or the
    /// vertical one if there is no horizontal component) is this many g.
    pub target_pga_g: Option<f64>,
    /// Factor on all components when there is no target PGA (default 1).
    pub scale: f64,
    /// Factor on time for reduced-scale models: under Froude–Cauchy similitude with
    /// length scale λ (model/prototype) time scales by √λ and acceleration by 1, so
    /// a 1:4 model uses 0.5 (default 1).
    pub time_scale: f64,
    pub baseline: Baseline,
}

impl Default for GroundMotionOptions {
    fn default() -> Self {
        GroundMotionOptions {
            target_pga_g: None,
            scale: 1.0,
            time_scale: 1.0,
            baseline: Baseline::EndAtRest,
        }
    }
}

/// One component integrated: samples of acceleration, velocity, displacement.
#[derive(Clone, Debug, PartialEq)]
struct Component {
    dt: f64,
    acc: Vec<f64>,
    vel: Vec<f64>,
    disp: Vec<f64>,
}

impl Component {
    /// Exact integrals of the piecewise-linear acceleration, from rest at zero.
    fn integrate(dt: f64, acc: Vec<f64>) -> Self {
        let n = acc.len();
        let (mut vel, mut disp) = (vec![0.0; n], vec![0.0; n]);
        for k in 0..n - 1 {
            vel[k + 1] = vel[k] + 0.5 * dt * (acc[k] + acc[k + 1]);
            disp[k + 1] = disp[k] + vel[k] * dt + dt * dt * (2.0 * acc[k] + acc[k + 1]) / 6.0;
        }
        Component { dt, acc, vel, disp }
    }

    fn end_time(&self) -> f64 {
        self.dt * (self.acc.len() - 1) as f64
    }

    /// (acceleration, velocity, displacement) at `t`: at rest before 0, and after the
    /// end moving on at the final velocity without acceleration.
    fn at(&self, t: f64) -> (f64, f64, f64) {
        if t <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let n = self.acc.len();
        let end = self.end_time();
        if t >= end {
            let (v, d) = (self.vel[n - 1], self.disp[n - 1]);
            return (0.0, v, d + v * (t - end));
        }
        let k = ((t / self.dt) as usize).min(n - 2);
        let tau = t - k as f64 * self.dt;
        let (a0, a1) = (self.acc[k], self.acc[k + 1]);
        let slope = (a1 - a0) / self.dt;
        let a = a0 + slope * tau;
        let v = self.vel[k] + a0 * tau + 0.5 * slope * tau * tau;
        let d =
            self.disp[k] + self.vel[k] * tau + 0.5 * a0 * tau * tau + slope * tau * tau * tau / 6.0;
        (a, v, d)
    }
}

/// Largest horizontal peak of the records, or the vertical one without any:
/// the component a target PGA or a protocol level refers to.
pub(crate) fn reference_peak(records: &[(Axis, AccelerationRecord)]) -> f64 {
    let peak = |horizontal: bool| {
        records
            .iter()
            .filter(|(a, _)| (*a != Axis::Z) == horizontal)
            .map(|(_, r)| r.peak())
            .fold(0.0, f64::max)
    };
    let h = peak(true);
    if h > 0.0 { h } else { peak(false) }
}

/// The shaking-table protocol: the records played once per level, each play
/// scaled so the strongest horizontal component (vertical if none) peaks at
/// the level [m/s²], with `rest` seconds (of record time) of stillness after it.
/// Refused when the protocol would hold more than [`MAX_SAMPLES`] samples per
/// component (worked out before anything is allocated).
pub fn protocol(
    records: &[(Axis, AccelerationRecord)],
    levels: &[f64],
    rest: f64,
) -> Result<Vec<(Axis, AccelerationRecord)>, GroundMotionError> {
    let reference = reference_peak(records);
    let mut out = Vec::with_capacity(records.len());
    for (axis, r) in records {
        let gap = (rest / r.dt).round();
        let total = levels.len() as f64 * (r.values.len() as f64 + gap);
        if !(gap.is_finite() && gap >= 0.0 && total <= MAX_SAMPLES as f64) {
            return Err(GroundMotionError::Invalid(format!(
                "a protocol of {} levels of {} samples with {rest} s of rest ({gap} samples) \
                 after each is more than the {MAX_SAMPLES} samples a record may hold \
                 ({}): shorten `rest_s` or `duration_s`",
                levels.len(),
                r.values.len(),
                r.source.display()
            )));
        }
        let gap = gap as usize;
        let mut values = Vec::with_capacity(total as usize);
        for &level in levels {
            let f = if reference > 0.0 {
                level / reference
            } else {
                0.0
            };
            values.extend(r.values.iter().map(|a| a * f));
            values.extend(std::iter::repeat_n(0.0, gap));
        }
        let record = AccelerationRecord {
            values,
            ..r.clone()
        };
        out.push((*axis, record));
    }
    Ok(out)
}

/// The prescribed motion of the ground and the foundation: up to three components.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundMotion {
    components: [Option<Component>; 3],
    /// Factor applied to the records to reach the target PGA (1 without one).
    pub scale: f64,
}

impl GroundMotion {
    /// Feeds `update` what the motion is made of (each component's step and
    /// accelerations, and the scale), for the scene hash of checkpoints.
    pub fn hash_into(&self, update: &mut dyn FnMut(&[u8])) {
        for c in &self.components {
            match c {
                None => update(&[0]),
                Some(c) => {
                    update(&[1]);
                    update(&c.dt.to_le_bytes());
                    update(&(c.acc.len() as u64).to_le_bytes());
                    for a in &c.acc {
                        update(&a.to_le_bytes());
                    }
                }
            }
        }
        update(&self.scale.to_le_bytes());
    }

    /// Builds the motion from records mapped to axes (at most one per axis).
    pub fn new(
        records: &[(Axis, AccelerationRecord)],
        options: GroundMotionOptions,
    ) -> Result<Self, GroundMotionError> {
        if records.is_empty() || records.len() > 3 {
            return Err(GroundMotionError::Invalid(format!(
                "one to three components are needed, {} given",
                records.len()
            )));
        }
        if options.time_scale.is_nan() || options.time_scale <= 0.0 {
            return Err(GroundMotionError::Invalid(format!(
                "time scale must be positive, found {}",
                options.time_scale
            )));
        }
        if options.target_pga_g.is_some() && options.scale != 1.0 {
            return Err(GroundMotionError::Invalid(format!(
                "both a target PGA ({} g) and a scale ({}) are given: keep one",
                options.target_pga_g.unwrap_or_default(),
                options.scale
            )));
        }
        if !(options.scale.is_finite() && options.scale > 0.0) {
            return Err(GroundMotionError::Invalid(format!(
                "scale must be positive and finite, found {}",
                options.scale
            )));
        }
        let mut seen = [false; 3];
        for (axis, r) in records {
            let dt = r.dt * options.time_scale;
            if r.values.len() < 2 || !(dt.is_finite() && dt > 0.0) {
                return Err(GroundMotionError::Invalid(format!(
                    "{}: {} samples at a step of {dt} s (after the time scale) is not a record \
                     (at least two samples at a positive, finite step)",
                    r.source.display(),
                    r.values.len()
                )));
            }
            if std::mem::replace(&mut seen[axis.index()], true) {
                return Err(GroundMotionError::Invalid(format!(
                    "two records on axis {axis:?} ({})",
                    r.source.display()
                )));
            }
        }
        let horizontal = records
            .iter()
            .filter(|(a, _)| *a != Axis::Z)
            .map(|(_, r)| r.peak())
            .fold(0.0, f64::max);
        let reference = if horizontal > 0.0 {
            horizontal
        } else {
            records.iter().map(|(_, r)| r.peak()).fold(0.0, f64::max)
        };
        let scale = match options.target_pga_g {
            None => options.scale,
            Some(target) => {
                if !target.is_finite() || target < 0.0 || reference == 0.0 {
                    return Err(GroundMotionError::Invalid(format!(
                        "cannot scale to a PGA of {target} g: the records peak at {} g",
                        reference / STANDARD_GRAVITY
                    )));
                }
                target * STANDARD_GRAVITY / reference
            }
        };
        let mut components: [Option<Component>; 3] = [None, None, None];
        for (axis, r) in records {
            let dt = r.dt * options.time_scale;
            let acc: Vec<f64> = r.values.iter().map(|a| a * scale).collect();
            let mut c = Component::integrate(dt, acc);
            if options.baseline == Baseline::EndAtRest {
                let n = c.acc.len();
                let t_end = c.end_time();
                let (v_end, d_end) = (c.vel[n - 1], c.disp[n - 1]);
                let c3 = (v_end - 2.0 * d_end / t_end) / (t_end * t_end);
                let c2 = (d_end - c3 * t_end.powi(3)) / (t_end * t_end);
                for (k, a) in c.acc.iter_mut().enumerate() {
                    *a -= 2.0 * c2 + 6.0 * c3 * (k as f64 * dt);
                }
                c = Component::integrate(dt, c.acc);
            }
            components[axis.index()] = Some(c);
        }
        Ok(GroundMotion { components, scale })
    }

    /// Reads `.AT2` files (one per axis) with the given options.
    pub fn from_at2_files(
        files: &[(Axis, &Path)],
        options: GroundMotionOptions,
    ) -> Result<Self, GroundMotionError> {
        let records = files
            .iter()
            .map(|(a, p)| Ok((*a, AccelerationRecord::from_at2(p)?)))
            .collect::<Result<Vec<_>, GroundMotionError>>()?;
        Self::new(&records, options)
    }

    fn eval(&self, t: f64, pick: impl Fn((f64, f64, f64)) -> f64) -> Vector3<f64> {
        let mut out = Vector3::zeros();
        for (k, c) in self.components.iter().enumerate() {
            if let Some(c) = c {
                out[k] = pick(c.at(t));
            }
        }
        out
    }

    /// Ground acceleration at time `t` [m/s²].
    pub fn acceleration(&self, t: f64) -> Vector3<f64> {
        self.eval(t, |x| x.0)
    }

    /// Ground velocity at time `t` [m/s].
    pub fn velocity(&self, t: f64) -> Vector3<f64> {
        self.eval(t, |x| x.1)
    }

    /// Ground displacement from its place at t = 0, at time `t` \[m\].
    pub fn displacement(&self, t: f64) -> Vector3<f64> {
        self.eval(t, |x| x.2)
    }

    /// End of the longest component \[s\].
    pub fn duration(&self) -> f64 {
        self.components
            .iter()
            .flatten()
            .map(Component::end_time)
            .fold(0.0, f64::max)
    }

    /// Peak absolute acceleration per axis after scaling [m/s²].
    pub fn peak_acceleration(&self) -> Vector3<f64> {
        let mut out = Vector3::zeros();
        for (k, c) in self.components.iter().enumerate() {
            if let Some(c) = c {
                out[k] = c.acc.iter().fold(0.0f64, |m, a| m.max(a.abs()));
            }
        }
        out
    }

    /// The ground plane at time `t`, its rest height `height` (vertical motion moves
    /// it, horizontal motion drags blocks on it by friction).
    pub fn ground_plane(&self, t: f64, height: f64) -> GroundPlane {
        GroundPlane {
            height: height + self.displacement(t).z,
            velocity: self.velocity(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn asset(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../assets/ground-motions")
            .join(name)
    }

    const ELC180: &str = "RSN6_IMPVALL.I_I-ELC180.AT2";

    #[test]
    fn reads_el_centro() {
        let r = AccelerationRecord::from_at2(asset(ELC180)).unwrap();
        assert_eq!(r.values.len(), 5372);
        assert_eq!(r.dt, 0.01);
        assert!((r.values[0] / STANDARD_GRAVITY - 0.9984852e-3).abs() < 1e-12);
        assert!((r.values[5371] / STANDARD_GRAVITY + 0.1790158e-3).abs() < 1e-12);
        // PGA of the 180° component: 0.2808 g in this file.
        assert!((r.peak() / STANDARD_GRAVITY - 0.2807955).abs() < 1e-6);
        let up = AccelerationRecord::from_at2(asset("RSN6_IMPVALL.I_I-ELC-UP.AT2")).unwrap();
        assert_eq!(up.values.len(), 5378);
    }

    #[test]
    fn a_protocol_plays_the_record_once_per_level_with_rests() {
        let r = AccelerationRecord::from_at2(asset(ELC180))
            .unwrap()
            .truncated(10.0);
        assert_eq!(r.values.len(), 1001);
        let g = STANDARD_GRAVITY;
        let p = protocol(&[(Axis::X, r.clone())], &[0.1 * g, 0.5 * g], 2.0).unwrap();
        let v = &p[0].1.values;
        let (play, gap) = (1001, 200);
        assert_eq!(v.len(), 2 * (play + gap));
        let peak = |s: &[f64]| s.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        assert!((peak(&v[..play]) - 0.1 * g).abs() < 1e-9);
        assert_eq!(peak(&v[play..play + gap]), 0.0);
        assert!((peak(&v[play + gap..2 * play + gap]) - 0.5 * g).abs() < 1e-9);
        // The same shape at each level.
        let k = 250;
        assert!((v[play + gap + k] / v[k] - 5.0).abs() < 1e-9);
    }

    #[test]
    fn both_header_styles() {
        let old = "PEER\nTITLE\nUNITS OF G\nNPTS=  3, DT=   .0100 SEC\n .1 .2\n -.3\n";
        let new = "PEER\nTITLE\nUNITS OF G\nNPTS= 3, DT= 0.0050 SEC,\n0.1 0.2 -3E-1\n";
        let a = AccelerationRecord::parse_at2(old, Path::new("old.AT2")).unwrap();
        let b = AccelerationRecord::parse_at2(new, Path::new("new.AT2")).unwrap();
        assert_eq!((a.dt, b.dt), (0.01, 0.005));
        assert_eq!(a.values, b.values);
        assert!((a.values[2] + 0.3 * STANDARD_GRAVITY).abs() < 1e-12);
    }

    fn err_at2(text: &str) -> String {
        AccelerationRecord::parse_at2(text, Path::new("bad.AT2"))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn bad_records_name_file_and_line() {
        let e = err_at2("PEER\nTITLE\n0.1 0.2 0.3\n");
        assert!(e.starts_with("bad.AT2:3:") && e.contains("NPTS"), "{e}");
        let e = err_at2("PEER\nT\nUNITS OF G\nNPTS= 4, DT= 0.01 SEC\n0.1 0.2\n0.3\n");
        assert!(
            e.starts_with("bad.AT2:6:") && e.contains("NPTS=4") && e.contains("3 values"),
            "{e}"
        );
        let e = err_at2("PEER\nT\nUNITS OF G\nNPTS= 2, DT= 0.01 SEC\n0.1 0.2\n0.3\n");
        assert!(e.starts_with("bad.AT2:6:"), "{e}");
        let e = err_at2("PEER\nT\nUNITS OF G\nNPTS= 3, DT= 0.01 SEC\n0.1 abc 0.2\n");
        assert!(e.starts_with("bad.AT2:5:") && e.contains("`abc`"), "{e}");
        let e = err_at2("PEER\nT\nUNITS OF G\nNPTS= 3, DT= 0.0 SEC\n0.1 0.2 0.3\n");
        assert!(e.starts_with("bad.AT2:4:") && e.contains("positive"), "{e}");
        let e = err_at2("PEER\nT\nUNITS OF G\nNPTS= 3, DT= -0.01 SEC\n0.1 0.2 0.3\n");
        assert!(e.contains("positive"), "{e}");
        let e = err_at2("PEER\nT\nUNITS OF G\nNPTS= x, DT= 0.01 SEC\n0.1 0.2 0.3\n");
        assert!(e.starts_with("bad.AT2:4:") && e.contains("NPTS"), "{e}");
        let e = AccelerationRecord::from_at2("/nonexistent/x.AT2")
            .unwrap_err()
            .to_string();
        assert!(e.contains("/nonexistent/x.AT2"), "{e}");
    }

    #[test]
    fn csv_in_g_or_si() {
        let text = "# test\ntime,accel\n0.0, 0.1\n0.02, 0.2\n0.04, -0.1\n";
        let g =
            AccelerationRecord::parse_csv(text, Path::new("a.csv"), AccelerationUnit::G).unwrap();
        assert!((g.dt - 0.02).abs() < 1e-15);
        assert!((g.values[1] - 0.2 * STANDARD_GRAVITY).abs() < 1e-12);
        let si = AccelerationRecord::parse_csv(
            text,
            Path::new("a.csv"),
            AccelerationUnit::MetresPerSecondSquared,
        )
        .unwrap();
        assert_eq!(si.values, vec![0.1, 0.2, -0.1]);
        let bad = |t: &str| {
            AccelerationRecord::parse_csv(t, Path::new("b.csv"), AccelerationUnit::G)
                .unwrap_err()
                .to_string()
        };
        assert!(bad("0 0.1\n0.01 0.2 0.3\n").starts_with("b.csv:2:"));
        assert!(bad("0 0.1\n0.01 x\n").starts_with("b.csv:2:"));
        assert!(bad("0 0.1\n0.01 0.2\n0.03 0.1\n").starts_with("b.csv:3:"));
        assert!(bad("0 0.1\n0 0.2\n").contains("positive"));
    }

    #[test]
    fn integration_is_exact_for_constant_acceleration() {
        let r = AccelerationRecord {
            source: "c".into(),
            dt: 0.1,
            values: vec![2.0; 11],
            ..Default::default()
        };
        let options = GroundMotionOptions {
            baseline: Baseline::None,
            ..Default::default()
        };
        let m = GroundMotion::new(&[(Axis::Y, r)], options).unwrap();
        for t in [0.05, 0.37, 1.0] {
            assert!((m.velocity(t).y - 2.0 * t).abs() < 1e-12);
            assert!((m.displacement(t).y - t * t).abs() < 1e-12);
            assert_eq!(m.acceleration(t).x, 0.0);
        }
        // After the end: coasting at the final velocity.
        assert!((m.displacement(1.5).y - (1.0 + 2.0 * 0.5)).abs() < 1e-12);
    }

    #[test]
    fn el_centro_scaled_and_baseline_corrected() {
        let files = [
            (Axis::X, asset(ELC180)),
            (Axis::Y, asset("RSN6_IMPVALL.I_I-ELC270.AT2")),
            (Axis::Z, asset("RSN6_IMPVALL.I_I-ELC-UP.AT2")),
        ];
        let files: Vec<(Axis, &Path)> = files.iter().map(|(a, p)| (*a, p.as_path())).collect();
        let options = GroundMotionOptions {
            target_pga_g: Some(0.5),
            ..Default::default()
        };
        let m = GroundMotion::from_at2_files(&files, options).unwrap();
        let peak = m.peak_acceleration() / STANDARD_GRAVITY;
        // The largest horizontal peak (x) reaches the target; the others keep ratios.
        assert!((peak.x - 0.5).abs() < 2e-3, "{peak:?}");
        assert!((peak.y / peak.x - 0.210743 / 0.2807955).abs() < 0.02);
        assert!((m.scale - 0.5 / 0.2807955).abs() < 1e-9);
        assert!((m.duration() - 53.77).abs() < 1e-9);
        // Ends at rest at its starting place; the peak displacement is tens of cm.
        let end = m.duration();
        assert!(m.displacement(end).norm() < 1e-9 && m.velocity(end).norm() < 1e-9);
        let mut peak_d: f64 = 0.0;
        let mut t = 0.0;
        while t < end {
            peak_d = peak_d.max(m.displacement(t).x.abs());
            t += 0.01;
        }
        assert!(peak_d > 0.05 && peak_d < 0.5, "{peak_d}");
        // Time scale: a 1:4 model runs the record twice as fast.
        let half = GroundMotion::from_at2_files(
            &files,
            GroundMotionOptions {
                time_scale: 0.5,
                ..Default::default()
            },
        )
        .unwrap();
        assert!((half.duration() - 0.5 * 53.77).abs() < 1e-9);
        let plain = GroundMotion::from_at2_files(&files, GroundMotionOptions::default()).unwrap();
        assert!((half.acceleration(1.0) - plain.acceleration(2.0)).norm() < 1e-9);
        // The ground plane follows the vertical motion.
        let g = plain.ground_plane(5.0, 1.0);
        assert!((g.height - 1.0 - plain.displacement(5.0).z).abs() < 1e-15);
    }

    /// Without correction, a record with a small offset drifts away; corrected, it
    /// ends at rest where it started.
    #[test]
    fn baseline_correction_removes_drift() {
        let values: Vec<f64> = (0..1000).map(|k| (k as f64 * 0.05).sin() + 0.01).collect();
        let r = AccelerationRecord {
            source: "s".into(),
            dt: 0.01,
            values,
            ..Default::default()
        };
        let raw = GroundMotion::new(
            &[(Axis::X, r.clone())],
            GroundMotionOptions {
                baseline: Baseline::None,
                ..Default::default()
            },
        )
        .unwrap();
        let fixed = GroundMotion::new(&[(Axis::X, r)], GroundMotionOptions::default()).unwrap();
        let end = raw.duration();
        assert!(raw.displacement(end).x.abs() > 0.1);
        assert!(fixed.displacement(end).x.abs() < 1e-12);
        assert!(fixed.velocity(end).x.abs() < 1e-12);
        assert_eq!(fixed.displacement(0.0).x, 0.0);
    }
}
