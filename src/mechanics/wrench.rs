//! Wrenches and the scaling of the stability measure.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Wrench `[f; p x f]` of a force `f` (N) applied at `p` (m), about the centre of mass, object frame.
pub fn wrench(p: &Vector3<f64>, f: &Vector3<f64>) -> Vector6<f64> {
    let m = p.cross(f);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// The upper-triangular `U` with `R = U^T U`, `R = diag(I3, M J^-1)` (paper eq. 7).
///
/// `||Q||_R = |U Q|` is the coordinate-invariant norm of a wrench `Q`. Returns `None` when `J` is not
/// positive definite.
pub fn scaling(mass: f64, inertia: &Matrix3<f64>) -> Option<Matrix6<f64>> {
    let jinv = inertia.try_inverse()?;
    let mut r = Matrix6::identity();
    r.fixed_view_mut::<3, 3>(3, 3).copy_from(&(jinv * mass));
    let r = (r + r.transpose()) * 0.5;
    nalgebra::Cholesky::new(r).map(|c| c.l().transpose())
}
