//! The search itself: the stated guarantee against the exhaustive reference planner, completeness,
//! A* against Dijkstra on the same graph, determinism across thread counts, and limits.

mod common;

use std::path::Path;

use graspless::io::{TaskSpec, parse, read_text};
use graspless::plan::PlanStatus;
use graspless::planner::{
    Alternatives, Budget, Search, StopReason, Task, build_plan, plan, plan_exhaustive,
    plan_switches,
};

fn task(name: &str, edit: impl Fn(&mut TaskSpec)) -> Task {
    common::plans_task(name, edit)
}

/// The plan of `t` and its search result, asserting that a plan is found and verifies against the
/// task.
fn planned_and_verified(t: &Task) -> (graspless::plan::Plan, graspless::planner::SearchResult) {
    let (p, r) = plan(t, &mut |_| {}).unwrap();
    assert_eq!(p.status, PlanStatus::Found, "{:?}", p.summary.no_plan);
    let problems = graspless::verify::verify_with_task(&p, t);
    assert!(problems.is_empty(), "{problems:?}");
    (p, r)
}

/// Small instances: the regression tasks with hand-picked candidates and generated-grid variants
/// small enough for the reference planner.
fn small_tasks() -> Vec<Task> {
    let keep = |_: &mut TaskSpec| {};
    vec![
        task("slide", keep),
        task("tumble", keep),
        task("yaw_change", keep),
        task("switches_costly", keep),
        task("switches_free", keep),
        task("relocate", keep),
        task("tumble_then_slide", keep),
        task("tumble", |s| {
            s.fingers.candidates = None;
            s.fingers.grid = Some(1);
            s.fingers.max_normal_force = 25.0;
            s.planner.min_stability = 0.05;
        }),
        task("tumble", |s| {
            s.fingers.candidates = None;
            s.fingers.grid = Some(1);
            s.fingers.count = 3;
            s.fingers.max_normal_force = 25.0;
            s.planner.mode_switch_cost = 5.0;
        }),
        task("flat_box_slide_tumble", |s| {
            s.fingers.grid = Some(1);
            s.fingers.max_normal_force = 25.0;
            s.goal.position = [0.25, -0.075];
        }),
        task("wedge_flip", |s| {
            s.fingers.grid = Some(1);
            s.fingers.max_normal_force = 25.0;
        }),
        task("tall_box_end_over_end", |s| {
            s.fingers.grid = Some(1);
            s.fingers.max_normal_force = 60.0;
        }),
        // Only tumbles turn the object: the yaw-route bound without rotations.
        task("tumble", |s| {
            s.planner.primitives = vec!["tumble".into(), "slide".into()];
            s.goal.yaw_deg = Some(0.0);
        }),
        task("pivot_walk", |s| s.planner.mode_switch_cost = 0.3),
        task("switches_free", |s| s.planner.mode_switch_cost = 0.2),
        task("hex_prism_rotate", |s| {
            s.fingers.grid = Some(1);
            s.planner.slide_step = 0.15;
            s.goal.position = [0.15, 0.0];
        }),
    ]
}

/// The optimal cost lies in `[lower_bound, cost]`, the gap is at most the plan's switch cost, and a
/// plan is found whenever the exhaustive planner finds one.
#[test]
fn cost_within_the_stated_bound_of_the_exhaustive_optimum() {
    let (mut equal, mut compared) = (0, 0);
    let tasks = small_tasks();
    for t in &tasks {
        let exact = plan_exhaustive(t, 50_000, 120.0).unwrap();
        let (p, r) = plan(t, &mut |_| {}).unwrap();
        let Some(best) = exact.path else {
            eprintln!(
                "{}: exhaustive gave up: {:?} {:?} {:?}",
                t.name, exact.stop, exact.stats.expanded, p.summary
            );
            assert!(exact.stop.is_some());
            continue;
        };
        assert_eq!(
            p.status,
            PlanStatus::Found,
            "{}: exhaustive found a plan",
            t.name
        );
        compared += 1;
        let path = &r.found.as_ref().unwrap().path;
        let lb = r.lower_bound.unwrap();
        let opt = best.cost;
        assert!(
            lb <= opt + 1e-9,
            "{}: lower bound {lb} above the optimum {opt}",
            t.name
        );
        assert!(
            opt <= path.cost + 1e-9,
            "{}: cost {} below the optimum {opt}",
            t.name,
            path.cost
        );
        assert!(
            path.cost - opt <= t.mode_switch_cost * path.switches as f64 + 1e-9,
            "{}: gap {} beyond the switch cost",
            t.name,
            path.cost - opt
        );
        // The plan's own books: cost = motion + relocation + switches, switches recounted.
        assert_eq!(plan_switches(&path.motions), path.switches, "{}", t.name);
        let motion: f64 = path
            .motions
            .iter()
            .map(|m| m.motion_cost + m.extra_cost)
            .sum();
        assert!((motion + t.mode_switch_cost * path.switches as f64 - path.cost).abs() < 1e-9);
        // The plan written: the path's cost plus the switches its execution choice adds
        // (`executable_modes`), never below the optimum.
        let written = p.summary.cost.unwrap();
        assert!(written >= opt - 1e-9, "{}: {written} below {opt}", t.name);
        assert!(
            (best.cost - written).abs() < 1e-6
                || path.switches > 0
                || p.summary.mode_switches != path.switches,
            "{}",
            t.name
        );
        eprintln!(
            "{}: exhaustive {opt} [{}] new {} (lb {lb}, switches {}) expanded {} vs {}",
            t.name, best.switches, path.cost, path.switches, r.stats.expanded, exact.stats.expanded
        );
        if (path.cost - opt).abs() < 1e-9 {
            equal += 1;
        }
    }
    // On these instances the plans are in fact optimal (the DP finds switch-free assignments).
    assert!(
        compared >= 10 && equal == compared,
        "{equal} of {compared} optimal"
    );
}

/// A* and Dijkstra (no heuristic) on the same graph reach the same least motion + relocation cost.
#[test]
fn astar_equals_dijkstra() {
    for t in small_tasks().iter().take(8) {
        let a = Search::new(t).run(&mut |_| {}).unwrap();
        let d = Search::new(t).without_heuristic().run(&mut |_| {}).unwrap();
        match (a.lower_bound, d.lower_bound) {
            (Some(x), Some(y)) => assert!((x - y).abs() < 1e-9, "{}: {x} vs {y}", t.name),
            (x, y) => assert_eq!(x.is_some(), y.is_some(), "{}", t.name),
        }
        assert!(
            a.stats.expanded <= d.stats.expanded,
            "{}: A* expanded more",
            t.name
        );
    }
}

/// Where the search assigns modes over the pruned determinations (every other vector provably no
/// better), the plan is the one over every admissible vector, and the alternatives it finds from
/// the screenings are the vectors the complete evaluation lists.
#[test]
fn assignments_over_pruned_determinations_are_the_complete_ones() {
    let mut screened = 0;
    for name in [
        "tumble",
        "switches_costly",
        "tumble_then_slide",
        "flat_box_slide_tumble",
        "prism_roll",
        "relocate_grid2",
        "tall_box_end_over_end",
        "hex_prism_rotate",
        "pivot_walk",
    ] {
        let t = task(name, |_| {});
        let a = Search::new(&t).run(&mut |_| {}).unwrap();
        let b = Search::new(&t)
            .with_complete_certificates()
            .run(&mut |_| {})
            .unwrap();
        let (a, b) = (a.found.expect(name).path, b.found.expect(name).path);
        assert_eq!(a.switches, b.switches, "{name}");
        assert_eq!(a.cost, b.cost, "{name}");
        assert_eq!(a.motions.len(), b.motions.len(), "{name}");
        for (x, y) in a.motions.iter().zip(&b.motions) {
            assert_eq!(x.fingers, y.fingers, "{name}");
            assert_eq!(x.choices, y.choices, "{name}");
            let fingers: Vec<_> = x
                .fingers
                .indices()
                .map(|i| t.candidates[i].clone())
                .collect();
            for ((alt, want), inst) in x.admissible.iter().zip(&y.admissible).zip(&x.instants) {
                let Alternatives::Known(want) = want else {
                    panic!("{name}: the complete search left alternatives unevaluated");
                };
                let got = match alt {
                    Alternatives::Known(all) => all.clone(),
                    Alternatives::Screened(s) => {
                        screened += 1;
                        let scene = inst.scene(&t.object, &fingers, &t.params).unwrap();
                        let analyzer = graspless::modes::Analyzer::new(scene);
                        s.clone()
                            .complete(&analyzer, t.min_stability, None)
                            .unwrap()
                            .choices
                    }
                };
                assert_eq!(&got, want, "{name}");
            }
        }
    }
    // The comparison means something only if the shortcut was taken often.
    assert!(screened >= 50, "{screened} screened instants");
}

/// The plan does not depend on the number of threads checking finger sets.
#[test]
fn plans_do_not_depend_on_the_thread_count() {
    for t in [task("pivot_walk", |_| {}), task("wedge_flip", |_| {})] {
        let one = Search::new(&t).with_threads(1).run(&mut |_| {}).unwrap();
        let four = Search::new(&t).with_threads(4).run(&mut |_| {}).unwrap();
        let (mut a, mut b) = (
            build_plan(&t, &one).unwrap(),
            build_plan(&t, &four).unwrap(),
        );
        assert_eq!(one.stats, four.stats);
        a.summary.seconds = 0.0;
        b.summary.seconds = 0.0;
        assert_eq!(
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap()
        );
    }
}

/// The work limit stops the search with a message naming the field.
#[test]
fn work_limit_is_reported() {
    let t = task("flat_box_slide_tumble", |s| s.planner.max_set_checks = 5);
    let (p, r) = plan(&t, &mut |_| {}).unwrap();
    assert_eq!(p.status, PlanStatus::NoPlan);
    let stop = r.stop.unwrap();
    assert_eq!(stop, StopReason::Budget(Budget::SetChecks));
    assert!(stop.to_string().contains("planner.max_set_checks"));
    assert_eq!(
        p.summary.no_plan.map(|n| n.reason),
        Some(graspless::plan::StopKind::Budget)
    );
}

/// A task that no finger set can do names the motion and what limits it.
#[test]
fn no_plan_names_the_blocking_motion_and_the_limit() {
    let t = task("too_weak", |_| {});
    let (p, r) = plan(&t, &mut |_| {}).unwrap();
    assert_eq!(p.status, PlanStatus::NoPlan);
    let d = r.diagnosis.expect("a diagnosis");
    let m = d.message();
    assert!(m.contains("tumble about edge"), "{m}");
    assert!(m.contains("force limit"), "{m}");
    assert!(m.contains("30 N"), "{m}");
}

/// Counts and grids beyond the limits are refused at validation, naming the number of finger sets.
#[test]
fn oversized_finger_sets_are_refused() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("plans");
    let path = dir.join("tumble.toml");
    let mut spec: TaskSpec = parse(&path, &read_text(&path).unwrap()).unwrap();
    spec.fingers.candidates = None;
    spec.fingers.grid = Some(6);
    spec.fingers.count = 4;
    let e = Task::from_spec(&spec, &dir).unwrap_err().to_string();
    assert!(
        e.contains("fingers.grid") && e.contains("finger sets"),
        "{e}"
    );
    spec.fingers.grid = Some(2);
    spec.planner.max_expansions = 10_000_000;
    let e = Task::from_spec(&spec, &dir).unwrap_err().to_string();
    assert!(e.contains("planner.max_expansions"), "{e}");
}

/// A plan in other units of mass and force (masses 1e-6 to 1e12 times, gravity 1e-3 to 10 times,
/// force limits and the required stability times the force factor `f`): the same motions, fingers
/// and modes at every step, stabilities and commanded forces times `f` (relative 1e-6), the same
/// cost, and `verify` accepts it. Lengths are not varied: slide costs are in metres and turns in
/// radians, so another length unit is another cost function.
#[test]
fn plans_in_other_units_of_mass_and_force() {
    let close = |a: f64, b: f64, f: f64| (a * f - b).abs() <= 1e-6 * (a * f).abs().max(b.abs());
    for name in ["tumble", "tumble_then_slide"] {
        let (base, _) = plan(&task(name, |_| {}), &mut |_| {}).unwrap();
        assert_eq!(base.status, PlanStatus::Found, "{name}");
        for (k, q) in [
            (1e-6, 1.0),
            (1e12, 1.0),
            (1.0, 1e-3),
            (1e-6, 10.0),
            (1e9, 0.1),
        ] {
            let f = k * q;
            let t = task(name, |s| {
                s.object.mass = s.object.mass.map(|m| m * k);
                s.environment.gravity *= q;
                s.fingers.max_normal_force *= f;
                s.planner.min_stability *= f;
                // Stiffnesses in N/m scale with the forces, so the execution model's
                // displacements, and so its verdicts and the modes it chooses, stay the same.
                let e = &mut s.execution;
                for k in [
                    &mut e.table_normal,
                    &mut e.table_tangential,
                    &mut e.position_normal,
                    &mut e.position_tangential,
                    &mut e.force_tangential,
                ] {
                    *k *= f;
                }
            });
            let (got, _) = plan(&t, &mut |_| {}).unwrap();
            let what = format!("{name}, mass x{k:e}, gravity x{q:e}");
            assert_eq!(got.status, base.status, "{what}");
            assert_eq!(got.summary.cost, base.summary.cost, "{what}");
            assert_eq!(got.steps.len(), base.steps.len(), "{what}");
            for (a, b) in base.steps.iter().zip(&got.steps) {
                assert_eq!(a.motion, b.motion, "{what}, step {}", a.index);
                assert_eq!(a.fingers, b.fingers, "{what}, step {}", a.index);
                assert_eq!(a.modes, b.modes, "{what}, step {}", a.index);
                let (za, zb) = (a.stability.unwrap(), b.stability.unwrap());
                assert!(
                    close(za, zb, f),
                    "{what}, step {}: {za} x {f:e} vs {zb}",
                    a.index
                );
                let forces = |s: &graspless::plan::Step| s.commanded_normal_forces.clone().unwrap();
                for (x, y) in forces(a).iter().zip(forces(b)) {
                    match (x, y) {
                        (Some(x), Some(y)) => assert!(
                            close(*x, y, f) || (x * f - y).abs() <= 1e-9 * f * 10.0,
                            "{what}, step {}: force {x} x {f:e} vs {y}",
                            a.index
                        ),
                        (x, y) => assert_eq!(x.is_some(), y.is_some(), "{what}"),
                    }
                }
            }
            let problems = graspless::verify::verify_with_task(&got, &t);
            assert!(problems.is_empty(), "{what}: {problems:?}");
            // And verify's checks are as strict in these units: a stability 5% off, or a scene
            // with twice the mass, is caught.
            let mut bad = got.clone();
            bad.steps[0].stability = bad.steps[0].stability.map(|z| z * 1.05);
            assert!(
                !graspless::verify::verify_plan(&bad).is_empty(),
                "{what}: stability"
            );
            let mut bad = got.clone();
            bad.steps[0].scene.object.mass *= 2.0;
            assert!(
                !graspless::verify::verify_plan(&bad).is_empty(),
                "{what}: mass"
            );
        }
    }
}

/// Without rotations or pivots only tumbles turn the object: a goal yaw that no tumble route gives
/// is `infeasible` before any search, and the yaw the message names is one the planner reaches.
#[test]
fn a_yaw_only_tumbles_could_give_is_infeasible_and_the_named_one_plans() {
    let at_yaw = |yaw: f64| {
        task("prism_roll", move |s| {
            s.goal.yaw_deg = Some(yaw);
            s.goal.position = [0.0, 0.0];
            s.goal.position_tolerance = 1.0;
        })
    };
    let (p, _) = plan(&at_yaw(90.0), &mut |_| {}).unwrap();
    assert_eq!(p.status, PlanStatus::NoPlan);
    let why = p.summary.no_plan.expect("a no_plan record");
    assert_eq!(why.reason, graspless::plan::StopKind::Infeasible);
    assert!(
        why.detail.contains("goal yaw 90.0 deg cannot be reached"),
        "{}",
        why.detail
    );
    assert_eq!(p.summary.expanded, 0, "decided before any search");
    let named: f64 = why
        .detail
        .rsplit("at yaw ")
        .next()
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse().ok())
        .expect("the reachable yaw is named");
    let (q, _) = plan(&at_yaw(named), &mut |_| {}).unwrap();
    assert_eq!(
        q.status,
        PlanStatus::Found,
        "yaw {named} deg is named reachable"
    );
    assert!(graspless::verify::verify_with_task(&q, &at_yaw(named)).is_empty());
}

/// The cost-to-go bound is consistent along every motion of the lattice: `h(s) <= cost + h(end)`
/// out of every state a breadth-first walk reaches (pivots about every rim vertex of a cylinder,
/// pivots of a cuboid, tumbles, slides and rotations of default-primitive tasks), and 0 at the goal.
/// Consistency with `h = 0` at the goal gives admissibility.
#[test]
fn the_cost_to_go_bound_is_consistent_on_every_motion() {
    use graspless::planner::{Lattice, SearchStats};
    let tasks = [
        task("urdf_cylinder_pivot_walk", |s| s.goal.position = [0.3, 0.1]),
        task("pivot_walk", |_| {}),
        task("tall_box_pivot", |_| {}),
        task("rock12_two_faces", |_| {}),
        task("cylinder16_roll_four_faces", |_| {}),
        task("cube_flip_yaw_far", |_| {}),
        task("cylinder2000_roll_quarter", |_| {}),
        task("cone200_roll", |_| {}),
    ];
    for t in &tasks {
        let lattice = Lattice::new(t);
        let mut stats = SearchStats::default();
        let mut queue = std::collections::VecDeque::from([lattice.start()]);
        let mut seen = std::collections::HashSet::new();
        let mut checked = 0;
        while let Some(s) = queue.pop_front() {
            if !seen.insert(s.key()) || seen.len() > 60 {
                continue;
            }
            let h = lattice.heuristic(&s);
            if lattice.at_goal(&s) {
                assert_eq!(h, 0.0, "{}: h at the goal", t.name);
            }
            for e in lattice.successors(&s, true, &mut stats) {
                let cost = e.motion_cost + e.extra_cost;
                let after = lattice.heuristic(&e.end);
                assert!(
                    h <= cost + after + 1e-9,
                    "{}: {} costs {cost} but the bound falls from {h} to {after}",
                    t.name,
                    e.motion.name()
                );
                checked += 1;
                queue.push_back(e.end);
            }
        }
        assert!(checked > 100, "{}: {checked} motions", t.name);
    }
}

/// A pivot walk five object widths long (the URDF cylinder, pivots only, default limits) plans in
/// the skeleton: the walk is found, reaches the goal, verifies, and its stated bound is within 15%
/// of its cost. Before the skeleton walked by pivots this task ran out of expansions.
#[test]
fn a_long_pivot_walk_plans_with_a_close_bound() {
    let t = task("urdf_cylinder_pivot_walk", |s| s.goal.position = [0.5, 0.0]);
    let (p, r) = planned_and_verified(&t);
    // The search's cost (the plan written adds the switches of its execution choice).
    let (cost, lb) = (r.found.as_ref().unwrap().path.cost, r.lower_bound.unwrap());
    assert!(lb <= cost + 1e-9 && cost <= 1.15 * lb, "[{lb}, {cost}]");
    let pivots = p
        .steps
        .iter()
        .filter(|s| s.motion.instant == 0 && s.motion.params.name() == "pivot")
        .count();
    // Each pivot of 30 degrees about a rim vertex moves the centre 2 r sin 15 deg = 25.9 mm.
    assert!(pivots >= 18, "{pivots} pivots for 0.47 m");
}

/// A walk whose fixed 30-degree pivots end no nearer than 0.052 m to the goal (the 1 x 1 x 2
/// cuboid, 0.8 m, grid 2: a fresh user's task of this kind ran out of expansions before landing
/// pivots) lands with a shorter pivot that puts the centre of mass on the goal: found, verified,
/// and within its stated bound.
#[test]
fn a_walk_lands_on_the_goal_with_a_shorter_pivot() {
    let t = task("pivot_walk", |s| {
        s.fingers.candidates = None;
        s.fingers.grid = Some(2);
        s.environment.friction = 0.3;
        s.goal.position = [0.8, 0.0];
        s.goal.yaw_deg = None;
    });
    let (p, r) = planned_and_verified(&t);
    let angles: Vec<f64> = p
        .steps
        .iter()
        .filter(|s| s.motion.instant == 0)
        .filter_map(|s| match s.motion.params {
            graspless::plan::MotionParams::Pivot { angle_deg, .. } => Some(angle_deg.abs()),
            _ => None,
        })
        .collect();
    assert!(
        angles.iter().any(|a| *a < 30.0 - 1e-6),
        "a shorter landing pivot: {angles:?}"
    );
    assert!(r.lower_bound.unwrap() <= p.summary.cost.unwrap() + 1e-9);
}

/// A walk that must also end at a yaw (the 1 x 1 x 2 cuboid, 0.6 m, yaw 0 within 5 deg, position
/// within 3 cm, grid 2: a fresh user's task that ran out of 20,000 expansions, since no single
/// pivot lands both the position and the yaw) ends with two pivots that do: found, verified, at
/// the goal pose, and optimal for its lattice (the stated bound is the cost).
#[test]
fn a_walk_lands_on_the_goal_pose_with_two_pivots() {
    let t = task("pivot_walk", |s| {
        s.fingers.candidates = None;
        s.fingers.grid = Some(2);
        s.fingers.max_normal_force = 15.0;
        s.environment.friction = 0.3;
        s.goal.position = [0.6, 0.0];
        s.goal.position_tolerance = 0.03;
        s.goal.yaw_deg = Some(0.0);
        s.goal.yaw_tolerance_deg = 5.0;
    });
    let (p, r) = planned_and_verified(&t);
    let last = p.steps.last().unwrap();
    let end = last.pose.isometry();
    let (x, y) = (end.translation.vector.x, end.translation.vector.y);
    assert!((x - 0.6).hypot(y) <= 0.03, "ends at ({x}, {y})");
    let (cost, lb) = (r.found.as_ref().unwrap().path.cost, r.lower_bound.unwrap());
    assert!(
        lb <= cost + 1e-9 && cost <= lb * (1.0 + 1e-3),
        "[{lb}, {cost}]"
    );
}

/// A 2,000-sided cylinder rolled a quarter turn: the plan rolls (no facet is tumbled on its own),
/// every roll is analysed at most a quarter turn / `tumble_substeps` apart, the plan verifies and
/// reaches the goal, and it costs what its motions roll and slide. Each roll ends where the same
/// edges tumbled one by one end, and a finger on a facet a roll lays on the table is refused at
/// the instant after it (the facet lies between two analysed angles).
#[test]
fn a_fine_cylinder_rolls_in_steps_not_facet_by_facet() {
    use graspless::plan::MotionParams;
    use graspless::states::{EdgeRef, FingerPlacement, Motion};
    let t = task("cylinder2000_roll_quarter", |_| {});
    let (p, r) = planned_and_verified(&t);
    assert!(p.steps.len() < 40, "{} steps", p.steps.len());
    let step = std::f64::consts::FRAC_PI_2 / t.substeps as f64;
    let (mut rolled, mut slid) = (0.0, 0.0);
    for s in p.steps.iter().filter(|s| s.motion.instant == 0) {
        match &s.motion.params {
            MotionParams::Roll {
                edges,
                total_deg,
                substeps,
            } => {
                assert!(edges.len() >= 2);
                assert!(total_deg.to_radians() / *substeps as f64 <= step + 1e-9);
                rolled += total_deg.to_radians();
            }
            MotionParams::Slide { distance, .. } => slid += distance,
            MotionParams::Rest => {}
            other => panic!("a {} in a fine cylinder's roll", other.name()),
        }
    }
    assert!(
        rolled >= std::f64::consts::FRAC_PI_2 - 1e-6,
        "rolled {rolled}"
    );
    let cost = r.found.as_ref().unwrap().path.cost;
    assert!(
        (cost - rolled - slid).abs() < 1e-6,
        "{cost} vs {rolled} + {slid}"
    );

    let obj = &t.object;
    let from = graspless::states::Placement::resting(obj, t.start.0, t.start.2, t.start.1);
    let edges: Vec<usize> = match &p.steps[0].motion.params {
        MotionParams::Roll { edges, .. } => edges
            .iter()
            .map(|e| obj.hull.edge_with_vertices(e[0], e[1]).unwrap())
            .collect(),
        other => panic!("the plan starts with a {}", other.name()),
    };
    let roll = Motion::Roll {
        edges: edges.clone(),
        substeps: 1,
    }
    .apply(obj, &from)
    .unwrap();
    let mut at = from.clone();
    for &e in &edges {
        at = Motion::Tumble {
            edge: EdgeRef::Index(e),
            substeps: 1,
        }
        .apply(obj, &at)
        .unwrap()
        .to;
    }
    assert!((roll.to.pose.translation.vector - at.pose.translation.vector).norm() < 1e-9);
    assert!(roll.to.pose.rotation.angle_to(&at.pose.rotation) < 1e-9);
    assert_eq!(roll.instants.len(), 2);
    // A facet in the middle of the roll: on the table between its two analysed instants only.
    let mid = obj.hull.edges[edges[edges.len() / 2]].faces;
    let face = mid
        .into_iter()
        .find(|&f| obj.hull.faces[f].normal.z.abs() < 0.5)
        .unwrap();
    let centre = obj.hull.faces[face]
        .support
        .iter()
        .map(|&v| obj.hull.vertices[v])
        .sum::<nalgebra::Vector3<f64>>()
        / obj.hull.faces[face].support.len() as f64;
    let finger = FingerPlacement {
        point: centre,
        normal: -obj.hull.faces[face].normal,
        face,
    };
    assert!(
        roll.instants[0]
            .check_fingers(obj, std::slice::from_ref(&finger))
            .is_ok()
    );
    assert!(
        roll.instants[1]
            .check_fingers(obj, std::slice::from_ref(&finger))
            .is_err()
    );
    let mut unswept = roll.instants[1].clone();
    unswept.swept.clear();
    assert!(
        unswept
            .check_fingers(obj, std::slice::from_ref(&finger))
            .is_ok()
    );
}

/// A 200-sided cone rolls about its apex: its slant edges are not parallel but all pass through the
/// apex, and the plan is one roll (no facet tumbled alone) that verifies and reaches the goal face.
#[test]
fn a_fine_cone_rolls_about_its_apex() {
    use graspless::plan::MotionParams;
    let t = task("cone200_roll", |_| {});
    let (p, _) = planned_and_verified(&t);
    let motions: Vec<&MotionParams> = p
        .steps
        .iter()
        .filter(|s| s.motion.instant == 0)
        .map(|s| &s.motion.params)
        .collect();
    assert!(
        motions
            .iter()
            .all(|m| matches!(m, MotionParams::Roll { .. } | MotionParams::Rest)),
        "{:?}",
        motions.iter().map(|m| m.name()).collect::<Vec<_>>()
    );
    let apex = t
        .object
        .hull
        .vertices
        .iter()
        .fold(None::<nalgebra::Vector3<f64>>, |a, v| {
            Some(a.map_or(*v, |a| if v.z > a.z { *v } else { a }))
        });
    for m in motions {
        if let MotionParams::Roll { edges, .. } = m {
            assert!(edges.len() >= 3);
            for e in edges {
                let ends = [t.object.hull.vertices[e[0]], t.object.hull.vertices[e[1]]];
                assert!(ends.iter().any(|v| (v - apex.unwrap()).norm() < 1e-9));
            }
        }
    }
}
