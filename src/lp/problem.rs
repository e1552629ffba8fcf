//! A solver-independent linear program: `minimise c.x` subject to equality rows, `<=` rows and
//! non-negativity of chosen variables.

/// One sparse row: `(column, coefficient)` pairs (duplicates are summed).
pub type Row = Vec<(usize, f64)>;

/// `minimise objective . x` s.t. `eq_rows x = eq_rhs`, `le_rows x <= le_rhs`, `x_i >= 0` for the
/// variables marked non-negative.
#[derive(Debug, Clone, Default)]
pub struct LinearProgram {
    /// Objective coefficients, one per variable.
    pub objective: Vec<f64>,
    /// Whether each variable is constrained `>= 0` (otherwise it is free).
    pub nonnegative: Vec<bool>,
    /// Equality rows and their right-hand sides.
    pub eq_rows: Vec<(Row, f64)>,
    /// Inequality rows (`<=`) and their right-hand sides.
    pub le_rows: Vec<(Row, f64)>,
}

impl LinearProgram {
    /// Add a variable with objective coefficient `cost`; returns its index.
    pub fn add_variable(&mut self, cost: f64, nonnegative: bool) -> usize {
        self.objective.push(cost);
        self.nonnegative.push(nonnegative);
        self.objective.len() - 1
    }

    /// Add `n` non-negative variables with zero cost; returns the index of the first.
    pub fn add_nonnegative(&mut self, n: usize) -> usize {
        let first = self.objective.len();
        self.objective.resize(first + n, 0.0);
        self.nonnegative.resize(first + n, true);
        first
    }

    /// Number of variables.
    pub fn variables(&self) -> usize {
        self.objective.len()
    }

    /// Add the row `row . x = rhs`.
    pub fn add_eq(&mut self, row: Row, rhs: f64) {
        self.eq_rows.push((row, rhs));
    }

    /// Add the row `row . x <= rhs`.
    pub fn add_le(&mut self, row: Row, rhs: f64) {
        self.le_rows.push((row, rhs));
    }
}

/// The verdict on a linear program.
#[derive(Debug, Clone, PartialEq)]
pub enum LpOutcome {
    /// An optimum: the point (non-negative variables clamped to >= 0) and its objective value.
    Optimal {
        /// Primal solution.
        x: Vec<f64>,
        /// `objective . x` at the solver's solution.
        objective: f64,
    },
    /// No point satisfies the constraints.
    Infeasible,
    /// The objective is unbounded below.
    Unbounded,
}
