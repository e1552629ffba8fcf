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

fn settings() -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .max_threads(1)
        .tol_gap_abs(1e-9)
        .tol_gap_rel(1e-9)
        .tol_feas(1e-9)
        .build()
        .expect("static Clarabel settings are valid")
}

/// Solve `lp`. `task` names the problem in error messages (e.g. "stability LP for P F").
pub fn solve(lp: &LinearProgram, task: &str) -> Result<LpOutcome> {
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
    let mut solver = DefaultSolver::new(&p, &lp.objective, &a, &b, &cones, settings()).map_err(|e| {
        Error::Solver {
            task: task.to_string(),
            status: format!("bad problem data: {e}"),
        }
    })?;
    solver.solve();
    let sol = &solver.solution;
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x: Vec<f64> = sol
                .x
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
            status: format!("{status:?} after {} iterations", sol.iterations),
        }),
    }
}
