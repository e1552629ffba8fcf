//! The one rule for whether an instant's stability is acceptable.

/// Relative slack below the required stability that is still accepted: the LP answers are
/// accurate to about `1e-9` of the scene's force scale, so a value printed equal to the
/// requirement passes, in any units.
pub const STABILITY_SLACK: f64 = 1e-9;

/// Whether stability `z` is acceptable when `min` is required: stable (`z > 0`) and
/// `z >= min (1 - STABILITY_SLACK)`. Scripts, the planner and `verify` all decide with this.
pub fn meets_stability(z: f64, min: f64) -> bool {
    z.is_finite() && z > 0.0 && z >= min - STABILITY_SLACK * min.abs()
}

#[cfg(test)]
mod tests {
    use super::meets_stability;

    #[test]
    fn stable_and_at_least_the_requirement() {
        assert!(meets_stability(0.5, 0.5));
        assert!(meets_stability(0.5 - 1e-10, 0.5));
        assert!(!meets_stability(0.49, 0.5));
        assert!(!meets_stability(0.0, 0.0));
        assert!(meets_stability(1e-6, 0.0));
        // The same verdicts in units 1e-12 as large.
        assert!(meets_stability(0.5e-12 - 1e-22, 0.5e-12));
        assert!(!meets_stability(0.49e-12, 0.5e-12));
        assert!(!meets_stability(f64::NAN, 0.0));
    }
}
