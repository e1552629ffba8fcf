//! The `graspless` binary: exit codes, output formats and error messages.

use std::path::PathBuf;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_graspless"))
}

fn scene(name: &str) -> String {
    format!("{}/examples/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Write `text` to a fresh file in the test's temporary directory.
fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn pinch_text() -> String {
    std::fs::read_to_string(scene("case1_pinch")).unwrap()
}

#[test]
fn table_marks_the_chosen_vector() {
    let o = run(&["modes", &scene("case1_pinch")]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(out.contains("* P F    evaluated"), "{out}");
    assert!(out.contains("excessive internal force"), "{out}");
    assert!(
        out.contains("best: P F  stability 2.372  forces - 6.480  (stable)"),
        "{out}"
    );
}

#[test]
fn json_lines_follow_the_schema_and_are_reproducible() {
    let args = [
        "modes",
        "--json",
        "--all",
        &scene("case1_push"),
        &scene("case3_pinch_x"),
    ];
    let a = run(&args);
    let b = run(&args);
    assert_eq!(a.status.code(), Some(0));
    assert_eq!(a.stdout, b.stdout, "byte-identical output");
    let text = String::from_utf8(a.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2);
    let v: serde_json::Value = serde_json::from_str(lines[1]).unwrap();
    let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
    assert_eq!(
        keys,
        ["best", "combinations", "lp_solves", "scene", "stable"]
    );
    assert_eq!(v["best"]["modes"], serde_json::json!(["position", "force"]));
    assert_eq!(
        v["best"]["commanded_normal_forces"][0],
        serde_json::Value::Null
    );
    assert!((v["best"]["stability"].as_f64().unwrap() - 3.963).abs() < 0.005);
    assert_eq!(v["combinations"][0]["status"], "excessive_internal_force");
    assert_eq!(v["combinations"][3]["status"], "evaluated");
    assert!(!text.contains("NaN"));
}

#[test]
fn min_force_variant() {
    let o = run(&[
        "modes",
        "--json",
        "--min-stability",
        "1.0",
        &scene("case1_pinch"),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let f = v["best"]["commanded_normal_forces"][1].as_f64().unwrap();
    let z = v["best"]["stability"].as_f64().unwrap();
    // Less force than the max-stability command (6.48) buys stability 1.0 or more.
    assert!(f < 6.48 && z >= 1.0 - 1e-6, "f {f}, z {z}");
}

#[test]
fn unstable_scene_exits_1() {
    // Fingers too weak to push the sliding box: no equilibrium in any mode.
    let text = std::fs::read_to_string(scene("case1_push"))
        .unwrap()
        .replace("max_normal_force = 10.0", "max_normal_force = 0.1");
    let p = temp_file("weak.toml", &text);
    let o = run(&["modes", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("not stable"));
}

/// Each bad input: exit 2, one line on stderr naming the file and what is wrong, no panic.
#[test]
fn bad_inputs_get_one_line_and_exit_2() {
    let good = pinch_text();
    let fingers_at = good.find("[[fingers]]").unwrap();
    let finger = &good[fingers_at..];
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "nan.toml",
            good.replace("mass = 1.0", "mass = nan"),
            "object.mass: must be finite",
        ),
        (
            "inf.toml",
            good.replacen("friction = 0.2", "friction = inf", 1),
            "environment[0].friction: must be finite",
        ),
        (
            "mass.toml",
            good.replace("mass = 1.0", "mass = 0.0"),
            "object.mass: must be positive",
        ),
        (
            "fric.toml",
            good.replacen("friction = 0.5", "friction = -0.5", 1),
            "fingers[0].friction: must not be negative",
        ),
        (
            "fmax.toml",
            good.replacen("max_normal_force = 10.0", "max_normal_force = -1.0", 1),
            "fingers[0].max_normal_force: must not be negative",
        ),
        (
            "normal.toml",
            good.replace("normal = [0.0, 1.0, 0.0]", "normal = [0.0, 0.0, 0.0]"),
            "fingers[1].normal: zero-length normal",
        ),
        (
            "spd.toml",
            good.replace("[0.0, 0.0, 0.6666666666666666]", "[0.0, 0.0, -1.0]"),
            "object.inertia: must be positive definite",
        ),
        (
            "sym.toml",
            good.replace(
                "[[0.4166666666666667, 0.0, 0.0]",
                "[[0.4166666666666667, 0.1, 0.0]",
            ),
            "object.inertia: must be symmetric",
        ),
        (
            "sep.toml",
            good.replacen(
                "velocity = [-1.0, 0.0, 0.0]",
                "velocity = [-1.0, 0.0, 0.5]",
                1,
            ),
            "environment[0].velocity: has a component 0.5 along the normal",
        ),
        (
            "cone.toml",
            good.replace("cone_edges = 6", "cone_edges = 2"),
            "cone_edges: a friction cone needs at least 3 edges",
        ),
        (
            "nofingers.toml",
            good[..fingers_at].to_string(),
            "fingers: the scene has no fingers",
        ),
        (
            "many.toml",
            format!("{}{}", &good[..fingers_at], finger.repeat(7)),
            "14 fingers, but mode enumeration supports at most 12",
        ),
        (
            "unknown.toml",
            good.replace("mass = 1.0", "mass = 1.0\ncolour = 3"),
            "unknown field `colour`",
        ),
        (
            "missing.toml",
            good.replace("mass = 1.0", ""),
            "missing field `mass`",
        ),
        (
            "syntax.toml",
            "gravity = [0, 0,\n".to_string(),
            "line 1, column",
        ),
        (
            "syntax.json",
            "{\"object\": {\"mass\": 1,\n \"inertia\": }".to_string(),
            "line 2, column",
        ),
        (
            "scene.yaml",
            good.clone(),
            "expected a .toml or .json extension",
        ),
    ];
    for (name, text, want) in cases {
        let p = temp_file(name, &text);
        let o = run(&["modes", p.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(err.contains(name) && err.contains(want), "{name}: {err}");
        assert!(
            !err.contains("panicked") && !err.contains("backtrace"),
            "{name}: {err}"
        );
    }
    let o = run(&["modes", "/nonexistent/scene.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent/scene.toml"));
}

#[test]
fn one_bad_scene_among_good_ones_still_exits_2() {
    let p = temp_file(
        "bad_mass.toml",
        &pinch_text().replace("mass = 1.0", "mass = -2.0"),
    );
    let o = run(&["modes", "--json", &scene("case1_push"), p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 1);
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(run(&["modes"]).status.code(), Some(2));
    assert_eq!(run(&["frobnicate"]).status.code(), Some(2));
    let o = run(&["modes", "--min-stability", "nan", &scene("case1_push")]);
    assert_eq!(o.status.code(), Some(2));
}

fn example(path: &str) -> String {
    format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn inspect_prints_faces_and_json() {
    let o = run(&[
        "inspect",
        &example("models/pyramid_2x2x2.obj"),
        "--mass",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(
        out.contains("faces:") && out.contains("rolling angle"),
        "{out}"
    );
    let o = run(&["inspect", "--json", &example("models/box.urdf")]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["mass"], 2.0);
    assert_eq!(v["faces"].as_array().unwrap().len(), 6);
    assert_eq!(v["edges"].as_array().unwrap().len(), 12);
    let o = run(&["inspect", &example("models/l_block.obj")]);
    assert!(stderr(&o).contains("not convex"));
    let o = run(&["inspect", "/nonexistent/model.stl"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o).lines().count(), 1);
    // A point cloud without face lines: the message says faces are missing, not vertices.
    let cloud = temp_file("cloud.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n");
    let o = run(&["inspect", cloud.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("4 vertex lines but no face") && e.lines().count() == 1,
        "{e}"
    );
}

#[test]
fn run_writes_a_plan_that_modes_can_recheck() {
    let plan_path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("slide_pinch_plan.json");
    let o = run(&[
        "run",
        &example("examples/scripts/slide_pinch.toml"),
        "-o",
        plan_path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("every step stable"));
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan_path).unwrap()).unwrap();
    assert_eq!(plan["format"], "graspless-plan/3");
    assert_eq!(plan["status"], "found");
    let steps = plan["steps"].as_array().unwrap();
    assert_eq!(steps.last().unwrap()["primitive"], "rest");
    // Re-check step 0's embedded scene with `graspless modes`.
    let scene = temp_file("step0.json", &steps[0]["scene"].to_string());
    let o = run(&["modes", "--json", scene.to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["best"]["stability"], steps[0]["stability"]);
    assert_eq!(v["best"]["modes"], steps[0]["modes"]);
    // Same script, same plan bytes (but for the timing field).
    let strip = |t: String| {
        t.lines()
            .filter(|l| !l.contains("\"seconds\""))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let a = run(&["run", &example("examples/scripts/slide_pinch.toml")]);
    let b = run(&["run", &example("examples/scripts/slide_pinch.toml")]);
    assert_eq!(
        strip(String::from_utf8(a.stdout).unwrap()),
        strip(String::from_utf8(b.stdout).unwrap())
    );
}

#[test]
fn run_exits_1_when_an_instant_is_not_stable() {
    // The tumble's first instant (edge contacts only, upright) cannot be held by this pinch.
    let o = run(&["run", &example("examples/scripts/tumble_pinch.toml")]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("NOT every step"));
}

#[test]
fn run_rejects_bad_scripts() {
    let good = std::fs::read_to_string(example("examples/scripts/slide_pinch.toml"))
        .unwrap()
        .replace(
            "../../models/",
            &format!("{}/models/", env!("CARGO_MANIFEST_DIR")),
        );
    let cases = [
        (
            "noface.toml",
            good.replace("down = [0.0, 0.0, -1.0]", "down = [0.3, 0.2, -1.0]"),
            "start.down: no face has outward normal",
        ),
        (
            "far.toml",
            good.replace(
                "[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]",
                "[0.0, 3.0, 0.0], [0.0, -1.0, 0.0]",
            ),
            "fingers.points[0]: point [0.0, 3.0, 0.0] is",
        ),
        (
            "model.toml",
            good.replace("cuboid_2x2x1.obj", "missing.obj"),
            "missing.obj",
        ),
        (
            "unknown.toml",
            good.replace("distance = 1.0", "distance = 1.0\nspeed = 2.0"),
            "unknown field `speed`",
        ),
        (
            "bottom.toml",
            good.replace(
                "[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]",
                "[0.0, 0.0, -0.5], [0.0, -1.0, 0.0]",
            ),
            "sits on face",
        ),
        (
            // 0.5 mm off the face: more than the 0.1 mm that snaps.
            "off.toml",
            good.replace(
                "[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]",
                "[0.0, 1.0005, 0.0], [0.0, -1.0, 0.0]",
            ),
            "is 0.000500 m from the object's surface",
        ),
    ];
    for (name, text, want) in cases {
        let p = temp_file(name, &text);
        let o = run(&["run", p.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(err.contains(want), "{name}: {err}");
    }
    // A point typed to 4-5 decimals, 0.05 mm off its face, snaps onto it.
    let typed = good.replace(
        "[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]",
        "[0.0, 1.00005, 0.0], [0.0, -1.0, 0.0]",
    );
    let p = temp_file("typed.toml", &typed);
    let o = run(&["run", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn sweep_writes_csv_and_svg() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let (csv, svg) = (dir.join("sweep.csv"), dir.join("sweep.svg"));
    let o = run(&[
        "sweep",
        &example("examples/scripts/tumble_pinch.toml"),
        "--steps",
        "6",
        "--csv",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "the upright instant is not stable: {}",
        stderr(&o)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "angle_deg,modes,stability,force_0,force_1");
    assert_eq!(lines.len(), 8);
    assert!(lines[2].starts_with("15,PF,"), "{}", lines[2]);
    assert!(lines[3].starts_with("30,PF,2.5495"), "{}", lines[3]);
    let chart = std::fs::read_to_string(&svg).unwrap();
    assert!(chart.starts_with("<svg") && chart.contains("P F"));
    // The required stability: a dashed red line, named in the legend.
    let fail = graspless::show::colour::FAIL.hex().to_uppercase();
    assert!(
        chart.contains("required &gt; ") || chart.contains("required > "),
        "{chart}"
    );
    assert!(chart.contains(&format!("stroke=\"{fail}\"")), "{chart}");
    // A mode vector has one colour in every chart, whatever else the chart shows: here `none` (the
    // upright instant) comes first and `P F` second; in the pivot walk's sweep `F P` alone.
    use graspless::modes::Mode::{Force as F, Position as P};
    use graspless::show::colour::vector_colour;
    let fill = |m: Option<&[graspless::modes::Mode]>| {
        format!("fill=\"{}\"", vector_colour(m).hex().to_uppercase())
    };
    assert!(chart.contains(&fill(None)) && chart.contains(&fill(Some(&[P, F]))));
    let other = dir.join("sweep_walk.svg");
    let o = run(&[
        "sweep",
        &example("examples/scripts/walk_pivot.toml"),
        "--steps",
        "6",
        "--svg",
        other.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let chart = std::fs::read_to_string(&other).unwrap();
    assert!(chart.contains(&fill(Some(&[F, P]))) && !chart.contains(&fill(Some(&[P, F]))));
}

#[test]
fn plan_and_verify_exit_codes() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("slide.plan.json");
    let dot = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("slide.dot");
    let o = run(&[
        "plan",
        &example("plans/slide.toml"),
        "-o",
        out.to_str().unwrap(),
        "--dot",
        dot.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("every step stable"));
    assert!(
        std::fs::read_to_string(&dot)
            .unwrap()
            .starts_with("digraph")
    );
    let o = run(&["verify", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // A tampered plan fails verification with exit 1.
    let text = std::fs::read_to_string(&out).unwrap().replacen(
        "\"mode_switches\": 0",
        "\"mode_switches\": 1",
        1,
    );
    let bad = temp_file("tampered.plan.json", &text);
    let o = run(&["verify", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("1 problem\n"), "{}", stderr(&o));
    // With its task: start and goal checked too.
    let o = run(&[
        "verify",
        out.to_str().unwrap(),
        "--task",
        &example("plans/slide.toml"),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // A malformed plan: exit 2, one line naming the file and the field, no panic.
    let text = std::fs::read_to_string(&out).unwrap().replacen(
        "\"modes\": [",
        "\"modes\": 7, \"x\": [",
        1,
    );
    let broken = temp_file("broken.plan.json", &text);
    let o = run(&["verify", broken.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("broken.plan.json") && stderr(&o).contains("modes"),
        "{}",
        stderr(&o)
    );
    // The failed scripted run never verifies.
    let failed = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("tumble_pinch.plan.json");
    let o = run(&[
        "run",
        &example("examples/scripts/tumble_pinch.toml"),
        "-o",
        failed.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let o = run(&["verify", failed.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("status is no_plan"), "{}", stderr(&o));
    // No plan: exit 1 with the reason.
    let o = run(&[
        "plan",
        &example("plans/impossible.toml"),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("no plan") && err.contains("only tumbles change the face"),
        "{err}"
    );
    // No finger set can do the motion: the report names it and what limits it.
    let o = run(&[
        "plan",
        &example("plans/too_weak.toml"),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("the first motion no finger set could do: tumble")
            && err.contains("limited by the force limit")
            && err.contains("states expanded"),
        "{err}"
    );
}

#[test]
fn bad_tasks_get_one_line_and_exit_2() {
    let good = std::fs::read_to_string(example("plans/slide.toml"))
        .unwrap()
        .replace(
            "../models/",
            &format!("{}/models/", env!("CARGO_MANIFEST_DIR")),
        );
    let cases = [
        (
            "face.toml",
            good.replace("[goal]\ndown = [0.0, 0.0, -1.0]", "[goal]\nface = 17"),
            "goal.face: face 17 does not exist",
        ),
        (
            "reach.toml",
            good.replace("position = [1.0, 0.0]", "position = [100.0, 0.0]"),
            "off the table's reach",
        ),
        (
            "units.toml",
            good.replace("slide_step = 0.25", "slide_step = 250.0"),
            "planner.slide_step: must be in",
        ),
        (
            "prim.toml",
            good.replace("primitives = [\"slide\"]", "primitives = [\"fly\"]"),
            "unknown primitive `fly`",
        ),
        (
            "count.toml",
            good.replace("count = 2", "count = 9"),
            "1 to 4 fingers",
        ),
        (
            "rounds.toml",
            good.replace("[planner]", "[planner]\nexecution_rounds = 17"),
            "planner.execution_rounds: 17 is above the supported 16",
        ),
        (
            // A plan file needs a positive limit: a task without one could write a plan file
            // that no command reads.
            "push.toml",
            good.replace("max_normal_force = 10.0", "max_normal_force = 0.0"),
            "fingers.max_normal_force: is 0 N",
        ),
        (
            // Far stiffer than any contact: the model's deflections would drown in rounding.
            "stiff.toml",
            format!(
                "{good}\n[execution]\ntable_normal = 1e19\ntable_tangential = 1e19\n\
                 position_normal = 1e19\nposition_tangential = 1e19\nforce_tangential = 1e19\n"
            ),
            "execution.table_normal: 1e19 N/m deflects by",
        ),
        (
            // A number TOML cannot hold has no field path from the reader: its line's key
            // names it.
            "huge.toml",
            good.replace(
                "[planner]",
                "[planner]\nexecution_rounds = 9223372036854775808",
            ),
            "field `planner.execution_rounds`",
        ),
        (
            // An angle beyond a million degrees: its remainder of 360 has lost its precision.
            "yaw.toml",
            good.replace(
                "position = [1.0, 0.0]",
                "position = [1.0, 0.0]\nyaw_deg = 1e16",
            ),
            "goal.yaw_deg: must be an angle of at most 1000000 deg in magnitude (got 1e16)",
        ),
        (
            // A section given as a value: the reader's type name (`struct Stiffness`) is not
            // shown.
            "section.toml",
            format!("execution = 5\n{good}"),
            "field `execution`: invalid type: integer `5`, expected a table of fields",
        ),
        (
            // A yaw tolerance is checked without a yaw goal too (it was accepted then).
            "yaw_tolerance.toml",
            good.replace(
                "position = [1.0, 0.0]",
                "position = [1.0, 0.0]\nyaw_tolerance_deg = -5.0",
            ),
            "goal.yaw_tolerance_deg: must be in",
        ),
        (
            "start_yaw.toml",
            good.replace(
                "position = [0.0, 0.0]",
                "position = [0.0, 0.0]\nyaw_deg = -1e30",
            ),
            "start.yaw_deg: must be an angle",
        ),
        (
            // A huge number is shown as typed, not as 201 digits.
            "gravity.toml",
            good.replace("gravity = 9.8", "gravity = 1e200"),
            "environment.gravity: must be in (0, 1000] m/s^2 (got 1e200)",
        ),
        (
            "name_empty.toml",
            good.replace("name = \"slide\"", "name = \" \""),
            "name: must not be empty",
        ),
    ];
    for (name, text, want) in cases {
        let p = temp_file(name, &text);
        let o = run(&["plan", p.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(err.contains(want), "{name}: {err}");
    }
    let o = run(&["verify", "/nonexistent/plan.json"]);
    assert_eq!(o.status.code(), Some(2));
}

/// Sizes and values that used to crash, hang or pass silently: each is one line and exit 2.
#[test]
fn oversized_and_non_finite_inputs_exit_2_with_one_line() {
    let models = format!("{}/models/", env!("CARGO_MANIFEST_DIR"));
    let script = std::fs::read_to_string(example("examples/scripts/slide_pinch.toml"))
        .unwrap()
        .replace("../../models/", &models);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli");
    std::fs::create_dir_all(&dir).unwrap();
    let self_urdf = dir.join("self.urdf");
    std::fs::write(
        &self_urdf,
        r#"<robot name="r"><link name="l"><collision><geometry><mesh filename="self.urdf"/></geometry></collision></link></robot>"#,
    )
    .unwrap();
    let urdf = |geometry: &str, inertial: &str| {
        format!(
            r#"<robot name="r"><link name="l">{inertial}<collision><geometry>{geometry}</geometry></collision></link></robot>"#
        )
    };
    let pivot = std::fs::read_to_string(example("examples/scripts/walk_pivot.toml"))
        .unwrap()
        .replace("../../models/", &models)
        .replacen("angle_deg = 20.0", "angle_deg = nan", 1);
    let rotate = std::fs::read_to_string(example("examples/scripts/rotate_relocate.toml"))
        .unwrap()
        .replace("../../models/", &models)
        .replace("angle_deg = 45.0", "angle_deg = 1e9");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            // A NaN pivot angle was reported as a gravity that is not finite.
            vec!["run".into(), temp_file("pivot_nan.toml", &pivot).display().to_string()],
            "motion[0].angle_deg: must be an angle of at most 1000000 deg in magnitude (got NaN)",
        ),
        (
            vec!["run".into(), temp_file("rotate_huge.toml", &rotate).display().to_string()],
            "motion[0].angle_deg: must be an angle",
        ),
        (
            // A radius of 1e200 m was reported as coplanar points.
            vec!["inspect".into(), temp_file("huge.urdf", &urdf(r#"<cylinder radius="1e200" length="1"/>"#, "")).display().to_string()],
            "vertex coordinates must be at most 1e7 m in magnitude (got 1e200 m)",
        ),
        (vec!["inspect".into(), self_urdf.display().to_string()], "URDFs cannot include URDFs"),
        (
            vec!["inspect".into(), temp_file("sphere.urdf", &urdf(r#"<sphere radius="0.1"/>"#, "")).display().to_string()],
            "collision geometry is a sphere",
        ),
        (
            vec!["inspect".into(), temp_file("neg.urdf", &urdf(r#"<box size="1 -2 1"/>"#, "")).display().to_string()],
            "must be three positive numbers",
        ),
        (
            vec!["inspect".into(), temp_file("inertia.urdf", &urdf(r#"<box size="1 2 1"/>"#, r#"<inertial><mass value="2"/><inertia ixx="-1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#)).display().to_string()],
            "positive definite",
        ),
        (
            // 70,000 nested unknown elements overflowed the URDF reader's stack.
            vec!["inspect".into(), temp_file("deep.urdf", &urdf(&format!("{}{}", "<x>".repeat(70_000), "</x>".repeat(70_000)), "")).display().to_string()],
            "nested deeper than 64 levels",
        ),
        (
            vec!["inspect".into(), temp_file("mass0.urdf", &urdf(r#"<box size="1 2 1"/>"#, r#"<inertial><mass value="0"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#)).display().to_string()],
            "mass 0 must be a positive number",
        ),
        (
            vec!["run".into(), temp_file("edges.toml", &script.replace("cone_edges = 6", "cone_edges = 100000")).display().to_string()],
            "environment.cone_edges: must be 3 to 64",
        ),
        (
            vec!["run".into(), temp_file("sub.toml", &format!("{script}\n[analysis]\ntumble_substeps = 0\n")).display().to_string()],
            "analysis.tumble_substeps: must be 1 to 90",
        ),
        (
            vec!["run".into(), temp_file("nan.toml", &script.replace("direction = [-1.0, 0.0]", "direction = [nan, 0.0]")).display().to_string()],
            "motion[0].direction: must be a finite non-zero",
        ),
        (
            vec!["run".into(), temp_file("far.toml", &script.replace("distance = 1.0", "distance = 1e300")).display().to_string()],
            "motion[0].distance",
        ),
        (
            vec!["run".into(), temp_file("reach.toml", &script.replace("distance = 1.0", "distance = 900.0")).display().to_string()],
            "off the table's reach",
        ),
        (
            vec!["run".into(), temp_file("down.toml", &script.replace("down = [0.0, 0.0, -1.0]", "down = [nan, 0.0, -1.0]")).display().to_string()],
            "start.down: must be finite",
        ),
        (
            vec!["sweep".into(), example("examples/scripts/tumble_pinch.toml"), "--steps".into(), "4294967296".into()],
            "--steps",
        ),
        (
            vec!["modes".into(), temp_file("long.toml", &std::fs::read_to_string(example("examples/scenes/case1_push.toml")).unwrap().replacen("point = [1.0, 1.0, -0.5]", "point = [1.0, 1.0, -0.5, \"junk\"]", 1)).display().to_string()],
            "field `environment[0].point`: invalid length 4",
        ),
        (
            vec!["modes".into(), "--min-stability".into(), "0".into(), example("examples/scenes/case1_pinch.toml")],
            "--min-stability: must be a finite number > 0",
        ),
        (
            // A negative value is the option's value, not another flag (clap's default).
            vec!["modes".into(), "--min-stability".into(), "-1".into(), example("examples/scenes/case1_pinch.toml")],
            "--min-stability: must be a finite number > 0 (got -1)",
        ),
    ];
    for (args, expected) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = run(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(expected),
            "{args:?}: expected `{expected}` in {err}"
        );
        assert!(
            !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
            "{err}"
        );
    }
    // Every subcommand's help lists its own exit codes.
    let mut seen = std::collections::HashSet::new();
    for sub in [
        "modes", "inspect", "run", "plan", "verify", "sweep", "show", "execute", "check",
    ] {
        let o = run(&[sub, "--help"]);
        let text = String::from_utf8_lossy(&o.stdout).into_owned();
        let codes = text
            .split("Exit codes: ")
            .nth(1)
            .unwrap_or_default()
            .to_string();
        assert!(codes.starts_with("0 "), "{sub}: {text}");
        assert!(
            seen.insert(codes),
            "{sub} repeats another subcommand's exit codes"
        );
    }
}

/// The size limits hold under a memory cap: oversized inputs are refused before anything large is
/// allocated (1 GB of address space; the refusal must come with exit 2, not an abort).
#[test]
fn size_limits_hold_under_a_memory_cap() {
    let models = format!("{}/models/", env!("CARGO_MANIFEST_DIR"));
    let script = std::fs::read_to_string(example("examples/scripts/slide_pinch.toml"))
        .unwrap()
        .replace("../../models/", &models);
    let task = std::fs::read_to_string(example("plans/tumble.toml"))
        .unwrap()
        .replace("../models/", &models);
    let bin = env!("CARGO_BIN_EXE_graspless");
    let cases = [
        vec!["run".to_string(), temp_file("cap_edges.toml", &script.replace("cone_edges = 6", "cone_edges = 100000")).display().to_string()],
        vec!["run".to_string(), temp_file("cap_sub.toml", &format!("{script}\n[analysis]\ntumble_substeps = 1000000000\n")).display().to_string()],
        vec!["sweep".to_string(), example("examples/scripts/tumble_pinch.toml"), "--steps".to_string(), "1000000000".to_string()],
        vec!["plan".to_string(), temp_file("cap_grid.toml", &task.replace("count = 2", "count = 4").replace("candidates = [[-0.25, 0.5, 0.5], [0.25, -0.5, 0.5], [0.0, 0.5, 0.5], [0.0, -0.5, 0.5], [-0.5, 0.0, 0.9]]", "grid = 10")).display().to_string()],
    ];
    for args in cases {
        let cmd = format!("ulimit -v 1000000; exec {bin} {}", args.join(" "));
        let o = std::process::Command::new("sh")
            .arg("-c")
            .arg(&cmd)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

/// A user's file is never lost: an output that is one of the inputs is refused (exit 2, the input
/// intact), an output's extension must match its format, and outputs are written to a temporary
/// file and renamed, so concurrent writers of one file leave one whole file (20 pairs of `show`
/// runs writing the same SVG and HTML names alternately).
#[test]
fn outputs_never_lose_a_file() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("outputs");
    std::fs::create_dir_all(&dir).unwrap();
    let task = dir.join("slide.json");
    let text = std::fs::read_to_string(example("plans/slide.toml")).unwrap();
    let spec: toml::Value = toml::from_str(&text).unwrap();
    let mut json = serde_json::to_value(&spec).unwrap();
    json["object"]["model"] = example("models/cuboid_2x2x1.obj").into();
    std::fs::write(&task, serde_json::to_string(&json).unwrap()).unwrap();
    let before = std::fs::read(&task).unwrap();
    let t = task.to_str().unwrap();
    let plan = dir.join("slide.plan.json");
    let p = plan.to_str().unwrap();
    for (args, want) in [
        (vec!["plan", t, "-o", t], "is an input of this command"),
        (
            vec!["plan", t, "-o", p, "--dot", p],
            "must end in .dot or .gv",
        ),
        (vec!["plan", t, "-o", "slide.txt"], "must end in .json"),
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(want) && stderr(&o).lines().count() == 1,
            "{}",
            stderr(&o)
        );
    }
    assert_eq!(std::fs::read(&task).unwrap(), before, "the task is intact");
    assert_eq!(run(&["plan", t, "-o", p]).status.code(), Some(0));
    let plan_bytes = std::fs::read(&plan).unwrap();
    let o = run(&["show", p, "-o", p, "--format", "svg"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(&plan).unwrap(),
        plan_bytes,
        "the plan is intact"
    );
    let same = dir.join("same.out");
    let s = same.to_str().unwrap();
    for _ in 0..20 {
        let a = bin()
            .args(["show", p, "-o", s, "--format", "svg"])
            .spawn()
            .unwrap();
        let b = bin()
            .args(["show", p, "-o", s, "--format", "html"])
            .spawn()
            .unwrap();
        for mut c in [a, b] {
            assert!(c.wait().unwrap().success());
        }
        let got = std::fs::read_to_string(&same).unwrap();
        let svg = got.starts_with("<svg") || got.starts_with("<?xml");
        let html = got.starts_with("<!DOCTYPE html>") || got.starts_with("<!doctype html>");
        assert!(svg != html, "one whole file: {}", &got[..got.len().min(60)]);
        if svg {
            assert!(got.trim_end().ends_with("</svg>"));
        } else {
            assert!(got.trim_end().ends_with("</html>"));
        }
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "no temporary file left");
    // A symbolic link is written through (the link stays a link, its file gets the picture); a
    // FIFO is written to as a stream, not replaced; a hard link to the input is the input.
    let target = dir.join("target.svg");
    std::fs::write(&target, "old").unwrap();
    let link = dir.join("link.svg");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&target, &link).unwrap();
    assert_eq!(
        run(&["show", p, "-o", link.to_str().unwrap()])
            .status
            .code(),
        Some(0)
    );
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .starts_with("<svg")
    );
    let fifo = dir.join("fifo.svg");
    let _ = std::fs::remove_file(&fifo);
    if std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        let reader = std::process::Command::new("cat")
            .arg(&fifo)
            .stdout(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        assert_eq!(
            run(&["show", p, "-o", fifo.to_str().unwrap()])
                .status
                .code(),
            Some(0)
        );
        let got = reader.wait_with_output().unwrap().stdout;
        assert!(
            got.starts_with(b"<svg"),
            "the picture went through the FIFO"
        );
        use std::os::unix::fs::FileTypeExt;
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
    }
    let hard = dir.join("hard.plan.json");
    let _ = std::fs::remove_file(&hard);
    std::fs::hard_link(&plan, &hard).unwrap();
    let o = run(&["show", hard.to_str().unwrap(), "-o", p, "--format", "svg"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is an input"), "{}", stderr(&o));
}

/// Characters no terminal or reader may receive raw: controls (C0, DEL, C1, line breaks inside a
/// name) and the invisible ones that reorder or hide text.
fn hidden(c: char) -> bool {
    (c.is_control() && c != '\n')
        || matches!(c, '\u{200B}'..='\u{200F}' | '\u{2028}'..='\u{202E}' | '\u{2060}'..='\u{206F}' | '\u{FEFF}')
}

fn assert_plain(what: &str, bytes: &[u8]) {
    let text = std::str::from_utf8(bytes).unwrap_or_else(|e| panic!("{what}: not UTF-8: {e}"));
    if let Some(c) = text.chars().find(|&c| hidden(c)) {
        panic!("{what}: raw {c:?} in {:?}", &text[..text.len().min(300)]);
    }
}

fn assert_xml(what: &str, svg: &str) {
    assert_plain(what, svg.as_bytes());
    let mut opt = resvg::usvg::Options::default();
    opt.fontdb_mut().load_system_fonts();
    if let Err(e) = resvg::usvg::Tree::from_str(svg, &opt) {
        panic!("{what}: not well-formed: {e}");
    }
}

/// Every writer (tables, errors, JSON, CSV, SVG chart, storyboard, HTML, DOT) given names of every
/// awkward kind: output well-formed for its format, the terminal receiving no raw control or
/// invisible character, and the plan file keeping the name exactly.
#[test]
fn awkward_names_reach_every_writer_well_formed() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("awkward");
    std::fs::create_dir_all(&dir).unwrap();
    let names = [
        "ctl \u{1}\u{1b}[31mred\u{7}\r\n\t\u{7f}\u{85}".to_string(),
        "tumble\\".to_string(),
        "quotes \" ' `".to_string(),
        "<b>&amp;</b> ]]> <!--".to_string(),
        "line\u{2028}sep\u{2029}".to_string(),
        "\u{202e}RTL\u{200f}\u{2066}iso\u{2069}\u{feff}".to_string(),
        "long ".to_string() + &"é".repeat(10_000),
    ];
    let task_text = std::fs::read_to_string(example("plans/slide.toml")).unwrap();
    let mut task: toml::Value = toml::from_str(&task_text).unwrap();
    task["object"]["model"] = example("models/cuboid_2x2x1.obj").into();
    let script_text =
        std::fs::read_to_string(example("examples/scripts/tumble_pinch.toml")).unwrap();
    let mut script: toml::Value = toml::from_str(&script_text).unwrap();
    script["object"]["model"] = example("models/cuboid_1x1x2.obj").into();
    for (i, name) in names.iter().enumerate() {
        let what = |w: &str| format!("name {i}, {w}");
        task["name"] = name.clone().into();
        let t = dir.join(format!("task{i}.toml"));
        std::fs::write(&t, toml::to_string(&task).unwrap()).unwrap();
        let plan = dir.join(format!("plan{i}.json"));
        let dot = dir.join(format!("search{i}.dot"));
        let (t, p, d) = (
            t.to_str().unwrap(),
            plan.to_str().unwrap(),
            dot.to_str().unwrap(),
        );
        // Table on stdout, plan file; then JSON on stdout.
        let o = run(&["plan", t, "-o", p, "--dot", d]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert_plain(&what("plan table"), &o.stdout);
        // The name is on the table's first line, whatever line breaks it holds.
        let first = String::from_utf8_lossy(&o.stdout)
            .lines()
            .next()
            .unwrap_or("")
            .to_string();
        assert!(
            first.ends_with(": 2 steps"),
            "{}: {first:?}",
            what("plan table")
        );
        assert_plain(&what("plan messages"), &o.stderr);
        let o = run(&["plan", t]);
        assert_plain(&what("plan JSON"), &o.stdout);
        let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(
            json["task"].as_str(),
            Some(name.as_str()),
            "the name is kept"
        );
        let file: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&plan).unwrap()).unwrap();
        assert_eq!(file["task"], json["task"], "the file keeps the name too");
        // DOT: the label is one quoted string that ends where the line does.
        let dot_text = std::fs::read_to_string(&dot).unwrap();
        assert_plain(&what("DOT"), dot_text.as_bytes());
        let label = dot_text.lines().nth(1).unwrap();
        let inner = label
            .strip_prefix("    label = \"")
            .and_then(|l| l.strip_suffix('"'))
            .unwrap_or_else(|| panic!("{label}"));
        let mut escaped = false;
        for c in inner.chars() {
            assert!(escaped || c != '"', "an unescaped quote in {label}");
            escaped = !escaped && c == '\\';
        }
        assert!(!escaped, "the string ends inside an escape: {label}");
        // Verify's lines, the storyboard and the viewer.
        let o = run(&["verify", p, "--task", t]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let svg = dir.join(format!("story{i}.svg"));
        let html = dir.join(format!("view{i}.html"));
        for out in [&svg, &html] {
            let o = run(&["show", p, "-o", out.to_str().unwrap()]);
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            assert_plain(&what("show message"), &o.stderr);
        }
        assert_xml(&what("storyboard"), &std::fs::read_to_string(&svg).unwrap());
        let page = std::fs::read_to_string(&html).unwrap();
        // The embedded three.js is indented with tabs: whitespace, not a name's control.
        assert_plain(&what("viewer"), page.replace('\t', " ").as_bytes());
        let title = &page[page.find("<title>").unwrap() + 7..page.find("</title>").unwrap()];
        assert!(
            !title.contains('<') && title.chars().count() < 300,
            "{title}"
        );
        // A script: the step table, the sweep's table, CSV and chart.
        script["name"] = name.clone().into();
        let s = dir.join(format!("script{i}.toml"));
        std::fs::write(&s, toml::to_string(&script).unwrap()).unwrap();
        let s = s.to_str().unwrap();
        let o = run(&[
            "run",
            s,
            "-o",
            dir.join(format!("run{i}.json")).to_str().unwrap(),
        ]);
        assert!(o.status.code() != Some(2), "{}", stderr(&o));
        assert_plain(&what("run table"), &o.stdout);
        let (csv, chart) = (
            dir.join(format!("sweep{i}.csv")),
            dir.join(format!("sweep{i}.svg")),
        );
        let o = run(&[
            "sweep",
            s,
            "--steps",
            "4",
            "--csv",
            csv.to_str().unwrap(),
            "--svg",
            chart.to_str().unwrap(),
        ]);
        assert!(o.status.code() != Some(2), "{}", stderr(&o));
        assert_plain(&what("sweep table"), &o.stdout);
        assert_plain(&what("sweep CSV"), &std::fs::read(&csv).unwrap());
        assert_xml(
            &what("sweep chart"),
            &std::fs::read_to_string(&chart).unwrap(),
        );
    }
    // File names reach tables and errors: a scene whose file name holds controls, and one missing.
    let scene_path = dir.join("scene \u{1b}[2J\u{202e}.toml");
    std::fs::write(&scene_path, pinch_text()).unwrap();
    let o = run(&["modes", scene_path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_plain("modes table", &o.stdout);
    let missing = dir.join("missing \u{7}\u{2028}.toml");
    let o = run(&["plan", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert_plain("error line", &o.stderr);
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    let o = run(&["\u{1b}[31mnot-a-command"]);
    assert_eq!(o.status.code(), Some(2));
    assert_plain("usage error", &o.stderr);
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    let o = run(&["plan"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
}

/// Help and version that cannot be written (a full device) are an error, not a success.
#[test]
fn help_to_a_full_device_is_exit_2() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // no /dev/full on this system
    };
    for args in [vec!["--help"], vec!["plan", "--help"], vec!["--version"]] {
        let o = bin()
            .args(&args)
            .stdout(full.try_clone().unwrap())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    }
}

/// Inputs the fuzz targets (`fuzz/`) found, kept as regressions: each is refused with exit 2 and
/// one line. (`urdf_error_quotes_newlines.urdf`: quick-xml's message quoted the input across a
/// line break.)
#[test]
fn fuzz_findings_stay_fixed() {
    let dir = PathBuf::from(example("tests/fixtures/fuzz"));
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let o = run(&["inspect", path.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", path.display());
        assert_eq!(err.lines().count(), 1, "{}: {err}", path.display());
        n += 1;
    }
    assert!(n >= 1);
}

/// A copy of some of `plans/`'s tasks in a fresh directory (model paths made absolute).
fn task_dir(name: &str, tasks: &[&str]) -> PathBuf {
    let root = env!("CARGO_MANIFEST_DIR");
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for t in tasks {
        let text = std::fs::read_to_string(format!("{root}/plans/{t}.toml")).unwrap();
        let text = text.replace("\"../models/", &format!("\"{root}/models/"));
        std::fs::write(dir.join(format!("{t}.toml")), text).unwrap();
    }
    dir
}

#[test]
fn batches_plan_in_parallel_and_check_against_expected_plans() {
    let dir = task_dir("batch_tasks", &["slide", "tumble", "yaw_change"]);
    let out = dir.with_file_name("batch_out");
    let _ = std::fs::remove_dir_all(&out);
    let (d, o) = (dir.to_str().unwrap(), out.to_str().unwrap());
    let p = run(&["plan", d, "--out-dir", o, "--json"]);
    assert_eq!(p.status.code(), Some(0), "{}", stderr(&p));
    let summary: serde_json::Value = serde_json::from_slice(&p.stdout).unwrap();
    let on_disk: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary, on_disk);
    assert_eq!(summary["found"], 3);
    // Independent of the summary: every plan written verifies against its task.
    for t in ["slide", "tumble", "yaw_change"] {
        let plan = out.join(format!("{t}.plan.json"));
        let task = dir.join(format!("{t}.toml"));
        let v = run(&[
            "verify",
            plan.to_str().unwrap(),
            "--task",
            task.to_str().unwrap(),
        ]);
        assert_eq!(v.status.code(), Some(0), "{t}: {}", stderr(&v));
    }
    // One job of two takes every second task.
    let half = dir.with_file_name("batch_half");
    let _ = std::fs::remove_dir_all(&half);
    let s = run(&[
        "plan",
        d,
        "--out-dir",
        half.to_str().unwrap(),
        "--shard",
        "2/2",
    ]);
    assert_eq!(s.status.code(), Some(0), "{}", stderr(&s));
    assert!(half.join("tumble.plan.json").exists());
    assert!(!half.join("slide.plan.json").exists() && !half.join("yaw_change.plan.json").exists());

    // No expected plans yet: exit 1; --bless writes them; then the check passes.
    let c = run(&["check", d]);
    assert_eq!(c.status.code(), Some(1), "{}", stderr(&c));
    assert!(String::from_utf8_lossy(&c.stdout).contains("new"));
    let b = run(&["check", d, "--bless"]);
    assert_eq!(b.status.code(), Some(0), "{}", stderr(&b));
    let c = run(&["check", d, "--json"]);
    assert_eq!(c.status.code(), Some(0), "{}", stderr(&c));
    let records: serde_json::Value = serde_json::from_slice(&c.stdout).unwrap();
    assert_eq!(records["regressed"], 0);
    assert!(
        records["records"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["verdict"] == "same")
    );

    // A tampered expected plan (a step 1 cm off) is a regression, named per task.
    let expected = dir.join("tumble.plan.json");
    let mut plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&expected).unwrap()).unwrap();
    let x = plan["steps"][1]["pose"]["position"][0].as_f64().unwrap();
    plan["steps"][1]["pose"]["position"][0] = (x + 0.01).into();
    std::fs::write(&expected, serde_json::to_string_pretty(&plan).unwrap()).unwrap();
    let c = run(&["check", d]);
    assert_eq!(c.status.code(), Some(1), "{}", stderr(&c));
    let err = stderr(&c);
    assert!(err.contains("tumble: step 1: position"), "{err}");
    assert!(!err.contains("slide:"), "{err}");

    // A bad task among good ones: reported on its own line, the others still planned, exit 2.
    std::fs::write(dir.join("broken.toml"), "name = 3\n").unwrap();
    let bad = dir.with_file_name("batch_bad");
    let _ = std::fs::remove_dir_all(&bad);
    let p = run(&["plan", d, "--out-dir", bad.to_str().unwrap()]);
    assert_eq!(p.status.code(), Some(2), "{}", stderr(&p));
    assert!(stderr(&p).contains("broken: error:"), "{}", stderr(&p));
    assert!(bad.join("slide.plan.json").exists() && !bad.join("broken.plan.json").exists());

    // Several tasks without --out-dir, and a malformed shard, are usage errors.
    for args in [
        vec!["plan", d],
        vec!["plan", d, "--out-dir", o, "--shard", "3/2"],
        vec!["check", d, "--shard", "0/4"],
    ] {
        let e = run(&args);
        assert_eq!(e.status.code(), Some(2), "{args:?}");
        assert_eq!(
            stderr(&e).trim().lines().count(),
            1,
            "{args:?}: {}",
            stderr(&e)
        );
    }
}

#[test]
fn plan_and_verify_report_as_json() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = temp_file("json_slide.plan.json", "");
    std::fs::remove_file(&out).unwrap();
    let o = out.to_str().unwrap();
    let p = run(&[
        "plan",
        &format!("{root}/plans/slide.toml"),
        "-o",
        o,
        "--json",
    ]);
    assert_eq!(p.status.code(), Some(0), "{}", stderr(&p));
    let report: serde_json::Value = serde_json::from_slice(&p.stdout).unwrap();
    assert_eq!(report["status"], "found");
    assert_eq!(
        report["search"]["lp_solves"],
        report["summary"]["lp_solves"]
    );
    let v = run(&["verify", o, "--json"]);
    assert_eq!(v.status.code(), Some(0), "{}", stderr(&v));
    let r: serde_json::Value = serde_json::from_slice(&v.stdout).unwrap();
    assert_eq!(
        (r["verified"].clone(), r["problems"].clone()),
        (true.into(), serde_json::json!([]))
    );
    // A tampered step is a record naming the step.
    let mut plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let z = plan["steps"][1]["stability"].as_f64().unwrap();
    plan["steps"][1]["stability"] = (z * 2.0).into();
    std::fs::write(&out, serde_json::to_string_pretty(&plan).unwrap()).unwrap();
    let v = run(&["verify", o, "--json"]);
    assert_eq!(v.status.code(), Some(1));
    let r: serde_json::Value = serde_json::from_slice(&v.stdout).unwrap();
    assert_eq!(r["verified"], false);
    assert!(
        r["problems"]
            .as_array()
            .unwrap()
            .iter()
            .any(|p| p["field"] == "steps[1]"),
        "{r}"
    );
    // No plan: exit 1, with the reason in the report.
    let w = run(&[
        "plan",
        &format!("{root}/plans/too_weak.toml"),
        "-o",
        o,
        "--json",
    ]);
    assert_eq!(w.status.code(), Some(1));
    let report: serde_json::Value = serde_json::from_slice(&w.stdout).unwrap();
    assert_eq!(report["summary"]["no_plan"]["reason"], "infeasible");
    assert!(report["summary"]["cost"].is_null());
    // run: the table's rows, one per step of the plan file written.
    let r = run(&[
        "run",
        &format!("{root}/examples/scripts/tumble_pinch.toml"),
        "-o",
        o,
        "--json",
    ]);
    assert_eq!(r.status.code(), Some(1), "{}", stderr(&r));
    let report: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let rows = report["steps"].as_array().unwrap();
    assert_eq!(rows.len(), plan["steps"].as_array().unwrap().len());
    for (row, step) in rows.iter().zip(plan["steps"].as_array().unwrap()) {
        assert_eq!(row["modes"], step["modes"]);
        assert_eq!(row["stability"], step["stability"]);
    }
}

/// A plan whose search ended the whole-lattice phase on its own budget says so, in the table and
/// in the JSON report, beside a bound that is below its cost (`regrasp_cube_end_over_end`, whose
/// relocation the lattice-only A* cannot count, so it does not close the gap either); one whose
/// search closed its gap says nothing.
#[test]
fn a_plan_whose_gap_stayed_open_says_the_search_stopped_early() {
    let out =
        PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("regrasp_cube_end_over_end.plan.json");
    let o = run(&[
        "plan",
        &example("plans/regrasp_cube_end_over_end.toml"),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        table.contains(
            "search stopped early: the whole lattice was searched for 2000 more expansions"
        ),
        "{table}"
    );
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let s = &plan["summary"];
    assert!(s["cost_lower_bound"].as_f64().unwrap() < 0.999 * s["cost"].as_f64().unwrap());
    let o = run(&[
        "plan",
        &example("plans/regrasp_cube_end_over_end.toml"),
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]);
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        report["stopped_early"]
            .as_str()
            .is_some_and(|s| s.contains("2000 more expansions")),
        "{report}"
    );
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("tumble_gap.plan.json");
    let o = run(&[
        "plan",
        &example("plans/tumble.toml"),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!String::from_utf8_lossy(&o.stdout).contains("stopped early"));
}

/// What a fresh user's scripts and scenes showed, fixed: a near-zero stability is 0 for both
/// strategies (a low-friction scene of 3-edge cones was 1.4e-9 N "stable" with one, 0 with the
/// other); a finger carrying less than the solver's tolerance has no friction use (it read 222%);
/// a step the default stiffnesses cannot hold (a 1e12 kg cube) says to raise them, with forces
/// shown in scientific notation; `verify` given a TOML file says what it is.
#[test]
fn a_fresh_users_extremes_read_right() {
    let scene = r#"cone_edges = 3
[object]
mass = 0.5
inertia = [[0.002, 0, 0], [0, 0.002, 0], [0, 0, 0.003]]
[[environment]]
point = [0.1, 0.1, -0.05]
normal = [0, 0, 1]
friction = 0.05
velocity = [0, -0.2, 0]
[[environment]]
point = [0.1, -0.1, -0.05]
normal = [0, 0, 1]
friction = 0.05
velocity = [0, -0.2, 0]
[[environment]]
point = [-0.1, 0.0, -0.05]
normal = [0, 0, 1]
friction = 0.05
velocity = [0, -0.2, 0]
[[fingers]]
point = [0.0, 0.1, 0.0]
normal = [0, -1, 0]
friction = 0.05
max_normal_force = 5
[[fingers]]
point = [0.1, 0.0, 0.0]
normal = [-1, 0, 0]
friction = 0.05
max_normal_force = 5
"#;
    let p = temp_file("lowfric_3edges.toml", scene);
    for strategy in ["lazy", "full"] {
        let o = run(&["modes", p.to_str().unwrap(), "--strategy", strategy]);
        let out = String::from_utf8_lossy(&o.stdout).to_string();
        assert_eq!(o.status.code(), Some(1), "{strategy}: {out}");
        assert!(out.contains("stability 0.000"), "{strategy}: {out}");
    }
    let cube = |mass: &str, limit: &str| {
        format!(
            "name = \"cube\"\n[object]\nmodel = \"{}\"\nmass = {mass}\n[environment]\n\
             gravity = 9.8\nfriction = 0.3\n[fingers]\nfriction = 0.5\nmax_normal_force = {limit}\n\
             points = [[0.0, 1.0, 0.5], [0.0, -1.0, 0.5], [-1.0, 0.0, 0.8]]\n[start]\n\
             down = [0.0, 0.0, -1.0]\nposition = [0.0, 0.0]\n[[motion]]\nprimitive = \"tumble\"\n\
             down = [1.0, 0.0, 0.0]\nsubsteps = 3\n",
            example("models/cube_2m.obj")
        )
    };
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli");
    let light = temp_file("cube_1kg.toml", &cube("1", "100"));
    let plan = dir.join("cube_1kg.plan.json");
    run(&["run", light.to_str().unwrap(), "-o", plan.to_str().unwrap()]);
    let file: serde_json::Value = serde_json::from_slice(&std::fs::read(&plan).unwrap()).unwrap();
    for step in file["steps"].as_array().unwrap() {
        for f in step["execution"]["forces"].as_array().unwrap() {
            let (n, t) = (
                f["normal"].as_f64().unwrap(),
                f["tangential"].as_f64().unwrap(),
            );
            if n < 1e-4 && t < 1e-4 {
                assert_eq!(f["friction_use"].as_f64(), Some(0.0), "{f}");
            }
        }
    }
    let heavy = temp_file("cube_1e12kg.toml", &cube("1e12", "1e14"));
    let plan = dir.join("cube_1e12kg.plan.json");
    run(&["run", heavy.to_str().unwrap(), "-o", plan.to_str().unwrap()]);
    let o = run(&["execute", plan.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("raise them (`[execution]`)"), "{out}");
    assert!(out.contains("force command 9.50e13 N"), "{out}");
    let o = run(&["verify", light.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("this is a task or script (TOML)"),
        "{}",
        stderr(&o)
    );
}

/// A script given where a task is expected says it is a script; a failed plan whose steps all have
/// modes names the first step below the required stability.
#[test]
fn scripts_are_not_tasks_and_failed_plans_name_their_step() {
    let script = example("examples/scripts/walk_pivot.toml");
    for args in [
        vec!["plan", script.as_str()],
        vec!["verify", "--task", script.as_str(), "plans/slide.plan.json"],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(
            stderr(&o).contains("this is a script (it has `[[motion]]`)"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
    // Every instant has modes, but below a required stability of 1000.
    let text = std::fs::read_to_string(example("examples/scripts/slide_pinch.toml"))
        .unwrap()
        .replace(
            "../../models/",
            &format!("{}/models/", env!("CARGO_MANIFEST_DIR")),
        );
    let text = if text.contains("[analysis]") {
        text.replace("[analysis]", "[analysis]\nmin_stability = 1000.0")
    } else {
        format!("{text}\n[analysis]\nmin_stability = 1000.0\n")
    };
    let p = temp_file("too_demanding.toml", &text);
    let plan = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("too_demanding.plan.json");
    let o = run(&["run", p.to_str().unwrap(), "-o", plan.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let o = run(&["verify", plan.to_str().unwrap()]);
    let out = format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o));
    assert!(
        out.contains("status is no_plan: step 0 is below the required stability 1000"),
        "{out}"
    );
}
