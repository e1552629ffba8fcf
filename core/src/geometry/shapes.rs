//! Meshes of primitive shapes (for URDF geometry).

use nalgebra::Vector3;

use super::mesh::TriangleMesh;

/// An axis-aligned box with side lengths `size` (m), centred at the origin, outward triangles.
pub fn box_mesh(size: [f64; 3]) -> TriangleMesh {
    let h = Vector3::from(size) * 0.5;
    let vertices = (0..8)
        .map(|i| {
            Vector3::new(
                if i & 1 != 0 { h.x } else { -h.x },
                if i & 2 != 0 { h.y } else { -h.y },
                if i & 4 != 0 { h.z } else { -h.z },
            )
        })
        .collect();
    let triangles = vec![
        [0, 2, 1],
        [1, 2, 3], // -z
        [4, 5, 6],
        [5, 7, 6], // +z
        [0, 1, 4],
        [1, 5, 4], // -y
        [2, 6, 3],
        [3, 6, 7], // +y
        [0, 4, 2],
        [2, 4, 6], // -x
        [1, 3, 5],
        [3, 7, 5], // +x
    ];
    TriangleMesh {
        vertices,
        triangles,
    }
}

/// A right prism approximating a cylinder of `radius` and `length` (m) along z, centred at the
/// origin, with `sides` rectangular side faces; the polygon is inscribed in the circle.
pub fn prism_mesh(radius: f64, length: f64, sides: usize) -> TriangleMesh {
    let n = sides as u32;
    let mut vertices = Vec::with_capacity(2 * sides + 2);
    for z in [-0.5 * length, 0.5 * length] {
        for k in 0..sides {
            let th = std::f64::consts::TAU * k as f64 / sides as f64;
            vertices.push(Vector3::new(radius * th.cos(), radius * th.sin(), z));
        }
    }
    vertices.push(Vector3::new(0.0, 0.0, -0.5 * length));
    vertices.push(Vector3::new(0.0, 0.0, 0.5 * length));
    let (cb, ct) = (2 * n, 2 * n + 1);
    let mut triangles = Vec::with_capacity(4 * sides);
    for k in 0..n {
        let k1 = (k + 1) % n;
        triangles.push([cb, k1, k]);
        triangles.push([ct, n + k, n + k1]);
        triangles.push([k, k1, n + k1]);
        triangles.push([k, n + k1, n + k]);
    }
    TriangleMesh {
        vertices,
        triangles,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn volumes_are_positive() {
        assert!((box_mesh([2.0, 3.0, 4.0]).signed_volume() - 24.0).abs() < 1e-12);
        let p = prism_mesh(1.0, 2.0, 6);
        let hex_area = 1.5 * 3f64.sqrt();
        assert!((p.signed_volume() - 2.0 * hex_area).abs() < 1e-12);
    }
}
