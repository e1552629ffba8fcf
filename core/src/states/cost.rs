//! Per-primitive weights of the motion cost.

use serde::{Deserialize, Serialize};

use super::motion::Motion;
use crate::error::Result;

/// Smallest weight accepted: the planner's heuristic divides nothing by a weight, but a weight of 0
/// would make a primitive free and its motions endless.
pub const MIN_COST_WEIGHT: f64 = 1e-3;
/// Largest weight accepted.
pub const MAX_COST_WEIGHT: f64 = 1e3;

/// Multipliers of each primitive's motion cost (dimensionless): a motion costs its weight times
/// its metres slid (slides) or radians turned, rolled and tilted (rotations, tumbles, pivots).
/// All 1 by default; e.g. `tumble = 0.5` prefers rolling a cylinder to sliding it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CostWeights {
    /// Weight of a slide's metres.
    pub slide: f64,
    /// Weight of a rotation's radians.
    pub rotate: f64,
    /// Weight of a tumble's (and a roll's) radians.
    pub tumble: f64,
    /// Weight of a pivot's radians (the turn and both tilts; a lowering too).
    pub pivot: f64,
}

impl Default for CostWeights {
    fn default() -> Self {
        CostWeights {
            slide: 1.0,
            rotate: 1.0,
            tumble: 1.0,
            pivot: 1.0,
        }
    }
}

impl CostWeights {
    /// All weights 1.
    pub fn is_default(&self) -> bool {
        *self == CostWeights::default()
    }

    /// The weight of `motion`'s primitive (1 for relocations and the rest, which cost no motion).
    pub fn of(&self, motion: &Motion) -> f64 {
        match motion {
            Motion::Slide { .. } => self.slide,
            Motion::Rotate { .. } => self.rotate,
            Motion::Tumble { .. } | Motion::Roll { .. } => self.tumble,
            Motion::Pivot { .. } | Motion::Lower { .. } => self.pivot,
            Motion::Relocate { .. } | Motion::Rest => 1.0,
        }
    }

    /// The weights checked: each finite and in `[MIN_COST_WEIGHT, MAX_COST_WEIGHT]`; `field` names
    /// the table in errors (`field.slide`, ...).
    pub fn validated(self, field: &str) -> Result<CostWeights> {
        for (name, w) in [
            ("slide", self.slide),
            ("rotate", self.rotate),
            ("tumble", self.tumble),
            ("pivot", self.pivot),
        ] {
            if !(w.is_finite() && (MIN_COST_WEIGHT..=MAX_COST_WEIGHT).contains(&w)) {
                return Err(crate::error::Error::invalid(
                    format!("{field}.{name}"),
                    if w.is_finite() && w < MIN_COST_WEIGHT {
                        format!(
                            "must be in [{MIN_COST_WEIGHT}, {MAX_COST_WEIGHT}] (got {w}): a \
                             weight near 0 or below would make the motion (nearly) free"
                        )
                    } else {
                        format!(
                            "must be a number in [{MIN_COST_WEIGHT}, {MAX_COST_WEIGHT}] (got {w})"
                        )
                    },
                ));
            }
        }
        Ok(self)
    }
}
