//! Regression tests of the planner: every task in `plans/` is planned and compared with its expected
//! plan beside it (`plans/NAME.plan.json`): the discrete skeleton (primitives, supports, fingers,
//! modes, counts) exactly, numbers within tolerance; every plan found is also verified.
//!
//! Regenerate the expected plans with `GRASPLESS_BLESS=1 cargo test --release --test plans`.

mod common;

use std::path::{Path, PathBuf};

use graspless::plan::{Plan, PlanStatus};
use graspless::planner::{Lattice, StopReason, Task, plan};
use graspless::verify::{compare_plans, reaches_goal, verify_plan, verify_with_task};

fn tasks() -> Vec<PathBuf> {
    common::project_files("plans", Some("toml"))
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
        failures.extend(
            compare_plans(&got, &want)
                .into_iter()
                .map(|m| format!("{name}: {m}")),
        );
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
