//! Triangle meshes as loaded from model files (model frame, metres).

use nalgebra::Vector3;

/// A triangle mesh in the model frame.
#[derive(Debug, Clone, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions (m, model frame).
    pub vertices: Vec<Vector3<f64>>,
    /// Triangles as vertex indices (counter-clockwise seen from outside for a well-formed mesh).
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// A mesh with its vertices scaled per axis.
    pub fn scaled(mut self, scale: &Vector3<f64>) -> TriangleMesh {
        for v in &mut self.vertices {
            *v = v.component_mul(scale);
        }
        self
    }

    /// A mesh moved by a rigid transform (rotation then translation).
    pub fn transformed(mut self, iso: &nalgebra::Isometry3<f64>) -> TriangleMesh {
        for v in &mut self.vertices {
            *v = iso.transform_point(&(*v).into()).coords;
        }
        self
    }

    /// Signed volume (m^3) by the divergence theorem; positive for outward-oriented triangles.
    pub fn signed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize]);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    /// Whether the mesh is a closed surface with consistent winding: with vertices merged by
    /// position (to `1e-9` of the mesh size), every directed edge appears exactly once and its
    /// reverse exactly once. Mass properties by the divergence theorem are only right for such a
    /// mesh.
    pub fn is_closed(&self) -> bool {
        use std::collections::HashMap;
        let size = self
            .vertices
            .iter()
            .map(|v| v.amax())
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let q = |v: &Vector3<f64>| v.map(|c| (c / (size * 1e-9)).round() as i64);
        let mut ids: HashMap<[i64; 3], usize> = HashMap::new();
        let canon: Vec<usize> = self
            .vertices
            .iter()
            .map(|v| {
                let k = q(v);
                let n = ids.len();
                *ids.entry([k.x, k.y, k.z]).or_insert(n)
            })
            .collect();
        let mut directed: HashMap<(usize, usize), usize> = HashMap::new();
        for t in &self.triangles {
            let c = t.map(|i| canon[i as usize]);
            if c[0] == c[1] || c[1] == c[2] || c[0] == c[2] {
                continue;
            }
            for k in 0..3 {
                *directed.entry((c[k], c[(k + 1) % 3])).or_default() += 1;
            }
        }
        !directed.is_empty()
            && directed
                .iter()
                .all(|(&(a, b), &n)| n == 1 && directed.get(&(b, a)) == Some(&1))
    }
}
