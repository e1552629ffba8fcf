//! `graspless show`: the viewer (HTML) and the storyboard (SVG) of every plan `plan` and `run` write,
//! checked as a person sees them: the storyboard rendered with resvg, the viewer in headless Chromium
//! (software WebGL), and the pixels inspected.
//!
//! The Chromium tests need `/usr/bin/chromium` (Debian package `chromium`, which `.ci/run` installs);
//! without it they are skipped with a message, except under `CI=true`, where they fail.
//! `GRASPLESS_SCREENSHOTS=DIR` also writes the screenshots to DIR (the README's pictures are made so).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use graspless::show::colour::{FORCE, NOT_EXECUTING, POSITION, Rgb};
use resvg::tiny_skia::Pixmap;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_graspless")
}

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("show");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn graspless(args: &[&str]) -> Output {
    Command::new(bin()).args(args).output().unwrap()
}

fn show(plan: &Path, out: &Path) -> String {
    let o = graspless(&["show", plan.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "show {}: {}",
        plan.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    std::fs::read_to_string(out).unwrap()
}

/// Every plan file in `plans/` and the plans `run` writes for the example scripts (one of which,
/// `tumble_pinch`, is a `no_plan` plan with a failing instant).
fn all_plans() -> Vec<PathBuf> {
    let mut plans: Vec<PathBuf> = common::project_files("plans", Some("json"));
    for script in common::project_files("examples/scripts", Some("toml")) {
        let name = script.file_stem().unwrap().to_str().unwrap().to_string();
        let out = tmp(&format!("{name}.plan.json"));
        let o = graspless(&["run", script.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert!(matches!(o.status.code(), Some(0 | 1)), "run {name}");
        plans.push(out);
    }
    // A script whose instants are stable but below its required stability: a `no_plan` whose failing
    // steps have stability values.
    let script = std::fs::read_to_string(format!(
        "{}/examples/scripts/slide_pinch.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
    .replace(
        "../../models/",
        &format!("{}/models/", env!("CARGO_MANIFEST_DIR")),
    );
    let demanding = tmp("demanding.toml");
    std::fs::write(
        &demanding,
        format!("{script}\n[analysis]\nmin_stability = 50.0\n"),
    )
    .unwrap();
    let out = tmp("demanding.plan.json");
    let o = graspless(&[
        "run",
        demanding.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    plans.push(out);
    plans
}

/// `plans/tumble.plan.json` -> `tumble`.
fn plan_name(plan: &Path) -> String {
    plan.file_name()
        .unwrap()
        .to_string_lossy()
        .replace(".plan.json", "")
}

fn near(p: &[u8], c: Rgb, tol: i32) -> bool {
    (i32::from(p[0]) - i32::from(c.0)).abs() <= tol
        && (i32::from(p[1]) - i32::from(c.1)).abs() <= tol
        && (i32::from(p[2]) - i32::from(c.2)).abs() <= tol
}

/// Pixels (RGBA) with `x < x1` and `y0 <= y < y1` that satisfy `f`.
fn count(pix: &Pixmap, x1: u32, (y0, y1): (u32, u32), f: impl Fn(&[u8]) -> bool) -> usize {
    let w = pix.width() as usize;
    pix.data()
        .chunks(4)
        .enumerate()
        .filter(|(i, p)| ((i % w) as u32) < x1 && (y0..y1).contains(&((i / w) as u32)) && f(p))
        .count()
}

#[test]
fn every_plan_is_drawn_small_offline_and_deterministic() {
    for plan in all_plans() {
        let name = plan_name(&plan);
        let html = show(&plan, &tmp(&format!("{name}.html")));
        let svg = show(&plan, &tmp(&format!("{name}.svg")));
        assert!(html.len() < 2 << 20, "{name}: HTML {} bytes", html.len());
        // Self-contained: nothing is fetched (no external scripts, styles, images or fonts).
        for needle in [
            "src=\"http",
            "href=\"http",
            "<link",
            "import(",
            "url(http",
            "fetch(",
        ] {
            assert!(!html.contains(needle), "{name}: HTML contains {needle}");
        }
        assert!(
            html.contains("Copyright © 2010-2026 three.js authors"),
            "{name}: licence"
        );
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
        // Byte-identical on a second run.
        assert_eq!(
            html,
            show(&plan, &tmp(&format!("{name}.again.html"))),
            "{name}"
        );
        assert_eq!(
            svg,
            show(&plan, &tmp(&format!("{name}.again.svg"))),
            "{name}"
        );
    }
}

#[test]
fn malformed_plans_exit_2_with_one_line() {
    let good = std::fs::read_to_string(format!(
        "{}/plans/tumble.plan.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let cases = [
        (
            "truncated",
            good[..good.len() / 2].to_string(),
            "EOF while parsing",
        ),
        (
            "format",
            good.replace("graspless-plan/3", "graspless-plan/9"),
            "format",
        ),
        (
            "vertex",
            good.replacen(
                "\"vertices\": [\n          2,\n          3",
                "\"vertices\": [\n          2,\n          99",
                1,
            ),
            "vertex 99",
        ),
    ];
    for (what, text, want) in cases {
        let p = tmp(&format!("bad_{what}.plan.json"));
        std::fs::write(&p, &text).unwrap();
        let o = graspless(&[
            "show",
            p.to_str().unwrap(),
            "-o",
            tmp("bad.html").to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{what}: {err}");
        assert_eq!(err.lines().count(), 1, "{what}: {err}");
        assert!(err.contains(want), "{what}: {err}");
    }
    // Numbers a picture cannot draw.
    let json: serde_json::Value = serde_json::from_str(&good).unwrap();
    type Edit = fn(&mut serde_json::Value);
    let edits: [(&str, Edit, &str); 5] = [
        (
            "far",
            |j| {
                for v in j["object"]["vertices"].as_array_mut().unwrap() {
                    for c in v.as_array_mut().unwrap() {
                        *c = (c.as_f64().unwrap() * 1e7).into();
                    }
                }
            },
            // The hull lies 1e7 m out with the inertia of a 1 m object: beyond 1e6 radii of gyration.
            "object.vertices: lies 1.000e7 m from the centre of mass",
        ),
        (
            "limit",
            |j| j["analysis"]["max_normal_force"] = 0.0.into(),
            "analysis.max_normal_force",
        ),
        (
            "rotation",
            |j| j["steps"][2]["pose"]["quaternion"] = serde_json::json!([0, 0, 0, 0]),
            "steps[2].pose.quaternion",
        ),
        (
            "over",
            |j| j["steps"][1]["commanded_normal_forces"][0] = 99.0.into(),
            "above the force limit 10 N",
        ),
        (
            "force",
            |j| j["steps"][1]["commanded_normal_forces"][0] = (-1.0).into(),
            "steps[1].commanded_normal_forces",
        ),
    ];
    for (what, edit, want) in edits {
        let mut j = json.clone();
        edit(&mut j);
        let p = tmp(&format!("bad_{what}.plan.json"));
        std::fs::write(&p, serde_json::to_string(&j).unwrap()).unwrap();
        let o = graspless(&[
            "show",
            p.to_str().unwrap(),
            "-o",
            tmp("bad.svg").to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{what}: {err}");
        assert_eq!(err.lines().count(), 1, "{what}: {err}");
        assert!(err.contains(want), "{what}: {err}");
    }
    let plan = format!("{}/plans/tumble.plan.json", env!("CARGO_MANIFEST_DIR"));
    let o = graspless(&["show", &plan, "-o", tmp("tumble.png").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--format"));
}

fn render_svg(svg: &str) -> Pixmap {
    let mut opt = resvg::usvg::Options::default();
    opt.fontdb_mut().load_system_fonts();
    let tree = resvg::usvg::Tree::from_str(svg, &opt).unwrap();
    let size = tree.size().to_int_size();
    let mut pix = Pixmap::new(size.width(), size.height()).unwrap();
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pix.as_mut(),
    );
    pix
}

/// The storyboard as resvg draws it: one panel per motion, the object shaded in each, fingers in
/// their mode colours, the failing instant's panel framed in red.
#[test]
fn storyboards_render_with_objects_and_mode_colours() {
    for plan in all_plans() {
        let name = plan_name(&plan);
        let text = std::fs::read_to_string(&plan).unwrap();
        let json: serde_json::Value = serde_json::from_str(&text).unwrap();
        let steps = json["steps"].as_array().unwrap();
        let svg = show(&plan, &tmp(&format!("{name}.svg")));
        let pix = render_svg(&svg);
        if let Some(dir) = std::env::var_os("GRASPLESS_SCREENSHOTS") {
            pix.save_png(Path::new(&dir).join(format!("{name}.storyboard.png")))
                .unwrap();
        }
        // Panels start below the title and legend (92 px).
        let (w, top) = (pix.width(), 92);
        let motions = steps
            .last()
            .map_or(0, |s| s["motion"]["index"].as_u64().unwrap() + 1);
        let panels = svg.matches("<g><rect").count() as u64;
        assert_eq!(panels, motions, "{name}: one panel per motion");
        if steps.is_empty() {
            assert!(svg.contains("no plan was found"), "{name}");
            continue;
        }
        // Shaded object faces: blue-grey pixels, a good share of each panel.
        let object = count(&pix, w, (top, u32::MAX), |p| {
            p[2] > p[0] + 12 && p[2] > 120 && p[0] > 70 && p[0] < 215 && p[0].abs_diff(p[1]) < 30
        });
        // A slender object (the 1 m x 5 cm bar) covers less of its panel: scale by its aspect.
        let verts = json["object"]["vertices"].as_array().unwrap();
        let extent = |k: usize| {
            let c = verts.iter().map(|v| v[k].as_f64().unwrap());
            c.clone().fold(f64::MIN, f64::max) - c.fold(f64::MAX, f64::min)
        };
        let e = [extent(0), extent(1), extent(2)];
        let aspect =
            e.iter().cloned().fold(f64::MAX, f64::min) / e.iter().cloned().fold(0.0, f64::max);
        // A non-convex object's hull faces that bridge gaps are drawn faint, not shaded.
        let solid = if json["object"]["material"].is_array() {
            0.8
        } else {
            1.0
        };
        let need = (4000.0 * motions as f64 * (5.0 * aspect).min(1.0) * solid) as u64;
        assert!(
            object as u64 > need,
            "{name}: {object} object pixels for {motions} panels"
        );
        let uses = |mode: &str| {
            steps.iter().any(|s| {
                s["modes"]
                    .as_array()
                    .is_some_and(|m| m.iter().any(|v| v == mode))
            })
        };
        let force = count(&pix, w, (top, u32::MAX), |p| near(p, FORCE, 40));
        let position = count(&pix, w, (top, u32::MAX), |p| near(p, POSITION, 40));
        // A finger on a hidden face is drawn faded with a dashed outline: 20-40 pixels of its colour
        // (a plan without the mode has none: 0 pixels on every plan measured).
        assert_eq!(
            uses("force"),
            force > 15,
            "{name}: {force} force-coloured pixels"
        );
        assert_eq!(
            uses("position"),
            position > 15,
            "{name}: {position} position-coloured pixels"
        );
        // A step fails without admissible modes or below the required stability (and at 0).
        let min = json["analysis"]["min_stability"].as_f64().unwrap();
        let fails = steps.iter().any(|s| {
            s["stability"]
                .as_f64()
                .is_none_or(|z| !(z > 0.0 && z >= min - 1e-9))
        });
        let red = count(&pix, w, (top, u32::MAX), |p| {
            p[0] > 180 && p[1] < 60 && p[2] < 60
        });
        eprintln!(
            "{name}: object {object} force {force} position {position} red {red} panels {panels}"
        );
        assert_eq!(
            fails,
            red > 400,
            "{name}: failing panel framed in red ({red} red pixels)"
        );
        // Steps the execution model says do not execute: a brown bar and caption in their panel.
        let not_executing = steps
            .iter()
            .any(|s| s["execution"]["executes"] == serde_json::json!(false));
        let brown = count(&pix, w, (top, u32::MAX), |p| near(p, NOT_EXECUTING, 12));
        assert_eq!(
            not_executing,
            brown > 30,
            "{name}: {brown} brown pixels for steps that do not execute"
        );
    }
}

fn chromium() -> Option<PathBuf> {
    let path =
        PathBuf::from(std::env::var_os("GRASPLESS_CHROMIUM").unwrap_or("/usr/bin/chromium".into()));
    if path.exists() {
        return Some(path);
    }
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "CI needs {} for the viewer tests (.ci/run installs the Debian package `chromium`)",
        path.display()
    );
    eprintln!(
        "skipped: no {} (install the Debian package `chromium`)",
        path.display()
    );
    None
}

/// Open `url` in headless Chromium with software WebGL; returns the screenshot and the DOM after
/// the page has run.
fn open(chrome: &Path, url: &str, shot: &Path) -> (Pixmap, String) {
    let args = |profile: &Path| {
        vec![
            "--headless".to_string(),
            "--no-sandbox".into(),
            "--disable-gpu".into(),
            "--use-angle=swiftshader".into(),
            "--enable-unsafe-swiftshader".into(),
            "--disable-background-networking".into(),
            "--disable-component-update".into(),
            "--disable-sync".into(),
            "--no-first-run".into(),
            format!("--user-data-dir={}", profile.display()),
            "--window-size=1280,760".into(),
            "--virtual-time-budget=5000".into(),
        ]
    };
    let profile = tmp(&format!(
        "profile-{}",
        shot.file_stem().unwrap().to_str().unwrap()
    ));
    let o = Command::new(chrome)
        .args(args(&profile))
        .arg(format!("--screenshot={}", shot.display()))
        .arg(url)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "chromium: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let dom = Command::new(chrome)
        .args(args(&profile))
        .arg("--dump-dom")
        .arg(url)
        .output()
        .unwrap();
    assert!(dom.status.success());
    (
        Pixmap::load_png(shot).unwrap(),
        String::from_utf8_lossy(&dom.stdout).into_owned(),
    )
}

/// Playing moves the object between steps along the screw joining their poses: a tumble turns about
/// its edge, a pivot about its vertex, so no hull vertex dips below the table on the way (a straight
/// blend of position and orientation would sink a 90-degree tumble by a third of its size).
#[test]
fn playing_never_sinks_the_object_into_the_table() {
    let Some(chrome) = chromium() else { return };
    for name in [
        "tumble_then_slide",
        "pivot_walk",
        "tall_box_end_over_end",
        "wedge_flip",
    ] {
        let plan = PathBuf::from(format!(
            "{}/plans/{name}.plan.json",
            env!("CARGO_MANIFEST_DIR")
        ));
        let html = show(&plan, &tmp(&format!("{name}.play.html")));
        // Sample 20 fractions between every pair of steps and record the lowest vertex height.
        let probe = r#"<script>
window.addEventListener('load', () => {
  const v = window.grasplessViewer;
  let low = Infinity;
  for (let i = 0; i + 1 < v.steps; i++) for (let k = 0; k <= 20; k++) low = Math.min(low, v.lowestAt(i, k / 20));
  document.body.dataset.lowest = String(low / v.size);
});
</script></body>"#;
        let page = tmp(&format!("{name}.probe.html"));
        std::fs::write(&page, html.replace("</body>", probe)).unwrap();
        let (_, dom) = open(
            &chrome,
            &format!("file://{}", page.display()),
            &tmp(&format!("{name}.probe.png")),
        );
        let lowest: f64 = body_attr(&dom, "data-lowest")
            .unwrap_or_else(|| panic!("{name}: the probe did not run"))
            .parse()
            .unwrap();
        assert!(
            lowest > -1e-6,
            "{name}: a vertex reaches {lowest} object sizes below the table"
        );
        assert_eq!(body_attr(&dom, "data-errors"), Some("0"), "{name}");
    }
}

fn body_attr<'a>(dom: &'a str, name: &str) -> Option<&'a str> {
    let body = &dom[dom.find("<body")?..];
    let body = &body[..body.find('>')?];
    let at = body.find(&format!("{name}=\""))? + name.len() + 2;
    Some(&body[at..at + body[at..].find('"')?])
}

/// The viewer in a real browser: the object is drawn (not a blank page), `#step=0` and the last
/// step draw different pictures, the fragment selects the step, and the page reports no errors.
#[test]
fn viewer_draws_the_object_and_follows_the_step_fragment() {
    let Some(chrome) = chromium() else { return };
    let plans = [
        format!(
            "{}/plans/tumble_then_slide.plan.json",
            env!("CARGO_MANIFEST_DIR")
        ),
        tmp("tumble_pinch.plan.json").to_str().unwrap().to_string(),
    ];
    let script = format!(
        "{}/examples/scripts/tumble_pinch.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    graspless(&["run", &script, "-o", &plans[1]]);
    for plan in &plans {
        let plan = Path::new(plan);
        let name = plan_name(plan);
        let html = tmp(&format!("{name}.view.html"));
        show(plan, &html);
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(plan).unwrap()).unwrap();
        let last = json["steps"].as_array().unwrap().len() - 1;
        let mut views = Vec::new();
        for step in [0, last] {
            let shot = tmp(&format!("{name}.step{step}.png"));
            let url = format!("file://{}#step={step}", html.display());
            let (pix, dom) = open(&chrome, &url, &shot);
            if let Some(dir) = std::env::var_os("GRASPLESS_SCREENSHOTS") {
                std::fs::copy(
                    &shot,
                    Path::new(&dir).join(format!("{name}.viewer.step{step}.png")),
                )
                .unwrap();
            }
            assert_eq!(
                body_attr(&dom, "data-ready"),
                Some("1"),
                "{name}: page never drew"
            );
            assert_eq!(
                body_attr(&dom, "data-errors"),
                Some("0"),
                "{name}: page errors: {dom}"
            );
            assert_eq!(
                body_attr(&dom, "data-step"),
                Some(step.to_string().as_str()),
                "{name}"
            );
            // The 3D view is the left part of the page (the side panel is 430 px wide).
            let view_w = pix.width() - 430;
            let object = count(&pix, view_w, (0, u32::MAX), |p| {
                p[2] > p[0] + 25
                    && p[2] > 100
                    && p[0] > 60
                    && p[0] < 200
                    && p[0].abs_diff(p[1]) < 30
            });
            assert!(
                object > 15_000,
                "{name} step {step}: only {object} object pixels"
            );
            // Fingers in mode colours (grey at a failing instant, which has no modes), above the
            // legend (the bottom 80 px).
            let fingers = count(&pix, view_w, (0, pix.height() - 80), |p| {
                near(p, FORCE, 45) || near(p, POSITION, 45)
            });
            let has_modes = !json["steps"][step]["modes"].is_null();
            eprintln!("{name} step {step}: object {object} fingers {fingers}");
            assert_eq!(
                has_modes,
                fingers > 150,
                "{name} step {step}: {fingers} finger pixels"
            );
            views.push(pix);
        }
        let (a, b) = (&views[0], &views[1]);
        let differ = a
            .data()
            .chunks(4)
            .zip(b.data().chunks(4))
            .enumerate()
            .filter(|(i, (p, q))| {
                ((i % a.width() as usize) as u32) < a.width() - 430
                    && !near(p, Rgb(q[0], q[1], q[2]), 24)
            })
            .count();
        eprintln!("{name}: {differ} pixels differ between step 0 and step {last}");
        assert!(
            differ > 10_000,
            "{name}: step 0 and step {last} look alike ({differ} pixels differ)"
        );
    }
}

/// The viewer marks steps that do not execute in the execution model in brown (the details of the
/// step, its table cell, squares on the chart's axis): seen in the side panel of a plan with such
/// steps, and nowhere in the side panel of a plan whose steps all execute.
#[test]
fn viewer_marks_steps_that_do_not_execute() {
    let Some(chrome) = chromium() else { return };
    for (name, marked) in [
        ("urdf_cylinder_pivot_walk", true),
        ("tumble_then_slide", false),
    ] {
        let plan = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("plans")
            .join(format!("{name}.plan.json"));
        // The first step that does not execute (or step 0).
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
        let step = json["steps"]
            .as_array()
            .unwrap()
            .iter()
            .position(|s| s["execution"]["executes"] == serde_json::Value::Bool(false))
            .unwrap_or(0);
        assert_eq!(
            marked,
            step > 0,
            "{name}: first step that does not execute {step}"
        );
        let html = tmp(&format!("{name}.exec.html"));
        show(&plan, &html);
        let shot = tmp(&format!("{name}.exec.png"));
        let (pix, dom) = open(
            &chrome,
            &format!("file://{}#step={step}", html.display()),
            &shot,
        );
        assert_eq!(body_attr(&dom, "data-errors"), Some("0"), "{name}: {dom}");
        // In the side panel (the right 430 px): the 3D view's shaded force arrows come near brown.
        let is_brown = |p: &[u8]| near(p, NOT_EXECUTING, 20);
        let brown = count(&pix, pix.width(), (0, u32::MAX), is_brown)
            - count(&pix, pix.width() - 430, (0, u32::MAX), is_brown);
        eprintln!("{name} step {step}: {brown} brown pixels");
        assert_eq!(marked, brown > 100, "{name}: {brown} brown pixels");
    }
}

/// A non-convex object is drawn as it is: the storyboard shades only the real surface of a hull face
/// that bridges a gap (the T-block's top and bottom, the faces beside its stem) and draws the rest
/// faint and nearly clear, so the table shows through pixels that the same plan drawn as its hull
/// (its material removed) shades; through them its concave walls are seen (pixels shaded only with
/// the plan's `concave` triangles, 31% of the hull's today); the faint dashed hull edges appear.
#[test]
fn non_convex_objects_are_drawn_as_they_are() {
    let plan = Path::new(env!("CARGO_MANIFEST_DIR")).join("plans/t_block_push_turn.plan.json");
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    assert!(json["object"]["material"].is_array());
    assert!(!json["object"]["concave"].as_array().unwrap().is_empty());
    let concave = json["object"]
        .as_object_mut()
        .unwrap()
        .remove("concave")
        .unwrap();
    // Concave triangles without material are refused, naming the field.
    let mut odd = json.clone();
    odd["object"].as_object_mut().unwrap().remove("material");
    odd["object"]["concave"] = concave;
    let odd_plan = tmp("t_block_odd.plan.json");
    std::fs::write(&odd_plan, serde_json::to_string(&odd).unwrap()).unwrap();
    let o = graspless(&["verify", odd_plan.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.code() == Some(2) && err.contains("concave"),
        "{err}"
    );
    let flat_plan = tmp("t_block_flat.plan.json");
    std::fs::write(&flat_plan, serde_json::to_string(&json).unwrap()).unwrap();
    json["object"].as_object_mut().unwrap().remove("material");
    let hull_plan = tmp("t_block_hull.plan.json");
    std::fs::write(&hull_plan, serde_json::to_string(&json).unwrap()).unwrap();
    // Which pixels (below the header) show the object shaded.
    let shaded = |svg: &str| -> Vec<bool> {
        let pix = render_svg(svg);
        let w = pix.width() as usize;
        pix.data()
            .chunks(4)
            .enumerate()
            .map(|(i, p)| {
                i / w >= 92
                    && p[2] > p[0] + 12
                    && p[2] > 120
                    && p[0] > 70
                    && p[0] < 215
                    && p[0].abs_diff(p[1]) < 30
            })
            .collect()
    };
    let only = |a: &[bool], b: &[bool]| a.iter().zip(b).filter(|&(&x, &y)| x && !y).count();
    let real = show(&plan, &tmp("t_block_real.svg"));
    let hull = show(&hull_plan, &tmp("t_block_hull.svg"));
    assert!(
        real.contains(r#"stroke-dasharray="2.5 2""#)
            && !hull.contains(r#"stroke-dasharray="2.5 2""#)
    );
    let flat = show(&flat_plan, &tmp("t_block_flat.svg"));
    let (r, h, f) = (shaded(&real), shaded(&hull), shaded(&flat));
    let total = h.iter().filter(|&&x| x).count();
    // Where the hull bridges the gaps between the arms and the stem, the table shows through.
    let gaps = only(&h, &r);
    assert!(
        gaps as f64 > 0.05 * total as f64,
        "{gaps} of {total} hull pixels not shaded as it is"
    );
    // Through them the concave walls (the stem's sides under the arms) are seen.
    let walls = only(&r, &f);
    assert!(
        walls as f64 > 0.15 * total as f64,
        "{walls} pixels of concave walls ({total} shaded as the hull)"
    );
}
