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
