//! Regression comparison of plans: a re-planned task against its expected plan file, with the
//! tolerances `graspless check` and the project's own regression test use, and an independent check
//! that a found plan ends where its task says.
//!
//! The discrete skeleton (step count, primitives, supports, fingers, modes, switches) must match
//! exactly; poses and finger points within a relative 1e-6, stabilities 1e-4, commanded forces 1e-3,
//! the cost 1e-6. Search statistics (expansions, LP counts, seconds) are not compared.

use crate::plan::Plan;
use crate::planner::{Task, wrap};
use crate::states::{Primitive, face_down_rotation};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

/// Every difference of `got` from `want` beyond the tolerances, one line each (empty: the same
/// plan).
pub fn compare_plans(got: &Plan, want: &Plan) -> Vec<String> {
    let mut d = Vec::new();
    if got.status != want.status {
        d.push(format!("status {:?} vs {:?}", got.status, want.status));
    }
    if got.steps.len() != want.steps.len() {
        d.push(format!("{} steps vs {}", got.steps.len(), want.steps.len()));
        return d;
    }
    for (g, w) in got.steps.iter().zip(&want.steps) {
        let i = g.index;
        if g.primitive != w.primitive
            || g.support != w.support
            || g.modes != w.modes
            || g.mode_switches != w.mode_switches
        {
            d.push(format!(
                "step {i}: skeleton {:?} {:?} {:?} vs {:?} {:?} {:?}",
                g.primitive, g.support.vertices, g.modes, w.primitive, w.support.vertices, w.modes
            ));
        }
        if g.fingers.len() != w.fingers.len() {
            d.push(format!(
                "step {i}: {} fingers vs {}",
                g.fingers.len(),
                w.fingers.len()
            ));
        }
        let q = |a: &[f64; 4], b: &[f64; 4]| {
            let same = a.iter().zip(b).all(|(x, y)| close(*x, *y, 1e-6));
            let negated = a.iter().zip(b).all(|(x, y)| close(*x, -*y, 1e-6));
            same || negated
        };
        if !q(&g.pose.quaternion, &w.pose.quaternion) {
            d.push(format!(
                "step {i}: orientation {:?} vs {:?}",
                g.pose.quaternion, w.pose.quaternion
            ));
        }
        if g.pose
            .position
            .iter()
            .zip(&w.pose.position)
            .any(|(x, y)| !close(*x, *y, 1e-6))
        {
            d.push(format!(
                "step {i}: position {:?} vs {:?}",
                g.pose.position, w.pose.position
            ));
        }
        match (g.stability, w.stability) {
            (Some(a), Some(b)) if close(a, b, 1e-4) => {}
            (None, None) => {}
            (a, b) => d.push(format!("step {i}: stability {a:?} vs {b:?}")),
        }
        let (fa, fb) = (
            g.commanded_normal_forces.clone().unwrap_or_default(),
            w.commanded_normal_forces.clone().unwrap_or_default(),
        );
        if fa.len() != fb.len() {
            d.push(format!("step {i}: {} forces vs {}", fa.len(), fb.len()));
        }
        for (a, b) in g.fingers.iter().zip(&w.fingers) {
            if a.point
                .iter()
                .zip(&b.point)
                .any(|(x, y)| !close(*x, *y, 1e-6))
            {
                d.push(format!(
                    "step {i}: finger at {:?} vs {:?}",
                    a.point, b.point
                ));
            }
        }
        for (a, b) in fa.iter().zip(&fb) {
            match (a, b) {
                (Some(a), Some(b)) if close(*a, *b, 1e-3) => {}
                (None, None) => {}
                _ => d.push(format!("step {i}: forces {fa:?} vs {fb:?}")),
            }
        }
    }
    let (g, w) = (&got.summary, &want.summary);
    let same_cost = match (g.cost, w.cost) {
        (Some(a), Some(b)) => close(a, b, 1e-6),
        (a, b) => a.is_none() && b.is_none(),
    };
    if !same_cost
        || g.mode_switches != w.mode_switches
        || g.relocations != w.relocations
        || g.steps != w.steps
    {
        d.push(format!("summary {g:?} vs {w:?}"));
    }
    d
}

/// Independent of the golden file: a found plan ends at rest on the goal face, within the position
/// and yaw tolerances.
pub fn reaches_goal(task: &Task, p: &Plan) -> Result<(), String> {
    let last = p.steps.last().ok_or("no steps")?;
    let g = &task.goal;
    let mut want = task.object.hull.faces[g.face].support.clone();
    let mut got = last.support.vertices.clone();
    want.sort();
    got.sort();
    if got != want || last.primitive != Primitive::Rest {
        return Err(format!(
            "ends on support {got:?} ({:?}), goal face {:?}",
            last.primitive, want
        ));
    }
    let [x, y, _] = last.pose.position;
    let d = ((x - g.position[0]).powi(2) + (y - g.position[1]).powi(2)).sqrt();
    if d > g.tolerance + 1e-9 {
        return Err(format!("ends {d:.4} m from the goal"));
    }
    if let Some((yaw, tol)) = g.yaw {
        let [w, qx, qy, qz] = last.pose.quaternion;
        let r = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, qx, qy, qz));
        let rz = r * face_down_rotation(&task.object.hull.faces[g.face].normal).inverse();
        let xa = rz * nalgebra::Vector3::x();
        let err = wrap(xa.y.atan2(xa.x) - yaw).abs();
        if err > tol + 1e-9 {
            return Err(format!("ends {:.3} deg off the goal yaw", err.to_degrees()));
        }
    }
    Ok(())
}

/// What re-planning a task with an expected plan found.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The new plan equals the expected one within the tolerances, and checks out.
    Same,
    /// It differs, or a found plan does not verify against its task or misses its goal.
    Regressed,
    /// There is no expected plan yet.
    New,
}

/// A re-planned task against its expected plan: the verdict and every problem, one line each.
pub fn check_against(task: &Task, got: &Plan, expected: Option<&Plan>) -> (Verdict, Vec<String>) {
    let mut problems = Vec::new();
    if got.status == crate::plan::PlanStatus::Found {
        problems.extend(
            crate::verify::verify_with_task(got, task)
                .into_iter()
                .map(|p| format!("the new plan does not verify: {p}")),
        );
        if let Err(e) = reaches_goal(task, got) {
            problems.push(format!("the new plan misses the goal: {e}"));
        }
    }
    let Some(want) = expected else {
        let verdict = if problems.is_empty() {
            Verdict::New
        } else {
            Verdict::Regressed
        };
        return (verdict, problems);
    };
    problems.extend(compare_plans(got, want));
    let verdict = if problems.is_empty() {
        Verdict::Same
    } else {
        Verdict::Regressed
    };
    (verdict, problems)
}
