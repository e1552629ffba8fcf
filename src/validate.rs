//! Checks of user-supplied numbers, with errors that name the field.

use crate::error::{Error, Result};

/// `v` must be finite and `>= 0`.
pub fn nonneg(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(
            field,
            format!("must be a number >= 0 (got {v})"),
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
            format!("must be a positive number (got {v})"),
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
            format!("must be in ({lo}, {hi}] {unit} (got {v})"),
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
