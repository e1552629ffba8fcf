//! The only file that talks to the solver (Clarabel, an interior-point method): the LPs of the mode
//! engine and the cone programs of the execution model ([`solve_cone`]).
//!
//! Clarabel solves `min 1/2 x'Px + q'x  s.t. Ax + s = b, s in K`. A [`LinearProgram`] maps to
//! `A = [A_eq; A_le; -I_nonneg]`, `K = Zero(m_eq) x Nonneg(m_le + n_nonneg)`. Solver printing is off.
//!
//! **Scaled units.** Every LP is solved in the scaled units of [`LinearProgram::normalised`]:
//! right-hand sides divided by `sqrt(E L)` (the largest equality and `<=` right-hand sides: in the
//! stability LP the object's weight `|U Q|` and the largest force limit), the objective by its
//! largest coefficient, and the solution multiplied back, so every number reported (stability,
//! forces in N) means what it did. The mode engine's LPs have dimensionless matrices (unit cone
//! edges, with moments made force-like by the R-norm scaling `U`, i.e. divided by the object's
//! radius of gyration) and right-hand sides that are all forces (`U Q`, force limits, commanded
//! forces, a required stability), so what Clarabel sees, and what its tolerances mean, is the same
//! for a scene in any units of length or force: only dimensionless ratios (force limits to weight,
//! friction, shape) are left, and the solution is centred on 1. Clarabel's own row and column
//! equilibration then works on that.
//!
//! **Verdicts are checked from the data.** A status alone decides nothing: an optimum is accepted
//! when its point satisfies the rows and Clarabel's dual point certifies it (reduced costs of the
//! right sign, zero duality gap, to a relative [`CHECK_TOLERANCE`]); "infeasible" when the dual ray
//! is a Farkas vector of the rows (`A' y` of the right sign per column, `b . y < 0`); "unbounded"
//! when the primal ray is one (`A x = 0` / `<= 0`, `c . x < 0`). This holds for `AlmostSolved` and
//! the other `Almost` statuses too.
//!
//! **Retries.** When an attempt stops short (`InsufficientProgress`, `MaxIterations`,
//! `NumericalError`, any other status, or a verdict that fails its check), the LP is solved again
//! with other settings: first more iterations, stronger static regularisation, a shorter step and
//! more equilibration passes; then equilibration off at Clarabel's default tolerances. Only when
//! every attempt stops short is an [`Error::Solver`] returned, naming each attempt's status; the
//! callers then have further fallbacks (the mode engine: a checked no-equilibrium certificate, the
//! full formulation, the dense simplex of [`super::solve_dense`]).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus,
    SupportedConeT::{NonnegativeConeT, ZeroConeT},
};

use super::problem::{LinearProgram, LpOutcome};
use super::{Event, count};
use crate::error::{Error, Result};

/// Iteration limit of the first attempt (Clarabel's default; our LPs take 6-15 iterations).
const MAX_ITERATIONS: u32 = 200;
/// Iteration limit of the retries.
const RETRY_ITERATIONS: u32 = 2000;
/// Relative tolerance of the checks of a verdict against the (scaled) data.
pub const CHECK_TOLERANCE: f64 = 1e-7;

/// How hard one solve tries. [`Default`] is what every tool uses; tests lower the limits to force
/// the fallbacks and show that the answer does not change.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SolveLimits {
    /// Iteration limit of Clarabel's first attempt (default 200).
    pub max_iterations: u32,
    /// Whether the retries with other settings are made when the first attempt stops short.
    pub retries: bool,
}

impl Default for SolveLimits {
    fn default() -> Self {
        SolveLimits {
            max_iterations: MAX_ITERATIONS,
            retries: true,
        }
    }
}

/// The settings of attempt `k` (0 = the normal one).
fn settings(attempt: usize, max_iter: u32) -> DefaultSettings<f64> {
    let mut b = DefaultSettingsBuilder::default();
    b.verbose(false).max_threads(1);
    match attempt {
        0 => b
            .max_iter(max_iter)
            .tol_gap_abs(1e-9)
            .tol_gap_rel(1e-9)
            .tol_feas(1e-9),
        1 => b
            .max_iter(RETRY_ITERATIONS)
            .tol_gap_abs(1e-9)
            .tol_gap_rel(1e-9)
            .tol_feas(1e-9)
            .static_regularization_constant(1e-7)
            .max_step_fraction(0.9)
            .equilibrate_max_iter(50),
        _ => b.max_iter(RETRY_ITERATIONS).equilibrate_enable(false),
    };
    b.build().expect("static Clarabel settings are valid")
}

/// Solve `lp` with the default limits. `task` names the problem in error messages (e.g. "stability
/// LP for modes P F").
pub fn solve(lp: &LinearProgram, task: &str) -> Result<LpOutcome> {
    solve_with(lp, task, SolveLimits::default())
}

/// Solve `lp` in scaled units, with checked verdicts and retries (see the module docs).
pub fn solve_with(lp: &LinearProgram, task: &str, limits: SolveLimits) -> Result<LpOutcome> {
    let (scaled, beta) = lp.normalised();
    let attempts = if limits.retries { 3 } else { 1 };
    let mut stops = Vec::new();
    count(Event::Solve);
    for attempt in 0..attempts {
        match solve_once(&scaled, task, settings(attempt, limits.max_iterations))? {
            Ok(outcome) => {
                if attempt > 0 {
                    count(Event::Retry);
                }
                return Ok(unscale(outcome, beta, lp));
            }
            Err(stop) => {
                if attempt == 0 {
                    count(Event::FirstShort);
                }
                stops.push(stop)
            }
        }
    }
    count(Event::GaveUp);
    Err(Error::Solver {
        task: task.to_string(),
        status: stops.join("; then "),
    })
}

/// The outcome of the scaled LP as one of the original: `x = beta x'`, objective from `x`.
fn unscale(outcome: LpOutcome, beta: f64, lp: &LinearProgram) -> LpOutcome {
    match outcome {
        LpOutcome::Optimal { x, .. } => {
            let x: Vec<f64> = x.iter().map(|v| v * beta).collect();
            let objective = x.iter().zip(&lp.objective).map(|(a, b)| a * b).sum();
            LpOutcome::Optimal { x, objective }
        }
        other => other,
    }
}

/// One Clarabel attempt: `Ok(Ok(outcome))` a checked verdict, `Ok(Err(status))` stopped short.
fn solve_once(
    lp: &LinearProgram,
    task: &str,
    settings: DefaultSettings<f64>,
) -> Result<std::result::Result<LpOutcome, String>> {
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
    let mut solver =
        DefaultSolver::new(&p, &lp.objective, &a, &b, &cones, settings).map_err(|e| {
            Error::Solver {
                task: task.to_string(),
                status: format!("bad problem data: {e}"),
            }
        })?;
    solver.solve();
    let sol = &solver.solution;
    Ok(verdict(sol.status, sol.iterations, &sol.x, &sol.z, lp))
}

/// Map a status and Clarabel's primal and dual points to a checked outcome, or to the reason the
/// attempt stopped short.
fn verdict(
    status: SolverStatus,
    iterations: u32,
    x: &[f64],
    z: &[f64],
    lp: &LinearProgram,
) -> std::result::Result<LpOutcome, String> {
    let m = lp.eq_rows.len() + lp.le_rows.len();
    let short = |what: &str| format!("{status:?}{what} after {iterations} iterations");
    let clamp = |x: &[f64]| -> Vec<f64> {
        x.iter()
            .zip(&lp.nonnegative)
            .map(|(&v, &nn)| if nn { v.max(0.0) } else { v })
            .collect()
    };
    match status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x = clamp(x);
            if z.len() >= m && is_optimal(lp, &x, &z[..m]) {
                let objective = x.iter().zip(&lp.objective).map(|(a, b)| a * b).sum();
                Ok(LpOutcome::Optimal { x, objective })
            } else {
                Err(short(" (optimum not confirmed by the data)"))
            }
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            if z.len() >= m && is_infeasibility_certificate(lp, &z[..m]) {
                Ok(LpOutcome::Infeasible)
            } else {
                Err(short(" (certificate not confirmed by the data)"))
            }
        }
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
            if is_unbounded_ray(lp, &clamp(x)) {
                Ok(LpOutcome::Unbounded)
            } else {
                Err(short(" (ray not confirmed by the data)"))
            }
        }
        SolverStatus::Unsolved
        | SolverStatus::MaxIterations
        | SolverStatus::MaxTime
        | SolverStatus::NumericalError
        | SolverStatus::InsufficientProgress
        | SolverStatus::CallbackTerminated => Err(short("")),
    }
}

/// `A' y` per column over the original rows (equality rows first), with the sum of magnitudes of
/// its terms (the scale its rounding is relative to).
fn transpose_product(lp: &LinearProgram, y: &[f64]) -> Vec<(f64, f64)> {
    let mut out = vec![(0.0, 0.0); lp.variables()];
    for ((row, _), yi) in lp.eq_rows.iter().chain(&lp.le_rows).zip(y) {
        for &(c, v) in row {
            out[c].0 += v * yi;
            out[c].1 += (v * yi).abs();
        }
    }
    out
}

/// Per row: `row . x - rhs` and the scale of the terms.
fn row_residuals<'a>(
    lp: &'a LinearProgram,
    x: &'a [f64],
    rhs: bool,
) -> impl Iterator<Item = (bool, f64, f64)> + 'a {
    let eq = lp.eq_rows.iter().map(|r| (true, r));
    let le = lp.le_rows.iter().map(|r| (false, r));
    eq.chain(le).map(move |(is_eq, (row, b))| {
        let b = if rhs { *b } else { 0.0 };
        let (dot, size) = row.iter().fold((0.0, b.abs()), |(d, s), &(c, v)| {
            (d + v * x[c], s + (v * x[c]).abs())
        });
        (is_eq, dot - b, size)
    })
}

/// Is `x` feasible and `y` (Clarabel's dual point of the original rows) a dual point that certifies
/// it optimal: `c + A' y >= 0` on non-negative columns and `= 0` on free ones, `y_le >= 0`, and no
/// duality gap (`c . x + b . y = 0`)? Residuals are measured norm-wise: against the largest row
/// (or column) of terms, plus 1 (the scaled data are of order 1).
fn is_optimal(lp: &LinearProgram, x: &[f64], y: &[f64]) -> bool {
    let tol = CHECK_TOLERANCE;
    if x.iter().chain(y).any(|v| !v.is_finite()) {
        return false;
    }
    let rows: Vec<(bool, f64, f64)> = row_residuals(lp, x, true).collect();
    let row_scale = 1.0 + rows.iter().map(|r| r.2).fold(0.0, f64::max);
    let primal = rows
        .iter()
        .all(|&(is_eq, r, _)| (if is_eq { r.abs() } else { r }) <= tol * row_scale);
    let ymax = y.iter().map(|v| v.abs()).fold(1.0, f64::max);
    let me = lp.eq_rows.len();
    let signs = y[me..].iter().all(|v| *v >= -tol * ymax);
    let columns = transpose_product(lp, y);
    let column_scale = 1.0
        + columns
            .iter()
            .zip(&lp.objective)
            .map(|((_, size), c)| size + c.abs())
            .fold(0.0, f64::max);
    let reduced =
        columns
            .iter()
            .zip(&lp.objective)
            .zip(&lp.nonnegative)
            .all(|(((w, _), c), nn)| {
                let d = c + w;
                (if *nn { -d } else { d.abs() }) <= tol * column_scale
            });
    let cx: f64 = x.iter().zip(&lp.objective).map(|(a, b)| a * b).sum();
    let (by, by_size) = lp
        .eq_rows
        .iter()
        .chain(&lp.le_rows)
        .zip(y)
        .fold((0.0, 0.0), |(s, m), ((_, b), yi)| {
            (s + b * yi, m + (b * yi).abs())
        });
    let gap = (cx + by).abs() <= tol * (1.0 + cx.abs() + by_size);
    primal && signs && reduced && gap
}

/// Is `y` a Farkas vector of the rows: `A' y >= 0` on non-negative columns, `= 0` on free ones,
/// `y_le >= 0` and `b . y < 0` (then no `x` exists: `0 <= (A' y) . x <= b . y < 0`)?
fn is_infeasibility_certificate(lp: &LinearProgram, y: &[f64]) -> bool {
    let by: f64 = lp
        .eq_rows
        .iter()
        .chain(&lp.le_rows)
        .zip(y)
        .map(|((_, b), yi)| b * yi)
        .sum();
    if !by.is_finite() || by >= 0.0 {
        return false;
    }
    // Normalise to b . y = -1; every violation must be small against it.
    let y: Vec<f64> = y.iter().map(|v| v / -by).collect();
    let me = lp.eq_rows.len();
    let ymax = y.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let tol = CHECK_TOLERANCE;
    y[me..].iter().all(|v| *v >= -tol * ymax)
        && transpose_product(lp, &y)
            .iter()
            .zip(&lp.nonnegative)
            .all(|((w, size), nn)| {
                let limit = tol * size.max(1.0);
                if *nn { *w >= -limit } else { w.abs() <= limit }
            })
}

/// Is `x` (non-negative where required) a ray along which the objective falls without bound:
/// `A_eq x = 0`, `A_le x <= 0`, `c . x < 0`?
fn is_unbounded_ray(lp: &LinearProgram, x: &[f64]) -> bool {
    let cx: f64 = x.iter().zip(&lp.objective).map(|(a, b)| a * b).sum();
    if !cx.is_finite() || cx >= 0.0 {
        return false;
    }
    let x: Vec<f64> = x.iter().map(|v| v / -cx).collect();
    let tol = CHECK_TOLERANCE;
    row_residuals(lp, &x, false).all(|(is_eq, r, size)| {
        let limit = tol * size.max(1.0);
        if is_eq { r.abs() <= limit } else { r <= limit }
    })
}

/// Solve the convex cone program `cp` (see [`super::ConeProgram`]). The optimum is checked
/// from the data: its point satisfies every row and cone to a relative [`CHECK_TOLERANCE`] of the
/// data's size. An attempt that stops short is retried with the other settings as for LPs; when
/// all stop short, an [`Error::Solver`] names their statuses. `task` names the problem.
pub fn solve_cone(cp: &super::ConeProgram, task: &str) -> Result<super::ConeOutcome> {
    use super::{ConeOutcome, ConeRow};
    use clarabel::solver::SupportedConeT::SecondOrderConeT;
    let n = cp.variables();
    let (mut ri, mut ci, mut vi) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::new();
    let mut cones = Vec::new();
    let push_cone = |cones: &mut Vec<_>, kind: usize, size: usize| {
        // Consecutive rows of one kind share a cone block (second-order cones never merge).
        match (cones.last_mut(), kind) {
            (Some(ZeroConeT(k)), 0) | (Some(NonnegativeConeT(k)), 1) => *k += size,
            (_, 0) => cones.push(ZeroConeT(size)),
            (_, 1) => cones.push(NonnegativeConeT(size)),
            _ => cones.push(SecondOrderConeT(size)),
        }
    };
    for row in &cp.rows {
        match row {
            ConeRow::Eq(a, rhs) | ConeRow::Le(a, rhs) => {
                for &(c, v) in a {
                    ri.push(b.len());
                    ci.push(c);
                    vi.push(v);
                }
                b.push(*rhs);
                push_cone(&mut cones, usize::from(matches!(row, ConeRow::Le(..))), 1);
            }
            ConeRow::SecondOrder(vars) => {
                // s = -x_v in the cone: rows -x_v + s = 0.
                for &v in vars {
                    ri.push(b.len());
                    ci.push(v);
                    vi.push(-1.0);
                    b.push(0.0);
                }
                push_cone(&mut cones, 2, vars.len());
            }
        }
    }
    let a = CscMatrix::new_from_triplets(b.len(), n, ri, ci, vi);
    let (pr, pc, pv): (Vec<usize>, Vec<usize>, Vec<f64>) = {
        let mut t = (Vec::new(), Vec::new(), Vec::new());
        for &(i, j, v) in &cp.p {
            t.0.push(i);
            t.1.push(j);
            t.2.push(v);
        }
        t
    };
    let p = CscMatrix::new_from_triplets(n, n, pr, pc, pv);
    let scale = data_size(cp);
    let mut stops = Vec::new();
    count(Event::Solve);
    for attempt in 0..3 {
        let mut solver =
            DefaultSolver::new(&p, &cp.q, &a, &b, &cones, settings(attempt, MAX_ITERATIONS))
                .map_err(|e| Error::Solver {
                    task: task.to_string(),
                    status: format!("bad problem data: {e}"),
                })?;
        solver.solve();
        let sol = &solver.solution;
        let status = sol.status;
        let found = match status {
            // An almost-solved point is taken at a looser feasibility (the execution model then
            // solves its active set exactly).
            SolverStatus::Solved if cone_point_holds(cp, &sol.x, scale) => {
                Some(ConeOutcome::Optimal {
                    x: sol.x.clone(),
                    objective: cp.objective_at(&sol.x),
                })
            }
            SolverStatus::AlmostSolved if cone_point_holds(cp, &sol.x, 1e3 * scale) => {
                Some(ConeOutcome::Optimal {
                    x: sol.x.clone(),
                    objective: cp.objective_at(&sol.x),
                })
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                Some(ConeOutcome::Infeasible)
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                Some(ConeOutcome::Unbounded)
            }
            _ => None,
        };
        match found {
            Some(outcome) => {
                if attempt > 0 {
                    count(Event::Retry);
                }
                return Ok(outcome);
            }
            None => {
                if attempt == 0 {
                    count(Event::FirstShort);
                }
                stops.push(format!("{status:?} after {} iterations", sol.iterations));
            }
        }
    }
    count(Event::GaveUp);
    Err(Error::Solver {
        task: task.to_string(),
        status: stops.join("; then "),
    })
}

/// The size of a cone program's data: 1 plus the largest right-hand side and linear cost.
fn data_size(cp: &super::ConeProgram) -> f64 {
    use super::ConeRow;
    let rhs = cp.rows.iter().map(|r| match r {
        ConeRow::Eq(_, b) | ConeRow::Le(_, b) => b.abs(),
        ConeRow::SecondOrder(_) => 0.0,
    });
    1.0 + rhs.chain(cp.q.iter().map(|v| v.abs())).fold(0.0, f64::max)
}

/// Whether `x` satisfies every row and cone of `cp` within a relative [`CHECK_TOLERANCE`].
fn cone_point_holds(cp: &super::ConeProgram, x: &[f64], scale: f64) -> bool {
    use super::ConeRow;
    let tol = CHECK_TOLERANCE * scale.max(x.iter().map(|v| v.abs()).fold(1.0, f64::max));
    x.iter().all(|v| v.is_finite())
        && cp.rows.iter().all(|r| match r {
            ConeRow::Eq(a, b) => (a.iter().map(|&(c, v)| v * x[c]).sum::<f64>() - b).abs() <= tol,
            ConeRow::Le(a, b) => a.iter().map(|&(c, v)| v * x[c]).sum::<f64>() - b <= tol,
            ConeRow::SecondOrder(vars) => {
                let tail: f64 = vars[1..].iter().map(|&v| x[v] * x[v]).sum::<f64>().sqrt();
                tail - x[vars[0]] <= tol
            }
        })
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
        let once = SolveLimits {
            max_iterations: 1,
            retries: false,
        };
        let e = solve_with(&small_lp(), "tiny LP", once).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("tiny LP") && msg.contains("MaxIterations"),
            "{msg}"
        );
    }

    /// A first attempt cut short by its iteration limit is answered by the retries, with the
    /// normal answer.
    #[test]
    fn retries_answer_what_the_first_attempt_could_not() {
        let normal = solve(&small_lp(), "t").unwrap();
        let crippled = SolveLimits {
            max_iterations: 1,
            retries: true,
        };
        match (normal, solve_with(&small_lp(), "t", crippled).unwrap()) {
            (LpOutcome::Optimal { x: a, .. }, LpOutcome::Optimal { x: b, .. }) => {
                assert!(a.iter().zip(&b).all(|(p, q)| (p - q).abs() < 1e-7))
            }
            other => panic!("{other:?}"),
        }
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
            let e = verdict(status, 7, &[0.0, 0.0], &[0.0, 0.0], &lp).unwrap_err();
            assert!(e.contains(&format!("{status:?}")));
        }
    }

    /// A status is not a verdict: a claimed optimum, infeasibility or ray that the data refute is
    /// "stopped short".
    #[test]
    fn verdicts_are_checked_from_the_data() {
        let lp = small_lp();
        // The optimum (1.6, 1.2) with its duals (1/5, 2/5) passes; a wrong point or dual does not.
        let ok = verdict(SolverStatus::Solved, 7, &[1.6, 1.2], &[0.4, 0.2], &lp);
        assert!(matches!(ok, Ok(LpOutcome::Optimal { .. })), "{ok:?}");
        for (x, y) in [([1.0, 1.0], [0.4, 0.2]), ([1.6, 1.2], [0.0, 0.0])] {
            assert!(verdict(SolverStatus::Solved, 7, &x, &y, &lp).is_err());
        }
        // It is feasible: no vector proves it infeasible, and it is bounded.
        assert!(
            verdict(
                SolverStatus::PrimalInfeasible,
                7,
                &[0.0; 2],
                &[1.0, 1.0],
                &lp
            )
            .is_err()
        );
        assert!(verdict(SolverStatus::DualInfeasible, 7, &[1.0, 1.0], &[0.0; 2], &lp).is_err());
        // x0 + x1 = -1, x >= 0 is infeasible; y = 1 proves it (A'y = (1, 1) >= 0, b.y = -1).
        let mut infeasible = LinearProgram::default();
        infeasible.add_nonnegative(2);
        infeasible.add_eq(vec![(0, 1.0), (1, 1.0)], -1.0);
        let v = verdict(
            SolverStatus::PrimalInfeasible,
            7,
            &[0.0; 2],
            &[1.0],
            &infeasible,
        );
        assert_eq!(v, Ok(LpOutcome::Infeasible));
    }
}
