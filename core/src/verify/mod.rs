//! Checking a plan file (`graspless verify`): re-derive and re-check every claim of a plan.
//!
//! The object is rebuilt from the plan's own vertices and faces; the motions are re-applied from the
//! first pose with the recorded parameters, so every pose, support and contact velocity is compared
//! with what the motion really does; the scenes are compared with the poses; the mode engine
//! re-evaluates every step's modes and commanded forces; the counts and the cost are recomputed;
//! the execution model is re-run and each step's `execution` record compared with it (a step that
//! does not execute in the model is not a problem of the plan file: its record says so).
//! Each problem is one line naming the step (or `plan`/`summary`) and the field.
//!
//! Files: `structure` (what every reader of a plan file needs, shared with `show`), `motions`
//! (the motions re-applied), `steps` (scenes, fingers, modes), `summary` (counts and cost),
//! `execution` (the execution records), `task`
//! (the plan against its task), `compare` (the tolerances), `regression` (a re-planned task against
//! its expected plan).

mod compare;
mod execution;
mod motions;
mod regression;
mod steps;
mod structure;
mod summary;
mod task;

pub use regression::{Verdict, check_against, compare_plans, reaches_goal};
pub use structure::{check_structure, load_plan, plan_object};
pub use task::{task_problems, task_verification, verify_with_task};

use crate::plan::{ExecutionRecord, Plan, PlanStatus};

/// One problem of a plan as a record: the part it concerns (`plan`, `summary`, `steps[3]`) and the
/// message; displayed as the line `verify` prints (`step 3: ...`, `plan: ...`).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Problem {
    /// Where: `steps[i]` for a step (the task's start and goal are checked on the first and last
    /// step), `plan` or `summary` otherwise.
    pub field: String,
    /// What is wrong, in words.
    pub message: String,
}

impl std::fmt::Display for Problem {
    /// One line: `step 3: ...` for field `steps[3]`, otherwise `field: ...` (`plan: ...`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let step = self
            .field
            .strip_prefix("steps[")
            .and_then(|r| r.strip_suffix(']'));
        match step {
            Some(i) => write!(f, "step {i}: {}", self.message),
            None => write!(f, "{}: {}", self.field, self.message),
        }
    }
}

/// A value of a plan in words: a number, or `none` (in messages comparing two values).
fn value_or_none(v: Option<f64>) -> String {
    v.map_or("none".to_string(), |x| x.to_string())
}

struct Problems(Vec<Problem>);

impl Problems {
    fn push(&mut self, field: String, msg: impl std::fmt::Display) {
        self.0.push(Problem {
            field,
            message: msg.to_string(),
        });
    }
    fn step(&mut self, i: usize, msg: impl std::fmt::Display) {
        self.push(format!("steps[{i}]"), msg);
    }
    fn plan(&mut self, msg: impl std::fmt::Display) {
        self.push("plan".into(), msg);
    }
    fn summary(&mut self, msg: impl std::fmt::Display) {
        self.push("summary".into(), msg);
    }
}

/// Every problem found in `plan`, one line each (empty when it verifies): [`plan_problems`] as
/// text.
pub fn verify_plan(plan: &Plan) -> Vec<String> {
    plan_problems(plan).iter().map(Problem::to_string).collect()
}

/// Every problem found in `plan` as records (empty when it verifies): [`verification`]'s.
pub fn plan_problems(plan: &Plan) -> Vec<Problem> {
    verification(plan).problems
}

/// What `verify` finds in a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Verification {
    /// Every problem (empty when the plan verifies).
    pub problems: Vec<Problem>,
    /// The execution model's records of the steps, re-run on the plan (`None` when the plan's
    /// structure or steps did not allow it).
    pub execution: Option<Vec<ExecutionRecord>>,
}

impl Verification {
    /// The steps that do not execute in the re-run model (or have no admissible modes).
    pub fn not_executing(&self) -> Option<Vec<usize>> {
        self.execution.as_ref().map(|records| {
            records
                .iter()
                .enumerate()
                .filter(|(_, r)| r.executes != Some(true))
                .map(|(i, _)| i)
                .collect()
        })
    }
}

/// Every problem found in `plan`, and the execution model re-run on it. A plan whose structure is
/// broken (see [`check_structure`]) gets that one problem and no further checks.
pub fn verification(plan: &Plan) -> Verification {
    let mut p = Problems(Vec::new());
    let broken = |p: Problems| Verification {
        problems: p.0,
        execution: None,
    };
    let object = match check_structure(plan) {
        Ok(o) => o,
        Err(e) => {
            p.plan(e);
            return broken(p);
        }
    };
    if plan.status == PlanStatus::NoPlan {
        let first = plan.steps.iter().position(|s| s.stability.is_none());
        let min = plan.analysis.min_stability;
        let below = plan.steps.iter().position(|s| {
            s.stability
                .is_some_and(|z| !crate::modes::meets_stability(z, min))
        });
        p.plan(match (first, below) {
            (Some(i), _) => format!(
                "status is no_plan: step {i} has no admissible mode vector; a failed plan never verifies"
            ),
            (None, Some(i)) => format!(
                "status is no_plan: step {i} is below the required stability {min}; a failed plan \
                 never verifies"
            ),
            (None, None) => "status is no_plan: a failed plan never verifies".to_string(),
        });
    }
    if plan.steps.is_empty() {
        p.plan("the plan has no steps");
        return broken(p);
    }
    let sequence_ok = motions::check_sequence(plan, &mut p);
    let motion_cost = if sequence_ok {
        motions::check_motions(plan, &object, &mut p)
    } else {
        None
    };
    let (switches, relocations, min_z) = steps::check_steps(plan, &object, &mut p);
    summary::check_summary(plan, &mut p, motion_cost, switches, relocations, min_z);
    let execution = execution::check_execution(plan, &mut p);
    Verification {
        problems: p.0,
        execution,
    }
}
