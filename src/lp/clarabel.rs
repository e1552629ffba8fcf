//! The only file that talks to the LP solver (Clarabel, an interior-point method).
//!
//! Clarabel solves `min 1/2 x'Px + q'x  s.t. Ax + s = b, s in K`. A [`LinearProgram`] maps to
//! `A = [A_eq; A_le; -I_nonneg]`, `K = Zero(m_eq) x Nonneg(m_le + n_nonneg)`. Solver printing is off and
//! every status is mapped explicitly: only `Solved`/`AlmostSolved`, the two infeasibility certificates
//! and the two unboundedness certificates are verdicts; every other status is an [`Error::Solver`].

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus,
    SupportedConeT::{NonnegativeConeT, ZeroConeT},
};

use super::problem::{LinearProgram, LpOutcome};
use crate::error::{Error, Result};

/// Iteration limit of one solve (Clarabel's default; our LPs take 6-15 iterations).
const MAX_ITERATIONS: u32 = 200;

fn settings(max_iter: u32) -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(max_iter)
        .max_threads(1)
        .tol_gap_abs(1e-9)
        .tol_gap_rel(1e-9)
        .tol_feas(1e-9)
        .build()
        .expect("static Clarabel settings are valid")
}

/// Solve `lp`. `task` names the problem in error messages (e.g. "stability LP for P F").
pub fn solve(lp: &LinearProgram, task: &str) -> Result<LpOutcome> {
    solve_with_limit(lp, task, MAX_ITERATIONS)
}

fn solve_with_limit(lp: &LinearProgram, task: &str, max_iter: u32) -> Result<LpOutcome> {
    let n = lp.variables();
    let (mut ri, mut ci, mut vi) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::with_capacity(lp.eq_rows.len() + lp.le_rows.len() + n);
    for (r, (row, rhs)) in lp.eq_rows.iter().chain(&lp.le_rows).enumerate() {
        for &(c, v) in row {
            ri.push(r);
            ci.push(c);
            vi.push(v);
        }
        b.push(*rhs);
    }
    let mut r = b.len();
    for (c, _) in lp.nonnegative.iter().enumerate().filter(|(_, nn)| **nn) {
        ri.push(r);
        ci.push(c);
        vi.push(-1.0);
        b.push(0.0);
        r += 1;
    }
    let a = CscMatrix::new_from_triplets(r, n, ri, ci, vi);
    let p = CscMatrix::<f64>::zeros((n, n));
    let cones = [
        ZeroConeT(lp.eq_rows.len()),
        NonnegativeConeT(r - lp.eq_rows.len()),
    ];
    let mut solver = DefaultSolver::new(&p, &lp.objective, &a, &b, &cones, settings(max_iter))
        .map_err(|e| Error::Solver {
            task: task.to_string(),
            status: format!("bad problem data: {e}"),
        })?;
    solver.solve();
    let sol = &solver.solution;
    verdict(sol.status, sol.iterations, &sol.x, lp, task)
}

/// Map every solver status to an outcome or an error.
fn verdict(
    status: SolverStatus,
    iterations: u32,
    x: &[f64],
    lp: &LinearProgram,
    task: &str,
) -> Result<LpOutcome> {
    match status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x: Vec<f64> = x
                .iter()
                .zip(&lp.nonnegative)
                .map(|(&v, &nn)| if nn { v.max(0.0) } else { v })
                .collect();
            let objective = x.iter().zip(&lp.objective).map(|(a, b)| a * b).sum();
            Ok(LpOutcome::Optimal { x, objective })
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            Ok(LpOutcome::Infeasible)
        }
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
            Ok(LpOutcome::Unbounded)
        }
        status @ (SolverStatus::Unsolved
        | SolverStatus::MaxIterations
        | SolverStatus::MaxTime
        | SolverStatus::NumericalError
        | SolverStatus::InsufficientProgress
        | SolverStatus::CallbackTerminated) => Err(Error::Solver {
            task: task.to_string(),
            status: format!("{status:?} after {iterations} iterations"),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// max x0 + x1 s.t. x0 + 2 x1 <= 4, 3 x0 + x1 <= 6, x >= 0  ->  (1.6, 1.2), 2.8
    fn small_lp() -> LinearProgram {
        let mut lp = LinearProgram::default();
        let a = lp.add_variable(-1.0, true);
        let b = lp.add_variable(-1.0, true);
        lp.add_le(vec![(a, 1.0), (b, 2.0)], 4.0);
        lp.add_le(vec![(a, 3.0), (b, 1.0)], 6.0);
        lp
    }

    #[test]
    fn optimal_infeasible_unbounded() {
        match solve(&small_lp(), "t").unwrap() {
            LpOutcome::Optimal { x, objective } => {
                assert!((x[0] - 1.6).abs() < 1e-7 && (x[1] - 1.2).abs() < 1e-7);
                assert!((objective + 2.8).abs() < 1e-7);
            }
            other => panic!("{other:?}"),
        }
        let mut infeasible = small_lp();
        infeasible.add_eq(vec![(0, 1.0), (1, 1.0)], -1.0);
        assert_eq!(solve(&infeasible, "t").unwrap(), LpOutcome::Infeasible);
        let mut unbounded = LinearProgram::default();
        unbounded.add_variable(-1.0, true);
        assert_eq!(solve(&unbounded, "t").unwrap(), LpOutcome::Unbounded);
    }

    #[test]
    fn iteration_limit_is_an_error_not_a_number() {
        let e = solve_with_limit(&small_lp(), "tiny LP", 1).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("tiny LP") && msg.contains("MaxIterations"),
            "{msg}"
        );
    }

    #[test]
    fn every_failure_status_is_an_error() {
        let lp = small_lp();
        for status in [
            SolverStatus::Unsolved,
            SolverStatus::MaxIterations,
            SolverStatus::MaxTime,
            SolverStatus::NumericalError,
            SolverStatus::InsufficientProgress,
            SolverStatus::CallbackTerminated,
        ] {
            let e = verdict(status, 7, &[0.0, 0.0], &lp, "t").unwrap_err();
            assert!(e.to_string().contains(&format!("{status:?}")));
        }
    }
}
