//! Polyhedral friction cones (`docs/design.md` section 2).

use nalgebra::Vector3;

/// Tangent basis `(t1, t2)` of a contact with unit inward normal `n`, object frame.
///
/// `t1` is the normalised projection of the object x axis onto the tangent plane, or of the y axis when
/// `|n . x| >= 0.9`; `t2 = n x t1`. This is the convention that reproduces the paper's numbers.
pub fn tangent_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let axis = if n.x.abs() >= 0.9 {
        Vector3::y()
    } else {
        Vector3::x()
    };
    let t1 = (axis - n * n.dot(&axis)).normalize();
    let t2 = n.cross(&t1);
    (t1, t2)
}

/// Friction coefficients above this are used as this value: the cone's half-angle is then within
/// 0.06 degrees of a right angle, while larger values only make the normal component of each edge
/// vanish numerically (a coefficient of 1e12 would make the LPs meaningless).
pub const MAX_EFFECTIVE_FRICTION: f64 = 1000.0;

/// The `s` unit edge vectors of the polyhedral friction cone at a sticking contact:
/// `c_i = (n + mu (cos th_i t1 + sin th_i t2)) / sqrt(1 + mu^2)`, `th_i = 2 pi i / s`.
///
/// `n` must be a unit vector (inward normal), `mu >= 0` (capped at `MAX_EFFECTIVE_FRICTION`).
pub fn cone_edges(n: &Vector3<f64>, mu: f64, s: usize) -> Vec<Vector3<f64>> {
    let mu = mu.min(MAX_EFFECTIVE_FRICTION);
    let (t1, t2) = tangent_basis(n);
    let scale = 1.0 / (1.0 + mu * mu).sqrt();
    (0..s)
        .map(|i| {
            let th = 2.0 * std::f64::consts::PI * i as f64 / s as f64;
            (n + (t1 * th.cos() + t2 * th.sin()) * mu) * scale
        })
        .collect()
}

/// The single edge `normalise(n - mu v_t/|v_t|)` of a sliding contact, whose tangential velocity is
/// `v_t` (non-zero, perpendicular to the unit normal `n`).
pub fn sliding_edge(n: &Vector3<f64>, mu: f64, v_t: &Vector3<f64>) -> Vector3<f64> {
    let mu = mu.min(MAX_EFFECTIVE_FRICTION);
    (n - v_t.normalize() * mu).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_are_unit_and_make_the_friction_angle() {
        let n = Vector3::new(1.0, 2.0, -0.5).normalize();
        for c in cone_edges(&n, 0.5, 7) {
            assert!((c.norm() - 1.0).abs() < 1e-12);
            let tan = c.cross(&n).norm() / c.dot(&n);
            assert!((tan - 0.5).abs() < 1e-12);
        }
    }

    #[test]
    fn basis_switches_axis_near_x() {
        let (t1, t2) = tangent_basis(&Vector3::new(-1.0, 0.0, 0.0));
        assert!((t1 - Vector3::y()).norm() < 1e-12);
        assert!((t2 - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
    }

    #[test]
    fn sliding_edge_opposes_motion() {
        let c = sliding_edge(&Vector3::z(), 0.2, &Vector3::new(-1.0, 0.0, 0.0));
        let expect = Vector3::new(0.2, 0.0, 1.0).normalize();
        assert!((c - expect).norm() < 1e-12);
    }
}
