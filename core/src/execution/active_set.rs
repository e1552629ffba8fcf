//! A primal active-set solve of one instant, for what the convex program of [`super::instant`]
//! cannot answer: there a sliding contact's friction is a constant force within a round, so an
//! object pushed off-centre while it slides has nothing that resists its turn. Here the friction of
//! a sliding contact is `mu N` with `N` its spring force, linear in the deviation for a given active
//! set, so the turn is resisted as the table's load shifts. Each iteration solves the (non-symmetric)
//! 6 x 6 balance of the current active set, then switches every contact that breaks it: a pushing
//! normal spring that would pull lets go, a free one that would penetrate pushes, a sticking contact
//! beyond `mu N` slips along its force, a slipping one whose slip runs with its friction sticks.

use nalgebra::{Matrix6, Vector3, Vector6};

use super::instant::{
    ContactForce, ElasticContact, Load, Role, motion_row as row, scaled_deviation,
};
use super::stiffness::Stiffness;
use crate::mechanics::tangent_basis;

/// Most active-set iterations.
const MAX_ITERATIONS: usize = 40;

/// The deviation `(d, phi)` (m, rad; object frame) and the contact forces of a consistent active
/// set, or `None` when none is found within the iterations or its balance is singular.
/// `previous`: the previous deviation (m, rad). The iteration starts with every normal spring
/// pushing and every contact sticking (but those the plan slides).
pub fn solve(
    contacts: &[ElasticContact],
    load: &Load,
    previous: &Vector6<f64>,
    stiffness: &Stiffness,
) -> Option<(Vector3<f64>, Vector3<f64>, Vec<ContactForce>)> {
    solve_from(contacts, load, previous, stiffness, None)
}

/// [`solve`] starting from the active set of the forces `start` (one per contact): the springs
/// that push there push, the contacts that slip there slip along their friction force, so that
/// the iteration ends at the consistent set nearest to an approximate split.
pub fn solve_from(
    contacts: &[ElasticContact],
    load: &Load,
    previous: &Vector6<f64>,
    stiffness: &Stiffness,
    start: Option<&[ContactForce]>,
) -> Option<(Vector3<f64>, Vector3<f64>, Vec<ContactForce>)> {
    let (l, w) = (load.length, load.force_scale);
    let k_max = stiffness.largest();
    let delta = w / k_max;
    let prev = scaled_deviation(previous, l, delta);
    struct Geometry {
        n: Vector6<f64>,
        t: [Vector6<f64>; 2],
        basis: [Vector3<f64>; 2],
        offsets: [f64; 2],
        k_n: Option<f64>,
        k_t: f64,
    }
    let geometry: Vec<Geometry> = contacts
        .iter()
        .map(|c| {
            let r = c.point / l;
            let (t1, t2) = tangent_basis(&c.normal);
            let t = [row(&t1, &r), row(&t2, &r)];
            let carried = c.carried / delta;
            let offsets = [
                carried.dot(&t1) - t[0].dot(&prev),
                carried.dot(&t2) - t[1].dot(&prev),
            ];
            let (k_n, k_t) = stiffness.of(&c.role);
            Geometry {
                n: row(&c.normal, &r),
                t,
                basis: [t1, t2],
                offsets,
                k_n: k_n.map(|k| k / k_max),
                k_t: k_t / k_max,
            }
        })
        .collect();
    // The active set: which normal springs push, and the slip direction (tangent coordinates) of
    // the contacts that slip; contacts the plan slides always slip along their planned direction.
    let tiny = 1e-9;
    let mut pushes: Vec<bool> = geometry
        .iter()
        .enumerate()
        .map(|(i, g)| g.k_n.is_some() && start.is_none_or(|f| f[i].normal > tiny * w))
        .collect();
    let mut slipping: Vec<Option<[f64; 2]>> = contacts
        .iter()
        .zip(&geometry)
        .enumerate()
        .map(|(i, (c, g))| match (c.role, start.map(|f| &f[i])) {
            (Role::Table { sliding: Some(v) }, _) => {
                Some([-v.dot(&g.basis[0]), -v.dot(&g.basis[1])])
            }
            (_, Some(f)) if f.slip.norm() > tiny * delta => {
                let t = [f.tangential.dot(&g.basis[0]), f.tangential.dot(&g.basis[1])];
                let size = t[0].hypot(t[1]);
                (size > 0.0).then(|| [t[0] / size, t[1] / size])
            }
            _ => None,
        })
        .collect();
    let load_w = Vector6::new(
        load.force.x / w,
        load.force.y / w,
        load.force.z / w,
        load.moment.x / (w * l),
        load.moment.y / (w * l),
        load.moment.z / (w * l),
    );
    for _ in 0..MAX_ITERATIONS {
        // Balance: sum of contact wrenches (linear in xi) + load = 0, as A xi = b.
        let mut a = Matrix6::<f64>::zeros();
        let mut b = -load_w;
        for ((c, g), (&push, slip)) in contacts
            .iter()
            .zip(&geometry)
            .zip(pushes.iter().zip(&slipping))
        {
            // Normal force N = k_n (-n . xi) (or the command), as coefficients (c0 + c1 . xi).
            let (n0, n1) = match (c.role, g.k_n) {
                (Role::Force { commanded }, _) => (commanded / w, Vector6::zeros()),
                (_, Some(k)) if push => (0.0, -g.n * k),
                _ => (0.0, Vector6::zeros()),
            };
            // Its wrench n N.
            b -= g.n * n0;
            a += g.n * n1.transpose();
            match slip {
                // Friction mu N along the slip's opposite, its direction held.
                Some(dir) => {
                    let f = g.t[0] * dir[0] + g.t[1] * dir[1];
                    b -= f * (c.friction * n0);
                    a += f * (n1 * c.friction).transpose();
                }
                // The tangential spring: T_a = -k_t (offset_a + t_a . xi).
                None => {
                    for k in 0..2 {
                        b += g.t[k] * (g.k_t * g.offsets[k]);
                        a -= g.t[k] * g.t[k].transpose() * g.k_t;
                    }
                }
            }
        }
        let xi = a.lu().solve(&b)?;
        if !xi.iter().all(|v| v.is_finite()) {
            return None;
        }
        // The forces of this set, and what breaks it.
        let mut changed = false;
        let mut forces = Vec::with_capacity(contacts.len());
        for (i, (c, g)) in contacts.iter().zip(&geometry).enumerate() {
            let depth = -g.n.dot(&xi);
            let normal = match (c.role, g.k_n) {
                (Role::Force { commanded }, _) => commanded / w,
                (_, Some(k)) if pushes[i] => k * depth,
                _ => 0.0,
            };
            if g.k_n.is_some() {
                let push = if pushes[i] {
                    normal >= -1e-12
                } else {
                    depth > 1e-12
                };
                if push != pushes[i] {
                    pushes[i] = push;
                    changed = true;
                }
            }
            let free = [
                g.offsets[0] + g.t[0].dot(&xi),
                g.offsets[1] + g.t[1].dot(&xi),
            ];
            let limit = c.friction * normal.max(0.0);
            let sliding = matches!(c.role, Role::Table { sliding: Some(_) });
            let (tangential, stretch, slip) = match slipping[i] {
                Some(dir) => {
                    let t = [dir[0] * limit, dir[1] * limit];
                    let e = [-t[0] / g.k_t, -t[1] / g.k_t];
                    let s = [free[0] - e[0], free[1] - e[1]];
                    // A slip that runs with its friction force: the contact sticks instead.
                    if !sliding && s[0] * t[0] + s[1] * t[1] > 1e-12 {
                        slipping[i] = None;
                        changed = true;
                    }
                    (t, e, if sliding { [0.0, 0.0] } else { s })
                }
                None => {
                    let t = [-g.k_t * free[0], -g.k_t * free[1]];
                    let size = t[0].hypot(t[1]);
                    if size > limit * (1.0 + 1e-9) + 1e-12 {
                        slipping[i] = Some([t[0] / size, t[1] / size]);
                        changed = true;
                    }
                    (t, free, [0.0, 0.0])
                }
            };
            let v = |x: [f64; 2]| g.basis[0] * x[0] + g.basis[1] * x[1];
            forces.push(ContactForce {
                normal: normal.max(0.0) * w,
                tangential: v(tangential) * w,
                stretch: v(stretch) * delta,
                slip: v(slip) * delta,
            });
        }
        if !changed {
            return Some((
                Vector3::new(xi[0], xi[1], xi[2]) * delta,
                Vector3::new(xi[3], xi[4], xi[5]) * (delta / l),
                forces,
            ));
        }
    }
    None
}
