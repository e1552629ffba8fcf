//! The object-motion lattice of a task: contact states (face, centre-of-mass position, yaw), the
//! motions between them with their instants and costs, the goal test and the heuristic. Nothing here
//! depends on the fingers.

use nalgebra::Vector3;

use super::rejection::{Rejection, SearchStats};
use super::task::Task;
use crate::error::Result;
use crate::geometry::RigidObject;
use crate::states::{
    Instant, Placement, Primitive, face_down_rotation, pivot, rotate, slide, tilt_down, tilt_up,
    tumble,
};

/// Positions and yaws are merged into one search state when they agree to this resolution (m, rad).
pub const KEY_RESOLUTION: f64 = 1e-6;

/// A motion between lattice states.
#[derive(Debug, Clone, PartialEq)]
pub enum Transition {
    /// Slide.
    Slide {
        /// Horizontal unit direction (world).
        dir: [f64; 2],
        /// Distance (m).
        dist: f64,
    },
    /// Rotate about the vertical axis through the centre of mass.
    Rotate {
        /// Angle (rad), counter-clockwise seen from above.
        angle: f64,
    },
    /// Tumble about a support edge.
    Tumble {
        /// Hull edge index.
        edge: usize,
    },
    /// Tilt up on `edge`, pivot about vertex `about` by `angle`, tilt down.
    Pivot {
        /// Hull edge index.
        edge: usize,
        /// Sticking endpoint (hull vertex).
        about: usize,
        /// Rotation (rad).
        angle: f64,
    },
    /// Move the fingers to new points (chosen by the placement module) while resting on a face.
    Relocate,
    /// The final rest at the goal.
    Finish,
}

impl Transition {
    /// Short name for graphs and messages.
    pub fn name(&self) -> &'static str {
        match self {
            Transition::Slide { .. } => "slide",
            Transition::Rotate { .. } => "rotate",
            Transition::Tumble { .. } => "tumble",
            Transition::Pivot { .. } => "pivot",
            Transition::Relocate => "relocate",
            Transition::Finish => "rest",
        }
    }

    /// A description for messages: the primitive and its parameters.
    pub fn describe(&self, object: &RigidObject) -> String {
        match self {
            Transition::Slide { dir, dist } => format!(
                "slide {dist:.3} m towards {:.0} deg",
                dir[1].atan2(dir[0]).to_degrees()
            ),
            Transition::Rotate { angle } => format!("rotate {:.1} deg", angle.to_degrees()),
            Transition::Tumble { edge } => {
                let e = &object.hull.edges[*edge];
                format!(
                    "tumble about edge {}-{} by {:.1} deg",
                    e.vertices[0],
                    e.vertices[1],
                    e.rolling_angle.to_degrees()
                )
            }
            Transition::Pivot { edge, about, angle } => {
                let e = &object.hull.edges[*edge];
                format!(
                    "pivot on edge {}-{} about vertex {about} by {:.1} deg",
                    e.vertices[0],
                    e.vertices[1],
                    angle.to_degrees()
                )
            }
            Transition::Relocate => "relocate the fingers".into(),
            Transition::Finish => "rest at the goal".into(),
        }
    }
}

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
    pub transition: Transition,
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
    phi_min: f64,
    rate_min: f64,
    yaw_rate_min: f64,
}

impl<'a> Lattice<'a> {
    /// The lattice of `task`.
    pub fn new(task: &'a Task) -> Lattice<'a> {
        let o = &task.object;
        let phi_min = o
            .hull
            .edges
            .iter()
            .map(|e| e.rolling_angle)
            .fold(f64::INFINITY, f64::min);
        let r = o.radius().max(1e-9);
        let p = task.primitives;
        let mut rate_min = f64::INFINITY;
        if p.slide {
            rate_min = rate_min.min(1.0);
        }
        if p.tumble {
            rate_min = rate_min.min(phi_min / (2.0 * r));
        }
        if p.pivot {
            rate_min = rate_min.min(1.0 / r);
        }
        // Cost per radian of yaw change: rotations and pivots at least 1, a tumble at least
        // phi_min per (at most) half a turn.
        let mut yaw_rate_min = f64::INFINITY;
        if p.rotate || p.pivot {
            yaw_rate_min = 1.0;
        }
        if p.tumble {
            yaw_rate_min = yaw_rate_min.min(phi_min / std::f64::consts::PI);
        }
        Lattice {
            task,
            phi_min,
            rate_min,
            yaw_rate_min,
        }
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

    /// Admissible lower bound of the remaining motion cost: the largest of (distance beyond the
    /// tolerance) x (cheapest cost per metre of the allowed primitives), the smallest rolling angle
    /// when the face must change, and (yaw error beyond the tolerance) x (cheapest cost per radian
    /// of yaw).
    pub fn heuristic(&self, s: &ObjectState) -> f64 {
        let g = &self.task.goal;
        let d = ((s.pos[0] - g.position[0]).powi(2) + (s.pos[1] - g.position[1]).powi(2)).sqrt();
        let dist = (d - g.tolerance).max(0.0);
        let h1 = if dist > 0.0 {
            dist * self.rate_min
        } else {
            0.0
        };
        let h2 = if s.face != g.face { self.phi_min } else { 0.0 };
        let h3 = g.yaw.map_or(0.0, |(y, tol)| {
            let dy = (wrap(s.yaw - y).abs() - tol).max(0.0);
            if dy > 0.0 {
                dy * self.yaw_rate_min
            } else {
                0.0
            }
        });
        let h = h1.max(h2).max(h3);
        if h.is_finite() { h } else { 1e12 }
    }

    fn placement(&self, s: &ObjectState) -> Placement {
        Placement::resting(&self.task.object, s.face, s.yaw, s.pos)
    }

    /// Yaw of a resting pose on `face`.
    fn yaw_of(&self, p: &Placement, face: usize) -> f64 {
        let rz = p.pose.rotation
            * face_down_rotation(&self.task.object.hull.faces[face].normal).inverse();
        let x = rz * Vector3::x();
        x.y.atan2(x.x)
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
        let task = self.task;
        let obj = &task.object;
        let mut out = Vec::new();
        let from = self.placement(s);
        let mut push = |transition: Transition,
                        r: Result<(Vec<Instant>, Placement)>,
                        motion: f64,
                        extra: f64| {
            match r {
                Ok((instants, p)) => {
                    let end = self.end_state(s, &p);
                    if end.pos.iter().any(|c| c.abs() > task.workspace) {
                        stats.reject(transition.name(), Rejection::LeavesWorkspace);
                        return;
                    }
                    out.push(MotionEdge {
                        transition,
                        instants,
                        end,
                        motion_cost: motion,
                        extra_cost: extra,
                    });
                }
                Err(_) => stats.reject(transition.name(), Rejection::Geometry),
            }
        };
        let rest = |primitive| {
            from.at_rest(obj, primitive)
                .map(|i| (vec![i], from.clone()))
        };
        if self.at_goal(s) {
            push(Transition::Finish, rest(Primitive::Rest), 0.0, 0.0);
        }
        let goal = &task.goal;
        if task.primitives.slide {
            // The 8 lattice directions, plus a straight approach when on the goal face.
            let mut slides: Vec<([f64; 2], f64)> = (0..8)
                .map(|k| {
                    let a = std::f64::consts::FRAC_PI_4 * k as f64;
                    ([a.cos(), a.sin()], task.slide_step)
                })
                .collect();
            let d = [goal.position[0] - s.pos[0], goal.position[1] - s.pos[1]];
            let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if s.face == goal.face && dist > goal.tolerance && dist > 1e-9 {
                slides.push(([d[0] / dist, d[1] / dist], dist));
            }
            for (dir, dist) in slides {
                push(
                    Transition::Slide { dir, dist },
                    slide(obj, &from, dir, dist),
                    dist,
                    0.0,
                );
            }
        }
        if task.primitives.rotate {
            // Both yaw steps, plus a rotation straight to the goal yaw when on the goal face.
            let c = [s.pos[0], s.pos[1]];
            let mut angles = vec![task.yaw_step, -task.yaw_step];
            if let Some((y, tol)) = goal.yaw {
                let angle = wrap(y - s.yaw);
                if s.face == goal.face && angle.abs() > tol {
                    angles.push(angle);
                }
            }
            for angle in angles {
                push(
                    Transition::Rotate { angle },
                    rotate(obj, &from, angle, c),
                    angle.abs(),
                    0.0,
                );
            }
        }
        let face_edges: Vec<usize> = (0..obj.hull.edges.len())
            .filter(|&e| obj.hull.edges[e].faces.contains(&s.face))
            .collect();
        if task.primitives.tumble {
            for &e in &face_edges {
                push(
                    Transition::Tumble { edge: e },
                    tumble(obj, &from, e, task.substeps),
                    obj.hull.edges[e].rolling_angle,
                    0.0,
                );
            }
        }
        if task.primitives.pivot {
            for &e in &face_edges {
                if obj.hull.edges[e].rolling_angle <= task.pivot_tilt {
                    continue;
                }
                for &about in &obj.hull.edges[e].vertices {
                    for angle in [task.pivot_angle, -task.pivot_angle] {
                        let r = pivot_macro(
                            obj,
                            &from,
                            e,
                            about,
                            angle,
                            task.pivot_tilt,
                            task.substeps,
                        );
                        let motion = 2.0 * task.pivot_tilt + angle.abs();
                        push(
                            Transition::Pivot {
                                edge: e,
                                about,
                                angle,
                            },
                            r,
                            motion,
                            0.0,
                        );
                    }
                }
            }
        }
        if fingers_placed && obj.hull.faces[s.face].is_stable() {
            push(
                Transition::Relocate,
                rest(Primitive::Relocate),
                0.0,
                task.relocation_cost,
            );
        }
        out
    }
}

impl Lattice<'_> {
    /// The instants of `transition` out of `s` (as [`Lattice::successors`] computes them).
    pub fn instants(&self, s: &ObjectState, transition: &Transition) -> Result<Vec<Instant>> {
        let mut stats = SearchStats::default();
        self.successors(s, true, &mut stats)
            .into_iter()
            .find(|e| e.transition == *transition)
            .map(|e| e.instants)
            .ok_or_else(|| {
                crate::error::Error::invalid(
                    "planner",
                    format!("{} is not a motion out of this state", transition.name()),
                )
            })
    }
}

/// Tilt up on `edge`, pivot about `about` by `angle`, tilt down: the instants of the whole macro.
fn pivot_macro(
    obj: &RigidObject,
    from: &Placement,
    edge: usize,
    about: usize,
    angle: f64,
    tilt: f64,
    substeps: usize,
) -> Result<(Vec<Instant>, Placement)> {
    let (mut instants, p) = tilt_up(obj, from, edge, tilt, substeps)?;
    let (pi, p) = pivot(obj, &p, about, angle)?;
    instants.extend(pi);
    let (down, p) = tilt_down(obj, &p, substeps)?;
    instants.extend(down);
    Ok((instants, p))
}
