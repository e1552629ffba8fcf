//! Linear programming: a small problem type, the adapter to the solver (in scaled units, with
//! checked verdicts and retries), and a dense simplex for tiny systems and as the last fallback.

mod clarabel;
mod cone;
mod feasibility;
mod problem;

pub use clarabel::{CHECK_TOLERANCE, SolveLimits, solve, solve_cone, solve_with};
pub use cone::{ConeOutcome, ConeProgram, ConeRow};
pub(crate) use feasibility::{
    Basis, DenseProgram, DenseSystem, Failure, SmallLpResult, data_scale, solve_dense,
};
pub use problem::{LinearProgram, LpOutcome, Row};

use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

/// How the LPs of this process were answered (all threads), for stress reports: see [`stats`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LpStats {
    /// LPs given to Clarabel.
    pub solves: usize,
    /// Of these, those whose first attempt stopped short (or gave a verdict its check refuted).
    pub first_attempt_short: usize,
    /// Of these, those answered by a retry with other settings.
    pub answered_by_retry: usize,
    /// LPs on which every Clarabel attempt stopped short (an error to the caller, whose own
    /// fallbacks come next).
    pub solver_gave_up: usize,
    /// LPs given to the dense simplex fallback.
    pub dense_tried: usize,
    /// Of these, those it answered with a checked verdict.
    pub dense_answered: usize,
}

static COUNTS: [AtomicUsize; 6] = [const { AtomicUsize::new(0) }; 6];

pub(crate) enum Event {
    Solve,
    FirstShort,
    Retry,
    GaveUp,
    DenseTried,
    DenseAnswered,
}

pub(crate) fn count(event: Event) {
    COUNTS[event as usize].fetch_add(1, Relaxed);
}

/// The counts so far (since the process started).
pub fn stats() -> LpStats {
    let c = |i: usize| COUNTS[i].load(Relaxed);
    LpStats {
        solves: c(0),
        first_attempt_short: c(1),
        answered_by_retry: c(2),
        solver_gave_up: c(3),
        dense_tried: c(4),
        dense_answered: c(5),
    }
}
