//! Candidate fingertip points generated on the hull faces.

use std::collections::HashMap;

use nalgebra::Vector3;

use super::instant::FingerPlacement;
use crate::geometry::{MAX_SUPPORT_CONTACTS, RigidObject, support_subset};

/// Generated candidates closer than `radius / (SPACING_DIVISOR * grid)` to an earlier one whose
/// normal is within 45 degrees of theirs are dropped (see [`finger_candidates`]).
pub const SPACING_DIVISOR: f64 = 32.0;

/// Cosine of the largest angle between the normals of two candidates that count as one placement.
const SAME_SIDE: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// Candidate finger points on every face for grid density `grid >= 1`: the face centroid plus, for each
/// polygon vertex and each edge midpoint, the points at fractions `k / grid` (`k = 1..grid-1`) of the way
/// from the centroid towards it. `grid = 1` gives the centroids only; the points stay strictly inside
/// the face. Ordered by face, then as generated (deterministic). On a non-convex object only the
/// points with material under them are kept (see [`crate::geometry::Material`]): a hull face that
/// bridges a concave part keeps the points that lie on the real surface.
///
/// Bounded on finely tessellated hulls: a face of more than [`MAX_SUPPORT_CONTACTS`] vertices aims at
/// the vertices of its inscribed polygon ([`support_subset`]) instead of all of its own, and a point
/// closer than `radius / (32 grid)` (the object's radius, see [`RigidObject::radius`]) to a point
/// already kept, with a normal within 45 degrees of that point's, is dropped as the same fingertip
/// placement (the two faces of a thin sheet keep their points). Only faces narrower than that
/// spacing lose points: a 2 mm sheet's rims keep one row, a 2,000-sided cylinder's 2,000 side
/// centroids of `grid = 1` become one per 1/32 of the radius around the rim; the blocks, prisms,
/// cylinders and rocks in `models/` keep every point.
pub fn finger_candidates(object: &RigidObject, grid: usize) -> Vec<FingerPlacement> {
    let grid = grid.max(1);
    let spacing = object.radius() / (SPACING_DIVISOR * grid as f64);
    let mut kept = Spaced::new(spacing);
    let mut out = Vec::new();
    for (fi, f) in object.hull.faces.iter().enumerate() {
        let corners = support_subset(&f.vertices, &object.hull.vertices, MAX_SUPPORT_CONTACTS);
        let v: Vec<Vector3<f64>> = corners.iter().map(|&i| object.hull.vertices[i]).collect();
        let all = &f.vertices;
        let c = all
            .iter()
            .map(|&i| object.hull.vertices[i])
            .sum::<Vector3<f64>>()
            / all.len() as f64;
        let mut targets = Vec::with_capacity(2 * v.len());
        for k in 0..v.len() {
            targets.push(v[k]);
            targets.push((v[k] + v[(k + 1) % v.len()]) * 0.5);
        }
        let normal = -f.normal;
        let mut add = |point: Vector3<f64>| {
            if object.has_material(fi, &point) && kept.insert(point, normal) {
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

/// Points with their normals, kept at least `spacing` apart from those facing the same side, found
/// through a hash of cubes of that side.
struct Spaced {
    spacing: f64,
    cells: HashMap<[i64; 3], Vec<Oriented>>,
}

/// A point and its normal.
type Oriented = (Vector3<f64>, Vector3<f64>);

impl Spaced {
    fn new(spacing: f64) -> Spaced {
        Spaced {
            spacing,
            cells: HashMap::new(),
        }
    }

    fn cell(&self, p: &Vector3<f64>) -> [i64; 3] {
        [0, 1, 2].map(|i| (p[i] / self.spacing).floor() as i64)
    }

    /// Keeps `p` (normal `n`) unless a kept point facing the same side lies closer than the spacing;
    /// says whether it was kept.
    fn insert(&mut self, p: Vector3<f64>, n: Vector3<f64>) -> bool {
        let c = self.cell(&p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let key = [c[0] + dx, c[1] + dy, c[2] + dz];
                    if let Some(points) = self.cells.get(&key)
                        && points
                            .iter()
                            .any(|(q, m)| (q - p).norm() < self.spacing && m.dot(&n) > SAME_SIDE)
                    {
                        return false;
                    }
                }
            }
        }
        self.cells.entry(c).or_default().push((p, n));
        true
    }
}
