//! One analysed instant of a motion: pose, support, contact velocities and finger points, turned into a
//! contact scene (object frame) for the mode engine.

use nalgebra::{Isometry3, Vector3};
use serde::{Deserialize, Serialize};

use super::pose::to_world;
use crate::error::{Error, Result};
use crate::geometry::RigidObject;
use crate::mechanics::{ContactInput, Scene};

/// The kinds of steps in a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Primitive {
    /// Translate on the table.
    Slide,
    /// Rotate about a vertical axis.
    Rotate,
    /// Rotate about a support edge onto the adjacent face (also: tilting into or out of a pivot stance).
    Tumble,
    /// Rotate about the vertical axis through one endpoint of the tilted support edge.
    Pivot,
    /// Move the fingers to new points while the object rests on a face.
    Relocate,
    /// The final placement.
    Rest,
}

impl Primitive {
    /// The name written in plan files and tables (`slide`, `tumble`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Primitive::Slide => "slide",
            Primitive::Rotate => "rotate",
            Primitive::Tumble => "tumble",
            Primitive::Pivot => "pivot",
            Primitive::Relocate => "relocate",
            Primitive::Rest => "rest",
        }
    }
}

/// What touches the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SupportKind {
    /// A face (its polygon vertices).
    Face,
    /// An edge (its two endpoints).
    Edge,
    /// A single vertex.
    Vertex,
}

/// A fingertip placed on the object.
#[derive(Debug, Clone, PartialEq)]
pub struct FingerPlacement {
    /// Contact point (m, object frame), on the hull surface.
    pub point: Vector3<f64>,
    /// Inward unit normal (object frame): minus the outward normal of `face`.
    pub normal: Vector3<f64>,
    /// Hull face the finger sits on.
    pub face: usize,
}

impl FingerPlacement {
    /// Snap an object-frame point to the nearest hull face.
    pub fn snapped(object: &RigidObject, p: &Vector3<f64>) -> (FingerPlacement, f64) {
        let (face, q, dist) = object.hull.snap_to_face(p);
        (
            FingerPlacement {
                point: q,
                normal: -object.hull.faces[face].normal,
                face,
            },
            dist,
        )
    }
}

/// The contact parameters that are not geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParams {
    /// Gravity acceleration magnitude (m/s^2), acting along world -z.
    pub gravity: f64,
    /// Object-table friction coefficient.
    pub table_friction: f64,
    /// Finger-object friction coefficient.
    pub finger_friction: f64,
    /// Normal-force limit of every finger (N).
    pub max_normal_force: f64,
    /// Friction-cone edges.
    pub cone_edges: usize,
}

/// One analysed instant, at the start of its motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Instant {
    /// The primitive this instant belongs to.
    pub primitive: Primitive,
    /// Object frame to world.
    pub pose: Isometry3<f64>,
    /// What touches the table.
    pub support_kind: SupportKind,
    /// The hull vertices in contact with the table.
    pub support: Vec<usize>,
    /// World velocity of each support vertex's material point (m/s, horizontal; zero = sticking).
    pub velocities: Vec<Vector3<f64>>,
    /// Angle along the motion (rad) for tumbles, rolls and tilts, 0 otherwise.
    pub angle: f64,
    /// Faces that lay on the table between the motion's previous instant and this one (a roll
    /// analyses only some of the faces it rolls over): no finger may sit on them. Empty for every
    /// other primitive, whose instants include each face they touch the table with.
    pub swept: Vec<usize>,
}

/// Height (m) below which a finger point counts as touching or below the table.
pub const TABLE_CLEARANCE: f64 = 1e-9;

impl Instant {
    /// The contact scene of this instant (object frame, `docs/design.md` section 5).
    pub fn scene(
        &self,
        object: &RigidObject,
        fingers: &[FingerPlacement],
        params: &ContactParams,
    ) -> Result<Scene> {
        let inv = self.pose.rotation.inverse();
        let up = inv * Vector3::z();
        let environment: Vec<ContactInput> = self
            .support
            .iter()
            .zip(&self.velocities)
            .map(|(&v, vel)| {
                let vo = inv * vel;
                ContactInput {
                    point: object.hull.vertices[v].into(),
                    normal: up.into(),
                    friction: params.table_friction,
                    velocity: (vo.norm() > 0.0).then(|| vo.into()),
                    max_normal_force: None,
                }
            })
            .collect();
        let fingers: Vec<ContactInput> = fingers
            .iter()
            .map(|f| ContactInput {
                point: f.point.into(),
                normal: f.normal.into(),
                friction: params.finger_friction,
                velocity: None,
                max_normal_force: Some(params.max_normal_force),
            })
            .collect();
        let m = &object.mass;
        let inertia = [0, 1, 2].map(|r| [0, 1, 2].map(|c| m.inertia[(r, c)]));
        let g = inv * Vector3::new(0.0, 0.0, -params.gravity);
        Scene::new(
            m.mass,
            inertia,
            g.into(),
            None,
            params.cone_edges,
            &environment,
            &fingers,
        )
    }

    /// Check the finger rules: no finger on a face touching the table, none at or below the table.
    pub fn check_fingers(&self, object: &RigidObject, fingers: &[FingerPlacement]) -> Result<()> {
        for (i, f) in fingers.iter().enumerate() {
            if self.swept.contains(&f.face) {
                return Err(Error::invalid(
                    format!("fingers[{i}]"),
                    format!("sits on face {} which the roll lays on the table", f.face),
                ));
            }
            if self.support_kind == SupportKind::Face {
                let on_support = object.hull.faces[f.face]
                    .support
                    .iter()
                    .all(|v| self.support.contains(v));
                if on_support {
                    return Err(Error::invalid(
                        format!("fingers[{i}]"),
                        format!("sits on face {} which touches the table", f.face),
                    ));
                }
            }
            let z = to_world(&self.pose, &f.point).z;
            if z <= TABLE_CLEARANCE * object.radius().max(1.0) {
                return Err(Error::invalid(
                    format!("fingers[{i}]"),
                    format!("is at height {z:.6} m: at or below the table"),
                ));
            }
        }
        Ok(())
    }
}
