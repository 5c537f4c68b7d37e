//! An orbit camera around a target (z up): orbit, pan, zoom, the named views
//! iso/front/side/top, an explicit eye and target, and fitting to the model's bounds.

use glam::camera::rh::{proj::directx, view::look_at_mat4};
use glam::{Mat4, Vec3, Vec4};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NamedView {
    /// From the front-right, above: the usual overview.
    Iso,
    /// From −y looking along +y.
    Front,
    /// From +x looking along −x.
    Side,
    /// From above, x to the right.
    Top,
}

impl NamedView {
    pub const ALL: [NamedView; 4] = [
        NamedView::Iso,
        NamedView::Front,
        NamedView::Side,
        NamedView::Top,
    ];

    pub fn name(self) -> &'static str {
        match self {
            NamedView::Iso => "iso",
            NamedView::Front => "front",
            NamedView::Side => "side",
            NamedView::Top => "top",
        }
    }

    /// (yaw, pitch) in radians of the eye seen from the target.
    fn angles(self) -> (f32, f32) {
        use std::f32::consts::FRAC_PI_2;
        match self {
            NamedView::Iso => (-FRAC_PI_2 + 0.7, 0.5),
            NamedView::Front => (-FRAC_PI_2, 0.05),
            NamedView::Side => (0.0, 0.05),
            NamedView::Top => (-FRAC_PI_2, MAX_PITCH),
        }
    }
}

/// How a camera is chosen from the command line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CameraSpec {
    Named(NamedView),
    Explicit { eye: Vec3, target: Vec3 },
}

impl std::str::FromStr for CameraSpec {
    type Err = String;

    /// `iso`, `front`, `side`, `top`, or `eye=x,y,z;target=x,y,z`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if let Some(v) = NamedView::ALL.into_iter().find(|v| v.name() == s) {
            return Ok(CameraSpec::Named(v));
        }
        let bad = || {
            format!("camera {s:?}: expected iso, front, side, top or \"eye=x,y,z;target=x,y,z\"")
        };
        let mut eye = None;
        let mut target = None;
        for part in s.split(';') {
            let (key, value) = part.split_once('=').ok_or_else(bad)?;
            let xyz: Vec<f32> = value
                .split(',')
                .map(|c| c.trim().parse::<f32>())
                .collect::<Result<_, _>>()
                .map_err(|_| bad())?;
            if xyz.len() != 3 || xyz.iter().any(|c| !c.is_finite()) {
                return Err(bad());
            }
            let v = Vec3::new(xyz[0], xyz[1], xyz[2]);
            match key.trim() {
                "eye" => eye = Some(v),
                "target" => target = Some(v),
                _ => return Err(bad()),
            }
        }
        match (eye, target) {
            (Some(eye), Some(target)) if eye.distance(target) > 0.0 => {
                Ok(CameraSpec::Explicit { eye, target })
            }
            _ => Err(bad()),
        }
    }
}

/// Just short of straight down, so the up vector stays defined.
const MAX_PITCH: f32 = 1.5697;

/// Axis-aligned bounds of the model \[m\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
}

impl Bounds {
    /// Bounds of boxes given by centres and bounding radii; a unit box when empty.
    pub fn of_spheres(centres: impl IntoIterator<Item = (Vec3, f32)>) -> Bounds {
        let mut min = Vec3::splat(f32::INFINITY);
        let mut max = Vec3::splat(f32::NEG_INFINITY);
        for (c, r) in centres {
            if c.is_finite() {
                min = min.min(c - Vec3::splat(r));
                max = max.max(c + Vec3::splat(r));
            }
        }
        if min.x > max.x {
            return Bounds {
                min: Vec3::new(-1.0, -1.0, 0.0),
                max: Vec3::new(1.0, 1.0, 2.0),
            };
        }
        Bounds { min, max }
    }

    pub fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    pub fn radius(&self) -> f32 {
        ((self.max - self.min).length() * 0.5).max(0.1)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub target: Vec3,
    /// Angle of the eye around z from +x \[rad\].
    pub yaw: f32,
    /// Elevation of the eye above the target's horizontal plane \[rad\].
    pub pitch: f32,
    pub distance: f32,
    /// Vertical field of view \[rad\]; in orthographic mode it sets the visible
    /// height, 2 · distance · tan(fov_y / 2), so switching keeps the framing.
    pub fov_y: f32,
    /// Parallel projection: sizes do not shrink with depth (front, side and top
    /// views for measuring; the scale bar is exact everywhere).
    pub orthographic: bool,
}

impl Default for Camera {
    fn default() -> Self {
        Camera::named(
            NamedView::Iso,
            &Bounds {
                min: Vec3::new(-1.0, -1.0, 0.0),
                max: Vec3::new(1.0, 1.0, 2.0),
            },
            1.0,
        )
    }
}

impl Camera {
    const FOV_Y: f32 = 0.7;

    /// A named view framing `bounds` for a viewport of `aspect` = width / height.
    pub fn named(view: NamedView, bounds: &Bounds, aspect: f32) -> Camera {
        let (yaw, pitch) = view.angles();
        let mut cam = Camera {
            target: bounds.centre(),
            yaw,
            pitch,
            distance: 1.0,
            fov_y: Self::FOV_Y,
            orthographic: false,
        };
        cam.fit(bounds, aspect);
        cam
    }

    pub fn looking(eye: Vec3, target: Vec3) -> Camera {
        let d = eye - target;
        let distance = d.length().max(1e-3);
        Camera {
            target,
            yaw: d.y.atan2(d.x),
            pitch: (d.z / distance)
                .clamp(-1.0, 1.0)
                .asin()
                .clamp(-MAX_PITCH, MAX_PITCH),
            distance,
            fov_y: Self::FOV_Y,
            orthographic: false,
        }
    }

    pub fn from_spec(spec: CameraSpec, bounds: &Bounds, aspect: f32) -> Camera {
        match spec {
            CameraSpec::Named(v) => Camera::named(v, bounds, aspect),
            CameraSpec::Explicit { eye, target } => Camera::looking(eye, target),
        }
    }

    /// Moves the eye back along its direction until the bounding sphere fits the
    /// narrower of the two fields of view.
    pub fn fit(&mut self, bounds: &Bounds, aspect: f32) {
        self.target = bounds.centre();
        let half_y = self.fov_y * 0.5;
        let half_x = (half_y.tan() * aspect.max(1e-3)).atan();
        let half = half_y.min(half_x);
        self.distance = bounds.radius() / half.sin() * 1.05;
    }

    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * cy, cp * sy, sp)
    }

    pub fn view(&self) -> Mat4 {
        look_at_mat4(self.eye(), self.target, Vec3::Z)
    }

    pub fn projection(&self, aspect: f32) -> Mat4 {
        let near = (self.distance * 0.01).max(0.01);
        let far = self.distance * 100.0 + 100.0;
        if self.orthographic {
            let half_h = self.distance * (self.fov_y * 0.5).tan();
            let half_w = half_h * aspect.max(1e-3);
            return directx::orthographic(-half_w, half_w, -half_h, half_h, near, far);
        }
        directx::perspective(self.fov_y, aspect.max(1e-3), near, far)
    }

    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// Orbit by a mouse drag of (dx, dy) pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Pan so the point under the cursor follows it, for a viewport `height` pixels tall.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        let view = self.view();
        let right = Vec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
        let up = Vec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y);
        let per_pixel = 2.0 * self.distance * (self.fov_y * 0.5).tan() / height.max(1.0);
        self.target += (-dx * right + dy * up) * per_pixel;
    }

    /// Zoom by scroll `steps` (positive: closer).
    pub fn zoom(&mut self, steps: f32) {
        self.distance = (self.distance * (-0.12 * steps).exp()).clamp(0.05, 1.0e5);
    }

    /// The ray through pixel (x, y) of a `width`×`height` viewport: (origin, unit direction).
    pub fn ray(&self, x: f32, y: f32, width: f32, height: f32) -> (Vec3, Vec3) {
        let inv = self.view_projection(width / height.max(1.0)).inverse();
        let ndc_x = 2.0 * x / width.max(1.0) - 1.0;
        let ndc_y = 1.0 - 2.0 * y / height.max(1.0);
        let unproject = |z: f32| {
            let p = inv * Vec4::new(ndc_x, ndc_y, z, 1.0);
            p.truncate() / p.w
        };
        let near = unproject(0.0);
        let far = unproject(1.0);
        (near, (far - near).normalize())
    }

    /// Pixel coordinates of a world point (x right, y down), `None` behind the eye.
    pub fn project(&self, p: Vec3, width: f32, height: f32) -> Option<(f32, f32)> {
        let clip = self.view_projection(width / height) * p.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(((ndc.x + 1.0) * 0.5 * width, (1.0 - ndc.y) * 0.5 * height))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds() -> Bounds {
        Bounds {
            min: Vec3::new(0.0, 0.0, 0.0),
            max: Vec3::new(10.0, 6.0, 9.0),
        }
    }

    #[test]
    fn named_views_put_the_model_in_frame() {
        let b = bounds();
        for v in NamedView::ALL {
            let cam = Camera::named(v, &b, 16.0 / 9.0);
            for corner in [
                b.min,
                b.max,
                Vec3::new(10.0, 0.0, 9.0),
                Vec3::new(0.0, 6.0, 0.0),
            ] {
                let (x, y) = cam.project(corner, 1600.0, 900.0).unwrap();
                assert!(
                    (0.0..=1600.0).contains(&x) && (0.0..=900.0).contains(&y),
                    "{v:?}"
                );
            }
        }
    }

    #[test]
    fn front_looks_along_plus_y_and_top_looks_down() {
        let b = bounds();
        let front = Camera::named(NamedView::Front, &b, 1.0);
        assert!(front.eye().y < b.min.y);
        let top = Camera::named(NamedView::Top, &b, 1.0);
        assert!(top.eye().z > b.max.z);
        // Top view: +x to the right of the image.
        let (x0, _) = top.project(Vec3::new(0.0, 3.0, 0.0), 100.0, 100.0).unwrap();
        let (x1, _) = top
            .project(Vec3::new(10.0, 3.0, 0.0), 100.0, 100.0)
            .unwrap();
        assert!(x1 > x0);
    }

    #[test]
    fn ray_through_projected_point_passes_through_it() {
        let cam = Camera::named(NamedView::Iso, &bounds(), 1.5);
        let p = Vec3::new(3.0, 2.0, 4.0);
        let (x, y) = cam.project(p, 300.0, 200.0).unwrap();
        let (o, d) = cam.ray(x, y, 300.0, 200.0);
        let closest = o + d * (p - o).dot(d);
        assert!(closest.distance(p) < 1e-3);
    }

    #[test]
    fn explicit_camera_parses_and_keeps_eye() {
        let spec: CameraSpec = "eye=20,-30,15;target=5,3,4".parse().unwrap();
        let cam = Camera::from_spec(spec, &bounds(), 1.0);
        assert!(cam.eye().distance(Vec3::new(20.0, -30.0, 15.0)) < 1e-3);
        assert!("eye=1,2;target=0,0,0".parse::<CameraSpec>().is_err());
        assert!("eye=1,1,1;target=1,1,1".parse::<CameraSpec>().is_err());
        assert!("diagonal".parse::<CameraSpec>().is_err());
        assert_eq!(
            "top".parse::<CameraSpec>(),
            Ok(CameraSpec::Named(NamedView::Top))
        );
    }

    #[test]
    fn zoom_and_orbit_stay_bounded() {
        let mut cam = Camera::default();
        let d = cam.distance;
        cam.zoom(1.0);
        assert!(cam.distance < d);
        cam.orbit(0.0, -1.0e6);
        assert!(cam.pitch >= -MAX_PITCH);
        let t = cam.target;
        cam.pan(10.0, 0.0, 100.0);
        assert!(cam.target.distance(t) > 0.0);
    }

    #[test]
    fn orthographic_views_frame_the_model_without_perspective() {
        let b = bounds();
        for v in [NamedView::Front, NamedView::Side, NamedView::Top] {
            let mut cam = Camera::named(v, &b, 16.0 / 9.0);
            cam.orthographic = true;
            for corner in [b.min, b.max] {
                let (x, y) = cam.project(corner, 1600.0, 900.0).unwrap();
                assert!((0.0..=1600.0).contains(&x) && (0.0..=900.0).contains(&y));
            }
        }
        // Front view along +y: points differing only in depth land on one pixel.
        let mut cam = Camera::named(NamedView::Front, &b, 1.0);
        cam.pitch = 0.0;
        cam.orthographic = true;
        let near = cam.project(Vec3::new(2.0, 0.0, 3.0), 500.0, 500.0).unwrap();
        let far = cam.project(Vec3::new(2.0, 6.0, 3.0), 500.0, 500.0).unwrap();
        assert!((near.0 - far.0).abs() < 1e-2 && (near.1 - far.1).abs() < 1e-2);
        // The pick ray through a projected point passes through it.
        let p = Vec3::new(7.0, 2.0, 5.0);
        let (x, y) = cam.project(p, 500.0, 500.0).unwrap();
        let (o, d) = cam.ray(x, y, 500.0, 500.0);
        let off = (p - o) - d * (p - o).dot(d);
        assert!(off.length() < 1e-2, "{off:?}");
    }
}
