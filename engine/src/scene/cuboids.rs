//! The `[cuboids]` section: loose rigid cuboids, given one by one
//! (`[[cuboids.block]]`) or generated as a seeded pile (`[[cuboids.pile]]`).
//!
//! They are blocks without interfaces, run by the same step as a frame's
//! blocks: drop, bounce, slide, stack and pile tests, debris scenes and the
//! debris benchmark are scenes like any other, not separate loops.

use nalgebra::{UnitQuaternion, Vector3};
use serde::Deserialize;

use super::error::SceneError;
use super::locate::Seg;
use super::ranges::ErrAt;

/// Density of a cuboid that names neither a density nor a material [kg/m³]
/// (normal-weight concrete).
pub const DEFAULT_DENSITY_KG_M3: f64 = 2500.0;
/// Most cuboids one scene may ask for (explicit and generated together).
pub const MAX_CUBOIDS: u64 = 1_000_000;
/// Largest cuboid edge and largest coordinate [m].
pub const MAX_CUBOID_LENGTH_M: f64 = 10_000.0;
/// Largest density [kg/m³] (osmium is 22 590).
pub const MAX_DENSITY_KG_M3: f64 = 50_000.0;
/// Largest angular velocity component [rad/s].
pub const MAX_SPIN_RAD_S: f64 = 1e4;

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields, default)]
pub struct RawCuboids {
    pub block: Vec<RawCuboid>,
    pub pile: Vec<RawPile>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawCuboid {
    pub size_m: [f64; 3],
    pub position_m: [f64; 3],
    /// Rotations about x, then y, then z (roll, pitch, yaw) [°].
    #[serde(default)]
    pub orientation_deg: [f64; 3],
    #[serde(default)]
    pub velocity_m_s: [f64; 3],
    #[serde(default)]
    pub angular_velocity_rad_s: [f64; 3],
    pub density_kg_m3: Option<f64>,
    pub material: Option<String>,
    /// Held in place (a fixed post, a wall): moves with nothing.
    #[serde(default)]
    pub fixed: bool,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RawPile {
    pub count: u64,
    pub size_m: [f64; 3],
    /// Plan distance between neighbouring centres in a layer [m].
    pub spacing_m: f64,
    #[serde(default = "one")]
    pub layers: u64,
    /// Height of the first layer's centres [m].
    pub bottom_m: f64,
    /// Height between layers [m]; each layer is also shifted by half a spacing.
    #[serde(default)]
    pub layer_height_m: f64,
    /// Plan position of the first centre [m].
    #[serde(default)]
    pub origin_m: [f64; 2],
    /// Roll and pitch drawn in ±`tilt_deg`, yaw in ±`yaw_deg` [°].
    #[serde(default)]
    pub tilt_deg: f64,
    #[serde(default)]
    pub yaw_deg: f64,
    /// Horizontal velocity components drawn in ±½ of this [m/s].
    #[serde(default)]
    pub speed_m_s: f64,
    /// Plan positions jittered by up to this [m].
    #[serde(default)]
    pub jitter_m: f64,
    #[serde(default = "one")]
    pub seed: u64,
    pub density_kg_m3: Option<f64>,
    pub material: Option<String>,
}

fn one() -> u64 {
    1
}

/// One loose cuboid, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Cuboid {
    pub half_extents: Vector3<f64>,
    pub position: Vector3<f64>,
    pub orientation: UnitQuaternion<f64>,
    pub velocity: Vector3<f64>,
    pub angular_velocity: Vector3<f64>,
    /// \[kg/m³\]
    pub density: f64,
    pub fixed: bool,
}

impl Cuboid {
    /// Half-extents of its world-aligned bounding box \[m\].
    pub fn reach(&self) -> Vector3<f64> {
        let r = self.orientation.to_rotation_matrix();
        let m = r.matrix();
        Vector3::from_fn(|i, _| {
            (0..3)
                .map(|j| (m[(i, j)] * self.half_extents[j]).abs())
                .sum()
        })
    }
}

/// Names a key of the section: `cuboids.<table>[i].<key>`.
fn key(table: &str, i: usize, k: &str) -> Vec<Seg> {
    vec![
        Seg::Key("cuboids".into()),
        Seg::Key(table.into()),
        Seg::Index(i),
        Seg::Key(k.into()),
    ]
}

struct Check<'a> {
    err: ErrAt<'a>,
    /// Densities of the scene's named concretes.
    materials: &'a dyn Fn(&str) -> Option<f64>,
}

impl Check<'_> {
    fn within(&self, v: f64, lo: f64, hi: f64, p: &[Seg], what: &str) -> Result<f64, SceneError> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            Err((self.err)(
                p,
                format!("{what} must be in [{lo}, {hi}], got {v}"),
            ))
        }
    }

    fn vector(
        &self,
        v: [f64; 3],
        limit: f64,
        p: &[Seg],
        unit: &str,
    ) -> Result<Vector3<f64>, SceneError> {
        for x in v {
            self.within(x, -limit, limit, p, &format!("each component [{unit}]"))?;
        }
        Ok(Vector3::from(v))
    }

    fn half_extents(&self, size: [f64; 3], p: &[Seg]) -> Result<Vector3<f64>, SceneError> {
        for x in size {
            if !(x.is_finite() && x > 0.0 && x <= MAX_CUBOID_LENGTH_M) {
                return Err((self.err)(
                    p,
                    format!(
                        "each edge must be positive and at most {MAX_CUBOID_LENGTH_M} m, got {x}"
                    ),
                ));
            }
        }
        Ok(Vector3::from(size) * 0.5)
    }

    fn density(
        &self,
        density: Option<f64>,
        material: &Option<String>,
        at: &dyn Fn(&str) -> Vec<Seg>,
    ) -> Result<f64, SceneError> {
        match (density, material) {
            (Some(_), Some(_)) => Err((self.err)(
                &at("material"),
                "give either `density_kg_m3` or `material`, not both".into(),
            )),
            (Some(d), None) => {
                if d.is_finite() && d > 0.0 && d <= MAX_DENSITY_KG_M3 {
                    Ok(d)
                } else {
                    Err((self.err)(
                        &at("density_kg_m3"),
                        format!("must be positive and at most {MAX_DENSITY_KG_M3} kg/m³, got {d}"),
                    ))
                }
            }
            (None, Some(name)) => (self.materials)(name).ok_or_else(|| {
                (self.err)(
                    &at("material"),
                    format!("no concrete `{name}` in [materials.concrete]"),
                )
            }),
            (None, None) => Ok(DEFAULT_DENSITY_KG_M3),
        }
    }
}

/// Rotation about x by roll, then y by pitch, then z by yaw \[rad\].
fn orientation(rpy: Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z)
}

/// The section's cuboids, explicit ones first, then each pile in order.
/// `materials` gives the density of a named concrete.
pub(super) fn validate(
    raw: &RawCuboids,
    err: ErrAt,
    materials: &dyn Fn(&str) -> Option<f64>,
) -> Result<Vec<Cuboid>, SceneError> {
    let c = Check { err, materials };
    let total = raw.block.len() as u64
        + raw
            .pile
            .iter()
            .map(|p| p.count)
            .fold(0u64, u64::saturating_add);
    if total > MAX_CUBOIDS {
        let p = vec![Seg::Key("cuboids".into())];
        return Err(err(&p, format!("{total} cuboids: at most {MAX_CUBOIDS}")));
    }
    let mut out = Vec::with_capacity(total as usize);
    for (i, b) in raw.block.iter().enumerate() {
        let at = |k: &str| key("block", i, k);
        let cuboid = Cuboid {
            half_extents: c.half_extents(b.size_m, &at("size_m"))?,
            position: c.vector(b.position_m, MAX_CUBOID_LENGTH_M, &at("position_m"), "m")?,
            orientation: orientation(
                c.vector(b.orientation_deg, 360.0, &at("orientation_deg"), "°")?
                    .map(f64::to_radians),
            ),
            velocity: c.vector(
                b.velocity_m_s,
                super::ranges::MAX_VELOCITY_M_S,
                &at("velocity_m_s"),
                "m/s",
            )?,
            angular_velocity: c.vector(
                b.angular_velocity_rad_s,
                MAX_SPIN_RAD_S,
                &at("angular_velocity_rad_s"),
                "rad/s",
            )?,
            density: c.density(b.density_kg_m3, &b.material, &at)?,
            fixed: b.fixed,
        };
        let low = cuboid.position.z - cuboid.reach().z;
        if low < -1e-9 {
            return Err(err(
                &at("position_m"),
                format!("the cuboid reaches {:.3} m below the ground (z = 0)", -low),
            ));
        }
        out.push(cuboid);
    }
    for (i, p) in raw.pile.iter().enumerate() {
        pile(&c, p, i, &mut out)?;
    }
    Ok(out)
}

/// xorshift64: a seeded, portable stream of uniform numbers in [0, 1), so a
/// pile is the same on every machine and for every engine it is compared with.
struct Stream(u64);

impl Stream {
    fn new(seed: u64) -> Stream {
        // Zero is xorshift's fixed point; mix the seed so 0 and 1 differ too.
        Stream(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    fn next(&mut self) -> f64 {
        let s = &mut self.0;
        *s ^= *s << 13;
        *s ^= *s >> 7;
        *s ^= *s << 17;
        (*s >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in ±`half`.
    fn symmetric(&mut self, half: f64) -> f64 {
        (2.0 * self.next() - 1.0) * half
    }
}

/// Generates pile `i`: `count` cuboids on a square grid of `spacing` in
/// `layers` layers, each layer shifted by half a spacing in plan and raised by
/// `layer_height`; refuses a pile whose cuboids could touch each other or the
/// ground at the start.
fn pile(c: &Check, p: &RawPile, i: usize, out: &mut Vec<Cuboid>) -> Result<(), SceneError> {
    let at = |k: &str| key("pile", i, k);
    if p.count == 0 {
        return Err((c.err)(&at("count"), "must be at least 1".into()));
    }
    let half = c.half_extents(p.size_m, &at("size_m"))?;
    let spacing = c.within(
        p.spacing_m,
        1e-6,
        MAX_CUBOID_LENGTH_M,
        &at("spacing_m"),
        "spacing [m]",
    )?;
    if p.layers == 0 || p.layers > p.count {
        return Err((c.err)(
            &at("layers"),
            format!(
                "must be between 1 and the count ({}), got {}",
                p.count, p.layers
            ),
        ));
    }
    let bottom = c.within(
        p.bottom_m,
        0.0,
        MAX_CUBOID_LENGTH_M,
        &at("bottom_m"),
        "height [m]",
    )?;
    let rise = c.within(
        p.layer_height_m,
        0.0,
        MAX_CUBOID_LENGTH_M,
        &at("layer_height_m"),
        "height [m]",
    )?;
    let origin = [
        c.within(
            p.origin_m[0],
            -MAX_CUBOID_LENGTH_M,
            MAX_CUBOID_LENGTH_M,
            &at("origin_m"),
            "each component [m]",
        )?,
        c.within(
            p.origin_m[1],
            -MAX_CUBOID_LENGTH_M,
            MAX_CUBOID_LENGTH_M,
            &at("origin_m"),
            "each component [m]",
        )?,
    ];
    let tilt = c
        .within(p.tilt_deg, 0.0, 180.0, &at("tilt_deg"), "angle [°]")?
        .to_radians();
    let yaw = c
        .within(p.yaw_deg, 0.0, 180.0, &at("yaw_deg"), "angle [°]")?
        .to_radians();
    let speed = c.within(
        p.speed_m_s,
        0.0,
        super::ranges::MAX_VELOCITY_M_S,
        &at("speed_m_s"),
        "speed [m/s]",
    )?;
    let jitter = c.within(
        p.jitter_m,
        0.0,
        0.5 * spacing,
        &at("jitter_m"),
        "jitter [m] (at most half the spacing)",
    )?;
    let density = c.density(p.density_kg_m3, &p.material, &at)?;
    if p.layers > 1 && rise == 0.0 {
        return Err((c.err)(
            &at("layer_height_m"),
            "give the height between layers".into(),
        ));
    }

    let per_layer = p.count.div_ceil(p.layers);
    let side = (per_layer as f64).sqrt().ceil() as u64;
    let mut rnd = Stream::new(p.seed);
    let first = out.len();
    let mut reach = Vector3::<f64>::zeros();
    for k in 0..p.count {
        let (layer, cell) = (k / per_layer, k % per_layer);
        let shift = 0.5 * spacing * layer as f64;
        let plan = [
            origin[0] + spacing * (cell % side) as f64 + shift + rnd.symmetric(jitter),
            origin[1] + spacing * (cell / side) as f64 + shift + rnd.symmetric(jitter),
        ];
        let rpy = Vector3::new(rnd.symmetric(tilt), rnd.symmetric(tilt), rnd.symmetric(yaw));
        let cuboid = Cuboid {
            half_extents: half,
            position: Vector3::new(plan[0], plan[1], bottom + rise * layer as f64),
            orientation: orientation(rpy),
            velocity: Vector3::new(rnd.symmetric(0.5 * speed), rnd.symmetric(0.5 * speed), 0.0),
            angular_velocity: Vector3::zeros(),
            density,
            fixed: false,
        };
        reach = reach.sup(&cuboid.reach());
        out.push(cuboid);
    }
    // Neighbours sit a spacing apart in plan less twice the jitter, layers a
    // layer height apart: their bounding boxes must not meet.
    if spacing - 2.0 * jitter < 2.0 * reach.x.max(reach.y) {
        return Err((c.err)(
            &at("spacing_m"),
            format!(
                "neighbouring cuboids would overlap: they reach {:.3} m across in plan; use a spacing of at least {:.3} m",
                2.0 * reach.x.max(reach.y),
                2.0 * reach.x.max(reach.y) + 2.0 * jitter
            ),
        ));
    }
    if p.layers > 1 && rise < 2.0 * reach.z {
        return Err((c.err)(
            &at("layer_height_m"),
            format!(
                "layers would overlap: the cuboids reach {:.3} m in height; use at least that",
                2.0 * reach.z
            ),
        ));
    }
    if bottom < reach.z {
        return Err((c.err)(
            &at("bottom_m"),
            format!(
                "the first layer would reach below the ground: use at least {:.3} m",
                reach.z
            ),
        ));
    }
    debug_assert_eq!(out.len() - first, p.count as usize);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{SceneError, parse};

    const HEAD: &str = "[scene]\nname = \"c\"\nend_time_s = 1.0\noutput_interval_s = 0.1\n\
                        [effects]\ncontacts = true\n[settling]\nenabled = false\n";

    fn located(text: &str) -> (usize, String, String) {
        match parse(text, "c.toml") {
            Err(SceneError::Invalid(l)) => (l.line, l.field, l.reason),
            other => panic!("expected a located error, got {other:?}"),
        }
    }

    #[test]
    fn explicit_cuboid_is_read_in_si_units() {
        let text = format!(
            "{HEAD}[[cuboids.block]]\nsize_m = [1.0, 0.8, 0.5]\nposition_m = [2, 0, 3]\n\
             orientation_deg = [0, 0, 90]\nvelocity_m_s = [1, 0, 0]\nfixed = true\n\
             [[cuboids.block]]\nsize_m = [1, 1, 1]\nposition_m = [0, 0, 0.5]\nmaterial = \"C\"\n\
             [materials.concrete.C]\nfc_mpa = 30\nft_mpa = 3\nec_mpa = 30000\neps_co = 0.002\n\
             eps_cu = 0.0035\ndensity_kg_m3 = 2400\n"
        );
        let s = parse(&text, "c.toml").unwrap();
        assert_eq!(s.cuboids.len(), 2);
        let c = &s.cuboids[0];
        assert_eq!(c.half_extents, nalgebra::Vector3::new(0.5, 0.4, 0.25));
        assert!(c.fixed && c.density == super::DEFAULT_DENSITY_KG_M3);
        // Turned 90° about z: the long edge lies along y.
        assert!((c.reach() - nalgebra::Vector3::new(0.4, 0.5, 0.25)).norm() < 1e-12);
        assert_eq!(s.cuboids[1].density, 2400.0);
        assert!(s.frame.storeys.is_empty());
    }

    #[test]
    fn pile_is_seeded_counted_and_clear_of_itself() {
        let pile = "[[cuboids.pile]]\ncount = 50\nsize_m = [0.3, 0.3, 1.0]\nspacing_m = 1.2\n\
                    layers = 2\nbottom_m = 1.5\nlayer_height_m = 1.5\ntilt_deg = 180\n\
                    yaw_deg = 180\nspeed_m_s = 1.0\nseed = 3\n";
        let a = parse(&format!("{HEAD}{pile}"), "c.toml").unwrap().cuboids;
        let b = parse(&format!("{HEAD}{pile}"), "c.toml").unwrap().cuboids;
        assert_eq!(a.len(), 50);
        assert_eq!(a, b, "the same seed gives the same pile");
        let other = parse(
            &format!("{HEAD}{}", pile.replace("seed = 3", "seed = 4")),
            "c.toml",
        );
        assert_ne!(a, other.unwrap().cuboids);
        // 25 a layer on a 5 × 5 grid; the second layer shifted and raised.
        assert_eq!(a[5].position.y, 1.2);
        assert_eq!(a[25].position.z, 3.0);
        assert_eq!(a[25].position.x, 0.6);
        for c in &a {
            assert!(c.position.z - c.reach().z > 0.0);
            assert!(c.velocity.x.abs() <= 0.5 && c.velocity.z == 0.0);
        }
    }

    #[test]
    fn bad_cuboids_are_located() {
        let (line, field, reason) = located(&format!(
            "{HEAD}[[cuboids.block]]\nsize_m = [1, 0, 1]\nposition_m = [0, 0, 1]\n"
        ));
        assert_eq!((line, field.as_str()), (10, "cuboids.block[0].size_m"));
        assert!(reason.contains("positive"), "{reason}");

        let (line, field, reason) = located(&format!(
            "{HEAD}[[cuboids.block]]\nsize_m = [1, 1, 1]\nposition_m = [0, 0, 0.2]\n"
        ));
        assert_eq!((line, field.as_str()), (11, "cuboids.block[0].position_m"));
        assert!(reason.contains("below the ground"), "{reason}");

        let (_, field, reason) = located(&format!(
            "{HEAD}[[cuboids.pile]]\ncount = 10\nsize_m = [1, 1, 1]\nspacing_m = 1.0\n\
             bottom_m = 1\ntilt_deg = 45\n"
        ));
        assert_eq!(field, "cuboids.pile[0].spacing_m");
        assert!(reason.contains("overlap"), "{reason}");

        let (_, field, reason) = located(&format!(
            "{HEAD}[[cuboids.block]]\nsize_m = [1, 1, 1]\nposition_m = [0, 0, 1]\n\
             material = \"none\"\n"
        ));
        assert_eq!(field, "cuboids.block[0].material");
        assert!(reason.contains("no concrete `none`"), "{reason}");

        let (line, _, reason) = located(HEAD);
        assert_eq!(line, 1);
        assert!(
            reason.contains("`[frame]` or loose `[cuboids]`"),
            "{reason}"
        );

        let (_, field, _) = located(&format!(
            "{HEAD}[[cuboids.pile]]\ncount = 0\nsize_m = [1, 1, 1]\nspacing_m = 2\nbottom_m = 1\n"
        ));
        assert_eq!(field, "cuboids.pile[0].count");
    }
}
