//! The `execution` record of a plan step: what the compliant execution model (`crate::execution`)
//! says about executing it, stored in the plan file beside the step's stability.

use serde::{Deserialize, Serialize};

use crate::numeric::tidy;

/// Which contact a realised force acts at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactKind {
    /// A contact of the object with the table.
    Table,
    /// A finger.
    Finger,
}

impl ContactKind {
    /// `table` or `finger`, as in the file.
    pub fn name(self) -> &'static str {
        match self {
            ContactKind::Table => "table",
            ContactKind::Finger => "finger",
        }
    }
}

/// The force the model realises at one contact (N, the step's scene frame: the object frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RealisedForce {
    /// `table` or `finger`.
    pub kind: ContactKind,
    /// Index among the step's table contacts or fingers (the order of its scene; table contacts
    /// past the scene's are the other hull vertices touching the table, in vertex order).
    pub index: usize,
    /// Normal force (N).
    pub normal: f64,
    /// Magnitude of the tangential force (N).
    pub tangential: f64,
    /// Friction use `|T| / (mu N)` (at most [`MAX_USE`]; 0 without tangential force).
    pub friction_use: f64,
}

/// The largest friction use reported: a tangential force on a contact without load.
pub const MAX_USE: f64 = 1e6;

/// The execution record of one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExecutionRecord {
    /// Whether the model says it executes (`null`: the step has no admissible modes).
    pub executes: Option<bool>,
    /// Every rule it breaks, one line each (the step does not execute).
    pub problems: Vec<String>,
    /// Margins it does not keep, one line each (it executes, close to a limit).
    pub warnings: Vec<String>,
    /// Realised forces, table contacts first (empty when the object is not held).
    pub forces: Vec<RealisedForce>,
    /// Largest friction use of the contacts planned to stick (at most [`MAX_USE`]; `null` when the
    /// model has no split for the step).
    pub stick_use: Option<f64>,
    /// Deviation of the centre of mass from the planned pose (m; `null` without a split).
    pub deviation_m: Option<f64>,
    /// Deviation of the orientation from the planned one (deg; `null` without a split).
    pub deviation_deg: Option<f64>,
}

impl ExecutionRecord {
    /// A step without admissible modes: nothing to execute.
    pub fn no_modes() -> ExecutionRecord {
        ExecutionRecord {
            executes: None,
            problems: vec!["no admissible mode vector".into()],
            warnings: Vec::new(),
            forces: Vec::new(),
            stick_use: None,
            deviation_m: None,
            deviation_deg: None,
        }
    }

    /// A step whose model the solver could not answer (`status`: what it said).
    pub fn unsolved(status: &str) -> ExecutionRecord {
        ExecutionRecord {
            executes: Some(false),
            problems: vec![format!(
                "the execution model could not be solved ({status})"
            )],
            ..ExecutionRecord::no_modes()
        }
    }

    /// The record with its numbers rounded to 1e-9 (as the plan file's other numbers), so that
    /// solver noise below that does not reach the file.
    pub fn tidied(mut self) -> ExecutionRecord {
        for f in &mut self.forces {
            f.normal = tidy(f.normal);
            f.tangential = tidy(f.tangential);
            f.friction_use = tidy(f.friction_use);
        }
        self.stick_use = self.stick_use.map(tidy);
        self.deviation_m = self.deviation_m.map(tidy);
        self.deviation_deg = self.deviation_deg.map(tidy);
        self
    }

    /// The verdict as a table shows it: `yes`, `NO`, or `-` (no modes, or no record).
    pub fn verdict(record: Option<&ExecutionRecord>) -> &'static str {
        match record.and_then(|r| r.executes) {
            Some(true) => "yes",
            Some(false) => "NO",
            None => "-",
        }
    }
}
