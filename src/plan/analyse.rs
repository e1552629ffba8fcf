//! Run the mode engine on every instant of an expanded script and assemble the plan.

use std::time::Instant as Clock;

use super::model::{PLAN_FORMAT, Plan, PlanObject, PlanStatus, Step, Summary, clean_scene};
use super::script::{Expansion, Script};
use crate::error::Result;
use crate::geometry::RigidObject;
use crate::io::SceneSpec;
use crate::modes::{Analyzer, Determination, DetermineOptions, Mode};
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
/// depend on the thread count) and write the plan.
pub fn analyse(script: &Script, expansion: &Expansion) -> Result<Plan> {
    let clock = Clock::now();
    let items = &expansion.instants;
    let results: Vec<Result<(SceneSpec, Determination)>> =
        crate::parallel::map_in_order(items, crate::parallel::available_threads(), |e| {
            analyse_instant(&script.object, &e.fingers, &e.instant, &script.params)
        });
    let mut steps = Vec::with_capacity(items.len());
    let mut previous: Option<Vec<Mode>> = None;
    let (mut switches, mut lp_solves) = (0, 0);
    let mut min_stability: Option<f64> = Some(f64::INFINITY);
    let mut all_ok = true;
    for (index, (e, r)) in items.iter().zip(results).enumerate() {
        let (scene, d) = r?;
        lp_solves += d.lp_solves;
        let best = d
            .best()
            .and_then(|c| Some((c.modes.clone(), c.forces.clone()?, c.stability?)));
        let step_switches = match (&previous, &best) {
            (Some(p), Some((m, _, _))) if p.len() == m.len() => {
                p.iter().zip(m).filter(|(a, b)| a != b).count()
            }
            _ => 0,
        };
        switches += step_switches;
        match &best {
            Some((_, _, z)) => {
                min_stability = min_stability.map(|m| m.min(*z));
                all_ok &= *z > 0.0 && *z >= script.min_stability;
            }
            None => {
                min_stability = None;
                all_ok = false;
            }
        }
        previous = best.as_ref().map(|b| b.0.clone());
        steps.push(Step::record(
            index,
            &e.instant,
            &e.fingers,
            scene,
            best,
            step_switches,
        ));
    }
    let cost = expansion.motion_cost
        + script.mode_switch_cost * switches as f64
        + script.relocation_cost * expansion.relocations as f64;
    Ok(Plan {
        format: PLAN_FORMAT.to_string(),
        task: script.name.clone(),
        status: if all_ok {
            PlanStatus::Found
        } else {
            PlanStatus::NoPlan
        },
        object: PlanObject::from(&script.object),
        summary: Summary {
            cost: crate::numeric::tidy(cost),
            steps: steps.len(),
            mode_switches: switches,
            relocations: expansion.relocations,
            min_stability: min_stability.filter(|m| m.is_finite()),
            expanded: 0,
            lp_solves,
            seconds: (clock.elapsed().as_secs_f64() * 1e3).round() / 1e3,
        },
        steps,
    })
}
