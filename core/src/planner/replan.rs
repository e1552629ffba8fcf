//! Plans whose steps execute: the search is re-run with the finger sets of the motions that do
//! not execute refused.
//!
//! The search certifies that balancing forces exist at every instant; the execution model
//! (`crate::execution`) says which split the stiffnesses select and whether the step executes.
//! The choice of modes (`crate::execution::choose_modes`) can only change a step's mode vector.
//! When steps still do not execute after it, the motions they belong to are *refused with their
//! finger set* (by the motion's object-frame key, so the same motion elsewhere on the table or at
//! another yaw is refused with that set too) and the search runs again on the same placer (every
//! verdict found so far is kept: a round costs expansions, the LPs of the sets it newly decides
//! and a pass of the model over its plan). It then finds
//! the cheapest plan that avoids the refused pairs: another finger set for the motion, a
//! relocation, or another route.
//!
//! Limits: at most the task's `execution_rounds` rounds ([`DEFAULT_ROUNDS`] unless set), ending
//! after [`STALLED_ROUNDS`] in a row that did not improve on the best plan so far, together
//! expanding at most as many states and deciding at most as many (motion, finger set) pairs
//! as the first search (at least [`MIN_ROUND_EXPANSIONS`] and [`MIN_ROUND_SET_CHECKS`]: counts, not
//! times, so the same task gives the same plan on any machine); none starts, and no round's plan
//! is written, once the task's time limit has passed. A later round's plan is judged with its
//! assigned vectors (one pass of the model); the rounds stop at the first whose every step
//! executes so. Otherwise the best of them (fewest failing steps, then lowest cost) is written
//! with the choice of modes and kept if it beats the first plan (fewer failing steps, or as many
//! and cheaper).
//!
//! What is stated with it: the plan's `cost_lower_bound` is the first round's (a bound of the
//! optimum of the lattice without refusals, which is what the guarantee speaks of), so
//! `[cost_lower_bound, cost]` still contains that optimum. `summary.execution_rounds` records how
//! many searches ran beyond the first.

use super::build::build_plan_choosing;
use super::search::{Search, SearchResult};
use super::stop::StopReason;
use super::task::Task;
use crate::error::Result;
use crate::execution::InstantCache;
use crate::plan::{Plan, Step};

/// Searches run after the first one to avoid steps that do not execute, unless the task says
/// otherwise (`planner.execution_rounds`).
pub const DEFAULT_ROUNDS: usize = 8;

/// The rounds stop when this many in a row found no plan better than the best so far, the first
/// search's included (fewer failing steps, or as many and cheaper): on the `plans/` tasks no round
/// after such a run ever improved on it, and each round costs a search and a pass of the model.
/// (Counting from the best later plan only, a first round no better than the first plan did not
/// count: `cone200_roll`, `rock30_two_faces_yaw` and four more ran one or two rounds more, every
/// plan the same.)
pub const STALLED_ROUNDS: usize = 3;

/// Most rounds a task may ask for.
pub const MAX_ROUNDS: usize = 16;

/// The rounds after the first together expand at most as many states as the first did, and at
/// least this many (a deterministic budget: the same task gives the same plan on any machine).
/// Half as many changes no plan of `plans/`, but left a fresh user's 16-sided cylinder rolled over
/// four faces with 3 steps that do not execute (its one round found no plan within 209
/// expansions; with 418 it finds one at the same cost with 1). Four times as many let that task
/// execute in every step, at 2.6 times the time of three pivot walks whose rounds mend nothing.
pub const MIN_ROUND_EXPANSIONS: usize = 200;

/// The rounds after the first together decide at most as many (motion, finger set) pairs as the
/// first did, and at least this many.
pub const MIN_ROUND_SET_CHECKS: usize = 100;

/// Whether the model says the step does not execute.
fn fails(step: &Step) -> bool {
    step.execution
        .as_ref()
        .is_some_and(|e| e.executes == Some(false))
}

/// Steps of `plan` that do not execute in the model.
fn failing(plan: &Plan) -> usize {
    plan.steps.iter().filter(|s| fails(s)).count()
}

/// Ban, in `search`, each motion of `result`'s plan that has a step of `plan` that does not
/// execute, with the finger set it was done with; the number of new bans.
fn ban_failing(search: &mut Search<'_>, plan: &Plan, result: &SearchResult) -> usize {
    let Some(found) = &result.found else {
        return 0;
    };
    let mut motions: Vec<usize> = plan
        .steps
        .iter()
        .filter(|s| fails(s))
        .map(|s| s.motion.index)
        .collect();
    motions.dedup();
    motions
        .into_iter()
        .filter_map(|i| found.path.motions.get(i))
        .filter(|m| search.ban(&m.instants, &m.fingers))
        .count()
}

/// Search `task` and write its plan; with `task.executable_modes`, re-search with the failing
/// motions' finger sets banned while steps do not execute (see the module docs). Returns the plan
/// kept and its search result; the plan's counters (expansions, LPs) are those of every round.
pub fn plan_rounds(task: &Task, progress: &mut dyn FnMut(usize)) -> Result<(Plan, SearchResult)> {
    let mut search = Search::new(task);
    let result = search.run(progress)?;
    // Every pass of the model shares the instants solved (see `InstantCache`).
    let instants = InstantCache::new(task.stiffness);
    let choose = task.executable_modes;
    let plan = build_plan_choosing(task, &result, choose, &instants)?;
    let (lower_bound, improvement_stopped) = (result.lower_bound, result.improvement_stopped);
    let mut expanded = result.stats.expanded;
    let mut lp_solves = result.stats.lp_solves;
    let mut best = (failing(&plan), plan, result);
    // The later rounds' plans are judged with their assigned vectors (one pass of the model;
    // the choice of modes, which tries the other vectors at every failing step, costs far more).
    // The best of them is written with the choice at the end, unless one executes as assigned.
    let mut best_later: Option<(usize, Plan, SearchResult)> = None;
    // The latest later plan when it is not the best of them: the next bans come from it.
    let mut latest_worse: Option<(Plan, SearchResult)> = None;
    let mut rounds = 0;
    let mut stalled = 0;
    let mut budget = expanded.max(MIN_ROUND_EXPANSIONS);
    let mut set_budget = search.sets_decided().max(MIN_ROUND_SET_CHECKS);
    let past = |r: &SearchResult| r.deadline.is_some_and(|d| std::time::Instant::now() >= d);
    while task.executable_modes
        && budget > 0
        && set_budget > 0
        && rounds < task.execution_rounds
        && stalled < STALLED_ROUNDS
        && best.0 > 0
        && !past(&best.2)
    {
        // Ban what failed in the latest plan.
        let (p, r) = match (&latest_worse, &best_later) {
            (Some((p, r)), _) | (None, Some((_, p, r))) => (p, r),
            (None, None) => (&best.1, &best.2),
        };
        if ban_failing(&mut search, p, r) == 0 {
            break;
        }
        rounds += 1;
        search.limit_work(budget, set_budget as u64);
        let decided = search.sets_decided();
        let mut result = search.run(progress)?;
        expanded += result.stats.expanded;
        lp_solves = result.stats.lp_solves;
        budget = budget.saturating_sub(result.stats.expanded);
        set_budget = set_budget.saturating_sub(search.sets_decided() - decided);
        if result.found.is_none() || past(&result) {
            break;
        }
        // A round that its share of the rounds' budget stopped is not a search that the task's
        // limits stopped: its plan stands, stated against the first search's bound.
        if matches!(result.stop, Some(StopReason::Budget(_))) {
            result.stop = None;
        }
        let plan = build_plan_choosing(task, &result, false, &instants)?;
        let f = failing(&plan);
        if f == 0 {
            // Every assigned vector executes: the choice would keep them all.
            best = (0, plan, result);
            best_later = None;
            break;
        }
        let best_of_later = best_later
            .as_ref()
            .is_none_or(|(g, q, _)| better(f, &plan, *g, q));
        // A round that beats neither the first plan nor an earlier round's is a stalled one.
        if best_of_later && better(f, &plan, best.0, &best.1) {
            stalled = 0;
        } else {
            stalled += 1;
        }
        if best_of_later {
            best_later = Some((f, plan, result));
            latest_worse = None;
        } else {
            latest_worse = Some((plan, result));
        }
    }
    if let Some((f, _, result)) = best_later
        && f <= best.0
        && !past(&result)
    {
        let plan = build_plan_choosing(task, &result, choose, &instants)?;
        let f = failing(&plan);
        if better(f, &plan, best.0, &best.1) {
            best = (f, plan, result);
        }
    }
    let (_, mut plan, mut result) = best;
    plan.summary.lp_solves += lp_solves - result.stats.lp_solves;
    result.stats.expanded = expanded;
    result.stats.lp_solves = lp_solves;
    plan.summary.expanded = expanded;
    // The first search's bound, in the result as in the plan (a later round's result has its own).
    if result.found.is_some() {
        result.lower_bound = lower_bound;
        result.improvement_stopped = improvement_stopped;
        plan.summary.cost_lower_bound = lower_bound.map(crate::numeric::tidy);
    }
    plan.summary.execution_rounds = (rounds > 0).then_some(rounds);
    Ok((plan, result))
}

/// Whether a plan with `f` failing steps is better than one with `g`: fewer, or as many and
/// cheaper.
fn better(f: usize, plan: &Plan, g: usize, other: &Plan) -> bool {
    f < g || (f == g && plan.summary.cost < other.summary.cost)
}
