//! Where a non-convex object's real surface lies on its convex hull.
//!
//! Contacts with the table use the hull (an object resting on a plane touches it only there), but a
//! finger needs material under its tip. For a non-convex mesh, a hull face may bridge a concave
//! part (the gap between a T-block's arms): only the mesh triangles lying in the face's plane are
//! material. Fingers are placed only there; concave parts of the surface (pockets, the underside
//! of an arm, the inside of a handle) never hold a finger in this model, since every finger
//! contact is taken on a hull face with its inward normal.

use std::collections::HashMap;

use nalgebra::Vector3;

use super::convex::ConvexObject;
use super::hull::{PLANAR_TOLERANCE, size_of};

/// A mesh triangle's vertices within this many planarity tolerances of a hull face's plane, with
/// its normal within [`NORMAL_COSINE`] of the face's, lie on that face.
const PLANE_FACTOR: f64 = 4.0;
/// Cosine between a triangle's normal and a face's normal for the triangle to lie on the face.
const NORMAL_COSINE: f64 = 0.9999;

/// The material of each hull face: the mesh triangles (object frame, m) that lie on it; and the
/// concave rest of the surface, drawn by the pictures but never touched by a finger.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Material {
    /// Per hull face, its triangles of real surface.
    pub faces: Vec<Vec<[Vector3<f64>; 3]>>,
    /// The mesh triangles on no hull face (inside the hull: pockets, an arm's underside, the
    /// inside of a handle), wound counter-clockwise seen from outside the material.
    pub concave: Vec<[Vector3<f64>; 3]>,
    /// Distance (m) within which a point lies on a face's plane or inside a triangle's edge.
    tol: f64,
}

impl Material {
    /// The material of `hull` given per face, and its concave triangles (as a plan file stores
    /// them).
    pub fn from_faces(
        hull: &ConvexObject,
        faces: Vec<Vec<[Vector3<f64>; 3]>>,
        concave: Vec<[Vector3<f64>; 3]>,
    ) -> Material {
        Material {
            faces,
            concave,
            tol: tolerance(hull),
        }
    }

    /// The material of `hull`'s faces from the mesh `triangles` (each three object-frame points).
    pub fn of(hull: &ConvexObject, triangles: impl Iterator<Item = [Vector3<f64>; 3]>) -> Material {
        let tol = tolerance(hull);
        // Faces bucketed by their normal, so that each triangle checks only faces facing its way.
        let cell = |n: &Vector3<f64>| n.map(|c| (c * 50.0).round() as i32);
        let mut buckets: HashMap<[i32; 3], Vec<usize>> = HashMap::new();
        for (i, f) in hull.faces.iter().enumerate() {
            let c = cell(&f.normal);
            buckets.entry([c.x, c.y, c.z]).or_default().push(i);
        }
        let mut faces = vec![Vec::new(); hull.faces.len()];
        let mut concave = Vec::new();
        for t in triangles {
            let Some(n) = (t[1] - t[0]).cross(&(t[2] - t[0])).try_normalize(0.0) else {
                continue;
            };
            let c = cell(&n);
            let found = (-1..=1)
                .flat_map(|dx| (-1..=1).flat_map(move |dy| (-1..=1).map(move |dz| [dx, dy, dz])))
                .filter_map(|[dx, dy, dz]| buckets.get(&[c.x + dx, c.y + dy, c.z + dz]))
                .flatten()
                .copied()
                .filter(|&i| {
                    let f = &hull.faces[i];
                    f.normal.dot(&n) >= NORMAL_COSINE
                        && t.iter().all(|p| (f.normal.dot(p) - f.height).abs() <= tol)
                })
                .min();
            match found {
                Some(i) => faces[i].push(t),
                None => concave.push(t),
            }
        }
        Material {
            faces,
            concave,
            tol,
        }
    }

    /// Whether `p` (object frame, on hull face `face`) lies on a triangle of that face's material
    /// (within the planarity tolerance of its edges).
    pub fn contains(&self, hull: &ConvexObject, face: usize, p: &Vector3<f64>) -> bool {
        let tol = self.tol;
        let n = hull.faces[face].normal;
        self.faces[face].iter().any(|t| {
            (0..3).all(|k| {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let edge = b - a;
                let len = edge.norm();
                len == 0.0 || edge.cross(&(p - a)).dot(&n) / len >= -tol
            })
        })
    }

    /// The fraction of hull face `face`'s area that is material (0 to 1).
    pub fn coverage(&self, hull: &ConvexObject, face: usize) -> f64 {
        let area: f64 = self.faces[face]
            .iter()
            .map(|t| (t[1] - t[0]).cross(&(t[2] - t[0])).norm() / 2.0)
            .sum();
        (area / hull.faces[face].area).min(1.0)
    }
}

/// [`PLANE_FACTOR`] planarity tolerances of `hull`'s size (m).
fn tolerance(hull: &ConvexObject) -> f64 {
    PLANE_FACTOR * PLANAR_TOLERANCE * size_of(&hull.vertices)
}
