//! Output hygiene for floating-point numbers.

/// A number for a message: plain between 1e-4 and 1e7, in scientific notation otherwise (`1e30`,
/// not thirty-one digits).
pub fn readable(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Round to 9 decimals (well below every solver and geometry tolerance) and turn `-0` into `0`, so that
/// reports are stable across runs and free of solver noise such as `9.999999998`.
pub fn tidy(v: f64) -> f64 {
    round_at(v, -9)
}

/// Round to a multiple of `10^exponent` and turn `-0` into `0`. Exact decimal rounding: the
/// power of ten is an exact double for `|exponent| <= 22` (and decimal formatting rounds beyond).
pub fn round_at(v: f64, exponent: i32) -> f64 {
    let r = if (-22..=0).contains(&exponent) {
        let p = 10f64.powi(-exponent);
        (v * p).round() / p
    } else if (1..=22).contains(&exponent) {
        let p = 10f64.powi(exponent);
        (v / p).round() * p
    } else if exponent < 0 {
        format!("{v:.*}", (-exponent) as usize).parse().unwrap_or(v)
    } else {
        v
    };
    if r == 0.0 {
        0.0
    } else if r.is_finite() {
        r
    } else {
        v
    }
}

/// The rounding exponent for forces and stabilities of a scene whose force scale (the larger of
/// its known wrench and its largest force limit, N) is `scale`: ten digits below the scale's
/// leading digit, so reports round at the same relative place in any units (`-9` for the
/// 1-10 N scale of the paper's cases, as [`tidy`]).
pub fn force_exponent(scale: f64) -> i32 {
    if scale.is_finite() && scale > 0.0 {
        scale.log10().floor() as i32 - 10
    } else {
        -9
    }
}

/// [`tidy`] of each component.
pub fn tidy3(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [tidy(v.x), tidy(v.y), tidy(v.z)]
}

/// Geometry output: exact values, except that magnitudes below 1e-12 (rounding noise of rotations)
/// and `-0` print as `0`.
pub fn clean(v: f64) -> f64 {
    if v.abs() < 1e-12 { 0.0 } else { v }
}

/// [`clean`] of each component.
pub fn clean3(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [clean(v.x), clean(v.y), clean(v.z)]
}

/// A stability or force (N) for a person (tables, pictures): three decimals from 0.01 to 1e7,
/// else three significant digits in scientific notation, so that a stable scene in milligrams does
/// not read `0.000`.
pub fn human(v: f64) -> String {
    fixed_or_scientific(v, 3, 1e-2)
}

/// `v` with `decimals` decimals when `smallest <= |v| < 1e7` (or 0), else with `decimals`
/// significant digits in scientific notation.
pub fn fixed_or_scientific(v: f64, decimals: usize, smallest: f64) -> String {
    if v == 0.0 || (smallest..1e7).contains(&v.abs()) {
        format!("{v:.decimals$}")
    } else {
        format!("{v:.*e}", decimals - 1)
    }
}

/// The Euclidean norm of `v` without under- or overflow: computed on `v` divided by its largest
/// component (the plain norm of a vector of 1e-163 N components squares them to zero).
pub fn norm<const D: usize>(v: &nalgebra::SVector<f64, D>) -> f64 {
    let m = v.amax();
    if m == 0.0 || !m.is_finite() {
        m
    } else {
        m * (v / m).norm()
    }
}
