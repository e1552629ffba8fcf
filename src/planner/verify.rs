//! `graspless verify`: re-derive and re-check every claim of a plan file.
//!
//! The object is rebuilt from the plan's own vertices and faces; the motions are re-applied from the
//! first pose with the recorded parameters, so every pose, support and contact velocity is compared
//! with what the motion really does; the scenes are compared with the poses; the mode engine
//! re-evaluates every step's modes and commanded forces; the counts and the cost are recomputed.
//! Each problem is one line naming the step (or `plan`/`summary`) and the field.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::lattice::wrap;
use super::task::Task;
use crate::geometry::{ConvexObject, MassProperties, RigidObject};
use crate::modes::{Analyzer, Criterion, Evaluation, Mode, meets_stability};
use crate::plan::{MotionParams, PLAN_FORMAT, Plan, PlanObject, PlanStatus, Step};
use crate::states::{FingerPlacement, Instant, Placement, Stance, face_rest_yaw};

/// Geometric tolerance (m, and for unit vectors and rotation angles in rad).
const GEOMETRY_TOLERANCE: f64 = 1e-6;
/// Relative tolerance on re-computed stabilities, forces and costs.
const VALUE_TOLERANCE: f64 = 1e-6;

fn close_v(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    (a - b).norm() <= GEOMETRY_TOLERANCE * (1.0 + b.norm())
}

fn close3(a: &[f64; 3], b: &Vector3<f64>) -> bool {
    close_v(&Vector3::from(*a), b)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= VALUE_TOLERANCE * (1.0 + a.abs().max(b.abs()))
}

/// Two parameter records equal up to the geometric tolerance in every number.
fn same_params(a: &MotionParams, b: &MotionParams) -> bool {
    match (serde_json::to_value(a), serde_json::to_value(b)) {
        (Ok(x), Ok(y)) => same_json(&x, &y),
        _ => false,
    }
}

fn same_json(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => match (x.as_f64(), y.as_f64()) {
            (Some(x), Some(y)) => {
                (x - y).abs() <= GEOMETRY_TOLERANCE * (1.0 + x.abs().max(y.abs()))
            }
            _ => x == y,
        },
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same_json(a, b))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| same_json(v, w)))
        }
        _ => a == b,
    }
}

/// Two lists of points equal up to the geometric tolerance.
fn same_points(a: &[[f64; 3]], b: &[[f64; 3]]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| close3(x, &Vector3::from(*y)))
}

fn pose(step: &Step) -> Isometry3<f64> {
    let [w, x, y, z] = step.pose.quaternion;
    Isometry3::from_parts(
        Translation3::from(Vector3::from(step.pose.position)),
        UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)),
    )
}

/// The object of a plan file, rebuilt from its vertices, faces and mass properties.
pub fn plan_object(o: &PlanObject) -> crate::error::Result<RigidObject> {
    let vertices = o.vertices.iter().map(|v| Vector3::from(*v)).collect();
    let hull = ConvexObject::from_polygons(vertices, &o.faces)?;
    let mass = MassProperties {
        mass: o.mass,
        center_of_mass: Vector3::from(o.center_of_mass),
        inertia: nalgebra::Matrix3::from_fn(|r, c| o.inertia[r][c]),
    };
    Ok(RigidObject {
        mass,
        hull,
        hulled: false,
    })
}

/// Read a plan file and check its structure (exit 2 on failure, naming the file and the field):
/// the format version, the object (indices, closed convex polygons), support vertices and motion
/// edges that exist.
pub fn load_plan(path: &std::path::Path) -> crate::error::Result<Plan> {
    use crate::error::Error;
    let plan: Plan = crate::io::parse(path, &crate::io::read_text(path)?)?;
    let check = || -> crate::error::Result<()> {
        if plan.format != PLAN_FORMAT {
            return Err(Error::invalid(
                "format",
                format!(
                    "`{}` is not a known plan format (expected `{PLAN_FORMAT}`)",
                    plan.format
                ),
            ));
        }
        crate::validate::cone_edges("analysis.cone_edges", plan.analysis.cone_edges)?;
        let object = plan_object(&plan.object).map_err(|e| match e {
            Error::Invalid { field, message } => Error::invalid(format!("object.{field}"), message),
            e => e,
        })?;
        let nv = object.hull.vertices.len();
        for (i, s) in plan.steps.iter().enumerate() {
            if let Some(v) = s.support.vertices.iter().find(|&&v| v >= nv) {
                return Err(Error::invalid(
                    format!("steps[{i}].support.vertices"),
                    format!("vertex {v} does not exist (the object has {nv})"),
                ));
            }
            let edge = match &s.motion.params {
                MotionParams::Tumble { edge, .. } | MotionParams::Lower { edge, .. } => Some(*edge),
                MotionParams::Pivot { edge, about, .. } => {
                    if *about >= nv {
                        return Err(Error::invalid(
                            format!("steps[{i}].motion.params.about"),
                            format!("vertex {about} does not exist (the object has {nv})"),
                        ));
                    }
                    Some(*edge)
                }
                _ => None,
            };
            if let Some(e) = edge
                && object.hull.edge_with_vertices(e[0], e[1]).is_none()
            {
                return Err(Error::invalid(
                    format!("steps[{i}].motion.params.edge"),
                    format!("{}-{} is not an edge of the object", e[0], e[1]),
                ));
            }
        }
        Ok(())
    };
    check().map_err(|e| e.in_file(path))?;
    Ok(plan)
}

/// The face the object rests on in `pose` (its outward normal pointing down), if any.
fn resting_face(object: &RigidObject, pose: &Isometry3<f64>) -> Option<usize> {
    object
        .hull
        .faces
        .iter()
        .position(|f| (pose.rotation * f.normal).z < -1.0 + GEOMETRY_TOLERANCE)
}

struct Problems(Vec<String>);

impl Problems {
    fn step(&mut self, i: usize, msg: impl std::fmt::Display) {
        self.0.push(format!("step {i}: {msg}"));
    }
    fn plan(&mut self, msg: impl std::fmt::Display) {
        self.0.push(format!("plan: {msg}"));
    }
}

/// Every problem found in `plan` (empty when it verifies).
pub fn verify_plan(plan: &Plan) -> Vec<String> {
    let mut p = Problems(Vec::new());
    if plan.format != PLAN_FORMAT {
        p.plan(format!(
            "format is `{}`, expected `{PLAN_FORMAT}`",
            plan.format
        ));
        return p.0;
    }
    let object = match plan_object(&plan.object) {
        Ok(o) => o,
        Err(e) => {
            p.plan(format!("object: {e}"));
            return p.0;
        }
    };
    if plan.status == PlanStatus::NoPlan {
        let first = plan.steps.iter().position(|s| s.stability.is_none());
        p.plan(match first {
            Some(i) => format!(
                "status is no_plan: step {i} has no admissible mode vector; a failed plan never verifies"
            ),
            None => "status is no_plan: a failed plan never verifies".to_string(),
        });
    }
    if plan.steps.is_empty() {
        p.plan("the plan has no steps");
        return p.0;
    }
    let structure_ok = check_sequence(plan, &mut p);
    let motion_cost = if structure_ok {
        check_motions(plan, &object, &mut p)
    } else {
        None
    };
    let (switches, relocations, min_z) = check_steps(plan, &object, &mut p);
    check_summary(plan, &mut p, motion_cost, switches, relocations, min_z);
    p.0
}

/// Motion indices and instants in order, none missing or repeated; returns whether they are.
fn check_sequence(plan: &Plan, p: &mut Problems) -> bool {
    let before = p.0.len();
    let steps = &plan.steps;
    for (i, s) in steps.iter().enumerate() {
        if s.index != i {
            p.step(i, format!("index is {}", s.index));
        }
        let m = &s.motion;
        if m.instants == 0 || m.instant >= m.instants {
            p.step(
                i,
                format!(
                    "motion.instant {} of {} is out of range",
                    m.instant, m.instants
                ),
            );
            continue;
        }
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
fn check_motions(plan: &Plan, object: &RigidObject, p: &mut Problems) -> Option<f64> {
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

/// Recorded parameters that the geometry fixes but the motion does not use: a tumble's total angle
/// and the edge of a lowered stance.
fn record_mismatch(
    params: &MotionParams,
    motion: &crate::states::Motion,
    object: &RigidObject,
    from: &Placement,
) -> Option<String> {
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

/// Per step: the scene against the pose, fingers, modes, forces and stability. Returns the mode
/// switches, the relocations and the smallest stability (`None` if a step has none).
fn check_steps(plan: &Plan, object: &RigidObject, p: &mut Problems) -> (usize, usize, Option<f64>) {
    let a = &plan.analysis;
    let o = &plan.object;
    let mut previous: Option<&Step> = None;
    let (mut switches, mut relocations) = (0, 0);
    let mut min_z = Some(f64::INFINITY);
    for (i, s) in plan.steps.iter().enumerate() {
        let x = pose(s);
        let up = x.rotation.inverse() * Vector3::z();
        let n_f = s.fingers.len();
        // The scene against the pose and the analysis settings.
        let sc = &s.scene;
        if s.support.vertices.len() != sc.environment.len() {
            p.step(
                i,
                "scene.environment does not have one contact per support vertex",
            );
        }
        for (k, (&v, e)) in s.support.vertices.iter().zip(&sc.environment).enumerate() {
            let Some(vertex) = o.vertices.get(v) else {
                p.step(i, format!("support vertex {v} does not exist"));
                continue;
            };
            if !close3(&e.point, &Vector3::from(*vertex)) {
                p.step(
                    i,
                    format!("scene.environment[{k}].point is not at object vertex {v}"),
                );
            }
            if !close_v(&Vector3::from(e.normal).normalize(), &up) {
                p.step(
                    i,
                    format!("scene.environment[{k}].normal is not the table normal"),
                );
            }
            if !close(e.friction, a.table_friction) {
                p.step(
                    i,
                    format!("scene.environment[{k}].friction differs from analysis.table_friction"),
                );
            }
            let z = (x * nalgebra::Point3::from(Vector3::from(*vertex))).z;
            if z.abs() > GEOMETRY_TOLERANCE {
                p.step(
                    i,
                    format!("support vertex {v} is at height {z:.3e} m, not on the table"),
                );
            }
        }
        if !close3(
            &sc.gravity,
            &(x.rotation.inverse() * Vector3::new(0.0, 0.0, -a.gravity)),
        ) {
            p.step(
                i,
                "scene.gravity is not analysis.gravity pointing down in the world",
            );
        }
        if sc.cone_edges != a.cone_edges {
            p.step(i, "scene.cone_edges differs from analysis.cone_edges");
        }
        if !close(sc.object.mass, o.mass) {
            p.step(i, "scene.object.mass differs from the object's");
        }
        if sc
            .object
            .inertia
            .iter()
            .flatten()
            .zip(o.inertia.iter().flatten())
            .any(|(a, b)| !close(*a, *b))
        {
            p.step(i, "scene.object.inertia differs from the object's");
        }
        if sc
            .external_wrench
            .is_some_and(|w| w.iter().any(|v| *v != 0.0))
        {
            p.step(
                i,
                "scene.external_wrench: a plan's scenes carry no external wrench",
            );
        }
        if o.vertices
            .iter()
            .any(|v| (x * nalgebra::Point3::from(Vector3::from(*v))).z < -GEOMETRY_TOLERANCE)
        {
            p.step(i, "an object vertex is below the table");
        }
        // Fingers.
        if sc.fingers.len() != n_f {
            p.step(
                i,
                format!(
                    "scene.fingers has {} entries for {n_f} fingers",
                    sc.fingers.len()
                ),
            );
        }
        let size = object.radius().max(1e-9);
        let placements: Vec<FingerPlacement> = s
            .fingers
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let (fp, d) = FingerPlacement::snapped(object, &Vector3::from(f.point));
                if d > GEOMETRY_TOLERANCE * size {
                    p.step(
                        i,
                        format!("fingers[{k}].point is {d:.3e} m off the object's surface"),
                    );
                } else if !close3(&f.normal, &fp.normal) {
                    p.step(
                        i,
                        format!(
                            "fingers[{k}].normal is not the inward normal of face {}",
                            fp.face
                        ),
                    );
                }
                fp
            })
            .collect();
        for (k, f) in s.fingers.iter().enumerate() {
            if let Some(sf) = sc.fingers.get(k) {
                if !close3(&f.point, &Vector3::from(sf.point))
                    || !close3(&f.normal, &Vector3::from(sf.normal))
                {
                    p.step(i, format!("fingers[{k}] differs from scene.fingers[{k}]"));
                }
                if !close(sf.max_normal_force, a.max_normal_force)
                    || !close(sf.friction, a.finger_friction)
                {
                    p.step(i, format!("scene.fingers[{k}] limit or friction differs from the analysis settings"));
                }
            }
            let world = x * nalgebra::Point3::from(Vector3::from(f.point));
            if !close3(&f.world, &world.coords) {
                p.step(
                    i,
                    format!("fingers[{k}].world is not the object point in the world"),
                );
            }
            if world.z <= 0.0 {
                p.step(i, format!("fingers[{k}] is at or below the table"));
            }
            let moved = previous.is_some_and(|q| {
                q.fingers
                    .get(k)
                    .is_none_or(|g| !close3(&g.point, &Vector3::from(f.point)))
            });
            let relocating =
                s.motion.instant == 0 && matches!(s.motion.params, MotionParams::Relocate { .. });
            if moved && !relocating {
                p.step(
                    i,
                    format!("fingers[{k}] moved on the object without a relocation"),
                );
            }
        }
        if let Some(q) = previous
            && q.fingers.len() != n_f
        {
            p.step(
                i,
                format!("{n_f} fingers, the previous step has {}", q.fingers.len()),
            );
        }
        if s.support.kind == crate::states::SupportKind::Face {
            for (k, f) in placements.iter().enumerate() {
                if object.hull.faces[f.face]
                    .vertices
                    .iter()
                    .all(|v| s.support.vertices.contains(v))
                {
                    p.step(
                        i,
                        format!("fingers[{k}] sits on the face touching the table"),
                    );
                }
            }
        }
        // Modes, forces, stability.
        let z = check_modes(i, s, plan, p);
        match (z, min_z) {
            (Some(z), Some(m)) => min_z = Some(m.min(z)),
            _ => min_z = None,
        }
        let sw = match (previous.and_then(|q| q.modes.as_ref()), &s.modes) {
            (Some(a), Some(b)) if a.len() == b.len() => {
                a.iter().zip(b).filter(|(x, y)| x != y).count()
            }
            _ => 0,
        };
        if sw != s.mode_switches {
            p.step(
                i,
                format!(
                    "mode_switches is {}, the modes differ in {sw} fingers",
                    s.mode_switches
                ),
            );
        }
        switches += sw;
        relocations += usize::from(
            s.motion.instant == 0 && matches!(s.motion.params, MotionParams::Relocate { .. }),
        );
        previous = Some(s);
    }
    (switches, relocations, min_z.filter(|z| z.is_finite()))
}

/// The step's modes and forces re-checked by the mode engine; returns its stability.
fn check_modes(i: usize, s: &Step, plan: &Plan, p: &mut Problems) -> Option<f64> {
    let n_f = s.fingers.len();
    let (Some(modes), Some(forces), Some(z)) = (&s.modes, &s.commanded_normal_forces, s.stability)
    else {
        if plan.status == PlanStatus::Found {
            p.step(i, "has no modes, but the plan's status is found");
        }
        if s.modes.is_some() || s.commanded_normal_forces.is_some() || s.stability.is_some() {
            p.step(
                i,
                "modes, commanded_normal_forces and stability must be given together",
            );
        }
        return None;
    };
    let mut ok = true;
    if modes.len() != n_f {
        p.step(
            i,
            format!("modes has {} entries for {n_f} fingers", modes.len()),
        );
        ok = false;
    }
    if forces.len() != n_f {
        p.step(
            i,
            format!(
                "commanded_normal_forces has {} entries for {n_f} fingers",
                forces.len()
            ),
        );
        ok = false;
    }
    let limit = plan.analysis.max_normal_force;
    for (k, (m, f)) in modes.iter().zip(forces).enumerate() {
        match (m, f) {
            (Mode::Position, Some(_)) => {
                p.step(
                    i,
                    format!("finger {k} is position-controlled but has a commanded force"),
                );
                ok = false;
            }
            (Mode::Force, None) => {
                p.step(
                    i,
                    format!("finger {k} is force-controlled but has no commanded force"),
                );
                ok = false;
            }
            (Mode::Force, Some(f)) if !(*f >= 0.0 && *f <= limit * (1.0 + VALUE_TOLERANCE)) => {
                p.step(
                    i,
                    format!("commanded force {f} N of finger {k} is outside [0, max_normal_force = {limit} N]"),
                );
                ok = false;
            }
            _ => {}
        }
    }
    if plan.status == PlanStatus::Found && !meets_stability(z, plan.analysis.min_stability) {
        p.step(
            i,
            format!(
                "stability {z} is below min_stability {}",
                plan.analysis.min_stability
            ),
        );
    }
    if s.scene.fingers.len() != n_f {
        ok = false;
    }
    if !ok {
        return Some(z);
    }
    let scene = match s.scene.to_scene() {
        Ok(sc) => sc,
        Err(e) => {
            p.step(i, format!("scene is invalid: {e}"));
            return Some(z);
        }
    };
    let a = Analyzer::new(scene);
    match a.evaluate(modes, Criterion::MaxStability) {
        Ok(Evaluation::Stable { .. }) => {}
        Ok(Evaluation::ExcessiveInternalForce) => {
            p.step(i, "modes allow excessive internal force");
        }
        Ok(Evaluation::Infeasible) => p.step(i, "modes admit no equilibrium"),
        Err(e) => p.step(i, e),
    }
    match a.stability_with_forces(modes, forces) {
        Ok(Some(zf)) if (zf - z).abs() <= VALUE_TOLERANCE * zf.abs().max(1e-9) + 1e-9 => {}
        Ok(Some(zf)) => p.step(
            i,
            format!("stability is {z}, the commanded forces certify {zf}"),
        ),
        Ok(None) => p.step(i, "the commanded forces admit no equilibrium"),
        Err(e) => p.step(i, e),
    }
    Some(z)
}

fn check_summary(
    plan: &Plan,
    p: &mut Problems,
    motion_cost: Option<f64>,
    switches: usize,
    relocations: usize,
    min_z: Option<f64>,
) {
    let m = &plan.summary;
    let a = &plan.analysis;
    let mut bad = |msg: String| p.0.push(format!("summary: {msg}"));
    if m.steps != plan.steps.len() {
        bad(format!(
            "steps is {}, the plan has {}",
            m.steps,
            plan.steps.len()
        ));
    }
    if m.mode_switches != switches {
        bad(format!(
            "mode_switches is {}, the steps add up to {switches}",
            m.mode_switches
        ));
    }
    if m.relocations != relocations {
        bad(format!(
            "relocations is {}, the plan has {relocations}",
            m.relocations
        ));
    }
    match (m.min_stability, min_z) {
        (Some(a), Some(b)) if close(a, b) => {}
        (None, None) => {}
        (a, b) => bad(format!("min_stability is {a:?}, the steps give {b:?}")),
    }
    if let Some(c) = motion_cost {
        let cost =
            c + a.mode_switch_cost * switches as f64 + a.relocation_cost * relocations as f64;
        match m.cost {
            Some(got) if plan.status == PlanStatus::Found && !close(got, cost) => bad(format!(
                "cost is {got}, the motions, switches and relocations give {cost}"
            )),
            None if plan.status == PlanStatus::Found => bad(format!(
                "cost is null, the motions, switches and relocations give {cost}"
            )),
            _ => {}
        }
    }
    if let (Some(lb), Some(c)) = (m.cost_lower_bound, m.cost)
        && lb > c * (1.0 + VALUE_TOLERANCE) + 1e-9
    {
        bad(format!("cost_lower_bound {lb} is above the cost {c}"));
    }
}

/// [`verify_plan`] plus the task's start and goal: the first step rests on the start face at the
/// start position and yaw, the last on the goal face within the goal's tolerances.
pub fn verify_with_task(plan: &Plan, task: &Task) -> Vec<String> {
    let mut problems = verify_plan(plan);
    let mut p = Problems(Vec::new());
    let (Some(first), Some(last)) = (plan.steps.first(), plan.steps.last()) else {
        return problems;
    };
    let object = &task.object;
    let o = &plan.object;
    let com = Vector3::from(o.center_of_mass);
    let inertia_differs = o
        .inertia
        .iter()
        .flatten()
        .zip(object.mass.inertia.transpose().iter())
        .any(|(a, b)| !close(*a, *b));
    if o.vertices.len() != object.hull.vertices.len()
        || o.vertices
            .iter()
            .zip(&object.hull.vertices)
            .any(|(a, b)| !close3(a, b))
        || !close(o.mass, object.mass.mass)
        || !close_v(&com, &object.mass.center_of_mass)
        || inertia_differs
    {
        p.plan("the plan's object (hull or mass properties) is not the task's");
    }
    if plan.task != task.name {
        p.plan(format!(
            "the plan is for task `{}`, not `{}`",
            plan.task, task.name
        ));
    }
    let a = &plan.analysis;
    let t = &task.params;
    let settings = [
        ("gravity", a.gravity, t.gravity),
        ("table_friction", a.table_friction, t.table_friction),
        ("finger_friction", a.finger_friction, t.finger_friction),
        ("max_normal_force", a.max_normal_force, t.max_normal_force),
        ("cone_edges", a.cone_edges as f64, t.cone_edges as f64),
        ("min_stability", a.min_stability, task.min_stability),
        (
            "mode_switch_cost",
            a.mode_switch_cost,
            task.mode_switch_cost,
        ),
        ("relocation_cost", a.relocation_cost, task.relocation_cost),
        (
            "cost_weights.slide",
            a.cost_weights.slide,
            task.weights.slide,
        ),
        (
            "cost_weights.rotate",
            a.cost_weights.rotate,
            task.weights.rotate,
        ),
        (
            "cost_weights.tumble",
            a.cost_weights.tumble,
            task.weights.tumble,
        ),
        (
            "cost_weights.pivot",
            a.cost_weights.pivot,
            task.weights.pivot,
        ),
    ];
    for (name, got, want) in settings {
        if !close(got, want) {
            p.plan(format!("analysis.{name} is {got}, the task says {want}"));
        }
    }
    if plan
        .steps
        .iter()
        .any(|s| s.fingers.len() != task.finger_count)
    {
        p.plan(format!("the task has {} fingers", task.finger_count));
    }
    let yaw_on = |s: &Step, face: usize| face_rest_yaw(&object.hull, &pose(s).rotation, face);
    let (face, pos, yaw) = task.start;
    let x0 = pose(first);
    if resting_face(object, &x0) != Some(face) {
        p.step(
            0,
            format!("the plan does not start on the task's start face {face}"),
        );
    } else {
        let d = (x0.translation.vector.xy() - nalgebra::Vector2::from(pos)).norm();
        if d > GEOMETRY_TOLERANCE * (1.0 + d) {
            p.step(
                0,
                format!("the plan starts {d:.6} m from the task's start position"),
            );
        }
        if wrap(yaw_on(first, face) - yaw).abs() > GEOMETRY_TOLERANCE {
            p.step(0, "the plan does not start at the task's start yaw");
        }
    }
    let g = &task.goal;
    let n = plan.steps.len() - 1;
    let xn = pose(last);
    if resting_face(object, &xn) != Some(g.face) {
        p.step(
            n,
            format!("the plan does not end on the goal face {}", g.face),
        );
    } else {
        let d = (xn.translation.vector.xy() - nalgebra::Vector2::from(g.position)).norm();
        if d > g.tolerance + 1e-9 {
            p.step(
                n,
                format!(
                    "the plan ends {d:.4} m from the goal (tolerance {} m)",
                    g.tolerance
                ),
            );
        }
        if let Some((y, tol)) = g.yaw {
            let e = wrap(yaw_on(last, g.face) - y).abs();
            if e > tol + 1e-9 {
                p.step(
                    n,
                    format!("the plan ends {:.3} deg off the goal yaw", e.to_degrees()),
                );
            }
        }
    }
    problems.extend(p.0);
    problems
}
