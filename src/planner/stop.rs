//! Why a search stopped: proved impossible, or out of budget.

pub use crate::plan::StopKind;

/// A search budget that ran out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Budget {
    /// `planner.max_expansions` states were expanded.
    Expansions(usize),
    /// The motion store reached its memory bound (motions stored).
    Motions(usize),
    /// `planner.max_set_checks` (motion, finger set) pairs were decided.
    SetChecks,
    /// `planner.time_limit_s` (s) passed.
    Time(f64),
}

/// Why a search stopped without (or before finishing with) a plan.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// Proved: no plan exists for the lattice and the candidates (the proof in words).
    Infeasible(String),
    /// A budget ran out; raising it may find a plan.
    Budget(Budget),
}

impl StopReason {
    /// `infeasible` or `budget`.
    pub fn kind(&self) -> StopKind {
        match self {
            StopReason::Infeasible(_) => StopKind::Infeasible,
            StopReason::Budget(_) => StopKind::Budget,
        }
    }
}

impl StopReason {
    /// The reason without its kind, as the plan file's `detail`.
    pub fn detail(&self) -> String {
        let s = self.to_string();
        s.split_once(": ")
            .map_or(s.clone(), |(_, rest)| rest.to_string())
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StopReason::Infeasible(why) => write!(f, "infeasible: {why}"),
            StopReason::Budget(b) => match b {
                Budget::Expansions(n) => write!(
                    f,
                    "budget: the expansion limit (planner.max_expansions = {n}) was reached"
                ),
                Budget::Motions(n) => {
                    write!(f, "budget: the search stored {n} motions, its memory bound")
                }
                Budget::SetChecks => write!(
                    f,
                    "budget: the work limit (planner.max_set_checks) was reached"
                ),
                Budget::Time(s) => write!(
                    f,
                    "budget: the time limit (planner.time_limit_s = {s}) was reached"
                ),
            },
        }
    }
}
