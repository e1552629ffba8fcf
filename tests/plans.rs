//! Regression tests of the planner: every task in `plans/` is planned and compared with its expected
//! plan beside it (`plans/NAME.plan.json`): the discrete skeleton (primitives, supports, fingers,
//! modes, counts) exactly, numbers within tolerance; every plan found is also verified.
//!
//! Regenerate the expected plans with `GRASPLESS_BLESS=1 cargo test --release --test plans`.

mod common;

use std::path::{Path, PathBuf};

use graspless::plan::{Plan, PlanStatus};
use graspless::planner::{Task, plan, verify_plan};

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
        for (a, b) in fa.iter().zip(&fb) {
            match (a, b) {
                (Some(a), Some(b)) if close(*a, *b, 1e-3) => {}
                (None, None) => {}
                _ => d.push(format!("step {i}: forces {fa:?} vs {fb:?}")),
            }
        }
    }
    let (g, w) = (&got.summary, &want.summary);
    if !close(g.cost, w.cost, 1e-6)
        || g.mode_switches != w.mode_switches
        || g.relocations != w.relocations
        || g.steps != w.steps
    {
        d.push(format!("summary {g:?} vs {w:?}"));
    }
    d.into_iter().map(|m| format!("{name}: {m}")).collect()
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
            let problems = verify_plan(&got);
            assert!(problems.is_empty(), "{name}: verify: {problems:?}");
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
        assert!(
            verify_plan(&want).is_empty() || want.status == PlanStatus::NoPlan,
            "{name}: the expected plan does not verify"
        );
        failures.extend(compare(&name, &got, &want));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(found >= 7, "only {found} tasks found a plan");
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
    assert!(result.gave_up.is_some());
    assert!(result.stats.expanded > 0);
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

/// The plan does not depend on the number of threads checking edges.
#[test]
fn plans_do_not_depend_on_the_thread_count() {
    use graspless::planner::{Search, build_plan};
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("plans");
    let task = Task::load(&dir.join("pivot_walk.toml")).unwrap();
    let one = Search::new(&task).with_threads(1).run(&mut |_| {}).unwrap();
    let four = Search::new(&task).with_threads(4).run(&mut |_| {}).unwrap();
    let (mut a, mut b) = (
        build_plan(&task, &one, 0.0).unwrap(),
        build_plan(&task, &four, 0.0).unwrap(),
    );
    assert_eq!(one.stats, four.stats);
    a.summary.seconds = 0.0;
    b.summary.seconds = 0.0;
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
}
