//! Regression comparison of plans: a re-planned task against its expected plan file, with the
//! tolerances `graspless check` and the project's own regression test use, and an independent check
//! that a found plan ends where its task says.
//!
//! The discrete skeleton (step count, primitives, supports, fingers, modes, switches, the execution
//! model's verdict per step) must match exactly; poses and finger points within a relative 1e-6, stabilities 1e-4, commanded forces 1e-3,
//! the cost 1e-6. Search statistics (expansions, LP counts, seconds) are not compared.

use crate::plan::Plan;
use crate::planner::{Task, wrap};
use crate::states::{Primitive, face_down_rotation};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

/// Every difference of `got` (the new plan) from `want` (the expected one) beyond the tolerances,
/// one line each, the new value first: `step 3: position [..] vs [..]`, `summary.cost 1.9 vs 2.0`
/// (empty: the same plan). Relative tolerances: `|a - b| <= tol (1 + max(|a|, |b|))`.
pub fn compare_plans(got: &Plan, want: &Plan) -> Vec<String> {
    let mut d = Vec::new();
    let name = |s: &crate::plan::PlanStatus| {
        serde_json::to_value(s)
            .map_or_else(|_| format!("{s:?}"), |v| v.to_string().replace('"', ""))
    };
    if got.task != want.task {
        d.push(format!("task {:?} vs {:?}", got.task, want.task));
    }
    if got.status != want.status {
        d.push(format!(
            "status {} vs {}",
            name(&got.status),
            name(&want.status)
        ));
    }
    if got.steps.len() != want.steps.len() {
        d.push(format!("{} steps vs {}", got.steps.len(), want.steps.len()));
        return d;
    }
    let modes = |m: &Option<Vec<crate::modes::Mode>>| {
        m.as_deref()
            .map_or("none".to_string(), crate::modes::mode_string)
    };
    let forces = |f: &[Option<f64>]| {
        f.iter()
            .map(|x| x.map_or("-".to_string(), |v| format!("{v:.6}")))
            .collect::<Vec<_>>()
            .join(" ")
    };
    for (g, w) in got.steps.iter().zip(&want.steps) {
        let i = g.index;
        let mut step = |what: String| d.push(format!("step {i}: {what}"));
        if g.primitive != w.primitive {
            step(format!(
                "primitive {} vs {}",
                g.primitive.name(),
                w.primitive.name()
            ));
        }
        if g.support != w.support {
            step(format!(
                "support {:?} {:?} vs {:?} {:?}",
                g.support.kind, g.support.vertices, w.support.kind, w.support.vertices
            ));
        }
        if g.modes != w.modes {
            step(format!("modes {} vs {}", modes(&g.modes), modes(&w.modes)));
        }
        if g.mode_switches != w.mode_switches {
            step(format!(
                "mode_switches {} vs {}",
                g.mode_switches, w.mode_switches
            ));
        }
        if g.fingers.len() != w.fingers.len() {
            step(format!(
                "{} fingers vs {}",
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
            step(format!(
                "orientation {:?} vs {:?}",
                g.pose.quaternion, w.pose.quaternion
            ));
        }
        if g.pose
            .position
            .iter()
            .zip(&w.pose.position)
            .any(|(x, y)| !close(*x, *y, 1e-6))
        {
            step(format!(
                "position {:?} vs {:?}",
                g.pose.position, w.pose.position
            ));
        }
        match (g.stability, w.stability) {
            (Some(a), Some(b)) if close(a, b, 1e-4) => {}
            (None, None) => {}
            (a, b) => step(format!(
                "stability {} vs {}",
                super::value_or_none(a),
                super::value_or_none(b)
            )),
        }
        for (k, (a, b)) in g.fingers.iter().zip(&w.fingers).enumerate() {
            if a.point
                .iter()
                .zip(&b.point)
                .any(|(x, y)| !close(*x, *y, 1e-6))
            {
                step(format!("finger {k} at {:?} vs {:?}", a.point, b.point));
            }
        }
        let (fa, fb) = (
            g.commanded_normal_forces.clone().unwrap_or_default(),
            w.commanded_normal_forces.clone().unwrap_or_default(),
        );
        let forces_differ = fa.len() != fb.len()
            || fa.iter().zip(&fb).any(|(a, b)| match (a, b) {
                (Some(a), Some(b)) => !close(*a, *b, 1e-3),
                (None, None) => false,
                _ => true,
            });
        if forces_differ {
            step(format!(
                "commanded forces {} vs {}",
                forces(&fa),
                forces(&fb)
            ));
        }
        let verdict =
            |s: &crate::plan::Step| crate::plan::ExecutionRecord::verdict(s.execution.as_ref());
        if verdict(g) != verdict(w) {
            step(format!("executes {} vs {}", verdict(g), verdict(w)));
        }
    }
    let (g, w) = (&got.summary, &want.summary);
    let cost = |c: Option<f64>| c.map_or("null".to_string(), |c| c.to_string());
    let same_cost = match (g.cost, w.cost) {
        (Some(a), Some(b)) => close(a, b, 1e-6),
        (a, b) => a.is_none() && b.is_none(),
    };
    if !same_cost {
        d.push(format!("summary.cost {} vs {}", cost(g.cost), cost(w.cost)));
    }
    for (field, a, b) in [
        ("mode_switches", g.mode_switches, w.mode_switches),
        ("relocations", g.relocations, w.relocations),
        ("steps", g.steps, w.steps),
    ] {
        if a != b {
            d.push(format!("summary.{field} {a} vs {b}"));
        }
    }
    // A no-plan's reason and its words; the diagnosis is not compared (it shares the search's
    // deadline, so which sets it reaches can vary).
    match (&g.no_plan, &w.no_plan) {
        (Some(a), Some(b)) => {
            if a.reason != b.reason {
                d.push(format!(
                    "summary.no_plan.reason {:?} vs {:?}",
                    a.reason, b.reason
                ));
            }
            if a.detail != b.detail {
                d.push(format!(
                    "summary.no_plan.detail {:?} vs {:?}",
                    a.detail, b.detail
                ));
            }
        }
        (None, None) => {}
        (a, b) => d.push(format!(
            "summary.no_plan {} vs {}",
            if a.is_some() { "present" } else { "absent" },
            if b.is_some() { "present" } else { "absent" }
        )),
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
