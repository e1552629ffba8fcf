//! Lazy direction generation for the stability LP, exact against the full 76-direction LP.
//!
//! The LP of eq. 5 has one block of variables per direction, coupled only through `z` and the
//! commanded forces. Posing it over a subset `D` of the directions is a relaxation: its optimum
//! `(z_D, f_D)` has `z_D >= z` (or, for the minimum-force variant, a force sum no larger than the
//! full LP's). If every other direction `j` still admits contact forces with `z_D l_j` at the
//! commanded forces `f_D`, the point is feasible for the full LP and therefore optimal for it.
//!
//! That check is a tiny feasibility problem per direction (6 wrench rows plus one row per finger),
//! answered by [`crate::lp::find_feasible_point`] and confirmed by recomputing the residuals from
//! the scene data here. Directions that fail are added to `D` and the relaxed LP is solved again.
//! The check is made at `z_D (1 - VERIFY_SLACK)`, so the returned stability is within
//! `VERIFY_SLACK` (relative) of the full LP's optimum; the tests compare both strategies.

use nalgebra::Vector6;

use super::mode::Mode;
use super::stability::{Objective, StabilityOutcome, StabilityPoint, solve_stability};
use crate::error::Result;
use crate::lp::{SmallLpResult, find_feasible_point, maximise};
use crate::mechanics::Statics;

/// Relative slack of the verification: the lazy optimum is within this fraction of the full one.
pub const VERIFY_SLACK: f64 = 1e-7;

/// Rounds of direction generation before falling back to the full LP.
const MAX_ROUNDS: usize = 12;

/// The dense data of the per-direction feasibility check for one mode vector.
struct Checker<'a> {
    statics: &'a Statics,
    modes: &'a [Mode],
    /// Column-major wrench columns (environment first, then each finger's edges).
    columns: Vec<Vector6<f64>>,
    /// For each finger: the range of its columns.
    finger_ranges: Vec<std::ops::Range<usize>>,
}

impl<'a> Checker<'a> {
    fn new(statics: &'a Statics, modes: &'a [Mode]) -> Self {
        let mut columns = statics.environment_columns.clone();
        let mut finger_ranges = Vec::new();
        for f in &statics.fingers {
            let start = columns.len();
            columns.extend(f.columns.iter().copied());
            finger_ranges.push(start..columns.len());
        }
        Checker {
            statics,
            modes,
            columns,
            finger_ranges,
        }
    }

    /// The system "contact forces balance `target` with the fingers' limits / commands", as dense
    /// rows over the columns, plus optionally a leading free-standing variable `t` whose column is
    /// `ray` (so the wrench rows read `G k - t ray = -target`).
    fn system(
        &self,
        target: &Vector6<f64>,
        ray: Option<&Vector6<f64>>,
        forces: &[Option<f64>],
    ) -> System {
        let off = usize::from(ray.is_some());
        let n = self.columns.len() + off;
        let mut a_eq: Vec<Vec<f64>> = (0..6)
            .map(|r| {
                let mut row = Vec::with_capacity(n);
                if let Some(l) = ray {
                    row.push(-l[r]);
                }
                row.extend(self.columns.iter().map(|c| c[r]));
                row
            })
            .collect();
        let mut b_eq: Vec<f64> = target.iter().copied().collect();
        let mut a_le = Vec::new();
        let mut b_le = Vec::new();
        for (i, finger) in self.statics.fingers.iter().enumerate() {
            let mut row = vec![0.0; n];
            for (c, nc) in self.finger_ranges[i].clone().zip(&finger.normal_components) {
                row[c + off] = *nc;
            }
            match (self.modes[i], forces.get(i).copied().flatten()) {
                (Mode::Force, Some(f)) => {
                    a_eq.push(row);
                    b_eq.push(f);
                }
                _ => {
                    a_le.push(row);
                    b_le.push(finger.max_normal_force);
                }
            }
        }
        System {
            n,
            a_eq,
            b_eq,
            a_le,
            b_le,
        }
    }

    /// Is `z l` resisted with commanded forces `forces`? `true` only with a verified point.
    fn resists(&self, z: f64, l: &Vector6<f64>, forces: &[Option<f64>]) -> bool {
        let sys = self.system(&(l * z - self.statics.known), None, forces);
        let Some(k) = find_feasible_point(sys.n, &sys.a_eq, &sys.b_eq, &sys.a_le, &sys.b_le) else {
            return false;
        };
        // Confirm from the data, independently of the simplex's bookkeeping.
        let scale = 1.0
            + sys
                .b_eq
                .iter()
                .chain(&sys.b_le)
                .fold(0.0f64, |a, b| a.max(b.abs()));
        let tol = 1e-9 * scale;
        let dot = |row: &[f64]| row.iter().zip(&k).map(|(a, b)| a * b).sum::<f64>();
        k.iter().all(|v| *v >= 0.0)
            && sys
                .a_eq
                .iter()
                .zip(&sys.b_eq)
                .all(|(r, b)| (dot(r) - b).abs() <= tol)
            && sys
                .a_le
                .iter()
                .zip(&sys.b_le)
                .all(|(r, b)| dot(r) <= b + tol)
    }

    /// Estimate of how far the ray along `l` reaches into the resisted set (`t` with `t l`
    /// resisted), used only to pick the directions that are likely to bind.
    fn reach(&self, l: &Vector6<f64>, forces: &[Option<f64>]) -> f64 {
        let sys = self.system(&-self.statics.known, Some(l), forces);
        let mut objective = vec![0.0; sys.n];
        objective[0] = 1.0;
        match maximise(
            sys.n, &objective, &sys.a_eq, &sys.b_eq, &sys.a_le, &sys.b_le,
        ) {
            SmallLpResult::Point(x) => x[0],
            SmallLpResult::Unbounded => f64::INFINITY,
            SmallLpResult::NotFound => f64::NEG_INFINITY,
        }
    }
}

struct System {
    n: usize,
    a_eq: Vec<Vec<f64>>,
    b_eq: Vec<f64>,
    a_le: Vec<Vec<f64>>,
    b_le: Vec<f64>,
}

/// Directions whose estimated reach is within this factor of the smallest start the relaxed LP.
const SEED_RATIO: f64 = 1.05;
/// At most this many seed directions.
const SEED_MAX: usize = 16;
/// At most this many violated directions are added per round.
const ADD_MAX: usize = 4;

/// The directions likely to bind at the commanded forces `forces`, most binding first.
fn seed_directions(
    checker: &Checker<'_>,
    dirs: &[Vector6<f64>],
    forces: &[Option<f64>],
) -> Vec<usize> {
    let mut reach: Vec<(f64, usize)> = dirs
        .iter()
        .enumerate()
        .map(|(j, l)| (checker.reach(l, forces), j))
        .collect();
    reach.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let min = reach[0].0;
    let limit = if min > 0.0 { min * SEED_RATIO } else { min };
    let mut seeds: Vec<usize> = reach
        .iter()
        .take_while(|(t, _)| *t <= limit)
        .map(|(_, j)| *j)
        .take(SEED_MAX)
        .collect();
    if seeds.is_empty() {
        seeds.push(reach[0].1);
    }
    seeds
}

/// Solve eq. 5 (or a variant) over all `dirs`, generating them lazily. Counts LP solves in `solves`.
pub(crate) fn solve_lazy(
    statics: &Statics,
    modes: &[Mode],
    dirs: &[Vector6<f64>],
    objective: Objective,
    fixed: &[Option<f64>],
    solves: &mut usize,
) -> Result<StabilityOutcome> {
    let checker = Checker::new(statics, modes);
    // Seed with the directions that bind at a first guess of the commands (the fixed ones, else
    // half the limits); the relaxed LP then moves the commands and the check adds what it misses.
    let guess: Vec<Option<f64>> = match objective {
        Objective::FixedForces => fixed.to_vec(),
        _ => modes
            .iter()
            .zip(&statics.fingers)
            .map(|(m, f)| (*m == Mode::Force).then_some(0.5 * f.max_normal_force))
            .collect(),
    };
    let mut active = seed_directions(&checker, dirs, &guess);
    for _ in 0..MAX_ROUNDS {
        let subset: Vec<Vector6<f64>> = active.iter().map(|&j| dirs[j]).collect();
        *solves += 1;
        let point = match solve_stability(statics, modes, &subset, objective, fixed)? {
            StabilityOutcome::Optimal(p) => p,
            StabilityOutcome::Infeasible => return Ok(StabilityOutcome::Infeasible),
            StabilityOutcome::Unbounded => {
                // Too few directions to bound z: add the 12 axis directions (a positively
                // spanning set) and try again.
                for j in 0..12.min(dirs.len()) {
                    if !active.contains(&j) {
                        active.push(j);
                    }
                }
                continue;
            }
        };
        let z_needed = match objective {
            Objective::MinForce { z_min } => z_min,
            _ => point.z,
        };
        let z_check = z_needed - VERIFY_SLACK * z_needed.abs();
        let forces = forces_for_check(&point, objective, fixed);
        let violated: Vec<usize> = (0..dirs.len())
            .filter(|j| !active.contains(j))
            .filter(|&j| !checker.resists(z_check, &dirs[j], &forces))
            .collect();
        if violated.is_empty() {
            return Ok(StabilityOutcome::Optimal(point));
        }
        // Add the most violated directions first (smallest reach at the new commands).
        let mut ranked: Vec<(f64, usize)> = violated
            .into_iter()
            .map(|j| (checker.reach(&dirs[j], &forces), j))
            .collect();
        ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        active.extend(ranked.iter().take(ADD_MAX).map(|(_, j)| *j));
    }
    *solves += 1;
    solve_stability(statics, modes, dirs, objective, fixed)
}

fn forces_for_check(
    point: &StabilityPoint,
    objective: Objective,
    fixed: &[Option<f64>],
) -> Vec<Option<f64>> {
    match objective {
        Objective::FixedForces => fixed.to_vec(),
        _ => point.forces.clone(),
    }
}
