//! The execution check of a step: what the model's split says about executing it.

use serde::Serialize;

use super::instant::{ElasticContact, InstantOutcome, Role};
use crate::mechanics::Scene;
use crate::plan::Step;
use crate::states::SupportKind;

/// What a step must keep to count as executable. Defaults: a sticking contact uses at most 90% of
/// its friction; a sliding one slides within 30 degrees of its planned direction; a force command
/// stays at most 95% of the limit; the object stays within 2% of its size and 3 degrees of the
/// planned pose; the conditioning of what holds it stays above 1e-9 (else a free axis).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Limits {
    /// Largest friction use `|T| / (mu N)` of a contact planned to stick.
    pub stick_use: f64,
    /// Smallest cosine between a sliding contact's slip and its planned direction.
    pub slide_cosine: f64,
    /// Largest commanded force as a fraction of the limit.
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
            slide_cosine: 30f64.to_radians().cos(),
            force_fraction: 0.95,
            deviation: 0.02,
            angle_deg: 3.0,
            conditioning: 1e-9,
        }
    }
}

/// The realised force of one contact.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RealisedForce {
    /// `table` or `finger`.
    pub kind: &'static str,
    /// Index among the step's table contacts or fingers.
    pub index: usize,
    /// Normal force (N).
    pub normal: f64,
    /// Tangential force (N).
    pub tangential: f64,
    /// `|T| / (mu N)`.
    pub friction_use: f64,
}

/// The execution check of one step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepCheck {
    /// Step index.
    pub step: usize,
    /// Whether the model says it executes (`None`: the step has no admissible modes).
    pub executes: Option<bool>,
    /// Every rule it breaks, one line each.
    pub problems: Vec<String>,
    /// Realised forces, table contacts first (empty when the object is not held).
    pub forces: Vec<RealisedForce>,
    /// Largest friction use of the contacts planned to stick.
    pub stick_use: f64,
    /// Deviation of the centre of mass from the planned pose (m).
    pub deviation_m: f64,
    /// Deviation of the orientation (deg).
    pub deviation_deg: f64,
}

impl StepCheck {
    /// A step whose model the solver could not answer (`status`: what it said); the state carried
    /// to the next step starts afresh.
    pub fn unsolved(step: usize, status: &str) -> StepCheck {
        StepCheck {
            executes: Some(false),
            problems: vec![format!(
                "the execution model could not be solved ({status})"
            )],
            ..StepCheck::no_modes(step)
        }
    }

    /// A step without admissible modes: nothing to execute.
    pub fn no_modes(step: usize) -> StepCheck {
        StepCheck {
            step,
            executes: None,
            problems: vec!["no admissible mode vector".into()],
            forces: Vec::new(),
            stick_use: 0.0,
            deviation_m: 0.0,
            deviation_deg: 0.0,
        }
    }
}

/// Check `step` from the model's `outcome` for its `contacts` (table contacts first, then the
/// fingers, as in `scene`); `radius` is the object's (m).
pub fn check_step(
    step: &Step,
    scene: &Scene,
    contacts: &[ElasticContact],
    outcome: &InstantOutcome,
    radius: f64,
    limits: &Limits,
) -> StepCheck {
    let mut check = StepCheck {
        step: step.index,
        executes: Some(false),
        problems: Vec::new(),
        forces: Vec::new(),
        stick_use: 0.0,
        deviation_m: 0.0,
        deviation_deg: 0.0,
    };
    let env = scene.environment.len();
    for (i, f) in scene.fingers.iter().enumerate() {
        if let Role::Force { commanded } = contacts[env + i].role
            && commanded > limits.force_fraction * f.max_normal_force
        {
            check.problems.push(format!(
                "finger {i}: force command {commanded:.3} N is {:.0}% of its limit (at most {:.0}%)",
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
    check.deviation_m = split.displacement.norm();
    check.deviation_deg = split.rotation.norm().to_degrees();
    let weight = scene.force_scale();
    for (k, (c, f)) in contacts.iter().zip(&split.contacts).enumerate() {
        let (kind, index) = if k < env {
            ("table", k)
        } else {
            ("finger", k - env)
        };
        let name = format!("{kind} contact {index}");
        let used = f.friction_use(c.friction);
        check.forces.push(RealisedForce {
            kind,
            index,
            normal: f.normal,
            tangential: f.tangential.norm(),
            friction_use: used.min(1e6),
        });
        match c.role {
            Role::Table {
                sliding: Some(direction),
            } => {
                let slip = f.slip.norm();
                if slip > 0.0 && f.slip.dot(&direction) < limits.slide_cosine * slip {
                    check.problems.push(format!(
                        "{name} slides {:.0} degrees off its planned direction",
                        (f.slip.dot(&direction) / slip)
                            .clamp(-1.0, 1.0)
                            .acos()
                            .to_degrees()
                    ));
                }
            }
            _ => {
                check.stick_use = check.stick_use.max(used);
                if f.normal > 0.0 && used > limits.stick_use {
                    check.problems.push(if f.slip.norm() > 0.0 {
                        format!("{name} slips (friction use {:.2})", used.min(1.0))
                    } else {
                        format!(
                            "{name} uses {:.0}% of its friction (at most {:.0}%)",
                            100.0 * used,
                            100.0 * limits.stick_use
                        )
                    });
                }
            }
        }
        if k >= env {
            let limit = scene.fingers[index].max_normal_force;
            if c.role == Role::Position && f.normal > limit * (1.0 + 1e-9) {
                check.problems.push(format!(
                    "finger {index}: {:.3} N is above its limit {limit:.3} N",
                    f.normal
                ));
            }
        }
    }
    let on_table: f64 = split.contacts[..env].iter().map(|f| f.normal).sum();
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
    if split.residual > 1e-6 {
        check.problems.push(format!(
            "the split balances only to {:.0e} of the force scale: uncertain",
            split.residual
        ));
    }
    if !split.converged {
        check
            .problems
            .push("the friction bounds did not settle: the split is uncertain".into());
    }
    if check.deviation_m > limits.deviation * radius || check.deviation_deg > limits.angle_deg {
        check.problems.push(format!(
            "deviates {:.3} mm and {:.2} degrees from the planned pose",
            1e3 * check.deviation_m,
            check.deviation_deg
        ));
    }
    check.executes = Some(check.problems.is_empty());
    check
}
