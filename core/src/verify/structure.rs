//! The structure of a plan file, checked once for every reader (`verify` and `show`): what must
//! hold before any number of the plan can be interpreted.

use nalgebra::Vector3;

use crate::error::{Error, Result};
use crate::geometry::{ConvexObject, MassProperties, Material, RigidObject};
use crate::modes::Mode;
use crate::plan::{MotionParams, OLDER_PLAN_FORMATS, PLAN_FORMAT, Plan, PlanObject};

/// The object of a plan file, rebuilt from its vertices, faces and mass properties.
pub fn plan_object(o: &PlanObject) -> crate::error::Result<RigidObject> {
    let vertices = o.vertices.iter().map(|v| Vector3::from(*v)).collect();
    let hull = ConvexObject::from_polygons(vertices, &o.faces)?;
    let mass = MassProperties {
        mass: o.mass,
        center_of_mass: Vector3::from(o.center_of_mass),
        inertia: nalgebra::Matrix3::from_fn(|r, c| o.inertia[r][c]),
    };
    let material = match &o.material {
        None => None,
        Some(faces) if faces.len() != hull.faces.len() => {
            return Err(Error::invalid(
                "material",
                format!("has {} entries for {} faces", faces.len(), hull.faces.len()),
            ));
        }
        Some(faces) => {
            let concave = o.concave.as_deref().unwrap_or_default();
            let on_faces = faces.iter().flatten().map(|t| ("material", t));
            for (field, t) in on_faces.chain(concave.iter().map(|t| ("concave", t))) {
                if let Some(x) = t.iter().flatten().find(|x| !x.is_finite()) {
                    return Err(Error::invalid(field, format!("{x} is not a finite number")));
                }
            }
            Some(Material::from_faces(
                &hull,
                faces
                    .iter()
                    .map(|ts| ts.iter().map(|t| t.map(Vector3::from)).collect())
                    .collect(),
                concave.iter().map(|t| t.map(Vector3::from)).collect(),
            ))
        }
    };
    if o.concave.is_some() && o.material.is_none() {
        return Err(Error::invalid("concave", "is given without material"));
    }
    RigidObject::from_parts(mass, hull, material)
}

/// Read a plan file and check its structure with [`check_structure`] (exit 2 on failure, naming
/// the file and the field). A `.toml` file is refused as what it is: a task or a script.
pub fn load_plan(path: &std::path::Path) -> Result<Plan> {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
    {
        return Err(Error::Syntax {
            path: path.to_path_buf(),
            message: "this is a task or script (TOML); plan files are the JSON that `plan -o` \
                      or `run -o` writes"
                .into(),
        });
    }
    let plan: Plan = crate::io::parse(path, &crate::io::read_text(path)?)?;
    check_structure(&plan).map_err(|e| e.in_file(path))?;
    Ok(plan)
}

/// The structure every reader of a plan needs, checked before any of its numbers is interpreted;
/// the first violation is an error naming the field. Returns the plan's object.
///
/// - the format version, `analysis.cone_edges`, a positive finite `analysis.max_normal_force`;
/// - the object: indices, closed convex polygons, mass properties;
/// - per step: its `index` is its position; `motion.instant < motion.instants`; support vertices,
///   the motion's edge and pivot vertex exist; `modes` and `commanded_normal_forces` have one entry
///   per finger, a force exactly for each force finger, each finite and non-negative; `modes`,
///   forces and `stability` come together, the stability is not negative; the pose's quaternion
///   is a rotation (norm within [0.5, 2]); every coordinate is a finite number.
pub fn check_structure(plan: &Plan) -> Result<RigidObject> {
    let older = OLDER_PLAN_FORMATS.contains(&plan.format.as_str());
    if plan.format != PLAN_FORMAT && !older {
        return Err(Error::invalid(
            "format",
            format!(
                "`{}` is not a known plan format (expected `{PLAN_FORMAT}`)",
                plan.format
            ),
        ));
    }
    crate::validate::cone_edges("analysis.cone_edges", plan.analysis.cone_edges)?;
    plan.analysis.stiffness.validated("analysis.stiffness.")?;
    plan.analysis
        .execution_limits
        .validated("analysis.execution_limits.")?;
    let m = plan.analysis.max_normal_force;
    if !(m > 0.0 && m.is_finite()) {
        return Err(Error::invalid(
            "analysis.max_normal_force",
            format!("{m} N is not a positive force limit"),
        ));
    }
    let object = plan_object(&plan.object).map_err(|e| match e {
        Error::Invalid { field, message } => Error::invalid(format!("object.{field}"), message),
        e => e,
    })?;
    let finite = |field: String, v: &[f64]| -> Result<()> {
        match v.iter().find(|x| !x.is_finite()) {
            Some(x) => Err(Error::invalid(field, format!("{x} is not a finite number"))),
            None => Ok(()),
        }
    };
    let nv = object.hull.vertices.len();
    for (i, s) in plan.steps.iter().enumerate() {
        let field = |f: &str| format!("steps[{i}].{f}");
        if s.index != i {
            return Err(Error::invalid(
                field("index"),
                format!("is {} (expected {i})", s.index),
            ));
        }
        if s.motion.instant >= s.motion.instants {
            return Err(Error::invalid(
                field("motion.instant"),
                format!(
                    "instant {} of {} does not exist",
                    s.motion.instant, s.motion.instants
                ),
            ));
        }
        if let Some(v) = s.support.vertices.iter().find(|&&v| v >= nv) {
            return Err(Error::invalid(
                field("support.vertices"),
                format!("vertex {v} does not exist (the object has {nv})"),
            ));
        }
        if let MotionParams::Tumble { substeps, .. }
        | MotionParams::Roll { substeps, .. }
        | MotionParams::Pivot { substeps, .. }
        | MotionParams::Lower { substeps, .. } = &s.motion.params
        {
            crate::validate::substeps(&field("motion.params.substeps"), *substeps)?;
        }
        let edge = match &s.motion.params {
            MotionParams::Tumble { edge, .. } | MotionParams::Lower { edge, .. } => Some(*edge),
            MotionParams::Pivot { edge, about, .. } => {
                if *about >= nv {
                    return Err(Error::invalid(
                        field("motion.params.about"),
                        format!("vertex {about} does not exist (the object has {nv})"),
                    ));
                }
                Some(*edge)
            }
            MotionParams::Rotate { center, .. } => {
                finite(field("motion.params.center"), center)?;
                None
            }
            MotionParams::Roll { edges, .. } => {
                if edges.is_empty() {
                    return Err(Error::invalid(
                        field("motion.params.edges"),
                        "is empty: a roll needs at least one edge",
                    ));
                }
                if edges.len() > object.hull.edges.len() {
                    return Err(Error::invalid(
                        field("motion.params.edges"),
                        format!(
                            "has {} edges; the object has {}, and a roll crosses each at most once",
                            edges.len(),
                            object.hull.edges.len()
                        ),
                    ));
                }
                if let Some((k, e)) = edges
                    .iter()
                    .enumerate()
                    .find(|(_, e)| object.hull.edge_with_vertices(e[0], e[1]).is_none())
                {
                    return Err(Error::invalid(
                        field(&format!("motion.params.edges[{k}]")),
                        format!("{}-{} is not an edge of the object", e[0], e[1]),
                    ));
                }
                None
            }
            _ => None,
        };
        if let Some(e) = edge
            && object.hull.edge_with_vertices(e[0], e[1]).is_none()
        {
            return Err(Error::invalid(
                field("motion.params.edge"),
                format!("{}-{} is not an edge of the object", e[0], e[1]),
            ));
        }
        check_modes(s, &field)?;
        finite(field("pose.position"), &s.pose.position)?;
        let q = s.pose.quaternion;
        let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        if !(0.5..=2.0).contains(&norm) {
            return Err(Error::invalid(
                field("pose.quaternion"),
                format!("norm {norm} is not a rotation (expected 1)"),
            ));
        }
        for (k, f) in s.fingers.iter().enumerate() {
            finite(field(&format!("fingers[{k}].point")), &f.point)?;
            finite(field(&format!("fingers[{k}].normal")), &f.normal)?;
            finite(field(&format!("fingers[{k}].world")), &f.world)?;
        }
        for (k, e) in s.scene.environment.iter().enumerate() {
            finite(field(&format!("scene.environment[{k}].point")), &e.point)?;
            if let Some(v) = &e.velocity {
                finite(field(&format!("scene.environment[{k}].velocity")), v)?;
            }
        }
        if let Some(x) = &s.execution {
            if older {
                return Err(Error::invalid(
                    field("execution"),
                    format!("`{}` plans have no execution records", plan.format),
                ));
            }
            check_execution(s, x, plan.object.vertices.len(), &field)?;
        }
    }
    Ok(object)
}

/// A step's execution record: one force per contact at most (its scene's, and the object's other
/// `vertices` on the table), each index in range and its numbers non-negative.
fn check_execution(
    s: &crate::plan::Step,
    x: &crate::plan::ExecutionRecord,
    vertices: usize,
    field: &dyn Fn(&str) -> String,
) -> Result<()> {
    use crate::plan::ContactKind;
    let (env, fingers) = (s.scene.environment.len(), s.scene.fingers.len());
    if x.forces.len() > env + vertices + fingers {
        return Err(Error::invalid(
            field("execution.forces"),
            format!(
                "has {} entries for {} contacts",
                x.forces.len(),
                env + vertices + fingers
            ),
        ));
    }
    for (k, f) in x.forces.iter().enumerate() {
        let count = match f.kind {
            ContactKind::Table => env + vertices,
            ContactKind::Finger => fingers,
        };
        if f.index >= count {
            return Err(Error::invalid(
                field(&format!("execution.forces[{k}].index")),
                format!(
                    "{} contact {} does not exist (the step has {count})",
                    f.kind.name(),
                    f.index
                ),
            ));
        }
        for (name, v) in [
            ("normal", f.normal),
            ("tangential", f.tangential),
            ("friction_use", f.friction_use),
        ] {
            if v.is_nan() || v < 0.0 {
                return Err(Error::invalid(
                    field(&format!("execution.forces[{k}].{name}")),
                    format!("{v} is negative"),
                ));
            }
        }
    }
    for (name, v) in [
        ("stick_use", x.stick_use),
        ("deviation_m", x.deviation_m),
        ("deviation_deg", x.deviation_deg),
    ] {
        if let Some(v) = v
            && (v.is_nan() || v < 0.0)
        {
            return Err(Error::invalid(
                field(&format!("execution.{name}")),
                format!("{v} is negative"),
            ));
        }
    }
    Ok(())
}

/// A step's modes, commanded forces and stability: one per finger, a force exactly for each force
/// finger, given together.
fn check_modes(s: &crate::plan::Step, field: &dyn Fn(&str) -> String) -> Result<()> {
    let n = s.fingers.len();
    let (modes, forces) = match (&s.modes, &s.commanded_normal_forces, s.stability) {
        (Some(m), Some(f), Some(z)) => {
            if z.is_nan() || z < 0.0 {
                return Err(Error::invalid(
                    field("stability"),
                    format!("{z} is negative"),
                ));
            }
            (m, f)
        }
        (None, None, None) => return Ok(()),
        _ => {
            return Err(Error::invalid(
                field("modes"),
                "modes, commanded_normal_forces and stability must be given together",
            ));
        }
    };
    for (name, len) in [
        ("modes", modes.len()),
        ("commanded_normal_forces", forces.len()),
    ] {
        if len != n {
            return Err(Error::invalid(
                field(name),
                format!("has {len} entries for {n} fingers"),
            ));
        }
    }
    for (k, (m, f)) in modes.iter().zip(forces).enumerate() {
        let problem = match (m, f) {
            (Mode::Position, Some(_)) => {
                format!("finger {k} is position-controlled but has a commanded force")
            }
            (Mode::Force, None) => {
                format!("finger {k} is force-controlled but has no commanded force")
            }
            (_, Some(f)) if !(*f >= 0.0 && f.is_finite()) => format!("{f} N is not a force"),
            _ => continue,
        };
        return Err(Error::invalid(
            field(&format!("commanded_normal_forces[{k}]")),
            problem,
        ));
    }
    Ok(())
}
