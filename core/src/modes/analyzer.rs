//! Mode determination (paper section III-D): the public entry point of the mode engine.

use nalgebra::Vector6;
use serde::Serialize;

use super::choice::ModeChoice;
use super::internal_force::excessive_internal_force;
use super::mode::{Mode, enumerate_mode_vectors, mode_string};
use super::stability::{
    Objective, StabilityOutcome, StabilityPoint, solve_stability, solve_stability_dense,
};
use crate::error::{Error, Result};
use crate::lp::SolveLimits;
use crate::mechanics::{Scene, Statics, directions};
use crate::numeric::round_at;

/// Relative tolerance within which two stability values (or force sums) count as tied.
pub const TIE_TOLERANCE: f64 = 1e-6;

/// What happened to one mode vector during determination.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The stability LP was solved.
    Evaluated,
    /// Skipped: a vector with a subset of its force fingers is free of excessive internal force, so by
    /// monotonicity this one cannot do better.
    Pruned,
    /// The position fingers and the environment allow unbounded internal force (eq. 8).
    ExcessiveInternalForce,
    /// No equilibrium exists with these modes (or, for the minimum-force variant, the required
    /// stability cannot be reached).
    Infeasible,
}

/// The result for one mode vector: its modes and what determination did with it.
#[derive(Debug, Clone, PartialEq)]
pub struct Combination {
    /// One mode per finger, in scene order.
    pub modes: Vec<Mode>,
    /// What was done with it, with the stability and forces when it was evaluated.
    pub outcome: Outcome,
}

/// What determination did with one mode vector.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The stability LP was solved.
    Evaluated {
        /// Stability value `z` (radius of the disturbance ball resisted, R-norm: N, with moments
        /// scaled by `sqrt(M J^-1)`).
        stability: f64,
        /// Commanded normal force per finger (N; `None` for position fingers).
        forces: Vec<Option<f64>>,
    },
    /// Skipped by monotonicity (see [`Status::Pruned`]).
    Pruned,
    /// The position fingers and the environment allow unbounded internal force.
    ExcessiveInternalForce,
    /// No equilibrium (or the required stability is unreachable).
    Infeasible,
}

impl Combination {
    /// The status this outcome reports as.
    pub fn status(&self) -> Status {
        match self.outcome {
            Outcome::Evaluated { .. } => Status::Evaluated,
            Outcome::Pruned => Status::Pruned,
            Outcome::ExcessiveInternalForce => Status::ExcessiveInternalForce,
            Outcome::Infeasible => Status::Infeasible,
        }
    }

    /// The stability value, when evaluated.
    pub fn stability(&self) -> Option<f64> {
        match self.outcome {
            Outcome::Evaluated { stability, .. } => Some(stability),
            _ => None,
        }
    }

    /// The commanded forces, when evaluated.
    pub fn forces(&self) -> Option<&[Option<f64>]> {
        match &self.outcome {
            Outcome::Evaluated { forces, .. } => Some(forces),
            _ => None,
        }
    }

    /// The vector as a choice (modes, forces, stability), when evaluated.
    pub fn choice(&self) -> Option<ModeChoice> {
        match &self.outcome {
            Outcome::Evaluated { stability, forces } => Some(ModeChoice {
                modes: self.modes.clone(),
                forces: forces.clone(),
                stability: *stability,
            }),
            _ => None,
        }
    }
}

/// What to determine.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Criterion {
    /// The paper's rule: the largest stability without excessive internal force.
    #[default]
    MaxStability,
    /// The paper's variant: the smallest sum of commanded forces with stability `>= z_min`.
    MinForce {
        /// Required stability value.
        z_min: f64,
    },
}

/// Options of [`Analyzer::determine`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DetermineOptions {
    /// Selection rule.
    pub criterion: Criterion,
    /// Evaluate every mode vector (no pruning).
    pub exhaustive: bool,
    /// Stop with [`Error::Deadline`](crate::Error::Deadline) before the next mode vector's LPs once
    /// this moment has passed (the planner's time limit; `None`: no deadline).
    pub deadline: Option<std::time::Instant>,
}

/// The outcome of mode determination for one scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Determination {
    /// Every mode vector in enumeration order (see [`enumerate_mode_vectors`]).
    pub combinations: Vec<Combination>,
    /// Index into `combinations` of the chosen vector, if any vector is admissible.
    pub best: Option<usize>,
    /// Number of LPs solved.
    pub lp_solves: usize,
}

impl Determination {
    /// The chosen combination.
    pub fn best(&self) -> Option<&Combination> {
        self.best.map(|i| &self.combinations[i])
    }

    /// `true` when a vector was chosen and its stability is positive.
    pub fn stable(&self) -> bool {
        self.best()
            .and_then(Combination::stability)
            .is_some_and(|z| z > 0.0)
    }
}

/// The outcome of evaluating one mode vector.
#[derive(Debug, Clone, PartialEq)]
pub enum Evaluation {
    /// Excessive internal force is possible.
    ExcessiveInternalForce,
    /// No equilibrium (or the required stability is unreachable).
    Infeasible,
    /// Stability value and commanded forces.
    Stable {
        /// Stability value `z`.
        stability: f64,
        /// Commanded normal force per finger (N); `None` for position fingers.
        forces: Vec<Option<f64>>,
    },
}

/// How the stability LP is posed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Strategy {
    /// All 76 directions in one LP (the paper's eq. 5 as written).
    Full,
    /// Directions generated lazily; the answer is verified against all 76 (see `lazy` module docs).
    #[default]
    Lazy,
}

/// The mode engine for one scene: build once, then evaluate mode vectors or determine the best.
#[derive(Debug, Clone)]
pub struct Analyzer {
    scene: Scene,
    statics: Statics,
    directions: Vec<Vector6<f64>>,
    strategy: Strategy,
    limits: SolveLimits,
    /// Reported forces and stabilities are rounded to multiples of `10^round_exponent` N
    /// ([`crate::numeric::force_exponent`] of the scene's force scale).
    round_exponent: i32,
}

/// Decades above the rounding step below which a stability is zero (see `Analyzer::tidy`).
const ZERO_STEPS: i32 = 2;

impl Analyzer {
    /// Prepare the LP data of a validated scene (cone edges, scaled wrenches, directions).
    pub fn new(scene: Scene) -> Analyzer {
        let statics = Statics::new(&scene);
        let round_exponent = crate::numeric::force_exponent(
            crate::numeric::norm(&statics.known).max(scene.largest_force_limit()),
        );
        Analyzer {
            scene,
            statics,
            directions: directions(),
            strategy: Strategy::default(),
            limits: SolveLimits::default(),
            round_exponent,
        }
    }

    /// Choose how the stability LP is posed (the answer is the same; only speed differs).
    pub fn with_strategy(mut self, strategy: Strategy) -> Analyzer {
        self.strategy = strategy;
        self
    }

    /// Limit the LP solver's effort (for tests of the fallbacks: a crippled solver must still give
    /// the normal answer through them). The default is what every tool uses.
    pub fn with_solve_limits(mut self, limits: SolveLimits) -> Analyzer {
        self.limits = limits;
        self
    }

    /// Round solver noise: the stability and forces to multiples of `10^round_exponent` N (ten
    /// digits below the scene's force scale). A stability within [`ZERO_STEPS`] decades of those
    /// steps of zero (1e-8 of the force scale's leading digit, ten times the LPs' accuracy:
    /// [`crate::modes::STABILITY_SLACK`]) is zero, so noise never decides `stable` (a symmetric
    /// pinch came out 1e-11 "stable" for one vector and exactly 0 for another; a scene of 3-edge
    /// cones and friction 0.05 at a 5 N scale, 1.4e-9 with the lazy strategy and 0 with the full
    /// one). A commanded force is kept within `[0, f_max]` of its
    /// finger, so a force at its limit is never written above it (rounding 19.700724677 N to
    /// 19.7007247 N did).
    fn tidy(&self, p: StabilityPoint) -> (f64, Vec<Option<f64>>) {
        let round = |v: f64| round_at(v, self.round_exponent);
        let z = round(p.z);
        (
            if z.abs() < 10f64.powi(self.round_exponent + ZERO_STEPS) {
                0.0
            } else {
                z
            },
            p.forces
                .into_iter()
                .zip(&self.statics.fingers)
                .map(|(f, finger)| f.map(|v| round(v).clamp(0.0, finger.max_normal_force)))
                .collect(),
        )
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The LP data.
    pub fn statics(&self) -> &Statics {
        &self.statics
    }

    /// Number of fingers.
    pub fn finger_count(&self) -> usize {
        self.scene.fingers.len()
    }

    fn stability_lp(
        &self,
        modes: &[Mode],
        objective: Objective,
        fixed: &[Option<f64>],
        solves: &mut usize,
    ) -> Result<StabilityOutcome> {
        let solve = |strategy: Strategy, solves: &mut usize| match strategy {
            Strategy::Full => {
                *solves += 1;
                solve_stability(
                    &self.statics,
                    modes,
                    &self.directions,
                    objective,
                    fixed,
                    self.limits,
                )
            }
            Strategy::Lazy => super::lazy::solve_lazy(
                &self.statics,
                modes,
                &self.directions,
                objective,
                fixed,
                self.limits,
                solves,
            ),
        };
        let outcome = match solve(self.strategy, solves) {
            Ok(o) => o,
            Err(Error::Solver { task, status }) => {
                // Clarabel stopped short even after its retries (see `crate::lp`). In order: "no
                // equilibrium" by a Farkas certificate checked from the scene data (then every mode
                // vector's LP is infeasible), the full 76-direction formulation (if that was not
                // the one tried), the dense simplex on the full LP; only then an error.
                if super::equilibrium::no_equilibrium(&self.statics) {
                    StabilityOutcome::Infeasible
                } else {
                    let mut tried = "no certificate of no equilibrium";
                    let full = match self.strategy {
                        Strategy::Lazy => match solve(Strategy::Full, solves) {
                            Err(Error::Solver { .. }) => {
                                tried = "no certificate of no equilibrium, the full formulation \
                                         stopped short too";
                                None
                            }
                            other => Some(other?),
                        },
                        Strategy::Full => None,
                    };
                    match full {
                        Some(o) => o,
                        None => {
                            *solves += 1;
                            solve_stability_dense(
                                &self.statics,
                                modes,
                                &self.directions,
                                objective,
                                fixed,
                            )
                            .map_err(|dense| Error::Solver {
                                task,
                                status: format!(
                                    "{status}; {tried}; {}",
                                    match dense {
                                        Error::Solver { status, .. } => status,
                                        other => other.to_string(),
                                    }
                                ),
                            })?
                        }
                    }
                }
            }
            Err(e) => return Err(e),
        };
        if outcome == StabilityOutcome::Unbounded {
            return Err(Error::Solver {
                task: format!("stability LP for modes {}", mode_string(modes)),
                status: "unbounded stability: the environment alone immobilises the object".into(),
            });
        }
        Ok(outcome)
    }

    /// Does this mode vector allow excessive internal force (eq. 8)?
    pub fn excessive_internal_force(&self, modes: &[Mode]) -> Result<bool> {
        excessive_internal_force(&self.statics, modes, self.limits)
    }

    /// Stability LP (eq. 5) only, ignoring internal force: the largest `z` and, among the optimal
    /// commands, the smallest force sum. `None` when there is no equilibrium.
    pub fn stability(&self, modes: &[Mode]) -> Result<Option<ModeChoice>> {
        let mut n = 0;
        Ok(
            match self.stability_lp(modes, Objective::MaxStability, &[], &mut n)? {
                StabilityOutcome::Optimal(p) => {
                    let (stability, forces) = self.tidy(p);
                    Some(ModeChoice {
                        modes: modes.to_vec(),
                        forces,
                        stability,
                    })
                }
                _ => None,
            },
        )
    }

    /// The certified stability of given commanded forces (`forces[i]` for each force finger, N).
    pub fn stability_with_forces(
        &self,
        modes: &[Mode],
        forces: &[Option<f64>],
    ) -> Result<Option<f64>> {
        let mut n = 0;
        Ok(
            match self.stability_lp(modes, Objective::FixedForces, forces, &mut n)? {
                StabilityOutcome::Optimal(p) => Some(self.tidy(p).0),
                _ => None,
            },
        )
    }

    /// Evaluate one mode vector: internal-force test, then the stability LP of the criterion.
    pub fn evaluate(&self, modes: &[Mode], criterion: Criterion) -> Result<Evaluation> {
        let mut n = 0;
        self.evaluate_counted(modes, criterion, &mut n)
    }

    fn evaluate_counted(
        &self,
        modes: &[Mode],
        criterion: Criterion,
        solves: &mut usize,
    ) -> Result<Evaluation> {
        *solves += 1;
        if excessive_internal_force(&self.statics, modes, self.limits)? {
            return Ok(Evaluation::ExcessiveInternalForce);
        }
        self.solve_criterion(modes, criterion, solves)
    }

    fn solve_criterion(
        &self,
        modes: &[Mode],
        criterion: Criterion,
        solves: &mut usize,
    ) -> Result<Evaluation> {
        let (objective, fixed_after) = match criterion {
            Criterion::MaxStability => (Objective::MaxStability, false),
            Criterion::MinForce { z_min } => (Objective::MinForce { z_min }, true),
        };
        let point = match self.stability_lp(modes, objective, &[], solves)? {
            StabilityOutcome::Optimal(p) => p,
            _ => return Ok(Evaluation::Infeasible),
        };
        let (mut stability, forces) = self.tidy(point);
        if fixed_after {
            // Report the stability these commands actually certify, not just the bound z_min.
            match self.stability_lp(modes, Objective::FixedForces, &forces, solves)? {
                StabilityOutcome::Optimal(p) => stability = self.tidy(p).0,
                _ => return Ok(Evaluation::Infeasible),
            }
        }
        Ok(Evaluation::Stable { stability, forces })
    }

    /// Determine the control modes: enumerate mode vectors by increasing number of force fingers,
    /// prune with the paper's two monotonicity facts (unless `exhaustive`), and choose by the
    /// criterion. Ties (relative [`TIE_TOLERANCE`]) go to fewer force fingers, then to the earlier
    /// vector in enumeration order.
    ///
    /// The vectors with the same number of force fingers do not prune one another, so each such
    /// level is evaluated in parallel (rayon); the result does not depend on the number of threads.
    pub fn determine(&self, options: &DetermineOptions) -> Result<Determination> {
        let vectors = enumerate_mode_vectors(self.finger_count());
        let mut combinations: Vec<Combination> = Vec::with_capacity(vectors.len());
        let mut solves = 0;
        // Force-finger sets (bit masks) of vectors known to be free of excessive internal force.
        let mut bounded_sets: Vec<u32> = Vec::new();
        let mut rest = vectors.as_slice();
        while let Some(first) = rest.first() {
            let level = rest
                .iter()
                .take_while(|v| force_count(v) == force_count(first))
                .count();
            let (this, next) = rest.split_at(level);
            rest = next;
            // More force fingers than a bounded vector: bounded too (paper fact 2), no
            // internal-force test needed; without `exhaustive` such a vector cannot do better
            // (fact 1) and is skipped.
            let dominated: Vec<bool> = this
                .iter()
                .map(|m| {
                    let mask = force_mask(m);
                    bounded_sets.iter().any(|&u| u & mask == u && u != mask)
                })
                .collect();
            let work: Vec<(&Vec<Mode>, bool)> = this
                .iter()
                .zip(&dominated)
                .filter(|(_, d)| options.exhaustive || !**d)
                .map(|(m, d)| (m, *d))
                .collect();
            let mut evaluated = crate::parallel::map_in_order(&work, usize::MAX, |(modes, d)| {
                self.evaluate_vector(modes, *d, options)
            })
            .into_iter();
            for (modes, d) in this.iter().zip(dominated) {
                let outcome = if options.exhaustive || !d {
                    let (outcome, n) = evaluated.next().expect("one result per vector")?;
                    solves += n;
                    outcome
                } else {
                    Outcome::Pruned
                };
                if !matches!(outcome, Outcome::ExcessiveInternalForce | Outcome::Pruned) {
                    bounded_sets.push(force_mask(modes));
                }
                combinations.push(Combination {
                    modes: modes.clone(),
                    outcome,
                });
            }
        }
        let best = choose(&combinations, options.criterion);
        Ok(Determination {
            combinations,
            best,
            lp_solves: solves,
        })
    }

    /// Evaluate the vectors a pruned determination (`determine` without `exhaustive`) skipped: the
    /// result equals `determine` with `exhaustive` and the same criterion, without solving the
    /// evaluated vectors' LPs again. The skipped vectors are independent and run in parallel.
    pub fn complete(
        &self,
        pruned: Determination,
        options: &DetermineOptions,
    ) -> Result<Determination> {
        let skipped: Vec<usize> = (0..pruned.combinations.len())
            .filter(|&i| pruned.combinations[i].outcome == Outcome::Pruned)
            .collect();
        let results = crate::parallel::map_in_order(&skipped, usize::MAX, |&i| {
            self.evaluate_vector(&pruned.combinations[i].modes, true, options)
        });
        let mut d = pruned;
        for (i, r) in skipped.into_iter().zip(results) {
            let (outcome, n) = r?;
            d.combinations[i].outcome = outcome;
            d.lp_solves += n;
        }
        d.best = choose(&d.combinations, options.criterion);
        Ok(d)
    }

    /// One vector's outcome and LP count; `dominated` vectors skip the internal-force test.
    fn evaluate_vector(
        &self,
        modes: &[Mode],
        dominated: bool,
        options: &DetermineOptions,
    ) -> Result<(Outcome, usize)> {
        if crate::interrupt::must_stop(options.deadline) {
            return Err(crate::Error::Deadline);
        }
        let mut solves = 0;
        let evaluation = if dominated {
            self.solve_criterion(modes, options.criterion, &mut solves)?
        } else {
            self.evaluate_counted(modes, options.criterion, &mut solves)?
        };
        let outcome = match evaluation {
            Evaluation::ExcessiveInternalForce => Outcome::ExcessiveInternalForce,
            Evaluation::Infeasible => Outcome::Infeasible,
            Evaluation::Stable { stability, forces } => Outcome::Evaluated { stability, forces },
        };
        Ok((outcome, solves))
    }
}

fn force_count(modes: &[Mode]) -> usize {
    modes.iter().filter(|m| **m == Mode::Force).count()
}

fn force_mask(modes: &[Mode]) -> u32 {
    modes
        .iter()
        .enumerate()
        .filter(|(_, m)| **m == Mode::Force)
        .fold(0, |acc, (i, _)| acc | (1 << i))
}

fn force_sum(c: &Combination) -> f64 {
    c.forces().into_iter().flatten().flatten().sum()
}

/// Pick the best evaluated combination; `combinations` is in enumeration order, so the first within
/// the tie tolerance of the optimum is the tie winner.
fn choose(combinations: &[Combination], criterion: Criterion) -> Option<usize> {
    let evaluated = || {
        combinations
            .iter()
            .enumerate()
            .filter(|(_, c)| c.status() == Status::Evaluated)
    };
    match criterion {
        Criterion::MaxStability => {
            let zmax = evaluated()
                .filter_map(|(_, c)| c.stability())
                .fold(f64::NEG_INFINITY, f64::max);
            let tol = TIE_TOLERANCE * zmax.abs().max(1e-9);
            evaluated()
                .find(|(_, c)| c.stability().is_some_and(|z| z >= zmax - tol))
                .map(|(i, _)| i)
        }
        Criterion::MinForce { .. } => {
            let fmin = evaluated()
                .map(|(_, c)| force_sum(c))
                .fold(f64::INFINITY, f64::min);
            let tol = TIE_TOLERANCE * fmin.abs().max(1e-9);
            evaluated()
                .find(|(_, c)| force_sum(c) <= fmin + tol)
                .map(|(i, _)| i)
        }
    }
}
