//! The LP layer in scaled units and its fallbacks (`src/lp`): the same scene in other units gives
//! the same modes and the same stability (scaled as the theory says), and a crippled solver still
//! gives the normal answer through the fallback chain.

mod common;

use common::{Rng, random_box_scene};
use graspless::lp::{self, SolveLimits};
use graspless::mechanics::Scene;
use graspless::modes::{Analyzer, Determination, DetermineOptions, Status, Strategy};
use proptest::prelude::*;

fn determine(scene: &Scene, strategy: Strategy, limits: SolveLimits) -> Determination {
    Analyzer::new(scene.clone())
        .with_strategy(strategy)
        .with_solve_limits(limits)
        .determine(&DetermineOptions {
            exhaustive: true,
            ..Default::default()
        })
        .unwrap()
}

/// The scene with forces in a unit `k` times smaller (mass, inertia, force limits and external
/// wrench times `k`; gravity unchanged) and lengths in a unit `s` times smaller (points times `s`,
/// inertia times `s^2`, moments times `s`). Stability is an R-norm radius: a force, whose moment
/// part is divided by the radius of gyration, so it scales by `k` and not by `s`.
fn in_other_units(scene: &Scene, k: f64, s: f64) -> Scene {
    let mut t = scene.clone();
    t.mass *= k;
    t.inertia *= k * s * s;
    for i in 0..6 {
        t.external_wrench[i] *= if i < 3 { k } else { k * s };
    }
    for e in &mut t.environment {
        e.contact.point *= s;
        e.tangential_velocity *= s;
    }
    for f in &mut t.fingers {
        f.contact.point *= s;
        f.max_normal_force *= k;
    }
    t
}

/// `a` (in the original units, times `k`) equals `b`: relative 1e-6, plus the reports' rounding to
/// 1e-9 (`numeric::tidy`) on each side.
fn same_stability(a: f64, b: f64, k: f64) -> bool {
    (a * k - b).abs() <= 1e-6 * (a * k).abs().max(b.abs()) + 1e-9 * (1.0 + k)
}

fn check_same(
    a: &Determination,
    b: &Determination,
    k: f64,
    what: &str,
) -> Result<(), TestCaseError> {
    prop_assert_eq!(
        a.best().map(|c| &c.modes),
        b.best().map(|c| &c.modes),
        "{}: best modes",
        what
    );
    for (ca, cb) in a.combinations.iter().zip(&b.combinations) {
        prop_assert_eq!(ca.status(), cb.status(), "{}: {:?}", what, ca.modes);
        if let (Some(x), Some(y)) = (ca.stability(), cb.stability()) {
            prop_assert!(
                same_stability(x, y, k),
                "{}: {:?}: {} x {} vs {}",
                what,
                ca.modes,
                x,
                k,
                y
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    /// Units of force and length do not change the answer: modes, statuses and stability (times
    /// `k`) agree to a relative 1e-6 for force units from 1e-6 to 1e6 and length units from 1e-3 to
    /// 1e3, with both strategies. (Before the LPs were scaled this failed: a `F F` stability of
    /// 5.526506847 in newtons came out 4.6e-6 (relative) off in a unit 7.1e5 times smaller.)
    #[test]
    fn units_do_not_change_the_answer(
        seed in any::<u64>(),
        fingers in 1usize..4,
        log_k in -6.0f64..6.0,
        log_s in -3.0f64..3.0,
    ) {
        let scene = random_box_scene(&mut Rng(seed | 1), fingers);
        let (k, s) = (10f64.powf(log_k), 10f64.powf(log_s));
        let other = in_other_units(&scene, k, s);
        for strategy in [Strategy::Lazy, Strategy::Full] {
            let a = determine(&scene, strategy, SolveLimits::default());
            let b = determine(&other, strategy, SolveLimits::default());
            check_same(&a, &b, k, &format!("{strategy:?}, k = {k:e}, s = {s:e}"))?;
        }
    }
}

/// A first Clarabel attempt limited to one iteration always stops short; the retries with other
/// settings then give the normal answer (and are counted).
#[test]
fn retries_give_the_normal_answer() {
    let crippled = SolveLimits {
        max_iterations: 1,
        retries: true,
    };
    let mut rng = Rng(0xfa11_bac4);
    let before = lp::stats();
    for _ in 0..20 {
        let scene = random_box_scene(&mut rng, 2);
        let normal = determine(&scene, Strategy::Lazy, SolveLimits::default());
        let retried = determine(&scene, Strategy::Lazy, crippled);
        check_same(&normal, &retried, 1.0, "retries").unwrap();
    }
    let after = lp::stats();
    assert!(after.answered_by_retry >= before.answered_by_retry + 20);
}

/// With one iteration and no retries Clarabel never reaches a verdict: every stability LP is
/// answered by the mode engine's fallbacks (a checked no-equilibrium certificate, else the dense
/// simplex on the full 76-direction LP), every internal-force LP the certificates do not settle by
/// the dense simplex, and the answer is the normal one. Small cones keep the dense LP small.
#[test]
fn without_the_solver_the_fallbacks_give_the_normal_answer() {
    let dead = SolveLimits {
        max_iterations: 1,
        retries: false,
    };
    let mut rng = Rng(0xdead_501e);
    let before = lp::stats();
    let (mut stable, mut no_equilibrium) = (0, 0);
    for i in 0..8 {
        let mut scene = random_box_scene(&mut rng, 1 + i % 2);
        scene.cone_edges = 3 + i % 2;
        if i >= 6 {
            // Fingers far too weak to push a heavy box that slides: no equilibrium at all.
            scene.mass *= 1e4;
            scene.inertia *= 1e4;
            for e in &mut scene.environment {
                e.tangential_velocity = nalgebra::Vector3::new(1.0, 0.0, 0.0);
            }
        }
        for strategy in [Strategy::Lazy, Strategy::Full] {
            let normal = determine(&scene, strategy, SolveLimits::default());
            let fallback = determine(&scene, strategy, dead);
            check_same(&normal, &fallback, 1.0, &format!("scene {i}, {strategy:?}")).unwrap();
            if strategy == Strategy::Lazy {
                stable += usize::from(normal.stable());
                no_equilibrium += usize::from(
                    normal
                        .combinations
                        .iter()
                        .any(|c| c.status() == Status::Infeasible),
                );
            }
        }
    }
    let after = lp::stats();
    assert!(
        after.dense_answered > before.dense_answered,
        "{before:?} {after:?}"
    );
    assert!(
        stable >= 2 && no_equilibrium >= 2,
        "{stable} stable, {no_equilibrium} infeasible"
    );
}
