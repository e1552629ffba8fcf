//! The internal-force test (paper eq. 8), posed bounded.
//!
//! Position fingers and environment contacts only: `max sum k  s.t.  A k = 0, sum k <= 1, k >= 0`, where
//! the columns of `A` are the scaled unit cone-edge wrenches. The LP is homogeneous, so its optimum is
//! exactly 0 (internal force bounded) or 1 (a non-zero self-equilibrating combination exists, so the
//! internal force is unbounded). A computed optimum above [`EXCESS_THRESHOLD`] is called excessive.
//!
//! Most tests are settled without the LP solver by a checked certificate either way (see
//! `certificate`); the LP decides only when neither certificate is found.

use super::mode::Mode;
use crate::error::{Error, Result};
use nalgebra::Vector6;

use crate::lp::{self, DenseSystem, LinearProgram, LpOutcome, Row, SolveLimits};
use crate::mechanics::Statics;

/// Optimum of the bounded eq. 8 above which internal force is called excessive (the exact optimum is
/// 0 or 1).
pub const EXCESS_THRESHOLD: f64 = 0.5;

/// Residual below which a combination of unit edge wrenches counts as self-equilibrating, and the
/// margin a separating vector must keep (both in scaled wrench units).
const CERTIFICATE_TOLERANCE: f64 = 1e-9;

/// Try to settle eq. 8 with a checked certificate, without the LP solver: a combination `k >= 0`,
/// `sum k = 1`, `A k = 0` proves excessive internal force; a vector `y` with `y . a_c >= 1` for every
/// column (Farkas) proves there is none. `None` when neither is found.
fn certificate(columns: &[Vector6<f64>]) -> Option<bool> {
    let n = columns.len();
    let mut a_eq: Vec<Vec<f64>> = (0..6)
        .map(|r| columns.iter().map(|c| c[r]).collect())
        .collect();
    a_eq.push(vec![1.0; n]);
    let sys = DenseSystem {
        n,
        a_eq,
        a_le: Vec::new(),
    };
    if let Ok((k, _)) = sys.find_point(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], &[]) {
        let sum: f64 = k.iter().sum();
        let residual = columns
            .iter()
            .zip(&k)
            .fold(Vector6::zeros(), |acc, (c, w)| acc + c * *w);
        if (sum - 1.0).abs() <= 1e-9 && residual.amax() <= CERTIFICATE_TOLERANCE {
            return Some(true);
        }
    }
    // Farkas: y = y+ - y-, rows -a_c . y <= -1.
    let a_le: Vec<Vec<f64>> = columns
        .iter()
        .map(|c| {
            (0..12)
                .map(|i| if i < 6 { -c[i] } else { c[i - 6] })
                .collect()
        })
        .collect();
    let sys = DenseSystem {
        n: 12,
        a_eq: Vec::new(),
        a_le,
    };
    if let Ok((v, _)) = sys.find_point(&[], &vec![-1.0; n]) {
        let y = Vector6::from_fn(|i, _| v[i] - v[i + 6]);
        if columns.iter().all(|c| c.dot(&y) >= 0.5) {
            return Some(false);
        }
    }
    None
}

/// True when the position fingers and the environment of `modes` allow unbounded internal force.
pub(crate) fn excessive_internal_force(
    statics: &Statics,
    modes: &[Mode],
    limits: SolveLimits,
) -> Result<bool> {
    let columns: Vec<Vector6<f64>> = statics
        .environment_columns
        .iter()
        .chain(
            statics
                .fingers
                .iter()
                .zip(modes)
                .filter(|(_, m)| **m == Mode::Position)
                .flat_map(|(f, _)| f.columns.iter()),
        )
        .copied()
        .collect();
    if columns.is_empty() {
        return Ok(false);
    }
    if let Some(verdict) = certificate(&columns) {
        return Ok(verdict);
    }
    excessive_by_lp(&columns, modes, limits)
}

/// Eq. 8 solved by the LP solver, or by the dense simplex when the solver stops short.
fn excessive_by_lp(columns: &[Vector6<f64>], modes: &[Mode], limits: SolveLimits) -> Result<bool> {
    let mut lp = LinearProgram::default();
    let mut rows: [Row; 6] = Default::default();
    let mut sum: Row = Vec::new();
    for col in columns {
        let k = lp.add_variable(-1.0, true);
        sum.push((k, 1.0));
        for (r, row) in rows.iter_mut().enumerate() {
            if col[r] != 0.0 {
                row.push((k, col[r]));
            }
        }
    }
    for row in rows {
        lp.add_eq(row, 0.0);
    }
    lp.add_le(sum, 1.0);
    let task = format!(
        "internal-force LP for modes {}",
        super::mode::mode_string(modes)
    );
    let outcome = match lp::solve_with(&lp, &task, limits) {
        Err(Error::Solver { .. }) => lp::solve_dense(&lp, &task)?,
        other => other?,
    };
    match outcome {
        LpOutcome::Optimal { objective, .. } => Ok(-objective > EXCESS_THRESHOLD),
        status => Err(Error::Solver {
            task,
            status: format!("{status:?} for a problem that is always feasible and bounded"),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The certificates agree with the LP on random column sets, both verdicts occurring.
    #[test]
    fn certificates_agree_with_the_lp() {
        let mut seed = 0x9e3779b97f4a7c15u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let (mut excessive, mut bounded) = (0, 0);
        for trial in 0..300 {
            // Columns near a half-space (often bounded) or spread out (often excessive).
            let n = 3 + trial % 10;
            let bias = if trial % 2 == 0 { 1.2 } else { 0.0 };
            let columns: Vec<Vector6<f64>> = (0..n)
                .map(|_| {
                    let mut v = Vector6::from_fn(|_, _| rnd());
                    v[0] += bias;
                    v.normalize()
                })
                .collect();
            let by_lp = excessive_by_lp(&columns, &[], SolveLimits::default()).unwrap();
            if let Some(c) = certificate(&columns) {
                assert_eq!(c, by_lp, "trial {trial}");
            }
            if by_lp { excessive += 1 } else { bounded += 1 }
        }
        assert!(excessive > 20 && bounded > 20, "{excessive} {bounded}");
    }
}
