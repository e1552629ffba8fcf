//! A plan against the task it claims to solve: the object, the settings, the start and the goal.

use nalgebra::Vector3;

use super::compare::*;
use super::{Problem, Problems, Verification, verification};
use crate::numeric::readable;
use crate::plan::{MotionParams, Plan, Step};
use crate::planner::{Task, wrap};
use crate::states::face_rest_yaw;

/// [`verify_plan`](super::verify_plan) plus the task's start and goal, one line each:
/// [`task_problems`] as text.
pub fn verify_with_task(plan: &Plan, task: &Task) -> Vec<String> {
    task_problems(plan, task)
        .iter()
        .map(Problem::to_string)
        .collect()
}

/// [`plan_problems`] plus the task's: [`task_verification`]'s problems.
pub fn task_problems(plan: &Plan, task: &Task) -> Vec<Problem> {
    task_verification(plan, task).problems
}

/// [`verification`] plus the task's start and goal: the first step rests on the start face at the
/// start position and yaw, the last on the goal face within the goal's tolerances; the plan's
/// object and settings are the task's.
pub fn task_verification(plan: &Plan, task: &Task) -> Verification {
    let mut v = verification(plan);
    let mut p = Problems(std::mem::take(&mut v.problems));
    check_task(plan, task, &mut p);
    v.problems = p.0;
    v
}

fn check_task(plan: &Plan, task: &Task, p: &mut Problems) {
    let (Some(first), Some(last)) = (plan.steps.first(), plan.steps.last()) else {
        return;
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
    let stiffness = a
        .stiffness
        .named()
        .into_iter()
        .zip(task.stiffness.named())
        .map(|((name, got), (_, want))| (name, got, want));
    for (name, got, want) in settings {
        if !close(got, want) {
            p.plan(format!("analysis.{name} is {got}, the task says {want}"));
        }
    }
    for (name, got, want) in stiffness {
        if !close_at(got, want, 0.0) {
            p.plan(format!(
                "analysis.stiffness.{name} is {got} N/m, the task says {want}"
            ));
        }
    }
    // The planner analyses every tumble and pivot tilt at the task's sub-steps and every roll at
    // most a quarter turn / tumble_substeps apart.
    let step = crate::planner::roll_step(task.substeps);
    for s in plan.steps.iter().filter(|s| s.motion.instant == 0) {
        let (what, substeps, needed) = match &s.motion.params {
            MotionParams::Tumble { substeps, .. } | MotionParams::Pivot { substeps, .. } => {
                (s.motion.params.name(), *substeps, task.substeps)
            }
            MotionParams::Roll {
                total_deg,
                substeps,
                ..
            } => (
                "roll",
                *substeps,
                crate::planner::roll_substeps(total_deg.to_radians(), step),
            ),
            _ => continue,
        };
        if substeps < needed {
            p.step(
                s.index,
                format!(
                    "motion {}: a {what} analysed at {substeps} sub-steps, the task's \
                     tumble_substeps = {} needs {needed}",
                    s.motion.index, task.substeps
                ),
            );
        }
    }
    if a.executable_modes != task.executable_modes {
        p.plan(format!(
            "analysis.executable_modes is {}, the task says {}",
            a.executable_modes, task.executable_modes
        ));
    }
    for ((name, got, ..), (_, want, ..)) in a
        .execution_limits
        .named()
        .into_iter()
        .zip(task.limits.named())
    {
        if got != want {
            p.plan(format!(
                "analysis.execution_limits.{name} is {}, the task says {}",
                readable(got),
                readable(want)
            ));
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
}
