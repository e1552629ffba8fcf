//! Wrenches and the scaling of the stability measure.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Wrench `[f; p x f]` of a force `f` (N) applied at `p` (m), about the centre of mass, object frame.
pub fn wrench(p: &Vector3<f64>, f: &Vector3<f64>) -> Vector6<f64> {
    let m = p.cross(f);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// The upper-triangular `U` with `R = U^T U`, `R = diag(I3, M J^-1)` (paper eq. 7).
///
/// `||Q||_R = |U Q|` is the coordinate-invariant norm of a wrench `Q`. `J` is inverted in the units
/// of its own size: `M J^-1 = (M / s) (J / s)^-1` with `s` the power of two nearest its largest
/// entry, so no determinant over- or underflows whatever the units (an inverse of the raw tensor
/// overflowed at 1e103 kg m^2 and underflowed at 1e-110), and, the scaling by a power of two being
/// exact, the result is bit for bit the direct formula's wherever that one is finite. Returns
/// `None` when `J` is not positive definite to working precision, or `M` or `J` is not finite and
/// positive.
pub fn scaling(mass: f64, inertia: &Matrix3<f64>) -> Option<Matrix6<f64>> {
    let largest = inertia.abs().max();
    if !(largest.is_finite() && largest > 0.0 && mass.is_finite() && mass > 0.0) {
        return None;
    }
    let s = 2f64.powi(largest.log2().round() as i32);
    let jinv = (inertia / s).try_inverse()? * (mass / s);
    if !jinv.iter().all(|x| x.is_finite()) {
        return None;
    }
    let mut r = Matrix6::identity();
    r.fixed_view_mut::<3, 3>(3, 3).copy_from(&jinv);
    let r = (r + r.transpose()) * 0.5;
    nalgebra::Cholesky::new(r).map(|c| c.l().transpose())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scaling_is_the_same_in_any_units() {
        let j = Matrix3::new(0.5, 0.1, 0.0, 0.1, 0.4, 0.05, 0.0, 0.05, 0.7);
        let reference = scaling(2.0, &j).unwrap();
        let r = reference.transpose() * reference;
        let mut want = Matrix6::identity();
        want.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(j.try_inverse().unwrap() * 2.0));
        assert!((r - want).abs().max() < 1e-12);
        // Inertia and mass in units 1e-120 .. 1e120 apart: U's moment block scales by
        // sqrt(mass factor / inertia factor), nothing over- or underflows.
        for (fm, fj) in [(1.0, 1e103), (1.0, 1e-110), (1e20, 1e-100), (1e-9, 1e120)] {
            let u = scaling(2.0 * fm, &(j * fj)).unwrap();
            let k: f64 = (fm / fj).sqrt();
            let block = u.fixed_view::<3, 3>(3, 3) / k;
            let rel = (block - reference.fixed_view::<3, 3>(3, 3)).abs().max();
            assert!(rel < 1e-12, "{fm} {fj}: {rel}");
        }
        assert!(scaling(1.0, &Matrix3::zeros()).is_none());
        assert!(
            scaling(
                1.0,
                &Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, -1.0))
            )
            .is_none()
        );
    }
}
