//! Feasibility certificates for tiny dense systems: find `x >= 0` with `A_eq x = b_eq`,
//! `A_le x <= b_le`, optionally maximising one linear objective over them.
//!
//! This is a phase-1 simplex (Bland's rule, dense tableau) for systems of a handful of rows, where an
//! interior-point solve costs ~80 us of fixed overhead and the simplex a few microseconds. It is used
//! only to *find* a point; callers check the point against the original data and treat a failure to
//! find one as "unknown", handing the question to the LP solver. So it never decides an answer alone.

const PIVOT_EPS: f64 = 1e-11;
const MAX_PIVOTS: usize = 1000;

/// Try to find `x >= 0` with `a_eq x = b_eq` and `a_le x <= b_le`; `None` when the simplex ends
/// with a positive infeasibility (or hits its pivot limit). `n` is the number of variables.
pub fn find_feasible_point(
    n: usize,
    a_eq: &[Vec<f64>],
    b_eq: &[f64],
    a_le: &[Vec<f64>],
    b_le: &[f64],
) -> Option<Vec<f64>> {
    simplex(n, a_eq, b_eq, a_le, b_le, None).map(|(x, _)| x)
}

/// Result of [`maximise`].
#[derive(Debug, Clone, PartialEq)]
pub enum SmallLpResult {
    /// A point found by the simplex (not certified optimal; check it if it matters).
    Point(Vec<f64>),
    /// The objective grows without bound along a feasible ray.
    Unbounded,
    /// No point was found.
    NotFound,
}

/// Maximise `objective . x` over the same system as [`find_feasible_point`]. Meant for heuristics
/// (which directions are likely to bind); the answer is not certified.
pub fn maximise(
    n: usize,
    objective: &[f64],
    a_eq: &[Vec<f64>],
    b_eq: &[f64],
    a_le: &[Vec<f64>],
    b_le: &[f64],
) -> SmallLpResult {
    match simplex(n, a_eq, b_eq, a_le, b_le, Some(objective)) {
        Some((x, false)) => SmallLpResult::Point(x),
        Some((_, true)) => SmallLpResult::Unbounded,
        None => SmallLpResult::NotFound,
    }
}

/// Two-phase dense simplex. Returns the point and whether phase 2 found the objective unbounded.
fn simplex(
    n: usize,
    a_eq: &[Vec<f64>],
    b_eq: &[f64],
    a_le: &[Vec<f64>],
    b_le: &[f64],
    objective: Option<&[f64]>,
) -> Option<(Vec<f64>, bool)> {
    let me = a_eq.len();
    let ml = a_le.len();
    let m = me + ml;
    // Columns: x (n), slacks (ml), artificials (one per row that needs one), rhs.
    let needs_art: Vec<bool> = (0..m).map(|i| i < me || b_le[i - me] < 0.0).collect();
    let n_art = needs_art.iter().filter(|b| **b).count();
    let width = n + ml + n_art + 1;
    let rhs = width - 1;
    let mut t = vec![vec![0.0; width]; m];
    let mut basis = vec![0usize; m];
    let mut art = n + ml;
    for i in 0..m {
        let (row, b) = if i < me {
            (&a_eq[i], b_eq[i])
        } else {
            (&a_le[i - me], b_le[i - me])
        };
        let sign = if b < 0.0 { -1.0 } else { 1.0 };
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
    if run(&mut t, &mut cost, &mut basis, n + ml + n_art).is_err() {
        return None;
    }
    let infeasibility = -cost[rhs];
    let scale = 1.0 + b_eq.iter().chain(b_le).fold(0.0f64, |a, b| a.max(b.abs()));
    if infeasibility > 1e-9 * scale {
        return None;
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
                for (v, tv) in cost2.iter_mut().zip(&t[i]) {
                    *v -= f * tv;
                }
            }
        }
        match run(&mut t, &mut cost2, &mut basis, n + ml) {
            Ok(()) => {}
            Err(Stop::Unbounded) => unbounded = true,
            Err(Stop::Limit) => return None,
        }
    }
    let mut x = vec![0.0; n];
    for (i, &b) in basis.iter().enumerate() {
        if b < n {
            x[b] = t[i][rhs].max(0.0);
        }
    }
    Some((x, unbounded))
}

enum Stop {
    Unbounded,
    Limit,
}

/// Pivot with Bland's rule until no column `< enter_limit` has a negative reduced cost.
fn run(
    t: &mut [Vec<f64>],
    cost: &mut [f64],
    basis: &mut [usize],
    enter_limit: usize,
) -> Result<(), Stop> {
    let m = t.len();
    let rhs = cost.len() - 1;
    for _ in 0..MAX_PIVOTS {
        let Some(enter) = (0..enter_limit).find(|&j| cost[j] < -PIVOT_EPS) else {
            return Ok(());
        };
        let mut leave: Option<usize> = None;
        let mut best = f64::INFINITY;
        for i in 0..m {
            // A basic artificial (phase 2) sits at zero and must stay there: it blocks any move.
            let blocked = basis[i] >= enter_limit && t[i][enter].abs() > PIVOT_EPS;
            if t[i][enter] > PIVOT_EPS || blocked {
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
        let p = t[r][enter];
        for v in t[r].iter_mut() {
            *v /= p;
        }
        let pivot_row = t[r].clone();
        for (i, row) in t.iter_mut().enumerate() {
            if i != r && row[enter] != 0.0 {
                let f = row[enter];
                for (v, pv) in row.iter_mut().zip(&pivot_row) {
                    *v -= f * pv;
                }
            }
        }
        let f = cost[enter];
        for (v, pv) in cost.iter_mut().zip(&pivot_row) {
            *v -= f * pv;
        }
        basis[r] = enter;
    }
    Err(Stop::Limit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_point_and_rejects_an_empty_set() {
        // x0 + x1 = 1, x0 - x1 = 0.5, x0 <= 2
        let x = find_feasible_point(
            2,
            &[vec![1.0, 1.0], vec![1.0, -1.0]],
            &[1.0, 0.5],
            &[vec![1.0, 0.0]],
            &[2.0],
        )
        .expect("feasible");
        assert!((x[0] - 0.75).abs() < 1e-12 && (x[1] - 0.25).abs() < 1e-12);
        // x0 + x1 = -1 has no non-negative solution
        assert!(find_feasible_point(2, &[vec![1.0, 1.0]], &[-1.0], &[], &[]).is_none());
        // x0 = 3 but x0 <= 2
        assert!(find_feasible_point(1, &[vec![1.0]], &[3.0], &[vec![1.0]], &[2.0]).is_none());
    }

    #[test]
    fn maximises_and_detects_unbounded() {
        // max x0 s.t. x0 + x1 <= 4, x0 - x1 = 1  -> x0 = 2.5
        let r = maximise(
            2,
            &[1.0, 0.0],
            &[vec![1.0, -1.0]],
            &[1.0],
            &[vec![1.0, 1.0]],
            &[4.0],
        );
        match r {
            SmallLpResult::Point(x) => assert!((x[0] - 2.5).abs() < 1e-12),
            other => panic!("{other:?}"),
        }
        let r = maximise(2, &[1.0, 0.0], &[vec![1.0, -1.0]], &[1.0], &[], &[]);
        assert_eq!(r, SmallLpResult::Unbounded);
    }
}
