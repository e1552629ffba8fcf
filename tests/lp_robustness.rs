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

/// The scene in other units: masses `k` times larger (mass, inertia), lengths `s` times larger
/// (points, inertia times `s^2`) and accelerations `q` times larger (gravity), so that forces
/// (force limits, external forces) are `f = k q` times larger and moments `f s`. Stability is an
/// R-norm radius: a force, whose moment part is divided by the radius of gyration, so it scales by
/// `f` and not by `s`.
fn in_other_units(scene: &Scene, k: f64, s: f64, q: f64) -> Scene {
    let f = k * q;
    let mut t = scene.clone();
    t.mass *= k;
    t.inertia *= k * s * s;
    t.gravity *= q;
    for i in 0..6 {
        t.external_wrench[i] *= if i < 3 { f } else { f * s };
    }
    for e in &mut t.environment {
        e.contact.point *= s;
        e.tangential_velocity *= s;
    }
    for finger in &mut t.fingers {
        finger.contact.point *= s;
        finger.max_normal_force *= f;
    }
    t
}

/// `a` (in the original units, times `f`) equals `b`: relative 1e-6, plus the reports' rounding
/// (ten digits below each scene's force scale, `numeric::force_exponent`) on each side.
fn same_stability(a: f64, b: f64, f: f64, scale: f64) -> bool {
    (a * f - b).abs() <= 1e-6 * (a * f).abs().max(b.abs()) + 2e-9 * scale * f
}

fn check_same(
    a: &Determination,
    b: &Determination,
    (f, scale): (f64, f64),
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
                same_stability(x, y, f, scale),
                "{}: {:?}: {} x {} vs {}",
                what,
                ca.modes,
                x,
                f,
                y
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    /// Units do not change the answer: modes, statuses and stability (times the force factor)
    /// agree to a relative 1e-6 for masses 1e-6 to 1e12 times the random scene's (about 1 kg),
    /// lengths 1e-4 to 1e4 times and gravity 1e-6 to 1e4 times, so forces 1e-12 to 1e16 times,
    /// with both strategies. (Before the LPs were scaled this failed: a `F F` stability of
    /// 5.526506847 in newtons came out 4.6e-6 (relative) off in a unit 7.1e5 times smaller; before
    /// the tolerances and the rounding of reports were made relative, a 1e-6 kg, 0.1 mm scene
    /// reported stability 5.4e-10 for 2.4e-10, and 1e-12 kg scenes "not stable".)
    #[test]
    fn units_do_not_change_the_answer(
        seed in any::<u64>(),
        fingers in 1usize..4,
        log_k in -6.0f64..12.0,
        log_s in -4.0f64..4.0,
        log_q in -6.0f64..4.0,
    ) {
        let scene = random_box_scene(&mut Rng(seed | 1), fingers);
        let (k, s, q) = (10f64.powf(log_k), 10f64.powf(log_s), 10f64.powf(log_q));
        let other = in_other_units(&scene, k, s, q);
        let scale = scene.force_scale();
        for strategy in [Strategy::Lazy, Strategy::Full] {
            let a = determine(&scene, strategy, SolveLimits::default());
            let b = determine(&other, strategy, SolveLimits::default());
            let what = format!("{strategy:?}, k = {k:e}, s = {s:e}, q = {q:e}");
            check_same(&a, &b, (k * q, scale), &what)?;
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
        check_same(&normal, &retried, (1.0, scene.force_scale()), "retries").unwrap();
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
            check_same(
                &normal,
                &fallback,
                (1.0, scene.force_scale()),
                &format!("scene {i}, {strategy:?}"),
            )
            .unwrap();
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

/// The paper's case 1 pinch through `Scene::new`, with `edit` applied to its raw inputs.
#[allow(clippy::type_complexity)]
fn pinch(
    edit: impl Fn(
        &mut f64,
        &mut [[f64; 3]; 3],
        &mut [f64; 3],
        &mut Vec<graspless::mechanics::ContactInput>,
    ),
) -> graspless::Result<Scene> {
    use graspless::mechanics::ContactInput;
    let table = |x: f64, y: f64| ContactInput {
        point: [x, y, -0.5],
        normal: [0.0, 0.0, 1.0],
        friction: 0.2,
        velocity: Some([-1.0, 0.0, 0.0]),
        max_normal_force: None,
    };
    let finger = |y: f64| ContactInput {
        point: [0.0, y, 0.0],
        normal: [0.0, -y, 0.0],
        friction: 0.5,
        velocity: None,
        max_normal_force: Some(10.0),
    };
    let (mut mass, mut gravity) = (1.0, [0.0, 0.0, -9.8]);
    let mut inertia = [
        [5.0 / 12.0, 0.0, 0.0],
        [0.0, 5.0 / 12.0, 0.0],
        [0.0, 0.0, 2.0 / 3.0],
    ];
    let mut fingers = vec![finger(1.0), finger(-1.0)];
    edit(&mut mass, &mut inertia, &mut gravity, &mut fingers);
    let environment = [
        table(1.0, 1.0),
        table(1.0, -1.0),
        table(-1.0, 1.0),
        table(-1.0, -1.0),
    ];
    Scene::new(mass, inertia, gravity, None, 6, &environment, &fingers)
}

/// Inputs beyond what the LPs can answer are refused by validation, naming the field and the
/// range, instead of a solver failure, a hang or a silently different answer (the reproducers of
/// robustness issue 16: inertia 1e103 gave "stable, 2.27" where 1e102 gave "not stable"; mass
/// 3e29 hung; force limits and points at 1e308 failed in the solver); a gravity below the
/// resolution answers as gravity 0.
#[test]
fn inputs_outside_the_answerable_range_are_refused() {
    let scale = |k: f64| {
        move |_: &mut f64, j: &mut [[f64; 3]; 3], _: &mut [f64; 3], _: &mut Vec<_>| {
            for r in j.iter_mut() {
                for v in r.iter_mut() {
                    *v *= k;
                }
            }
        }
    };
    let refused = |r: graspless::Result<Scene>, want: &str| {
        let e = r.expect_err(want).to_string();
        assert!(e.contains(want), "{e}");
    };
    refused(pinch(scale(1e103)), "radii of gyration");
    refused(pinch(scale(1e-110)), "radii of gyration");
    refused(pinch(|m, _, _, _| *m = 3e29), "must be in [1e-9, 1e15] kg");
    refused(
        pinch(|_, _, _, f| f[0].max_normal_force = Some(1e308)),
        "at most 1e21 N",
    );
    refused(
        pinch(|_, _, _, f| f[0].point = [0.0, 1e308, 0.0]),
        "radii of gyration (6.455e5 m)",
    );
    refused(pinch(|_, _, g, _| *g = [0.0, 0.0, -1e7]), "at most 1e6");
    // Fingers of 10 N under 1e14 kg (weight 1e15 N): the limits are 1e-14 of the known wrench.
    refused(
        pinch(|m, j, _, _| {
            *m = 1e14;
            for r in j.iter_mut() {
                for v in r.iter_mut() {
                    *v *= 1e14;
                }
            }
        }),
        "below 1e-12 of the known wrench",
    );
    // Gravity 1e-300 answers as gravity 0 (the LPs' resolution is relative 1e-12).
    let best = |s: Scene| {
        let d = Analyzer::new(s)
            .determine(&DetermineOptions::default())
            .unwrap();
        let b = d.best().unwrap();
        (b.modes.clone(), b.stability().unwrap())
    };
    // Tiny but consistent forces are not below the resolution: gravity and limits 1e-163 times
    // give the stability 1e-163 times (a norm computed by squaring underflowed to 0 and answered
    // as gravity 0; the LP scale sqrt(E L) underflowed too).
    let (modes, z) = best(
        pinch(|_, _, g, f| {
            *g = g.map(|x| x * 1e-163);
            for c in f.iter_mut() {
                c.max_normal_force = c.max_normal_force.map(|x| x * 1e-163);
            }
        })
        .unwrap(),
    );
    let (modes1, z1) = best(pinch(|_, _, _, _| {}).unwrap());
    assert_eq!(modes, modes1);
    assert!((z / 1e-163 - z1).abs() < 1e-6 * z1, "{z} vs {z1}");
    let zero = best(pinch(|_, _, g, _| *g = [0.0; 3]).unwrap());
    let tiny = best(pinch(|_, _, g, _| *g = [0.0, 0.0, -1e-300]).unwrap());
    assert_eq!(zero, tiny);
    assert!((zero.1 - 2.655528).abs() < 1e-5, "{zero:?}");
}

/// The scene `tests/fixtures/NAME.toml`.
fn fixture_scene(name: &str) -> Scene {
    let path = format!("{}/tests/fixtures/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    graspless::io::load_scene(path.as_ref()).unwrap()
}

/// Commanded forces are written within `[0, f_max]` of their finger, also when the optimum puts a
/// force at a limit that is not a round number (rounding to ten digits below the force scale wrote
/// 19.700724677 N as 19.7007247 N), with both strategies and for every evaluated vector.
#[test]
fn a_force_at_its_limit_is_never_written_above_it() {
    let scene = fixture_scene("force_at_limit");
    let limits: Vec<f64> = scene.fingers.iter().map(|f| f.max_normal_force).collect();
    for strategy in [Strategy::Lazy, Strategy::Full] {
        let d = determine(&scene, strategy, SolveLimits::default());
        let mut at_limit = 0;
        for c in &d.combinations {
            for (f, limit) in c.forces().into_iter().flatten().zip(&limits) {
                if let Some(f) = f {
                    assert!(
                        (0.0..=*limit).contains(f),
                        "{strategy:?} {:?}: {f} N, limit {limit} N",
                        c.modes
                    );
                    at_limit += usize::from(*f == *limit);
                }
            }
        }
        assert!(at_limit > 0, "{strategy:?}: no force at its limit");
    }
}

/// A stability within the LPs' accuracy of zero is zero: on a scene whose best stability is zero
/// (a symmetric pinch), every vector of the exhaustive determination and the pruned one's best say
/// "not stable" with both strategies (noise had one vector at 1e-11, "stable", beside an exact 0).
#[test]
fn noise_never_decides_stable() {
    let scene = fixture_scene("noise_level_stability");
    for strategy in [Strategy::Lazy, Strategy::Full] {
        let all = determine(&scene, strategy, SolveLimits::default());
        let pruned = Analyzer::new(scene.clone())
            .with_strategy(strategy)
            .determine(&DetermineOptions::default())
            .unwrap();
        assert!(!all.stable() && !pruned.stable(), "{strategy:?}");
        let evaluated: Vec<f64> = all
            .combinations
            .iter()
            .filter_map(|c| c.stability())
            .collect();
        assert!(
            evaluated.len() >= 3 && evaluated.iter().all(|z| *z == 0.0),
            "{strategy:?}: {evaluated:?}"
        );
    }
}
