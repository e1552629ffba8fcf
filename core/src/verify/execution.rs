//! The steps' execution records against the execution model, re-run on the plan.

use super::Problems;
use super::compare::close_at;
use crate::execution::execute;
use crate::plan::{ExecutionRecord, PLAN_FORMAT, Plan};

/// Re-run the execution model (the plan's stiffnesses and limits, as the planner and `run`
/// do) and compare each step's stored record: the verdict, every problem and every warning exactly,
/// the forces, friction uses and deviations to the value tolerance of the step's force scale (or of
/// the object's size). A current-format plan must carry a record on every step; an older one has
/// none to compare. Since the model carries its state from step to step, one wrong record makes
/// the later ones differ too: the first difference is reported, and how many later steps differ.
/// Returns the model's records (`None` when it cannot be run).
pub(super) fn check_execution(plan: &Plan, p: &mut Problems) -> Option<Vec<ExecutionRecord>> {
    let model = match execute(
        plan,
        &plan.analysis.stiffness,
        &plan.analysis.execution_limits,
    ) {
        Ok(m) => m,
        Err(e) => {
            p.plan(format!("the execution model cannot be run: {e}"));
            return None;
        }
    };
    if plan.steps.iter().all(|s| s.execution.is_none()) {
        if plan.format == PLAN_FORMAT && !plan.steps.is_empty() {
            p.plan("no step has an execution record (`graspless plan` and `run` write them)");
        }
        return Some(model);
    }
    let size = plan
        .object
        .vertices
        .iter()
        .map(|v| v.iter().map(|c| c * c).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let mut first: Option<usize> = None;
    let mut later = 0;
    for (s, model) in plan.steps.iter().zip(&model) {
        let why = match &s.execution {
            None => Some("has no execution record".to_string()),
            Some(stored) => {
                let force_scale = s.scene.to_scene().map_or(1.0, |x| x.force_scale());
                difference(stored, model, force_scale, size)
                    .map(|w| format!("execution record: {w}"))
            }
        };
        match (why, first) {
            (Some(why), None) => {
                p.step(s.index, why);
                first = Some(s.index);
            }
            (Some(_), Some(_)) => later += 1,
            (None, _) => {}
        }
    }
    if let (Some(i), true) = (first, later > 0) {
        p.plan(format!(
            "the execution records of {later} later step{} differ from the model too (it carries \
             its state on from step {i})",
            if later == 1 { "" } else { "s" }
        ));
    }
    Some(model)
}

/// How `stored` differs from the model's `model`, if it does.
fn difference(
    stored: &ExecutionRecord,
    model: &ExecutionRecord,
    force_scale: f64,
    size: f64,
) -> Option<String> {
    let verdict = |r: &ExecutionRecord| match r.executes {
        Some(true) => "true",
        Some(false) => "false",
        None => "null (no admissible modes)",
    };
    if stored.executes != model.executes {
        return Some(format!(
            "executes is {}, the model says {}",
            verdict(stored),
            verdict(model)
        ));
    }
    for (name, a, b) in [
        ("problems", &stored.problems, &model.problems),
        ("warnings", &stored.warnings, &model.warnings),
    ] {
        if a != b {
            return Some(format!("{name} {a:?}, the model finds {b:?}"));
        }
    }
    if stored.forces.len() != model.forces.len() {
        return Some(format!(
            "{} forces, the model realises {}",
            stored.forces.len(),
            model.forces.len()
        ));
    }
    for (k, (a, b)) in stored.forces.iter().zip(&model.forces).enumerate() {
        if (a.kind, a.index) != (b.kind, b.index) {
            return Some(format!(
                "forces[{k}] is {} contact {}, the model's is {} contact {}",
                a.kind.name(),
                a.index,
                b.kind.name(),
                b.index
            ));
        }
        for (field, x, y, scale) in [
            ("normal", a.normal, b.normal, force_scale),
            ("tangential", a.tangential, b.tangential, force_scale),
            ("friction_use", a.friction_use, b.friction_use, 1.0),
        ] {
            if !close_at(x, y, scale) {
                return Some(format!(
                    "forces[{k}].{field} ({} contact {}) is {x}, the model gives {y}",
                    a.kind.name(),
                    a.index
                ));
            }
        }
    }
    for (name, a, b, scale) in [
        ("stick_use", stored.stick_use, model.stick_use, 1.0),
        ("deviation_m", stored.deviation_m, model.deviation_m, size),
        (
            "deviation_deg",
            stored.deviation_deg,
            model.deviation_deg,
            1.0,
        ),
    ] {
        let same = match (a, b) {
            (Some(a), Some(b)) => close_at(a, b, scale),
            (a, b) => a == b,
        };
        if !same {
            return Some(format!(
                "{name} is {}, the model gives {}",
                super::value_or_none(a),
                super::value_or_none(b)
            ));
        }
    }
    None
}
