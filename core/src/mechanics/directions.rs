//! The 76 directions of the paper's equation (9): vertices of a hyperpolyhedron circumscribed about the
//! unit 6-ball, so the stability value computed with them is a lower bound of the inscribed radius.

use nalgebra::Vector6;

/// Number of directions.
pub const DIRECTION_COUNT: usize = 76;

/// The directions `+-k e_i` (indices 0..12: `+k e_0, -k e_0, +k e_1, ...`) followed by
/// `k/sqrt6 (+-1, ..., +-1)` (indices 12..76, bit `b` of `index - 12` set meaning component `b` negative),
/// with `k = 2 sqrt(3 - sqrt 6)`.
pub fn directions() -> Vec<Vector6<f64>> {
    let k = 2.0 * (3.0 - 6f64.sqrt()).sqrt();
    let mut out = Vec::with_capacity(DIRECTION_COUNT);
    for i in 0..6 {
        for sign in [1.0, -1.0] {
            let mut v = Vector6::zeros();
            v[i] = sign * k;
            out.push(v);
        }
    }
    let d = k / 6f64.sqrt();
    for bits in 0..64u32 {
        out.push(Vector6::from_fn(
            |i, _| {
                if bits & (1 << i) != 0 { -d } else { d }
            },
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every facet of the hull is at distance >= 1 from the origin: check along many random unit
    /// vectors that the support function is at least 1.
    #[test]
    fn hull_contains_unit_ball() {
        let ds = directions();
        assert_eq!(ds.len(), DIRECTION_COUNT);
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..2000 {
            let y = Vector6::from_fn(|_, _| rnd()).normalize();
            let h = ds.iter().map(|l| l.dot(&y)).fold(f64::MIN, f64::max);
            assert!(h >= 1.0 - 1e-12, "support {h}");
        }
    }
}
