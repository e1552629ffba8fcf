//! The mode engine's verdict on one instant with one finger set: every admissible mode vector.
//!
//! Deciding whether a set is admissible needs only the pruned determination (the paper's two
//! monotonicity facts: a vector with more force fingers than one free of excessive internal force
//! cannot be more stable, so the best vector is among those the pruning keeps). A plan needs more:
//! every admissible vector, among which the assignment minimises mode switches and the execution
//! model chooses. So the placer keeps the [`Screening`] of each admitted set and completes it into
//! a [`Certificate`] only for the sets a plan is assigned from ([`Screening::complete`]); the
//! result equals [`certify`]'s.

use crate::error::Result;
use crate::mechanics::Scene;
use crate::modes::{
    Analyzer, Combination, Determination, DetermineOptions, Mode, ModeChoice, Outcome,
    meets_stability,
};

/// What the mode engine found for one scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// The admissible mode vectors (stable, reaching the required stability), in enumeration order.
    pub choices: Vec<ModeChoice>,
    /// The best stability of any vector without excessive internal force (`None`: no equilibrium).
    pub best: Option<f64>,
    /// LPs solved.
    pub lp_solves: usize,
}

/// The pruned determination of one scene: whether some mode vector reaches the required
/// stability, and the best stability (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Screening {
    pruned: Determination,
    /// The best stability of any vector without excessive internal force (`None`: no equilibrium).
    pub best: Option<f64>,
    /// LPs solved.
    pub lp_solves: usize,
}

impl Screening {
    /// The pruned determination of `analyzer`'s scene. With a `deadline`, the engine stops with
    /// [`Error::Deadline`](crate::Error::Deadline) once it has passed (checked before each mode
    /// vector).
    pub fn of(analyzer: &Analyzer, deadline: Option<std::time::Instant>) -> Result<Screening> {
        let pruned = analyzer.determine(&DetermineOptions {
            deadline,
            ..Default::default()
        })?;
        Ok(Screening {
            best: pruned.best().and_then(Combination::stability),
            lp_solves: pruned.lp_solves,
            pruned,
        })
    }

    /// The screening of a scene whose LPs the solver could not decide: nothing admissible.
    pub fn unsolved() -> Screening {
        Screening {
            pruned: Determination {
                combinations: Vec::new(),
                best: None,
                lp_solves: 0,
            },
            best: None,
            lp_solves: 0,
        }
    }

    /// Whether some vector reaches required stability `min` (the best is the maximum).
    pub fn admits(&self, min: f64) -> bool {
        self.best.is_some_and(|z| meets_stability(z, min))
    }

    /// Every admissible vector at required stability `min`: the vectors the pruning skipped are
    /// evaluated (`analyzer` must be the one of [`Screening::of`]). The certificate's `lp_solves`
    /// counts the screening's LPs too.
    pub fn complete(
        self,
        analyzer: &Analyzer,
        min: f64,
        deadline: Option<std::time::Instant>,
    ) -> Result<Certificate> {
        if !self.admits(min) {
            return Ok(Certificate {
                choices: Vec::new(),
                best: self.best,
                lp_solves: self.lp_solves,
            });
        }
        let d = analyzer.complete(
            self.pruned,
            &DetermineOptions {
                deadline,
                ..Default::default()
            },
        )?;
        Ok(Certificate {
            choices: admissible(&d, min),
            best: self.best,
            lp_solves: d.lp_solves,
        })
    }

    /// Per mode vector of the screened scene (in enumeration order, with its modes): an upper
    /// bound of its stability if it may be admissible at required stability `min`, `None` if it
    /// cannot be. An evaluated vector's bound is its stability; a vector the pruning skipped is no
    /// more stable than any evaluated vector whose force fingers are a subset of its own (the
    /// paper's first monotonicity fact: a position finger can exert whatever a force finger is
    /// commanded), and has no equilibrium if such a vector has none.
    pub fn stability_bounds(&self, min: f64) -> Vec<(&[Mode], Option<f64>)> {
        let combos = &self.pruned.combinations;
        let mask = |m: &[Mode]| -> u32 {
            m.iter()
                .enumerate()
                .filter(|(_, m)| **m == Mode::Force)
                .fold(0, |acc, (i, _)| acc | (1 << i))
        };
        combos
            .iter()
            .map(|c| {
                let bound = match c.outcome {
                    Outcome::Evaluated { stability, .. } => Some(stability),
                    Outcome::Pruned => {
                        let own = mask(&c.modes);
                        combos
                            .iter()
                            .filter(|u| {
                                let sub = mask(&u.modes);
                                sub & own == sub && sub != own
                            })
                            .try_fold(f64::INFINITY, |z, u| match u.outcome {
                                Outcome::Evaluated { stability, .. } => Some(z.min(stability)),
                                Outcome::Infeasible => None,
                                _ => Some(z),
                            })
                    }
                    Outcome::ExcessiveInternalForce | Outcome::Infeasible => None,
                };
                (
                    c.modes.as_slice(),
                    bound.filter(|z| meets_stability(*z, min)),
                )
            })
            .collect()
    }

    /// The certificate of the vectors the screening evaluated only (those the pruning kept, the
    /// best among them): what is offered when the others cannot be evaluated.
    pub fn pruned_certificate(&self, min: f64) -> Certificate {
        Certificate {
            choices: admissible(&self.pruned, min),
            best: self.best,
            lp_solves: self.lp_solves,
        }
    }
}

/// The evaluated vectors of `d` that reach required stability `min`, in enumeration order.
fn admissible(d: &Determination, min: f64) -> Vec<ModeChoice> {
    d.combinations
        .iter()
        .filter_map(Combination::choice)
        .filter(|c| meets_stability(c.stability, min))
        .collect()
}

/// Every admissible mode vector of `scene` at required stability `min`. With a `deadline`, the
/// engine stops with [`Error::Deadline`](crate::Error::Deadline) once it has passed (checked
/// before each mode vector).
pub fn certify(
    scene: Scene,
    min: f64,
    deadline: Option<std::time::Instant>,
) -> Result<Certificate> {
    let analyzer = Analyzer::new(scene);
    Screening::of(&analyzer, deadline)?.complete(&analyzer, min, deadline)
}
