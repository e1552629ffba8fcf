//! A task file resolved against its model: the discretised planning problem.

use std::path::Path;

use crate::error::{Error, Result};
use crate::execution::Stiffness;
use crate::geometry::RigidObject;
use crate::io::{TaskPlacement, TaskSpec, load_object, parse, read_text};
use crate::placement::{PlacementLimits, Placer};
use crate::plan::{place_fingers, resolve_face};
use crate::states::{ContactParams, CostWeights, FingerPlacement, finger_candidates};
use crate::validate::{in_range, nonneg};

/// Most finger sets (`C(candidates, fingers)`) a task may imply.
pub const MAX_FINGER_SETS: u64 = 5_000_000;
/// Most candidate finger points.
pub const MAX_CANDIDATES: usize = 2000;
/// Largest `planner.max_expansions`: each expansion keeps its motions (instants and poses) until the
/// search ends, and above this the search could pass 1 GB.
pub const MAX_EXPANSIONS: usize = 100_000;
/// Largest `planner.max_set_checks`: every decided (motion, set) pair is cached.
pub const MAX_SET_CHECKS: u64 = 1_000_000;
/// Largest `planner.time_limit_s` (s).
pub const MAX_TIME_LIMIT: f64 = 3600.0;

/// The allowed primitives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Primitives {
    /// Slides along the 8 lattice directions (and a final straight approach).
    pub slide: bool,
    /// Rotations by the yaw step (and a final rotation to the goal yaw).
    pub rotate: bool,
    /// Tumbles onto adjacent faces.
    pub tumble: bool,
    /// Pivot macros: tilt up, pivot about one endpoint, tilt down.
    pub pivot: bool,
}

/// The goal region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    /// Resting face.
    pub face: usize,
    /// Centre-of-mass position (m).
    pub position: [f64; 2],
    /// Accepted distance (m).
    pub tolerance: f64,
    /// Required yaw (rad) and accepted error (rad), if any.
    pub yaw: Option<(f64, f64)>,
}

/// A resolved planning task.
#[derive(Debug, Clone)]
pub struct Task {
    /// Name.
    pub name: String,
    /// The object.
    pub object: RigidObject,
    /// Contact parameters.
    pub params: ContactParams,
    /// Number of fingers.
    pub finger_count: usize,
    /// Candidate finger points.
    pub candidates: Vec<FingerPlacement>,
    /// Start: face, position (m), yaw (rad).
    pub start: (usize, [f64; 2], f64),
    /// Goal.
    pub goal: Goal,
    /// Allowed primitives.
    pub primitives: Primitives,
    /// Slide step (m).
    pub slide_step: f64,
    /// Rotation step (rad).
    pub yaw_step: f64,
    /// Tumble and tilt sub-steps.
    pub substeps: usize,
    /// Pivot stance tilt (rad).
    pub pivot_tilt: f64,
    /// Pivot rotation (rad).
    pub pivot_angle: f64,
    /// Required stability of every instant.
    pub min_stability: f64,
    /// Cost per mode switch.
    pub mode_switch_cost: f64,
    /// Cost per relocation.
    pub relocation_cost: f64,
    /// Per-primitive weights of the motion cost.
    pub weights: CostWeights,
    /// The execution model's contact stiffnesses (N/m; the file's `[execution]` section).
    pub stiffness: Stiffness,
    /// What a step must keep to count as executing (the file's `[execution_limits]`).
    pub limits: crate::execution::Limits,
    /// Whether steps get, where the stability-optimal mode vector does not execute in the
    /// execution model, an admissible one that does (`planner.executable_modes`).
    pub executable_modes: bool,
    /// Searches run after the first while steps do not execute (`planner.execution_rounds`; see
    /// [`crate::planner::plan`]).
    pub execution_rounds: usize,
    /// Expansion limit.
    pub max_expansions: usize,
    /// Limit on (motion, finger set) pairs decided by the placement module.
    pub max_set_checks: u64,
    /// Time limit (s).
    pub time_limit: f64,
    /// Workspace half-width (m): the centre of mass stays within `|x|, |y| <= workspace`.
    pub workspace: f64,
    /// Warnings for the user (e.g. a non-convex model was hulled).
    pub warnings: Vec<String>,
}

fn limit<T: PartialOrd + Default + std::fmt::Display + Copy>(
    field: &str,
    v: T,
    max: T,
) -> Result<T> {
    if v <= T::default() {
        return Err(Error::invalid(
            field,
            format!("must be at least 1 (got {v})"),
        ));
    }
    if v > max {
        return Err(Error::invalid(
            field,
            format!("{v} is above the supported {max}: the search's memory would pass 1 GB"),
        ));
    }
    Ok(v)
}

fn in_workspace(field: &str, p: [f64; 2], w: f64) -> Result<[f64; 2]> {
    if p.iter().all(|c| c.is_finite() && c.abs() <= w) {
        Ok(p)
    } else {
        Err(Error::invalid(
            field,
            format!("position {p:?} is off the table's reach (|x|, |y| <= {w} m)"),
        ))
    }
}

impl Task {
    /// The placement module for this task's object, candidates, finger count and required stability,
    /// with contact parameters `params` (the task's own, or a what-if variant) and `limits`.
    pub fn placer(&self, params: ContactParams, limits: PlacementLimits) -> Placer<'_> {
        Placer::new(
            &self.object,
            params,
            &self.candidates,
            self.finger_count,
            self.min_stability,
            limits,
        )
    }

    /// Seconds a no-plan diagnosis may take after the search stopped: 5% of the time limit plus
    /// 0.1 s, at most 30 s, so that a run ends within about 10% (+0.5 s) of `time_limit_s`.
    pub fn diagnosis_seconds(&self) -> f64 {
        (0.05 * self.time_limit + 0.1).min(30.0)
    }

    /// Load and validate a task file.
    pub fn load(path: &Path) -> Result<Task> {
        let text = read_text(path)?;
        let spec: TaskSpec = parse(path, &text).map_err(|e| {
            // A script read as a task fails on its first script key: say what it is instead.
            let script = toml::from_str::<toml::Table>(&text)
                .is_ok_and(|t| t.get("motion").is_some_and(toml::Value::is_array));
            if script {
                Error::Syntax {
                    path: path.to_path_buf(),
                    message: "this is a script (it has `[[motion]]`): `plan` and `verify --task` \
                              take a task (with `[goal]`); run a script with `graspless run`"
                        .into(),
                }
            } else {
                e
            }
        })?;
        Task::from_spec(&spec, path.parent().unwrap_or(Path::new("."))).map_err(|e| e.in_file(path))
    }

    /// Resolve a parsed task; the model path is relative to `base`.
    pub fn from_spec(spec: &TaskSpec, base: &Path) -> Result<Task> {
        let mass = spec.object.mass_spec()?;
        let (object, warnings) = load_object(&base.join(&spec.object.model), mass)
            .map_err(|e| Error::invalid("object.model", e.to_string()))?;
        let p = &spec.planner;
        let workspace = crate::states::table_reach(&object);
        let params = spec
            .environment
            .contact_params(spec.fingers.friction, spec.fingers.max_normal_force)?;
        crate::validate::finger_force(params.max_normal_force, object.mass.mass * params.gravity)?;
        let f = &spec.fingers;
        if f.count == 0 || f.count > 4 {
            return Err(Error::invalid(
                "fingers.count",
                format!("the planner supports 1 to 4 fingers (got {})", f.count),
            ));
        }
        let candidates = match (&f.candidates, f.grid) {
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    "fingers",
                    "give `grid` or `candidates`, not both",
                ));
            }
            (Some(points), None) => place_fingers(&object, "fingers.candidates", points)?,
            (None, grid) => {
                let grid = grid.unwrap_or(1);
                if grid == 0 || grid > 10 {
                    return Err(Error::invalid(
                        "fingers.grid",
                        format!("must be 1 to 10 (got {grid})"),
                    ));
                }
                finger_candidates(&object, grid)
            }
        };
        if candidates.len() > MAX_CANDIDATES {
            let (field, advice) = match f.candidates {
                Some(_) => ("fingers.candidates", "give fewer points"),
                None => (
                    "fingers.grid",
                    "use a coarser grid, or give the points as fingers.candidates",
                ),
            };
            return Err(Error::invalid(
                field,
                format!(
                    "{} candidate points; at most {MAX_CANDIDATES} are supported ({advice})",
                    candidates.len()
                ),
            ));
        }
        let sets = crate::placement::set_count(candidates.len(), f.count);
        if sets > MAX_FINGER_SETS {
            return Err(Error::invalid(
                if f.candidates.is_some() {
                    "fingers.candidates"
                } else {
                    "fingers.grid"
                },
                format!(
                    "{} candidate points for {} fingers give {sets} finger sets; at most \
                     {MAX_FINGER_SETS} are supported (use a coarser grid or fewer fingers)",
                    candidates.len(),
                    f.count
                ),
            ));
        }
        if candidates.len() < f.count {
            return Err(Error::invalid(
                "fingers",
                format!(
                    "{} candidate points for {} fingers: each finger needs a candidate of its own",
                    candidates.len(),
                    f.count
                ),
            ));
        }
        let start_face = resolve_face(&object, "start", spec.start.face, spec.start.down)?;
        let goal_face = resolve_face(&object, "goal", spec.goal.face, spec.goal.down)?;
        let mut warnings = warnings;
        for (what, face) in [("start", start_face), ("goal", goal_face)] {
            let f = &object.hull.faces[face];
            if !f.is_stable() {
                warnings.push(format!(
                    "the {what} face {face} is not stable without fingers (rest margin {:.4} m): \
                     the object {} held by the fingers there",
                    f.margin,
                    if what == "goal" { "stays" } else { "must be" }
                ));
            }
        }
        let placement = |field: &str, t: &TaskPlacement| {
            in_workspace(&format!("{field}.position"), t.position, workspace)
        };
        let start_pos = placement("start", &spec.start)?;
        let goal_pos = placement("goal", &spec.goal)?;
        let tol = in_range(
            "goal.position_tolerance",
            spec.goal.position_tolerance,
            0.0,
            workspace,
            "m",
        )?;
        // Checked with or without a yaw goal: a bad tolerance is a mistake either way.
        let yaw_tolerance = in_range(
            "goal.yaw_tolerance_deg",
            spec.goal.yaw_tolerance_deg,
            0.0,
            180.0,
            "deg",
        )?
        .to_radians();
        let goal_yaw = match spec.goal.yaw_deg {
            Some(y) => Some((
                crate::validate::angle_deg("goal.yaw_deg", y)?.to_radians(),
                yaw_tolerance,
            )),
            None => None,
        };
        let mut prims = Primitives {
            slide: false,
            rotate: false,
            tumble: false,
            pivot: false,
        };
        for (i, name) in p.primitives.iter().enumerate() {
            match name.as_str() {
                "slide" => prims.slide = true,
                "rotate" => prims.rotate = true,
                "tumble" => prims.tumble = true,
                "pivot" => prims.pivot = true,
                "relocate" => {}
                other => {
                    return Err(Error::invalid(
                        format!("planner.primitives[{i}]"),
                        format!(
                            "unknown primitive `{other}` (slide, rotate, tumble, pivot, relocate)"
                        ),
                    ));
                }
            }
        }
        if p.primitives.is_empty() {
            return Err(Error::invalid(
                "planner.primitives",
                "is empty: allow at least one of slide, rotate, tumble, pivot",
            ));
        }
        let start_yaw =
            crate::validate::angle_deg("start.yaw_deg", spec.start.yaw_deg.unwrap_or(0.0))?;
        let substeps = crate::validate::substeps("planner.tumble_substeps", p.tumble_substeps)?;
        Ok(Task {
            name: crate::validate::name("name", &spec.name)?,
            params,
            finger_count: f.count,
            candidates,
            start: (start_face, start_pos, start_yaw.to_radians()),
            goal: Goal {
                face: goal_face,
                position: goal_pos,
                tolerance: tol,
                yaw: goal_yaw,
            },
            primitives: prims,
            slide_step: in_range("planner.slide_step", p.slide_step, 0.0, workspace, "m")?,
            yaw_step: in_range("planner.yaw_step_deg", p.yaw_step_deg, 0.0, 180.0, "deg")?
                .to_radians(),
            substeps,
            pivot_tilt: in_range("planner.pivot_tilt_deg", p.pivot_tilt_deg, 0.0, 89.0, "deg")?
                .to_radians(),
            pivot_angle: in_range(
                "planner.pivot_angle_deg",
                p.pivot_angle_deg,
                0.0,
                180.0,
                "deg",
            )?
            .to_radians(),
            min_stability: nonneg("planner.min_stability", p.min_stability)?,
            mode_switch_cost: nonneg("planner.mode_switch_cost", p.mode_switch_cost)?,
            relocation_cost: nonneg("planner.relocation_cost", p.relocation_cost)?,
            weights: p.cost_weights.validated("planner.cost_weights")?,
            stiffness: spec
                .execution
                .validated_for("execution.", &object, &params)?,
            limits: spec.execution_limits.validated("execution_limits.")?,
            executable_modes: p.executable_modes,
            execution_rounds: if p.execution_rounds > super::MAX_EXECUTION_ROUNDS {
                return Err(Error::invalid(
                    "planner.execution_rounds",
                    format!(
                        "{} is above the supported {}",
                        p.execution_rounds,
                        super::MAX_EXECUTION_ROUNDS
                    ),
                ));
            } else {
                p.execution_rounds
            },
            max_expansions: limit("planner.max_expansions", p.max_expansions, MAX_EXPANSIONS)?,
            max_set_checks: limit("planner.max_set_checks", p.max_set_checks, MAX_SET_CHECKS)?,
            time_limit: in_range(
                "planner.time_limit_s",
                p.time_limit_s,
                0.0,
                MAX_TIME_LIMIT,
                "s",
            )?,
            workspace,
            object,
            warnings,
        })
    }
}
