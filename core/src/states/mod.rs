//! Contact states of an object on the table and the motion primitives between them (`docs/design.md`
//! section 3): face rest, slide, rotate, tumble, pivot stance and pivot.
//!
//! World frame: table plane `z = 0`, up `+z`, gravity `(0, 0, -g)`. Object frame: origin at the centre
//! of mass. Velocities are those of a unit-rate motion (1 m/s or 1 rad/s); only their directions
//! matter to the mechanics.

mod candidates;
mod cost;
mod instant;
mod motion;
mod pose;
mod primitives;
mod reach;

pub use candidates::{SPACING_DIVISOR, finger_candidates};
pub use cost::{CostWeights, MAX_COST_WEIGHT, MIN_COST_WEIGHT};
pub use instant::{
    ContactParams, FingerPlacement, Instant, Primitive, SupportKind, TABLE_CLEARANCE,
};
pub use motion::{EdgeRef, Motion, MotionOutcome};
pub use pose::{face_down_rotation, face_rest_pose, face_rest_yaw, rotate_about, to_world};
pub(crate) use primitives::Sampling;
pub use primitives::{Placement, Stance, pivot, roll, rotate, slide, tilt_down, tilt_up, tumble};
pub use reach::{DEFAULT_WORKSPACE, table_reach};
