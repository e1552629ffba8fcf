//! A solver-independent convex quadratic program over cones, for the execution model's
//! elastic-frictional equilibria (`src/execution`): `minimise 1/2 x'Px + q'x` subject to blocks of
//! rows `a x (=, <=) b` and second-order cones `||(x_j1, ..., x_jk)|| <= x_j0`.

use super::problem::Row;

/// One block of the constraints.
#[derive(Debug, Clone, PartialEq)]
pub enum ConeRow {
    /// `row . x = rhs`.
    Eq(Row, f64),
    /// `row . x <= rhs`.
    Le(Row, f64),
    /// `||(x[v1], x[v2], ...)|| <= x[v0]` for the variables `[v0, v1, ...]` (at least two).
    SecondOrder(Vec<usize>),
}

/// `minimise 1/2 x'Px + q'x` over free variables, subject to [`ConeRow`]s. `P` is given by its
/// upper triangle as `(row, column, value)` triplets with `row <= column` (duplicates summed) and
/// must be positive semi-definite.
#[derive(Debug, Clone, Default)]
pub struct ConeProgram {
    /// Linear objective, one entry per variable.
    pub q: Vec<f64>,
    /// Upper triangle of `P`.
    pub p: Vec<(usize, usize, f64)>,
    /// The constraints, in order.
    pub rows: Vec<ConeRow>,
}

/// How a cone program ended.
#[derive(Debug, Clone, PartialEq)]
pub enum ConeOutcome {
    /// An optimum: the point and the objective there.
    Optimal {
        /// The minimiser.
        x: Vec<f64>,
        /// `1/2 x'Px + q'x` at `x`.
        objective: f64,
    },
    /// No point satisfies the constraints.
    Infeasible,
    /// The objective decreases without bound (a direction along which nothing resists).
    Unbounded,
}

impl ConeProgram {
    /// A program with `n` free variables, zero objective and no constraints.
    pub fn new(n: usize) -> ConeProgram {
        ConeProgram {
            q: vec![0.0; n],
            p: Vec::new(),
            rows: Vec::new(),
        }
    }

    /// Add a variable with linear cost `cost`; returns its index.
    pub fn add_variable(&mut self, cost: f64) -> usize {
        self.q.push(cost);
        self.q.len() - 1
    }

    /// Number of variables.
    pub fn variables(&self) -> usize {
        self.q.len()
    }

    /// Add `w/2 (a . x - c)^2` to the objective (less its constant `w c^2 / 2`) for the sparse
    /// row `a`, whose columns must be distinct.
    pub fn add_square(&mut self, a: &Row, c: f64, w: f64) {
        for &(i, ai) in a {
            self.q[i] -= w * c * ai;
            for &(j, aj) in a {
                // The upper triangle of w a a' (the entry (i, j) of a symmetric P stands for both).
                if i <= j {
                    self.p.push((i, j, w * ai * aj));
                }
            }
        }
    }

    /// `1/2 x'Px + q'x` at `x`.
    pub fn objective_at(&self, x: &[f64]) -> f64 {
        let quad: f64 = self
            .p
            .iter()
            .map(|&(i, j, v)| {
                if i == j {
                    0.5 * v * x[i] * x[i]
                } else {
                    v * x[i] * x[j]
                }
            })
            .sum();
        quad + self.q.iter().zip(x).map(|(a, b)| a * b).sum::<f64>()
    }
}
