//! The plan file (`graspless-plan/3`, JSON), written by `graspless run` and the planner.

use serde::{Deserialize, Serialize};

use super::execution_record::ExecutionRecord;
use super::motion_record::MotionRecord;
use crate::execution::{Limits, Stiffness};
use crate::geometry::RigidObject;
use crate::io::SceneSpec;
use crate::modes::{Mode, ModeChoice};
use crate::numeric::{clean, clean3};
use crate::states::{ContactParams, CostWeights, FingerPlacement, Instant, Primitive, SupportKind};

/// Format tag of plan files.
pub const PLAN_FORMAT: &str = "graspless-plan/3";

/// Plan formats read besides [`PLAN_FORMAT`]: `graspless-plan/2` is `/3` without the steps'
/// `execution` records.
pub const OLDER_PLAN_FORMATS: &[&str] = &["graspless-plan/2"];

/// Whether a plan was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// Every analysed instant reaches the required stability.
    Found,
    /// No plan (the search gave up, or a scripted instant is not stable enough).
    NoPlan,
}

/// The object as the plan's steps refer to it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanObject {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the model frame (m).
    pub center_of_mass: [f64; 3],
    /// Inertia about the centre of mass, model axes (kg m^2).
    pub inertia: [[f64; 3]; 3],
    /// Hull vertices, object frame (m).
    pub vertices: Vec<[f64; 3]>,
    /// Hull faces as vertex indices, counter-clockwise seen from outside.
    pub faces: Vec<Vec<usize>>,
    /// For a non-convex object, per hull face the triangles of real surface on it (object frame,
    /// m): fingers must lie on them. Absent for a convex object (every face is material).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<Vec<Vec<[[f64; 3]; 3]>>>,
    /// For a non-convex object, the mesh triangles on no hull face (object frame, m; wound
    /// counter-clockwise seen from outside the material): drawn by `show`, never under a finger.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub concave: Option<Vec<[[f64; 3]; 3]>>,
}

impl From<&RigidObject> for PlanObject {
    fn from(o: &RigidObject) -> Self {
        PlanObject {
            mass: clean(o.mass.mass),
            center_of_mass: clean3(&o.mass.center_of_mass),
            inertia: [0, 1, 2].map(|r| [0, 1, 2].map(|c| clean(o.mass.inertia[(r, c)]))),
            vertices: o.hull.vertices.iter().map(clean3).collect(),
            faces: o.hull.faces.iter().map(|f| f.vertices.clone()).collect(),
            material: o.material.as_ref().map(|m| {
                m.faces
                    .iter()
                    .map(|ts| ts.iter().map(|t| t.map(|p| clean3(&p))).collect())
                    .collect()
            }),
            concave: o
                .material
                .as_ref()
                .map(|m| m.concave.iter().map(|t| t.map(|p| clean3(&p))).collect()),
        }
    }
}

/// Object pose: object frame to world; `position` is the centre of mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseRecord {
    /// Centre of mass in the world (m).
    pub position: [f64; 3],
    /// Orientation `[w, x, y, z]`.
    pub quaternion: [f64; 4],
}

/// What touches the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportRecord {
    /// `face`, `edge` or `vertex`.
    pub kind: SupportKind,
    /// Indices into `object.vertices`.
    pub vertices: Vec<usize>,
}

/// One finger of a step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FingerRecord {
    /// Contact point, object frame (m).
    pub point: [f64; 3],
    /// Inward normal, object frame.
    pub normal: [f64; 3],
    /// Contact point in the world at this instant (m).
    pub world: [f64; 3],
}

/// The settings a plan was made with, so that it can be checked without its task or script.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisRecord {
    /// Gravity (m/s^2), along world -z.
    pub gravity: f64,
    /// Object-table friction coefficient.
    pub table_friction: f64,
    /// Finger-object friction coefficient.
    pub finger_friction: f64,
    /// Normal-force limit of every finger (N).
    pub max_normal_force: f64,
    /// Friction-cone edges.
    pub cone_edges: usize,
    /// Required stability of every step.
    pub min_stability: f64,
    /// Cost per finger whose mode changes.
    pub mode_switch_cost: f64,
    /// Cost per relocation.
    pub relocation_cost: f64,
    /// Per-primitive weights of the motion cost (written only when one differs from 1).
    #[serde(default, skip_serializing_if = "CostWeights::is_default")]
    pub cost_weights: CostWeights,
    /// The execution model's contact stiffnesses (N/m; written only when one differs from its
    /// default).
    #[serde(default, skip_serializing_if = "Stiffness::is_default")]
    pub stiffness: Stiffness,
    /// What a step must keep to count as executing (written only when one differs from its
    /// default).
    #[serde(default, skip_serializing_if = "Limits::is_default")]
    pub execution_limits: Limits,
    /// Whether each step's mode vector was chosen, among the admissible ones, to execute in the
    /// model where the stability-optimal one does not (written only when `false`).
    #[serde(default = "crate::io::yes", skip_serializing_if = "crate::io::is_true")]
    pub executable_modes: bool,
}

impl AnalysisRecord {
    /// From the contact parameters and the costs (cost weights all 1 and the default stiffnesses;
    /// set the fields for others).
    pub fn new(
        p: &ContactParams,
        min_stability: f64,
        mode_switch_cost: f64,
        relocation_cost: f64,
    ) -> AnalysisRecord {
        AnalysisRecord {
            gravity: p.gravity,
            table_friction: p.table_friction,
            finger_friction: p.finger_friction,
            max_normal_force: p.max_normal_force,
            cone_edges: p.cone_edges,
            min_stability,
            mode_switch_cost,
            relocation_cost,
            cost_weights: CostWeights::default(),
            stiffness: Stiffness::default(),
            execution_limits: Limits::default(),
            executable_modes: true,
        }
    }
}

/// One analysed instant of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// Position in the plan, from 0.
    pub index: usize,
    /// The kind of instant: the primitive whose contacts it has (a pivot's tilts are `tumble`).
    pub primitive: Primitive,
    /// The motion this instant belongs to.
    pub motion: MotionRecord,
    /// Pose before moving.
    pub pose: PoseRecord,
    /// Support.
    pub support: SupportRecord,
    /// Finger points.
    pub fingers: Vec<FingerRecord>,
    /// Chosen mode per finger (`null` when no mode vector is admissible).
    pub modes: Option<Vec<Mode>>,
    /// Commanded normal force per finger (N; `null` for position fingers).
    pub commanded_normal_forces: Option<Vec<Option<f64>>>,
    /// Stability value reached (`null` when no mode vector is admissible).
    pub stability: Option<f64>,
    /// Fingers whose mode differs from the previous step's.
    pub mode_switches: usize,
    /// The full contact scene of this instant (re-check it with `graspless modes`).
    pub scene: SceneSpec,
    /// What the compliant execution model says about executing this step (`graspless execute`
    /// recomputes it); absent in `graspless-plan/2` files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub execution: Option<ExecutionRecord>,
    /// Whether the planner or `run` chose this vector instead of the stability-optimal assignment's
    /// because that one does not execute in the execution model (written only when `true`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub modes_rechosen: bool,
}

/// The two kinds of "no plan".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopKind {
    /// Proved impossible (for the lattice and the candidates).
    Infeasible,
    /// Stopped by a limit; a larger one may find a plan.
    Budget,
}

/// The state a search got closest to the goal (by its cost-to-go bound).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClosestRecord {
    /// Resting face.
    pub face: usize,
    /// Centre-of-mass position on the table (m, world).
    pub position: [f64; 2],
    /// Yaw (deg).
    pub yaw_deg: f64,
    /// Distance (m) from the goal position.
    pub distance: f64,
    /// Least total rolling angle (deg) of tumbles still needed to reach the goal face.
    pub face_change_deg: f64,
    /// The search's lower bound of the motion cost still needed from there.
    pub cost_to_go_bound: f64,
}

/// Why a planner found no plan (present only in `no_plan` plans from `graspless plan`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoPlanRecord {
    /// `infeasible` (proved) or `budget` (a limit stopped the search).
    pub reason: StopKind,
    /// The reason in words.
    pub detail: String,
    /// The best partial progress, when the search got past the start.
    pub closest: Option<ClosestRecord>,
    /// What blocked it: the first motion no finger set can do and what limits it.
    pub diagnosis: Option<String>,
}

/// Totals of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// Motion cost + mode-switch cost + relocation cost (`null` for a `no_plan` plan).
    pub cost: Option<f64>,
    /// Number of steps.
    pub steps: usize,
    /// Total mode switches.
    pub mode_switches: usize,
    /// Number of relocations.
    pub relocations: usize,
    /// Smallest stability over the steps (`null` if some step has none).
    pub min_stability: Option<f64>,
    /// Search states expanded (0 for a scripted run).
    pub expanded: usize,
    /// LPs solved.
    pub lp_solves: usize,
    /// Wall time (s); the only field that changes from run to run.
    pub seconds: f64,
    /// Planner only: a lower bound of the optimal cost for the task's lattice and candidates (the
    /// optimum lies in `[cost_lower_bound, cost]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost_lower_bound: Option<f64>,
    /// Planner only, `no_plan` plans: why.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub no_plan: Option<NoPlanRecord>,
    /// Planner only: the step at which the time limit stopped the choice of modes to execute
    /// (from there on, steps that do not execute keep their assigned vectors untried).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes_choice_stopped_at: Option<usize>,
    /// Planner only: searches run after the first because steps did not execute (each with the
    /// failing motions' finger sets refused); absent when there was none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub execution_rounds: Option<usize>,
}

/// A plan file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// Always [`PLAN_FORMAT`].
    pub format: String,
    /// Task (or script) name.
    pub task: String,
    /// Found or not.
    pub status: PlanStatus,
    /// The object.
    pub object: PlanObject,
    /// The settings the plan was made with.
    pub analysis: AnalysisRecord,
    /// The analysed instants in order; the last is the `rest` step.
    pub steps: Vec<Step>,
    /// Totals.
    pub summary: Summary,
}

impl Plan {
    /// Record the wall time since `clock` (to the millisecond) as the plan's `summary.seconds`.
    pub fn took(&mut self, clock: std::time::Instant) {
        self.summary.seconds = crate::numeric::round_at(clock.elapsed().as_secs_f64(), -3);
    }
}

impl PoseRecord {
    /// The pose as an isometry: object frame to world.
    pub fn isometry(&self) -> nalgebra::Isometry3<f64> {
        let [w, x, y, z] = self.quaternion;
        nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::from(nalgebra::Vector3::from(self.position)),
            nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)),
        )
    }

    /// From an isometry.
    pub fn of(pose: &nalgebra::Isometry3<f64>) -> PoseRecord {
        let q = pose.rotation.quaternion();
        // One sign convention for the quaternion: w >= 0.
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        PoseRecord {
            position: clean3(&pose.translation.vector),
            quaternion: [q.w, q.i, q.j, q.k].map(|c| clean(s * c)),
        }
    }
}

impl Step {
    /// Record an analysed instant.
    pub fn record(
        index: usize,
        instant: &Instant,
        motion: MotionRecord,
        fingers: &[FingerPlacement],
        scene: SceneSpec,
        best: Option<ModeChoice>,
        mode_switches: usize,
    ) -> Step {
        let mut step = Step {
            index,
            primitive: instant.primitive,
            motion,
            pose: PoseRecord::of(&instant.pose),
            support: SupportRecord {
                kind: instant.support_kind,
                vertices: instant.support.clone(),
            },
            fingers: fingers
                .iter()
                .map(|f| FingerRecord {
                    point: clean3(&f.point),
                    normal: clean3(&f.normal),
                    world: clean3(&crate::states::to_world(&instant.pose, &f.point)),
                })
                .collect(),
            modes: None,
            commanded_normal_forces: None,
            stability: None,
            mode_switches,
            scene,
            execution: None,
            modes_rechosen: false,
        };
        step.set_choice(best);
        step
    }

    /// Set the step's mode vector, its commanded forces and its stability (`None`: no admissible
    /// vector).
    pub fn set_choice(&mut self, choice: Option<ModeChoice>) {
        (self.modes, self.commanded_normal_forces, self.stability) = match choice {
            Some(c) => (Some(c.modes), Some(c.forces), Some(c.stability)),
            None => (None, None, None),
        };
    }
}

/// What a plan's summary records besides its steps: the cost (of a found plan) and the work done.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Totals {
    /// Motion cost plus switch and relocation costs (ignored for `no_plan`).
    pub cost: f64,
    /// Search states expanded (0 for a script).
    pub expanded: usize,
    /// LPs solved.
    pub lp_solves: usize,
}

/// The steps of a plan as they are recorded: numbered in order, each with its mode switches against
/// the previous step.
#[derive(Debug, Default)]
pub struct StepList {
    steps: Vec<Step>,
    previous: Option<Vec<Mode>>,
}

impl StepList {
    /// An empty list.
    pub fn new() -> StepList {
        StepList::default()
    }

    /// Record an analysed instant's step with its chosen mode vector (`None`: no admissible mode
    /// vector), its execution record and whether the vector was re-chosen to execute; the step is
    /// numbered and its mode switches counted here.
    pub fn push(&mut self, mut step: Step, chosen: crate::execution::Chosen) {
        step.set_choice(chosen.choice);
        step.index = self.steps.len();
        step.mode_switches = mode_switches_between(self.previous.as_deref(), step.modes.as_deref());
        step.execution = Some(chosen.execution);
        step.modes_rechosen = chosen.rechosen;
        self.previous = step.modes.clone();
        self.steps.push(step);
    }

    /// Mode switches so far.
    pub fn mode_switches(&self) -> usize {
        self.steps.iter().map(|s| s.mode_switches).sum()
    }

    /// The plan of these steps; the summary's counts are taken from the steps, the cost and the
    /// work done from `totals`; its `seconds` are set with [`Plan::took`] once the plan is done.
    pub fn into_plan(
        self,
        task: &str,
        status: PlanStatus,
        object: &RigidObject,
        analysis: AnalysisRecord,
        totals: Totals,
    ) -> Plan {
        let Totals {
            cost,
            expanded,
            lp_solves,
        } = totals;
        let steps = self.steps;
        let min_stability = steps
            .iter()
            .map(|s| s.stability)
            .try_fold(f64::INFINITY, |m, z| z.map(|z| m.min(z)))
            .filter(|m| m.is_finite());
        Plan {
            format: PLAN_FORMAT.to_string(),
            task: task.to_string(),
            status,
            object: PlanObject::from(object),
            analysis,
            summary: Summary {
                cost: (status == PlanStatus::Found).then(|| crate::numeric::tidy(cost)),
                steps: steps.len(),
                mode_switches: steps.iter().map(|s| s.mode_switches).sum(),
                relocations: steps
                    .iter()
                    .filter(|s| s.primitive == Primitive::Relocate)
                    .count(),
                min_stability,
                expanded,
                lp_solves,
                seconds: 0.0,
                cost_lower_bound: None,
                no_plan: None,
                modes_choice_stopped_at: None,
                execution_rounds: None,
            },
            steps,
        }
    }
}

/// Fingers whose mode differs between two consecutive steps' vectors (0 when either has none or
/// they have different fingers).
pub fn mode_switches_between(previous: Option<&[Mode]>, next: Option<&[Mode]>) -> usize {
    match (previous, next) {
        (Some(p), Some(c)) if p.len() == c.len() => p.iter().zip(c).filter(|(a, b)| a != b).count(),
        _ => 0,
    }
}

/// Clean rounding noise from every number of a scene (see [`clean`]).
pub fn clean_scene(mut s: SceneSpec) -> SceneSpec {
    let t3 = |v: &mut [f64; 3]| v.iter_mut().for_each(|x| *x = clean(*x));
    t3(&mut s.gravity);
    s.object.mass = clean(s.object.mass);
    s.object.inertia.iter_mut().for_each(t3);
    for e in &mut s.environment {
        t3(&mut e.point);
        t3(&mut e.normal);
        if let Some(v) = e.velocity.as_mut() {
            t3(v);
        }
    }
    for f in &mut s.fingers {
        t3(&mut f.point);
        t3(&mut f.normal);
    }
    s
}
