//! Output hygiene for floating-point numbers.

/// Round to 9 decimals (well below every solver and geometry tolerance) and turn `-0` into `0`, so that
/// reports are stable across runs and free of solver noise such as `9.999999998`.
pub fn tidy(v: f64) -> f64 {
    let r = (v * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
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
