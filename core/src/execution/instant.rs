//! One instant of the compliant quasi-static model: the object's small displacement from its
//! planned pose and the contact forces that the contacts' stiffnesses select among the equilibria.
//!
//! **Model.** The object is rigid; it deviates from the planned pose by a small displacement
//! `xi = (d, phi)` (translation of the centre of mass, rotation vector; object frame), which moves
//! the material point at `r` by `u = d + phi x r`. Each table contact and each position finger is a
//! normal spring (unilateral: it pushes `N = k_n max(0, -n . u)`, never pulls); a force finger
//! pushes its commanded normal force whatever the displacement. Every contact has a tangential
//! spring whose stretch `e` is carried from instant to instant, with Coulomb friction: the spring
//! force `|T| = k_t |e|` stays within `mu N`, beyond it the contact slips (the stretch stays at the
//! limit and the slip absorbs the rest, in the direction of the force: maximal dissipation). A
//! table contact the plan slides pushes its kinetic friction `mu N` against its planned direction
//! (fixed within a round of the fixed point below, so a sliding object's turn is resisted only
//! through the other contacts: see the limitation in `docs/design.md`).
//!
//! **Solution.** For given normal forces `N*` in the friction bounds, the equilibrium minimises the
//! incremental energy `sum k_n p^2 / 2 + sum k_t |e_prev + du_t - s|^2 / 2 + sum mu N* |s| - w . xi`
//! over `xi`, the slips `s` and penetrations `p >= max(0, -n . u)`: a convex second-order cone
//! program (Clarabel, through [`crate::lp::solve_cone`]), whose stationarity is force and moment
//! balance with the spring laws and Coulomb's law with the bound `mu N*`. The normal forces found
//! give the next `N*` (Anderson-accelerated, see [`ANDERSON_MEMORY`]) until they repeat (a fixed
//! point: the Coulomb problem itself is not convex). Solved in units of the force scale `W`, the
//! object's radius `L` for moment arms and the deflection `W / k_max` for displacements, so that
//! the numbers the solver sees do not depend on the units and the deflections are of order one.

use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};

use super::stiffness::Stiffness;
use crate::error::Result;
use crate::lp::{ConeOutcome, ConeProgram, ConeRow, solve_cone};
use crate::mechanics::tangent_basis;

/// Largest deviation from the planned pose the small-displacement model answers, as a fraction of
/// the object's radius (translation) and in radians (rotation): beyond it the object is not held
/// (the energy has no minimum, or only one the contacts reach by letting the object go).
pub const MAX_DEVIATION: f64 = 0.05;

/// Most fixed-point rounds of the normal forces.
pub const MAX_ROUNDS: usize = 60;
/// Most rounds whose friction bounds hold no equilibrium: beyond them the rounds are cycling between
/// bounds that hold the object and bounds that let it go, and the instant is answered as one that
/// does not settle. (Over the instants of the `plans/` tasks that settle, at most 7 rounds lost the
/// equilibrium; with plain substitution, the ones that lost it 14 times or more never settled
/// within [`MAX_ROUNDS`].)
pub const MAX_LOST_ROUNDS: usize = 12;
/// The fixed point is reached when no normal force moves by more than this fraction of the force
/// scale between two rounds.
pub const ROUND_TOLERANCE: f64 = 1e-7;

/// What a contact is in the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Role {
    /// A table contact; `sliding`: the planned unit direction (object frame) its material point
    /// slides in, `None` when it sticks.
    Table {
        /// Planned sliding direction of the object's material point, if it slides.
        sliding: Option<Vector3<f64>>,
    },
    /// A position-controlled finger (a stiff servo about its planned point).
    Position,
    /// A force-controlled finger pushing `commanded` newtons along its normal.
    Force {
        /// Commanded normal force (N).
        commanded: f64,
    },
}

/// A contact as the model sees it at one instant, with the elastic state carried to it.
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticContact {
    /// What it is.
    pub role: Role,
    /// Contact point (object frame, m).
    pub point: Vector3<f64>,
    /// Inward unit normal (object frame).
    pub normal: Vector3<f64>,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Tangential relative displacement (object frame, m) of the object's material point against
    /// the other body since the previous instant that is not slip already accounted for, plus the
    /// stretch carried from it: the tangential stretch before this instant's displacement.
    pub carried: Vector3<f64>,
    /// The normal force (N) of the previous instant, the first guess of the friction bound
    /// (`None`: a new contact).
    pub previous_normal: Option<f64>,
}

/// The force one contact exerts on the object at an instant, and its elastic state.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactForce {
    /// Normal force (N, >= 0).
    pub normal: f64,
    /// Tangential force on the object (N, object frame, in the tangent plane).
    pub tangential: Vector3<f64>,
    /// Tangential stretch after this instant (object frame, m): carried to the next one.
    pub stretch: Vector3<f64>,
    /// Slip during this instant (object frame, m): the material point's motion against the other
    /// body beyond the stretch, in the direction it moves (zero for a contact the plan slides:
    /// its slide is the plan's, not the model's).
    pub slip: Vector3<f64>,
}

impl ContactForce {
    /// `|T| / (mu N)`: 1 at the friction limit (0 for a contact without load or friction, when
    /// the tangential force is zero too).
    pub fn friction_use(&self, friction: f64) -> f64 {
        let t = self.tangential.norm();
        if t == 0.0 {
            0.0
        } else if friction * self.normal > 0.0 {
            t / (friction * self.normal)
        } else {
            f64::INFINITY
        }
    }
}

/// The split of one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Split {
    /// Deviation of the centre of mass from the planned pose (object frame, m).
    pub displacement: Vector3<f64>,
    /// Deviation of the orientation (rotation vector, object frame, rad).
    pub rotation: Vector3<f64>,
    /// One per contact, in order.
    pub contacts: Vec<ContactForce>,
    /// Fixed-point rounds taken.
    pub rounds: usize,
    /// Whether the normal forces reached a fixed point within [`MAX_ROUNDS`].
    pub converged: bool,
    /// Force and moment balance of the split: the largest residual component over the force
    /// scale (moments over the force scale times the radius). About 1e-12 when the active set was
    /// solved exactly; up to the solver's tolerance (1e-4) when only its interior point is known.
    pub residual: f64,
    /// Smallest over largest eigenvalue of the stiffness of the loaded contacts (their normal and
    /// tangential springs, in the solver's units): near 0, a free axis that no contact resists
    /// (two pinching fingers and nothing else about the line through them).
    pub conditioning: f64,
}

/// How an instant ends in the model.
#[derive(Debug, Clone, PartialEq)]
pub enum InstantOutcome {
    /// The contacts hold the object: the split.
    Held(Split),
    /// Nothing resists some direction of the load: the object is not held.
    NotHeld,
}

/// The load and units of an instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// Known force on the object (N, object frame): gravity plus any external force.
    pub force: Vector3<f64>,
    /// Known moment about the centre of mass (N m, object frame).
    pub moment: Vector3<f64>,
    /// Length unit of the solve (m): the object's radius.
    pub length: f64,
    /// Force unit of the solve (N): the largest of the weight and the force limits.
    pub force_scale: f64,
}

/// Solve one instant: `contacts` with their carried state, under `load`, from the previous
/// deviation `previous` (`(d, phi)`, object frame). `task` names the instant in solver errors.
pub fn solve_instant(
    contacts: &[ElasticContact],
    load: &Load,
    previous: &Vector6<f64>,
    stiffness: &Stiffness,
    task: &str,
) -> Result<InstantOutcome> {
    let w = load.force_scale;
    // The first friction bounds: the carried normal forces (a guess), or the force scale.
    let first_bounds = |carried: bool| -> Vec<f64> {
        contacts
            .iter()
            .map(|c| match c.role {
                Role::Force { commanded } => commanded / w,
                _ => c.previous_normal.filter(|_| carried).map_or(1.0, |n| n / w),
            })
            .collect()
    };
    let mut bounds = first_bounds(true);
    // Whether the rounds still start from carried normal forces: a guess that holds nothing (a
    // finger lightly loaded at the step before, whose friction bound is then too small for any
    // equilibrium) is not the instant's answer; the rounds start again from the force scale.
    let mut from_carried = contacts.iter().any(|c| c.previous_normal.is_some());
    // The last bounds whose equilibrium exists: a round that loses it (the friction bounds of a
    // round can be too small for any equilibrium when the true fixed point has one) goes halfway
    // back instead.
    let mut last: Option<(Vec<f64>, Split)> = None;
    let mut lost = false;
    let mut losses = 0;
    let mut history = Anderson::default();
    for round in 1..=MAX_ROUNDS {
        // The first round's solver failure is the caller's; a later one means these bounds hold
        // nothing (an unbounded problem can end as a numerical error).
        let found = match solve_bounded(contacts, load, previous, stiffness, &bounds, task) {
            Ok(found) => found,
            Err(e) if last.is_none() => return Err(e),
            Err(_) => None,
        };
        let found = found.filter(|s| {
            s.displacement.norm() <= MAX_DEVIATION * load.length
                && s.rotation.norm() <= MAX_DEVIATION
        });
        lost = found.is_none();
        let Some(found) = found else {
            losses += 1;
            history.clear();
            match &last {
                None if from_carried => {
                    from_carried = false;
                    losses = 0;
                    bounds = first_bounds(false);
                    continue;
                }
                None => return Ok(active_set_or_not_held(contacts, load, previous, stiffness)),
                Some(_) if losses >= MAX_LOST_ROUNDS => break,
                Some((good, _)) => {
                    for (b, g) in bounds.iter_mut().zip(good) {
                        *b = 0.5 * (*b + g);
                    }
                    continue;
                }
            }
        };
        let normals: Vec<f64> = found.contacts.iter().map(|c| c.normal / w).collect();
        let moved = largest_difference(&normals, &bounds);
        if moved <= ROUND_TOLERANCE {
            let split = Split {
                rounds: round,
                converged: true,
                ..found
            };
            return Ok(InstantOutcome::Held(exact_where_possible(
                split, contacts, load, previous, stiffness,
            )));
        }
        last = Some((bounds.clone(), found));
        // A restart's plain step is relaxed after the first rounds: it settles the two-cycle of
        // a contact whose friction bound decides whether it sticks.
        bounds = history.next(&bounds, &normals, if round < 10 { 1.0 } else { 0.5 });
    }
    // Not settled (or cycling, see [`MAX_LOST_ROUNDS`]): the last equilibrium found, marked so,
    // unless the last rounds held nothing or it breaks Coulomb's law against its own normal forces
    // by more than 1% (then no equilibrium the friction can hold was found).
    let coulomb = |split: &Split| {
        contacts
            .iter()
            .zip(&split.contacts)
            .all(|(c, f)| f.tangential.norm() <= 1.01 * c.friction * f.normal + 1e-9 * w)
    };
    Ok(match last {
        Some((_, split)) if !lost && coulomb(&split) => InstantOutcome::Held(Split {
            rounds: MAX_ROUNDS,
            converged: false,
            ..split
        }),
        _ => active_set_or_not_held(contacts, load, previous, stiffness),
    })
}

/// The largest `|a_i - b_i|`.
fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Rounds of the normal forces' fixed point that an accelerated step looks back on.
pub const ANDERSON_MEMORY: usize = 5;

/// Anderson acceleration of the fixed point `b = G(b)` of the friction bounds (`G`: the normal
/// forces of the equilibrium for bounds `b`). The next bounds combine the latest rounds' images
/// with the weights that cancel their residuals `G(b) - b` as far as they can (least squares), so
/// that where the active set does not change, and `G` is affine, a few rounds reach the fixed
/// point (plain substitution converges only at the rate of `G`'s contraction, which is slow near
/// the friction limit, and not at all on the two-cycle of a contact whose bound decides whether
/// it sticks). It restarts from the latest round when a round's residual grows or a round finds
/// no equilibrium (a restart's step is the plain one, `b + relax (G(b) - b)`), and bounds never go
/// below zero. Only the rounds' bounds change: the answer is still a round whose normal forces
/// repeat its bounds within [`ROUND_TOLERANCE`].
///
/// Measured over the instants of the `plans/` tasks' searches and rounds: the instants that
/// settle took at most 25 rounds (57 with plain substitution), the model's share of planning time
/// fell from 5.0 to 2.9 s summed, and the verdicts of the plans written are the same.
#[derive(Debug, Default)]
struct Anderson {
    /// Recent rounds' bounds and images, oldest first.
    rounds: Vec<(Vec<f64>, Vec<f64>)>,
}

impl Anderson {
    /// Forget the rounds so far.
    fn clear(&mut self) {
        self.rounds.clear();
    }

    /// The bounds for the round after one at `bounds` whose normal forces were `image` (both in
    /// units of the force scale); `relax` in (0, 1] scales a restart's plain step.
    fn next(&mut self, bounds: &[f64], image: &[f64], relax: f64) -> Vec<f64> {
        let residual = |(b, g): &(Vec<f64>, Vec<f64>)| -> Vec<f64> {
            g.iter().zip(b).map(|(g, b)| g - b).collect()
        };
        let latest = (bounds.to_vec(), image.to_vec());
        let f = residual(&latest);
        if self
            .rounds
            .last()
            .is_some_and(|(b, g)| largest_difference(g, b) < largest_difference(image, bounds))
        {
            self.rounds.clear();
        }
        self.rounds.push(latest);
        if self.rounds.len() > ANDERSON_MEMORY + 1 {
            self.rounds.remove(0);
        }
        let k = self.rounds.len() - 1;
        if k == 0 {
            return bounds
                .iter()
                .zip(image)
                .map(|(b, g)| b + relax * (g - b))
                .collect();
        }
        let n = f.len();
        let residuals: Vec<Vec<f64>> = self.rounds.iter().map(residual).collect();
        let differences = DMatrix::from_fn(n, k, |i, j| residuals[j + 1][i] - residuals[j][i]);
        let Ok(weights) = differences
            .svd(true, true)
            .solve(&DVector::from_column_slice(&f), 1e-12)
        else {
            self.rounds.clear();
            return image.to_vec();
        };
        let next: Vec<f64> = (0..n)
            .map(|i| {
                let step: f64 = (0..k)
                    .map(|j| weights[j] * (self.rounds[j + 1].1[i] - self.rounds[j].1[i]))
                    .sum();
                (image[i] - step).max(0.0)
            })
            .collect();
        if next.iter().all(|b| b.is_finite()) {
            next
        } else {
            self.rounds.clear();
            image.to_vec()
        }
    }
}

/// What the active-set solve ([`super::active_set`]) finds when the convex rounds hold nothing:
/// its split, when it lies within the small-displacement model; else not held.
fn active_set_or_not_held(
    contacts: &[ElasticContact],
    load: &Load,
    previous: &Vector6<f64>,
    stiffness: &Stiffness,
) -> InstantOutcome {
    match held_by_active_set(contacts, load, previous, stiffness, None) {
        Some(split) => InstantOutcome::Held(split),
        None => InstantOutcome::NotHeld,
    }
}

/// The split of the active-set iteration (from the active set of `start`, if given), if it finds
/// a consistent set within the deviation the model answers.
fn held_by_active_set(
    contacts: &[ElasticContact],
    load: &Load,
    previous: &Vector6<f64>,
    stiffness: &Stiffness,
    start: Option<&[ContactForce]>,
) -> Option<Split> {
    match super::active_set::solve_from(contacts, load, previous, stiffness, start) {
        Some((d, phi, forces))
            if d.norm() <= MAX_DEVIATION * load.length && phi.norm() <= MAX_DEVIATION =>
        {
            let (residual, conditioning) = assess(contacts, load, &forces, stiffness);
            Some(Split {
                displacement: d,
                rotation: phi,
                contacts: forces,
                rounds: 0,
                converged: true,
                residual,
                conditioning,
            })
        }
        _ => None,
    }
}

/// A settled split whose balance is only the interior point's (its active set did not polish:
/// contacts exactly at their friction limit, as at a rest after a slide) replaced by the
/// active-set iteration's started from the split's own active set, when that finds a consistent
/// set that balances better. At the fixed point a slipping contact's bound is its own normal
/// force, so both solve the same equations; started elsewhere, the iteration can end at another
/// equilibrium of the (non-unique) Coulomb problem, one with the table unloaded.
fn exact_where_possible(
    split: Split,
    contacts: &[ElasticContact],
    load: &Load,
    previous: &Vector6<f64>,
    stiffness: &Stiffness,
) -> Split {
    if split.residual <= POLISHED_RESIDUAL {
        return split;
    }
    match held_by_active_set(contacts, load, previous, stiffness, Some(&split.contacts)) {
        Some(exact) if exact.residual < split.residual => Split {
            rounds: split.rounds,
            ..exact
        },
        _ => split,
    }
}

/// Balance residual (over the force scale) up to which a split counts as solved exactly.
pub const POLISHED_RESIDUAL: f64 = 1e-6;

/// Row of `a . u(xi)` over the six deviation variables (scaled units: `r` in radii); also the
/// wrench, in the same units, of a unit force along `a` at `r`.
pub(super) fn motion_row(a: &Vector3<f64>, r: &Vector3<f64>) -> Vector6<f64> {
    let m = r.cross(a);
    Vector6::new(a.x, a.y, a.z, m.x, m.y, m.z)
}

/// A deviation `(d, phi)` (m, rad) in the solver's units: `d / delta` and `phi L / delta`.
pub(super) fn scaled_deviation(v: &Vector6<f64>, length: f64, delta: f64) -> Vector6<f64> {
    Vector6::from_iterator(
        v.iter()
            .enumerate()
            .map(|(i, x)| if i < 3 { x / delta } else { x * length / delta }),
    )
}

/// The equilibrium for fixed friction bounds `bounds` (normal forces in units of the force
/// scale), or `None` when the energy has no minimum (nothing resists some direction).
fn solve_bounded(
    contacts: &[ElasticContact],
    load: &Load,
    previous: &Vector6<f64>,
    stiffness: &Stiffness,
    bounds: &[f64],
    task: &str,
) -> Result<Option<Split>> {
    // Units: forces in W, moment arms in radii L, deflections in delta = W / k_max (so every
    // scaled stiffness is at most 1 and the solver's tolerances bite on the deflections), rotations
    // in delta / L.
    let (l, w) = (load.length, load.force_scale);
    let k_max = stiffness.largest();
    let delta = w / k_max;
    let scaled = |k: f64| k / k_max;
    let mut cp = ConeProgram::new(6);
    // The load's potential: -f . d - m . phi (units of W L), with the force fingers' below; kept
    // apart too for the active-set solve.
    let mut linear = [0.0; 6];
    for i in 0..3 {
        linear[i] -= load.force[i] / w;
        linear[3 + i] -= load.moment[i] / (w * l);
    }
    let previous = scaled_deviation(previous, l, delta);
    let mut slots = Vec::with_capacity(contacts.len());
    for (c, &bound) in contacts.iter().zip(bounds) {
        let r = c.point / l;
        let n = c.normal;
        let (t1, t2) = tangent_basis(&n);
        let normal_row = motion_row(&n, &r);
        // Normal: a spring (penetration p >= -n.u, p >= 0) or the commanded force.
        let (k_n, k_t) = stiffness.of(&c.role);
        if let Role::Force { commanded } = c.role {
            for (i, v) in normal_row.iter().enumerate() {
                linear[i] -= commanded / w * v;
            }
        }
        let p = k_n.map(|k| {
            let p = cp.add_variable(0.0);
            cp.p.push((p, p, scaled(k)));
            let mut row: Vec<(usize, f64)> = normal_row.iter().copied().enumerate().collect();
            for e in row.iter_mut() {
                e.1 = -e.1;
            }
            row.push((p, -1.0));
            cp.rows.push(ConeRow::Le(row, 0.0));
            cp.rows.push(ConeRow::Le(vec![(p, -1.0)], 0.0));
            p
        });
        // Tangential. A contact the plan slides pushes its kinetic friction against the planned
        // direction, mu N* (a constant force for this round: its work is a linear term). Any other
        // contact: the stretch e = c + B xi - s, with |s| <= tau priced at mu N*.
        let carried = c.carried / delta;
        let mut offsets = [0.0; 2];
        let mut s = None;
        if let Role::Table {
            sliding: Some(v), ..
        } = c.role
        {
            let f = -v * (c.friction * bound.max(0.0));
            for (i, x) in motion_row(&f, &r).iter().enumerate() {
                cp.q[i] -= x;
            }
        } else {
            let tau = cp.add_variable(c.friction * bound.max(0.0));
            let slip = [cp.add_variable(0.0), cp.add_variable(0.0)];
            cp.rows
                .push(ConeRow::SecondOrder(vec![tau, slip[0], slip[1]]));
            for (a, t) in [t1, t2].iter().enumerate() {
                let b = motion_row(t, &r);
                let prev: f64 = b.iter().zip(previous.iter()).map(|(x, y)| x * y).sum();
                offsets[a] = carried.dot(t) - prev;
                let mut row: Vec<(usize, f64)> = b.iter().copied().enumerate().collect();
                row.push((slip[a], -1.0));
                cp.add_square(&row, -offsets[a], scaled(k_t));
            }
            s = Some(slip);
        }
        slots.push(Slot {
            penetration: p,
            slip: s,
            tangents: [t1, t2],
            offsets,
            k_n: k_n.map(scaled),
            k_t: scaled(k_t),
            r,
        });
    }
    for (q, v) in cp.q.iter_mut().zip(linear) {
        *q += v;
    }
    #[cfg(test)]
    tests::CONE_SOLVES.with(|c| c.set(c.get() + 1));
    let x = match solve_cone(&cp, task)? {
        ConeOutcome::Optimal { x, .. } => x,
        ConeOutcome::Unbounded | ConeOutcome::Infeasible => return Ok(None),
    };
    let ipm = Vector6::from_column_slice(&x[..6]);
    // Which normal springs push, which contacts stick, and the slipping ones' friction forces, as
    // the interior-point solution has them; then the deviation solved exactly for that active set
    // (a 6 x 6 system), kept when the set is consistent with it (the interior point's own
    // accuracy is that of its tolerances).
    let scale = 1.0 + x.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let states: Vec<(bool, Option<Vector3<f64>>)> = contacts
        .iter()
        .zip(&slots)
        .zip(bounds)
        .map(|((c, slot), &bound)| {
            let pushes = slot.penetration.is_some_and(|p| x[p] > 1e-9 * scale);
            let limit = c.friction * bound.max(0.0);
            // A slipping contact's force: mu N* against its slip (a sliding one's: against its
            // planned direction).
            let friction = match (c.role, slot.slip) {
                (Role::Table { sliding: Some(v) }, _) => Some(-v * limit),
                (_, Some([s1, s2])) => {
                    let slip = slot.tangents[0] * x[s1] + slot.tangents[1] * x[s2];
                    (slip.norm() > 1e-7 * scale).then(|| -slip.normalize() * limit)
                }
                _ => None,
            };
            (pushes, friction)
        })
        .collect();
    let xi = polish(contacts, &slots, &states, &linear)
        .filter(|xi| consistent(contacts, &slots, &states, xi, bounds))
        .unwrap_or(ipm);
    let mut forces = Vec::with_capacity(contacts.len());
    for ((c, slot), (_, friction)) in contacts.iter().zip(&slots).zip(&states) {
        let n_row = motion_row(&c.normal, &slot.r);
        let normal = match (c.role, slot.k_n) {
            (Role::Force { commanded }, _) => commanded,
            (_, Some(k)) => k * (-n_row.dot(&xi)).max(0.0) * w,
            _ => 0.0,
        };
        // The stretch before slip, per tangent; a sticking contact keeps all of it.
        let free = slot.free(&xi);
        let k_t = slot.k_t;
        let sliding = matches!(c.role, Role::Table { sliding: Some(_) });
        let (e, slip) = match friction {
            // A planned slide is not integrated: its slip is not reported.
            Some(f) if sliding => (-f / k_t, Vector3::zeros()),
            Some(f) => (-f / k_t, free + f / k_t),
            None => (free, Vector3::zeros()),
        };
        forces.push(ContactForce {
            normal,
            tangential: -e * k_t * w,
            stretch: e * delta,
            slip: slip * delta,
        });
    }
    let (residual, conditioning) = assess(contacts, load, &forces, stiffness);
    Ok(Some(Split {
        displacement: Vector3::new(xi[0], xi[1], xi[2]) * delta,
        rotation: Vector3::new(xi[3], xi[4], xi[5]) * (delta / l),
        contacts: forces,
        rounds: 0,
        converged: false,
        residual,
        conditioning,
    }))
}

/// The balance residual of `forces` under `load` (largest component over the force scale, moments
/// over the force scale times the radius) and the conditioning of the stiffness of the loaded
/// contacts (smallest over largest eigenvalue of the sum of their normal and tangential springs).
fn assess(
    contacts: &[ElasticContact],
    load: &Load,
    forces: &[ContactForce],
    stiffness: &Stiffness,
) -> (f64, f64) {
    let l = load.length;
    let wrench = |f: &Vector3<f64>, at: &Vector3<f64>| {
        let m = at.cross(f) / l;
        Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
    };
    let mut balance = wrench(&load.force, &Vector3::zeros());
    balance += Vector6::new(0.0, 0.0, 0.0, load.moment.x, load.moment.y, load.moment.z) / l;
    let mut hessian = Matrix6::<f64>::zeros();
    for (c, f) in contacts.iter().zip(forces) {
        balance += wrench(&(c.normal * f.normal + f.tangential), &c.point);
        if f.normal > 0.0 {
            let r = c.point / l;
            let (k_n, k_t) = stiffness.of(&c.role);
            let k_n = k_n.unwrap_or(0.0);
            let (t1, t2) = tangent_basis(&c.normal);
            for (a, k) in [(c.normal, k_n), (t1, k_t), (t2, k_t)] {
                let v = motion_row(&a, &r);
                hessian += v * v.transpose() * k;
            }
        }
    }
    let eig = hessian.symmetric_eigenvalues();
    let (lo, hi) = eig.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
        (lo.min(v), hi.max(v))
    });
    let conditioning = if hi > 0.0 { (lo / hi).max(0.0) } else { 0.0 };
    (balance.amax() / load.force_scale, conditioning)
}

/// The deviation that minimises the energy for a fixed active set: `states[i]` says whether
/// contact `i`'s normal spring pushes and, for a slipping contact, its friction force (scaled);
/// `load` is the linear term of the deviation. `None` when that system is singular.
fn polish(
    contacts: &[ElasticContact],
    slots: &[Slot],
    states: &[(bool, Option<Vector3<f64>>)],
    load: &[f64],
) -> Option<Vector6<f64>> {
    let mut h = Matrix6::<f64>::zeros();
    let mut g = Vector6::from_column_slice(load);
    for ((c, slot), (pushes, friction)) in contacts.iter().zip(slots).zip(states) {
        if let (true, Some(k)) = (*pushes, slot.k_n) {
            let v = motion_row(&c.normal, &slot.r);
            h += v * v.transpose() * k;
        }
        let k_t = slot.k_t;
        for (a, t) in slot.tangents.iter().enumerate() {
            let b = motion_row(t, &slot.r);
            match friction {
                None => {
                    h += b * b.transpose() * k_t;
                    g += b * (k_t * slot.offsets[a]);
                }
                // A constant force f does work f . u: a linear term -f . B xi.
                Some(f) => g -= b * f.dot(t),
            }
        }
    }
    h.cholesky().map(|ch| ch.solve(&(-g)))
}

/// Whether the active set `states` holds at the deviation `xi`: pushing springs compressed and the
/// others not, sticking contacts within `mu N*`, slipping ones moving against their friction.
fn consistent(
    contacts: &[ElasticContact],
    slots: &[Slot],
    states: &[(bool, Option<Vector3<f64>>)],
    xi: &Vector6<f64>,
    bounds: &[f64],
) -> bool {
    let tol = 1e-9 * (1.0 + xi.amax());
    contacts.iter().zip(slots).zip(states).zip(bounds).all(
        |(((c, slot), (pushes, friction)), &bound)| {
            let n_row = motion_row(&c.normal, &slot.r);
            let depth = -n_row.dot(xi);
            let normal_ok =
                slot.k_n.is_none() || if *pushes { depth >= -tol } else { depth <= tol };
            let free = slot.free(xi);
            let k_t = slot.k_t;
            let limit = c.friction * bound.max(0.0);
            let sliding = matches!(c.role, Role::Table { sliding: Some(_) });
            let tangent_ok = match friction {
                _ if sliding => true,
                None => k_t * free.norm() <= limit * (1.0 + 1e-9) + tol,
                // The slip (free stretch less the saturated one) runs against the friction force.
                Some(f) => (free + f / k_t).dot(f) <= tol,
            };
            normal_ok && tangent_ok
        },
    )
}

/// Where one contact's variables and geometry sit in the cone program.
struct Slot {
    /// The penetration variable (normal springs only).
    penetration: Option<usize>,
    /// The two slip variables (none for a contact the plan slides).
    slip: Option<[usize; 2]>,
    /// Tangent basis.
    tangents: [Vector3<f64>; 2],
    /// The stretch before this instant's deviation, per tangent (scaled units).
    offsets: [f64; 2],
    /// Normal and tangential stiffness (scaled: over the largest stiffness); no normal spring for
    /// a force finger.
    k_n: Option<f64>,
    k_t: f64,
    /// The contact point in radii.
    r: Vector3<f64>,
}

impl Slot {
    /// The tangential stretch (object frame, scaled) before any slip, at the deviation `xi`.
    fn free(&self, xi: &Vector6<f64>) -> Vector3<f64> {
        let mut free = Vector3::zeros();
        for (a, t) in self.tangents.iter().enumerate() {
            free += *t * (self.offsets[a] + motion_row(t, &self.r).dot(xi));
        }
        free
    }
}

#[cfg(test)]
mod tests {
    use std::cell::Cell;

    use super::*;

    thread_local! {
        /// Cone programs solved on this thread.
        pub(super) static CONE_SOLVES: Cell<usize> = const { Cell::new(0) };
    }

    /// A tall box (0.4 x 0.4 x 0.8 m, 3 kg) tilted 10 degrees onto an edge, pinched by a force
    /// finger at 30 N and a position finger: an instant of `plans/tall_box_pivot`'s search whose
    /// fixed point cycles between bounds that hold the box and bounds that let it go.
    fn cycling_instant() -> (Vec<ElasticContact>, Load) {
        let (s, c) = 10f64.to_radians().sin_cos();
        let contact = |role, point: [f64; 3], normal: Vector3<f64>, friction| ElasticContact {
            role,
            point: Vector3::from(point),
            normal,
            friction,
            carried: Vector3::zeros(),
            previous_normal: None,
        };
        let table = Vector3::new(s, 0.0, c);
        let contacts = vec![
            contact(
                Role::Table { sliding: None },
                [-0.2, -0.2, -0.4],
                table,
                0.4,
            ),
            contact(Role::Table { sliding: None }, [-0.2, 0.2, -0.4], table, 0.4),
            contact(
                Role::Force { commanded: 30.0 },
                [0.0, -0.2, 0.0],
                Vector3::y(),
                0.6,
            ),
            contact(Role::Position, [-0.1, 0.2, 0.0], -Vector3::y(), 0.6),
        ];
        let weight = 3.0 * 9.81;
        let load = Load {
            force: -table * weight,
            moment: Vector3::zeros(),
            length: (0.2f64 * 0.2 + 0.2 * 0.2 + 0.4 * 0.4).sqrt(),
            force_scale: 30.0,
        };
        (contacts, load)
    }

    #[test]
    fn anderson_reaches_an_affine_fixed_point_in_a_few_rounds() {
        // G(b) = A b + c with contraction 0.95: plain substitution needs ~300 rounds for 1e-7.
        let a = [[0.6, 0.3, 0.0], [0.2, 0.5, 0.25], [0.0, 0.35, 0.6]];
        let c = [0.1, 0.2, 0.3];
        let g = |b: &[f64]| -> Vec<f64> {
            (0..3)
                .map(|i| c[i] + (0..3).map(|j| a[i][j] * b[j]).sum::<f64>())
                .collect()
        };
        let mut history = Anderson::default();
        let mut b = vec![1.0, 1.0, 1.0];
        let mut rounds = 0;
        loop {
            rounds += 1;
            let image = g(&b);
            let moved = largest_difference(&image, &b);
            if moved <= ROUND_TOLERANCE {
                break;
            }
            assert!(rounds < 10, "{rounds} rounds, still {moved:e} apart");
            b = history.next(&b, &image, 1.0);
        }
        assert!(b.iter().all(|&x| x >= 0.0));
    }

    #[test]
    fn a_cycling_fixed_point_stops_after_its_lost_rounds_with_the_answer_of_sixty() {
        let (contacts, load) = cycling_instant();
        CONE_SOLVES.with(|c| c.set(0));
        let out = solve_instant(
            &contacts,
            &load,
            &Vector6::zeros(),
            &Stiffness::default(),
            "test",
        )
        .unwrap();
        let solves = CONE_SOLVES.with(|c| c.get());
        // Sixty rounds (one cone program each) end not held too; the 12th lost round ends it
        // sooner.
        assert_eq!(out, InstantOutcome::NotHeld);
        assert!(solves < MAX_ROUNDS, "{solves} cone programs");
    }
}
