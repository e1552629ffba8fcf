//! Stress: valid scenes over extreme ranges never make the mode engine report a solver failure, and
//! the lazy strategy agrees with the full LP on a sample. (`cargo run --release --example stress`
//! runs 100,000.)

mod common;

use graspless::modes::{Analyzer, DetermineOptions, Strategy};

#[test]
fn extreme_scenes_never_fail_and_lazy_equals_full() {
    let mut rng = common::Rng(0x5eed_2026);
    let (mut stable, mut compared) = (0, 0);
    for i in 0..2000 {
        let scene = common::extreme_box_scene(&mut rng);
        let lazy = Analyzer::new(scene.clone())
            .determine(&DetermineOptions::default())
            .unwrap_or_else(|e| panic!("scene {i}: {e}"));
        stable += usize::from(lazy.stable());
        if i % 50 == 0 {
            let full = Analyzer::new(scene)
                .with_strategy(Strategy::Full)
                .determine(&DetermineOptions::default())
                .unwrap_or_else(|e| panic!("scene {i} (full): {e}"));
            let (a, b) = (
                lazy.best().and_then(|c| c.stability()),
                full.best().and_then(|c| c.stability()),
            );
            match (a, b) {
                (Some(a), Some(b)) => assert!(
                    (a - b).abs() <= 1e-6 * (1.0 + b.abs()),
                    "scene {i}: {a} vs {b}"
                ),
                (None, None) => {}
                (a, b) => panic!("scene {i}: lazy {a:?}, full {b:?}"),
            }
            compared += 1;
        }
    }
    // Both outcomes occur, so the ranges are not degenerate.
    assert!(stable > 500 && stable < 1800, "{stable} stable of 2000");
    assert_eq!(compared, 40);
}

/// Extreme but valid friction gives the limit value, not a degraded one: stability does not fall as
/// friction grows, and 1e6 or 1e12 give what 1000 gives.
#[test]
fn huge_friction_gives_the_limit_value() {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenes/case1_pinch.toml"),
    )
    .unwrap();
    let z = |mu: &str| {
        let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
        let path = dir.join(format!("mu_{mu}.toml"));
        std::fs::write(
            &path,
            text.replace("friction = 0.5", &format!("friction = {mu}")),
        )
        .unwrap();
        let scene = graspless::io::load_scene(&path).unwrap();
        Analyzer::new(scene)
            .determine(&DetermineOptions::default())
            .unwrap()
            .best()
            .and_then(|c| c.stability())
            .unwrap()
    };
    let (z1, z1000, z1e6, z1e12) = (z("1.0"), z("1000.0"), z("1e6"), z("1e12"));
    assert!(z1000 >= z1 - 1e-9, "{z1000} < {z1}");
    assert!(
        (z1e6 - z1000).abs() < 1e-9 && (z1e12 - z1000).abs() < 1e-9,
        "{z1000} {z1e6} {z1e12}"
    );
}
