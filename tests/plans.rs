//! Regression tests of the planner: every task in `plans/` is planned and compared with its expected
//! plan beside it (`plans/NAME.plan.json`): the discrete skeleton (primitives, supports, fingers,
//! modes, counts) exactly, numbers within tolerance; every plan found is also verified.
//!
//! Regenerate the expected plans with `GRASPLESS_BLESS=1 cargo test --release --test plans`.

mod common;

use std::path::{Path, PathBuf};

use graspless::plan::{Plan, PlanStatus};
use graspless::planner::{Lattice, StopReason, Task, plan};
use graspless::verify::{verify_plan, verify_with_task};

fn tasks() -> Vec<PathBuf> {
    common::project_files("plans", Some("toml"))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

fn compare(name: &str, got: &Plan, want: &Plan) -> Vec<String> {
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
    d.into_iter().map(|m| format!("{name}: {m}")).collect()
}

/// Independent of the golden file: a found plan ends at rest on the goal face, within the position
/// and yaw tolerances.
fn reaches_goal(task: &Task, p: &Plan) -> Result<(), String> {
    let last = p.steps.last().ok_or("no steps")?;
    let g = &task.goal;
    let mut want = task.object.hull.faces[g.face].support.clone();
    let mut got = last.support.vertices.clone();
    want.sort();
    got.sort();
    if got != want || last.primitive != graspless::states::Primitive::Rest {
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
        let rz = r * graspless::states::face_down_rotation(&task.object.hull.faces[g.face].normal)
            .inverse();
        let xa = rz * nalgebra::Vector3::x();
        let err = graspless::planner::wrap(xa.y.atan2(xa.x) - yaw).abs();
        if err > tol + 1e-9 {
            return Err(format!("ends {:.3} deg off the goal yaw", err.to_degrees()));
        }
    }
    Ok(())
}

#[test]
fn every_task_matches_its_expected_plan() {
    let bless = std::env::var_os("GRASPLESS_BLESS").is_some();
    let mut failures = Vec::new();
    let mut found = 0;
    for path in tasks() {
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        let task = Task::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let (got, _) = plan(&task, &mut |_| {}).unwrap();
        if got.status == PlanStatus::Found {
            found += 1;
            let problems = verify_with_task(&got, &task);
            assert!(problems.is_empty(), "{name}: verify --task: {problems:?}");
            if let Err(e) = reaches_goal(&task, &got) {
                panic!("{name}: the plan misses the goal: {e}");
            }
            // Independent lower bound: the finger-free lattice optimum, and the stated bound.
            let cost = got.summary.cost.expect("a found plan has a cost");
            if let Some(opt) = Lattice::new(&task).optimum(200_000) {
                assert!(
                    cost >= opt - 1e-9,
                    "{name}: cost {cost} below the lattice optimum {opt}"
                );
                let lb = got.summary.cost_lower_bound.expect("a lower bound");
                assert!(
                    lb <= cost + 1e-9,
                    "{name}: bound {lb} above the cost {cost}"
                );
            }
        } else if name.starts_with("impossible") || name == "too_weak" {
            let why = got.summary.no_plan.as_ref().expect("a no_plan record");
            assert_eq!(
                why.reason,
                graspless::plan::StopKind::Infeasible,
                "{name}: {}",
                why.detail
            );
        }
        let expected = path.with_extension("plan.json");
        if bless {
            std::fs::write(
                &expected,
                serde_json::to_string_pretty(&got).unwrap() + "\n",
            )
            .unwrap();
            continue;
        }
        let text = std::fs::read_to_string(&expected).unwrap_or_else(|_| {
            panic!(
                "{name}: no expected plan {}; run with GRASPLESS_BLESS=1",
                expected.display()
            )
        });
        let want: Plan = serde_json::from_str(&text).unwrap();
        if want.status == PlanStatus::Found
            && let Err(e) = reaches_goal(&task, &want)
        {
            panic!("{name}: the expected plan misses the goal: {e}");
        }
        assert!(
            verify_with_task(&want, &task).is_empty() || want.status == PlanStatus::NoPlan,
            "{name}: the expected plan does not verify with its task"
        );
        failures.extend(compare(&name, &got, &want));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(found >= 18, "only {found} tasks found a plan");
}

#[test]
fn raising_the_switch_cost_gives_fewer_switches() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("plans");
    let free = plan(
        &Task::load(&dir.join("switches_free.toml")).unwrap(),
        &mut |_| {},
    )
    .unwrap()
    .0;
    let costly = plan(
        &Task::load(&dir.join("switches_costly.toml")).unwrap(),
        &mut |_| {},
    )
    .unwrap()
    .0;
    assert!(
        costly.summary.mode_switches < free.summary.mode_switches,
        "{} vs {}",
        costly.summary.mode_switches,
        free.summary.mode_switches
    );
}

#[test]
fn impossible_task_reports_why() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("plans");
    let task = Task::load(&dir.join("impossible.toml")).unwrap();
    let (p, result) = plan(&task, &mut |_| {}).unwrap();
    assert_eq!(p.status, PlanStatus::NoPlan);
    assert!(p.steps.is_empty());
    let stop = result.stop.unwrap();
    assert!(matches!(stop, StopReason::Infeasible(_)), "{stop}");
    assert!(stop.to_string().contains("tumble"));
    let why = p.summary.no_plan.expect("a no_plan record");
    assert_eq!(why.reason, graspless::plan::StopKind::Infeasible);
    assert_eq!(p.summary.cost, None);
}

#[test]
fn verify_catches_tampering() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("plans");
    let text = std::fs::read_to_string(dir.join("tumble.plan.json")).unwrap();
    let good: Plan = serde_json::from_str(&text).unwrap();
    assert!(verify_plan(&good).is_empty());
    let mut moved = good.clone();
    moved.steps[1].pose.position[0] += 0.01;
    assert!(!verify_plan(&moved).is_empty(), "a moved sticking contact");
    let mut stab = good.clone();
    stab.steps[0].stability = stab.steps[0].stability.map(|z| z + 0.5);
    assert!(!verify_plan(&stab).is_empty(), "a wrong stability");
    let mut count = good.clone();
    count.summary.mode_switches += 1;
    assert!(!verify_plan(&count).is_empty(), "a wrong summary");
    let mut below = good;
    below.steps[2].pose.position[2] -= 0.2;
    assert!(!verify_plan(&below).is_empty(), "below the table");
}
