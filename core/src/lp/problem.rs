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

    /// The same LP in scaled units, and the scale `beta` of its solution: every right-hand side
    /// divided by `beta` and the objective by its largest coefficient magnitude. `x` solves this LP
    /// exactly when `beta x` solves the original (the constraints are linear in `(x, b)` together,
    /// and a positive objective factor moves no optimum), so the answer is un-scaled by one
    /// multiplication.
    ///
    /// `beta = sqrt(E L)`, the geometric mean of `E`, the largest equality right-hand side, and
    /// `L`, the largest `<=` right-hand side (the one of them that is non-zero if the other is
    /// zero; 1 if both are). In the mode engine's stability LP `E` is the known wrench `|U Q|`
    /// (the object's weight, or a commanded force) and `L` the largest force limit (or a required
    /// stability): all forces, so the scaled LP is the same numbers whatever the units of force
    /// and length, and its data are dimensionless (the matrix already is: unit cone edges, moments
    /// made force-like by `U`). Its solution (stability, forces and cone coefficients, which range
    /// from about the weight to about the force limits) is centred on 1, where the absolute floors
    /// of an interior-point method's tolerances are harmless at both ends. Measured on the stress
    /// scenes (5,000 scenes, 9,346 LPs): dividing by the largest right-hand side instead left the
    /// weight-sized rows at `1e-6` when force limits are `1e6` weights and Clarabel's first
    /// attempt stopped short 68 times; the geometric mean of the largest and smallest non-zero
    /// right-hand sides was thrown off by rounding-noise components (`6e-9 M g` of a rotated
    /// gravity); unscaled, 5 times; with `sqrt(E L)`, 3 times (all answered by the retries).
    pub fn normalised(&self) -> (LinearProgram, f64) {
        let largest = |v: &mut dyn Iterator<Item = f64>| {
            let m = v.map(f64::abs).fold(0.0, f64::max);
            if m > 0.0 && m.is_finite() { m } else { 1.0 }
        };
        let max_of = |rows: &[(Row, f64)]| rows.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
        let (eq, le) = (max_of(&self.eq_rows), max_of(&self.le_rows));
        let beta = if eq > 0.0 && le > 0.0 {
            eq.sqrt() * le.sqrt()
        } else {
            eq.max(le)
        };
        let beta = if beta > 0.0 && beta.is_finite() {
            beta
        } else {
            1.0
        };
        let gamma = largest(&mut self.objective.iter().copied());
        let rows = |rows: &[(Row, f64)]| -> Vec<(Row, f64)> {
            rows.iter().map(|(r, b)| (r.clone(), b / beta)).collect()
        };
        let lp = LinearProgram {
            objective: self.objective.iter().map(|c| c / gamma).collect(),
            nonnegative: self.nonnegative.clone(),
            eq_rows: rows(&self.eq_rows),
            le_rows: rows(&self.le_rows),
        };
        (lp, beta)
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
