//! The steps' execution records against the execution model, re-run on the plan.

use super::Problems;
use super::compare::close_at;
use crate::execution::{Limits, execute};
use crate::plan::{ExecutionRecord, PLAN_FORMAT, Plan};

/// Re-run the execution model (the plan's stiffnesses, the default limits, as the planner and `run`
/// do) and
/// compare each step's stored record: the verdict and every problem exactly, the forces, friction
/// uses and deviations to the value tolerance of the step's force scale (or of the object's size).
/// A current-format plan must carry a record on every step; an older one has none to compare.
pub(super) fn check_execution(plan: &Plan, p: &mut Problems) {
    if plan.steps.iter().all(|s| s.execution.is_none()) {
        if plan.format == PLAN_FORMAT && !plan.steps.is_empty() {
            p.plan("no step has an execution record (`graspless execute` computes them)");
        }
        return;
    }
    let model = match execute(plan, &plan.analysis.stiffness, &Limits::default()) {
        Ok(m) => m,
        Err(e) => {
            p.plan(format!("the execution model cannot be run: {e}"));
            return;
        }
    };
    let size = plan
        .object
        .vertices
        .iter()
        .map(|v| v.iter().map(|c| c * c).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    for (s, model) in plan.steps.iter().zip(&model) {
        let Some(stored) = &s.execution else {
            p.step(s.index, "has no execution record");
            continue;
        };
        let force_scale = s.scene.to_scene().map_or(1.0, |x| x.force_scale());
        if let Some(why) = difference(stored, model, force_scale, size) {
            p.step(s.index, format!("execution record: {why}"));
        }
    }
}

/// How `stored` differs from the model's `model`, if it does.
fn difference(
    stored: &ExecutionRecord,
    model: &ExecutionRecord,
    force_scale: f64,
    size: f64,
) -> Option<String> {
    let verdict = |r: &ExecutionRecord| ExecutionRecord::verdict(Some(r));
    if stored.executes != model.executes {
        return Some(format!(
            "executes is {}, the model says {}",
            verdict(stored),
            verdict(model)
        ));
    }
    if stored.problems != model.problems {
        return Some(format!(
            "problems {:?}, the model finds {:?}",
            stored.problems, model.problems
        ));
    }
    if stored.forces.len() != model.forces.len() {
        return Some(format!(
            "{} forces, the model realises {}",
            stored.forces.len(),
            model.forces.len()
        ));
    }
    for (a, b) in stored.forces.iter().zip(&model.forces) {
        let same = a.kind == b.kind
            && a.index == b.index
            && close_at(a.normal, b.normal, force_scale)
            && close_at(a.tangential, b.tangential, force_scale)
            && close_at(a.friction_use, b.friction_use, 1.0);
        if !same {
            return Some(format!(
                "{} contact {} carries {} N normal and {} N tangential, the model {} N and {} N",
                a.kind.name(),
                a.index,
                a.normal,
                a.tangential,
                b.normal,
                b.tangential
            ));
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
            return Some(format!("{name} is {a:?}, the model gives {b:?}"));
        }
    }
    None
}
