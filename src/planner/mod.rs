//! The planner: A* over contact states with the mode engine on every edge (see `search`).

mod build;
mod search;
mod task;
mod verify;

pub use build::{build_plan, to_dot};
pub use search::{Choice, Node, Search, SearchResult, SearchStats, State, Transition};
pub use task::{DEFAULT_WORKSPACE, Goal, Primitives, Task};
pub use verify::verify_plan;

/// Plan a task: returns the plan (status `no_plan` when the search gave up) and the search result.
pub fn plan(
    task: &Task,
    progress: &mut dyn FnMut(usize),
) -> crate::error::Result<(crate::plan::Plan, SearchResult)> {
    let clock = std::time::Instant::now();
    let result = Search::new(task).run(progress)?;
    let plan = build_plan(task, &result, clock.elapsed().as_secs_f64())?;
    Ok((plan, result))
}
