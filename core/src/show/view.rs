//! What a picture of a plan shows, read off a plan file once: the object, and per step its pose,
//! fingers (mode, commanded force), support contacts (sticking or sliding), the motion and its
//! direction, stability and mode switches. The viewer receives this as JSON; the storyboard draws it.
//!
//! Frames: object-frame points (m) are mapped to the world (table plane `z = 0`, `z` up) by the
//! step's pose; `direction` and slide velocities are world vectors.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;

use super::colour::vector_colour;
use crate::error::{Error, Result};
use crate::modes::{Mode, meets_stability, mode_string};
use crate::numeric::clean;
use crate::plan::{MotionParams, Plan, PlanStatus, Step};
use crate::states::SupportKind;
use crate::verify::check_structure;

/// A speed (m/s) below which a support contact counts as sticking.
const STICKING_SPEED: f64 = 1e-9;
/// Largest coordinate (m) a picture draws: far beyond any table, small enough that no product of
/// coordinates overflows.
const MAX_COORDINATE: f64 = 1e6;

/// Characters of a name that a picture prints; the plan file keeps all of it.
pub const TITLE_CHARS: usize = 200;

/// `name` as a picture's title: visible, at most [`TITLE_CHARS`] characters and `…`.
pub fn title(name: &str) -> String {
    let v = crate::io::visible(name);
    match v.char_indices().nth(TITLE_CHARS) {
        Some((cut, _)) => format!("{}…", &v[..cut]),
        None => v.into_owned(),
    }
}

/// A plan as pictures show it.
#[derive(Debug, Clone, Serialize)]
pub struct View {
    /// Task or script name as the pictures print it: control and invisible characters spelt out
    /// ([`crate::io::visible`]), cut after [`TITLE_CHARS`] characters (with `…`).
    pub task: String,
    /// Whether the plan was found.
    pub found: bool,
    /// Required stability of every step.
    pub min_stability: f64,
    /// Normal-force limit of every finger (N): force arrows are drawn relative to it.
    pub max_normal_force: f64,
    /// Plan cost (`None` for a `no_plan` plan).
    pub cost: Option<f64>,
    /// Total mode switches.
    pub mode_switches: usize,
    /// Hull vertices, object frame (m).
    pub vertices: Vec<[f64; 3]>,
    /// Hull faces, vertex indices counter-clockwise seen from outside.
    pub faces: Vec<Vec<usize>>,
    /// Hull edges as vertex index pairs, those with real surface along them: every edge of a convex
    /// object; of a non-convex one, the edges of a face that is all real surface.
    pub edges: Vec<[usize; 2]>,
    /// Hull edges between faces that are only partly real surface (non-convex objects): where the
    /// hull bridges a concave part, drawn faint.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub bridges: Vec<[usize; 2]>,
    /// For a non-convex object, per hull face that is only partly real surface (less than 99.9% of
    /// its area) the triangles of that surface (object frame, m); `None` for a face that is all real
    /// surface. The pictures shade them and draw the rest of such a face faint. Empty: convex.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub material: Vec<Option<Vec<[[f64; 3]; 3]>>>,
    /// For a non-convex object, the triangles of its surface on no hull face (object frame, m,
    /// counter-clockwise seen from outside the material): its concave parts. Empty: convex.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub concave: Vec<[[f64; 3]; 3]>,
    /// The object's size (m): the hull vertices' [`crate::geometry::extent_of`], between 0.88 and
    /// 1 times their diameter, found in one pass.
    pub size: f64,
    /// The steps, in order.
    pub steps: Vec<ViewStep>,
}

/// One step (instant) of a plan.
#[derive(Debug, Clone, Serialize)]
pub struct ViewStep {
    /// Step index, from 0.
    pub index: usize,
    /// Which motion of the plan (from 0).
    pub motion: usize,
    /// The instant's place in its motion, `0..instants`.
    pub instant: usize,
    /// Instants of the motion.
    pub instants: usize,
    /// The motion's primitive (`slide`, `rotate`, `tumble`, `pivot`, `lower`, `relocate`, `rest`).
    pub primitive: &'static str,
    /// The motion's parameters in words (as the step table prints them).
    pub label: String,
    /// The instant's angle in its motion (deg; a tumble's or tilt's rolling angle so far).
    pub angle_deg: f64,
    /// The kind of contacts of the instant (the step table's primitive column: a pivot's and a
    /// lowering's tilt instants are `tumble`).
    pub contacts: &'static str,
    /// What touches the table: `face`, `edge` or `vertex`.
    pub support: &'static str,
    /// Centre of mass in the world (m).
    pub position: [f64; 3],
    /// Orientation `[w, x, y, z]`.
    pub quaternion: [f64; 4],
    /// Fingers.
    pub fingers: Vec<ViewFinger>,
    /// Support contacts with the table.
    pub supports: Vec<ViewSupport>,
    /// The edge the object turns about (tumble, pivot, lower), hull vertex indices.
    pub edge: Option<[usize; 2]>,
    /// The vertex a pivot turns about.
    pub about: Option<usize>,
    /// Rotation centre of a `rotate` motion on the table `[x, y]` (m, world).
    pub center: Option<[f64; 2]>,
    /// Angle of a `rotate` motion (deg, counter-clockwise seen from above).
    pub turn_deg: Option<f64>,
    /// Unit direction of the motion (world): a slide's direction, else the direction in which the
    /// centre of mass moves to the next instant of the same motion (`None` at a motion's last
    /// instant, or when the centre of mass does not move).
    pub direction: Option<[f64; 3]>,
    /// Stability reached (`None`: no admissible mode vector).
    pub stability: Option<f64>,
    /// Whether the step meets the plan's required stability (`modes::meets_stability`); a step
    /// that does not is a failing instant of a `no_plan` plan.
    pub meets: bool,
    /// Mode vector as letters (`F P`), or `none`.
    pub modes: String,
    /// The mode vector's colour (`#rrggbb`), the same in every picture.
    pub colour: String,
    /// Fingers whose mode differs from the previous step's.
    pub switched: Vec<usize>,
    /// The execution model's verdict (`None`: no record, or no admissible modes).
    pub executes: Option<bool>,
    /// Why the step does not execute in the model, one line each (empty when it does).
    pub execution_problems: Vec<String>,
}

/// One finger of a step.
#[derive(Debug, Clone, Serialize)]
pub struct ViewFinger {
    /// Contact point, object frame (m).
    pub point: [f64; 3],
    /// Inward normal, object frame.
    pub normal: [f64; 3],
    /// Mode (`None` when the step has no admissible mode vector).
    pub mode: Option<Mode>,
    /// Commanded normal force of a force-controlled finger (N).
    pub force: Option<f64>,
}

/// One support contact of a step.
#[derive(Debug, Clone, Serialize)]
pub struct ViewSupport {
    /// Contact point, object frame (m).
    pub point: [f64; 3],
    /// Whether the contact slides on the table.
    pub sliding: bool,
    /// Unit sliding direction (world) of a sliding contact.
    pub velocity: Option<[f64; 3]>,
}

impl View {
    /// The view of a plan. Errors name the field: the plan's structure ([`check_structure`], as
    /// `verify` checks it) or numbers a picture cannot draw (coordinates beyond 1e6 m, forces above
    /// the limit).
    pub fn of(plan: &Plan) -> Result<View> {
        let object = check_drawable(plan)?;
        let material = match (&object.material, &plan.object.material) {
            (Some(m), Some(faces)) => (0..faces.len())
                .map(|i| (m.coverage(&object.hull, i) < 0.999).then(|| faces[i].clone()))
                .collect(),
            _ => Vec::new(),
        };
        let vertices = plan.object.vertices.clone();
        // Each hull edge with whether a face along it is all real surface.
        let partial = |k: usize| material.get(k).is_some_and(Option::is_some);
        let mut sides: Vec<([usize; 2], bool)> = plan
            .object
            .faces
            .iter()
            .enumerate()
            .flat_map(|(k, f)| {
                (0..f.len()).map(move |i| {
                    let (a, b) = (f[i], f[(i + 1) % f.len()]);
                    ([a.min(b), a.max(b)], !partial(k))
                })
            })
            .collect();
        sides.sort_unstable();
        let mut edges: Vec<[usize; 2]> = Vec::new();
        let mut bridges: Vec<[usize; 2]> = Vec::new();
        for group in sides.chunk_by(|x, y| x.0 == y.0) {
            let edge = group[0].0;
            match group.iter().any(|&(_, real)| real) {
                true => edges.push(edge),
                false => bridges.push(edge),
            }
        }
        let concave = plan.object.concave.clone().unwrap_or_default();
        let points: Vec<Vector3<f64>> = vertices.iter().map(|v| Vector3::from(*v)).collect();
        let size = crate::geometry::extent_of(&points).max(1e-9);
        let mut steps: Vec<ViewStep> = Vec::with_capacity(plan.steps.len());
        for (i, s) in plan.steps.iter().enumerate() {
            let previous = i.checked_sub(1).and_then(|p| plan.steps[p].modes.as_ref());
            let next = plan
                .steps
                .get(i + 1)
                .filter(|n| n.motion.index == s.motion.index);
            steps.push(view_step(s, previous, next, plan.analysis.min_stability));
        }
        Ok(View {
            task: title(&plan.task),
            found: plan.status == PlanStatus::Found,
            min_stability: plan.analysis.min_stability,
            max_normal_force: plan.analysis.max_normal_force,
            cost: plan.summary.cost,
            mode_switches: plan.summary.mode_switches,
            vertices,
            faces: plan.object.faces.clone(),
            edges,
            bridges,
            material,
            concave,
            size,
            steps,
        })
    }
}

impl ViewStep {
    /// The step's pose: object frame to world.
    pub fn pose(&self) -> Isometry3<f64> {
        let [w, x, y, z] = self.quaternion;
        Isometry3::from_parts(
            Translation3::from(Vector3::from(self.position)),
            UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)),
        )
    }

    /// An object-frame point in the world.
    pub fn world(&self, p: &[f64; 3]) -> Vector3<f64> {
        self.pose()
            .transform_point(&Vector3::from(*p).into())
            .coords
    }

    /// An object-frame direction in the world.
    pub fn world_dir(&self, v: &[f64; 3]) -> Vector3<f64> {
        self.pose().rotation * Vector3::from(*v)
    }
}

/// What a picture needs beyond the structure every reader checks ([`check_structure`]):
/// coordinates within `MAX_COORDINATE`, and commanded forces within the force limit (the bars are
/// drawn against it). Returns the plan's object as the structural check rebuilt it.
fn check_drawable(plan: &Plan) -> Result<crate::geometry::RigidObject> {
    let object = check_structure(plan)?;
    let coordinates = |field: String, v: &[f64]| -> Result<()> {
        match v.iter().find(|x| x.abs() > MAX_COORDINATE) {
            Some(x) => Err(Error::invalid(
                field,
                format!("{x:e} m is too far to draw (limit {MAX_COORDINATE:e} m)"),
            )),
            None => Ok(()),
        }
    };
    let m = plan.analysis.max_normal_force;
    for (i, v) in plan.object.vertices.iter().enumerate() {
        coordinates(format!("object.vertices[{i}]"), v)?;
    }
    for (i, s) in plan.steps.iter().enumerate() {
        let field = |f: &str| format!("steps[{i}].{f}");
        coordinates(field("pose.position"), &s.pose.position)?;
        for (k, f) in s.fingers.iter().enumerate() {
            coordinates(field(&format!("fingers[{k}].point")), &f.point)?;
        }
        for (k, e) in s.scene.environment.iter().enumerate() {
            coordinates(field(&format!("scene.environment[{k}].point")), &e.point)?;
        }
        if let MotionParams::Rotate { center, .. } = &s.motion.params {
            coordinates(field("motion.params.center"), center)?;
        }
        if let Some(f) = s
            .commanded_normal_forces
            .iter()
            .flatten()
            .flatten()
            .find(|&&f| f > m * (1.0 + 1e-6))
        {
            return Err(Error::invalid(
                field("commanded_normal_forces"),
                format!("{f} N is above the force limit {m} N"),
            ));
        }
    }
    Ok(object)
}

fn unit(v: Vector3<f64>) -> Option<[f64; 3]> {
    let n = v.norm();
    (n > 1e-12 && n.is_finite()).then(|| (v / n).map(clean).into())
}

fn view_step(
    s: &Step,
    previous: Option<&Vec<Mode>>,
    next: Option<&Step>,
    min_stability: f64,
) -> ViewStep {
    // `check_structure` has made modes and forces one per finger, and forces finite.
    let modes = s.modes.as_ref();
    let forces = s.commanded_normal_forces.as_ref();
    let fingers = s
        .fingers
        .iter()
        .enumerate()
        .map(|(k, f)| ViewFinger {
            point: f.point,
            normal: f.normal,
            mode: modes.map(|m| m[k]),
            force: forces.and_then(|f| f[k]),
        })
        .collect();
    let switched = match (previous, modes) {
        (Some(p), Some(m)) if p.len() == m.len() => {
            (0..m.len()).filter(|&k| p[k] != m[k]).collect()
        }
        _ => Vec::new(),
    };
    let mut step = ViewStep {
        index: s.index,
        motion: s.motion.index,
        instant: s.motion.instant,
        instants: s.motion.instants,
        primitive: s.motion.params.name(),
        label: s.motion.params.summary(),
        angle_deg: s.motion.angle_deg,
        contacts: s.primitive.name(),
        support: match s.support.kind {
            SupportKind::Face => "face",
            SupportKind::Edge => "edge",
            SupportKind::Vertex => "vertex",
        },
        position: s.pose.position,
        quaternion: s.pose.quaternion,
        fingers,
        supports: Vec::new(),
        edge: None,
        about: None,
        center: None,
        turn_deg: None,
        direction: None,
        stability: s.stability,
        meets: s
            .stability
            .is_some_and(|z| meets_stability(z, min_stability)),
        modes: modes.map_or("none".to_string(), |m| mode_string(m)),
        colour: vector_colour(modes.map(Vec::as_slice)).hex(),
        switched,
        executes: s.execution.as_ref().and_then(|x| x.executes),
        execution_problems: s
            .execution
            .as_ref()
            .map(|x| x.problems.clone())
            .unwrap_or_default(),
    };
    step.supports = s
        .scene
        .environment
        .iter()
        .map(|e| {
            let v = e.velocity.map(|v| step.world_dir(&v));
            let sliding = v.is_some_and(|v| v.norm() > STICKING_SPEED);
            ViewSupport {
                point: e.point,
                sliding,
                velocity: v.filter(|_| sliding).and_then(unit),
            }
        })
        .collect();
    match &s.motion.params {
        MotionParams::Slide { direction, .. } => {
            step.direction = unit(Vector3::new(direction[0], direction[1], 0.0));
        }
        MotionParams::Rotate { center, angle_deg } => {
            step.center = Some(*center);
            step.turn_deg = Some(*angle_deg).filter(|a| a.is_finite());
        }
        MotionParams::Tumble { edge, .. } | MotionParams::Lower { edge, .. } => {
            step.edge = Some(*edge)
        }
        // A roll turns about the edge it is tilted on at this instant.
        MotionParams::Roll { .. } => {
            step.edge = <[usize; 2]>::try_from(s.support.vertices.as_slice()).ok();
        }
        MotionParams::Pivot { edge, about, .. } => {
            step.edge = Some(*edge);
            step.about = Some(*about);
        }
        MotionParams::Relocate { .. } | MotionParams::Rest => {}
    }
    if step.direction.is_none() {
        step.direction = next
            .and_then(|n| unit(Vector3::from(n.pose.position) - Vector3::from(s.pose.position)));
    }
    step
}
