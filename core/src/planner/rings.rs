//! Round sides: rings of fine facets (a finely tessellated cylinder's or cone's side) and the rolls
//! that cross them. A facet of such a side is a tumble of a fraction of a degree; the lattice rolls
//! the side in steps of the tumble sampling angle instead (see `docs/design.md` section 4).

use nalgebra::Vector3;

use crate::geometry::RigidObject;
use crate::states::Motion;

/// The edges a roll crosses: a round side's fine edges all parallel (a cylinder: the roll turns
/// about their direction) or all through one point (a cone, also truncated: the roll turns about
/// its apex). Two edges of one face always meet, so a ring through a point needs a third edge to
/// tell it from any two edges of an irregular solid.
#[derive(Debug, Clone, Copy)]
enum Ring {
    /// Parallel to this unit direction (object frame).
    Parallel(Vector3<f64>),
    /// Through this point (object frame).
    Apex(Vector3<f64>),
}

/// Fewest edges a roll on a ring of parallel edges crosses (one more on a ring through a point).
pub const ROLL_MIN_TUMBLES: usize = 2;

/// The rings of one object's hull, for rolls analysed every `step`.
pub struct Rings<'a> {
    object: &'a RigidObject,
    /// The angle (rad) between a roll's analysed instants ([`roll_step`]).
    step: f64,
    /// The hull edges of each face.
    face_edges: Vec<Vec<usize>>,
}

impl<'a> Rings<'a> {
    /// The rings of `object`'s hull for a task of `substeps` tumble sub-steps.
    pub fn new(object: &'a RigidObject, substeps: usize) -> Self {
        let mut face_edges = vec![Vec::new(); object.hull.faces.len()];
        for (i, e) in object.hull.edges.iter().enumerate() {
            for &f in &e.faces {
                face_edges[f].push(i);
            }
        }
        Rings {
            object,
            step: roll_step(substeps),
            face_edges,
        }
    }

    /// The hull edges of `face`, in index order.
    pub fn edges_of(&self, face: usize) -> &[usize] {
        &self.face_edges[face]
    }

    /// Unit direction of hull edge `e` (object frame).
    fn direction(&self, e: usize) -> Vector3<f64> {
        let hull = &self.object.hull;
        let v = hull.edges[e].vertices;
        (hull.vertices[v[1]] - hull.vertices[v[0]]).normalize()
    }

    /// Whether hull edge `e` is fine: rolling by at most half a step (so that a step's roll
    /// crosses two facets or more), to 1e-6 of it (a 48-sided prism's 7.5-degree facets measure
    /// 7.4999994 to 7.5000006 degrees).
    fn fine(&self, e: usize) -> bool {
        self.object.hull.edges[e].rolling_angle <= 0.5 * self.step * (1.0 + 1e-6)
    }

    /// The face across hull edge `e` from `face`.
    fn across(&self, e: usize, face: usize) -> usize {
        let f = self.object.hull.edges[e].faces;
        if f[0] == face { f[1] } else { f[0] }
    }

    /// The only fine edge of `face` other than `e`, if it has exactly one.
    fn next(&self, face: usize, e: usize) -> Option<usize> {
        let mut others = self.face_edges[face]
            .iter()
            .copied()
            .filter(|&x| x != e && self.fine(x));
        let x = others.next()?;
        others.next().is_none().then_some(x)
    }

    /// The ring of fine edges `a` and `b`, if they are parallel or meet (within `1e-6` of the
    /// object's radius).
    fn ring(&self, a: usize, b: usize) -> Option<Ring> {
        if !(self.fine(a) && self.fine(b)) {
            return None;
        }
        let hull = &self.object.hull;
        let (da, db) = (self.direction(a), self.direction(b));
        if da.cross(&db).norm() < 1e-6 {
            return Some(Ring::Parallel(da));
        }
        // The closest points of the two lines; they must coincide.
        let (pa, pb) = (
            hull.vertices[hull.edges[a].vertices[0]],
            hull.vertices[hull.edges[b].vertices[0]],
        );
        let w = pa - pb;
        let (c, d, e) = (da.dot(&db), da.dot(&w), db.dot(&w));
        let den = 1.0 - c * c;
        let (s, t) = ((c * e - d) / den, (e - c * d) / den);
        let (qa, qb) = (pa + da * s, pb + db * t);
        ((qa - qb).norm() <= 1e-6 * self.object.radius()).then_some(Ring::Apex(qa))
    }

    /// Whether edge `e` is a fine edge of `ring`.
    fn holds(&self, ring: &Ring, e: usize) -> bool {
        if !self.fine(e) {
            return false;
        }
        let d = self.direction(e);
        match ring {
            Ring::Parallel(axis) => d.cross(axis).norm() < 1e-6,
            Ring::Apex(p) => {
                let hull = &self.object.hull;
                let q = hull.vertices[hull.edges[e].vertices[0]];
                (q - p).cross(&d).norm() <= 1e-6 * self.object.radius()
            }
        }
    }

    /// The roll that replaces the tumble out of `face` over edge `first` when `first` is on a
    /// ring: over it and on along the ring (each next edge the face reached's only other fine
    /// edge, on the same ring) as long as the rolled angle stays within a step, one step of a
    /// lattice that rolls a round side the way it tumbles a polygon. `None` when `first` is not on
    /// a ring.
    pub fn step_from(&self, face: usize, first: usize) -> Option<Motion> {
        let hull = &self.object.hull;
        if !self.fine(first) {
            return None;
        }
        let ring = self.ring(first, self.next(self.across(first, face), first)?)?;
        let (mut edges, mut total, mut at, mut e) = (Vec::new(), 0.0, face, first);
        loop {
            edges.push(e);
            total += hull.edges[e].rolling_angle;
            at = self.across(e, at);
            if at == face {
                break;
            }
            match self.next(at, e) {
                Some(x)
                    if self.holds(&ring, x)
                        && total + hull.edges[x].rolling_angle <= self.step * (1.0 + 1e-6) =>
                {
                    e = x
                }
                _ => break,
            }
        }
        (edges.len() >= min_edges(&ring)).then(|| self.roll(edges, total))
    }

    /// The roll along the tumble route `route` (hull edges in order) as far as it keeps to one
    /// ring; `None` when it starts otherwise.
    pub fn along(&self, route: &[usize]) -> Option<Motion> {
        let ring = self.ring(*route.first()?, *route.get(1)?)?;
        let edges: Vec<usize> = route
            .iter()
            .copied()
            .take_while(|&e| self.holds(&ring, e))
            .collect();
        if edges.len() < min_edges(&ring) {
            return None;
        }
        let total = self.object.hull.rolled_angle(&edges);
        Some(self.roll(edges, total))
    }

    /// The roll over `edges`, of total angle `total` (rad), analysed at most a step apart.
    fn roll(&self, edges: Vec<usize>, total: f64) -> Motion {
        Motion::Roll {
            edges,
            substeps: roll_substeps(total, self.step),
        }
    }
}

/// The angle (rad) between a roll's analysed instants for a task of `tumble_substeps`: a quarter
/// turn divided by them, the spacing of a right-angled tumble's sub-steps.
pub fn roll_step(tumble_substeps: usize) -> f64 {
    std::f64::consts::FRAC_PI_2 / tumble_substeps as f64
}

/// The sub-steps that analyse a roll of `total` (rad) at most `step` (rad) apart (to 1e-6 of a
/// step), 1 to [`MAX_SUBSTEPS`](crate::validate::MAX_SUBSTEPS).
pub fn roll_substeps(total: f64, step: f64) -> usize {
    ((total / step - 1e-6).ceil() as usize).clamp(1, crate::validate::MAX_SUBSTEPS)
}

/// Fewest edges a roll on `ring` crosses.
fn min_edges(ring: &Ring) -> usize {
    match ring {
        Ring::Parallel(_) => ROLL_MIN_TUMBLES,
        Ring::Apex(_) => ROLL_MIN_TUMBLES + 1,
    }
}
