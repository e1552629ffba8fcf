//! Run the mode engine on every instant of an expanded script and assemble the plan.

use std::time::Instant as Clock;

use super::model::{AnalysisRecord, Plan, PlanStatus, StepList, Totals, clean_scene};
use super::script::{Expansion, Script};
use crate::error::Result;
use crate::geometry::RigidObject;
use crate::io::SceneSpec;
use crate::modes::{Analyzer, Determination, DetermineOptions};
use crate::states::{ContactParams, FingerPlacement, Instant};

/// The scene of one instant and the mode determination on it.
pub fn analyse_instant(
    object: &RigidObject,
    fingers: &[FingerPlacement],
    instant: &Instant,
    params: &ContactParams,
) -> Result<(SceneSpec, Determination)> {
    let scene = instant.scene(object, fingers, params)?;
    let spec = clean_scene(SceneSpec::from(&scene));
    // Analyse the scene exactly as written to the plan, so `graspless modes` reproduces it.
    let d = Analyzer::new(spec.to_scene()?).determine(&DetermineOptions::default())?;
    Ok((spec, d))
}

/// Analyse every instant of `expansion` (in parallel over the available cores; the result does not
/// depend on the thread count) and write the plan, with each step's execution record.
pub fn analyse(script: &Script, expansion: &Expansion) -> Result<Plan> {
    let clock = Clock::now();
    let items = &expansion.instants;
    let results: Vec<Result<(SceneSpec, Determination)>> =
        crate::parallel::map_in_order(items, crate::parallel::available_threads(), |e| {
            analyse_instant(&script.object, &e.fingers, &e.instant, &script.params)
        });
    let mut steps = StepList::new();
    let mut lp_solves = 0;
    let mut all_ok = true;
    for (e, r) in items.iter().zip(results) {
        let (scene, d) = r?;
        lp_solves += d.lp_solves;
        let best = d.best().and_then(crate::modes::Combination::choice);
        all_ok &= best
            .as_ref()
            .is_some_and(|b| crate::modes::meets_stability(b.stability, script.min_stability));
        steps.push(&e.instant, e.record.clone(), &e.fingers, scene, best);
    }
    let cost = expansion.motion_cost
        + script.mode_switch_cost * steps.mode_switches() as f64
        + script.relocation_cost * expansion.relocations as f64;
    let status = if all_ok {
        PlanStatus::Found
    } else {
        PlanStatus::NoPlan
    };
    let mut plan = steps.into_plan(
        &script.name,
        status,
        &script.object,
        AnalysisRecord {
            stiffness: script.stiffness,
            ..AnalysisRecord::new(
                &script.params,
                script.min_stability,
                script.mode_switch_cost,
                script.relocation_cost,
            )
        },
        Totals {
            cost,
            expanded: 0,
            lp_solves,
        },
    );
    crate::execution::record_execution(&mut plan)?;
    plan.took(clock);
    Ok(plan)
}
