//! The planner: lazy A* over object contact states with finger sets as a second level (see
//! `search`), the reference exhaustive planner and plan building.

mod assign;
mod batch;
mod build;
mod cheapest;
mod diagnosis;
mod dominance;
mod edge;
mod exhaustive;
mod face_graph;
mod heuristic;
mod lattice;
mod rejection;
mod replan;
mod rings;
mod search;
mod stop;
mod task;

pub use assign::{Alternatives, PlannedMotion, PlannedPath, mode_switches};
pub use batch::{BatchItem, MAX_BATCH_TASKS, Shard, plan_batch, stem, task_files};
pub use build::{build_plan, to_dot};
pub use diagnosis::{Diagnosis, Limitation};
pub use edge::EdgeRecord;
pub use exhaustive::{EXHAUSTIVE_MAX_EXPANSIONS, ExhaustiveResult, plan_exhaustive, plan_switches};
pub use face_graph::{FaceGraph, Tumble};
pub use heuristic::Heuristic;
pub use lattice::{FreeBound, KEY_RESOLUTION, Lattice, MotionEdge, ObjectState, wrap};
pub use rejection::{Rejection, SearchStats};
pub use replan::{DEFAULT_ROUNDS as DEFAULT_EXECUTION_ROUNDS, MAX_ROUNDS as MAX_EXECUTION_ROUNDS};
pub use rings::{roll_step, roll_substeps};
pub use search::{
    ASSIGN_SETS, Found, IMPROVE_EXPANSIONS, MAX_EDGES, Node, Search, SearchResult, WEIGHT,
    WEIGHTED_AFTER,
};
pub use stop::{Budget, StopKind, StopReason};
pub use task::{Goal, MAX_EXPANSIONS, MAX_SET_CHECKS, MAX_TIME_LIMIT, Primitives, Task};

/// Plan a task: returns the plan (status `no_plan` when the search gave up; a found plan with each
/// step's execution record) and the search result. With `task.executable_modes` the search is
/// re-run while steps do not execute, with those motions' finger sets refused (see
/// `planner.execution_rounds`).
pub fn plan(
    task: &Task,
    progress: &mut dyn FnMut(usize),
) -> crate::error::Result<(crate::plan::Plan, SearchResult)> {
    let clock = std::time::Instant::now();
    let (mut plan, result) = replan::plan_rounds(task, progress)?;
    // The time includes writing the plan and its execution records.
    plan.took(clock);
    Ok((plan, result))
}
