//! Benchmark of `show`: `cargo bench --bench show`.
//!
//! For every plan in `plans/`: the median time (over 20 runs, in process) of reading the plan and
//! writing the viewer (HTML) and the storyboard (SVG), their sizes, and beside them, in the same run,
//! the time of reading and verifying the same plan (`verify`), the command a user runs on it anyway.

#[path = "../common/mod.rs"]
mod common;

use std::time::Instant;

use graspless::show::{View, html, storyboard};
use graspless::verify::{load_plan, verify_plan};

const RUNS: usize = 20;

fn median_ms(mut f: impl FnMut() -> usize) -> (f64, usize) {
    let mut times = Vec::with_capacity(RUNS);
    let mut out = 0;
    for _ in 0..RUNS {
        let t = Instant::now();
        out = std::hint::black_box(f());
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    (times[RUNS / 2], out)
}

fn main() {
    println!("| plan | steps | html ms | html KB | svg ms | svg KB | verify ms |");
    println!("|---|---|---|---|---|---|---|");
    for path in common::project_files("plans", Some("json")) {
        let name = path
            .file_name()
            .unwrap()
            .to_string_lossy()
            .replace(".plan.json", "");
        let (html_ms, html_len) =
            median_ms(|| html(&View::of(&load_plan(&path).unwrap()).unwrap()).len());
        let (svg_ms, svg_len) =
            median_ms(|| storyboard(&View::of(&load_plan(&path).unwrap()).unwrap()).len());
        let (verify_ms, steps) = median_ms(|| {
            let plan = load_plan(&path).unwrap();
            assert!(verify_plan(&plan).is_empty() || plan.steps.is_empty());
            plan.steps.len()
        });
        println!(
            "| {name} | {steps} | {html_ms:.2} | {:.0} | {svg_ms:.2} | {:.1} | {verify_ms:.2} |",
            html_len as f64 / 1024.0,
            svg_len as f64 / 1024.0
        );
    }
}
