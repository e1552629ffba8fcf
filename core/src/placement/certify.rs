//! The mode engine's verdict on one instant with one finger set: every admissible mode vector.

use crate::error::Result;
use crate::mechanics::Scene;
use crate::modes::{Analyzer, Combination, DetermineOptions, ModeChoice, meets_stability};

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

/// Every admissible mode vector of `scene` at required stability `min`. With a `deadline`, the
/// engine stops with [`Error::Deadline`](crate::Error::Deadline) once it has passed (checked
/// before each mode vector).
pub fn certify(
    scene: Scene,
    min: f64,
    deadline: Option<std::time::Instant>,
) -> Result<Certificate> {
    let analyzer = Analyzer::new(scene);
    // Pruned determination first: if even the best vector misses `min`, no vector reaches it (the
    // best is the maximum), and the exhaustive evaluation is not needed.
    let quick = analyzer.determine(&DetermineOptions {
        deadline,
        ..Default::default()
    })?;
    let best = quick.best().and_then(Combination::stability);
    if !best.is_some_and(|z| meets_stability(z, min)) {
        return Ok(Certificate {
            choices: Vec::new(),
            best,
            lp_solves: quick.lp_solves,
        });
    }
    let d = analyzer.complete(
        quick,
        &DetermineOptions {
            deadline,
            ..Default::default()
        },
    )?;
    let choices = d
        .combinations
        .iter()
        .filter_map(Combination::choice)
        .filter(|c| meets_stability(c.stability, min))
        .collect();
    Ok(Certificate {
        choices,
        best,
        lp_solves: d.lp_solves,
    })
}
