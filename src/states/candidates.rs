//! Candidate fingertip points generated on the hull faces.

use nalgebra::Vector3;

use super::instant::FingerPlacement;
use crate::geometry::RigidObject;

/// Candidate finger points on every face for grid density `grid >= 1`: the face centroid plus, for each
/// polygon vertex and each edge midpoint, the points at fractions `k / grid` (`k = 1..grid-1`) of the way
/// from the centroid towards it. `grid = 1` gives the centroids only; the points stay strictly inside
/// the face. Ordered by face, then as generated (deterministic). On a non-convex object only the
/// points with material under them are kept (see [`crate::geometry::Material`]): a hull face that
/// bridges a concave part keeps the points that lie on the real surface.
pub fn finger_candidates(object: &RigidObject, grid: usize) -> Vec<FingerPlacement> {
    let grid = grid.max(1);
    let mut out = Vec::new();
    for (fi, f) in object.hull.faces.iter().enumerate() {
        let v: Vec<Vector3<f64>> = f
            .vertices
            .iter()
            .map(|&i| object.hull.vertices[i])
            .collect();
        let c = v.iter().sum::<Vector3<f64>>() / v.len() as f64;
        let mut targets = Vec::with_capacity(2 * v.len());
        for k in 0..v.len() {
            targets.push(v[k]);
            targets.push((v[k] + v[(k + 1) % v.len()]) * 0.5);
        }
        let normal = -f.normal;
        let mut add = |point: Vector3<f64>| {
            if object.has_material(fi, &point) {
                out.push(FingerPlacement {
                    point,
                    normal,
                    face: fi,
                });
            }
        };
        add(c);
        for t in &targets {
            for k in 1..grid {
                add(c + (t - c) * (k as f64 / grid as f64));
            }
        }
    }
    out
}
