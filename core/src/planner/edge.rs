//! A motion of the search, as the search and the no-plan diagnosis both see it.

use crate::placement::MotionId;
use crate::states::Motion;

/// A motion of the search with its object-frame identity. Its instants are not kept (they are
/// recomputed from the parent state when a plan is built), so that an edge costs a few dozen bytes.
#[derive(Debug, Clone)]
pub struct EdgeRecord {
    /// The motion.
    pub motion: Motion,
    /// Its object-frame motion in the placement module.
    pub motion_id: MotionId,
    /// Motion cost.
    pub motion_cost: f64,
    /// Other cost (relocation).
    pub extra_cost: f64,
}
