//! The convex object used for contacts: hull vertices, polygon faces, edges, rest stability.
//!
//! Object frame: origin at the centre of mass, axes of the model file.

use std::collections::BTreeMap;

use nalgebra::Vector3;

use super::hull::PLANAR_TOLERANCE;
use crate::error::{Error, Result};

/// A polygon face of the hull.
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    /// Outward unit normal (object frame).
    pub normal: Vector3<f64>,
    /// Vertex indices, counter-clockwise seen from outside.
    pub vertices: Vec<usize>,
    /// The vertices that touch the table when the object rests on this face: all of them, or for
    /// a polygon of more than [`MAX_SUPPORT_CONTACTS`] vertices that many of them (see
    /// [`support_subset`]).
    pub support: Vec<usize>,
    /// Area (m^2).
    pub area: f64,
    /// Distance from the centre of mass to the face plane (m): the rest height on this face.
    pub height: f64,
    /// Signed distance (m) from the projection of the centre of mass onto the face to the nearest
    /// polygon edge, positive inside: the object rests stably on the face when it is positive.
    pub margin: f64,
}

impl Face {
    /// Stable resting face (the centre of mass projects strictly inside).
    pub fn is_stable(&self) -> bool {
        self.margin > 0.0
    }
}

/// An edge of the hull between two faces.
#[derive(Debug, Clone, PartialEq)]
pub struct Edge {
    /// Endpoint vertex indices (smaller first).
    pub vertices: [usize; 2],
    /// The two adjacent faces (smaller index first).
    pub faces: [usize; 2],
    /// Angle between the two faces' outward normals (rad): how far the object rolls when tumbling
    /// about this edge from one face to the other.
    pub rolling_angle: f64,
}

/// The convex hull of an object, in the object frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexObject {
    /// Hull vertices (m, object frame).
    pub vertices: Vec<Vector3<f64>>,
    /// Polygon faces (coplanar hull triangles merged).
    pub faces: Vec<Face>,
    /// Edges, sorted by vertex indices.
    pub edges: Vec<Edge>,
}

impl ConvexObject {
    /// Hull of `points` (model frame), re-expressed about `center_of_mass`.
    pub fn new(points: &[Vector3<f64>], center_of_mass: &Vector3<f64>) -> Result<ConvexObject> {
        if points.iter().any(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(Error::invalid(
                "mesh",
                "vertex coordinates must be finite (NaN or infinity found)",
            ));
        }
        if points.len() < 4 {
            return Err(Error::invalid(
                "mesh",
                format!(
                    "{} vertices: a solid needs at least 4 non-coplanar points",
                    points.len()
                ),
            ));
        }
        let about_com: Vec<Vector3<f64>> = points.iter().map(|p| p - center_of_mass).collect();
        let hull = super::hull::hull_polygons(&about_com)?;
        ConvexObject::from_polygons(hull.vertices, &hull.faces)
    }

    /// The hull given by its vertices (object frame, m) and its polygon faces (vertex indices,
    /// counter-clockwise seen from outside), as written in a plan file. Checks that every index
    /// exists, every face is a planar polygon of positive area, the faces close the surface (every
    /// edge joins exactly two faces) and the volume is positive; normals, heights, rest margins,
    /// edges and rolling angles are computed.
    pub fn from_polygons(
        vertices: Vec<Vector3<f64>>,
        polygons: &[Vec<usize>],
    ) -> Result<ConvexObject> {
        let n = vertices.len();
        if vertices.iter().any(|v| !v.iter().all(|c| c.is_finite())) {
            return Err(Error::invalid("vertices", "must be finite"));
        }
        let size = super::hull::size_of(&vertices);
        let mut faces = Vec::with_capacity(polygons.len());
        for (fi, ids) in polygons.iter().enumerate() {
            if ids.len() < 3 || ids.iter().any(|&i| i >= n) {
                return Err(Error::invalid(
                    format!("faces[{fi}]"),
                    format!("needs 3 or more vertex indices below {n}"),
                ));
            }
            let newell = polygon_area_vector(ids, &vertices);
            let area = newell.norm();
            if area.is_nan() || area <= 1e-12 * size * size {
                return Err(Error::invalid(format!("faces[{fi}]"), "has no area"));
            }
            let normal = newell / area;
            let height = normal.dot(&vertices[ids[0]]);
            if ids.iter().any(|&i| {
                (normal.dot(&vertices[i]) - height).abs() > PLANAR_TOLERANCE * size.max(1e-9)
            }) {
                return Err(Error::invalid(format!("faces[{fi}]"), "is not planar"));
            }
            let margin = rest_margin(ids, &vertices, &normal, height);
            faces.push(Face {
                normal,
                support: support_subset(ids, &vertices, MAX_SUPPORT_CONTACTS),
                vertices: ids.clone(),
                area,
                height,
                margin,
            });
        }
        let volume: f64 = faces.iter().map(|f| f.area * f.height / 3.0).sum();
        let min_volume = 1e-12 * size.powi(3).max(f64::MIN_POSITIVE);
        if faces.len() < 4 || volume.is_nan() || volume <= min_volume {
            return Err(Error::invalid(
                "mesh",
                "zero volume: the points are coplanar (a solid needs 4 non-coplanar points)",
            ));
        }
        let mut used = vec![false; n];
        faces
            .iter()
            .flat_map(|f| &f.vertices)
            .for_each(|&v| used[v] = true);
        if let Some(v) = used.iter().position(|u| !u) {
            return Err(Error::invalid(
                "vertices",
                format!("vertex {v} belongs to no face"),
            ));
        }
        let mut edge_faces: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
        for (fi, f) in faces.iter().enumerate() {
            for k in 0..f.vertices.len() {
                let (a, b) = (f.vertices[k], f.vertices[(k + 1) % f.vertices.len()]);
                edge_faces.entry((a.min(b), a.max(b))).or_default().push(fi);
            }
        }
        if let Some(((a, b), fs)) = edge_faces.iter().find(|(_, fs)| fs.len() != 2) {
            return Err(Error::invalid(
                "faces",
                format!(
                    "edge {a}-{b} joins {} faces: the surface is not closed",
                    fs.len()
                ),
            ));
        }
        let edges = edge_faces
            .into_iter()
            .map(|((a, b), fs)| {
                let c = faces[fs[0]]
                    .normal
                    .dot(&faces[fs[1]].normal)
                    .clamp(-1.0, 1.0);
                Edge {
                    vertices: [a, b],
                    faces: [fs[0].min(fs[1]), fs[0].max(fs[1])],
                    rolling_angle: c.acos(),
                }
            })
            .collect();
        Ok(ConvexObject {
            vertices,
            faces,
            edges,
        })
    }

    /// Volume of the hull (m^3).
    pub fn volume(&self) -> f64 {
        self.faces.iter().map(|f| f.area * f.height / 3.0).sum()
    }

    /// The face whose outward normal is closest to `direction` (object frame), with the cosine.
    pub fn face_towards(&self, direction: &Vector3<f64>) -> Option<(usize, f64)> {
        let d = direction.try_normalize(1e-12)?;
        self.faces
            .iter()
            .enumerate()
            .map(|(i, f)| (i, f.normal.dot(&d)))
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
    }

    /// The edge shared by faces `a` and `b`.
    pub fn edge_between(&self, a: usize, b: usize) -> Option<usize> {
        let key = [a.min(b), a.max(b)];
        self.edges.iter().position(|e| e.faces == key)
    }

    /// The total rolling angle (rad) of `edges` (a roll over them; indices past the hull's count
    /// nothing).
    pub fn rolled_angle(&self, edges: &[usize]) -> f64 {
        edges
            .iter()
            .filter_map(|&e| self.edges.get(e))
            .map(|e| e.rolling_angle)
            .sum()
    }

    /// The edge with endpoints `a` and `b` (either order).
    pub fn edge_with_vertices(&self, a: usize, b: usize) -> Option<usize> {
        let key = [a.min(b), a.max(b)];
        self.edges.iter().position(|e| e.vertices == key)
    }

    /// The nearest point on the hull surface to `p` (object frame): its face and the projected point.
    pub fn snap_to_face(&self, p: &Vector3<f64>) -> (usize, Vector3<f64>, f64) {
        let mut best = (0, *p, f64::INFINITY);
        for (i, f) in self.faces.iter().enumerate() {
            let q = project_onto_polygon(p, f, &self.vertices);
            let d = (q - p).norm();
            if d < best.2 - 1e-12 {
                best = (i, q, d);
            }
        }
        best
    }
}

/// The convex hull of a mesh's vertices as a closed, outward-wound triangle mesh (model frame).
pub fn hull_mesh(mesh: &crate::geometry::TriangleMesh) -> Result<crate::geometry::TriangleMesh> {
    let hull = super::hull::hull_triangles(&mesh.vertices)?;
    Ok(crate::geometry::TriangleMesh {
        vertices: hull.vertices,
        triangles: hull.faces.iter().map(|t| t.map(|i| i as u32)).collect(),
    })
}

/// Most table contacts of a face the object rests on (see [`support_subset`]).
pub const MAX_SUPPORT_CONTACTS: usize = 16;

/// At most `k` vertices of the convex polygon `ids` (in its order) spanning an inscribed polygon of
/// nearly its area: the vertex whose triangle with its two neighbours has the least area is removed
/// until `k` remain (ties: the earliest; `O(n log n)` with a heap). Conservative for contacts: the inscribed polygon's contact
/// wrenches are a subset of the whole polygon's, so a stability found with them is never higher than
/// the exact one; the area it loses is the error (a 2,000-gon of radius `r` keeps 97.4% of its area,
/// the inscribed 16-gon, and its contacts lie within `r (1 - cos(pi / 16)) = 0.019 r` of the rim).
pub fn support_subset(ids: &[usize], v: &[Vector3<f64>], k: usize) -> Vec<usize> {
    let n = ids.len();
    let k = k.max(3);
    if n <= k {
        return ids.to_vec();
    }
    // A ring with removals; a min-heap of (area, position) with stale entries skipped.
    let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
    let mut next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
    let mut alive = vec![true; n];
    let area = |p: usize, i: usize, q: usize| {
        let (a, b, c) = (v[ids[p]], v[ids[i]], v[ids[q]]);
        (b - a).cross(&(c - a)).norm()
    };
    let mut current: Vec<f64> = (0..n).map(|i| area(prev[i], i, next[i])).collect();
    let mut heap: std::collections::BinaryHeap<std::cmp::Reverse<(u64, usize)>> = (0..n)
        .map(|i| std::cmp::Reverse((current[i].to_bits(), i)))
        .collect();
    let mut left = n;
    while left > k {
        let Some(std::cmp::Reverse((bits, i))) = heap.pop() else {
            break;
        };
        if !alive[i] || bits != current[i].to_bits() {
            continue;
        }
        alive[i] = false;
        left -= 1;
        let (p, q) = (prev[i], next[i]);
        next[p] = q;
        prev[q] = p;
        for j in [p, q] {
            current[j] = area(prev[j], j, next[j]);
            heap.push(std::cmp::Reverse((current[j].to_bits(), j)));
        }
    }
    (0..n).filter(|&i| alive[i]).map(|i| ids[i]).collect()
}

/// `sum (v_i x v_{i+1}) / 2`: normal times area of a planar polygon (sign gives the winding).
fn polygon_area_vector(ids: &[usize], v: &[Vector3<f64>]) -> Vector3<f64> {
    (0..ids.len())
        .map(|k| v[ids[k]].cross(&v[ids[(k + 1) % ids.len()]]))
        .sum::<Vector3<f64>>()
        * 0.5
}

/// Signed distance from the centre of mass's projection to the polygon boundary (inside positive).
fn rest_margin(ids: &[usize], v: &[Vector3<f64>], n: &Vector3<f64>, height: f64) -> f64 {
    let p0 = n * height;
    (0..ids.len())
        .map(|k| {
            let (a, b) = (v[ids[k]], v[ids[(k + 1) % ids.len()]]);
            (b - a).cross(&(p0 - a)).dot(n) / (b - a).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Closest point of the (convex, counter-clockwise) face polygon to `p`.
fn project_onto_polygon(p: &Vector3<f64>, f: &Face, v: &[Vector3<f64>]) -> Vector3<f64> {
    let q = p - f.normal * (f.normal.dot(p) - f.height);
    let ids = &f.vertices;
    let inside = (0..ids.len()).all(|k| {
        let (a, b) = (v[ids[k]], v[ids[(k + 1) % ids.len()]]);
        (b - a).cross(&(q - a)).dot(&f.normal) >= 0.0
    });
    if inside {
        return q;
    }
    (0..ids.len())
        .map(|k| {
            let (a, b) = (v[ids[k]], v[ids[(k + 1) % ids.len()]]);
            let t = ((q - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
            a + (b - a) * t
        })
        .min_by(|x, y| (x - p).norm().total_cmp(&(y - p).norm()))
        .unwrap_or(q)
}
