//! The all-position bound and the cuts it leaves behind.
//!
//! Making a finger force-controlled adds constraints to the stability LP and never raises `z`, so the
//! all-position vector without the internal-force test bounds every mode vector of a finger set from
//! above. Its value reaches `z_min` exactly when, for each of the 76 directions `l_j`, the wrench
//! `t_j = z_min l_j - U Q_known` is a combination of the environment's cone edges (any magnitude) and
//! the fingers' cone edges (normal force at most `f_max` each): a tiny feasibility system per
//! direction, answered by the dense simplex.
//!
//! When a direction has no solution the simplex returns a Farkas vector `y` (checked from the data):
//! `y . a <= 0` for every environment column and `y . t_j > sum_i h_i(y)`, where
//! `h_i(y) = f_max,i max(0, max_e y . a_ie / nu_ie)` is the support function of finger `i`'s bounded
//! cone. The inequality `sum_{i in S} h_i(y) >= y . t_j` is then a necessary condition for *any* finger
//! set `S` at this instant, so the same vector rejects, with a few additions, every other set that
//! is no better along `y` (a Benders cut). The placement module keeps these cuts per motion.

use nalgebra::Vector6;

use crate::lp::Basis;
use crate::mechanics::{FingerColumns, Statics, directions};

/// A necessary condition on finger sets at one instant: `sum_{i in S} gains[i] >= rhs`.
#[derive(Debug, Clone)]
pub struct Cut {
    /// `h_i(y)` of every candidate (N, scaled wrench units).
    pub gains: Vec<f64>,
    /// `top[r]`: the sum of the `r` largest gains (`r = 0..=4`).
    pub top: [f64; 5],
    /// `y . t_j`.
    pub rhs: f64,
    /// Numerical slack: a set is rejected only when it misses `rhs` by more than this.
    pub tol: f64,
}

impl Cut {
    /// Build the cut of Farkas vector `y` (wrench part) for target `t`.
    pub fn new(y: &Vector6<f64>, t: &Vector6<f64>, candidates: &[FingerColumns]) -> Cut {
        let gains: Vec<f64> = candidates.iter().map(|c| gain(y, c)).collect();
        let mut sorted = gains.clone();
        sorted.sort_by(|a, b| b.total_cmp(a));
        let mut top = [0.0; 5];
        for r in 1..5 {
            top[r] = top[r - 1] + sorted.get(r - 1).copied().unwrap_or(0.0);
        }
        let rhs = y.dot(t);
        Cut {
            tol: 1e-8 * (rhs.abs() + y.norm() * t.norm() + top[4]) + 1e-12,
            gains,
            top,
            rhs,
        }
    }

    /// Can a set with gain `partial` so far and `remaining` more fingers still meet the cut?
    pub fn may_pass(&self, partial: f64, remaining: usize) -> bool {
        partial + self.top[remaining.min(4)] >= self.rhs - self.tol
    }
}

/// `h(y) = f_max max(0, max_e y . a_e / nu_e)`: the largest value of `y . w` over the wrenches `w` a
/// finger can apply within its normal-force limit.
pub fn gain(y: &Vector6<f64>, f: &FingerColumns) -> f64 {
    let best = f
        .columns
        .iter()
        .zip(&f.normal_components)
        .map(|(a, nu)| y.dot(a) / nu.max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max);
    f.max_normal_force * best
}

/// The all-position check of one instant.
#[derive(Debug, Clone)]
pub struct InstantBound {
    environment: Vec<Vector6<f64>>,
    targets: Vec<Vector6<f64>>,
    /// Direction indices, the one that failed most recently first.
    order: Vec<usize>,
}

/// What the all-position check found for one finger set at one instant.
#[derive(Debug, Clone)]
pub enum BoundOutcome {
    /// Every direction is resisted at `z_min`: the set may be admissible.
    Passes,
    /// A direction is not resisted: the set is not admissible at this instant, and the cut rejects
    /// others too.
    Fails(Cut),
    /// A direction could be neither solved nor refuted by the simplex: let the mode engine decide.
    Unknown,
}

impl InstantBound {
    /// The check at stability `z_min` for the scene data of an instant (its fingers are ignored).
    pub fn new(statics: &Statics, z_min: f64) -> InstantBound {
        let targets = directions()
            .iter()
            .map(|l| l * z_min - statics.known)
            .collect::<Vec<_>>();
        InstantBound {
            environment: statics.environment_columns.clone(),
            order: (0..targets.len()).collect(),
            targets,
        }
    }

    /// Check the fingers `set` (columns of the candidates); `candidates` gives every candidate's
    /// columns for the cut.
    pub fn check(&mut self, set: &[&FingerColumns], candidates: &[FingerColumns]) -> BoundOutcome {
        let (system, b_le) = crate::modes::contact_system(&self.environment, set);
        let mut bases: Vec<Basis> = Vec::new();
        let mut unknown = false;
        for pos in 0..self.order.len() {
            let j = self.order[pos];
            let t = self.targets[j];
            let b_eq = t.as_slice();
            let reused = bases.iter().any(|b| {
                system
                    .point_from_basis(b, b_eq, &b_le)
                    .is_ok_and(|x| system.satisfies(&x, b_eq, &b_le))
            });
            if reused {
                continue;
            }
            match system.decide(b_eq, &b_le) {
                Ok((_, basis)) => bases.extend(basis),
                Err(Some(y)) => {
                    self.order[..=pos].rotate_right(1);
                    let y = Vector6::from_column_slice(&y[..6]);
                    return BoundOutcome::Fails(Cut::new(&y, &t, candidates));
                }
                Err(None) => unknown = true,
            }
        }
        if unknown {
            BoundOutcome::Unknown
        } else {
            BoundOutcome::Passes
        }
    }
}
