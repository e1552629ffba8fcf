//! Stress: valid scenes over extreme ranges never make the mode engine report a solver failure, and
//! the lazy strategy agrees with the full LP on a sample. (`cargo run --release --example stress`
//! runs 100,000.)

mod common;

use graspless::modes::{Analyzer, DetermineOptions, Strategy};

/// `n` scenes from `generate` never make the mode engine fail, and every 50th gives the same best
/// stability with the full LP (relative 1e-6, plus the reports' rounding ten digits below the
/// force scale); returns the stable count.
fn never_fail_and_lazy_equals_full(
    n: usize,
    generate: fn(&mut common::Rng) -> graspless::mechanics::Scene,
) -> usize {
    let mut rng = common::Rng(0x5eed_2026);
    let (mut stable, mut compared) = (0, 0);
    for i in 0..n {
        let scene = generate(&mut rng);
        let scale = scene.force_scale();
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
                    (a - b).abs() <= 1e-6 * b.abs() + 1e-9 * scale,
                    "scene {i}: {a} vs {b}"
                ),
                (None, None) => {}
                (a, b) => panic!("scene {i}: lazy {a:?}, full {b:?}"),
            }
            compared += 1;
        }
    }
    assert_eq!(compared, n.div_ceil(50));
    stable
}

#[test]
fn extreme_scenes_never_fail_and_lazy_equals_full() {
    let stable = never_fail_and_lazy_equals_full(2000, common::extreme_box_scene);
    // Both outcomes occur, so the ranges are not degenerate.
    assert!(stable > 500 && stable < 1800, "{stable} stable of 2000");
}

/// The same in any units: masses 1e-6 to 1e12 kg, sizes 1e-4 to 1e4 m, gravity 1e-6 to 1e4 times
/// Earth's.
#[test]
fn scenes_in_any_units_never_fail_and_lazy_equals_full() {
    let stable = never_fail_and_lazy_equals_full(1000, common::extreme_scene_in_any_units);
    assert!(stable > 200 && stable < 900, "{stable} stable of 1000");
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
