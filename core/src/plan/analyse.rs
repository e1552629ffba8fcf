//! Run the mode engine on every instant of an expanded script and assemble the plan.

use std::time::Instant as Clock;

use super::model::{AnalysisRecord, Plan, PlanStatus, Step, StepList, Totals, clean_scene};
use super::script::{Expansion, Script};
use crate::error::Result;
use crate::execution::{Admissible, InstantCache, StepOptions, choose_modes};
use crate::geometry::RigidObject;
use crate::io::SceneSpec;
use crate::modes::{
    Analyzer, Combination, Determination, DetermineOptions, ModeChoice, meets_stability,
};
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
    let results = results.into_iter().collect::<Result<Vec<_>>>()?;
    let best_of = |d: &Determination| d.best().and_then(Combination::choice);
    let assigned: Vec<Option<ModeChoice>> = results.iter().map(|(_, d)| best_of(d)).collect();
    // LPs the choice of modes spends completing pruned determinations.
    let completion = std::cell::Cell::new(0usize);
    let completion = &completion;
    let mut options = Vec::with_capacity(items.len());
    let mut lp_solves = 0;
    let mut all_ok = true;
    for (k, (e, (scene, d))) in items.iter().zip(&results).enumerate() {
        lp_solves += d.lp_solves;
        let best = assigned[k].as_ref();
        let admits = |c: &ModeChoice| meets_stability(c.stability, script.min_stability);
        all_ok &= best.is_some_and(admits);
        // Only a step that reaches the required stability is re-chosen, among those that do too
        // (the determination prunes vectors that cannot beat the best: completed when needed).
        let admissible = match best {
            Some(b) if admits(b) => Admissible::Lazy(Box::new(move || {
                let analyzer = Analyzer::new(scene.to_scene()?);
                let all = analyzer.complete(d.clone(), &DetermineOptions::default())?;
                completion.set(completion.get() + all.lp_solves - d.lp_solves);
                Ok(all
                    .combinations
                    .iter()
                    .filter_map(Combination::choice)
                    .filter(|c| admits(c))
                    .collect())
            })),
            _ => Admissible::Known(Vec::new()),
        };
        options.push(StepOptions {
            step: Step::record(
                k,
                &e.instant,
                e.record.clone(),
                &e.fingers,
                scene.clone(),
                best.cloned(),
                0,
            ),
            assigned: best.cloned(),
            admissible,
        });
    }
    let (chosen, _) = choose_modes(
        &options,
        &script.object,
        &InstantCache::new(script.stiffness),
        &script.limits,
        script.executable_modes,
        None,
    )?;
    lp_solves += completion.get();
    let mut steps = StepList::new();
    for (o, chosen) in options.into_iter().zip(chosen) {
        steps.push(o.step, chosen);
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
            execution_limits: script.limits,
            executable_modes: script.executable_modes,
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
    plan.took(clock);
    Ok(plan)
}
