//! Object poses on the table. World: table plane z = 0, up +z. A pose maps the object frame to the
//! world; its translation is the centre of mass.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::geometry::ConvexObject;

/// `R_f`: the smallest rotation turning the outward face normal `n` (object frame) to `(0, 0, -1)`;
/// half a turn about the object x axis when `n = (0, 0, 1)`.
pub fn face_down_rotation(n: &Vector3<f64>) -> UnitQuaternion<f64> {
    let down = -Vector3::z();
    UnitQuaternion::rotation_between(n, &down).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    })
}

/// The pose resting on `face` with yaw `yaw` (rad) and the centre of mass above table point `xy`:
/// rotation `Rz(yaw) R_f`, centre of mass at `(x, y, height of the face)`.
pub fn face_rest_pose(hull: &ConvexObject, face: usize, yaw: f64, xy: [f64; 2]) -> Isometry3<f64> {
    let f = &hull.faces[face];
    let r =
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * face_down_rotation(&f.normal);
    Isometry3::from_parts(Translation3::new(xy[0], xy[1], f.height), r)
}

/// The yaw (rad) of a rotation resting on `face`: the angle of `Rz` in `rotation = Rz R_f`.
pub fn face_rest_yaw(hull: &ConvexObject, rotation: &UnitQuaternion<f64>, face: usize) -> f64 {
    let rz = rotation * face_down_rotation(&hull.faces[face].normal).inverse();
    let x = rz * Vector3::x();
    x.y.atan2(x.x)
}

/// Rotation by `angle` (rad) about the world line through `point` along `axis`, applied after `pose`.
pub fn rotate_about(
    pose: &Isometry3<f64>,
    point: &Vector3<f64>,
    axis: &Unit<Vector3<f64>>,
    angle: f64,
) -> Isometry3<f64> {
    let r = UnitQuaternion::from_axis_angle(axis, angle);
    let about = Isometry3::from_parts(Translation3::from(*point), UnitQuaternion::identity())
        * Isometry3::from_parts(Translation3::identity(), r)
        * Isometry3::from_parts(Translation3::from(-*point), UnitQuaternion::identity());
    about * pose
}

/// World position of an object-frame point.
pub fn to_world(pose: &Isometry3<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    pose.transform_point(&(*p).into()).coords
}
