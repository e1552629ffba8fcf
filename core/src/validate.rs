//! Checks of user-supplied numbers, with errors that name the field.

use crate::error::{Error, Result};
use crate::numeric::readable;

/// Largest vertex coordinate of a model accepted, in magnitude (m): the largest radius of gyration
/// the mass properties accept ([`GYRATION_RANGE`]).
pub const MAX_COORDINATE: f64 = GYRATION_RANGE.1;

/// Largest yaw or turning angle accepted, in magnitude (deg): many turns, and still far from where
/// the remainder of a division by 360 degrees loses precision.
pub const MAX_ANGLE_DEG: f64 = 1e6;

/// An angle in degrees (a yaw, a rotation, a pivot): finite and at most [`MAX_ANGLE_DEG`] in
/// magnitude.
pub fn angle_deg(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v.abs() <= MAX_ANGLE_DEG {
        Ok(v)
    } else {
        Err(Error::invalid(
            field,
            format!(
                "must be an angle of at most {} deg in magnitude (got {})",
                readable(MAX_ANGLE_DEG),
                readable(v)
            ),
        ))
    }
}

/// A task's or script's name: anything but blank (tables start with it; writers escape what a
/// terminal or a file format cannot show, and plan files keep it exactly).
pub fn name(field: &str, s: &str) -> Result<String> {
    if s.trim().is_empty() {
        Err(Error::invalid(field, "must not be empty"))
    } else {
        Ok(s.to_string())
    }
}

/// `v` must be finite and `>= 0`.
pub fn nonneg(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(
            field,
            format!("must be a number >= 0 (got {})", readable(v)),
        ))
    }
}

/// `v` must be finite and `> 0`.
pub fn positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(
            field,
            format!("must be a positive number (got {})", readable(v)),
        ))
    }
}

/// `v` must lie in `(lo, hi]` (in `unit`, named in the message).
pub fn in_range(field: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<f64> {
    if v.is_finite() && v > lo && v <= hi {
        Ok(v)
    } else {
        Err(Error::invalid(
            field,
            format!(
                "must be in ({}, {}] {unit} (got {})",
                readable(lo),
                readable(hi),
                readable(v)
            ),
        ))
    }
}

/// Most friction-cone edges: beyond this the LPs grow without making the cones any rounder that
/// matters.
pub const MAX_CONE_EDGES: usize = 64;

/// A friction-cone edge count, 3 to [`MAX_CONE_EDGES`].
pub fn cone_edges(field: &str, n: usize) -> Result<usize> {
    if (3..=MAX_CONE_EDGES).contains(&n) {
        Ok(n)
    } else {
        Err(Error::invalid(
            field,
            format!("must be 3 to {MAX_CONE_EDGES} (got {n})"),
        ))
    }
}

/// Most sub-steps of a tumble or a pivot tilt.
pub const MAX_SUBSTEPS: usize = 90;

/// A sub-step count, 1 to [`MAX_SUBSTEPS`].
pub fn substeps(field: &str, n: usize) -> Result<usize> {
    if (1..=MAX_SUBSTEPS).contains(&n) {
        Ok(n)
    } else {
        Err(Error::invalid(
            field,
            format!("must be 1 to {MAX_SUBSTEPS} (got {n})"),
        ))
    }
}

/// Masses accepted (kg), inclusive: well beyond the 1e-6 to 1e12 kg that the unit-invariance tests
/// cover, and small enough that weights and force limits stay far from overflow.
pub const MASS_RANGE: (f64, f64) = (1e-9, 1e15);

/// Radii of gyration accepted (m), inclusive: `sqrt(lambda / M)` for every principal moment
/// `lambda` (objects of 1e-4 to 1e4 m have radii of gyration of about 1e-5 to 1e4 m).
pub const GYRATION_RANGE: (f64, f64) = (1e-7, 1e7);

/// Farthest a contact point may lie from the centre of mass, in smallest radii of gyration: the
/// moment rows of the LPs grow with this ratio.
pub const MAX_LEVER: f64 = 1e6;

/// Largest force limit or external force (N), and largest gravity (m/s^2).
pub const MAX_FORCE: f64 = 1e21;
/// Largest gravity magnitude (m/s^2).
pub const MAX_GRAVITY: f64 = 1e6;

/// Relative resolution of the LPs: a known wrench (weight and external wrench, in the R-norm)
/// below this fraction of the largest force limit is treated as zero (gravity below the
/// resolution behaves as gravity 0); force limits all below this fraction of the known wrench are
/// refused (the fingers could not change any answer the LPs can resolve).
pub const RESOLUTION: f64 = 1e-12;

/// `v` must lie in `[lo, hi]` (in `unit`, named in the message).
pub fn in_closed_range(field: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<f64> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(Error::invalid(
            field,
            format!("must be in [{lo:e}, {hi:e}] {unit} (got {v:e})"),
        ))
    }
}

/// Mass and inertia (kg, kg m^2 about the centre of mass; fields named `{prefix}mass`,
/// `{prefix}inertia`) within the ranges the LPs answer
/// ([`MASS_RANGE`], [`GYRATION_RANGE`], inertia positive definite to working precision): the
/// R-norm scaling `U` ([`crate::mechanics::scaling`]) and the smallest radius of gyration (m).
pub fn mass_properties(
    prefix: &str,
    mass: f64,
    inertia: &nalgebra::Matrix3<f64>,
) -> Result<(nalgebra::Matrix6<f64>, f64)> {
    let field = |name: &str| format!("{prefix}{name}");
    in_closed_range(&field("mass"), mass, MASS_RANGE, "kg")?;
    let scale = inertia.abs().max();
    let eigen = if scale.is_finite() && scale > 0.0 {
        (inertia / scale).symmetric_eigenvalues()
    } else {
        return Err(Error::invalid(
            "object.inertia",
            "must be positive definite",
        ));
    };
    if eigen.min() <= 1e-12 {
        return Err(Error::invalid(
            "object.inertia",
            "must be positive definite (its smallest principal moment is below 1e-12 of the \
             largest)",
        ));
    }
    let (lo, hi) = GYRATION_RANGE;
    let gyration = |lambda: f64| (lambda * scale / mass).sqrt();
    let (rmin, rmax) = (gyration(eigen.min()), gyration(eigen.max()));
    if !(rmin >= lo && rmax <= hi) {
        return Err(Error::invalid(
            "object.inertia",
            format!(
                "radii of gyration {rmin:.3e} to {rmax:.3e} m: must be within [{lo:e}, {hi:e}] m \
                 for the mass {mass:e} kg"
            ),
        ));
    }
    let u = crate::mechanics::scaling(mass, inertia)
        .ok_or_else(|| Error::invalid(field("inertia"), "is singular to working precision"))?;
    Ok((u, rmin))
}

/// A contact point (m, from the centre of mass) no farther than [`MAX_LEVER`] radii of gyration.
pub fn lever(field: &str, point: &nalgebra::Vector3<f64>, gyration: f64) -> Result<()> {
    let limit = MAX_LEVER * gyration;
    // The largest coordinate first: the norm of a point at 1e308 overflows.
    let far = point.amax();
    let distance = if far <= limit { point.norm() } else { far };
    if distance <= limit {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!(
                "lies {distance:.3e} m from the centre of mass: at most {MAX_LEVER:e} radii of \
                 gyration ({limit:.3e} m)"
            ),
        ))
    }
}

/// Force limits that the LPs can resolve against a known wrench of `known` (N, R-norm): refused
/// when every limit is positive but below [`RESOLUTION`] times it.
pub fn force_resolution(field: &str, largest_limit: f64, known: f64) -> Result<()> {
    if largest_limit > 0.0 && largest_limit < RESOLUTION * known {
        Err(Error::invalid(
            field,
            format!(
                "the largest force limit, {largest_limit:.3e} N, is below {RESOLUTION:e} of the \
                 known wrench ({known:.3e} N, the weight with any external wrench): the fingers cannot \
                 change an answer at that resolution"
            ),
        ))
    } else {
        Ok(())
    }
}

/// A task's or script's finger force limit (N) against the object's weight (N): positive, at
/// most [`MAX_FORCE`], and not below [`RESOLUTION`] of the weight.
pub fn finger_force(max_normal_force: f64, weight: f64) -> Result<()> {
    if max_normal_force <= 0.0 {
        // (A plan file requires a positive limit too: a plan written for it could not be read.)
        return Err(Error::invalid(
            "fingers.max_normal_force",
            format!("is {max_normal_force} N: fingers that cannot push cannot manipulate"),
        ));
    }
    force_limit("fingers.max_normal_force", max_normal_force)?;
    force_resolution("fingers.max_normal_force", max_normal_force, weight)
}

/// A force limit (N) of at most [`MAX_FORCE`].
pub fn force_limit(field: &str, v: f64) -> Result<f64> {
    if v > MAX_FORCE {
        Err(Error::invalid(
            field,
            format!("is {v:e} N: at most {MAX_FORCE:e} N"),
        ))
    } else {
        Ok(v)
    }
}
