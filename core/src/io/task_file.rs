//! Task files (TOML) for `graspless plan`. Paths are relative to the task file.

use serde::{Deserialize, Serialize};

use super::script_file::{EnvironmentSection, ObjectSection};

fn default_count() -> usize {
    2
}
fn default_tolerance() -> f64 {
    0.05
}
fn default_yaw_tolerance() -> f64 {
    1.0
}
fn default_primitives() -> Vec<String> {
    ["slide", "rotate", "tumble", "pivot"]
        .map(String::from)
        .to_vec()
}
fn default_slide_step() -> f64 {
    0.25
}
fn default_yaw_step() -> f64 {
    15.0
}
fn default_substeps() -> usize {
    6
}
fn default_tilt() -> f64 {
    20.0
}
fn default_pivot_angle() -> f64 {
    30.0
}
fn default_min_stability() -> f64 {
    0.1
}
fn default_switch_cost() -> f64 {
    1.0
}
fn default_relocation_cost() -> f64 {
    2.0
}
fn default_max_expansions() -> usize {
    20_000
}
fn default_max_set_checks() -> u64 {
    200_000
}
fn default_time_limit() -> f64 {
    60.0
}

/// Fingers of a task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskFingers {
    /// Number of fingers.
    #[serde(default = "default_count")]
    pub count: usize,
    /// Finger-object friction coefficient.
    pub friction: f64,
    /// Normal-force limit (N).
    pub max_normal_force: f64,
    /// Grid density of generated candidate points per face (see `states::finger_candidates`;
    /// 1 when neither `grid` nor `candidates` is given).
    #[serde(default)]
    pub grid: Option<usize>,
    /// Explicit candidate points (model frame), snapped to the nearest face; replaces the grid.
    #[serde(default)]
    pub candidates: Option<Vec<[f64; 3]>>,
}

/// A placement of the task (start or goal).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskPlacement {
    /// Resting face by index ...
    #[serde(default)]
    pub face: Option<usize>,
    /// ... or by its outward normal (model frame), pointing down.
    #[serde(default)]
    pub down: Option<[f64; 3]>,
    /// Centre-of-mass position on the table `[x, y]` (m).
    pub position: [f64; 2],
    /// Yaw (deg); for the goal, optional (any yaw when absent).
    #[serde(default)]
    pub yaw_deg: Option<f64>,
    /// Goal only: accepted distance (m) from `position`.
    #[serde(default = "default_tolerance")]
    pub position_tolerance: f64,
    /// Goal only: accepted yaw error (deg) when `yaw_deg` is given.
    #[serde(default = "default_yaw_tolerance")]
    pub yaw_tolerance_deg: f64,
}

/// Search settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSection {
    /// Allowed primitives among `slide`, `rotate`, `tumble`, `pivot`, `relocate` (relocation is always
    /// allowed when `relocation_cost` is finite; listing it is accepted).
    #[serde(default = "default_primitives")]
    pub primitives: Vec<String>,
    /// Slide step (m) along the 8 lattice directions.
    #[serde(default = "default_slide_step")]
    pub slide_step: f64,
    /// Rotation step (deg).
    #[serde(default = "default_yaw_step")]
    pub yaw_step_deg: f64,
    /// Sub-steps of a tumble and of a pivot tilt.
    #[serde(default = "default_substeps")]
    pub tumble_substeps: usize,
    /// Tilt of the pivot stance (deg).
    #[serde(default = "default_tilt")]
    pub pivot_tilt_deg: f64,
    /// Rotation of one pivot (deg).
    #[serde(default = "default_pivot_angle")]
    pub pivot_angle_deg: f64,
    /// Stability every analysed instant must reach (and exceed 0).
    #[serde(default = "default_min_stability")]
    pub min_stability: f64,
    /// Cost per finger whose mode changes.
    #[serde(default = "default_switch_cost")]
    pub mode_switch_cost: f64,
    /// Cost per relocation.
    #[serde(default = "default_relocation_cost")]
    pub relocation_cost: f64,
    /// Search limit: states expanded before giving up with "no plan".
    #[serde(default = "default_max_expansions")]
    pub max_expansions: usize,
    /// Work limit: (motion, finger set) pairs the placement module may decide.
    #[serde(default = "default_max_set_checks")]
    pub max_set_checks: u64,
    /// Time limit (s) of the search; when it is hit the result depends on the machine's speed.
    #[serde(default = "default_time_limit")]
    pub time_limit_s: f64,
    /// Per-primitive weights of the motion cost (all 1 by default).
    #[serde(default)]
    pub cost_weights: crate::states::CostWeights,
    /// Choose, at each step whose stability-optimal mode vector does not execute in the
    /// execution model, an admissible one that does (on by default).
    #[serde(default = "crate::io::yes")]
    pub executable_modes: bool,
    /// With `executable_modes`: searches run after the first while steps do not execute, each
    /// refusing those motions' finger sets (0 turns the re-search off; at most
    /// [`crate::planner::MAX_EXECUTION_ROUNDS`]).
    #[serde(default = "default_execution_rounds")]
    pub execution_rounds: usize,
}

fn default_execution_rounds() -> usize {
    crate::planner::DEFAULT_EXECUTION_ROUNDS
}

impl Default for PlannerSection {
    fn default() -> Self {
        PlannerSection {
            primitives: default_primitives(),
            slide_step: default_slide_step(),
            yaw_step_deg: default_yaw_step(),
            tumble_substeps: default_substeps(),
            pivot_tilt_deg: default_tilt(),
            pivot_angle_deg: default_pivot_angle(),
            min_stability: default_min_stability(),
            mode_switch_cost: default_switch_cost(),
            relocation_cost: default_relocation_cost(),
            max_expansions: default_max_expansions(),
            max_set_checks: default_max_set_checks(),
            time_limit_s: default_time_limit(),
            cost_weights: Default::default(),
            executable_modes: true,
            execution_rounds: default_execution_rounds(),
        }
    }
}

/// A task file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// Task name (written into the plan).
    pub name: String,
    /// The object.
    pub object: ObjectSection,
    /// Table and gravity.
    pub environment: EnvironmentSection,
    /// Fingers.
    pub fingers: TaskFingers,
    /// Start placement.
    pub start: TaskPlacement,
    /// Goal placement.
    pub goal: TaskPlacement,
    /// Search settings.
    #[serde(default)]
    pub planner: PlannerSection,
    /// The execution model's contact stiffnesses (N/m), any subset; the rest default.
    #[serde(default)]
    pub execution: crate::execution::Stiffness,
    /// What a step must keep to count as executing, any subset; the rest default.
    #[serde(default)]
    pub execution_limits: crate::execution::Limits,
}
