//! Scripted motions: a script file resolved against its model, expanded into analysed instants.

use std::path::Path;

use nalgebra::Vector3;

use super::motion_record::{MotionParams, MotionRecord, motion_records};
use crate::error::{Error, Result};
use crate::execution::Stiffness;
use crate::geometry::RigidObject;
use crate::io::{MotionSpec, ScriptSpec, VertexRef, load_object, parse, read_text};
use crate::states::{ContactParams, EdgeRef, FingerPlacement, Instant, Motion, Placement, Stance};
use crate::validate::{nonneg, positive};

/// How far a finger point may be from the hull before snapping is reported as an error: this
/// fraction of the object's radius, at least this many metres (0.1 mm: points typed from the
/// coordinates `inspect` prints, to 4-5 decimals, snap).
const SNAP_TOLERANCE: f64 = 1e-4;

/// Longest slide of one script motion (m): the table's reach.
const MAX_SLIDE: f64 = 1000.0;
/// A script resolved against its object.
#[derive(Debug, Clone)]
pub struct Script {
    /// Name for the plan.
    pub name: String,
    /// The object.
    pub object: RigidObject,
    /// Contact parameters.
    pub params: ContactParams,
    /// Required stability of every instant.
    pub min_stability: f64,
    /// Cost per mode switch.
    pub mode_switch_cost: f64,
    /// Cost per relocation.
    pub relocation_cost: f64,
    /// The execution model's contact stiffnesses (N/m; the file's `[execution]` section).
    pub stiffness: Stiffness,
    /// What a step must keep to count as executing (the file's `[execution_limits]`).
    pub limits: crate::execution::Limits,
    /// Whether steps get, where the stability-optimal mode vector does not execute in the
    /// execution model, an admissible one that does (`analysis.executable_modes`).
    pub executable_modes: bool,
    /// Start placement.
    pub start: Placement,
    /// Initial fingers.
    pub fingers: Vec<FingerPlacement>,
    /// The primitives.
    pub motions: Vec<Motion>,
}

/// One expanded instant: the instant, the fingers in effect, and its motion's index.
#[derive(Debug, Clone)]
pub struct ExpandedInstant {
    /// The instant.
    pub instant: Instant,
    /// Fingers in effect.
    pub fingers: Vec<FingerPlacement>,
    /// Index of the script motion it belongs to (`None` for the final rest).
    pub motion: Option<usize>,
    /// The plan's record of the motion (one script motion may be preceded by lowering a stance).
    pub record: MotionRecord,
}

/// Resolve a face by index or by outward normal (object frame = model axes).
pub fn resolve_face(
    object: &RigidObject,
    field: &str,
    face: Option<usize>,
    down: Option<[f64; 3]>,
) -> Result<usize> {
    match (face, down) {
        (Some(i), None) if i < object.hull.faces.len() => Ok(i),
        (Some(i), None) => Err(Error::invalid(
            format!("{field}.face"),
            format!(
                "face {i} does not exist (the hull has {} faces)",
                object.hull.faces.len()
            ),
        )),
        (None, Some(n)) => {
            if !n.iter().all(|c| c.is_finite()) {
                return Err(Error::invalid(format!("{field}.down"), "must be finite"));
            }
            let (i, cos) = object
                .hull
                .face_towards(&Vector3::from(n))
                .ok_or_else(|| Error::invalid(format!("{field}.down"), "zero-length normal"))?;
            if cos < 0.999 {
                return Err(Error::invalid(
                    format!("{field}.down"),
                    format!(
                        "no face has outward normal {n:?} (nearest: face {i}, {:.1} deg away)",
                        cos.clamp(-1.0, 1.0).acos().to_degrees()
                    ),
                ));
            }
            Ok(i)
        }
        (Some(_), Some(_)) => Err(Error::invalid(field, "give `face` or `down`, not both")),
        (None, None) => Err(Error::invalid(field, "missing `face` or `down`")),
    }
}

fn resolve_vertex(object: &RigidObject, field: &str, v: &VertexRef) -> Result<usize> {
    match v {
        VertexRef::Index(i) if *i < object.hull.vertices.len() => Ok(*i),
        VertexRef::Index(i) => Err(Error::invalid(
            field,
            format!(
                "vertex {i} does not exist (the hull has {} vertices)",
                object.hull.vertices.len()
            ),
        )),
        VertexRef::Point(p) => {
            let q = Vector3::from(*p) - object.mass.center_of_mass;
            let (i, d) = object
                .hull
                .vertices
                .iter()
                .enumerate()
                .map(|(i, v)| (i, (v - q).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .ok_or_else(|| Error::invalid(field, "the hull has no vertices"))?;
            if d > 1e-6 * object.radius().max(1.0) {
                return Err(Error::invalid(
                    field,
                    format!("no hull vertex at {p:?} (nearest is {d:.6} m away)"),
                ));
            }
            Ok(i)
        }
    }
}

fn resolve_edge(
    object: &RigidObject,
    field: &str,
    face: Option<usize>,
    down: Option<[f64; 3]>,
    edge: &Option<[VertexRef; 2]>,
) -> Result<EdgeRef> {
    match edge {
        Some([a, b]) => {
            if face.is_some() || down.is_some() {
                return Err(Error::invalid(
                    field,
                    "give `edge` or `face`/`down`, not both",
                ));
            }
            let (a, b) = (
                resolve_vertex(object, &format!("{field}.edge[0]"), a)?,
                resolve_vertex(object, &format!("{field}.edge[1]"), b)?,
            );
            object
                .hull
                .edge_with_vertices(a, b)
                .map(EdgeRef::Index)
                .ok_or_else(|| {
                    Error::invalid(
                        format!("{field}.edge"),
                        format!("vertices {a} and {b} are not joined by a hull edge"),
                    )
                })
        }
        None => Ok(EdgeRef::Towards(resolve_face(object, field, face, down)?)),
    }
}

/// Snap model-frame fingertip points onto the hull.
pub fn place_fingers(
    object: &RigidObject,
    field: &str,
    points: &[[f64; 3]],
) -> Result<Vec<FingerPlacement>> {
    if points.is_empty() {
        return Err(Error::invalid(field, "no finger points"));
    }
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if !p.iter().all(|c| c.is_finite()) {
                return Err(Error::invalid(format!("{field}[{i}]"), "must be finite"));
            }
            let q = Vector3::from(*p) - object.mass.center_of_mass;
            let (f, d) = FingerPlacement::snapped(object, &q);
            if d > SNAP_TOLERANCE * object.radius().max(1.0) {
                return Err(Error::invalid(
                    format!("{field}[{i}]"),
                    format!("point {p:?} is {d:.6} m from the object's surface"),
                ));
            }
            if !object.has_material(f.face, &f.point) {
                return Err(Error::invalid(
                    format!("{field}[{i}]"),
                    format!(
                        "point {p:?} lies on the convex hull (face {}) but not on the object's \
                         surface: the hull bridges a concave part there",
                        f.face
                    ),
                ));
            }
            Ok(f)
        })
        .collect()
}

impl Script {
    /// Load a script file; returns the script and warnings for the user.
    pub fn load(path: &Path) -> Result<(Script, Vec<String>)> {
        let spec: ScriptSpec = parse(path, &read_text(path)?)?;
        let base = path.parent().unwrap_or(Path::new("."));
        Script::from_spec(
            &spec,
            base,
            path.file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("script"),
        )
        .map_err(|e| e.in_file(path))
    }

    /// Resolve a parsed script; model paths are relative to `base`.
    pub fn from_spec(
        spec: &ScriptSpec,
        base: &Path,
        default_name: &str,
    ) -> Result<(Script, Vec<String>)> {
        let mass = spec.object.mass_spec()?;
        let (object, warnings) = load_object(&base.join(&spec.object.model), mass)
            .map_err(|e| Error::invalid("object.model", e.to_string()))?;
        let params = spec
            .environment
            .contact_params(spec.fingers.friction, spec.fingers.max_normal_force)?;
        crate::validate::finger_force(params.max_normal_force, object.mass.mass * params.gravity)?;
        let a = &spec.analysis;
        crate::validate::substeps("analysis.tumble_substeps", a.tumble_substeps)?;
        let face = resolve_face(&object, "start", spec.start.face, spec.start.down)?;
        let start = Placement::resting(
            &object,
            face,
            crate::validate::angle_deg("start.yaw_deg", spec.start.yaw_deg)?.to_radians(),
            spec.start.position,
        );
        let fingers = place_fingers(&object, "fingers.points", &spec.fingers.points)?;
        let motions = spec
            .motion
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let field = format!("motion[{i}]");
                Ok(match m {
                    MotionSpec::Slide {
                        direction,
                        distance,
                    } => {
                        let norm = direction[0].hypot(direction[1]);
                        if !(norm.is_finite() && norm > 0.0) {
                            return Err(Error::invalid(
                                format!("{field}.direction"),
                                format!("must be a finite non-zero [x, y] (got {direction:?})"),
                            ));
                        }
                        Motion::Slide {
                            direction: *direction,
                            distance: crate::validate::in_range(
                                &format!("{field}.distance"),
                                *distance,
                                0.0,
                                MAX_SLIDE,
                                "m",
                            )
                            .or_else(|e| if *distance == 0.0 { Ok(0.0) } else { Err(e) })?,
                        }
                    }
                    MotionSpec::Rotate { angle_deg, center } => {
                        if center.is_some_and(|c| !c.iter().all(|v| v.is_finite())) {
                            return Err(Error::invalid(
                                format!("{field}.center"),
                                "must be finite",
                            ));
                        }
                        Motion::Rotate {
                            angle: crate::validate::angle_deg(
                                &format!("{field}.angle_deg"),
                                *angle_deg,
                            )?
                            .to_radians(),
                            center: *center,
                        }
                    }
                    MotionSpec::Tumble {
                        face,
                        down,
                        edge,
                        substeps,
                    } => Motion::Tumble {
                        edge: resolve_edge(&object, &field, *face, *down, edge)?,
                        substeps: crate::validate::substeps(
                            &format!("{field}.substeps"),
                            substeps.unwrap_or(a.tumble_substeps),
                        )?,
                    },
                    MotionSpec::Pivot {
                        face,
                        down,
                        edge,
                        about,
                        angle_deg,
                        tilt_deg,
                        substeps,
                    } => Motion::Pivot {
                        edge: resolve_edge(&object, &field, *face, *down, edge)?,
                        about: resolve_vertex(&object, &format!("{field}.about"), about)?,
                        angle: crate::validate::angle_deg(
                            &format!("{field}.angle_deg"),
                            *angle_deg,
                        )?
                        .to_radians(),
                        tilt: match tilt_deg {
                            Some(t) => positive(&format!("{field}.tilt_deg"), *t)?,
                            None => positive("analysis.pivot_tilt_deg", a.pivot_tilt_deg)?,
                        }
                        .to_radians(),
                        substeps: crate::validate::substeps(
                            &format!("{field}.substeps"),
                            substeps.unwrap_or(a.tumble_substeps),
                        )?,
                        lower: false,
                    },
                    MotionSpec::Relocate { points } => Motion::Relocate {
                        fingers: Some(place_fingers(&object, &format!("{field}.points"), points)?),
                    },
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let stiffness = spec
            .execution
            .validated_for("execution.", &object, &params)?;
        let script = Script {
            name: match &spec.name {
                Some(name) => crate::validate::name("name", name)?,
                None => default_name.to_string(),
            },
            object,
            params,
            min_stability: nonneg("analysis.min_stability", a.min_stability)?,
            mode_switch_cost: nonneg("analysis.mode_switch_cost", a.mode_switch_cost)?,
            relocation_cost: nonneg("analysis.relocation_cost", a.relocation_cost)?,
            stiffness,
            limits: spec.execution_limits.validated("execution_limits.")?,
            executable_modes: a.executable_modes,
            start,
            fingers,
            motions,
        };
        Ok((script, warnings))
    }

    /// The hull edge meant by `edge` from `placement`, with errors naming `field`.
    pub fn edge_index(&self, edge: EdgeRef, placement: &Placement, field: &str) -> Result<usize> {
        edge.resolve(&self.object, placement).map_err(|e| match e {
            Error::Invalid { message, .. } => Error::invalid(field, message),
            e => e,
        })
    }

    /// Expand the motions (the first `limit` of them, all when `None`) into instants. Returns the
    /// instants, the placement reached, the motion cost (m + rad) and the number of relocations.
    pub fn expand(&self, limit: Option<usize>) -> Result<Expansion> {
        let mut out = Expansion {
            instants: Vec::new(),
            placement: self.start.clone(),
            fingers: self.fingers.clone(),
            motion_cost: 0.0,
            relocations: 0,
            motions: 0,
        };
        let n = limit.unwrap_or(self.motions.len()).min(self.motions.len());
        for (i, m) in self.motions[..n].iter().enumerate() {
            self.apply(&mut out, i, m).map_err(|e| match e {
                Error::Invalid { field, message } if field == "motion" => {
                    Error::invalid(format!("motion[{i}]"), message)
                }
                e => e,
            })?;
        }
        if limit.is_none() {
            if matches!(out.placement.stance, Stance::Tilted { .. }) {
                let lower = Motion::Lower {
                    substeps: self.tilt_substeps(),
                };
                out.step(&lower, None, &self.object)?;
            }
            out.step(&Motion::Rest, None, &self.object)?;
        }
        Ok(out)
    }

    fn tilt_substeps(&self) -> usize {
        self.motions
            .iter()
            .find_map(|m| match m {
                Motion::Pivot { substeps, .. } => Some(*substeps),
                _ => None,
            })
            .unwrap_or(6)
    }

    /// Apply motion `i` to the expansion.
    pub fn apply(&self, out: &mut Expansion, i: usize, m: &Motion) -> Result<()> {
        let field = format!("motion[{i}]");
        let obj = &self.object;
        // Leave a pivot stance first unless the motion is a pivot on the same edge.
        if let Stance::Tilted { edge, .. } = out.placement.stance {
            let keep = match m {
                Motion::Pivot { edge: target, .. } => {
                    self.edge_index(*target, &out.placement, &field)? == edge
                }
                _ => false,
            };
            if !keep {
                let lower = Motion::Lower {
                    substeps: self.tilt_substeps(),
                };
                out.step(&lower, Some(i), obj)?;
            }
        }
        out.step(m, Some(i), obj)?;
        let reach = crate::states::table_reach(obj);
        let t = out.placement.pose.translation.vector;
        if t.x.abs() > reach || t.y.abs() > reach {
            return Err(Error::invalid(
                field,
                format!(
                    "the object's centre of mass reaches ({:.3}, {:.3}) m, off the table's reach (|x|, |y| <= {reach} m)",
                    t.x, t.y
                ),
            ));
        }
        Ok(())
    }
}

/// The instants of an expanded script and where it ends.
#[derive(Debug, Clone)]
pub struct Expansion {
    /// Instants in order.
    pub instants: Vec<ExpandedInstant>,
    /// Placement reached.
    pub placement: Placement,
    /// Fingers in effect at the end.
    pub fingers: Vec<FingerPlacement>,
    /// Motion cost: metres slid plus radians turned, rolled and tilted.
    pub motion_cost: f64,
    /// Relocations.
    pub relocations: usize,
    /// Motions applied so far (the plan's motion count).
    pub motions: usize,
}

impl Expansion {
    /// Apply `motion` from the current placement: its instants, cost and the placement reached
    /// (a relocation's new fingers apply from its instant on).
    fn step(&mut self, motion: &Motion, index: Option<usize>, object: &RigidObject) -> Result<()> {
        let o = motion.apply(object, &self.placement)?;
        let before = self.fingers.clone();
        if let Motion::Relocate {
            fingers: Some(fingers),
        } = motion
        {
            self.fingers = fingers.clone();
            self.relocations += 1;
        }
        let params = MotionParams::of(motion, object, &self.placement, &before, &self.fingers)?;
        let records = motion_records(self.motions, &params, &o.instants);
        self.motions += 1;
        self.motion_cost += o.cost;
        self.push(o.instants, records, index, object)?;
        self.placement = o.to;
        Ok(())
    }

    fn push(
        &mut self,
        instants: Vec<Instant>,
        records: Vec<MotionRecord>,
        motion: Option<usize>,
        object: &RigidObject,
    ) -> Result<()> {
        for (instant, record) in instants.into_iter().zip(records) {
            instant.check_fingers(object, &self.fingers).map_err(|e| {
                let where_ = match motion {
                    Some(i) => format!(
                        "motion[{i}] ({} instant, plan step {})",
                        instant.primitive.name(),
                        self.instants.len()
                    ),
                    None => format!(
                        "final {} step {}",
                        instant.primitive.name(),
                        self.instants.len()
                    ),
                };
                match e {
                    Error::Invalid { field, message } => {
                        Error::invalid(where_, format!("{field} {message}"))
                    }
                    e => e,
                }
            })?;
            self.instants.push(ExpandedInstant {
                instant,
                fingers: self.fingers.clone(),
                motion,
                record,
            });
        }
        Ok(())
    }
}
