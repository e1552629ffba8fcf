//! The stability LP (paper eq. 5) for one mode vector, posed over any subset of the 76 directions.

use nalgebra::Vector6;

use super::mode::Mode;
use crate::error::Result;
use crate::lp::{self, LinearProgram, LpOutcome, Row, SolveLimits};
use crate::mechanics::Statics;

/// Weight (per newton of commanded force) of the tie-break term in `Objective::MaxStability`:
/// the LP maximises `z - TIE_WEIGHT * sum f_com`. An LP has finitely many vertices, so for a small
/// enough weight this is exactly the lexicographic optimum (largest `z`, then smallest force sum);
/// `1e-7` costs at most `1e-7 * sum f_max` of `z` in the worst case.
pub const TIE_WEIGHT: f64 = 1e-7;

/// What the LP optimises.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Objective {
    /// Maximise the stability value `z`; among optimal points prefer the smallest sum of commanded
    /// forces (see [`TIE_WEIGHT`]).
    MaxStability,
    /// Minimise the sum of commanded forces subject to `z >= z_min`.
    MinForce { z_min: f64 },
    /// Maximise `z` with every commanded force fixed (the certified value of given commands).
    FixedForces,
}

/// An optimal point of the stability LP.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct StabilityPoint {
    /// Stability value `z` (R-norm radius of the resisted disturbance ball).
    pub z: f64,
    /// Commanded normal force per finger (N); `None` for position fingers.
    pub forces: Vec<Option<f64>>,
}

/// Outcome of one stability LP.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum StabilityOutcome {
    Optimal(StabilityPoint),
    /// No equilibrium exists for these modes (even without disturbance).
    Infeasible,
    /// `z` is unbounded over the given directions (cannot happen over a positively spanning set
    /// unless the environment alone immobilises the object).
    Unbounded,
}

/// Layout of the variables of one stability LP.
pub(crate) struct Layout {
    pub(crate) z: usize,
    pub(crate) force: Vec<Option<usize>>,
}

/// Build eq. 5 over the directions `dirs`. With [`Objective::FixedForces`], `fixed` gives the commanded
/// forces (indexed by finger).
pub(crate) fn build(
    statics: &Statics,
    modes: &[Mode],
    dirs: &[Vector6<f64>],
    objective: Objective,
    fixed: &[Option<f64>],
) -> (LinearProgram, Layout) {
    let mut lp = LinearProgram::default();
    let z_cost = match objective {
        Objective::MaxStability | Objective::FixedForces => -1.0,
        Objective::MinForce { .. } => 0.0,
    };
    let z = lp.add_variable(z_cost, false);
    let f_cost = match objective {
        Objective::MaxStability => TIE_WEIGHT,
        Objective::MinForce { .. } => 1.0,
        Objective::FixedForces => 0.0,
    };
    let force: Vec<Option<usize>> = modes
        .iter()
        .map(|m| (*m == Mode::Force).then(|| lp.add_variable(f_cost, true)))
        .collect();
    for (i, f) in force.iter().enumerate() {
        if let Some(fv) = *f {
            match (objective, fixed.get(i).copied().flatten()) {
                (Objective::FixedForces, Some(value)) => lp.add_eq(vec![(fv, 1.0)], value),
                _ => lp.add_le(vec![(fv, 1.0)], statics.fingers[i].max_normal_force),
            }
        }
    }
    if let Objective::MinForce { z_min } = objective {
        lp.add_le(vec![(z, -1.0)], -z_min);
    }
    let n_env = statics.environment_columns.len();
    for l in dirs {
        let env0 = lp.add_nonnegative(n_env);
        let mut rows: [Row; 6] = Default::default();
        for (r, row) in rows.iter_mut().enumerate() {
            if l[r] != 0.0 {
                row.push((z, l[r]));
            }
        }
        for (c, col) in statics.environment_columns.iter().enumerate() {
            for (r, row) in rows.iter_mut().enumerate() {
                if col[r] != 0.0 {
                    row.push((env0 + c, -col[r]));
                }
            }
        }
        for (i, finger) in statics.fingers.iter().enumerate() {
            let k0 = lp.add_nonnegative(finger.columns.len());
            for (c, col) in finger.columns.iter().enumerate() {
                for (r, row) in rows.iter_mut().enumerate() {
                    if col[r] != 0.0 {
                        row.push((k0 + c, -col[r]));
                    }
                }
            }
            let mut normal: Row = finger
                .normal_components
                .iter()
                .enumerate()
                .map(|(c, nc)| (k0 + c, *nc))
                .collect();
            match force[i] {
                Some(fv) => {
                    normal.push((fv, -1.0));
                    lp.add_eq(normal, 0.0);
                }
                None => lp.add_le(normal, finger.max_normal_force),
            }
        }
        for (r, row) in rows.into_iter().enumerate() {
            lp.add_eq(row, statics.known[r]);
        }
    }
    (lp, Layout { z, force })
}

/// Solve eq. 5 (or one of its variants) over the directions `dirs` with Clarabel (in the scaled
/// units and with the checked verdicts and retries of [`crate::lp::solve_with`]).
pub(crate) fn solve_stability(
    statics: &Statics,
    modes: &[Mode],
    dirs: &[Vector6<f64>],
    objective: Objective,
    fixed: &[Option<f64>],
    limits: SolveLimits,
) -> Result<StabilityOutcome> {
    let (lp, layout) = build(statics, modes, dirs, objective, fixed);
    let task = task(modes);
    Ok(outcome(lp::solve_with(&lp, &task, limits)?, &layout))
}

/// The same LP solved by the dense simplex ([`crate::lp::solve_dense`]): the last fallback.
pub(crate) fn solve_stability_dense(
    statics: &Statics,
    modes: &[Mode],
    dirs: &[Vector6<f64>],
    objective: Objective,
    fixed: &[Option<f64>],
) -> Result<StabilityOutcome> {
    let (lp, layout) = build(statics, modes, dirs, objective, fixed);
    Ok(outcome(lp::solve_dense(&lp, &task(modes))?, &layout))
}

fn task(modes: &[Mode]) -> String {
    format!("stability LP for modes {}", super::mode::mode_string(modes))
}

fn outcome(lp: LpOutcome, layout: &Layout) -> StabilityOutcome {
    match lp {
        LpOutcome::Optimal { x, .. } => StabilityOutcome::Optimal(StabilityPoint {
            z: x[layout.z],
            forces: layout.force.iter().map(|f| f.map(|v| x[v])).collect(),
        }),
        LpOutcome::Infeasible => StabilityOutcome::Infeasible,
        LpOutcome::Unbounded => StabilityOutcome::Unbounded,
    }
}
