//! A mode vector chosen for an instant, with its commanded forces and the stability they certify:
//! the one record the engine, the placer, plans and reports share.

use serde::Serialize;

use super::mode::Mode;

/// A mode vector with the commanded normal forces and the stability value it reaches.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeChoice {
    /// One mode per finger, in scene order.
    pub modes: Vec<Mode>,
    /// Commanded normal force per finger (N; `None` for position fingers). Written as
    /// `commanded_normal_forces` in reports.
    #[serde(rename = "commanded_normal_forces")]
    pub forces: Vec<Option<f64>>,
    /// Stability value `z` (radius of the disturbance ball resisted, R-norm: N, with moments scaled
    /// by `sqrt(M J^-1)`).
    pub stability: f64,
}
