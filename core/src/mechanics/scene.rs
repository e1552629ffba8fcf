//! A validated contact scene: one instant of graspless manipulation.

use nalgebra::{Matrix3, Vector3, Vector6};

use super::contact::{Contact, EnvironmentContact, Finger};
use crate::error::{Error, Result};
use crate::validate::{MAX_FORCE, MAX_GRAVITY, force_limit, force_resolution, lever};

/// The largest number of fingers the mode enumeration accepts (2^12 = 4096 mode vectors).
pub const MAX_FINGERS: usize = 12;

/// Relative tolerance below which a velocity component along the normal is treated as zero.
const VELOCITY_TOLERANCE: f64 = 1e-9;

/// Unvalidated description of one contact, as it comes from a file or a caller. Object frame, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactInput {
    /// Contact point (m).
    pub point: [f64; 3],
    /// Inward normal (any positive length; normalised on validation).
    pub normal: [f64; 3],
    /// Friction coefficient (>= 0).
    pub friction: f64,
    /// Environment contacts: velocity of the material point (m/s); `None` = sticking.
    pub velocity: Option<[f64; 3]>,
    /// Fingers: normal-force limit (N).
    pub max_normal_force: Option<f64>,
}

/// A validated scene. All quantities in the object frame (origin at the centre of mass), SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Object mass (kg, > 0).
    pub mass: f64,
    /// Inertia tensor about the centre of mass (kg m^2, symmetric positive definite).
    pub inertia: Matrix3<f64>,
    /// Gravity acceleration in the object frame (m/s^2).
    pub gravity: Vector3<f64>,
    /// Extra known wrench `[force (N); moment (N m)]` added to `M g`.
    pub external_wrench: Vector6<f64>,
    /// Number of edges `s` of each polyhedral friction cone (>= 3).
    pub cone_edges: usize,
    /// Object-environment contacts.
    pub environment: Vec<EnvironmentContact>,
    /// Robot fingers, in the order of the mode vectors.
    pub fingers: Vec<Finger>,
}

fn finite<const N: usize>(field: &str, v: &[f64; N]) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::invalid(field, "must be finite (no NaN or infinity)"))
    }
}

fn scalar(field: &str, v: f64, nonneg: bool) -> Result<f64> {
    if !v.is_finite() {
        return Err(Error::invalid(field, "must be finite (no NaN or infinity)"));
    }
    if nonneg && v < 0.0 {
        return Err(Error::invalid(
            field,
            format!("must not be negative (got {v})"),
        ));
    }
    Ok(v)
}

fn largest_limit(fingers: &[Finger]) -> f64 {
    fingers
        .iter()
        .map(|f| f.max_normal_force)
        .fold(0.0, f64::max)
}

fn contact(prefix: &str, c: &ContactInput) -> Result<Contact> {
    finite(&format!("{prefix}.point"), &c.point)?;
    finite(&format!("{prefix}.normal"), &c.normal)?;
    let n = Vector3::from(c.normal);
    let len = n.norm();
    if len < 1e-12 {
        return Err(Error::invalid(
            format!("{prefix}.normal"),
            "zero-length normal",
        ));
    }
    Ok(Contact {
        point: Vector3::from(c.point),
        normal: n / len,
        friction: scalar(&format!("{prefix}.friction"), c.friction, true)?,
    })
}

impl Scene {
    /// Validate raw inputs into a scene.
    ///
    /// Errors name the field in the file schema of `docs/design.md` section 5 (e.g. `fingers[1].normal`).
    /// `gravity` is in m/s^2 (object frame), `external_wrench` is `[force; moment]` or `None`.
    pub fn new(
        mass: f64,
        inertia: [[f64; 3]; 3],
        gravity: [f64; 3],
        external_wrench: Option<[f64; 6]>,
        cone_edges: usize,
        environment: &[ContactInput],
        fingers: &[ContactInput],
    ) -> Result<Scene> {
        let mass = scalar("object.mass", mass, false)?;
        if mass <= 0.0 {
            return Err(Error::invalid(
                "object.mass",
                format!("must be positive (got {mass})"),
            ));
        }
        for row in &inertia {
            finite("object.inertia", row)?;
        }
        let j = Matrix3::from_fn(|r, c| inertia[r][c]);
        let scale = j.abs().max().max(f64::MIN_POSITIVE);
        if (j - j.transpose()).abs().max() > 1e-9 * scale {
            return Err(Error::invalid("object.inertia", "must be symmetric"));
        }
        let (u, gyration) = crate::validate::mass_properties("object.", mass, &j)?;
        finite("gravity", &gravity)?;
        let g = Vector3::from(gravity).norm();
        if g > MAX_GRAVITY {
            return Err(Error::invalid(
                "gravity",
                format!("magnitude {g:e} m/s^2: at most {MAX_GRAVITY:e}"),
            ));
        }
        let external = match external_wrench {
            Some(w) => {
                finite("external_wrench", &w)?;
                let w = Vector6::from(w);
                // Force part in N, moment part in N m: in the R-norm both are forces.
                if (u * w).norm() > MAX_FORCE {
                    return Err(Error::invalid(
                        "external_wrench",
                        format!(
                            "is above {MAX_FORCE:e} N (R-norm, moments per radius of gyration)"
                        ),
                    ));
                }
                w
            }
            None => Vector6::zeros(),
        };
        if cone_edges < 3 {
            return Err(Error::invalid(
                "cone_edges",
                format!("a friction cone needs at least 3 edges (got {cone_edges})"),
            ));
        }
        crate::validate::cone_edges("cone_edges", cone_edges)?;
        if fingers.is_empty() {
            return Err(Error::invalid("fingers", "the scene has no fingers"));
        }
        if fingers.len() > MAX_FINGERS {
            return Err(Error::invalid(
                "fingers",
                format!(
                    "{} fingers, but mode enumeration supports at most {MAX_FINGERS}",
                    fingers.len()
                ),
            ));
        }
        let environment = environment
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let prefix = format!("environment[{i}]");
                let contact = contact(&prefix, e)?;
                lever(&format!("{prefix}.point"), &contact.point, gyration)?;
                let v = Vector3::from(e.velocity.unwrap_or([0.0; 3]));
                finite(&format!("{prefix}.velocity"), &[v.x, v.y, v.z])?;
                let along = v.dot(&contact.normal);
                if along.abs() > VELOCITY_TOLERANCE * v.norm().max(1.0) {
                    return Err(Error::invalid(
                        format!("{prefix}.velocity"),
                        format!(
                            "has a component {along} along the normal: the contact is separating or \
                             penetrating, not a contact"
                        ),
                    ));
                }
                let vt = v - contact.normal * along;
                let vt = if vt.norm() <= VELOCITY_TOLERANCE * v.norm().max(1.0) {
                    Vector3::zeros()
                } else {
                    vt
                };
                Ok(EnvironmentContact {
                    contact,
                    tangential_velocity: vt,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let fingers = fingers
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let prefix = format!("fingers[{i}]");
                let contact = contact(&prefix, f)?;
                lever(&format!("{prefix}.point"), &contact.point, gyration)?;
                let field = format!("{prefix}.max_normal_force");
                let fmax = f
                    .max_normal_force
                    .ok_or_else(|| Error::invalid(&field, "missing"))?;
                let fmax = force_limit(&field, scalar(&field, fmax, true)?)?;
                Ok(Finger {
                    contact,
                    max_normal_force: fmax,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let scene = Scene {
            mass,
            inertia: j,
            gravity: Vector3::from(gravity),
            external_wrench: external,
            cone_edges,
            environment,
            fingers,
        };
        force_resolution(
            "fingers.max_normal_force",
            scene.largest_force_limit(),
            crate::numeric::norm(&(u * scene.known_wrench())),
        )?;
        Ok(scene)
    }

    /// The largest finger normal-force limit (N; 0 without fingers).
    pub fn largest_force_limit(&self) -> f64 {
        largest_limit(&self.fingers)
    }

    /// The scene's force scale (N): the larger of its weight `M |g|` and its largest force limit.
    /// Reports round ten digits below it and tolerances on forces refer to it.
    pub fn force_scale(&self) -> f64 {
        crate::numeric::norm(&(self.gravity * self.mass)).max(self.largest_force_limit())
    }

    /// The known wrench `Q_known = [M g; 0] + external` (N, N m), object frame.
    pub fn known_wrench(&self) -> Vector6<f64> {
        let g = self.gravity * self.mass;
        Vector6::new(g.x, g.y, g.z, 0.0, 0.0, 0.0) + self.external_wrench
    }
}
