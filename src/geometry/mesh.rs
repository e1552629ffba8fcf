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
}
