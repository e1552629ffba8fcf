//! Known-answer tests: the paper's Section IV cases (the README table of the paper cases), for both LP strategies.
//! Tolerances: modes exact, stability within 0.005 and forces within 0.05 of the reference.

use graspless::io::load_scene;
use graspless::modes::{Analyzer, DetermineOptions, Mode, Status, Strategy};

const P: Mode = Mode::Position;
const F: Mode = Mode::Force;

/// (scene, best modes, reference z, reference forces, per-vector z in enumeration order
/// PP, PF, FP, FF; `None` = excessive internal force).
type Case = (
    &'static str,
    [Mode; 2],
    f64,
    [Option<f64>; 2],
    [Option<f64>; 4],
);

const CASES: &[Case] = &[
    (
        "case1_push",
        [P, P],
        0.635,
        [None, None],
        [Some(0.635), Some(0.055), Some(0.055), Some(0.055)],
    ),
    (
        "case1_pinch",
        [P, F],
        2.372,
        [None, Some(6.48)],
        [None, Some(2.372), Some(2.372), Some(0.0)],
    ),
    (
        "case1_drag",
        [F, F],
        1.667,
        [Some(10.0), Some(10.0)],
        [None, None, None, Some(1.667)],
    ),
    (
        "case2_pinch",
        [P, F],
        2.550,
        [None, Some(8.83)],
        [None, Some(2.550), Some(2.550), Some(1.764)],
    ),
    (
        "case2_top_side",
        [P, P],
        1.184,
        [None, None],
        [Some(1.184), Some(1.184), Some(1.168), Some(1.161)],
    ),
    (
        "case3_pinch_x",
        [P, F],
        3.963,
        [None, Some(10.0)],
        [None, Some(3.963), Some(2.773), Some(2.669)],
    ),
    (
        "case3_pinch_y",
        [P, F],
        2.857,
        [None, Some(8.92)],
        [None, Some(2.857), Some(2.857), Some(2.408)],
    ),
];

fn analyzer(name: &str, strategy: Strategy) -> Analyzer {
    let path = format!("{}/examples/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Analyzer::new(load_scene(path.as_ref()).unwrap()).with_strategy(strategy)
}

fn check_best(strategy: Strategy) {
    for (name, modes, z, forces, _) in CASES {
        let d = analyzer(name, strategy)
            .determine(&DetermineOptions::default())
            .unwrap();
        let best = d.best().unwrap_or_else(|| panic!("{name}: no best"));
        assert_eq!(&best.modes[..], &modes[..], "{name}: modes");
        let got = best.stability().unwrap();
        assert!((got - z).abs() <= 0.005, "{name}: z {got} vs {z}");
        let got_f = best.forces().unwrap();
        for (g, r) in got_f.iter().zip(forces) {
            match (g, r) {
                (Some(g), Some(r)) => assert!((g - r).abs() <= 0.05, "{name}: f {g} vs {r}"),
                (None, None) => {}
                _ => panic!("{name}: forces {got_f:?} vs {forces:?}"),
            }
        }
        assert!(d.stable(), "{name}: stable");
    }
}

fn check_all_vectors(strategy: Strategy) {
    for (name, _, _, _, per_vector) in CASES {
        let d = analyzer(name, strategy)
            .determine(&DetermineOptions {
                exhaustive: true,
                ..Default::default()
            })
            .unwrap();
        for (c, want) in d.combinations.iter().zip(per_vector) {
            match want {
                None => assert_eq!(
                    c.status(),
                    Status::ExcessiveInternalForce,
                    "{name} {:?}",
                    c.modes
                ),
                Some(z) => {
                    assert_eq!(c.status(), Status::Evaluated, "{name} {:?}", c.modes);
                    let got = c.stability().unwrap();
                    assert!(
                        (got - z).abs() <= 0.005,
                        "{name} {:?}: {got} vs {z}",
                        c.modes
                    );
                }
            }
        }
    }
}

#[test]
fn best_modes_lazy() {
    check_best(Strategy::Lazy);
}

#[test]
fn best_modes_full() {
    check_best(Strategy::Full);
}

#[test]
fn every_vector_lazy() {
    check_all_vectors(Strategy::Lazy);
}

#[test]
fn every_vector_full() {
    check_all_vectors(Strategy::Full);
}

/// Case 3 pinch y: the paper prints f = 10, but with these conventions z(10) = 2.408 < 2.857, so the
/// printed force is not the optimum of the printed problem (documented deviation).
#[test]
fn case3_pinch_y_printed_force_is_not_optimal() {
    let a = analyzer("case3_pinch_y", Strategy::Lazy);
    let z10 = a
        .stability_with_forces(&[P, F], &[None, Some(10.0)])
        .unwrap()
        .unwrap();
    assert!((z10 - 2.408).abs() < 0.005, "z(10) = {z10}");
}

/// Pruned determination solves fewer LPs than the exhaustive one.
#[test]
fn pruning_saves_solves() {
    let a = analyzer("case2_top_side", Strategy::Lazy);
    let pruned = a.determine(&DetermineOptions::default()).unwrap();
    let all = a
        .determine(&DetermineOptions {
            exhaustive: true,
            ..Default::default()
        })
        .unwrap();
    assert!(pruned.lp_solves < all.lp_solves);
    assert_eq!(pruned.combinations[1].status(), Status::Pruned);
}
