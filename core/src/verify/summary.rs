//! The plan's summary against its steps: counts, the smallest stability and the cost.

use super::Problems;
use super::compare::*;
use crate::plan::{Plan, PlanStatus};

pub(super) fn check_summary(
    plan: &Plan,
    p: &mut Problems,
    motion_cost: Option<f64>,
    switches: usize,
    relocations: usize,
    min_z: Option<f64>,
) {
    let m = &plan.summary;
    let a = &plan.analysis;
    let mut bad = |msg: String| p.summary(msg);
    if m.steps != plan.steps.len() {
        bad(format!(
            "steps is {}, the plan has {}",
            m.steps,
            plan.steps.len()
        ));
    }
    if m.mode_switches != switches {
        bad(format!(
            "mode_switches is {}, the steps add up to {switches}",
            m.mode_switches
        ));
    }
    if m.relocations != relocations {
        bad(format!(
            "relocations is {}, the plan has {relocations}",
            m.relocations
        ));
    }
    match (m.min_stability, min_z) {
        (Some(a), Some(b)) if close(a, b) => {}
        (None, None) => {}
        (a, b) => bad(format!(
            "min_stability is {}, the steps give {}",
            super::value_or_none(a),
            super::value_or_none(b)
        )),
    }
    if let Some(c) = motion_cost {
        let cost =
            c + a.mode_switch_cost * switches as f64 + a.relocation_cost * relocations as f64;
        match m.cost {
            Some(got) if plan.status == PlanStatus::Found && !close(got, cost) => bad(format!(
                "cost is {got}, the motions, switches and relocations give {cost}"
            )),
            None if plan.status == PlanStatus::Found => bad(format!(
                "cost is null, the motions, switches and relocations give {cost}"
            )),
            _ => {}
        }
    }
    if let (Some(lb), Some(c)) = (m.cost_lower_bound, m.cost)
        && lb > c * (1.0 + VALUE_TOLERANCE) + 1e-9
    {
        bad(format!("cost_lower_bound {lb} is above the cost {c}"));
    }
    if let Some(r) = m.execution_rounds
        && !(1..=crate::planner::MAX_EXECUTION_ROUNDS).contains(&r)
    {
        bad(format!(
            "execution_rounds is {r}, a plan has 1 to {} (absent when there was none)",
            crate::planner::MAX_EXECUTION_ROUNDS
        ));
    }
    if m.execution_rounds.is_some() && !a.executable_modes {
        bad(
            "execution_rounds is set, but the modes were not chosen to execute \
             (analysis.executable_modes is false)"
                .to_string(),
        );
    }
}
