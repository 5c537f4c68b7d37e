//! Assembles blocks, interfaces and springs; used by the frame generators.

use nalgebra::{Matrix3, Vector3};

use super::{BlockInfo, Model, lattice};
use crate::bond::{BucklingLaw, ConcreteLaw, ShearLaw, SpringLaw, SteelLaw};
use crate::record::{MemberKind, MemberRecord, SpringKind};
use crate::scene::{LatticeSpec, Section};

/// Interface axes for a member running along `axis`: `(n, t1, t2)` with `t1`
/// along the section width `b` and `t2` along its depth `h`.
pub fn member_axes(axis: Axis) -> Matrix3<f64> {
    let (n, t1, t2) = match axis {
        // Columns: b along x, h along y.
        Axis::Z => (Vector3::z(), Vector3::x(), Vector3::y()),
        // Beams: b horizontal, h vertical (t2 = up).
        Axis::X => (Vector3::x(), Vector3::y(), Vector3::z()),
        Axis::Y => (Vector3::y(), -Vector3::x(), Vector3::z()),
    };
    Matrix3::from_columns(&[n, t1, t2])
}

/// A world axis: a member's direction, a ground-motion component's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    /// The axis' index in a `Vector3`.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// Builds a [`Model`] piece by piece.
pub struct Builder<'a> {
    pub model: Model,
    sections: &'a [Section],
    lattice: LatticeSpec,
    /// Springs of each section, built once: `(kind, local, area, is_core)`.
    layouts: Vec<Vec<(SpringKind, [f64; 2], f64)>>,
    /// Bars buckle once their cover has crushed (`[effects] bar_buckling`).
    bar_buckling: bool,
}

impl<'a> Builder<'a> {
    pub fn new(sections: &'a [Section], lattice: LatticeSpec) -> Self {
        let layouts: Vec<_> = sections
            .iter()
            .map(|s| {
                let mut v: Vec<_> = lattice::cells(s, lattice.refinement, lattice.placement)
                    .into_iter()
                    .map(|c| (c.kind, [c.y, c.z], c.area))
                    .collect();
                v.extend(
                    s.bars
                        .iter()
                        .map(|b| (SpringKind::Steel, [b.y, b.z], b.area())),
                );
                v
            })
            .collect();
        let stride = layouts.iter().map(Vec::len).max().unwrap_or(0);
        let mut model = Model::default();
        model.springs.stride = stride;
        Builder {
            model,
            sections,
            lattice,
            layouts,
            bar_buckling: false,
        }
    }

    /// Gives the bars the buckling law after cover crushing
    /// ([`crate::bond::BucklingLaw`]), over their sections' tie spacing.
    pub fn with_bar_buckling(mut self, on: bool) -> Self {
        self.bar_buckling = on;
        self
    }

    /// The law of a bar of area `area` in section `s` on an interface of
    /// length `l_r`: bilinear, and buckling when asked for (validation makes
    /// sure every section then has ties).
    fn bar_law(&self, s: &Section, area: f64, l_r: f64) -> SteelLaw {
        let law = SteelLaw::new(&s.steel, area, l_r);
        match (self.bar_buckling, s.stirrups) {
            (true, Some(ties)) => {
                let diameter = (4.0 * area / std::f64::consts::PI).sqrt();
                law.with_buckling(BucklingLaw::new(
                    &s.steel,
                    &s.concrete,
                    diameter,
                    ties.spacing,
                    l_r,
                ))
            }
            _ => law,
        }
    }

    pub fn member(&mut self, kind: MemberKind, label: String) -> u32 {
        self.model.members.push(MemberRecord { kind, label });
        (self.model.members.len() - 1) as u32
    }

    /// Adds an axis-aligned block of the given mass.
    pub fn block(
        &mut self,
        centre: Vector3<f64>,
        half: Vector3<f64>,
        mass: f64,
        kinematic: bool,
        info: BlockInfo,
    ) -> u32 {
        self.model.blocks.push(centre, half, mass, kinematic, info) as u32
    }

    /// Ties blocks `a` and `b` at world point `centre` with the springs of
    /// `section`, for a member along `axis` (`n` from a to b).
    pub fn interface(&mut self, a: u32, b: u32, centre: Vector3<f64>, axis: Axis, section: usize) {
        let blocks = &self.model.blocks;
        let ax = axis.index();
        // Length of each block along the member axis; a kinematic foundation is
        // rigid and contributes none (eq 1 with l = 0 on its side).
        let len = |i: u32| {
            let i = i as usize;
            if blocks.kinematic[i] {
                0.0
            } else {
                2.0 * blocks.half_extents[i][ax]
            }
        };
        let l_r = 0.5 * (len(a) + len(b));
        let axes = member_axes(axis);
        let s = &self.sections[section];
        let g_c = s.concrete.ec / (2.0 * (1.0 + self.lattice.concrete_poisson));
        let g_s = s.steel.es / (2.0 * (1.0 + self.lattice.steel_poisson));
        let rho_sv = s.rho_sv();
        let springs: Vec<_> = self.layouts[section]
            .iter()
            .map(|&(kind, local, area)| {
                let law = match kind {
                    SpringKind::ConcreteShell | SpringKind::ConcreteCore => SpringLaw::Concrete {
                        normal: ConcreteLaw::new(
                            &s.concrete,
                            area,
                            l_r,
                            (kind == SpringKind::ConcreteCore).then_some(rho_sv),
                        ),
                        shear: ShearLaw {
                            k: self.lattice.shear_factor * g_c * area / l_r,
                            cohesion: s.cohesion * area,
                            friction: s.friction,
                        },
                    },
                    SpringKind::Steel => SpringLaw::Steel {
                        normal: self.bar_law(s, area, l_r),
                        // Dowel action, capped at the shear yield of the bar.
                        shear: ShearLaw {
                            k: g_s * area / l_r,
                            cohesion: s.steel.fy * area / 3f64.sqrt(),
                            friction: 0.0,
                        },
                    },
                };
                (kind, local, area, law)
            })
            .collect();
        let m = &mut self.model;
        let first = m.interfaces.first_spring.last().copied().unwrap_or(0)
            + m.interfaces.spring_count.last().copied().unwrap_or(0);
        let ifs = &mut m.interfaces;
        ifs.block_a.push(a);
        ifs.block_b.push(b);
        // Blocks start axis-aligned, so body and world axes coincide.
        ifs.anchor_a.push(centre - m.blocks.position[a as usize]);
        ifs.anchor_b.push(centre - m.blocks.position[b as usize]);
        ifs.axes_a.push(axes);
        ifs.axes_b.push(axes);
        ifs.l_r.push(l_r);
        ifs.spring_count.push(springs.len() as u32);
        ifs.alive.push(springs.len() as u32);
        ifs.active.push(true);
        ifs.section.push(section as u32);
        ifs.first_spring.push(first);
        m.springs.push_interface(&springs);
    }

    pub fn finish(mut self) -> Model {
        self.model.build_adjacency();
        self.model
    }
}
