//! The object-motion lattice of a task: contact states (face, centre-of-mass position, yaw), the
//! motions between them with their instants and costs, the goal test and the heuristic. Nothing here
//! depends on the fingers.

use super::cheapest::Cheapest;
use super::face_graph::FaceGraph;
use super::heuristic::Heuristic;
use super::rejection::{Rejection, SearchStats};
use super::rings::Rings;
use super::task::Task;
use crate::error::Result;
use crate::states::{EdgeRef, Instant, Motion, Placement, Sampling, face_rest_yaw};
use nalgebra::Vector2;

/// The table-plane position (world x, y; m) of hull vertex `v` at placement `from`.
fn table_xy(from: &Placement, object: &crate::geometry::RigidObject, v: usize) -> Vector2<f64> {
    let p = from.pose * nalgebra::Point3::from(object.hull.vertices[v]);
    Vector2::new(p.x, p.y)
}

/// The signed angle (rad, counter-clockwise positive) that turns `u` to the direction of `v`.
fn signed_angle(u: Vector2<f64>, v: Vector2<f64>) -> f64 {
    (u.x * v.y - u.y * v.x).atan2(u.x * v.x + u.y * v.y)
}

/// Positions and yaws are merged into one search state when they agree to this resolution (m, rad).
pub const KEY_RESOLUTION: f64 = 1e-6;

/// A contact state of the object on the table.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectState {
    /// Resting face.
    pub face: usize,
    /// Centre of mass on the table (m).
    pub pos: [f64; 2],
    /// Yaw (rad) of `Rz(yaw) R_face`.
    pub yaw: f64,
}

/// Pivots per state in the skeleton (see [`Lattice::skeleton_successors`]): the best by cost plus
/// cost to go.
pub const WALK_PIVOTS: usize = 4;

/// The quantised key of an [`ObjectState`].
pub type StateKey = (usize, i64, i64, i64);

fn quantise(v: f64) -> i64 {
    (v / KEY_RESOLUTION).round() as i64
}

/// An angle wrapped to `(-pi, pi]`.
pub fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI { r - t } else { r }
}

impl ObjectState {
    /// The state's key (positions and yaw to [`KEY_RESOLUTION`]).
    pub fn key(&self) -> StateKey {
        (
            self.face,
            quantise(self.pos[0]),
            quantise(self.pos[1]),
            quantise(wrap(self.yaw)),
        )
    }
}

/// One motion out of a state, with its geometry (no finger decided yet).
#[derive(Debug, Clone)]
pub struct MotionEdge {
    /// The motion.
    pub motion: Motion,
    /// Its analysed instants.
    pub instants: Vec<Instant>,
    /// The state reached.
    pub end: ObjectState,
    /// Motion cost (m for slides, rad for rotations, tumbles and pivots, 0 otherwise).
    pub motion_cost: f64,
    /// Other cost (a relocation's).
    pub extra_cost: f64,
}

/// The lattice of a task.
pub struct Lattice<'a> {
    task: &'a Task,
    /// The geometric face graph: every tumble of the hull.
    faces: FaceGraph,
    /// Least total rolling angle from each face to the goal face over `faces` (the routes the
    /// direct motions aim along; finger-independent, so every planner searches the same graph).
    routes_to_goal: Vec<f64>,
    heuristic: Heuristic,
    /// The rings of fine facets (round sides) and their rolls; also each face's hull edges.
    rings: Rings<'a>,
}

impl<'a> Lattice<'a> {
    /// The lattice of `task`, with the heuristic of its geometric face graph.
    pub fn new(task: &'a Task) -> Lattice<'a> {
        let faces = FaceGraph::of(&task.object);
        let heuristic = Lattice::heuristic_over(task, &faces);
        Lattice {
            rings: Rings::new(&task.object, task.substeps),
            task,
            // The geometric graph's routes (only used when tumbles are allowed).
            routes_to_goal: heuristic.face_angles().to_vec(),
            faces,
            heuristic,
        }
    }

    fn heuristic_over(task: &Task, faces: &FaceGraph) -> Heuristic {
        Heuristic::new(
            task.goal,
            faces,
            &task.object.hull,
            task.primitives,
            task.weights,
            (task.pivot_angle, task.pivot_tilt),
        )
    }

    /// The same lattice with the heuristic's face-change term taken over `feasible` (the face graph
    /// without the tumbles no finger set can do): larger, still admissible and consistent.
    pub fn use_feasible_faces(&mut self, feasible: &FaceGraph) {
        self.heuristic = Lattice::heuristic_over(self.task, feasible);
    }

    /// The geometric face graph.
    pub fn face_graph(&self) -> &FaceGraph {
        &self.faces
    }

    /// The heuristic.
    pub fn bound(&self) -> &Heuristic {
        &self.heuristic
    }

    /// Why the goal yaw cannot be reached with the allowed primitives, if it provably cannot:
    /// without rotations, pivots or tumbles the yaw never changes, and with pivots alone it changes
    /// by multiples of the pivot angle.
    pub fn unreachable_yaw(&self) -> Option<String> {
        let t = self.task;
        let (goal, tol) = t.goal.yaw?;
        let p = t.primitives;
        if p.rotate || p.tumble {
            return None;
        }
        let start = t.start.2;
        let steps: Vec<f64> = if p.pivot {
            let n = (std::f64::consts::TAU / t.pivot_angle).ceil() as i64 + 1;
            (-n..=n).map(|k| start + k as f64 * t.pivot_angle).collect()
        } else {
            vec![start]
        };
        if steps.iter().any(|y| wrap(y - goal).abs() <= tol + 1e-9) {
            return None;
        }
        Some(if p.pivot {
            format!(
                "the goal yaw {:.1} deg cannot be reached: pivots change the yaw by multiples of {:.1} deg from the start yaw {:.1} deg, and planner.primitives has no `rotate` or `tumble`",
                goal.to_degrees(),
                t.pivot_angle.to_degrees(),
                start.to_degrees()
            )
        } else {
            format!(
                "the goal yaw {:.1} deg differs from the start yaw {:.1} deg, and planner.primitives has no `rotate`, `pivot` or `tumble` to turn the object",
                goal.to_degrees(),
                start.to_degrees()
            )
        })
    }

    /// The start state.
    pub fn start(&self) -> ObjectState {
        let (face, pos, yaw) = self.task.start;
        ObjectState { face, pos, yaw }
    }

    /// Whether `s` is in the goal region.
    pub fn at_goal(&self, s: &ObjectState) -> bool {
        let g = &self.task.goal;
        let d = ((s.pos[0] - g.position[0]).powi(2) + (s.pos[1] - g.position[1]).powi(2)).sqrt();
        s.face == g.face
            && d <= g.tolerance + 1e-9
            && g.yaw
                .is_none_or(|(y, tol)| wrap(s.yaw - y).abs() <= tol + 1e-9)
    }

    /// Admissible, consistent lower bound of the remaining motion cost (see
    /// [`Heuristic`]); infinite when the goal cannot be reached from `s`.
    pub fn heuristic(&self, s: &ObjectState) -> f64 {
        self.heuristic.bound(s)
    }

    fn placement(&self, s: &ObjectState) -> Placement {
        Placement::resting(&self.task.object, s.face, s.yaw, s.pos)
    }

    /// Yaw of a resting pose on `face`.
    fn yaw_of(&self, p: &Placement, face: usize) -> f64 {
        face_rest_yaw(&self.task.object.hull, &p.pose.rotation, face)
    }

    fn end_state(&self, from: &ObjectState, p: &Placement) -> ObjectState {
        let face = p.face("search").unwrap_or(from.face);
        let t = p.pose.translation.vector;
        ObjectState {
            face,
            pos: [t.x, t.y],
            yaw: self.yaw_of(p, face),
        }
    }

    /// The motions out of `s`, geometry only. `fingers_placed`: whether fingers are on the object
    /// (a relocation needs fingers to move).
    pub fn successors(
        &self,
        s: &ObjectState,
        fingers_placed: bool,
        stats: &mut SearchStats,
    ) -> Vec<MotionEdge> {
        self.successors_of(s, fingers_placed, false, Sampling::Instants, stats)
    }

    /// The motions of the *skeleton* out of `s`: tumbles, the direct motions, the straight slide
    /// and rotation to the goal on the goal face, the [`WALK_PIVOTS`] pivots that head best to the
    /// goal when it [walks](Lattice::walks), relocations and the rest; no fixed-step slides or
    /// rotations. A subgraph of the lattice,
    /// searched first for a plan to beat.
    pub fn skeleton_successors(
        &self,
        s: &ObjectState,
        fingers_placed: bool,
        stats: &mut SearchStats,
    ) -> Vec<MotionEdge> {
        self.successors_of(s, fingers_placed, true, Sampling::Instants, stats)
    }

    /// The motions of [`Lattice::successors`] (fingers not placed) without their instants (left
    /// empty): the same end states and costs, for the finger-free search.
    fn free_successors(&self, s: &ObjectState, stats: &mut SearchStats) -> Vec<MotionEdge> {
        self.successors_of(s, false, false, Sampling::EndOnly, stats)
    }

    fn successors_of(
        &self,
        s: &ObjectState,
        fingers_placed: bool,
        skeleton: bool,
        sampling: Sampling,
        stats: &mut SearchStats,
    ) -> Vec<MotionEdge> {
        let task = self.task;
        let obj = &task.object;
        let from = self.placement(s);
        let mut motions: Vec<(Motion, f64)> = Vec::new();
        if self.at_goal(s) {
            motions.push((Motion::Rest, 0.0));
        }
        let goal = &task.goal;
        if task.primitives.slide {
            // The 8 lattice directions, plus a straight approach when on the goal face.
            for k in (0..8).filter(|_| !skeleton) {
                let a = std::f64::consts::FRAC_PI_4 * k as f64;
                motions.push((
                    Motion::Slide {
                        direction: [a.cos(), a.sin()],
                        distance: task.slide_step,
                    },
                    0.0,
                ));
            }
            let d = [goal.position[0] - s.pos[0], goal.position[1] - s.pos[1]];
            let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if s.face == goal.face && dist > goal.tolerance && dist > 1e-9 {
                motions.push((
                    Motion::Slide {
                        direction: [d[0] / dist, d[1] / dist],
                        distance: dist,
                    },
                    0.0,
                ));
            }
        }
        if task.primitives.rotate {
            // Both yaw steps, plus a rotation straight to the goal yaw when on the goal face.
            let mut angles = if skeleton {
                Vec::new()
            } else {
                vec![task.yaw_step, -task.yaw_step]
            };
            if let Some((y, tol)) = goal.yaw {
                let angle = wrap(y - s.yaw);
                if s.face == goal.face && angle.abs() > tol {
                    angles.push(angle);
                }
            }
            for angle in angles {
                motions.push((
                    Motion::Rotate {
                        angle,
                        center: None,
                    },
                    0.0,
                ));
            }
        }
        for m in self.direct_motions(s).into_iter().chain(self.route_roll(s)) {
            if !motions.iter().any(|(x, _)| *x == m) {
                motions.push((m, 0.0));
            }
        }
        let face_edges = self.rings.edges_of(s.face);
        if task.primitives.tumble {
            for &e in face_edges {
                // On a ring of fine facets, a roll of one sampling step replaces the facet's tumble.
                let m = self.rings.step_from(s.face, e).unwrap_or(Motion::Tumble {
                    edge: EdgeRef::Index(e),
                    substeps: task.substeps,
                });
                motions.push((m, 0.0));
            }
        }
        if task.primitives.pivot && (!skeleton || self.walks()) {
            for &e in face_edges {
                if obj.hull.edges[e].rolling_angle <= task.pivot_tilt {
                    continue;
                }
                for &about in &obj.hull.edges[e].vertices {
                    for angle in [task.pivot_angle, -task.pivot_angle] {
                        motions.push((self.pivot(e, about, angle), 0.0));
                    }
                    if let Some(m) = self.landing_pivot(s, &from, e, about) {
                        motions.push((m, 0.0));
                    }
                    for m in self.pivots_before_landing(s, &from, e, about) {
                        if !motions.iter().any(|(x, _)| *x == m) {
                            motions.push((m, 0.0));
                        }
                    }
                }
            }
        }
        if fingers_placed && obj.hull.faces[s.face].is_stable() {
            motions.push((Motion::Relocate { fingers: None }, task.relocation_cost));
        }
        let mut out: Vec<MotionEdge> = Vec::with_capacity(motions.len());
        for (motion, extra) in motions {
            match motion.apply_sampled(obj, &from, sampling) {
                Ok(o) => {
                    let end = self.end_state(s, &o.to);
                    if end.pos.iter().any(|c| c.abs() > task.workspace) {
                        stats.reject(motion.name(), Rejection::LeavesWorkspace);
                        continue;
                    }
                    out.push(MotionEdge {
                        motion_cost: o.cost * task.weights.of(&motion),
                        motion,
                        instants: o.instants,
                        end,
                        extra_cost: extra,
                    });
                }
                Err(_) => stats.reject(motion.name(), Rejection::Geometry),
            }
        }
        if skeleton {
            self.keep_walking_pivots(&mut out);
        }
        out
    }

    /// The pivot about vertex `about` (tilting on edge `e`) that lands the centre of mass on the
    /// goal position, if one of at most `pivot_angle` does: a pivot is a turn about the vertex's
    /// vertical, so it lands when the goal lies on the circle the centre of mass sweeps about the
    /// vertex, within the position tolerance. Like the straight slide to the goal, a direct
    /// connection of the lattice; at most `pivot_angle`, so the heuristic's cost per radian of a
    /// pivot stays a lower bound.
    fn landing_pivot(
        &self,
        s: &ObjectState,
        from: &Placement,
        e: usize,
        about: usize,
    ) -> Option<Motion> {
        let task = self.task;
        let goal = &task.goal;
        if s.face != goal.face {
            return None;
        }
        let v = table_xy(from, &task.object, about);
        let (c, g) = (
            Vector2::new(s.pos[0], s.pos[1]) - v,
            Vector2::new(goal.position[0], goal.position[1]) - v,
        );
        let (r, d) = (c.x.hypot(c.y), g.x.hypot(g.y));
        let at_goal = (s.pos[0] - goal.position[0]).hypot(s.pos[1] - goal.position[1]);
        if r < 1e-12 || (d - r).abs() > 0.999 * goal.tolerance || at_goal <= goal.tolerance {
            return None;
        }
        let angle = signed_angle(c, g);
        if angle.abs() < 1e-9 || angle.abs() > task.pivot_angle - 1e-9 {
            return None;
        }
        Some(self.pivot(e, about, angle))
    }

    /// The pivots about vertex `about` (tilting on edge `e`) after which a
    /// [landing pivot](Lattice::landing_pivot) about another vertex `b` of the face lands the centre
    /// of mass on the goal position, at the goal yaw within its tolerance when the goal has one:
    /// the first pivot turns `b` about `about`, and the landing needs `b` as far from the goal as it
    /// is from the centre of mass, so `b` must end on the intersection of two circles (about
    /// `about` through `b`, about the goal with radius `|c - b|`): at most two angles per pair of
    /// vertices, each of at most `pivot_angle`, as is the landing's. Two pivots reach a pose (position
    /// and yaw) that a walk of fixed angles passes by; a direct connection of the lattice, like the
    /// straight slide to the goal. Only on the goal face.
    fn pivots_before_landing(
        &self,
        s: &ObjectState,
        from: &Placement,
        e: usize,
        about: usize,
    ) -> Vec<Motion> {
        let task = self.task;
        let (obj, goal) = (&task.object, &task.goal);
        let limit = task.pivot_angle - 1e-9;
        let mut out = Vec::new();
        let at_goal = (s.pos[0] - goal.position[0]).hypot(s.pos[1] - goal.position[1]);
        if s.face != goal.face || (at_goal <= goal.tolerance && goal.yaw.is_none()) {
            return out;
        }
        let (a, c, g) = (
            table_xy(from, obj, about),
            Vector2::new(s.pos[0], s.pos[1]),
            Vector2::new(goal.position[0], goal.position[1]),
        );
        // The landing vertices: endpoints of the face's edges that a pivot can tilt on.
        let mut landing: Vec<usize> = self
            .rings
            .edges_of(s.face)
            .iter()
            .filter(|&&f| obj.hull.edges[f].rolling_angle > task.pivot_tilt)
            .flat_map(|&f| obj.hull.edges[f].vertices)
            .filter(|&v| v != about)
            .collect();
        landing.sort_unstable();
        landing.dedup();
        for b in landing {
            let b = table_xy(from, obj, b);
            let (rho, r) = ((b - a).norm(), (c - b).norm());
            let d = (g - a).norm();
            if rho < 1e-12 || r < 1e-12 || d < 1e-12 || d > rho + r || d < (rho - r).abs() {
                continue;
            }
            let along = (rho * rho - r * r + d * d) / (2.0 * d);
            let across = (rho * rho - along * along).max(0.0).sqrt();
            let u = (g - a) / d;
            let normal = Vector2::new(-u.y, u.x);
            for side in [1.0, -1.0] {
                let p = a + u * along + normal * (side * across);
                let first = signed_angle(b - a, p - a);
                let moved = a + nalgebra::Rotation2::new(first) * (c - a);
                let second = signed_angle(moved - p, g - p);
                if first.abs() < 1e-9 || first.abs() > limit || second.abs() > limit {
                    continue;
                }
                let yaw_ok = goal
                    .yaw
                    .is_none_or(|(y, tol)| wrap(y - (s.yaw + first + second)).abs() <= 0.999 * tol);
                if yaw_ok {
                    out.push(self.pivot(e, about, first));
                }
            }
        }
        out
    }

    /// The lattice's pivot macro on edge `e` about vertex `about` by `angle` (rad): tilt up by
    /// `pivot_tilt`, turn, tilt down.
    fn pivot(&self, e: usize, about: usize, angle: f64) -> Motion {
        Motion::Pivot {
            edge: EdgeRef::Index(e),
            about,
            angle,
            tilt: self.task.pivot_tilt,
            substeps: self.task.substeps,
            lower: true,
        }
    }

    /// Whether the skeleton walks by pivots: pivots are allowed and slides are not (with slides,
    /// the direct slides cover the distance far more cheaply, and the skeleton has no pivots).
    pub fn walks(&self) -> bool {
        self.task.primitives.pivot && !self.task.primitives.slide
    }

    /// The skeleton's pivots when it [walks](Lattice::walks): of all the pivots out of a state, the [`WALK_PIVOTS`] that leave the
    /// least cost plus cost to go (ties to the order generated), so a pivot walk toward the goal is
    /// a chain of a few successors per state rather than every vertex and sign (~100 on a many-sided
    /// prism). The whole lattice keeps every pivot.
    fn keep_walking_pivots(&self, out: &mut Vec<MotionEdge>) {
        let mut ranked: Vec<(f64, usize)> = out
            .iter()
            .enumerate()
            .filter(|(_, e)| matches!(e.motion, Motion::Pivot { .. }))
            .map(|(i, e)| (e.motion_cost + self.heuristic(&e.end), i))
            .filter(|(f, _)| f.is_finite())
            .collect();
        ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let keep: Vec<usize> = ranked.iter().take(WALK_PIVOTS).map(|r| r.1).collect();
        let mut i = 0;
        out.retain(|e| {
            let kept = !matches!(e.motion, Motion::Pivot { .. }) || keep.contains(&i);
            i += 1;
            kept
        });
    }

    /// Direct connections out of `s` when the face must change: for each tumble out of its face,
    /// followed by the cheapest tumble route of the geometric face graph to the goal face (ties to
    /// the lowest edge index), the slide that makes the route end on the goal position and the
    /// rotation that makes it end at the goal yaw. Tumbles commute with translations and turn with
    /// the yaw, so after the slide (or rotation) the route lands on the goal (or at its yaw). They
    /// depend on the geometry alone (never on the fingers) and are deterministic.
    fn direct_motions(&self, s: &ObjectState) -> Vec<Motion> {
        let task = self.task;
        let obj = &task.object;
        let goal = &task.goal;
        let mut out: Vec<Motion> = Vec::new();
        if s.face == goal.face || !task.primitives.tumble {
            return out;
        }
        for (next, t) in self.faces.tumbles_out(s.face) {
            let edge = t.edge;
            if !self.routes_to_goal[next].is_finite() {
                continue;
            }
            let mut route = vec![edge];
            route.extend(self.faces.route(next, &self.routes_to_goal));
            let start = Placement::resting(obj, s.face, s.yaw, [0.0, 0.0]);
            let Some(at) = route.iter().try_fold(start, |at, &e| {
                let tumble = Motion::Tumble {
                    edge: EdgeRef::Index(e),
                    substeps: 1,
                };
                tumble.apply(obj, &at).ok().map(|o| o.to)
            }) else {
                continue;
            };
            let end = self.end_state(s, &at);
            if end.face != goal.face {
                continue;
            }
            let mut candidates = Vec::new();
            if task.primitives.slide {
                let v = [
                    goal.position[0] - end.pos[0] - s.pos[0],
                    goal.position[1] - end.pos[1] - s.pos[1],
                ];
                let dist = v[0].hypot(v[1]);
                if dist > goal.tolerance && dist > 1e-9 {
                    candidates.push(Motion::Slide {
                        direction: [v[0] / dist, v[1] / dist],
                        distance: dist,
                    });
                }
            }
            if task.primitives.rotate
                && let Some((y, tol)) = goal.yaw
            {
                let angle = wrap(y - end.yaw);
                if angle.abs() > tol {
                    candidates.push(Motion::Rotate {
                        angle,
                        center: None,
                    });
                }
            }
            for m in candidates {
                if !out.contains(&m) {
                    out.push(m);
                }
            }
        }
        out
    }

    /// The roll along the cheapest tumble route from `s`'s face to the goal face, as far as the
    /// route keeps to a ring of fine facets (see [`Rings::along`]). `None` where the route starts
    /// otherwise.
    fn route_roll(&self, s: &ObjectState) -> Option<Motion> {
        let task = self.task;
        if !task.primitives.tumble || s.face == task.goal.face {
            return None;
        }
        self.rings
            .along(&self.faces.route(s.face, &self.routes_to_goal))
    }

    /// The placement of a lattice state.
    pub fn placement_of(&self, s: &ObjectState) -> Placement {
        self.placement(s)
    }
}

/// What the finger-free lattice says of the cost of every plan ([`Lattice::bound_below`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FreeBound {
    /// The least motion cost of reaching the goal without fingers: no plan costs less.
    Optimum(f64),
    /// No plan costs less than this (the search stopped at its limit before the goal).
    AtLeast(f64),
    /// The expansion budget ran out first (or the goal is out of the heuristic's reach).
    Unknown,
}

impl Lattice<'_> {
    /// The least motion cost of reaching the goal when the fingers are ignored (every motion
    /// allowed): A* over the lattice alone with the same heuristic, exact for the lattice and a
    /// lower bound of every plan's motion and relocation cost. `None` when the goal is not reached
    /// within `max_expansions` states.
    pub fn optimum(&self, max_expansions: usize) -> Option<f64> {
        match self.bound_below(max_expansions, f64::INFINITY) {
            FreeBound::Optimum(g) => Some(g),
            FreeBound::AtLeast(_) | FreeBound::Unknown => None,
        }
    }

    /// The same A* as [`Lattice::optimum`], stopped once the least estimate left open reaches
    /// `limit`: then every plan costs at least that estimate (the heuristic is consistent, so the
    /// estimates popped never decrease).
    pub fn bound_below(&self, max_expansions: usize, limit: f64) -> FreeBound {
        use std::collections::{BinaryHeap, HashMap};
        let mut stats = SearchStats::default();
        let mut best: HashMap<StateKey, f64> = HashMap::new();
        let mut heap = BinaryHeap::new();
        let start = self.start();
        let h0 = self.heuristic(&start);
        if !h0.is_finite() {
            return FreeBound::Unknown;
        }
        heap.push(Cheapest(h0, 0, (0.0, start)));
        let (mut tick, mut expanded) = (1u64, 0usize);
        while let Some(Cheapest(f, _, (g, s))) = heap.pop() {
            if self.at_goal(&s) {
                return FreeBound::Optimum(g);
            }
            if f >= limit {
                return FreeBound::AtLeast(f);
            }
            if expanded >= max_expansions {
                return FreeBound::Unknown;
            }
            if best.get(&s.key()).is_some_and(|&b| b < g - 1e-12) {
                continue;
            }
            expanded += 1;
            for e in self.free_successors(&s, &mut stats) {
                if e.motion == Motion::Rest {
                    continue;
                }
                let g2 = g + e.motion_cost + e.extra_cost;
                let h = self.heuristic(&e.end);
                if !h.is_finite() || best.get(&e.end.key()).is_some_and(|&b| b <= g2 + 1e-12) {
                    continue;
                }
                best.insert(e.end.key(), g2);
                heap.push(Cheapest(g2 + h, tick, (g2, e.end)));
                tick += 1;
            }
        }
        FreeBound::Unknown
    }

    /// The instants of `motion` out of `s` (as [`Lattice::successors`] computes them).
    pub fn instants(&self, s: &ObjectState, motion: &Motion) -> Result<Vec<Instant>> {
        Ok(motion
            .apply(&self.task.object, &self.placement(s))?
            .instants)
    }
}
