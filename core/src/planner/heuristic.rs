//! The search's cost-to-go bound: a small linear programme over what the remaining motions must
//! cover, solved once per task in its dual.
//!
//! From a state, any plan must (F) roll through at least the least total tumble angle `F(face)` of
//! the face graph to the goal face, (D) cover the distance `d` beyond the position tolerance and
//! (Y) the yaw error `y` beyond the yaw tolerance. Per unit of raw amount, a tumble (rad) covers at
//! most `rho_t` metres (the largest chord per radian its centre of mass travels about an edge) and
//! `pi / phi_min` radians of yaw (a tumble turns the yaw by at most half a turn); a slide (m) covers
//! a metre; a rotation about the centre of mass (rad) a radian of yaw; a pivot (rad of turn) a
//! radian of yaw and at most `rho_p` metres (the largest horizontal distance from the centre of
//! mass to a vertex it can turn about, resting on a face: the whole pivot is a turn about that
//! vertex's vertical), and it also tilts by `2 tilt` per `pivot_angle` turned. With the cost weights `w`, the
//! least cost is at least
//!
//! `min w_t x_t + w_s x_s + w_r x_r + w_p' x_p` subject to `x_t >= F`,
//! `rho_t x_t + x_s + rho_p x_p >= d`, `kappa x_t + x_r + x_p >= y`, `x >= 0`,
//!
//! (only the allowed primitives' variables present; `w_p' = w_p (a + 2 tilt) / a`). Its dual,
//! `max F l_1 + d l_2 + y l_3` over a polytope that does not depend on the state, is attained at
//! one of the polytope's few vertices, listed once: the bound of a state is the largest of a few
//! dot products. It is admissible (a lower bound of every plan's motion cost) and consistent: a
//! motion of cost `c` changes `(F, d, y)` by at most what it covers, and every dual point values
//! that coverage at most `c`. When a requirement is positive and no allowed primitive covers it,
//! the bound is infinite (the goal cannot be reached from that state). On the goal face itself a
//! plan either tumbles no more or leaves the face and comes back, which costs at least the cheapest
//! tumble cycle through the goal face: the bound is the smaller of the two cases' LPs, so tumbles
//! no longer make a yaw or a distance on the goal face look cheap.
//!
//! With a goal yaw and tumbles allowed, a second bound is taken and the larger one used: the tumble
//! routes from each face to the goal face with the total turn they give the yaw (a tumble turns the
//! yaw by a fixed amount whatever the yaw before), listed once per task by a label-setting search;
//! a state's bound is the least route cost plus the rotation still needed at its end. It is
//! consistent too (a tumble extends a route, a rotation or pivot changes the yaw by at most what it
//! costs per radian), and so is the larger of two consistent bounds.

use nalgebra::{DMatrix, DVector};

use super::cheapest::Cheapest;
use super::face_graph::FaceGraph;
use super::lattice::{ObjectState, wrap};
use super::task::{Goal, Primitives};
use crate::geometry::ConvexObject;
use crate::placement::Combinations;
use crate::states::CostWeights;

/// The per-unit coverage of each primitive, from the hull and the task's pivot settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coverage {
    /// Largest horizontal distance (m) the centre of mass moves per radian of tumble.
    pub tumble_metres: f64,
    /// Largest yaw change (rad) per radian of tumble: `pi / phi_min` from the hull alone; the
    /// lattice replaces it with the largest residual turn per radian in its per-face yaw offsets.
    pub tumble_yaw: f64,
    /// Largest horizontal distance (m) per radian of pivot turn.
    pub pivot_metres: f64,
    /// Cost factor of a pivot per radian turned: `(pivot_angle + 2 tilt) / pivot_angle`.
    pub pivot_factor: f64,
}

impl Coverage {
    /// The coverage of the tumbles of `faces` with each face's yaw read as `yaw + offsets[face]`,
    /// and of pivots of `angle` (rad) in stances tilted by `tilt` (rad) on `hull` (object frame,
    /// centre of mass at the origin) while resting on a face for which `rests_on` holds (those
    /// from which the goal can be reached).
    pub fn of(
        faces: &FaceGraph,
        offsets: &[f64],
        hull: &ConvexObject,
        (angle, tilt): (f64, f64),
        rests_on: impl Fn(usize) -> bool,
    ) -> Coverage {
        let (mut metres, mut yaw) = (0.0f64, 0.0f64);
        for (f, g, t) in faces.tumbles() {
            let angle = t.angle.max(1e-12);
            metres = metres.max(t.metres / angle);
            yaw = yaw.max(wrap(t.turn + offsets[g] - offsets[f]).abs() / angle);
        }
        Coverage {
            tumble_metres: metres * (1.0 + 1e-9) + 1e-12,
            tumble_yaw: yaw * (1.0 + 1e-9) + 1e-12,
            pivot_metres: pivot_reach(hull, tilt, rests_on) * (1.0 + 1e-9) + 1e-12,
            pivot_factor: (angle + 2.0 * tilt) / angle.max(1e-12),
        }
    }
}

/// The largest distance (m) from the centre of mass's vertical to a vertex a lattice pivot turns
/// about, over the faces the object rests on: an endpoint of an edge of the resting face whose
/// rolling angle exceeds the stance tilt `tilt` (rad), on the faces `rests_on` admits. A pivot tilts about that edge, turns about
/// the vertical through the vertex and lowers about the turned edge, so the whole motion is the
/// turn about that vertical: the centre of mass moves along a chord of radius at most this, at
/// most this many metres per radian turned. 0 when no edge can be pivoted on.
fn pivot_reach(hull: &ConvexObject, tilt: f64, rests_on: impl Fn(usize) -> bool) -> f64 {
    let mut reach = 0.0f64;
    for e in hull.edges.iter().filter(|e| e.rolling_angle > tilt) {
        for &f in e.faces.iter().filter(|&&f| rests_on(f)) {
            let n = hull.faces[f].normal;
            for &v in &e.vertices {
                let p = hull.vertices[v];
                reach = reach.max((p - n * p.dot(&n)).norm());
            }
        }
    }
    reach
}

/// Per-face yaw offsets: a face's yaw convention is arbitrary (near an upward normal it jumps), so
/// the heuristic reads yaws as `yaw + offset[face]`, with offsets that make the tumbles of the
/// cheapest routes to the goal face (`to_goal`, ties to the lowest edge) turn by nothing; a tumble
/// then covers only its residual turn, whose sums around cycles are the object's own.
fn yaw_offsets(faces: &FaceGraph, goal: usize, to_goal: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..faces.faces())
        .filter(|&f| to_goal[f].is_finite())
        .collect();
    order.sort_by(|a, b| to_goal[*a].total_cmp(&to_goal[*b]).then(a.cmp(b)));
    let mut offsets = vec![0.0; faces.faces()];
    for &f in &order {
        if f == goal {
            continue;
        }
        if let Some((g, t)) = faces.next_on_route(f, to_goal) {
            offsets[f] = wrap(t.turn + offsets[g]);
        }
    }
    offsets
}

/// Two route turns closer than this (rad) are the same turn: sums of tumbles' turns drift by more
/// than 1e-9 over long routes (at 1e-9 a hexagonal prism's 6 turns per face became over 256).
pub(crate) const SAME_TURN: f64 = 1e-6;

/// Most labels the yaw-route table keeps per face. A dropped label could be some yaw's cheapest
/// route, so a table that would need more is not used at all (the bound stays admissible).
const MAX_YAW_LABELS: usize = 256;

/// The face-and-yaw bound: for each face, the tumble routes to the goal face as (total turn of the
/// yaw, weighted tumble cost) labels, none dominated by another once rotations (at the cheapest
/// cost per radian of yaw, `w_y`) can make up a difference of turn. A state's bound is the least,
/// over its face's labels, of the route's cost plus `w_y` times the yaw error left at its end.
#[derive(Debug, Clone)]
struct YawRoutes {
    /// Per face: (turn rad, cost) labels.
    labels: Vec<Vec<(f64, f64)>>,
    /// Cost per radian of yaw of the cheapest rotating primitive.
    per_radian: f64,
}

impl YawRoutes {
    /// Label-setting search backwards from the goal face over the tumbles of `faces` (with their
    /// raw yaw turns), a tumble costing `w_t` per radian.
    fn new(faces: &FaceGraph, goal: usize, w_t: f64, per_radian: f64) -> Option<YawRoutes> {
        let mut labels: Vec<Vec<(f64, f64)>> = vec![Vec::new(); faces.faces()];
        let mut cheapest = vec![f64::INFINITY; faces.faces()];
        let mut heap = std::collections::BinaryHeap::from([Cheapest(0.0, 0, (goal, 0.0))]);
        let mut tick = 1u64;
        let window = per_radian * std::f64::consts::PI;
        while let Some(Cheapest(c, _, (f, turn))) = heap.pop() {
            let list = &mut labels[f];
            // Without a rotating primitive a label is dominated only by one of the same turn.
            let dominated = |&(t, c0): &(f64, f64)| {
                let apart = wrap(turn - t).abs();
                if per_radian.is_finite() {
                    c0 + per_radian * apart <= c + 1e-12
                } else {
                    apart <= SAME_TURN && c0 <= c + 1e-12
                }
            };
            if c > cheapest[f] + window + 1e-12 || list.iter().any(dominated) {
                continue;
            }
            if list.len() >= MAX_YAW_LABELS {
                return None;
            }
            cheapest[f] = cheapest[f].min(c);
            list.push((turn, c));
            for (from, t) in faces.tumbles_into(f) {
                let next = (from, wrap(turn + t.turn));
                heap.push(Cheapest(c + w_t * t.angle.max(1e-12), tick, next));
                tick += 1;
            }
        }
        Some(YawRoutes { labels, per_radian })
    }

    /// The bound at `face` with yaw error `error(turn)` (rad, beyond the tolerance) left after a
    /// route of total turn `turn`.
    fn value(&self, face: usize, error: impl Fn(f64) -> f64) -> f64 {
        self.labels[face]
            .iter()
            .map(|&(turn, c)| match error(turn) {
                e if e > SAME_TURN => c + self.per_radian * e,
                _ => c,
            })
            .fold(f64::INFINITY, f64::min)
    }
}

/// The cost-to-go bound of one task.
/// The dual of one covering LP: the vertices of its polytope and the requirements it cannot cover.
#[derive(Debug, Clone)]
struct DualBound {
    /// Vertices of the dual polytope, `(l_F, l_d, l_y)`.
    vertices: Vec<[f64; 3]>,
    /// Requirements no row covers (a positive one makes the bound infinite).
    uncovered: [bool; 3],
}

impl DualBound {
    /// The dual of the LP whose primitives cover `a` per unit at cost `w`, one row `(a, w)` each.
    fn new(rows: &[([f64; 3], f64)]) -> DualBound {
        let uncovered: [bool; 3] = std::array::from_fn(|i| rows.iter().all(|(a, _)| a[i] <= 1e-12));
        let active: Vec<usize> = (0..3).filter(|&i| !uncovered[i]).collect();
        // Constraints in the active coordinates: the rows, then l_i >= 0 as -l_i <= 0.
        let mut cons: Vec<(Vec<f64>, f64)> = rows
            .iter()
            .map(|(a, w)| (active.iter().map(|&i| a[i]).collect(), *w))
            .collect();
        for k in 0..active.len() {
            let mut a = vec![0.0; active.len()];
            a[k] = -1.0;
            cons.push((a, 0.0));
        }
        let n = active.len();
        let mut vertices: Vec<[f64; 3]> = Vec::new();
        // Every vertex is where some n of the constraints are tight.
        for pick in Combinations::new(cons.len(), n).filter(|_| n > 0) {
            let m = DMatrix::from_fn(n, n, |r, c| cons[pick[r]].0[c]);
            let rhs = DVector::from_fn(n, |r, _| cons[pick[r]].1);
            let Some(l) = m.lu().solve(&rhs) else {
                continue;
            };
            let feasible = cons.iter().all(|(a, w)| {
                let s: f64 = a.iter().zip(l.iter()).map(|(x, y)| x * y).sum();
                s <= w + 1e-9 * w.abs().max(1.0)
            });
            if !feasible || l.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let mut v = [0.0; 3];
            for (k, &i) in active.iter().enumerate() {
                v[i] = l[k].max(0.0);
            }
            if !vertices.contains(&v) {
                vertices.push(v);
            }
        }
        DualBound {
            vertices,
            uncovered,
        }
    }

    /// The LP's optimum for requirements `b` (infinite when a positive one is uncovered).
    fn value(&self, b: [f64; 3]) -> f64 {
        if b.iter().any(|x| x.is_infinite()) || (0..3).any(|i| self.uncovered[i] && b[i] > 1e-12) {
            return f64::INFINITY;
        }
        self.vertices
            .iter()
            .map(|v| v[0] * b[0] + v[1] * b[1] + v[2] * b[2])
            .fold(0.0, f64::max)
    }
}

/// The cost-to-go bound of one task.
#[derive(Debug, Clone)]
pub struct Heuristic {
    goal: Goal,
    /// Least total rolling angle (rad) from each face to the goal face.
    to_goal: Vec<f64>,
    /// Per-face offsets (rad) added to a state's yaw before comparing it with the goal yaw (0 on
    /// the goal face); `Coverage::tumble_yaw` is measured in these yaws.
    yaw_offsets: Vec<f64>,
    /// The face-and-yaw bound (when tumbles may turn the object toward a goal yaw).
    yaw_routes: Option<YawRoutes>,
    /// Least total rolling angle of a tumble route that leaves the goal face and comes back.
    goal_cycle: f64,
    /// The LP with every allowed primitive.
    all: DualBound,
    /// The LP without tumbles (`None` when tumbles are not allowed: then it is `all`).
    without_tumbles: Option<DualBound>,
}

impl Heuristic {
    /// The bound for `goal` with these primitives and weights, pivots of `pivot_angle` (rad) in
    /// stances tilted by `pivot_tilt` (rad) on `hull`; `faces` gives the tumbles (the geometric
    /// face graph, or one without the tumbles no finger set can do).
    pub fn new(
        goal: Goal,
        faces: &FaceGraph,
        hull: &ConvexObject,
        primitives: Primitives,
        weights: CostWeights,
        (pivot_angle, pivot_tilt): (f64, f64),
    ) -> Heuristic {
        let to_goal = if primitives.tumble {
            faces.angles_to(goal.face)
        } else {
            (0..faces.faces())
                .map(|f| if f == goal.face { 0.0 } else { f64::INFINITY })
                .collect()
        };
        let yaw_offsets = yaw_offsets(faces, goal.face, &to_goal);
        let cov = Coverage::of(faces, &yaw_offsets, hull, (pivot_angle, pivot_tilt), |f| {
            to_goal[f].is_finite()
        });
        // Rows a . l <= w of the allowed primitives, tumbles first.
        let mut rows: Vec<([f64; 3], f64)> = Vec::new();
        if primitives.tumble {
            rows.push(([1.0, cov.tumble_metres, cov.tumble_yaw], weights.tumble));
        }
        if primitives.slide {
            rows.push(([0.0, 1.0, 0.0], weights.slide));
        }
        if primitives.rotate {
            rows.push(([0.0, 0.0, 1.0], weights.rotate));
        }
        if primitives.pivot {
            rows.push((
                [0.0, cov.pivot_metres, 1.0],
                weights.pivot * cov.pivot_factor,
            ));
        }
        let goal_cycle = faces
            .tumbles_out(goal.face)
            .map(|(next, t)| t.angle + to_goal[next])
            .fold(f64::INFINITY, f64::min);
        let per_radian = [
            (primitives.rotate, weights.rotate),
            (primitives.pivot, weights.pivot * cov.pivot_factor),
        ]
        .iter()
        .filter(|(on, _)| *on)
        .map(|(_, w)| *w)
        .fold(f64::INFINITY, f64::min);
        // With rotations or pivots, a route's turn can be made up at `per_radian`; without them
        // (`per_radian` infinite) only tumbles turn the object, and a route must land within the
        // yaw tolerance by itself.
        let yaw_routes = if primitives.tumble && goal.yaw.is_some() {
            YawRoutes::new(faces, goal.face, weights.tumble, per_radian)
        } else {
            None
        };
        Heuristic {
            goal,
            yaw_routes,
            yaw_offsets,
            goal_cycle,
            all: DualBound::new(&rows),
            without_tumbles: primitives.tumble.then(|| DualBound::new(&rows[1..])),
            to_goal,
        }
    }

    /// The yaw turns (rad, sorted) of the tumble routes from `face` to the goal face, when the
    /// task has a goal yaw and tumbles are allowed and the routes' turns are few enough to list
    /// (at most 256 per face); `None` otherwise.
    pub fn route_turns(&self, face: usize) -> Option<Vec<f64>> {
        let routes = self.yaw_routes.as_ref()?;
        let mut turns: Vec<f64> = routes.labels[face].iter().map(|l| l.0).collect();
        turns.sort_by(f64::total_cmp);
        turns.dedup_by(|a, b| (*a - *b).abs() <= SAME_TURN);
        Some(turns)
    }

    /// The least total rolling angle (rad) from `face` to the goal face (infinite: unreachable).
    pub fn face_angle(&self, face: usize) -> f64 {
        self.to_goal[face]
    }

    /// The least total rolling angle from each face to the goal face.
    pub fn face_angles(&self) -> &[f64] {
        &self.to_goal
    }

    /// The requirements of `s`: face-change angle (rad), distance beyond the tolerance (m), yaw
    /// error beyond the tolerance (rad).
    pub fn requirements(&self, s: &ObjectState) -> [f64; 3] {
        let g = &self.goal;
        let d = (s.pos[0] - g.position[0]).hypot(s.pos[1] - g.position[1]);
        let y = g.yaw.map_or(0.0, |(y, tol)| {
            (wrap(s.yaw + self.yaw_offsets[s.face] - y).abs() - tol).max(0.0)
        });
        [self.to_goal[s.face], (d - g.tolerance).max(0.0), y]
    }

    /// A lower bound of the least motion cost from `s` to the goal (infinite when no allowed
    /// primitive can cover what remains). On the goal face a plan either tumbles no more (the LP
    /// without tumbles) or leaves the face and comes back (the LP with at least `goal_cycle` of
    /// tumbling): the smaller of the two. Both cases' bounds are consistent for every motion, so
    /// their minimum is too.
    pub fn bound(&self, s: &ObjectState) -> f64 {
        let b = self.requirements(s);
        let lp = match &self.without_tumbles {
            Some(none) if b[0] == 0.0 => {
                none.value(b)
                    .min(self.all.value([self.goal_cycle, b[1], b[2]]))
            }
            _ => self.all.value(b),
        };
        match (&self.yaw_routes, self.goal.yaw) {
            (Some(routes), Some((y, tol))) if lp.is_finite() => {
                lp.max(routes.value(s.face, |turn| (wrap(s.yaw + turn - y).abs() - tol).max(0.0)))
            }
            _ => lp,
        }
    }
}
