//! Stress run of the mode engine: `cargo run --release --example stress [N] [--any-units]`
//! (default 100,000) determines the modes of N seeded random valid scenes over extreme ranges (see
//! `tests/common/mod.rs`, `extreme_box_scene`; with `--any-units`, `extreme_scene_in_any_units`:
//! masses 1e-6 to 1e12 kg, sizes 1e-4 to 1e4 m, gravity 1e-6 to 1e4 times Earth's) and prints the
//! solver failures (0 expected), the stable count and the time, and how the LPs were answered
//! (`graspless::lp::stats`).

#[path = "../tests/common/mod.rs"]
mod common;

use graspless::modes::{Analyzer, DetermineOptions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let any_units = args.iter().any(|a| a == "--any-units");
    let n: usize = args.iter().find_map(|s| s.parse().ok()).unwrap_or(100_000);
    let mut rng = common::Rng(0x5eed_2026);
    let (mut failures, mut stable) = (0, 0);
    let t = std::time::Instant::now();
    for i in 0..n {
        let scene = if any_units {
            common::extreme_scene_in_any_units(&mut rng)
        } else {
            common::extreme_box_scene(&mut rng)
        };
        match Analyzer::new(scene).determine(&DetermineOptions::default()) {
            Ok(d) => stable += usize::from(d.stable()),
            Err(e) => {
                failures += 1;
                eprintln!("scene {i}: {e}");
            }
        }
    }
    println!(
        "{n} scenes: {failures} solver failures, {stable} stable, {:.1} s",
        t.elapsed().as_secs_f64()
    );
    let s = graspless::lp::stats();
    println!(
        "{} Clarabel LPs: first attempt stopped short on {}, {} answered by a retry, {} left to the \
         mode engine's fallbacks ({} to the dense simplex, {} answered there)",
        s.solves,
        s.first_attempt_short,
        s.answered_by_retry,
        s.solver_gave_up,
        s.dense_tried,
        s.dense_answered
    );
}
