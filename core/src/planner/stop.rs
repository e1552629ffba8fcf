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

    /// The reason without its kind, as the plan file's `detail`.
    pub fn detail(&self) -> String {
        match self {
            StopReason::Infeasible(why) => why.clone(),
            StopReason::Budget(b) => b.to_string(),
        }
    }
}

impl std::fmt::Display for Budget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Budget::Expansions(n) => write!(
                f,
                "the expansion limit (planner.max_expansions = {n}) was reached"
            ),
            Budget::Motions(n) => write!(f, "the search stored {n} motions, its memory bound"),
            Budget::SetChecks => write!(f, "the work limit (planner.max_set_checks) was reached"),
            Budget::Time(s) => write!(f, "the time limit (planner.time_limit_s = {s}) was reached"),
        }
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = match self.kind() {
            StopKind::Infeasible => "infeasible",
            StopKind::Budget => "budget",
        };
        write!(f, "{kind}: {}", self.detail())
    }
}
