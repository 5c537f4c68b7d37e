//! The response of the frame at an output instant, relative to the ground:
//! floor displacements, interstorey drifts, base reactions from the foundation
//! interfaces' springs, roof acceleration, and the ground motion applied.

use nalgebra::{Matrix3, Vector3};

use super::levels::{LevelBlock, Levels};
use crate::pipeline::world::World;
use crate::record::ResponseSample;

/// The levels of the world's frame, from its positions at rest.
pub fn levels_of(w: &World) -> Levels {
    let b = &w.bodies.blocks;
    let rest = |i: usize| {
        w.bodies
            .reference_position
            .get(i)
            .copied()
            .unwrap_or(b.position[i])
    };
    let blocks: Vec<LevelBlock> = (0..b.len())
        .map(|i| LevelBlock {
            kind: b.info[i].kind,
            storey: b.info[i].storey,
            grid: b.info[i].grid,
            top: rest(i).z + b.half_extents[i].z,
        })
        .collect();
    Levels::new(&blocks)
}

/// Displacement of block `i` relative to the ground since t = 0 \[m\].
pub fn relative_displacement(w: &World, i: usize) -> Vector3<f64> {
    let rest = w
        .bodies
        .reference_position
        .get(i)
        .copied()
        .unwrap_or(w.bodies.blocks.position[i]);
    w.bodies.blocks.position[i] - rest - w.ground.displacement
}

/// Mean displacement relative to the ground of the blocks still in the model.
pub fn mean_displacement(w: &World, blocks: &[usize]) -> Vector3<f64> {
    let (sum, n) = blocks
        .iter()
        .filter(|&&i| !w.bodies.removed[i])
        .fold((Vector3::zeros(), 0usize), |(s, n), &i| {
            (s + relative_displacement(w, i), n + 1)
        });
    if n == 0 { sum } else { sum / n as f64 }
}

/// Force of interface `i`'s springs on its block A, in world axes \[N\]: the
/// spring forces `[normal, t1, t2]` taken back through the interface frame the
/// bond stage used.
pub fn interface_force_on_a(w: &World, i: usize) -> Vector3<f64> {
    let (b, ifs, sp) = (
        &w.bodies.blocks,
        &w.topology.interfaces,
        &w.topology.springs,
    );
    let (ia, ib) = (ifs.block_a[i] as usize, ifs.block_b[i] as usize);
    let axa = b.rotation[ia] * ifs.axes_a[i];
    let axb = b.rotation[ib] * ifs.axes_b[i];
    let n = (axa.column(0) + axb.column(0)).normalize();
    let t_sum = axa.column(1) + axb.column(1);
    let t1 = (t_sum - n * n.dot(&t_sum)).normalize();
    let t2 = n.cross(&t1);
    let to_world = Matrix3::from_columns(&[n, t1, t2]);
    let base = i * sp.stride;
    let sum = (0..ifs.spring_count[i] as usize)
        .filter(|&k| !sp.state[base + k].is_removed())
        .map(|k| Vector3::from(sp.force[base + k]))
        .fold(Vector3::zeros(), |a, f| a + f);
    to_world * sum
}

/// Force of the foundations on the structure \[N\], summed over the active
/// interfaces between a kinematic and a dynamic block.
pub fn base_reaction(w: &World) -> Vector3<f64> {
    let (b, ifs) = (&w.bodies.blocks, &w.topology.interfaces);
    let mut r = Vector3::zeros();
    for i in 0..ifs.len() {
        if !ifs.active[i] {
            continue;
        }
        let (ka, kb) = (
            b.kinematic[ifs.block_a[i] as usize],
            b.kinematic[ifs.block_b[i] as usize],
        );
        match (ka, kb) {
            // The foundation is A: the structure (B) gets the opposite force.
            (true, false) => r -= interface_force_on_a(w, i),
            (false, true) => r += interface_force_on_a(w, i),
            _ => {}
        }
    }
    r
}

/// The response at the world's current instant.
pub fn sample(w: &World, levels: &Levels) -> ResponseSample {
    let disp: Vec<Vector3<f64>> = levels
        .blocks
        .iter()
        .map(|l| mean_displacement(w, l))
        .collect();
    let heights = levels.storey_heights();
    let floor_displacement = disp.iter().skip(1).map(|d| [d.x, d.y]).collect();
    let drift_ratio = (1..disp.len())
        .map(|k| {
            let d = (disp[k] - disp[k - 1]) / heights[k - 1];
            [d.x, d.y]
        })
        .collect();
    let r = base_reaction(w);
    let b = &w.bodies.blocks;
    let (mut force, mut mass) = (Vector3::zeros(), 0.0);
    for &i in levels.roof.iter().filter(|&&i| !w.bodies.removed[i]) {
        force += b.force[i];
        mass += b.mass[i];
    }
    let roof = if mass > 0.0 {
        force / mass
    } else {
        Vector3::zeros()
    };
    let g = &w.ground;
    ResponseSample {
        time: w.clock.time,
        floor_displacement,
        drift_ratio,
        base_shear: [-r.x, -r.y],
        vertical_reaction: r.z,
        roof_acceleration: roof.into(),
        ground_acceleration: g.acceleration.into(),
        ground_velocity: g.velocity.into(),
        ground_displacement: g.displacement.into(),
    }
}

/// Peaks of the response over the main phase (until a collapse begins) and
/// its values at the end.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ResponsePeaks {
    /// Largest interstorey drift ratio per storey, |(x, y)| \[1\].
    pub drift: Vec<f64>,
    /// Interstorey drift ratio per storey at the end of the run \[1\].
    pub residual_drift: Vec<f64>,
    /// Largest horizontal roof displacement relative to the ground \[m\].
    pub roof_displacement: f64,
    /// Horizontal roof displacement relative to the ground at the end \[m\].
    pub residual_roof_displacement: f64,
    /// Largest |base shear| in x and in y \[N\].
    pub base_shear: [f64; 2],
    /// Largest vertical reaction \[N\].
    pub vertical_reaction: f64,
    /// Largest horizontal roof acceleration, |(x, y)| [m/s²].
    pub roof_acceleration: f64,
    /// Largest horizontal ground acceleration, velocity and displacement,
    /// |(x, y)| [m/s², m/s, m].
    pub ground: [f64; 3],
}

impl ResponsePeaks {
    /// Takes in one sample of the main phase.
    pub fn update(&mut self, s: &ResponseSample) {
        let h = |v: &[f64]| v[0].hypot(v[1]);
        if self.drift.len() < s.drift_ratio.len() {
            self.drift.resize(s.drift_ratio.len(), 0.0);
        }
        for (p, d) in self.drift.iter_mut().zip(&s.drift_ratio) {
            *p = p.max(h(d));
        }
        if let Some(roof) = s.floor_displacement.last() {
            self.roof_displacement = self.roof_displacement.max(h(roof));
        }
        for k in 0..2 {
            self.base_shear[k] = self.base_shear[k].max(s.base_shear[k].abs());
        }
        self.vertical_reaction = self.vertical_reaction.max(s.vertical_reaction);
        self.roof_acceleration = self.roof_acceleration.max(h(&s.roof_acceleration));
        for (p, v) in self.ground.iter_mut().zip([
            &s.ground_acceleration,
            &s.ground_velocity,
            &s.ground_displacement,
        ]) {
            *p = p.max(h(v));
        }
    }

    /// The end-of-run values from the last sample.
    pub fn finish(&mut self, last: &ResponseSample) {
        let h = |v: &[f64; 2]| v[0].hypot(v[1]);
        self.residual_drift = last.drift_ratio.iter().map(h).collect();
        self.residual_roof_displacement = last.floor_displacement.last().map_or(0.0, h);
    }

    /// Named scalars for summaries and recordings.
    pub fn metrics(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        for (k, d) in self.drift.iter().enumerate() {
            out.push((format!("peak_drift_ratio_storey_{}", k + 1), *d));
        }
        for (k, d) in self.residual_drift.iter().enumerate() {
            out.push((format!("residual_drift_ratio_storey_{}", k + 1), *d));
        }
        out.extend([
            ("peak_roof_displacement_m".into(), self.roof_displacement),
            (
                "residual_roof_displacement_m".into(),
                self.residual_roof_displacement,
            ),
            ("peak_base_shear_x_n".into(), self.base_shear[0]),
            ("peak_base_shear_y_n".into(), self.base_shear[1]),
            ("peak_vertical_reaction_n".into(), self.vertical_reaction),
            ("peak_roof_acceleration_m_s2".into(), self.roof_acceleration),
            ("peak_ground_acceleration_m_s2".into(), self.ground[0]),
            ("peak_ground_velocity_m_s".into(), self.ground[1]),
            ("peak_ground_displacement_m".into(), self.ground[2]),
        ]);
        out
    }
}
