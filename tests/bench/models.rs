//! Benchmark of model loading and scripted analysis: `cargo bench --bench models`.
//!
//! For every model in `models/`, a 5,000-sided cylinder and a jittered 99,500-triangle ball
//! (written to a temporary folder): the median time to load it and build its object (mesh reading,
//! mass properties, convex hull, faces, edges, material). For every script in `examples/scripts/`: the median time to
//! load, expand and analyse it (mode determination on every instant).

#[path = "../common/mod.rs"]
mod common;

use std::time::{Duration, Instant};

use graspless::geometry::MassSpec;
use graspless::io::load_object;
use graspless::plan::{Script, analyse};

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() {
    let quick = !std::env::args().any(|a| a == "--bench");
    let reps = if quick { 3 } else { 31 };
    println!("load and build each model (median of {reps})");
    println!(
        "{:<24} {:>10} {:>6} {:>6} {:>6}",
        "model", "ms", "verts", "faces", "edges"
    );
    // The models of `models/`, then meshes as users have them, written here: a 5,000-sided
    // cylinder and a jittered ball of 99,500 triangles.
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("models_bench");
    std::fs::create_dir_all(&dir).unwrap();
    let mut models: Vec<_> = common::project_files("models", None)
        .into_iter()
        .filter(|p| {
            p.extension()
                .is_some_and(|e| ["obj", "stl", "urdf"].contains(&&*e.to_string_lossy()))
        })
        .collect();
    let (v, t) = common::prism(5000, 0.06, 0.25);
    models.push(dir.join("cylinder_5000.obj"));
    std::fs::write(models.last().unwrap(), common::obj_text(&v, &t)).unwrap();
    let (v, t) = common::uv_sphere(250, 201, 0.02);
    models.push(dir.join("ball_99500.obj"));
    std::fs::write(models.last().unwrap(), common::obj_text(&v, &t)).unwrap();
    for p in models {
        let mut times = Vec::new();
        let mut counts = (0, 0, 0);
        for _ in 0..reps {
            let t = Instant::now();
            let (o, _) = load_object(&p, Some(MassSpec::Mass(1.0))).unwrap();
            times.push(t.elapsed());
            counts = (
                o.hull.vertices.len(),
                o.hull.faces.len(),
                o.hull.edges.len(),
            );
        }
        let name = p.file_name().unwrap().to_string_lossy();
        println!(
            "{:<24} {:>10.3} {:>6} {:>6} {:>6}",
            name,
            median(times).as_secs_f64() * 1e3,
            counts.0,
            counts.1,
            counts.2
        );
    }
    println!("\nload, expand and analyse each script (median of {reps})");
    println!("{:<24} {:>10} {:>6} {:>8}", "script", "ms", "steps", "LPs");
    for p in common::project_files("examples/scripts", None) {
        let mut times = Vec::new();
        let mut counts = (0, 0);
        for _ in 0..reps {
            let t = Instant::now();
            let (s, _) = Script::load(&p).unwrap();
            let plan = analyse(&s, &s.expand(None).unwrap()).unwrap();
            times.push(t.elapsed());
            counts = (plan.steps.len(), plan.summary.lp_solves);
        }
        let name = p.file_name().unwrap().to_string_lossy();
        println!(
            "{:<24} {:>10.3} {:>6} {:>8}",
            name,
            median(times).as_secs_f64() * 1e3,
            counts.0,
            counts.1
        );
    }
}
