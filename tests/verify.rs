//! `verify` against tampered plans: every tampering is rejected with its own message, benign edits
//! are accepted, and malformed files are read errors (exit 2), never panics.

mod common;

use std::path::{Path, PathBuf};

use graspless::plan::Plan;
use graspless::planner::Task;
use graspless::verify::{load_plan, verify_plan, verify_with_task};
use serde_json::{Value, json};

fn plans_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("plans")
}

/// A plan to tamper with: the fixed copy in `tests/fixtures/` when there is one (the tampering
/// names step indices, which must not move when the planner finds another plan of equal cost),
/// otherwise the expected plan in `plans/`.
fn value(name: &str) -> Value {
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(format!("{name}.plan.json"));
    let path = if fixture.exists() {
        fixture
    } else {
        plans_dir().join(format!("{name}.plan.json"))
    };
    let text = std::fs::read_to_string(path).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn problems(v: &Value) -> Vec<String> {
    let plan: Plan = serde_json::from_value(v.clone()).unwrap();
    verify_plan(&plan)
}

/// Renumber `steps[].index` and `summary.steps` after steps were removed or added.
fn renumber(v: &mut Value) {
    let steps = v["steps"].as_array_mut().unwrap();
    for (i, s) in steps.iter_mut().enumerate() {
        s["index"] = json!(i);
    }
    let n = steps.len();
    v["summary"]["steps"] = json!(n);
}

/// Map every number of a JSON value (except integers) through `f`.
fn map_floats(v: &mut Value, f: &dyn Fn(f64) -> f64) {
    match v {
        Value::Number(n) if n.is_f64() => *v = json!(f(n.as_f64().unwrap())),
        Value::Array(a) => a.iter_mut().for_each(|x| map_floats(x, f)),
        Value::Object(o) => o.values_mut().for_each(|x| map_floats(x, f)),
        _ => {}
    }
}

type Tamper = (&'static str, &'static str, fn(&mut Value), &'static str);

#[test]
fn every_tampering_is_rejected_with_its_own_message() {
    // (plan, what, tampering, expected message)
    let cases: Vec<Tamper> = vec![
        (
            "tumble_then_slide",
            "status no_plan",
            |v| v["status"] = json!("no_plan"),
            "status is no_plan",
        ),
        (
            "tumble_then_slide",
            "below min_stability",
            |v| v["analysis"]["min_stability"] = json!(100.0),
            "is below min_stability 100",
        ),
        (
            "tumble_then_slide",
            "instant deleted (counts fixed)",
            |v| {
                v["steps"].as_array_mut().unwrap().remove(1);
                for k in 0..3 {
                    v["steps"][k]["motion"]["instants"] = json!(3);
                    v["steps"][k]["motion"]["instant"] = json!(k);
                }
                renumber(v);
            },
            "has 3 instants, its parameters give 4",
        ),
        (
            "tumble_then_slide",
            "instant repeated",
            |v| {
                let s = v["steps"][1].clone();
                v["steps"].as_array_mut().unwrap().insert(1, s);
                renumber(v);
            },
            "repeats instant 1 of motion 0",
        ),
        (
            "tumble_then_slide",
            "instants reordered",
            |v| {
                v["steps"].as_array_mut().unwrap().swap(1, 2);
                renumber(v);
            },
            "comes after instant 2: out of order",
        ),
        (
            "tumble_then_slide",
            "instant missing",
            |v| {
                v["steps"].as_array_mut().unwrap().remove(2);
                renumber(v);
            },
            "instant 2 of motion 0 is missing",
        ),
        (
            "tumble_then_slide",
            "primitive relabelled",
            |v| v["steps"][1]["primitive"] = json!("slide"),
            "primitive is slide, the motion gives tumble",
        ),
        (
            "tumble_then_slide",
            "support relabelled",
            |v| v["steps"][1]["support"]["kind"] = json!("face"),
            "support is face [2, 3], the motion gives edge",
        ),
        (
            "tumble_then_slide",
            "rest moved 1 m along the slide",
            |v| {
                let x = v["steps"][5]["pose"]["position"][0].as_f64().unwrap();
                v["steps"][5]["pose"]["position"][0] = json!(x + 1.0);
            },
            "the poses move the object 2.000000 m",
        ),
        (
            "tumble_then_slide",
            "slide distance in the record",
            |v| v["steps"][4]["motion"]["params"]["distance"] = json!(0.5),
            "the slide says 0.5 m",
        ),
        (
            "tumble_then_slide",
            "arbitrary cost",
            |v| v["summary"]["cost"] = json!(1.0),
            "summary: cost is 1",
        ),
        (
            "tumble_then_slide",
            "force on a position finger",
            |v| v["steps"][2]["commanded_normal_forces"][0] = json!(3.0),
            "finger 0 is position-controlled but has a commanded force",
        ),
        (
            "tumble_then_slide",
            "forces array short",
            |v| v["steps"][2]["commanded_normal_forces"] = json!([null]),
            "steps[2].commanded_normal_forces: has 1 entries for 2 fingers",
        ),
        (
            "tumble_then_slide",
            "modes array short",
            |v| v["steps"][2]["modes"] = json!(["position"]),
            "steps[2].modes: has 1 entries for 2 fingers",
        ),
        (
            "tumble_then_slide",
            "modes array long",
            |v| v["steps"][2]["modes"] = json!(["position", "force", "force"]),
            "steps[2].modes: has 3 entries for 2 fingers",
        ),
        (
            "tumble_then_slide",
            "force above the limit",
            |v| v["steps"][2]["commanded_normal_forces"][1] = json!(25.0),
            "outside [0, max_normal_force = 10 N]",
        ),
        (
            "tumble_then_slide",
            "stability raised",
            |v| {
                let z = v["steps"][3]["stability"].as_f64().unwrap();
                v["steps"][3]["stability"] = json!(z + 0.5);
            },
            "the commanded forces certify",
        ),
        (
            "tumble_then_slide",
            "summary switches",
            |v| v["summary"]["mode_switches"] = json!(1),
            "summary: mode_switches is 1",
        ),
        (
            "tumble_then_slide",
            "step switches",
            |v| v["steps"][3]["mode_switches"] = json!(1),
            "mode_switches is 1, the modes differ in 0",
        ),
        (
            "tumble_then_slide",
            "tumble about another edge",
            |v| {
                for k in 0..4 {
                    v["steps"][k]["motion"]["params"]["edge"] = json!([0, 1]);
                }
            },
            "support is edge [2, 3], the motion gives edge [0, 1]",
        ),
        (
            "tumble_then_slide",
            "finger moved without relocation",
            |v| v["steps"][2]["fingers"][0]["point"][2] = json!(0.4),
            "fingers[0] moved on the object without a relocation",
        ),
        (
            "tumble_then_slide",
            "world finger point",
            |v| v["steps"][2]["fingers"][1]["world"][0] = json!(7.0),
            "fingers[1].world is not the object point",
        ),
        (
            "tumble_then_slide",
            "step index",
            |v| v["steps"][3]["index"] = json!(9),
            "steps[3].index: is 9 (expected 3)",
        ),
        (
            "tumble_then_slide",
            "start not on a face",
            |v| v["steps"][0]["pose"]["quaternion"] = json!([0.9238795325, 0.3826834324, 0.0, 0.0]),
            "does not rest on a face at the start",
        ),
        (
            "tumble_then_slide",
            "force limit in the settings",
            |v| v["analysis"]["max_normal_force"] = json!(9.9),
            "limit or friction differs from the analysis settings",
        ),
        (
            "tumble_then_slide",
            "gravity in a scene",
            |v| v["steps"][4]["scene"]["gravity"][2] = json!(-5.0),
            "scene.gravity is not analysis.gravity",
        ),
        (
            "tumble_then_slide",
            "motion index jumps",
            |v| v["steps"][5]["motion"]["index"] = json!(7),
            "motion.index jumps from 1 to 7",
        ),
        (
            "tumble_then_slide",
            "lower bound above the cost",
            |v| v["summary"]["cost_lower_bound"] = json!(99.0),
            "cost_lower_bound 99 is above the cost",
        ),
        (
            "relocate",
            "relocation target",
            |v| v["steps"][3]["motion"]["params"]["to"][0][0] = json!(0.25),
            "motion.params.to differs from the fingers after the relocation",
        ),
        (
            "relocate",
            "rotation angle",
            |v| v["steps"][0]["motion"]["params"]["angle_deg"] = json!(45.0),
            "the rotation says 45 deg",
        ),
        (
            "relocate",
            "summary relocations",
            |v| v["summary"]["relocations"] = json!(0),
            "summary: relocations is 0, the plan has 1",
        ),
        (
            "tumble_then_slide",
            "finger floating off the object",
            |v| {
                for s in v["steps"].as_array_mut().unwrap() {
                    s["fingers"][1]["point"][1] = json!(-0.7);
                    s["scene"]["fingers"][1]["point"][1] = json!(-0.7);
                }
            },
            "fingers[1].point is 2.000e-1 m off the object's surface",
        ),
        (
            "tumble_then_slide",
            "finger normal tilted",
            |v| {
                for s in v["steps"].as_array_mut().unwrap() {
                    s["fingers"][1]["normal"] = json!([0.05, 0.997, 0.05]);
                    s["scene"]["fingers"][1]["normal"] = json!([0.05, 0.997, 0.05]);
                }
            },
            "fingers[1].normal is not the inward normal",
        ),
        (
            "tumble_then_slide",
            "scene inertia scaled",
            |v| {
                for s in v["steps"].as_array_mut().unwrap() {
                    s["scene"]["object"]["inertia"][0][0] = json!(4.0);
                }
            },
            "scene.object.inertia differs from the object's",
        ),
        (
            "tumble_then_slide",
            "external wrench added",
            |v| v["steps"][2]["scene"]["external_wrench"] = json!([0.0, 0.0, 4.9, 0.0, 0.0, 0.0]),
            "scene.external_wrench",
        ),
        (
            "tumble_then_slide",
            "tumble total angle",
            |v| {
                for k in 0..4 {
                    v["steps"][k]["motion"]["params"]["total_deg"] = json!(45.0);
                }
            },
            "motion.params.total_deg is 45",
        ),
        (
            "tumble_then_slide",
            "rest in the middle",
            |v| {
                let mut rest = v["steps"][5].clone();
                rest["motion"]["index"] = json!(1);
                v["steps"][4]["motion"]["index"] = json!(2);
                v["steps"][5]["motion"]["index"] = json!(3);
                v["steps"].as_array_mut().unwrap().insert(4, rest);
                renumber(v);
            },
            "a rest motion before the end of the plan",
        ),
        (
            "tumble_then_slide",
            "scene finger list longer (no panic)",
            |v| {
                let f = v["steps"][1]["scene"]["fingers"][0].clone();
                v["steps"][1]["scene"]["fingers"]
                    .as_array_mut()
                    .unwrap()
                    .push(f);
            },
            "scene.fingers has 3 entries for 2 fingers",
        ),
        (
            "pivot_walk",
            "pivot vertex",
            |v| {
                let about = v["steps"][0]["motion"]["params"]["about"].as_u64().unwrap();
                let edge = v["steps"][0]["motion"]["params"]["edge"].clone();
                let other = if edge[0].as_u64() == Some(about) {
                    edge[1].clone()
                } else {
                    edge[0].clone()
                };
                let n = v["steps"][0]["motion"]["instants"].as_u64().unwrap() as usize;
                for k in 0..n {
                    v["steps"][k]["motion"]["params"]["about"] = other.clone();
                }
            },
            "pose differs from what motion 0 gives",
        ),
        (
            "cylinder2000_roll_quarter",
            "a roll's edges in the wrong order",
            |v| {
                let n = v["steps"][0]["motion"]["instants"].as_u64().unwrap() as usize;
                for k in 0..n {
                    let e = &mut v["steps"][k]["motion"]["params"]["edges"];
                    e.as_array_mut().unwrap().reverse();
                }
            },
            "is not an edge of the support face",
        ),
        (
            "cylinder2000_roll_quarter",
            "a roll's total angle",
            |v| {
                let n = v["steps"][0]["motion"]["instants"].as_u64().unwrap() as usize;
                for k in 0..n {
                    v["steps"][k]["motion"]["params"]["total_deg"] = json!(20.0);
                }
            },
            "the edges' rolling angles sum to",
        ),
    ];
    let mut messages = std::collections::BTreeSet::new();
    for (name, what, tamper, expected) in &cases {
        let mut v = value(name);
        assert!(problems(&v).is_empty(), "{name} verifies untouched");
        tamper(&mut v);
        let p = problems(&v);
        assert!(
            p.iter().any(|m| m.contains(expected)),
            "{name}: {what}: expected `{expected}` in {p:#?}"
        );
        messages.insert(*expected);
    }
    assert!(cases.len() >= 20 && messages.len() == cases.len());
}

#[test]
fn benign_edits_are_accepted() {
    let base = value("tumble_then_slide");
    // Re-indentation and key order: through compact text with sorted keys.
    let compact = serde_json::to_string(&base).unwrap();
    let v: Value = serde_json::from_str(&compact).unwrap();
    assert!(problems(&v).is_empty(), "compact, keys sorted");
    let pretty: Plan = serde_json::from_str(&serde_json::to_string_pretty(&v).unwrap()).unwrap();
    assert!(verify_plan(&pretty).is_empty(), "re-indented");
    // 1e-13 relative noise on every number.
    let mut v = base.clone();
    map_floats(&mut v, &|x| x * (1.0 + 1e-13));
    assert!(problems(&v).is_empty(), "1e-13 noise: {:?}", problems(&v));
    // Independent 1e-12 noise on every number, repeated values included.
    let mut v = base.clone();
    let counter = std::cell::Cell::new(0u64);
    map_floats(&mut v, &|x| {
        counter.set(counter.get() + 1);
        x * (1.0
            + if counter.get() % 2 == 0 {
                1e-12
            } else {
                -1e-12
            })
    });
    assert!(
        problems(&v).is_empty(),
        "independent noise: {:?}",
        problems(&v)
    );
    // Negated quaternions (the same rotation).
    let mut v = base.clone();
    for s in v["steps"].as_array_mut().unwrap() {
        map_floats(&mut s["pose"]["quaternion"], &|x| -x);
    }
    assert!(
        problems(&v).is_empty(),
        "negated quaternions: {:?}",
        problems(&v)
    );
    // The whole plan moved on the table (world positions of poses and fingers, rotation centres).
    for name in ["tumble_then_slide", "relocate"] {
        let mut v = value(name);
        for s in v["steps"].as_array_mut().unwrap() {
            for (k, d) in [(0, 0.7), (1, -0.3)] {
                let x = s["pose"]["position"][k].as_f64().unwrap();
                s["pose"]["position"][k] = json!(x + d);
                for f in s["fingers"].as_array_mut().unwrap() {
                    let x = f["world"][k].as_f64().unwrap();
                    f["world"][k] = json!(x + d);
                }
                if s["motion"]["params"]["primitive"] == "rotate" {
                    let x = s["motion"]["params"]["center"][k].as_f64().unwrap();
                    s["motion"]["params"]["center"][k] = json!(x + d);
                }
            }
        }
        assert!(
            problems(&v).is_empty(),
            "{name} translated: {:?}",
            problems(&v)
        );
    }
    // The timing field.
    let mut v = base;
    v["summary"]["seconds"] = json!(123.0);
    assert!(problems(&v).is_empty(), "seconds");
}

#[test]
fn verify_with_task_checks_start_and_goal() {
    let task = Task::load(&plans_dir().join("tumble_then_slide.toml")).unwrap();
    let plan: Plan = serde_json::from_value(value("tumble_then_slide")).unwrap();
    assert!(verify_with_task(&plan, &task).is_empty());
    // The same plan against a goal it does not reach, and a start it does not leave from.
    let path = plans_dir().join("tumble_then_slide.toml");
    let mut spec: graspless::io::TaskSpec =
        graspless::io::parse(&path, &graspless::io::read_text(&path).unwrap()).unwrap();
    spec.goal.position[0] += 0.5;
    spec.start.position[1] += 0.2;
    let other = Task::from_spec(&spec, &plans_dir()).unwrap();
    let p = verify_with_task(&plan, &other);
    assert!(p.iter().any(|m| m.contains("m from the goal")), "{p:?}");
    assert!(
        p.iter()
            .any(|m| m.contains("from the task's start position")),
        "{p:?}"
    );
    // A yaw goal the plan misses.
    spec.goal.position[0] -= 0.5;
    spec.start.position[1] -= 0.2;
    spec.goal.yaw_deg = Some(45.0);
    let yawed = Task::from_spec(&spec, &plans_dir()).unwrap();
    let p = verify_with_task(&plan, &yawed);
    assert!(p.iter().any(|m| m.contains("off the goal yaw")), "{p:?}");
    // Settings the task fixes: friction, force limit, costs, name.
    spec.goal.yaw_deg = None;
    spec.environment.friction = 0.6;
    spec.fingers.max_normal_force = 30.0;
    spec.planner.mode_switch_cost = 5.0;
    spec.name = "other".into();
    let other = Task::from_spec(&spec, &plans_dir()).unwrap();
    let p = verify_with_task(&plan, &other);
    for want in [
        "analysis.table_friction is 0.2, the task says 0.6",
        "analysis.max_normal_force is 10, the task says 30",
        "analysis.mode_switch_cost is 1, the task says 5",
        "the plan is for task `tumble_then_slide`, not `other`",
    ] {
        assert!(p.iter().any(|m| m.contains(want)), "{want}: {p:?}");
    }
}

#[test]
fn malformed_plan_files_are_read_errors() {
    let text = std::fs::read_to_string(plans_dir().join("relocate.plan.json")).unwrap();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "version",
            text.replace("graspless-plan/3", "graspless-plan/9"),
            "format",
        ),
        (
            "truncated",
            text[..text.len() / 2].to_string(),
            "relocate_bad_truncated",
        ),
        (
            "type",
            text.replacen("\"index\": 0", "\"index\": \"zero\"", 1),
            "index",
        ),
        (
            "vertex",
            {
                let mut v: Value = serde_json::from_str(&text).unwrap();
                v["steps"][0]["support"]["vertices"][0] = json!(99);
                serde_json::to_string(&v).unwrap()
            },
            "vertex 99",
        ),
        (
            "face index",
            {
                let mut v: Value = serde_json::from_str(&text).unwrap();
                v["object"]["faces"][0][0] = json!(42);
                serde_json::to_string(&v).unwrap()
            },
            "object.faces[0]",
        ),
        (
            "huge number",
            text.replacen("9.8", "1e999", 1),
            "relocate_bad_huge number",
        ),
        (
            "unknown field",
            text.replacen("\"task\":", "\"tusk\": 1, \"task\":", 1),
            "tusk",
        ),
        (
            "substeps",
            {
                // Read before any motion is replayed: a trillion sub-steps is not allocated.
                let text = std::fs::read_to_string(plans_dir().join("tumble.plan.json")).unwrap();
                let mut v: Value = serde_json::from_str(&text).unwrap();
                let s = v["steps"].as_array_mut().unwrap().iter_mut();
                for s in s.filter(|s| s["motion"]["params"]["primitive"] == "tumble") {
                    s["motion"]["params"]["substeps"] = json!(1_000_000_000_000u64);
                }
                serde_json::to_string(&v).unwrap()
            },
            "motion.params.substeps: must be 1 to 90",
        ),
    ];
    for (what, body, expected) in cases {
        let path = dir.join(format!("relocate_bad_{what}.plan.json"));
        std::fs::write(&path, body).unwrap();
        let e = load_plan(&path).expect_err(what).to_string();
        assert!(e.contains(expected) && !e.contains('\n'), "{what}: {e}");
    }
}

/// The steps' execution records are the execution model's: a changed verdict, force or missing
/// record is reported by step, a `graspless-plan/2` file (no records) still verifies, and records in
/// a `/2` file or with negative numbers are structure errors naming the field.
#[test]
fn execution_records_are_checked_against_the_model() {
    let text = std::fs::read_to_string(plans_dir().join("slide.plan.json")).unwrap();
    let base: Value = serde_json::from_str(&text).unwrap();
    assert!(problems(&base).is_empty(), "{:?}", problems(&base));
    let verdict = base["steps"][0]["execution"]["executes"].as_bool().unwrap();
    let mut noisy = base.clone();
    map_floats(&mut noisy, &|x| x * (1.0 + 1e-12));
    assert!(
        problems(&noisy).is_empty(),
        "1e-12 noise: {:?}",
        problems(&noisy)
    );
    let edited = |f: &dyn Fn(&mut Value)| {
        let mut v = base.clone();
        f(&mut v);
        problems(&v)
    };
    let p = edited(&|v| v["steps"][0]["execution"]["executes"] = json!(!verdict));
    assert_eq!(
        p,
        [format!(
            "step 0: execution record: executes is {}, the model says {verdict}",
            !verdict
        )]
    );
    let p = edited(&|v| {
        let f = &mut v["steps"][1]["execution"]["forces"][0]["normal"];
        *f = json!(f.as_f64().unwrap() * 1.1 + 0.01);
    });
    assert!(
        p.len() == 1
            && p[0].starts_with("step 1: execution record: forces[0].normal (table contact 0) is"),
        "{p:?}"
    );
    // A wrong record early makes the later ones differ (the model carries its state): the first
    // is named, the rest counted.
    let text = std::fs::read_to_string(plans_dir().join("tumble.plan.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    for s in v["steps"].as_array_mut().unwrap().iter_mut().skip(1) {
        let f = &mut s["execution"]["forces"][1]["normal"];
        *f = json!(f.as_f64().unwrap() + 0.5);
    }
    let p = problems(&v);
    assert!(
        p.len() == 2
            && p[0].starts_with("step 1: execution record")
            && p[1].contains("the execution records of 3 later steps differ"),
        "{p:?}"
    );
    let p = edited(&|v| v["steps"][1]["execution"]["warnings"] = json!(["made up"]));
    assert!(
        p.len() == 1 && p[0].contains("warnings [\"made up\"]"),
        "{p:?}"
    );
    let p = edited(&|v| {
        v["steps"][1].as_object_mut().unwrap().remove("execution");
    });
    assert_eq!(p, ["step 1: has no execution record"]);
    let without = |v: &mut Value| {
        for s in v["steps"].as_array_mut().unwrap() {
            s.as_object_mut().unwrap().remove("execution");
        }
    };
    let p = edited(&|v| without(v));
    assert!(
        p.len() == 1 && p[0].contains("no step has an execution record"),
        "{p:?}"
    );
    let p = edited(&|v| {
        without(v);
        v["format"] = json!("graspless-plan/2");
    });
    assert!(p.is_empty(), "a /2 plan without records: {p:?}");
    let p = edited(&|v| v["format"] = json!("graspless-plan/2"));
    assert!(
        p.len() == 1
            && p[0].contains("steps[0].execution")
            && p[0].contains("no execution records"),
        "{p:?}"
    );
    let p = edited(&|v| v["steps"][1]["execution"]["forces"][2]["friction_use"] = json!(-0.5));
    assert!(
        p.len() == 1 && p[0].contains("steps[1].execution.forces[2].friction_use"),
        "{p:?}"
    );
}

/// A finger moved onto a face that a roll lays on the table between two analysed instants (at no
/// analysed instant is it on the table) is reported at the instant after the face touched.
#[test]
fn a_finger_on_a_face_a_roll_lays_down_is_reported() {
    use graspless::plan::MotionParams;
    use graspless::states::{Motion, Placement};
    let t = common::plans_task("cylinder2000_roll_quarter", |_| {});
    let text = std::fs::read_to_string(plans_dir().join("cylinder2000_roll_quarter.plan.json"));
    let mut plan: Plan = serde_json::from_str(&text.unwrap()).unwrap();
    assert!(verify_plan(&plan).is_empty());
    let MotionParams::Roll {
        edges, substeps, ..
    } = plan.steps[0].motion.params.clone()
    else {
        panic!("the plan starts with a roll");
    };
    let hull = &t.object.hull;
    let edges: Vec<usize> = edges
        .iter()
        .map(|e| hull.edge_with_vertices(e[0], e[1]).unwrap())
        .collect();
    let from = Placement::resting(&t.object, t.start.0, t.start.2, t.start.1);
    let roll = Motion::Roll { edges, substeps }
        .apply(&t.object, &from)
        .unwrap();
    let swept = &roll.instants[1].swept;
    let face = swept[swept.len() / 2];
    let support = &hull.faces[face].support;
    let centre = support
        .iter()
        .map(|&v| hull.vertices[v])
        .sum::<nalgebra::Vector3<f64>>()
        / support.len() as f64;
    for s in plan.steps.iter_mut().take(roll.instants.len()) {
        s.fingers[1].point = centre.into();
        s.fingers[1].normal = (-hull.faces[face].normal).into();
    }
    let p = verify_plan(&plan);
    assert!(
        p.iter().any(|m| m.contains(&format!(
            "sits on face {face}, which the roll lays on the table"
        ))),
        "{p:#?}"
    );
}

/// `verify --task` refuses a roll analysed more coarsely than the task's tumble_substeps allow
/// (a roll of 29.5 degrees in one sub-step), and a tumble at fewer sub-steps than the task's.
#[test]
fn sub_steps_coarser_than_the_task_are_reported() {
    use graspless::plan::MotionParams;
    for name in ["cylinder2000_roll_quarter", "tumble_then_slide"] {
        let t = common::plans_task(name, |_| {});
        let text = std::fs::read_to_string(plans_dir().join(format!("{name}.plan.json")));
        let mut plan: Plan = serde_json::from_str(&text.unwrap()).unwrap();
        assert!(verify_with_task(&plan, &t).is_empty(), "{name}");
        // The first motion analysed at more than one sub-step.
        let motion = plan
            .steps
            .iter()
            .find(|s| match s.motion.params {
                MotionParams::Roll { substeps, .. } | MotionParams::Tumble { substeps, .. } => {
                    substeps > 1
                }
                _ => false,
            })
            .unwrap()
            .motion
            .index;
        for s in plan.steps.iter_mut().filter(|s| s.motion.index == motion) {
            match &mut s.motion.params {
                MotionParams::Roll { substeps, .. } | MotionParams::Tumble { substeps, .. } => {
                    *substeps = 1
                }
                other => panic!("{name} starts with a {}", other.name()),
            }
        }
        let p = verify_with_task(&plan, &t);
        assert!(
            p.iter().any(|m| m.contains("analysed at 1 sub-steps")),
            "{name}: {p:#?}"
        );
    }
}
