//! The JSON report of `graspless modes --json` (`docs/design.md` section 5): one object per scene and line.

use serde::Serialize;

use crate::modes::{Combination, Determination, Mode, ModeChoice, Status};

/// One mode vector and what happened to it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CombinationReport {
    /// One mode per finger.
    pub modes: Vec<Mode>,
    /// `evaluated`, `pruned`, `excessive_internal_force` or `infeasible`.
    pub status: Status,
    /// Stability value when evaluated.
    pub stability: Option<f64>,
    /// Commanded normal forces when evaluated.
    pub commanded_normal_forces: Option<Vec<Option<f64>>>,
}

/// The report for one scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModesReport {
    /// The scene file as given on the command line.
    pub scene: String,
    /// Whether the chosen vector has a positive stability.
    pub stable: bool,
    /// The chosen vector, if any is admissible.
    pub best: Option<ModeChoice>,
    /// Every mode vector in enumeration order.
    pub combinations: Vec<CombinationReport>,
    /// Number of LPs solved.
    pub lp_solves: usize,
}

impl From<&Combination> for CombinationReport {
    fn from(c: &Combination) -> Self {
        CombinationReport {
            modes: c.modes.clone(),
            status: c.status(),
            stability: c.stability(),
            commanded_normal_forces: c.forces().map(<[_]>::to_vec),
        }
    }
}

impl ModesReport {
    /// Build the report of a determination.
    pub fn new(scene: impl Into<String>, d: &Determination) -> ModesReport {
        ModesReport {
            scene: scene.into(),
            stable: d.stable(),
            best: d.best().and_then(Combination::choice),
            combinations: d.combinations.iter().map(CombinationReport::from).collect(),
            lp_solves: d.lp_solves,
        }
    }
}
