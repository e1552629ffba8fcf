//! The execution check of a step: what the model's split says about executing it.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::instant::{ElasticContact, InstantOutcome, Role};
use crate::error::{Error, Result};
use crate::mechanics::Scene;
use crate::numeric::human;
use crate::plan::{ContactKind, ExecutionRecord, MAX_USE, RealisedForce, Step};
use crate::states::SupportKind;

/// Relative excess of a position finger's force over its limit that the check treats as the
/// model's numerical resolution, not an excess (the split is solved to about 1e-9 of the force
/// scale, and a finger the equilibrium needs at its limit lands a few 1e-9 above it).
pub const LIMIT_RESOLUTION: f64 = 1e-6;

/// What a step must keep to count as executable. Defaults: a contact planned to stick slips at most
/// 2 mm (a finger in all since it was placed at its point, as the physics replay measures a
/// finger's travel over the object; a table contact in the step); the object stays within 2% of its size
/// and 3 degrees of the planned pose; the conditioning of what holds it stays above 1e-9 (else a
/// free axis). Warned of, without failing the step: friction use above 90% on a contact planned to
/// stick, force commands above 95% of the limit. A task or script sets any of them in its
/// `[execution_limits]` section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// Friction use `|T| / (mu N)` of a contact planned to stick above which it is warned of.
    pub stick_use: f64,
    /// Slip (m) of a contact planned to stick beyond which the step does not execute (a finger's
    /// since it was placed at its point, a table contact's in the step).
    pub slip: f64,
    /// Commanded force, as a fraction of the limit, above which it is warned of.
    pub force_fraction: f64,
    /// Largest deviation of the centre of mass, as a fraction of the object's radius.
    pub deviation: f64,
    /// Largest deviation of the orientation (deg).
    pub angle_deg: f64,
    /// Smallest conditioning of the stiffness that holds the object.
    pub conditioning: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            stick_use: 0.9,
            slip: 0.002,
            force_fraction: 0.95,
            deviation: 0.02,
            angle_deg: 3.0,
            conditioning: 1e-9,
        }
    }
}

impl Limits {
    /// Whether every limit is its default (the plan file then omits them).
    pub fn is_default(&self) -> bool {
        *self == Limits::default()
    }

    /// The limits by name (as in the file) with the range each must be in (exclusive low,
    /// inclusive high) and its unit.
    pub(crate) fn named(&self) -> [(&'static str, f64, f64, f64, &'static str); 6] {
        [
            ("stick_use", self.stick_use, 0.0, 1.0, "of the friction"),
            ("slip", self.slip, 0.0, 1.0, "m"),
            (
                "force_fraction",
                self.force_fraction,
                0.0,
                1.0,
                "of the limit",
            ),
            ("deviation", self.deviation, 0.0, 1.0, "of the radius"),
            ("angle_deg", self.angle_deg, 0.0, 180.0, "deg"),
            ("conditioning", self.conditioning, 0.0, 1.0, ""),
        ]
    }

    /// Errors (naming the field, under `prefix`) when a limit is outside its range; the limits
    /// otherwise.
    pub fn validated(self, prefix: &str) -> Result<Limits> {
        for (name, v, lo, hi, unit) in self.named() {
            if !(v > lo && v <= hi) {
                return Err(Error::invalid(
                    format!("{prefix}{name}"),
                    format!(
                        "{} is outside ({lo}, {hi}] {unit}",
                        crate::numeric::readable(v)
                    ),
                ));
            }
        }
        Ok(self)
    }
}

/// Check `step` from the model's `outcome` for its `contacts` (the scene's table contacts, then its
/// fingers, then any other hull vertices on the table) and, per contact, the slip it accumulated
/// before the step (object frame, m: a finger's since it was placed at its point); `radius` is the
/// object's (m).
pub fn check_step(
    step: &Step,
    scene: &Scene,
    (contacts, slipped): (&[ElasticContact], &[Vector3<f64>]),
    outcome: &InstantOutcome,
    radius: f64,
    limits: &Limits,
) -> ExecutionRecord {
    let mut check = ExecutionRecord {
        executes: Some(false),
        problems: Vec::new(),
        warnings: Vec::new(),
        forces: Vec::new(),
        stick_use: None,
        deviation_m: None,
        deviation_deg: None,
    };
    let env = scene.environment.len();
    for (i, f) in scene.fingers.iter().enumerate() {
        if let Role::Force { commanded } = contacts[env + i].role
            && commanded > limits.force_fraction * f.max_normal_force
        {
            check.warnings.push(format!(
                "finger {i}: force command {} N is {:.1}% of its limit (at most {:.0}%)",
                human(commanded),
                100.0 * commanded / f.max_normal_force,
                100.0 * limits.force_fraction
            ));
        }
    }
    let split = match outcome {
        InstantOutcome::NotHeld => {
            check.problems.push(
                "not held: nothing resists the load (the object slides or turns away)".into(),
            );
            return check;
        }
        InstantOutcome::Held(split) => split,
    };
    check.deviation_m = Some(split.displacement.norm());
    check.deviation_deg = Some(split.rotation.norm().to_degrees());
    let weight = scene.force_scale();
    let noise = 1e-9 * weight;
    // The solver's tolerance: a contact whose normal and tangential forces are both below it has
    // no friction use to speak of (a finger at 8e-7 N of a 100 N scale came out at 222% of its
    // friction).
    let tolerance = 1e-6 * weight;
    let fingers = scene.fingers.len();
    for (k, (c, f)) in contacts.iter().zip(&split.contacts).enumerate() {
        // The scene's table contacts, its fingers, then the other hull vertices on the table.
        let (kind, index) = if k < env {
            (ContactKind::Table, k)
        } else if k < env + fingers {
            (ContactKind::Finger, k - env)
        } else {
            (ContactKind::Table, k - fingers)
        };
        let name = format!("{} contact {index}", kind.name());
        // Forces below 1e-9 of the force scale are the solver's noise, and a contact carrying
        // less than the solver's tolerance holds no tangential force beyond it.
        let t = f.tangential.norm();
        let used = if t <= noise || (f.normal <= tolerance && t <= tolerance) {
            0.0
        } else {
            f.friction_use(c.friction).min(MAX_USE)
        };
        check.forces.push(RealisedForce {
            kind,
            index,
            normal: f.normal,
            tangential: f.tangential.norm(),
            friction_use: used,
        });
        // A contact the plan slides pushes its kinetic friction; every other one must stick.
        if !matches!(c.role, Role::Table { sliding: Some(_) }) {
            check.stick_use = Some(check.stick_use.unwrap_or(0.0).max(used));
            // A finger's slips add up while it stays at its point; the step that slips past the
            // limit is the one that fails (not every later one it carries the total through).
            let slip = (slipped[k] + f.slip).norm();
            let slipped_now = f.slip.norm() > 1e-9 * radius;
            if f.normal > noise && slipped_now && slip > limits.slip {
                let since = if slipped[k] == Vector3::zeros() {
                    ""
                } else {
                    " since it was placed"
                };
                check.problems.push(format!(
                    "{name} slips {:.3} mm{since} (at most {:.3} mm)",
                    1e3 * slip,
                    1e3 * limits.slip
                ));
            } else if f.normal > noise && used > limits.stick_use {
                check.warnings.push(format!(
                    "{name} uses {:.0}% of its friction (margin: at most {:.0}%)",
                    100.0 * used,
                    100.0 * limits.stick_use
                ));
            }
        }
        if kind == ContactKind::Finger {
            let limit = scene.fingers[index].max_normal_force;
            // Within the model's resolution (1e-6 of the limit) a finger at its limit is at it.
            if c.role == Role::Position && f.normal > limit * (1.0 + LIMIT_RESOLUTION) {
                check.problems.push(format!(
                    "finger {index}: {} N is above its limit {} N (by {:.2e} N)",
                    human(f.normal),
                    human(limit),
                    f.normal - limit
                ));
            }
        }
    }
    let on_table: f64 = contacts
        .iter()
        .zip(&split.contacts)
        .filter(|(c, _)| matches!(c.role, Role::Table { .. }))
        .map(|(_, f)| f.normal)
        .sum();
    if env > 0 && step.support.kind != SupportKind::Face && on_table <= 1e-9 * weight {
        check
            .problems
            .push("the table carries nothing: the fingers lift the object".into());
    }
    if split.conditioning < limits.conditioning {
        check
            .problems
            .push("free axis: no stiffness resists some motion of the object".into());
    }
    if split.residual > 1e-3 {
        check.problems.push(format!(
            "the split balances only to {:.0e} of the force scale: unresolved",
            split.residual
        ));
    } else if split.residual > 1e-6 {
        check.warnings.push(format!(
            "the split balances only to {:.0e} of the force scale: uncertain",
            split.residual
        ));
    }
    if !split.converged {
        check
            .warnings
            .push("the friction bounds did not settle: the split is uncertain".into());
    }
    let (m, deg) = (
        split.displacement.norm(),
        split.rotation.norm().to_degrees(),
    );
    if m > limits.deviation * radius || deg > limits.angle_deg {
        check.problems.push(format!(
            "deviates {:.3} mm and {deg:.2} degrees from the planned pose",
            1e3 * m
        ));
    }
    check.executes = Some(check.problems.is_empty());
    check.tidied()
}
