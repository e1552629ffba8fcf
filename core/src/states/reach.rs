//! The table's reach: where the centre of mass may go.

use crate::geometry::RigidObject;

/// Least half-width (m) of the square the centre of mass must stay in: `|x|, |y| <= reach`.
pub const DEFAULT_WORKSPACE: f64 = 5.0;

/// The reach (m) for `object`: [`DEFAULT_WORKSPACE`], or 4 object radii when that is larger.
pub fn table_reach(object: &RigidObject) -> f64 {
    DEFAULT_WORKSPACE.max(4.0 * object.radius())
}
