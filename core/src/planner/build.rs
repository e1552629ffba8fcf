//! Turning a search result into a plan file and a DOT graph.

use petgraph::dot::{Config, Dot};
use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::EdgeRef;

use super::assign::{Alternatives, PlannedMotion, PlannedPath};
use super::search::SearchResult;
use super::task::Task;
use crate::execution::{Admissible, InstantCache, StepOptions, choose_modes};
use crate::io::SceneSpec;
use crate::modes::Analyzer;
use crate::plan::{
    AnalysisRecord, MotionParams, NoPlanRecord, Plan, PlanStatus, Step, StepList, Totals,
    clean_scene, mode_switches_between, motion_records,
};
use crate::states::FingerPlacement;

/// The plan of a planned path, with each step's execution record (`no_plan` with no steps when
/// there is none). With `choose` (the planner passes `task.executable_modes`), a step whose
/// assigned mode vector does not execute in the model gets an admissible one that does, where
/// there is one (see [`choose_modes`]), until `deadline` (the task's time limit) has passed; the
/// cost counts the switches of the vectors written. The plan's analysis records the task's
/// `executable_modes` either way. The model solves its instants with `instants` (a cache of the
/// task's stiffnesses: see [`InstantCache`]).
pub fn plan_of(
    task: &Task,
    path: Option<&PlannedPath>,
    expanded: usize,
    lp_solves: usize,
    deadline: Option<std::time::Instant>,
    choose: bool,
    instants: &InstantCache,
) -> crate::error::Result<Plan> {
    let motions: &[PlannedMotion] = path.map_or(&[], |p| &p.motions);
    // LPs the choice of modes spends finding the alternatives of screened instants.
    let completion = std::cell::Cell::new(0usize);
    let completion = &completion;
    let mut options = Vec::new();
    let mut before: Vec<FingerPlacement> = Vec::new();
    for (index, m) in motions.iter().enumerate() {
        let fingers: Vec<FingerPlacement> = m
            .fingers
            .indices()
            .map(|i| task.candidates[i].clone())
            .collect();
        let params = MotionParams::of(&m.motion, &task.object, &m.from, &before, &fingers)?;
        let records = motion_records(index, &params, &m.instants);
        before = fingers.clone();
        for (((inst, choice), admissible), record) in m
            .instants
            .iter()
            .zip(&m.choices)
            .zip(&m.admissible)
            .zip(records)
        {
            let raw = inst.scene(&task.object, &fingers, &task.params)?;
            let scene = clean_scene(SceneSpec::from(&raw));
            let admissible = match admissible {
                Alternatives::Known(all) => Admissible::Known(all.clone()),
                Alternatives::Screened(s) => Admissible::Lazy(Box::new(move || {
                    let analyzer = Analyzer::new(raw.clone());
                    let all = s.clone().complete(&analyzer, task.min_stability, None)?;
                    completion.set(completion.get() + all.lp_solves - s.lp_solves);
                    Ok(all.choices)
                })),
            };
            options.push(StepOptions {
                step: Step::record(
                    options.len(),
                    inst,
                    record,
                    &fingers,
                    scene,
                    Some(choice.clone()),
                    0,
                ),
                assigned: Some(choice.clone()),
                admissible,
            });
        }
    }
    // The switches of the assignment, which the path's cost counts.
    let assigned_switches: usize = options
        .windows(2)
        .map(|w| mode_switches_between(w[0].step.modes.as_deref(), w[1].step.modes.as_deref()))
        .sum();
    let (chosen, stopped) = choose_modes(
        &options,
        &task.object,
        instants,
        &task.limits,
        choose,
        deadline,
    )?;
    let mut steps = StepList::new();
    for (o, chosen) in options.into_iter().zip(chosen) {
        steps.push(o.step, chosen);
    }
    let (status, cost) = match path {
        Some(p) => (
            PlanStatus::Found,
            p.cost
                + task.mode_switch_cost * (steps.mode_switches() as f64 - assigned_switches as f64),
        ),
        None => (PlanStatus::NoPlan, 0.0),
    };
    let mut plan = steps.into_plan(
        &task.name,
        status,
        &task.object,
        AnalysisRecord {
            cost_weights: task.weights,
            stiffness: task.stiffness,
            execution_limits: task.limits,
            executable_modes: task.executable_modes,
            ..AnalysisRecord::new(
                &task.params,
                task.min_stability,
                task.mode_switch_cost,
                task.relocation_cost,
            )
        },
        Totals {
            cost,
            expanded,
            lp_solves: lp_solves + completion.get(),
        },
    );
    plan.summary.modes_choice_stopped_at = stopped;
    Ok(plan)
}

/// The plan of a search result, with its cost lower bound (the modes chosen to execute when the
/// task says so).
pub fn build_plan(task: &Task, result: &SearchResult) -> crate::error::Result<Plan> {
    let instants = InstantCache::new(task.stiffness);
    build_plan_choosing(task, result, task.executable_modes, &instants)
}

/// [`build_plan`] with the choice of modes to execute on or off, the model's instants solved with
/// `instants` (of the task's stiffnesses).
pub(crate) fn build_plan_choosing(
    task: &Task,
    result: &SearchResult,
    choose: bool,
    instants: &InstantCache,
) -> crate::error::Result<Plan> {
    let mut plan = plan_of(
        task,
        result.found.as_ref().map(|f| &f.path),
        result.stats.expanded,
        result.stats.lp_solves,
        result.deadline,
        choose,
        instants,
    )?;
    if result.found.is_some() {
        plan.summary.cost_lower_bound = result.lower_bound.map(crate::numeric::tidy);
    } else if let Some(stop) = &result.stop {
        plan.summary.no_plan = Some(NoPlanRecord {
            reason: stop.kind(),
            detail: stop.detail(),
            closest: result.closest.clone(),
            diagnosis: result.diagnosis.as_ref().map(|d| d.message()),
        });
    }
    Ok(plan)
}

/// The explored contact-state graph in Graphviz DOT, written by `petgraph::dot`: checked states
/// (face, position, yaw, the number of motions constraining the fingers, the witness finger set) and
/// the motions between them; the plan's path in bold. Labels are escaped by petgraph; the task name,
/// the graph's label, by [`crate::io::dot_string`].
pub fn to_dot(task: &Task, result: &SearchResult) -> String {
    let n = result.nodes.len();
    let mut on_path = vec![false; n];
    let mut cur = result.found.as_ref().map(|f| f.goal);
    while let Some(i) = cur {
        on_path[i] = true;
        cur = result.nodes[i].parent;
    }
    let mut graph: DiGraph<String, String> = DiGraph::with_capacity(n, n);
    for node in &result.nodes {
        let s = &node.state;
        graph.add_node(if node.terminal {
            format!("goal\nmotion cost {:.3}", node.g)
        } else {
            let w = node
                .witness
                .as_ref()
                .map_or("-".to_string(), |w| format!("{:?}", w.0));
            format!(
                "face {} ({:.2}, {:.2}) yaw {:.0}\n{} motions, fingers {w}\ng {:.3}",
                s.face,
                s.pos[0],
                s.pos[1],
                s.yaw.to_degrees(),
                node.constraints.len(),
                node.g
            )
        });
    }
    for (i, node) in result.nodes.iter().enumerate() {
        if let (Some(p), Some(e)) = (node.parent, &node.edge) {
            graph.add_edge(
                NodeIndex::new(p),
                NodeIndex::new(i),
                e.motion.name().to_string(),
            );
        }
    }
    const BOLD: &str = "style=bold, color=blue";
    let bold = |b: bool| if b { BOLD } else { "" }.to_string();
    let body = format!(
        "{}",
        Dot::with_attr_getters(
            &graph,
            &[Config::GraphContentOnly],
            &|_, e| bold(on_path[e.source().index()] && on_path[e.target().index()]),
            &|_, (i, _)| if on_path[i.index()] {
                format!("shape=box, fontsize=10, {BOLD}")
            } else {
                "shape=box, fontsize=10".to_string()
            },
        )
    );
    let name = crate::io::dot_string(&task.name);
    format!("digraph search {{\n    label = \"{name}\"\n{body}}}\n")
}
