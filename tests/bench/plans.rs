//! Benchmark of the planner: `cargo bench --bench plans`.
//!
//! Plans every task in `plans/` (wall time, states expanded, LP solves), then the `tumble` task with
//! generated candidate grids 1-4 and with 3 fingers instead of 2 (grid 1; grid 2 took 228 s and is
//! left out), to show how the search grows.

#[path = "../common/mod.rs"]
mod common;

use std::path::Path;
use std::time::Instant;

use graspless::io::{TaskSpec, parse, read_text};
use graspless::planner::{Task, plan};

fn run(task: &Task) -> (f64, usize, usize, bool, usize) {
    let t = Instant::now();
    let (p, r) = plan(task, &mut |_| {}).unwrap();
    (
        t.elapsed().as_secs_f64(),
        r.stats.expanded,
        r.stats.lp_solves,
        p.status == graspless::plan::PlanStatus::Found,
        task.candidates.len(),
    )
}

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("plans");
    let tasks = common::project_files("plans", Some("toml"));
    println!("planning every task in plans/ (one run each, release)");
    println!(
        "{:<22} {:>9} {:>9} {:>9} {:>7}",
        "task", "seconds", "expanded", "LPs", "found"
    );
    for p in &tasks {
        let task = Task::load(p).unwrap();
        let (s, e, l, f, _) = run(&task);
        println!(
            "{:<22} {:>9.3} {:>9} {:>9} {:>7}",
            p.file_stem().unwrap().to_string_lossy(),
            s,
            e,
            l,
            f
        );
    }
    // Growth with the candidate grid and the number of fingers, on the tumble task.
    let quick = !std::env::args().any(|a| a == "--bench");
    let path = dir.join("tumble.toml");
    let spec: TaskSpec = parse(&path, &read_text(&path).unwrap()).unwrap();
    println!("\ntumble task with generated candidates");
    println!(
        "{:<22} {:>10} {:>9} {:>9} {:>9} {:>7}",
        "variant", "candidates", "seconds", "expanded", "LPs", "found"
    );
    let grids: &[usize] = if quick { &[1, 2] } else { &[1, 2, 3, 4] };
    for &fingers in &[2usize, 3] {
        for &grid in grids {
            if fingers == 3 && grid > 1 {
                continue;
            }
            let mut s = spec.clone();
            s.fingers.candidates = None;
            s.fingers.grid = grid;
            s.fingers.count = fingers;
            s.planner.max_expansions = 20_000;
            let task = Task::from_spec(&s, &dir).unwrap();
            let (sec, e, l, f, c) = run(&task);
            println!(
                "{:<22} {:>10} {:>9.3} {:>9} {:>9} {:>7}",
                format!("{fingers} fingers, grid {grid}"),
                c,
                sec,
                e,
                l,
                f
            );
        }
    }
}
