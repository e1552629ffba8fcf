//! Lazy direction generation for the stability LP, exact against the full 76-direction LP.
//!
//! The LP of eq. 5 has one block of variables per direction, coupled only through `z` and the
//! commanded forces. Posing it over a subset `D` of the directions is a relaxation: its optimum
//! `(z_D, f_D)` has `z_D >= z` (or, for the minimum-force variant, a force sum no larger than the
//! full LP's). If every other direction `j` still admits contact forces with `z_D l_j` at the
//! commanded forces `f_D`, the point is feasible for the full LP and therefore optimal for it.
//!
//! That check is a tiny feasibility problem per direction (6 wrench rows plus one row per finger),
//! answered by [`crate::lp::DenseSystem`] (re-using bases across directions) and confirmed by
//! recomputing the residuals from the scene data here. Directions that fail are added to `D` and
//! the relaxed LP is solved again. `D` starts from the directions that bind at a first guess of the
//! commands (the fixed ones, else half the limits). The check is made at `z_D (1 - VERIFY_SLACK)`,
//! so the returned stability is within `VERIFY_SLACK` (relative) of the full LP's optimum; the
//! property tests compare both strategies.
//!
//! The relaxed LP is small (a few directions), so it is first solved by the dense simplex. Its
//! optimum is taken as the relaxation's only with a certificate checked from the data: the final
//! basis's point satisfies the rows and its duals satisfy the dual constraints with a duality gap of
//! a relative `1e-9` ([`crate::lp::DenseSystem::maximise_certified`]). Most stability LPs of a
//! plan end there (on the `plans/` tasks, about half of the Clarabel solves are saved and the
//! planner runs 1.4-2x faster); where the simplex gives no certificate, or no dense point passes
//! the check within its rounds, Clarabel solves the relaxation as before.

use std::cell::RefCell;

use nalgebra::Vector6;

use super::mode::Mode;
use super::stability::{Objective, StabilityOutcome, StabilityPoint, build, solve_stability};
use crate::error::Result;
use crate::lp::{Basis, DenseProgram, DenseSystem, Failure, SmallLpResult, SolveLimits};
use crate::mechanics::Statics;

/// Relative slack of the verification: the lazy optimum is within this fraction of the full one.
pub const VERIFY_SLACK: f64 = 1e-7;

/// Rounds of direction generation before falling back to the full LP.
const MAX_ROUNDS: usize = 12;
/// Directions whose estimated reach is within this factor of the smallest start the relaxed LP.
const SEED_RATIO: f64 = 1.05;
/// At most this many seed directions.
const SEED_MAX: usize = 2;
/// At most this many violated directions are added per round.
const ADD_MAX: usize = 4;
/// Rounds of the heuristic (dense simplex) phase.
const SMALL_ROUNDS: usize = 12;
/// Directions added per heuristic round.
const SMALL_ADD: usize = 1;
/// Slack of the heuristic phase's check (looser than the final one: it only picks directions).
const SMALL_SLACK: f64 = 1e-6;
/// Bases kept for re-use by the feasibility check (24 rather than 8: 2.4% fewer instructions on
/// plans/tall_box_pivot, callgrind, the same plan).
const POOL_SIZE: usize = 24;

/// The per-direction checks of one mode vector: "is the wrench `t` resisted at these commands?"
struct Checker<'a> {
    statics: &'a Statics,
    /// Rows: 6 wrench rows `G k = target`, then one row per force finger (`n . k = f`); `<=` rows:
    /// one per position finger (`n . k <= f_max`).
    system: DenseSystem,
    /// The same with a leading variable `t` and wrench rows `G k - t l = -q` (column filled per call).
    ray_system: RefCell<DenseSystem>,
    force_fingers: Vec<usize>,
    position_limits: Vec<f64>,
    pool: RefCell<Vec<Basis>>,
}

impl<'a> Checker<'a> {
    fn new(statics: &'a Statics, modes: &[Mode]) -> Self {
        let mut columns = statics.environment_columns.clone();
        let mut finger_ranges = Vec::new();
        for f in &statics.fingers {
            let start = columns.len();
            columns.extend(f.columns.iter().copied());
            finger_ranges.push(start..columns.len());
        }
        let n = columns.len();
        let mut a_eq: Vec<Vec<f64>> = (0..6)
            .map(|r| columns.iter().map(|c| c[r]).collect())
            .collect();
        let mut a_le = Vec::new();
        let mut force_fingers = Vec::new();
        let mut position_limits = Vec::new();
        for (i, finger) in statics.fingers.iter().enumerate() {
            let mut row = vec![0.0; n];
            for (c, nc) in finger_ranges[i].clone().zip(&finger.normal_components) {
                row[c] = *nc;
            }
            if modes[i] == Mode::Force {
                a_eq.push(row);
                force_fingers.push(i);
            } else {
                a_le.push(row);
                position_limits.push(finger.max_normal_force);
            }
        }
        let system = DenseSystem { n, a_eq, a_le };
        let with_t = |rows: &[Vec<f64>]| -> Vec<Vec<f64>> {
            rows.iter()
                .map(|r| std::iter::once(0.0).chain(r.iter().copied()).collect())
                .collect()
        };
        let ray_system = DenseSystem {
            n: n + 1,
            a_eq: with_t(&system.a_eq),
            a_le: with_t(&system.a_le),
        };
        Checker {
            statics,
            system,
            ray_system: RefCell::new(ray_system),
            force_fingers,
            position_limits,
            pool: RefCell::new(Vec::new()),
        }
    }

    fn rhs(&self, target: &Vector6<f64>, forces: &[Option<f64>]) -> Vec<f64> {
        let mut b: Vec<f64> = target.iter().copied().collect();
        b.extend(
            self.force_fingers
                .iter()
                .map(|&i| forces.get(i).copied().flatten().unwrap_or(0.0)),
        );
        b
    }

    /// Does `k` satisfy the system (checked from the data, independently of how it was found)?
    fn satisfies(&self, k: &[f64], b_eq: &[f64]) -> bool {
        // Relative to the data (no absolute floor): the same verdict in any units of force.
        let tol = 1e-9 * crate::lp::data_scale(b_eq.iter().chain(&self.position_limits));
        let dot = |row: &[f64]| row.iter().zip(k).map(|(a, b)| a * b).sum::<f64>();
        k.iter().all(|v| *v >= 0.0)
            && self
                .system
                .a_eq
                .iter()
                .zip(b_eq)
                .all(|(r, b)| (dot(r) - b).abs() <= tol)
            && self
                .system
                .a_le
                .iter()
                .zip(&self.position_limits)
                .all(|(r, b)| dot(r) <= b + tol)
    }

    /// Is `z l` resisted with commanded forces `forces`? `Ok` only with a verified point; otherwise
    /// the simplex's infeasibility measure (larger = more violated; infinite when unknown).
    fn resists(
        &self,
        z: f64,
        l: &Vector6<f64>,
        forces: &[Option<f64>],
    ) -> std::result::Result<(), f64> {
        let b_eq = self.rhs(&(l * z - self.statics.known), forces);
        let b_le = &self.position_limits;
        let mut pool = self.pool.borrow_mut();
        // The basis nearest to serving these right-hand sides, to start from if none does.
        let mut nearest: Option<(f64, usize)> = None;
        for i in 0..pool.len() {
            match self.system.point_from_basis(&pool[i], &b_eq, b_le) {
                Ok(k) if self.satisfies(&k, &b_eq) => {
                    // Most recently useful first.
                    let hit = pool.remove(i);
                    pool.insert(0, hit);
                    return Ok(());
                }
                Ok(_) => {}
                Err(negative) => {
                    if nearest.is_none_or(|(best, _)| negative < best) {
                        nearest = Some((negative, i));
                    }
                }
            }
        }
        // A warm start's point carries its start's rounding: one that fails the check is looked
        // for again from scratch.
        let found = match nearest {
            Some((_, i)) => match self.system.find_point_from(&pool[i], &b_eq, b_le) {
                Ok((k, _)) if !self.satisfies(&k, &b_eq) => self.system.find_point(&b_eq, b_le),
                other => other,
            },
            None => self.system.find_point(&b_eq, b_le),
        };
        let (k, basis) = match found {
            Ok(found) => found,
            Err(Failure::Infeasible(v)) => return Err(v),
            Err(Failure::PivotLimit | Failure::TooLarge) => return Err(f64::INFINITY),
        };
        if !self.satisfies(&k, &b_eq) {
            return Err(f64::INFINITY);
        }
        if let Some(b) = basis {
            pool.insert(0, b);
            pool.truncate(POOL_SIZE);
        }
        Ok(())
    }

    /// The directions (outside `active`) not resisted at `z` and `forces`, most violated first.
    fn violated(
        &self,
        dirs: &[Vector6<f64>],
        active: &[usize],
        z: f64,
        forces: &[Option<f64>],
    ) -> Vec<usize> {
        let mut v: Vec<(f64, usize)> = (0..dirs.len())
            .filter(|j| !active.contains(j))
            .filter_map(|j| self.resists(z, &dirs[j], forces).err().map(|e| (e, j)))
            .collect();
        v.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        v.into_iter().map(|(_, j)| j).collect()
    }

    /// Estimate of how far the ray along `l` reaches into the resisted set (`t` with `t l`
    /// resisted), used only to pick the directions that are likely to bind.
    fn reach(&self, l: &Vector6<f64>, forces: &[Option<f64>]) -> f64 {
        let mut sys = self.ray_system.borrow_mut();
        for r in 0..6 {
            sys.a_eq[r][0] = -l[r];
        }
        let b_eq = self.rhs(&-self.statics.known, forces);
        let mut objective = vec![0.0; sys.n];
        objective[0] = 1.0;
        match sys.maximise(&objective, &b_eq, &self.position_limits) {
            SmallLpResult::Point(x) => x[0],
            SmallLpResult::Unbounded => f64::INFINITY,
            SmallLpResult::NotFound => f64::NEG_INFINITY,
        }
    }

    /// Directions of `candidates` ranked by reach at `forces`, smallest (most binding) first.
    fn ranked(
        &self,
        dirs: &[Vector6<f64>],
        candidates: impl Iterator<Item = usize>,
        forces: &[Option<f64>],
    ) -> Vec<(f64, usize)> {
        let mut reach: Vec<(f64, usize)> = candidates
            .map(|j| (self.reach(&dirs[j], forces), j))
            .collect();
        reach.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        reach
    }
}

/// The directions likely to bind at the commands `forces`, most binding first.
fn seed_directions(
    checker: &Checker<'_>,
    dirs: &[Vector6<f64>],
    forces: &[Option<f64>],
) -> Vec<usize> {
    // Exact reaches of the 12 axis directions only; then the other directions are merely checked at
    // the smallest axis reach: those not resisted there bind first, the most violated first.
    let axes = 12.min(dirs.len());
    let reach = checker.ranked(dirs, 0..axes, forces);
    let min = reach[0].0;
    if min.is_finite() && min > 0.0 && dirs.len() > axes {
        let axis_set: Vec<usize> = (0..axes).collect();
        let violated = checker.violated(dirs, &axis_set, min, forces);
        if !violated.is_empty() {
            return violated.into_iter().take(SEED_MAX).collect();
        }
    }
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
    limits: SolveLimits,
    solves: &mut usize,
) -> Result<StabilityOutcome> {
    let checker = Checker::new(statics, modes);
    let guess: Vec<Option<f64>> = match objective {
        Objective::FixedForces => fixed.to_vec(),
        _ => modes
            .iter()
            .zip(&statics.fingers)
            .map(|(m, f)| (*m == Mode::Force).then_some(0.5 * f.max_normal_force))
            .collect(),
    };
    let mut active = seed_directions(&checker, dirs, &guess);
    if let Some(point) = grow_with_small_master(
        &checker,
        statics,
        modes,
        dirs,
        objective,
        fixed,
        &mut active,
    ) {
        // Answered by a certified dense solve: one LP, as a Clarabel answer would be.
        *solves += 1;
        return Ok(StabilityOutcome::Optimal(point));
    }
    for _ in 0..MAX_ROUNDS {
        let subset: Vec<Vector6<f64>> = active.iter().map(|&j| dirs[j]).collect();
        *solves += 1;
        let point = match solve_stability(statics, modes, &subset, objective, fixed, limits)? {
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
        let violated = checker.violated(dirs, &active, z_check, &forces);
        if violated.is_empty() {
            return Ok(StabilityOutcome::Optimal(point));
        }
        active.extend(violated.into_iter().take(ADD_MAX));
    }
    *solves += 1;
    solve_stability(statics, modes, dirs, objective, fixed, limits)
}

/// Dense phase: solve the relaxed LP with the dense simplex (cheap while `active` is small) and add
/// the most violated direction until its point passes the check. When the relaxed optimum is
/// certified (duals checked from the data, [`DenseProgram::minimise`]) and passes the
/// final check at [`VERIFY_SLACK`], it is the answer, exactly as a Clarabel optimum of the same
/// relaxation would be (module docs). Otherwise this only chooses `active`, and the answer comes
/// from Clarabel and the verification in [`solve_lazy`].
fn grow_with_small_master(
    checker: &Checker<'_>,
    statics: &Statics,
    modes: &[Mode],
    dirs: &[Vector6<f64>],
    objective: Objective,
    fixed: &[Option<f64>],
    active: &mut Vec<usize>,
) -> Option<StabilityPoint> {
    for _ in 0..SMALL_ROUNDS {
        let subset: Vec<Vector6<f64>> = active.iter().map(|&j| dirs[j]).collect();
        let (lp, layout) = build(statics, modes, &subset, objective, fixed);
        let dense = DenseProgram::new(&lp);
        let (SmallLpResult::Point(x), certified) = dense.minimise() else {
            return None;
        };
        let point = StabilityPoint {
            z: x[layout.z],
            forces: layout.force.iter().map(|f| f.map(|v| x[v])).collect(),
        };
        let z_needed = match objective {
            Objective::MinForce { z_min } => z_min,
            _ => point.z,
        };
        let slack = if certified { VERIFY_SLACK } else { SMALL_SLACK };
        let z_check = z_needed - slack * z_needed.abs();
        let forces = forces_for_check(&point, objective, fixed);
        let violated = checker.violated(dirs, active, z_check, &forces);
        if violated.is_empty() {
            return certified.then_some(point);
        }
        active.extend(violated.into_iter().take(SMALL_ADD));
    }
    None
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
