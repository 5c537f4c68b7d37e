//! The unit cube, corners at ±1, with a normal per face (24 vertices, 36 indices).

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct CubeVertex {
    pub corner: [f32; 3],
    pub normal: [f32; 3],
}

pub fn cube() -> (Vec<CubeVertex>, Vec<u16>) {
    let mut vertices = Vec::with_capacity(24);
    let mut indices = Vec::with_capacity(36);
    // For each face: normal axis and sign; the two in-plane axes, ordered so that the
    // winding is counter-clockwise seen from outside.
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut normal = [0.0; 3];
            normal[axis] = sign;
            let base = vertices.len() as u16;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let mut corner = [0.0; 3];
                corner[axis] = sign;
                corner[u] = a;
                corner[v] = b * sign;
                vertices.push(CubeVertex { corner, normal });
            }
            indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    (vertices, indices)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle winds counter-clockwise seen from outside (its geometric normal
    /// points along the face normal), so back-face culling keeps the outside.
    #[test]
    fn faces_wind_outwards() {
        let (v, idx) = cube();
        assert_eq!((v.len(), idx.len()), (24, 36));
        for tri in idx.chunks(3) {
            let p: Vec<glam::Vec3> = tri
                .iter()
                .map(|&i| glam::Vec3::from_array(v[i as usize].corner))
                .collect();
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            let face = glam::Vec3::from_array(v[tri[0] as usize].normal);
            assert!(n.dot(face) > 0.0);
        }
    }
}
