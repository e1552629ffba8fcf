//! Benchmark of the planner: `cargo bench --bench plans`.
//!
//! Plans every task in `plans/`, each in a child process of its own so that its peak memory (VmHWM)
//! is its own, and prints seconds, the execution model's share of them (the planner runs it on the
//! plan it writes; timed again on the same plan), peak memory, states expanded, LP solves and the
//! plan cost, and the total share of the execution model; the searches run again because steps
//! did not execute (`planner.execution_rounds`) and, for a task that had such rounds, the seconds
//! and cost of the same task with them off (`execution_rounds = 0`), the baseline they add to; beside
//! it, in the same run, the exhaustive reference planner (every finger set a start state) on the
//! same task, where it has at most `EXHAUSTIVE_MAX_SETS` finger sets and finishes within its limits.

#[path = "../common/mod.rs"]
mod common;

use std::process::Command;
use std::time::Instant;

use graspless::execution::{Limits, Stiffness, execute};
use graspless::placement::set_count;
use graspless::planner::{Task, plan, plan_exhaustive};

/// The reference planner is run only on tasks with at most this many finger sets.
const EXHAUSTIVE_MAX_SETS: u64 = 3000;
/// Its limits.
const EXHAUSTIVE_MAX_EXPANSIONS: usize = 50_000;
const EXHAUSTIVE_MAX_SECONDS: f64 = 20.0;
/// The finger-free lattice optimum's limit on states.
const LATTICE_MAX_EXPANSIONS: usize = 200_000;

fn peak_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1).and_then(|v| v.parse().ok()))
        })
        .unwrap_or(0)
}

/// In the child: plan one task and print `seconds peak_kib expanded lp_solves cost|- lattice|-
/// execution_seconds rounds` (without the execution rounds when `first_only`).
fn child(path: &str, exhaustive: bool, first_only: bool) {
    let mut task = Task::load(path.as_ref()).unwrap();
    if first_only {
        task.execution_rounds = 0;
    }
    let t = Instant::now();
    let (expanded, lps, cost, found) = if exhaustive {
        let r = plan_exhaustive(&task, EXHAUSTIVE_MAX_EXPANSIONS, EXHAUSTIVE_MAX_SECONDS).unwrap();
        (
            r.stats.expanded,
            r.stats.lp_solves,
            r.path.map(|p| format!("{:.4}", p.cost)),
            None,
        )
    } else {
        // The plan's counts: the search's, and the LPs its choice of modes spent.
        let (p, _) = plan(&task, &mut |_| {}).unwrap();
        (
            p.summary.expanded,
            p.summary.lp_solves,
            (p.status == graspless::plan::PlanStatus::Found)
                .then(|| format!("{:.4}", p.summary.cost.unwrap_or(f64::NAN))),
            Some(p),
        )
    };
    let (seconds, peak) = (t.elapsed().as_secs_f64(), peak_kib());
    // The execution model's share of `seconds` (the planner ran it on the plan it wrote): timed
    // again on the same plan.
    let t = Instant::now();
    if let Some(p) = found.as_ref().filter(|p| !p.steps.is_empty()) {
        execute(p, &Stiffness::default(), &Limits::default()).unwrap();
    }
    let execution = t.elapsed().as_secs_f64();
    let rounds = found
        .as_ref()
        .and_then(|p| p.summary.execution_rounds)
        .unwrap_or(0);
    // After the measurement, so that neither its time nor its memory is counted.
    let lattice = graspless::planner::Lattice::new(&task)
        .optimum(LATTICE_MAX_EXPANSIONS)
        .map_or("-".to_string(), |c| format!("{c:.4}"));
    println!(
        "{seconds:.3} {peak} {} {} {} {lattice} {execution:.3} {rounds}",
        expanded,
        lps,
        cost.unwrap_or_else(|| "-".into())
    );
}

fn spawn(path: &std::path::Path, exhaustive: bool, first_only: bool) -> Vec<String> {
    let out = Command::new(std::env::current_exe().unwrap())
        .env("GRASPLESS_BENCH_TASK", path)
        .env("GRASPLESS_BENCH_FIRST", if first_only { "1" } else { "0" })
        .env(
            "GRASPLESS_BENCH_EXHAUSTIVE",
            if exhaustive { "1" } else { "0" },
        )
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(String::from)
        .collect()
}

fn main() {
    if let Ok(path) = std::env::var("GRASPLESS_BENCH_TASK") {
        child(
            &path,
            std::env::var("GRASPLESS_BENCH_EXHAUSTIVE").as_deref() == Ok("1"),
            std::env::var("GRASPLESS_BENCH_FIRST").as_deref() == Ok("1"),
        );
        return;
    }
    println!("planning every task in plans/ (one child process per run, release build)");
    println!(
        "{:<34} {:>5} {:>8} | {:>8} {:>7} {:>6} {:>8} {:>8} {:>8} {:>8} {:>7} {:>8} {:>8} | {:>9} {:>8} {:>8}",
        "task",
        "cands",
        "sets",
        "seconds",
        "exec s",
        "rounds",
        "1st s",
        "1st cost",
        "peak MB",
        "expanded",
        "LPs",
        "cost",
        "lattice",
        "exh. sec",
        "exh. MB",
        "exh.cost"
    );
    // Seconds of planning and of the execution model in them, over every task; the same
    // planning without the execution rounds.
    let mut total = (0.0, 0.0);
    let mut first_total = 0.0;
    for p in common::project_files("plans", Some("toml")) {
        let task = Task::load(&p).unwrap();
        let sets = set_count(task.candidates.len(), task.finger_count);
        let ours = spawn(&p, false, false);
        let theirs = if sets <= EXHAUSTIVE_MAX_SETS {
            spawn(&p, true, false)
        } else {
            Vec::new()
        };
        let mb = |v: &str| {
            v.parse::<f64>()
                .map_or("?".into(), |k| format!("{:.1}", k / 1024.0))
        };
        let (es, em, ec) = match theirs.as_slice() {
            [s, m, _, _, c, _, _, _] => (s.clone(), mb(m), c.clone()),
            _ => ("skipped".into(), "".into(), "".into()),
        };
        if let [s, m, e, l, c, lat, x, r] = ours.as_slice() {
            let secs = |v: &str| v.parse::<f64>().unwrap_or(0.0);
            total.0 += secs(s);
            total.1 += secs(x);
            // The baseline without the execution rounds: the same run when there were none.
            let (fs, fc) = if r == "0" {
                first_total += secs(s);
                ("=".to_string(), "=".to_string())
            } else {
                match spawn(&p, false, true).as_slice() {
                    [fs, _, _, _, fc, ..] => {
                        first_total += secs(fs);
                        (fs.clone(), fc.clone())
                    }
                    _ => ("?".into(), "?".into()),
                }
            };
            println!(
                "{:<34} {:>5} {:>8} | {:>8} {:>7} {:>6} {:>8} {:>8} {:>8} {:>8} {:>7} {:>8} {:>8} | {:>9} {:>8} {:>8}",
                p.file_stem().unwrap().to_string_lossy(),
                task.candidates.len(),
                sets,
                s,
                x,
                r,
                fs,
                fc,
                mb(m),
                e,
                l,
                c,
                lat,
                es,
                em,
                ec
            );
        }
    }
    println!(
        "total {:.2} s planning, of which {:.2} s ({:.0}%) the execution model on the plans written",
        total.0,
        total.1,
        100.0 * total.1 / total.0.max(1e-9)
    );
    println!(
        "without the execution rounds (execution_rounds = 0): {first_total:.2} s; the rounds add {:.0}%",
        100.0 * (total.0 - first_total) / first_total.max(1e-9)
    );
    println!(
        "(exec s: the execution model's part of seconds; rounds: searches run again because steps did not execute; 1st s, 1st cost: the task with execution_rounds = 0, '=' when there were no rounds; lattice: the finger-free lattice optimum, a lower bound of the cost; exh.: the exhaustive reference planner; skipped above {EXHAUSTIVE_MAX_SETS} finger sets; cost '-' = no plan within {EXHAUSTIVE_MAX_EXPANSIONS} states / {EXHAUSTIVE_MAX_SECONDS} s)"
    );
}
