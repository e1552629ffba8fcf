//! Benchmark of the mode engine: `cargo bench --bench modes`.
//!
//! Prints, for each paper case, the median wall time of a full mode determination with the stability
//! LP posed over all 76 directions (`full`, the paper's formulation) and with lazy direction
//! generation (`lazy`, the default), on one thread; then the time of `graspless modes --json` on a
//! batch of 1,000 random scenes, with both strategies.

#[path = "../common/mod.rs"]
mod common;

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use graspless::io::{SceneSpec, load_scene};
use graspless::modes::{Analyzer, DetermineOptions, Strategy};

const CASES: &[&str] = &[
    "case1_push",
    "case1_pinch",
    "case1_drag",
    "case2_pinch",
    "case2_top_side",
    "case3_pinch_x",
    "case3_pinch_y",
];

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn time_case(name: &str, strategy: Strategy, reps: usize) -> (Duration, usize) {
    let path = format!("{}/examples/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let scene = load_scene(path.as_ref()).unwrap();
    let mut times = Vec::with_capacity(reps);
    let mut solves = 0;
    for _ in 0..reps {
        let t = Instant::now();
        // Building the analyzer (cones, scaling) is part of a determination.
        let d = Analyzer::new(scene.clone())
            .with_strategy(strategy)
            .determine(&DetermineOptions::default())
            .unwrap();
        times.push(t.elapsed());
        solves = d.lp_solves;
        std::hint::black_box(d);
    }
    (median(times), solves)
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` passes nothing and wants a quick run.
    let quick = !std::env::args().any(|a| a == "--bench");
    let reps = if quick { 3 } else { 41 };
    // One thread: the engine would otherwise evaluate each level of mode vectors in parallel.
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build_global()
        .expect("the global pool is built once, here");
    println!("mode determination per paper case (median of {reps}, one thread)");
    println!(
        "{:<16} {:>10} {:>7} {:>10} {:>7} {:>8}",
        "case", "full ms", "LPs", "lazy ms", "LPs", "speedup"
    );
    for name in CASES {
        let (full, full_lp) = time_case(name, Strategy::Full, reps);
        let (lazy, lazy_lp) = time_case(name, Strategy::Lazy, reps);
        println!(
            "{:<16} {:>10.3} {:>7} {:>10.3} {:>7} {:>7.1}x",
            name,
            ms(full),
            full_lp,
            ms(lazy),
            lazy_lp,
            full.as_secs_f64() / lazy.as_secs_f64()
        );
    }

    let count = if quick { 20 } else { 1000 };
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench_scenes");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut rng = common::Rng(0x5eed_0001);
    let mut files = Vec::with_capacity(count);
    for i in 0..count {
        let scene = common::random_box_scene(&mut rng, 2 + i % 2);
        let p = dir.join(format!("scene_{i:04}.json"));
        std::fs::write(&p, serde_json::to_string(&SceneSpec::from(&scene)).unwrap()).unwrap();
        files.push(p);
    }
    println!("\n`graspless modes --json` on {count} random scenes (2-3 fingers)");
    for strategy in ["full", "lazy"] {
        let t = Instant::now();
        let out = Command::new(env!("CARGO_BIN_EXE_graspless"))
            .args(["modes", "--json", "--strategy", strategy])
            .args(&files)
            .output()
            .unwrap();
        let elapsed = t.elapsed();
        assert!(
            out.status.code().is_some_and(|c| c <= 1),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let lines = out.stdout.iter().filter(|b| **b == b'\n').count();
        println!(
            "  {strategy:<5} {:>8.2} s  ({lines} reports)",
            elapsed.as_secs_f64()
        );
    }
}
