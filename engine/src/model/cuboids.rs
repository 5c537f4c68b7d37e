//! Blocks for a scene's loose `[cuboids]`: no interfaces, no springs; each is
//! its own member (kind `column`, labelled `cuboid k`) so messages and
//! selections can name it.

use super::{BlockInfo, Model};
use crate::record::{MemberKind, MemberRecord};
use crate::scene::Cuboid;

/// Appends `cuboids` to `model` after its frame blocks.
pub fn append(model: &mut Model, cuboids: &[Cuboid]) {
    for (k, c) in cuboids.iter().enumerate() {
        let member = model.members.len() as u32;
        model.members.push(MemberRecord {
            kind: MemberKind::Column,
            label: format!("cuboid {k}"),
        });
        let h = c.half_extents;
        let mass = c.density * 8.0 * h.x * h.y * h.z;
        let info = BlockInfo {
            kind: MemberKind::Column,
            member,
            storey: 0,
            grid: [0, 0],
        };
        let b = &mut model.blocks;
        let i = b.push(c.position, h, mass, c.fixed, info);
        b.orientation[i] = c.orientation;
        b.rotation[i] = c.orientation.to_rotation_matrix().into_inner();
        if !c.fixed {
            b.velocity[i] = c.velocity;
            // L = R I Rᵀ ω: the world angular momentum of the given spin.
            let r = b.rotation[i];
            b.angular_momentum[i] =
                r * (r.tr_mul(&c.angular_velocity)).component_mul(&b.inertia[i]);
            b.refresh_angular_velocity(i);
        }
    }
}
