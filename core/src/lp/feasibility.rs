//! Certificates for tiny dense systems: find `x >= 0` with `A_eq x = b_eq`, `A_le x <= b_le`,
//! optionally maximising one linear objective over them.
//!
//! A two-phase dense simplex (Bland's rule) for systems of a handful of rows, where an interior-point
//! solve costs ~80 us of fixed overhead and this a few microseconds, plus re-use of bases: a basis
//! found for one right-hand side is tried first on the next ones (`x_B = B^-1 b >= 0` is a feasible
//! point at the cost of one small matrix-vector product). It is used only to *find* points; callers
//! check them against the original data and treat "not found" as "unknown", handing the question to
//! the LP solver. So it never decides an answer alone.

use nalgebra::{DMatrix, DVector};

use super::problem::{LinearProgram, LpOutcome, Row};
use crate::error::{self, Error};

const PIVOT_EPS: f64 = 1e-11;
/// The pivot tolerance of the large LPs of [`solve_dense`]: a tiny pivot element in a tableau of
/// hundreds of rows amplifies the rounding of every later pivot.
const LARGE_PIVOT_EPS: f64 = 1e-9;

/// Pivot limits of one simplex run.
#[derive(Debug, Clone, Copy)]
struct Pivots {
    /// Pivots in all (each phase).
    max: usize,
    /// Pivots chosen by Dantzig's rule before switching to Bland's.
    dantzig: usize,
    /// Smallest pivot element (and most negative reduced cost still counted as zero).
    eps: f64,
}

/// The limits of the tiny systems (a handful of rows).
const SMALL: Pivots = Pivots {
    max: 1000,
    dantzig: 100,
    eps: PIVOT_EPS,
};

/// The largest dense tableau (entries) [`solve_dense`] builds: 32 MB, a full 76-direction stability
/// LP of a scene with a few fingers and 6-edge cones.
pub const DENSE_LIMIT: usize = 4_000_000;

/// The constraint matrix of `A_eq x = b_eq, A_le x <= b_le, x >= 0` (right-hand sides are given per
/// call, so one system serves many of them).
#[derive(Debug, Clone)]
pub struct DenseSystem {
    /// Number of variables.
    pub n: usize,
    /// Equality rows (each of length `n`).
    pub a_eq: Vec<Vec<f64>>,
    /// Inequality rows (`<=`, each of length `n`).
    pub a_le: Vec<Vec<f64>>,
}

/// A basis of [`DenseSystem`] in standard form (variables, then one slack per `<=` row), with its
/// inverse: `x_B = B^-1 [b_eq; b_le]`.
#[derive(Debug, Clone)]
pub struct Basis {
    columns: Vec<usize>,
    inverse: DMatrix<f64>,
    /// `B^-1 [A_eq 0; A_le I]` row-major (`n + ml` entries per row): the basis's tableau without a
    /// right-hand side, the same for every right-hand side (the start of
    /// [`DenseSystem::find_point_from`]).
    tableau: Vec<f64>,
    /// Warm starts since the inverse was last computed from the data (each carries the rounding of
    /// its pivots); at [`MAX_WARM_DEPTH`] the basis is refactored from the data.
    depth: usize,
}

/// Warm starts in a row before a basis found by one is refactored from the data.
const MAX_WARM_DEPTH: usize = 8;

impl Basis {
    /// The basis of `columns` read off a tableau `t` whose first `cols` columns are
    /// `B^-1 [A_eq 0; A_le I]`, with `B^-1` given.
    fn from_tableau(
        columns: Vec<usize>,
        inverse: DMatrix<f64>,
        t: &Tableau,
        cols: usize,
        depth: usize,
    ) -> Basis {
        let tableau = t
            .data
            .chunks_exact(t.width)
            .flat_map(|row| &row[..cols])
            .copied()
            .collect();
        Basis {
            columns,
            inverse,
            tableau,
            depth,
        }
    }
}

/// Result of [`DenseSystem::maximise`].
#[derive(Debug, Clone, PartialEq)]
pub enum SmallLpResult {
    /// A point found by the simplex (not certified optimal; check it if it matters).
    Point(Vec<f64>),
    /// The objective grows without bound along a feasible ray.
    Unbounded,
    /// No point was found.
    NotFound,
}

/// Why [`DenseSystem::find_point`] found no point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// The simplex ended with this positive infeasibility (sum of artificials, relative to the
    /// largest right-hand side): a measure of how far the system is from being satisfiable.
    Infeasible(f64),
    /// The pivot limit was reached.
    PivotLimit,
    /// The tableau would exceed [`DENSE_LIMIT`] entries: not attempted (callers fall back to the
    /// sparse solver).
    TooLarge,
}

enum Stop {
    Unbounded,
    Limit,
}

/// A dense simplex tableau, row-major in one allocation; `t[i]` is row `i`.
struct Tableau {
    width: usize,
    data: Vec<f64>,
}

impl Tableau {
    fn new(rows: usize, width: usize) -> Tableau {
        Tableau {
            width,
            data: vec![0.0; rows * width],
        }
    }

    fn rows(&self) -> usize {
        self.data.len() / self.width
    }
}

impl std::ops::Index<usize> for Tableau {
    type Output = [f64];
    fn index(&self, i: usize) -> &[f64] {
        &self.data[i * self.width..(i + 1) * self.width]
    }
}

impl std::ops::IndexMut<usize> for Tableau {
    fn index_mut(&mut self, i: usize) -> &mut [f64] {
        &mut self.data[i * self.width..(i + 1) * self.width]
    }
}

/// A [`LinearProgram`] in the dense form of [`DenseSystem`]: free variables are split into two
/// non-negative columns (`x = x+ - x-`).
#[derive(Debug, Clone)]
pub struct DenseProgram {
    /// The constraint matrix.
    pub system: DenseSystem,
    /// Right-hand sides of the equality rows.
    pub b_eq: Vec<f64>,
    /// Right-hand sides of the `<=` rows.
    pub b_le: Vec<f64>,
    /// For each original variable, its column and (for free variables) the column of its negative
    /// part.
    columns: Vec<(usize, Option<usize>)>,
    objective: Vec<f64>,
}

impl DenseProgram {
    /// Convert `lp` (only sensible for small LPs: the matrix is stored dense).
    pub fn new(lp: &LinearProgram) -> DenseProgram {
        let mut columns = Vec::with_capacity(lp.variables());
        let mut n = 0;
        for &nn in &lp.nonnegative {
            let neg = (!nn).then_some(n + 1);
            columns.push((n, neg));
            n += if nn { 1 } else { 2 };
        }
        let dense = |rows: &[(Row, f64)]| -> (Vec<Vec<f64>>, Vec<f64>) {
            rows.iter()
                .map(|(row, rhs)| {
                    let mut d = vec![0.0; n];
                    for &(c, v) in row {
                        let (pos, neg) = columns[c];
                        d[pos] += v;
                        if let Some(neg) = neg {
                            d[neg] -= v;
                        }
                    }
                    (d, *rhs)
                })
                .unzip()
        };
        let (a_eq, b_eq) = dense(&lp.eq_rows);
        let (a_le, b_le) = dense(&lp.le_rows);
        let mut objective = vec![0.0; n];
        for (c, &v) in lp.objective.iter().enumerate() {
            let (pos, neg) = columns[c];
            objective[pos] += v;
            if let Some(neg) = neg {
                objective[neg] -= v;
            }
        }
        DenseProgram {
            system: DenseSystem { n, a_eq, a_le },
            b_eq,
            b_le,
            columns,
            objective,
        }
    }

    /// Minimise the LP's objective with the dense simplex; the point is in the original variables,
    /// and the flag says whether its optimality is certified by duals checked from the data (see
    /// [`DenseSystem::maximise_certified`]; an uncertified point is only the simplex's answer).
    pub fn minimise(&self) -> (SmallLpResult, bool) {
        let negated: Vec<f64> = self.objective.iter().map(|c| -c).collect();
        match self
            .system
            .maximise_certified(&negated, &self.b_eq, &self.b_le)
        {
            (SmallLpResult::Point(x), certified) => {
                (SmallLpResult::Point(self.original(&x)), certified)
            }
            other => other,
        }
    }

    /// A point of the dense columns in the original variables (`x = x+ - x-` for free ones).
    fn original(&self, x: &[f64]) -> Vec<f64> {
        self.columns
            .iter()
            .map(|&(pos, neg)| x[pos] - neg.map_or(0.0, |n| x[n]))
            .collect()
    }
}

impl DenseProgram {
    /// Minimise the LP's objective with the dense simplex, with pivot limits for a large LP
    /// (Dantzig's rule for the first half, then Bland's), and evidence for the verdict: an optimum
    /// whose point satisfies the rows (checked from the data; optimality is the simplex's own
    /// criterion, every reduced cost `>= -1e-9` in the scaled units), or "infeasible" with a
    /// checked Farkas vector.
    /// `None` when neither could be shown.
    fn solve_checked(&self) -> Option<LpOutcome> {
        let size = self.system.rows() + self.system.n;
        let pivots = Pivots {
            max: 50 * size,
            dantzig: 25 * size,
            eps: LARGE_PIVOT_EPS,
        };
        let negated: Vec<f64> = self.objective.iter().map(|c| -c).collect();
        let mut dual = None;
        let (b_eq, b_le) = (&self.b_eq, &self.b_le);
        match self
            .system
            .simplex(b_eq, b_le, Some(&negated), &mut dual, pivots)
        {
            Ok((x, false, basis)) => {
                // The tableau's point carries the rounding of every pivot; the final basis solved
                // afresh (with one step of refinement) is the accurate one.
                let refined = basis.and_then(|b| self.system.refined_point(&b, b_eq, b_le));
                [refined, Some(x)]
                    .into_iter()
                    .flatten()
                    .find(|x| self.system.satisfies(x, b_eq, b_le))
                    .map(|x| LpOutcome::Optimal {
                        x: self.original(&x),
                        objective: 0.0,
                    })
            }
            Ok((_, true, _)) => Some(LpOutcome::Unbounded),
            Err(Failure::PivotLimit | Failure::TooLarge) => None,
            Err(Failure::Infeasible(_)) => dual
                .filter(|y| self.system.is_farkas(y, b_eq, b_le))
                .map(|_| LpOutcome::Infeasible),
        }
    }
}

/// The largest magnitude among `values`, or 1 when they are all zero: the size that relative
/// tolerances on right-hand sides refer to, the same in any units.
pub(crate) fn data_scale<'a>(values: impl Iterator<Item = &'a f64>) -> f64 {
    let m = values.fold(0.0f64, |a, b| a.max(b.abs()));
    if m > 0.0 && m.is_finite() { m } else { 1.0 }
}

/// Solve `lp` with the dense simplex instead of the LP solver: the last fallback when Clarabel
/// stops short even after its retries. Posed in the scaled units of [`LinearProgram::normalised`];
/// refused (an [`Error::Solver`] naming the size) when the tableau would exceed [`DENSE_LIMIT`]
/// entries, and an error too when the simplex reaches no checked verdict.
pub fn solve_dense(lp: &LinearProgram, task: &str) -> error::Result<LpOutcome> {
    let (scaled, beta) = lp.normalised();
    let dense = DenseProgram::new(&scaled);
    let rows = dense.system.rows();
    let entries = rows.saturating_mul(dense.system.n + 2 * rows + 1);
    let fail = |status: String| Error::Solver {
        task: task.to_string(),
        status,
    };
    if entries > DENSE_LIMIT {
        return Err(fail(format!(
            "the dense simplex fallback would need {entries} tableau entries (limit {DENSE_LIMIT})"
        )));
    }
    super::count(super::Event::DenseTried);
    let outcome = dense.solve_checked();
    if outcome.is_some() {
        super::count(super::Event::DenseAnswered);
    }
    match outcome {
        Some(LpOutcome::Optimal { x, .. }) => {
            let x: Vec<f64> = x.iter().map(|v| v * beta).collect();
            let objective = x.iter().zip(&lp.objective).map(|(a, b)| a * b).sum();
            Ok(LpOutcome::Optimal { x, objective })
        }
        Some(other) => Ok(other),
        None => Err(fail(
            "the dense simplex fallback reached no checked verdict either".into(),
        )),
    }
}

impl DenseSystem {
    fn rows(&self) -> usize {
        self.a_eq.len() + self.a_le.len()
    }

    /// Entry `(row, column)` of the standard-form matrix `[A_eq 0; A_le I]`.
    fn standard(&self, row: usize, col: usize) -> f64 {
        let me = self.a_eq.len();
        match (row < me, col < self.n) {
            (true, true) => self.a_eq[row][col],
            (true, false) => 0.0,
            (false, true) => self.a_le[row - me][col],
            (false, false) => f64::from(u8::from(col - self.n == row - me)),
        }
    }

    /// Try to find `x >= 0` for the right-hand sides. Also returns the final basis when it holds no
    /// artificial variable.
    pub fn find_point(
        &self,
        b_eq: &[f64],
        b_le: &[f64],
    ) -> Result<(Vec<f64>, Option<Basis>), Failure> {
        self.simplex(b_eq, b_le, None, &mut None, SMALL)
            .map(|(x, _, basis)| (x, basis))
    }

    /// Decide whether a point exists, with evidence either way: `Ok(x)` is a point (checked against
    /// the rows to a relative `1e-9`) with its basis when reusable, `Err(Some(y))` a Farkas vector (one entry per row, equality
    /// rows first) checked from the data: `y . A_j <= tol` for every column `j`, `y_le <= 0` and
    /// `y . b > tol`, which proves that no `x >= 0` exists. `Err(None)`: neither could be shown.
    #[allow(clippy::type_complexity)]
    pub fn decide(
        &self,
        b_eq: &[f64],
        b_le: &[f64],
    ) -> Result<(Vec<f64>, Option<Basis>), Option<Vec<f64>>> {
        let mut dual = None;
        match self.simplex(b_eq, b_le, None, &mut dual, SMALL) {
            Ok((x, _, basis)) if self.satisfies(&x, b_eq, b_le) => Ok((x, basis)),
            Ok(_) => Err(None),
            Err(_) => Err(dual.filter(|y| self.is_farkas(y, b_eq, b_le))),
        }
    }

    /// Whether `x >= 0` satisfies the rows to a relative `1e-9` (a point checked from the data).
    /// Relative to the data's own size (the floor is the largest right-hand side, not 1): the
    /// same verdict in any units.
    pub fn satisfies(&self, x: &[f64], b_eq: &[f64], b_le: &[f64]) -> bool {
        let floor = data_scale(b_eq.iter().chain(b_le));
        let dot = |r: &[f64]| r.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
        let size = |r: &[f64]| r.iter().zip(x).map(|(a, b)| (a * b).abs()).sum::<f64>();
        x.iter().all(|v| *v >= 0.0)
            && self
                .a_eq
                .iter()
                .zip(b_eq)
                .all(|(r, b)| (dot(r) - b).abs() <= 1e-9 * (floor + size(r) + b.abs()))
            && self
                .a_le
                .iter()
                .zip(b_le)
                .all(|(r, b)| dot(r) - b <= 1e-9 * (floor + size(r) + b.abs()))
    }

    /// Whether `y` is a Farkas vector of the system (see [`DenseSystem::decide`]).
    pub fn is_farkas(&self, y: &[f64], b_eq: &[f64], b_le: &[f64]) -> bool {
        let me = self.a_eq.len();
        if y.len() != self.rows() || y.iter().any(|v| !v.is_finite()) {
            return false;
        }
        let ynorm = y.iter().map(|v| v.abs()).fold(0.0, f64::max);
        if ynorm == 0.0 || y[me..].iter().any(|v| *v > 0.0) {
            return false;
        }
        let yb: f64 = y
            .iter()
            .zip(b_eq.iter().chain(b_le))
            .map(|(a, b)| a * b)
            .sum();
        let bnorm = b_eq.iter().chain(b_le).map(|v| v.abs()).fold(0.0, f64::max);
        let columns_ok = (0..self.n).all(|j| {
            let (dot, size, _) = self.column_product(y, j);
            dot <= 1e-12 * size.max(ynorm)
        });
        columns_ok && yb > 1e-9 * ynorm * bnorm.max(1e-300)
    }

    /// `y . A_j` for column `j` of the rows (equality rows first), with the sum of the terms'
    /// magnitudes and the column's largest entry: the sizes the checks' tolerances refer to.
    fn column_product(&self, y: &[f64], j: usize) -> (f64, f64, f64) {
        self.a_eq
            .iter()
            .chain(&self.a_le)
            .zip(y)
            .fold((0.0, 0.0, 0.0f64), |(d, s, c), (r, yi)| {
                (d + r[j] * yi, s + (r[j] * yi).abs(), c.max(r[j].abs()))
            })
    }

    /// Maximise `objective . x` over the system (heuristic: the optimum is not certified).
    pub fn maximise(&self, objective: &[f64], b_eq: &[f64], b_le: &[f64]) -> SmallLpResult {
        match self.simplex(b_eq, b_le, Some(objective), &mut None, SMALL) {
            Ok((x, false, _)) => SmallLpResult::Point(x),
            Ok((_, true, _)) => SmallLpResult::Unbounded,
            Err(_) => SmallLpResult::NotFound,
        }
    }

    /// Maximise `objective . x` over the system, with a certificate of optimality when one can be
    /// given (the flag): the final basis's point (solved afresh and refined) satisfies the rows
    /// (checked from the data, as [`DenseSystem::satisfies`]) and its duals `y = B^-T c_B` satisfy
    /// the dual constraints from the data (`y . A_j >= c_j` for every column, `y >= 0` on the `<=`
    /// rows, each to a relative `1e-9`) with a duality gap `y . b - c . x` within a relative `1e-9`.
    /// So no point of the system has an objective larger than the certified one's by more than
    /// that gap. Without a certificate (an artificial left in the basis, a check that fails) the
    /// point is the simplex's own, as [`DenseSystem::maximise`].
    pub fn maximise_certified(
        &self,
        objective: &[f64],
        b_eq: &[f64],
        b_le: &[f64],
    ) -> (SmallLpResult, bool) {
        let (x, basis) = match self.simplex(b_eq, b_le, Some(objective), &mut None, SMALL) {
            Ok((x, false, basis)) => (x, basis),
            Ok((_, true, _)) => return (SmallLpResult::Unbounded, false),
            Err(_) => return (SmallLpResult::NotFound, false),
        };
        match basis.and_then(|b| self.certified_point(&b, objective, b_eq, b_le)) {
            Some(certified) => (SmallLpResult::Point(certified), true),
            None => (SmallLpResult::Point(x), false),
        }
    }

    /// The refined point of an optimal `basis` if the certificate of
    /// [`DenseSystem::maximise_certified`] holds.
    fn certified_point(
        &self,
        basis: &Basis,
        objective: &[f64],
        b_eq: &[f64],
        b_le: &[f64],
    ) -> Option<Vec<f64>> {
        let x = self.refined_point(basis, b_eq, b_le)?;
        if !self.satisfies(&x, b_eq, b_le) {
            return None;
        }
        let me = self.a_eq.len();
        let c_b = DVector::from_iterator(
            self.rows(),
            basis
                .columns
                .iter()
                .map(|&c| if c < self.n { objective[c] } else { 0.0 }),
        );
        let y = basis.inverse.transpose() * c_b;
        if y.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let scale = y.amax();
        let dual_feasible = (0..self.n).all(|j| {
            let (dot, size, column) = self.column_product(y.as_slice(), j);
            // Relative to the terms summed, with a floor at rounding of the largest of them.
            dot - objective[j] >= -1e-9 * (size + objective[j].abs()) - 1e-13 * scale * column
        });
        let slacks_ok = y.iter().skip(me).all(|v| *v >= -1e-9 * scale);
        let (yb, yb_size) = y
            .iter()
            .zip(b_eq.iter().chain(b_le))
            .fold((0.0, 0.0), |(d, s), (yi, b)| {
                (d + yi * b, s + (yi * b).abs())
            });
        let (cx, cx_size) = objective
            .iter()
            .zip(&x)
            .fold((0.0, 0.0), |(d, s), (c, v)| (d + c * v, s + (c * v).abs()));
        let gap_ok = (yb - cx).abs() <= 1e-9 * (yb_size + cx_size).max(1e-300);
        (dual_feasible && slacks_ok && gap_ok).then_some(x)
    }

    /// The basic solution of `basis` for these right-hand sides, if it is non-negative; otherwise
    /// the sum of its negative basic values relative to the largest (how far the basis is from
    /// serving these right-hand sides: the better start for [`DenseSystem::find_point_from`]).
    pub fn point_from_basis(
        &self,
        basis: &Basis,
        b_eq: &[f64],
        b_le: &[f64],
    ) -> Result<Vec<f64>, f64> {
        // x_B = B^-1 b, a column of the inverse (column-major) at a time: called for every pooled
        // basis of every check, so without temporaries.
        let m = self.rows();
        let inverse = basis.inverse.as_slice();
        let mut xb = vec![0.0; m];
        for (column, &bc) in inverse.chunks_exact(m).zip(b_eq.iter().chain(b_le)) {
            if bc != 0.0 {
                for (x, a) in xb.iter_mut().zip(column) {
                    *x += a * bc;
                }
            }
        }
        self.basic_point(basis, &xb, 1e-12).ok_or_else(|| {
            let negative: f64 = xb.iter().map(|v| (-v).max(0.0)).sum();
            negative / (1.0 + xb.iter().fold(0.0f64, |a, v| a.max(v.abs())))
        })
    }

    /// Try to find `x >= 0` for the right-hand sides starting from `start`, a basis found for
    /// others: phase 1 with a single artificial variable, whose column is `-1` in the rows where
    /// `start`'s basic value is negative; entering at the most negative of them it makes every
    /// basic value non-negative at once, and the simplex then drives it to zero. When it stays
    /// above zero (or the pivot limit is reached) the answer is [`DenseSystem::find_point`]'s from
    /// scratch, so an infeasible system gets the same infeasibility measure either way.
    pub fn find_point_from(
        &self,
        start: &Basis,
        b_eq: &[f64],
        b_le: &[f64],
    ) -> Result<(Vec<f64>, Option<Basis>), Failure> {
        let m = self.rows();
        let cols = self.n + self.a_le.len();
        // Columns: x and slacks (cols), the artificial, B^-1 carried along (m), rhs.
        let (art, inv, rhs) = (cols, cols + 1, cols + 1 + m);
        let width = rhs + 1;
        if start.tableau.is_empty()
            || start.depth >= MAX_WARM_DEPTH
            || (m + 2).saturating_mul(width) > DENSE_LIMIT
        {
            return self.find_point(b_eq, b_le);
        }
        let b = DVector::from_iterator(m, b_eq.iter().chain(b_le).copied());
        let beta = &start.inverse * b;
        let Some(r) = (0..m)
            .filter(|&i| beta[i] < 0.0)
            .min_by(|&a, &c| beta[a].total_cmp(&beta[c]).then(a.cmp(&c)))
        else {
            return self.find_point(b_eq, b_le);
        };
        let mut t = Tableau::new(m, width);
        for k in 0..m {
            let row = &mut t[k];
            row[..cols].copy_from_slice(&start.tableau[k * cols..(k + 1) * cols]);
            row[art] = if beta[k] < 0.0 { -1.0 } else { 0.0 };
            for i in 0..m {
                row[inv + i] = start.inverse[(k, i)];
            }
            row[rhs] = beta[k];
        }
        let mut basis = start.columns.clone();
        // "Minimise the artificial": its cost is 1 while it is out of the basis.
        let mut cost = vec![0.0; width];
        cost[art] = 1.0;
        let mut scratch = vec![0.0; width];
        pivot(&mut t, &mut cost, &mut basis, r, art, &mut scratch);
        if run(&mut t, &mut cost, &mut basis, art + 1, SMALL).is_err()
            || -cost[rhs] > PHASE_ONE_TOLERANCE * phase_one_scale(b_eq, b_le)
        {
            return self.find_point(b_eq, b_le);
        }
        let x = structural_point(&t, &basis, self.n);
        let reusable = basis.iter().all(|&c| c < cols).then(|| {
            let inverse = DMatrix::from_fn(m, m, |k, i| t[k][inv + i]);
            Basis::from_tableau(basis, inverse, &t, cols, start.depth + 1)
        });
        Ok((x, reusable))
    }

    /// The structural variables of basic values `xb` (slacks dropped), if every value is
    /// non-negative to `tol` relative to the largest (tiny negatives are set to zero).
    fn basic_point(&self, basis: &Basis, xb: &[f64], tol: f64) -> Option<Vec<f64>> {
        let scale = 1.0 + xb.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if xb.iter().any(|v| *v < -tol * scale) {
            return None;
        }
        let mut x = vec![0.0; self.n];
        for (&c, v) in basis.columns.iter().zip(xb.iter()) {
            if c < self.n {
                x[c] = v.max(0.0);
            }
        }
        Some(x)
    }

    /// The basic solution of `basis`, refined once (`x += B^-1 (b - B x)`), if it is non-negative
    /// to rounding (tiny negatives are set to zero).
    fn refined_point(&self, basis: &Basis, b_eq: &[f64], b_le: &[f64]) -> Option<Vec<f64>> {
        let m = self.rows();
        let b = DVector::from_iterator(m, b_eq.iter().chain(b_le).copied());
        let mat = DMatrix::from_fn(m, m, |r, k| self.standard(r, basis.columns[k]));
        let mut xb = &basis.inverse * &b;
        let residual = &b - &mat * &xb;
        xb += &basis.inverse * residual;
        self.basic_point(basis, xb.as_slice(), 1e-9)
    }

    /// The basis of `columns` factored from the data (its tableau left empty: not a warm start).
    fn make_basis(&self, columns: Vec<usize>) -> Option<Basis> {
        let m = self.rows();
        let b = DMatrix::from_fn(m, m, |r, k| self.standard(r, columns[k]));
        b.try_inverse().map(|inverse| Basis {
            columns,
            inverse,
            tableau: Vec::new(),
            depth: 0,
        })
    }

    /// Two-phase dense simplex. Returns the point, whether phase 2 found the objective unbounded,
    /// and the final basis if it is free of artificials.
    fn simplex(
        &self,
        b_eq: &[f64],
        b_le: &[f64],
        objective: Option<&[f64]>,
        dual: &mut Option<Vec<f64>>,
        pivots: Pivots,
    ) -> Result<(Vec<f64>, bool, Option<Basis>), Failure> {
        let n = self.n;
        let me = self.a_eq.len();
        let ml = self.a_le.len();
        let m = me + ml;
        // Columns: x (n), slacks (ml), artificials (one per row that needs one), rhs.
        let needs_art: Vec<bool> = (0..m).map(|i| i < me || b_le[i - me] < 0.0).collect();
        let n_art = needs_art.iter().filter(|b| **b).count();
        let width = n + ml + n_art + 1;
        // Every dense solve is bounded: the tableau (plus its objective rows) stays within the cap.
        if (m + 2).saturating_mul(width) > DENSE_LIMIT {
            return Err(Failure::TooLarge);
        }
        let rhs = width - 1;
        let mut t = Tableau::new(m, width);
        let mut basis = vec![0usize; m];
        let mut signs = vec![1.0; m];
        let mut art = n + ml;
        for i in 0..m {
            let (row, b) = if i < me {
                (&self.a_eq[i], b_eq[i])
            } else {
                (&self.a_le[i - me], b_le[i - me])
            };
            let sign = if b < 0.0 { -1.0 } else { 1.0 };
            signs[i] = sign;
            for j in 0..n {
                t[i][j] = sign * row[j];
            }
            if i >= me {
                t[i][n + i - me] = sign;
            }
            t[i][rhs] = sign * b;
            if needs_art[i] {
                t[i][art] = 1.0;
                basis[i] = art;
                art += 1;
            } else {
                basis[i] = n + i - me;
            }
        }
        // The starting basis: the identity in the sign-flipped rows.
        let start = basis.clone();
        // Reduced costs of "minimise the sum of artificials".
        let mut cost = vec![0.0; width];
        for i in 0..m {
            if needs_art[i] {
                for j in 0..width {
                    if j < n + ml || j == rhs {
                        cost[j] -= t[i][j];
                    }
                }
            }
        }
        if run(&mut t, &mut cost, &mut basis, n + ml + n_art, pivots).is_err() {
            return Err(Failure::PivotLimit);
        }
        let infeasibility = -cost[rhs];
        let scale = phase_one_scale(b_eq, b_le);
        if infeasibility > PHASE_ONE_TOLERANCE * scale {
            // Phase-1 duals from the final reduced costs: an artificial column `e_i` has reduced
            // cost `1 - y_i`, a slack column `e_i` has `-y_i`; undo the row sign flips.
            let mut y = vec![0.0; m];
            let mut a = n + ml;
            for (i, yi) in y.iter_mut().enumerate() {
                let sign = if i < me { b_eq[i] } else { b_le[i - me] };
                let sign = if sign < 0.0 { -1.0 } else { 1.0 };
                let v = if needs_art[i] {
                    a += 1;
                    1.0 - cost[a - 1]
                } else {
                    -cost[n + i - me]
                };
                *yi = sign * v;
            }
            *dual = Some(y);
            return Err(Failure::Infeasible(infeasibility / scale));
        }
        let mut unbounded = false;
        if let Some(c) = objective {
            // Phase 2: artificials may not re-enter; reduced costs of "minimise -c.x".
            let mut cost2 = vec![0.0; width];
            for j in 0..n {
                cost2[j] = -c[j];
            }
            for (i, &b) in basis.iter().enumerate() {
                if b < n && cost2[b] != 0.0 {
                    let f = cost2[b];
                    for (v, tv) in cost2.iter_mut().zip(t[i].iter()) {
                        *v -= f * tv;
                    }
                }
            }
            match run(&mut t, &mut cost2, &mut basis, n + ml, pivots) {
                Ok(()) => {}
                Err(Stop::Unbounded) => unbounded = true,
                Err(Stop::Limit) => return Err(Failure::PivotLimit),
            }
        }
        let x = structural_point(&t, &basis, n);
        // The tableau is `(D B)^-1 D [A I | artificials]` for the sign flips `D`: its first `n + ml`
        // columns are `B^-1 [A I]`, and the starting basis's columns (the identity of `D [A I]`)
        // hold `(D B)^-1 = B^-1 D`.
        // An optimum's basis (which certificates and refined points use) is factored from the
        // data; a feasible point's, read off the tableau, serves as a warm start.
        let reusable = basis.iter().all(|&b| b < n + ml).then(|| {
            if objective.is_some() {
                self.make_basis(basis)
            } else {
                let inverse = DMatrix::from_fn(m, m, |k, i| t[k][start[i]] * signs[i]);
                Some(Basis::from_tableau(basis, inverse, &t, n + ml, 0))
            }
        });
        Ok((x, unbounded, reusable.flatten()))
    }
}

/// Phase 1 ends feasible when its sum of artificials is at most this fraction of
/// [`phase_one_scale`].
const PHASE_ONE_TOLERANCE: f64 = 1e-9;

/// The size phase 1's infeasibility is measured against: twice the data's size, at least the
/// `1 + max |b|` of the normalised programs.
fn phase_one_scale(b_eq: &[f64], b_le: &[f64]) -> f64 {
    2.0 * data_scale(b_eq.iter().chain(b_le))
}

/// The structural variables (the first `n` columns) of a tableau's basic solution; tiny negatives
/// are set to zero.
fn structural_point(t: &Tableau, basis: &[usize], n: usize) -> Vec<f64> {
    let rhs = t.width - 1;
    let mut x = vec![0.0; n];
    for (i, &b) in basis.iter().enumerate() {
        if b < n {
            x[b] = t[i][rhs].max(0.0);
        }
    }
    x
}

/// Pivot with Bland's rule until no column `< enter_limit` has a negative reduced cost.
fn run(
    t: &mut Tableau,
    cost: &mut [f64],
    basis: &mut [usize],
    enter_limit: usize,
    pivots: Pivots,
) -> Result<(), Stop> {
    let m = t.rows();
    let rhs = cost.len() - 1;
    let mut pivot_row = vec![0.0; cost.len()];
    for count in 0..pivots.max {
        // Dantzig's rule (most negative reduced cost) for speed, then Bland's rule (first negative),
        // which cannot cycle.
        let enter = if count < pivots.dantzig {
            (0..enter_limit)
                .filter(|&j| cost[j] < -pivots.eps)
                .min_by(|&a, &b| cost[a].total_cmp(&cost[b]).then(a.cmp(&b)))
        } else {
            (0..enter_limit).find(|&j| cost[j] < -pivots.eps)
        };
        let Some(enter) = enter else {
            return Ok(());
        };
        let mut leave: Option<usize> = None;
        let mut best = f64::INFINITY;
        for i in 0..m {
            // A basic artificial (phase 2) sits at zero and must stay there: it blocks any move.
            let blocked = basis[i] >= enter_limit && t[i][enter].abs() > pivots.eps;
            if t[i][enter] > pivots.eps || blocked {
                let ratio = if blocked {
                    0.0
                } else {
                    t[i][rhs] / t[i][enter]
                };
                let better = ratio < best - 1e-14
                    || (ratio <= best + 1e-14 && leave.is_some_and(|l| basis[i] < basis[l]));
                if leave.is_none() || better {
                    best = ratio;
                    leave = Some(i);
                }
            }
        }
        let Some(r) = leave else {
            return Err(Stop::Unbounded);
        };
        pivot(t, cost, basis, r, enter, &mut pivot_row);
    }
    Err(Stop::Limit)
}

/// Bring column `enter` into the basis at row `r` (`scratch`: one row's storage).
fn pivot(
    t: &mut Tableau,
    cost: &mut [f64],
    basis: &mut [usize],
    r: usize,
    enter: usize,
    scratch: &mut [f64],
) {
    let p = t[r][enter];
    for v in t[r].iter_mut() {
        *v /= p;
    }
    scratch.copy_from_slice(&t[r]);
    let width = t.width;
    for (i, row) in t.data.chunks_exact_mut(width).enumerate() {
        if i != r && row[enter] != 0.0 {
            let f = row[enter];
            for (v, pv) in row.iter_mut().zip(&*scratch) {
                *v -= f * pv;
            }
        }
    }
    let f = cost[enter];
    for (v, pv) in cost.iter_mut().zip(&*scratch) {
        *v -= f * pv;
    }
    basis[r] = enter;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sys(n: usize, a_eq: Vec<Vec<f64>>, a_le: Vec<Vec<f64>>) -> DenseSystem {
        DenseSystem { n, a_eq, a_le }
    }

    #[test]
    fn finds_a_point_and_rejects_an_empty_set() {
        // x0 + x1 = 1, x0 - x1 = 0.5, x0 <= 2
        let s = sys(
            2,
            vec![vec![1.0, 1.0], vec![1.0, -1.0]],
            vec![vec![1.0, 0.0]],
        );
        let (x, basis) = s.find_point(&[1.0, 0.5], &[2.0]).expect("feasible");
        assert!((x[0] - 0.75).abs() < 1e-12 && (x[1] - 0.25).abs() < 1e-12);
        // The basis serves another right-hand side, and refuses one whose basic solution is negative.
        let basis = basis.expect("no artificial left");
        let y = s.point_from_basis(&basis, &[2.0, 1.0], &[2.0]).unwrap();
        assert!((y[0] - 1.5).abs() < 1e-12 && (y[1] - 0.5).abs() < 1e-12);
        assert!(s.point_from_basis(&basis, &[1.0, 3.0], &[2.0]).is_err());
        // x0 + x1 = -1 has no non-negative solution
        assert!(
            sys(2, vec![vec![1.0, 1.0]], vec![])
                .find_point(&[-1.0], &[])
                .is_err()
        );
        // x0 = 3 but x0 <= 2
        assert!(
            sys(1, vec![vec![1.0]], vec![vec![1.0]])
                .find_point(&[3.0], &[2.0])
                .is_err()
        );
    }

    #[test]
    fn a_warm_start_finds_a_point_where_its_basis_alone_does_not() {
        // x0 + x1 + x2 = b0, x0 - x1 = b1, x0 <= b2; the basis found for b = (1, 0.5, 2) (x0, x1
        // and the slack) has the slack at -1 for b = (5, 1, 2), where (2, 1, 2) is a point.
        let s = sys(
            3,
            vec![vec![1.0, 1.0, 1.0], vec![1.0, -1.0, 0.0]],
            vec![vec![1.0, 0.0, 0.0]],
        );
        let (_, basis) = s.find_point(&[1.0, 0.5], &[2.0]).expect("feasible");
        let basis = basis.expect("no artificial left");
        assert!(s.point_from_basis(&basis, &[5.0, 1.0], &[2.0]).is_err());
        let (x, warm) = s
            .find_point_from(&basis, &[5.0, 1.0], &[2.0])
            .expect("feasible");
        assert!(s.satisfies(&x, &[5.0, 1.0], &[2.0]), "{x:?}");
        assert_eq!(warm.expect("reusable").depth, 1);
        // x0 - x1 = 3 with x0 <= 2 and x0 + x1 + x2 = 1: no point (x0 >= 3); from scratch the same.
        let warm = s.find_point_from(&basis, &[1.0, 3.0], &[2.0]);
        assert_eq!(
            warm.map(|_| ()),
            s.find_point(&[1.0, 3.0], &[2.0]).map(|_| ())
        );
    }

    proptest::proptest! {
        /// On random systems, a warm start from a basis found for other right-hand sides finds a
        /// point exactly when the simplex from scratch does, and its point satisfies the rows.
        #[test]
        fn warm_starts_agree_with_the_simplex_from_scratch(
            entries in proptest::collection::vec(-1.0f64..1.0, 5 * 8),
            first in proptest::collection::vec(-1.0f64..1.0, 5),
            second in proptest::collection::vec(-1.0f64..1.0, 5),
        ) {
            let rows: Vec<Vec<f64>> = entries.chunks(8).map(<[f64]>::to_vec).collect();
            let s = sys(8, rows[..3].to_vec(), rows[3..].to_vec());
            let Ok((_, Some(basis))) = s.find_point(&first[..3], &first[3..]) else {
                return Ok(());
            };
            let (b_eq, b_le) = (&second[..3], &second[3..]);
            let cold = s.find_point(b_eq, b_le);
            let warm = s.find_point_from(&basis, b_eq, b_le);
            proptest::prop_assert_eq!(cold.is_ok(), warm.is_ok());
            if let Ok((x, _)) = warm {
                proptest::prop_assert!(s.satisfies(&x, b_eq, b_le), "{:?}", x);
            }
        }
    }

    #[test]
    fn decides_with_a_point_or_a_checked_farkas_vector() {
        // x0 + x1 = 1, x0 <= 2: feasible.
        let s = sys(2, vec![vec![1.0, 1.0]], vec![vec![1.0, 0.0]]);
        assert!(s.decide(&[1.0], &[2.0]).is_ok());
        // x0 + x1 = 3 with x0 <= 1, x1 <= 1: infeasible; y = (1, -1, -1) proves it.
        let s = sys(
            2,
            vec![vec![1.0, 1.0]],
            vec![vec![1.0, 0.0], vec![0.0, 1.0]],
        );
        let y = s.decide(&[3.0], &[1.0, 1.0]).expect_err("infeasible");
        let y = y.expect("a certificate");
        assert!(s.is_farkas(&y, &[3.0], &[1.0, 1.0]));
        // A negative equality right-hand side (row sign flip) and x0 - x1 = -1 with x1 <= 0.5.
        let s = sys(2, vec![vec![1.0, -1.0]], vec![vec![0.0, 1.0]]);
        let y = s
            .decide(&[-1.0], &[0.5])
            .expect_err("infeasible")
            .expect("certificate");
        assert!(s.is_farkas(&y, &[-1.0], &[0.5]));
        // A wrong vector is refused.
        assert!(!s.is_farkas(&[1.0, 0.0], &[-1.0], &[0.5]));
    }

    #[test]
    fn maximises_and_detects_unbounded() {
        // max x0 s.t. x0 + x1 <= 4, x0 - x1 = 1  -> x0 = 2.5
        let s = sys(2, vec![vec![1.0, -1.0]], vec![vec![1.0, 1.0]]);
        match s.maximise(&[1.0, 0.0], &[1.0], &[4.0]) {
            SmallLpResult::Point(x) => assert!((x[0] - 2.5).abs() < 1e-12),
            other => panic!("{other:?}"),
        }
        let s = sys(2, vec![vec![1.0, -1.0]], vec![]);
        assert_eq!(
            s.maximise(&[1.0, 0.0], &[1.0], &[]),
            SmallLpResult::Unbounded
        );
    }

    #[test]
    fn certifies_an_optimum_and_refuses_a_basis_that_is_not_one() {
        // max x0 + 2 x1 s.t. x0 + x1 <= 4, x1 <= 3, x0 - x1 = -1: optimum x = (1.5, 2.5) (value
        // 6.5, the first row binding; x1 <= 3 is slack).
        let s = sys(
            2,
            vec![vec![1.0, -1.0]],
            vec![vec![1.0, 1.0], vec![0.0, 1.0]],
        );
        let (b_eq, b_le, c) = ([-1.0], [4.0, 3.0], [1.0, 2.0]);
        match s.maximise_certified(&c, &b_eq, &b_le) {
            (SmallLpResult::Point(x), true) => {
                assert!(
                    (x[0] - 1.5).abs() < 1e-12 && (x[1] - 2.5).abs() < 1e-12,
                    "{x:?}"
                )
            }
            other => panic!("{other:?}"),
        }
        // A feasible but not optimal vertex: x = (0, 1) with both slacks basic (columns 1, 2, 3).
        // Its point satisfies the rows, but its duals violate the dual constraint of column 0.
        let basis = s.make_basis(vec![1, 2, 3]).expect("invertible");
        let x = s.refined_point(&basis, &b_eq, &b_le).expect("a point");
        assert!(
            s.satisfies(&x, &b_eq, &b_le) && x == vec![0.0, 1.0],
            "{x:?}"
        );
        assert_eq!(s.certified_point(&basis, &c, &b_eq, &b_le), None);
        // The optimal basis (x0, x1 and the slack of x1 <= 3) is certified.
        let basis = s.make_basis(vec![0, 1, 3]).expect("invertible");
        assert!(s.certified_point(&basis, &c, &b_eq, &b_le).is_some());
    }
}
