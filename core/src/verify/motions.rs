//! The motions of a plan re-applied: steps in sequence, and every pose, support, label and contact
//! velocity compared with what the recorded motion does from the first pose.

use nalgebra::{UnitQuaternion, Vector3};

use super::Problems;
use super::compare::*;
use crate::geometry::RigidObject;
use crate::plan::{MotionParams, Plan, PlanStatus, Step};
use crate::planner::wrap;
use crate::states::{Instant, Placement, Stance};

/// Motion indices and instants in order (each instant exists: see `check_structure`), none missing or repeated; returns whether they are.
pub(super) fn check_sequence(plan: &Plan, p: &mut Problems) -> bool {
    let before = p.0.len();
    let steps = &plan.steps;
    for (i, s) in steps.iter().enumerate() {
        let m = &s.motion;
        let Some(prev) = i.checked_sub(1).map(|j| &steps[j].motion) else {
            if m.index != 0 || m.instant != 0 {
                p.step(i, "the plan must start with instant 0 of motion 0");
            }
            continue;
        };
        if m.index == prev.index {
            let j = m.index;
            if m.instant == prev.instant {
                p.step(i, format!("repeats instant {} of motion {j}", m.instant));
            } else if m.instant < prev.instant {
                p.step(
                    i,
                    format!(
                        "instant {} of motion {j} comes after instant {}: out of order",
                        m.instant, prev.instant
                    ),
                );
            } else if m.instant > prev.instant + 1 {
                p.step(
                    i,
                    format!("instant {} of motion {j} is missing", prev.instant + 1),
                );
            }
            if m.instants != prev.instants || !same_params(&m.params, &prev.params) {
                p.step(
                    i,
                    format!("motion {} changes its parameters between instants", m.index),
                );
            }
        } else if m.index == prev.index + 1 {
            if prev.instant + 1 != prev.instants {
                p.step(
                    i - 1,
                    format!(
                        "motion {} ends at instant {} of {}: instants are missing",
                        prev.index, prev.instant, prev.instants
                    ),
                );
            }
            if m.instant != 0 {
                p.step(
                    i,
                    format!("motion {} starts at instant {}, not 0", m.index, m.instant),
                );
            }
        } else {
            p.step(
                i,
                format!("motion.index jumps from {} to {}", prev.index, m.index),
            );
        }
    }
    if let Some(last) = steps.last()
        && last.motion.instant + 1 != last.motion.instants
    {
        p.step(steps.len() - 1, "the last motion is incomplete");
    }
    p.0.len() == before
}

/// Re-apply every motion from the first pose and compare poses, supports, labels and velocities;
/// returns the motion cost.
pub(super) fn check_motions(plan: &Plan, object: &RigidObject, p: &mut Problems) -> Option<f64> {
    let steps = &plan.steps;
    let start = pose(&steps[0]);
    let Some(face) = resting_face(object, &start) else {
        p.step(0, "the object does not rest on a face at the start");
        return None;
    };
    let mut placement = Placement {
        pose: start,
        stance: Stance::Resting { face },
    };
    let mut cost = 0.0;
    let mut i = 0;
    while i < steps.len() {
        let rec = &steps[i].motion;
        let n = rec.instants;
        let Some(motion) = rec.params.motion(object) else {
            p.step(
                i,
                "motion.params names an edge that is not an edge of the object",
            );
            return None;
        };
        if let Some(problem) = record_mismatch(&rec.params, &motion, object, &placement) {
            p.step(i, problem);
        }
        let outcome = match motion.apply(object, &placement) {
            Ok(o) => o,
            Err(e) => {
                p.step(
                    i,
                    format!("motion {} cannot be done from here: {e}", rec.index),
                );
                return None;
            }
        };
        if outcome.instants.len() != n {
            p.step(
                i,
                format!(
                    "motion {} has {} instants, its parameters give {}",
                    rec.index,
                    n,
                    outcome.instants.len()
                ),
            );
            return None;
        }
        if let Some(next) = steps.get(i + n) {
            check_extent(i, &steps[i], next, p);
        }
        for (k, inst) in outcome.instants.iter().enumerate() {
            compare_instant(i + k, &steps[i + k], inst, p);
            check_swept(i + k, &steps[i + k], inst, object, p);
        }
        if let MotionParams::Relocate { from, to } = &rec.params {
            let points = |s: &Step| s.fingers.iter().map(|f| f.point).collect::<Vec<_>>();
            if i > 0 && !same_points(from, &points(&steps[i - 1])) {
                p.step(
                    i,
                    "motion.params.from differs from the fingers before the relocation",
                );
            }
            if !same_points(to, &points(&steps[i])) {
                p.step(
                    i,
                    "motion.params.to differs from the fingers after the relocation",
                );
            }
        }
        cost += plan.analysis.cost_weights.of(&motion) * outcome.cost;
        placement = outcome.to;
        i += n;
    }
    if let Some(k) = steps[..steps.len() - 1]
        .iter()
        .position(|s| s.motion.params == MotionParams::Rest)
    {
        p.step(k, "a rest motion before the end of the plan");
    }
    if plan.status == PlanStatus::Found
        && steps
            .last()
            .is_some_and(|s| s.motion.params != MotionParams::Rest)
    {
        p.plan("the last motion is not the rest");
    }
    Some(cost)
}

/// A slide's distance and direction, or a rotation's angle, against the poses before and after.
fn check_extent(i: usize, first: &Step, next: &Step, p: &mut Problems) {
    let (a, b) = (pose(first), pose(next));
    match &first.motion.params {
        MotionParams::Slide {
            direction,
            distance,
        } => {
            let moved = (b.translation.vector - a.translation.vector).xy();
            let want = nalgebra::Vector2::from(*direction) * *distance;
            if (moved - want).norm() > GEOMETRY_TOLERANCE * (1.0 + want.norm()) {
                p.step(
                    i,
                    format!(
                        "the poses move the object {:.6} m towards {:.3} deg; the slide says {distance} m towards {:.3} deg",
                        moved.norm(),
                        moved.y.atan2(moved.x).to_degrees(),
                        direction[1].atan2(direction[0]).to_degrees()
                    ),
                );
            }
        }
        MotionParams::Rotate { angle_deg, center } => {
            let turn = b.rotation * a.rotation.inverse();
            let yaw = (turn * Vector3::x()).y.atan2((turn * Vector3::x()).x);
            let c = Vector3::new(center[0], center[1], 0.0);
            let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle_deg.to_radians());
            let moved_center = r * (a.translation.vector - c) + c;
            if wrap(yaw - angle_deg.to_radians()).abs() > GEOMETRY_TOLERANCE
                || !close_v(&b.translation.vector, &moved_center)
            {
                p.step(
                    i,
                    format!(
                        "the poses turn the object by {:.4} deg; the rotation says {angle_deg} deg about ({}, {})",
                        yaw.to_degrees(),
                        center[0],
                        center[1]
                    ),
                );
            }
        }
        _ => {}
    }
}

/// Recorded parameters that the geometry fixes but the motion does not use: a tumble's or a
/// roll's total angle and the edge of a lowered stance.
fn record_mismatch(
    params: &MotionParams,
    motion: &crate::states::Motion,
    object: &RigidObject,
    from: &Placement,
) -> Option<String> {
    if let (MotionParams::Roll { total_deg, .. }, crate::states::Motion::Roll { edges, .. }) =
        (params, motion)
    {
        let total = object.hull.rolled_angle(edges);
        return ((total_deg.to_radians() - total).abs() > GEOMETRY_TOLERANCE * edges.len() as f64)
            .then(|| {
                format!(
                    "motion.params.total_deg is {total_deg}, the edges' rolling angles sum to {:.6} deg",
                    total.to_degrees()
                )
            });
    }
    let edge = motion.edge(object, from).ok().flatten()?;
    let e = &object.hull.edges[edge];
    match params {
        MotionParams::Tumble { total_deg, .. }
            if (total_deg.to_radians() - e.rolling_angle).abs() > GEOMETRY_TOLERANCE =>
        {
            Some(format!(
                "motion.params.total_deg is {total_deg}, the edge's rolling angle is {:.6} deg",
                e.rolling_angle.to_degrees()
            ))
        }
        MotionParams::Lower { edge: rec, .. }
            if !(rec == &e.vertices || [rec[1], rec[0]] == e.vertices) =>
        {
            Some(format!(
                "motion.params.edge is {}-{}, but the stance is on edge {}-{}",
                rec[0], rec[1], e.vertices[0], e.vertices[1]
            ))
        }
        _ => None,
    }
}

/// No finger on a face that a roll laid on the table since its previous instant (the instant's
/// `swept` faces): a finger counts as on a face when its point snaps to it and its normal is the
/// face's inward normal.
fn check_swept(i: usize, s: &Step, inst: &Instant, object: &RigidObject, p: &mut Problems) {
    if inst.swept.is_empty() {
        return;
    }
    for (k, f) in s.fingers.iter().enumerate() {
        let point = nalgebra::Vector3::from(f.point);
        let (placed, dist) = crate::states::FingerPlacement::snapped(object, &point);
        let normal = nalgebra::Vector3::from(f.normal);
        if inst.swept.contains(&placed.face)
            && dist <= GEOMETRY_TOLERANCE * object.radius().max(1.0)
            && (normal - placed.normal).norm() <= 1e-6
        {
            p.step(
                i,
                format!(
                    "fingers[{k}] sits on face {}, which the roll lays on the table before this instant",
                    placed.face
                ),
            );
        }
    }
}

/// One recorded step against the instant its motion gives.
fn compare_instant(i: usize, s: &Step, inst: &Instant, p: &mut Problems) {
    let got = pose(s);
    let dp = (got.translation.vector - inst.pose.translation.vector).norm();
    let da = got.rotation.angle_to(&inst.pose.rotation);
    if dp > GEOMETRY_TOLERANCE * (1.0 + inst.pose.translation.vector.norm())
        || da > GEOMETRY_TOLERANCE
    {
        p.step(
            i,
            format!(
                "pose differs from what motion {} gives ({dp:.3e} m, {:.3e} deg away)",
                s.motion.index,
                da.to_degrees()
            ),
        );
    }
    if s.primitive != inst.primitive {
        p.step(
            i,
            format!(
                "primitive is {}, the motion gives {}",
                s.primitive.name(),
                inst.primitive.name()
            ),
        );
    }
    if s.support.kind != inst.support_kind || s.support.vertices != inst.support {
        p.step(
            i,
            format!(
                "support is {:?} {:?}, the motion gives {:?} {:?}",
                s.support.kind, s.support.vertices, inst.support_kind, inst.support
            )
            .to_lowercase(),
        );
    }
    if (s.motion.angle_deg.to_radians() - inst.angle).abs() > GEOMETRY_TOLERANCE {
        p.step(
            i,
            format!(
                "motion.angle_deg is {}, the motion gives {:.6}",
                s.motion.angle_deg,
                inst.angle.to_degrees()
            ),
        );
    }
    let inv = inst.pose.rotation.inverse();
    if s.scene.environment.len() == inst.velocities.len() {
        for (k, (e, v)) in s.scene.environment.iter().zip(&inst.velocities).enumerate() {
            let want = inv * v;
            let got = e.velocity.map_or(Vector3::zeros(), Vector3::from);
            if !close_v(&got, &want) {
                p.step(
                    i,
                    format!("scene.environment[{k}].velocity is not the motion's contact velocity"),
                );
            }
        }
    }
}
