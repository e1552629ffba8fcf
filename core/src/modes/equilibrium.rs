//! Contact systems for feasibility questions that need no LP solver: "can these contacts balance
//! this wrench?", with a point or a checked Farkas vector as the answer.

use nalgebra::Vector6;

use crate::lp::DenseSystem;
use crate::mechanics::{FingerColumns, Statics};

/// The system `A_env k_env + sum_i A_i k_i = t`, `nu_i . k_i <= f_max,i`, `k >= 0` for the
/// environment columns `environment` and the fingers `fingers` (scaled wrench space); returns the
/// system and the `<=` right-hand sides. The equality right-hand side `t` is given per question.
pub fn contact_system(
    environment: &[Vector6<f64>],
    fingers: &[&FingerColumns],
) -> (DenseSystem, Vec<f64>) {
    let mut a_eq = vec![Vec::new(); 6];
    for col in environment
        .iter()
        .chain(fingers.iter().flat_map(|f| &f.columns))
    {
        for (r, row) in a_eq.iter_mut().enumerate() {
            row.push(col[r]);
        }
    }
    let n = a_eq[0].len();
    let mut a_le = Vec::with_capacity(fingers.len());
    let mut b_le = Vec::with_capacity(fingers.len());
    let mut offset = environment.len();
    for f in fingers {
        let mut row = vec![0.0; n];
        row[offset..offset + f.columns.len()].copy_from_slice(&f.normal_components);
        offset += f.columns.len();
        a_le.push(row);
        b_le.push(f.max_normal_force);
    }
    (DenseSystem { n, a_eq, a_le }, b_le)
}

/// Whether the scene provably has no equilibrium for any mode vector: no contact forces within the
/// limits balance the known wrench (a Farkas vector checked from the data proves it). `false` means
/// an equilibrium exists or could not be refuted.
pub fn no_equilibrium(statics: &Statics) -> bool {
    let fingers: Vec<&FingerColumns> = statics.fingers.iter().collect();
    let (system, b_le) = contact_system(&statics.environment_columns, &fingers);
    let t = -statics.known;
    matches!(system.decide(t.as_slice(), &b_le), Err(Some(_)))
}
