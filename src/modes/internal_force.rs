//! The internal-force test (paper eq. 8), posed bounded.
//!
//! Position fingers and environment contacts only: `max sum k  s.t.  A k = 0, sum k <= 1, k >= 0`, where
//! the columns of `A` are the scaled unit cone-edge wrenches. The LP is homogeneous, so its optimum is
//! exactly 0 (internal force bounded) or 1 (a non-zero self-equilibrating combination exists, so the
//! internal force is unbounded). A computed optimum above [`EXCESS_THRESHOLD`] is called excessive.

use super::mode::Mode;
use crate::error::{Error, Result};
use crate::lp::{self, LinearProgram, LpOutcome, Row};
use crate::mechanics::Statics;

/// Optimum of the bounded eq. 8 above which internal force is called excessive (the exact optimum is
/// 0 or 1).
pub const EXCESS_THRESHOLD: f64 = 0.5;

/// True when the position fingers and the environment of `modes` allow unbounded internal force.
pub(crate) fn excessive_internal_force(statics: &Statics, modes: &[Mode]) -> Result<bool> {
    let mut lp = LinearProgram::default();
    let mut rows: [Row; 6] = Default::default();
    let mut sum: Row = Vec::new();
    let columns = statics.environment_columns.iter().chain(
        statics
            .fingers
            .iter()
            .zip(modes)
            .filter(|(_, m)| **m == Mode::Position)
            .flat_map(|(f, _)| f.columns.iter()),
    );
    for col in columns {
        let k = lp.add_variable(-1.0, true);
        sum.push((k, 1.0));
        for (r, row) in rows.iter_mut().enumerate() {
            if col[r] != 0.0 {
                row.push((k, col[r]));
            }
        }
    }
    if sum.is_empty() {
        return Ok(false);
    }
    for row in rows {
        lp.add_eq(row, 0.0);
    }
    lp.add_le(sum, 1.0);
    let task = format!(
        "internal-force LP for modes {}",
        super::mode::mode_string(modes)
    );
    match lp::solve(&lp, &task)? {
        LpOutcome::Optimal { objective, .. } => Ok(-objective > EXCESS_THRESHOLD),
        status => Err(Error::Solver {
            task,
            status: format!("{status:?} for a problem that is always feasible and bounded"),
        }),
    }
}
