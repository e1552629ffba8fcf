//! The key of an object-frame motion: two motions with equal keys have the same contact scenes and
//! the same finger rules at every instant, wherever they happen on the table and at whatever yaw.

use nalgebra::Vector3;

use crate::states::{Instant, SupportKind};

/// Resolution of the key's numbers (unit vectors, m, m/s).
const RESOLUTION: f64 = 1e-9;

/// The quantised object-frame data of a motion's instants: per instant the support kind and
/// vertices, the world up direction in the object frame (it fixes gravity and every finger's
/// height profile), the height of the centre of mass, and each support vertex's velocity in the
/// object frame. World position and yaw are not part of it.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MotionKey(Vec<i64>);

fn q(v: f64) -> i64 {
    (v / RESOLUTION).round() as i64
}

impl MotionKey {
    /// The key of a motion's instants.
    pub fn of(instants: &[Instant]) -> MotionKey {
        let mut k = Vec::new();
        for i in instants {
            let inv = i.pose.rotation.inverse();
            k.push(match i.support_kind {
                SupportKind::Face => 0,
                SupportKind::Edge => 1,
                SupportKind::Vertex => 2,
            });
            k.push(i.support.len() as i64);
            k.extend(i.support.iter().map(|&v| v as i64));
            let up = inv * Vector3::z();
            k.extend(up.iter().map(|c| q(*c)));
            k.push(q(i.pose.translation.vector.z));
            for v in &i.velocities {
                k.extend((inv * v).iter().map(|c| q(*c)));
            }
            k.push(i.swept.len() as i64);
            k.extend(i.swept.iter().map(|&f| f as i64));
        }
        MotionKey(k)
    }
}
