//! The tolerances a plan's numbers are compared with, and the small readings of a step that the
//! checks share (its pose, the face it rests on).

use nalgebra::{Isometry3, Vector3};

use crate::geometry::RigidObject;
use crate::plan::{MotionParams, Step};

/// Geometric tolerance (m, and for unit vectors and rotation angles in rad).
pub(super) const GEOMETRY_TOLERANCE: f64 = 1e-6;
/// Relative tolerance on re-computed stabilities, forces and costs.
pub(super) const VALUE_TOLERANCE: f64 = 1e-6;

pub(super) fn close_v(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    (a - b).norm() <= GEOMETRY_TOLERANCE * (1.0 + b.norm())
}

pub(super) fn close3(a: &[f64; 3], b: &Vector3<f64>) -> bool {
    close_v(&Vector3::from(*a), b)
}

/// `a` and `b` equal to a relative [`VALUE_TOLERANCE`], and within `VALUE_TOLERANCE` of 1 for
/// dimensionless values near zero (frictions, costs).
pub(super) fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= VALUE_TOLERANCE * (1.0 + a.abs().max(b.abs()))
}

/// `a` and `b` equal to a relative [`VALUE_TOLERANCE`] of `scale`, a size in their own units (a
/// mass, an inertia's largest entry, a force scale): the same verdict in any units.
pub(super) fn close_at(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= VALUE_TOLERANCE * a.abs().max(b.abs()).max(scale)
}

/// Two parameter records equal up to the geometric tolerance in every number.
pub(super) fn same_params(a: &MotionParams, b: &MotionParams) -> bool {
    match (serde_json::to_value(a), serde_json::to_value(b)) {
        (Ok(x), Ok(y)) => same_json(&x, &y),
        _ => false,
    }
}

fn same_json(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => match (x.as_f64(), y.as_f64()) {
            (Some(x), Some(y)) => {
                (x - y).abs() <= GEOMETRY_TOLERANCE * (1.0 + x.abs().max(y.abs()))
            }
            _ => x == y,
        },
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same_json(a, b))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| same_json(v, w)))
        }
        _ => a == b,
    }
}

/// Two lists of points equal up to the geometric tolerance.
pub(super) fn same_points(a: &[[f64; 3]], b: &[[f64; 3]]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| close3(x, &Vector3::from(*y)))
}

pub(super) fn pose(step: &Step) -> Isometry3<f64> {
    step.pose.isometry()
}

/// The face the object rests on in `pose` (its outward normal pointing down), if any.
pub(super) fn resting_face(object: &RigidObject, pose: &Isometry3<f64>) -> Option<usize> {
    object
        .hull
        .faces
        .iter()
        .position(|f| (pose.rotation * f.normal).z < -1.0 + GEOMETRY_TOLERANCE)
}
