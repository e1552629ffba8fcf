//! The convex hull of a point set, as outward triangles and as polygon faces merged with one
//! tolerance relative to the object's size.
//!
//! Triangles come from parry's quickhull run on the points after three conditioning steps (the
//! hull's vertices keep their exact coordinates): points closer than `1e-9` of the size are
//! merged; the points are whitened (moved to their mean and scaled along the principal axes of
//! their covariance to unit variance, an affine map, which keeps which points span the hull), so
//! that a thin solid (a 2 m x 4 mm cone, a 2 mm sheet) is not taken for a flat polygon by
//! quickhull's flatness test, which is relative to the bounding box; and each whitened point is
//! moved by a fixed pseudo-random offset of at most `5e-10`. Points in degenerate position
//! (thousands on one circle or one plane, as in a finely tessellated cylinder) otherwise make
//! quickhull take seconds and gigabytes; the offsets put them in general position at a scale far
//! below [`PLANAR_TOLERANCE`]. Point sets whose covariance is singular (to 1e-10 in standard
//! deviation) are refused as flat.
//!
//! Faces: triangles are grown into a face from the largest one while every vertex of the next
//! adjacent triangle lies within a quarter of the planarity tolerance of the seed's plane. The
//! merged polygon is then checked with the same test as every face ([`PLANAR_TOLERANCE`] of the
//! size from its own plane); a group that fails it, or whose boundary is not one simple loop, is
//! kept as its triangles. So near-coplanar triangles either merge or stay separate, and no face is
//! produced that the face check then refuses. Triangles without area never start a face: they join
//! the face they share most edges with. Vertices left inside a merged face are dropped.
//!
//! Numbering, from the model file alone: hull vertices in the order of their first occurrence in
//! the file; each face's vertices counter-clockwise from its smallest index, faces in
//! lexicographic order of those lists.

use std::collections::HashMap;

use nalgebra::Vector3;
use parry3d_f64::math::Vector as PVec;

use crate::error::{Error, Result};

/// Planarity tolerance of a hull face, relative to the object's size (the largest absolute
/// coordinate about the centre of mass): every vertex of a face lies within this distance of the
/// face's plane.
pub const PLANAR_TOLERANCE: f64 = 1e-5;

/// Points closer than this (relative to the size) are one point; also the scale of the offsets.
const MERGE_SCALE: f64 = 1e-9;

/// The size of a point set: its largest absolute coordinate (m).
pub fn size_of(points: &[Vector3<f64>]) -> f64 {
    points.iter().map(|v| v.amax()).fold(0.0, f64::max)
}

/// The extent of a point set (m): the largest of its widths along 13 directions (the three axes,
/// the six face diagonals and the four body diagonals), in one pass. Never more than the diameter
/// (the largest distance between two points) and at least 0.88 of it (every direction lies within
/// 28 degrees of one of the 13 or its opposite); exact when the diameter lies along one of them
/// (a cube's, in its own frame). The pictures size arrows and
/// margins by it.
pub fn extent_of(points: &[Vector3<f64>]) -> f64 {
    const S: f64 = std::f64::consts::FRAC_1_SQRT_2;
    const T: f64 = 0.577_350_269_189_625_8; // 1/sqrt(3)
    let directions = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [S, S, 0.0],
        [S, -S, 0.0],
        [S, 0.0, S],
        [S, 0.0, -S],
        [0.0, S, S],
        [0.0, S, -S],
        [T, T, T],
        [T, T, -T],
        [T, -T, T],
        [-T, T, T],
    ];
    let mut lo = [f64::INFINITY; 13];
    let mut hi = [f64::NEG_INFINITY; 13];
    for p in points {
        for (k, d) in directions.iter().enumerate() {
            let x = p.x * d[0] + p.y * d[1] + p.z * d[2];
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
        }
    }
    (0..13).map(|k| hi[k] - lo[k]).fold(0.0, f64::max)
}

/// A hull's vertices (a subset of the points, exact coordinates) and its faces over them.
#[derive(Debug, Clone, PartialEq)]
pub struct Hull<F> {
    /// Vertices (m), in the order of the points they came from.
    pub vertices: Vec<Vector3<f64>>,
    /// Faces as vertex indices, counter-clockwise seen from outside.
    pub faces: Vec<F>,
}

/// The hull as outward (counter-clockwise seen from outside) triangles over its vertices, which
/// are a subset of `points` with their exact coordinates.
pub fn hull_triangles(points: &[Vector3<f64>]) -> Result<Hull<[usize; 3]>> {
    let degenerate = || {
        Error::invalid(
            "mesh",
            "zero volume: the points are coplanar (a solid needs 4 non-coplanar points)",
        )
    };
    let size = size_of(points);
    if !(size > 0.0 && size.is_finite()) {
        return Err(degenerate());
    }
    // Merge points within MERGE_SCALE of the size (first one kept).
    let quantum = size * MERGE_SCALE;
    let mut seen: HashMap<[i64; 3], usize> = HashMap::new();
    let unique: Vec<Vector3<f64>> = points
        .iter()
        .filter(|p| {
            let k = p.map(|c| (c / quantum).round() as i64);
            let n = seen.len();
            *seen.entry([k.x, k.y, k.z]).or_insert(n) == n
        })
        .copied()
        .collect();
    if unique.len() < 4 {
        return Err(degenerate());
    }
    // Whitened (an affine map keeps the hull's combinatorics): quickhull's flatness test is
    // relative to the bounding box, so a 2 m x 4 mm cone would be taken for a flat polygon.
    let mean = unique.iter().sum::<Vector3<f64>>() / unique.len() as f64;
    let cov = unique
        .iter()
        .map(|p| (p - mean) * (p - mean).transpose())
        .sum::<nalgebra::Matrix3<f64>>()
        / unique.len() as f64;
    let eig = cov.symmetric_eigen();
    let (lo, hi) = (eig.eigenvalues.min(), eig.eigenvalues.max());
    if !(lo > 1e-20 * hi && hi > 0.0) {
        return Err(degenerate());
    }
    let whiten = nalgebra::Matrix3::from_diagonal(&eig.eigenvalues.map(|l| 1.0 / l.sqrt()))
        * eig.eigenvectors.transpose();
    // Fixed offsets (xorshift), so the same points give the same hull.
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    let mut offset = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state as f64 / u64::MAX as f64 - 0.5) * MERGE_SCALE
    };
    let moved: Vec<PVec> = unique
        .iter()
        .map(|p| {
            let w = whiten * (p - mean);
            PVec::new(w.x + offset(), w.y + offset(), w.z + offset())
        })
        .collect();
    let index: HashMap<[u64; 3], usize> = moved
        .iter()
        .enumerate()
        .map(|(i, p)| ([p.x.to_bits(), p.y.to_bits(), p.z.to_bits()], i))
        .collect();
    let (hull_points, triangles) =
        parry3d_f64::transformation::try_convex_hull(&moved).map_err(|_| degenerate())?;
    // Back to the exact coordinates, vertices renumbered in the order of `points`.
    let original: Vec<usize> = hull_points
        .iter()
        .map(|p| {
            index
                .get(&[p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
                .copied()
        })
        .collect::<Option<Vec<_>>>()
        .ok_or_else(degenerate)?;
    let mut order: Vec<usize> = (0..original.len()).collect();
    order.sort_by_key(|&i| original[i]);
    let mut renumber = vec![0; original.len()];
    for (new, &old) in order.iter().enumerate() {
        renumber[old] = new;
    }
    let vertices: Vec<Vector3<f64>> = order.iter().map(|&i| unique[original[i]]).collect();
    // One orientation for all (per-triangle tests are meaningless for the zero-area triangles that
    // collinear points give): outward when the enclosed volume is positive.
    let centre = vertices.iter().sum::<Vector3<f64>>() / vertices.len() as f64;
    let mut triangles: Vec<[usize; 3]> = triangles
        .iter()
        .map(|t| t.map(|i| renumber[i as usize]))
        .collect();
    let volume: f64 = triangles
        .iter()
        .map(|&[a, b, c]| {
            (vertices[a] - centre).dot(&(vertices[b] - centre).cross(&(vertices[c] - centre)))
        })
        .sum();
    if volume < 0.0 {
        triangles.iter_mut().for_each(|t| t.swap(1, 2));
    }
    Ok(Hull {
        vertices,
        faces: triangles,
    })
}

/// The hull as polygon faces (counter-clockwise seen from outside) over its vertices; see the
/// module docs for the merging rule.
pub fn hull_polygons(points: &[Vector3<f64>]) -> Result<Hull<Vec<usize>>> {
    let Hull {
        vertices,
        faces: triangles,
    } = hull_triangles(points)?;
    let size = size_of(&vertices);
    let tol = PLANAR_TOLERANCE * size;
    let normal_area = |t: &[usize; 3]| {
        let [a, b, c] = t.map(|i| vertices[i]);
        (b - a).cross(&(c - a))
    };
    let areas: Vec<f64> = triangles.iter().map(|t| normal_area(t).norm()).collect();
    let across: HashMap<(usize, usize), usize> = triangles
        .iter()
        .enumerate()
        .flat_map(|(i, t)| (0..3).map(move |k| ((t[k], t[(k + 1) % 3]), i)))
        .collect();
    let across = &across;
    let neighbours = |i: usize| {
        let t = triangles[i];
        (0..3).filter_map(move |k| across.get(&(t[(k + 1) % 3], t[k])).copied())
    };
    let mut group = vec![usize::MAX; triangles.len()];
    let mut seeds: Vec<usize> = (0..triangles.len()).collect();
    seeds.sort_by(|&a, &b| areas[b].total_cmp(&areas[a]).then(a.cmp(&b)));
    let flat = 1e-12 * size * size;
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for &s in &seeds {
        if group[s] != usize::MAX || areas[s] <= flat {
            continue;
        }
        let n = normal_area(&triangles[s]) / areas[s];
        let d = n.dot(&vertices[triangles[s][0]]);
        let g = groups.len();
        group[s] = g;
        let mut members = vec![s];
        let mut k = 0;
        // A neighbour in the plane joins whatever its area: rounded coordinates leave slivers
        // between a face's triangles, and a face grown only through triangles with area split
        // at them (a 50,000-sided cylinder's cap became a polygon with a pinch).
        while k < members.len() {
            for t in neighbours(members[k]).collect::<Vec<_>>() {
                if group[t] == usize::MAX
                    && triangles[t]
                        .iter()
                        .all(|&v| (n.dot(&vertices[v]) - d).abs() <= 0.25 * tol)
                {
                    group[t] = g;
                    members.push(t);
                }
            }
            k += 1;
        }
        groups.push(members);
    }
    // Triangles without area join the face they share most edges with, in passes until none is
    // left (a run of them along an edge is reached from its ends).
    loop {
        let mut progress = false;
        let mut left = false;
        for &s in &seeds {
            if group[s] != usize::MAX {
                continue;
            }
            let mut counts: Vec<(usize, usize)> = Vec::new();
            for t in neighbours(s) {
                if group[t] != usize::MAX {
                    match counts.iter_mut().find(|(g, _)| *g == group[t]) {
                        Some(c) => c.1 += 1,
                        None => counts.push((group[t], 1)),
                    }
                }
            }
            match counts
                .iter()
                .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))
            {
                Some(&(g, _)) => {
                    group[s] = g;
                    groups[g].push(s);
                    progress = true;
                }
                None => left = true,
            }
        }
        if !left {
            break;
        }
        if !progress {
            return Err(Error::invalid(
                "mesh",
                "zero volume: the points are coplanar (a solid needs 4 non-coplanar points)",
            ));
        }
    }
    let mut polygons = Vec::with_capacity(groups.len());
    for members in &groups {
        match boundary_loop(members, &triangles).filter(|p| planar(p, &vertices, tol)) {
            Some(p) => polygons.push(p),
            None => polygons.extend(members.iter().map(|&t| triangles[t].to_vec())),
        }
    }
    // A vertex in only two faces lies inside their common edge: it is not a corner of the hull.
    let mut faces_of = vec![0usize; vertices.len()];
    polygons.iter().flatten().for_each(|&v| faces_of[v] += 1);
    for p in &mut polygons {
        if p.iter().filter(|&&v| faces_of[v] > 2).count() >= 3 {
            p.retain(|&v| faces_of[v] > 2);
        }
    }
    // A numbering that depends on the model file alone: each face starts at its smallest vertex
    // (the vertices are in the order of the file), faces in lexicographic order.
    for p in &mut polygons {
        let first = (0..p.len()).min_by_key(|&k| p[k]).unwrap_or(0);
        p.rotate_left(first);
    }
    let area = |p: &Vec<usize>| {
        (0..p.len())
            .map(|k| vertices[p[k]].cross(&vertices[p[(k + 1) % p.len()]]))
            .sum::<Vector3<f64>>()
            .norm()
    };
    // Largest first (areas equal to 1e-9 relative are ties), then by vertex list.
    let key = |p: &Vec<usize>| (area(p) / (size * size) * 1e9).round() as i64;
    polygons.sort_by(|a, b| key(b).cmp(&key(a)).then_with(|| a.cmp(b)));
    // Drop the vertices left inside merged faces.
    let mut used = vec![false; vertices.len()];
    polygons.iter().flatten().for_each(|&v| used[v] = true);
    let mut renumber = vec![usize::MAX; vertices.len()];
    let mut kept = Vec::new();
    for (v, p) in vertices.iter().enumerate() {
        if used[v] {
            renumber[v] = kept.len();
            kept.push(*p);
        }
    }
    for v in polygons.iter_mut().flatten() {
        *v = renumber[*v];
    }
    Ok(Hull {
        vertices: kept,
        faces: polygons,
    })
}

/// The boundary of a group of triangles as one counter-clockwise loop, if it is one simple loop.
fn boundary_loop(members: &[usize], triangles: &[[usize; 3]]) -> Option<Vec<usize>> {
    if members.len() == 1 {
        return Some(triangles[members[0]].to_vec());
    }
    let inside: std::collections::HashSet<(usize, usize)> = members
        .iter()
        .flat_map(|&i| {
            let t = triangles[i];
            (0..3).map(move |k| (t[k], t[(k + 1) % 3]))
        })
        .collect();
    let mut next: HashMap<usize, usize> = HashMap::new();
    for &(a, b) in &inside {
        if !inside.contains(&(b, a)) && next.insert(a, b).is_some() {
            return None;
        }
    }
    let start = *next.keys().min()?;
    let mut ring = vec![start];
    let mut v = next[&start];
    while v != start {
        if ring.len() > next.len() {
            return None;
        }
        ring.push(v);
        v = *next.get(&v)?;
    }
    (ring.len() == next.len()).then_some(ring)
}

/// Every vertex of the polygon within `tol` of the plane of its Newell normal (the face check).
fn planar(ids: &[usize], v: &[Vector3<f64>], tol: f64) -> bool {
    let newell: Vector3<f64> = (0..ids.len())
        .map(|k| v[ids[k]].cross(&v[ids[(k + 1) % ids.len()]]))
        .sum();
    let Some(n) = newell.try_normalize(0.0) else {
        return false;
    };
    let d = n.dot(&v[ids[0]]);
    ids.iter().all(|&i| (n.dot(&v[i]) - d).abs() <= tol)
}
