//! Property tests of the mode engine on random box scenes (seeded, reproducible).

mod common;

use common::{Rng, random_box_scene};
use graspless::lp::{self, LinearProgram, LpOutcome};
use graspless::mechanics::{Scene, cone_edges, scaling, sliding_edge, wrench};
use graspless::modes::{
    Analyzer, Combination, Criterion, Determination, DetermineOptions, Mode, Status, Strategy,
};
use graspless::placement::Screening;
use nalgebra::{Matrix3, Vector3, Vector6};
use proptest::prelude::*;

fn exhaustive(scene: &Scene, strategy: Strategy) -> Determination {
    Analyzer::new(scene.clone())
        .with_strategy(strategy)
        .determine(&DetermineOptions {
            exhaustive: true,
            ..Default::default()
        })
        .unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * (1.0 + a.abs().max(b.abs()))
}

/// Same status and (when evaluated) the same stability value.
fn same_value(a: &Combination, b: &Combination) -> Result<(), TestCaseError> {
    prop_assert_eq!(a.status(), b.status(), "{:?} vs {:?}", a, b);
    if let (Some(x), Some(y)) = (a.stability(), b.stability()) {
        prop_assert!(close(x, y), "{:?}: {} vs {}", a.modes, x, y);
    }
    Ok(())
}

/// Apply a proper or improper orthogonal map `m` to the whole scene.
fn transform(scene: &Scene, m: &Matrix3<f64>) -> Scene {
    let mut s = scene.clone();
    s.inertia = m * scene.inertia * m.transpose();
    s.gravity = m * scene.gravity;
    for e in &mut s.environment {
        e.contact.point = m * e.contact.point;
        e.contact.normal = m * e.contact.normal;
        e.tangential_velocity = m * e.tangential_velocity;
    }
    for f in &mut s.fingers {
        f.contact.point = m * f.contact.point;
        f.contact.normal = m * f.contact.normal;
    }
    s
}

fn scene_from(seed: u64, fingers: usize) -> Scene {
    random_box_scene(&mut Rng(seed | 1), fingers)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, failure_persistence: None, ..ProptestConfig::default() })]

    /// The one-pass extent the pictures use lies between 0.88 times the diameter (the largest
    /// distance between two points, brute force) and the diameter, for any point set and rotation.
    #[test]
    fn extent_brackets_the_diameter(
        points in proptest::collection::vec(proptest::array::uniform3(-10.0f64..10.0), 2..40),
        axis in proptest::array::uniform3(-1.0f64..1.0),
        angle in 0.0f64..std::f64::consts::PI,
    ) {
        let axis = nalgebra::Vector3::from(axis);
        let axis = if axis.norm() > 1e-3 { axis.normalize() } else { nalgebra::Vector3::z() };
        let rotation = nalgebra::Rotation3::new(axis * angle);
        let points: Vec<nalgebra::Vector3<f64>> =
            points.iter().map(|p| rotation * nalgebra::Vector3::from(*p)).collect();
        let diameter = points
            .iter()
            .flat_map(|a| points.iter().map(move |b| (a - b).norm()))
            .fold(0.0, f64::max);
        let extent = graspless::geometry::extent_of(&points);
        prop_assert!(extent <= diameter * (1.0 + 1e-12) + 1e-12, "{extent} > {diameter}");
        prop_assert!(extent >= 0.88 * diameter, "{extent} < 0.88 x {diameter}");
    }

    /// Swapping two fingers swaps the modes and keeps every vector's value.
    #[test]
    fn finger_permutation(seed in any::<u64>()) {
        let scene = scene_from(seed, 3);
        let mut swapped = scene.clone();
        swapped.fingers.swap(0, 2);
        let a = exhaustive(&scene, Strategy::Lazy);
        let b = exhaustive(&swapped, Strategy::Lazy);
        for ca in &a.combinations {
            let mut m = ca.modes.clone();
            m.swap(0, 2);
            let cb = b.combinations.iter().find(|c| c.modes == m).unwrap();
            same_value(ca, cb)?;
        }
        let za = a.best().and_then(|c| c.stability());
        let zb = b.best().and_then(|c| c.stability());
        prop_assert_eq!(za.is_some(), zb.is_some());
        if let (Some(x), Some(y)) = (za, zb) { prop_assert!(close(x, y)); }
    }

    /// Mirroring in y (and turning 180 degrees about z, with an even number of cone edges) keeps
    /// every vector's value.
    #[test]
    fn mirror_and_half_turn(seed in any::<u64>()) {
        let scene = scene_from(seed, 2);
        let base = exhaustive(&scene, Strategy::Lazy);
        for m in [Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0)),
                  Matrix3::from_diagonal(&Vector3::new(-1.0, -1.0, 1.0))] {
            let other = exhaustive(&transform(&scene, &m), Strategy::Lazy);
            for (a, b) in base.combinations.iter().zip(&other.combinations) {
                same_value(a, b)?;
            }
        }
    }

    /// Making a finger force-controlled never raises z; a vector whose position fingers allow
    /// excessive internal force passes that on to every vector with more position fingers.
    #[test]
    fn monotonicity(seed in any::<u64>()) {
        let scene = scene_from(seed, 3);
        let analyzer = Analyzer::new(scene);
        let d = exhaustive(analyzer.scene(), Strategy::Lazy);
        for v in &d.combinations {
            for i in 0..v.modes.len() {
                if v.modes[i] != Mode::Force { continue; }
                let mut u = v.modes.clone();
                u[i] = Mode::Position;
                let cu = d.combinations.iter().find(|c| c.modes == u).unwrap();
                if v.status() == Status::ExcessiveInternalForce {
                    prop_assert_eq!(cu.status(), Status::ExcessiveInternalForce);
                }
                // Raw LP values, independent of the internal-force screening.
                let zv = analyzer.stability(&v.modes).unwrap().map(|p| p.stability);
                let zu = analyzer.stability(&u).unwrap().map(|p| p.stability);
                match (zv, zu) {
                    (Some(zv), Some(zu)) => prop_assert!(zv <= zu + 1e-6 * (1.0 + zu.abs()), "{} > {}", zv, zu),
                    (Some(_), None) => prop_assert!(false, "force vector feasible, position one not"),
                    _ => {}
                }
            }
        }
    }

    /// Pruned and exhaustive determination choose the same vector with the same value.
    #[test]
    fn pruned_equals_exhaustive(seed in any::<u64>()) {
        let scene = scene_from(seed, 3);
        let a = Analyzer::new(scene);
        let pruned = a.determine(&DetermineOptions::default()).unwrap();
        let all = a.determine(&DetermineOptions { exhaustive: true, ..Default::default() }).unwrap();
        prop_assert_eq!(pruned.best, all.best);
        if let (Some(p), Some(q)) = (pruned.best(), all.best()) {
            same_value(p, q)?;
        }
        prop_assert!(pruned.lp_solves <= all.lp_solves);
        // Completing the pruned determination gives the exhaustive one exactly, for both
        // criteria, with no more LPs (the evaluated vectors are not solved again).
        for criterion in [Criterion::MaxStability, Criterion::MinForce { z_min: 0.5 }] {
            let opts = DetermineOptions { criterion, ..Default::default() };
            let exhaustive = DetermineOptions { exhaustive: true, ..opts };
            let done = a.complete(a.determine(&opts).unwrap(), &opts).unwrap();
            let all = a.determine(&exhaustive).unwrap();
            prop_assert_eq!(&done.combinations, &all.combinations);
            prop_assert_eq!(done.best, all.best);
            prop_assert!(done.lp_solves <= all.lp_solves);
        }
    }

    /// The stability bounds a screening gives every vector (what the planner's assignment over
    /// pruned determinations relies on) bound the complete evaluation: a vector with no bound is
    /// not admissible and a bound is at least the vector's stability; the completed certificate
    /// is the exhaustive determination's admissible set.
    #[test]
    fn screening_bounds_hold(seed in any::<u64>(), fingers in 2usize..=3, min in 0.0f64..2.0) {
        let scene = scene_from(seed, fingers);
        let a = Analyzer::new(scene);
        let screening = Screening::of(&a, None).unwrap();
        let bounds: Vec<(Vec<Mode>, Option<f64>)> = screening
            .stability_bounds(min)
            .into_iter()
            .map(|(m, b)| (m.to_vec(), b))
            .collect();
        let all = a.complete(a.determine(&DetermineOptions::default()).unwrap(), &DetermineOptions::default()).unwrap();
        let cert = screening.complete(&a, min, None).unwrap();
        prop_assert_eq!(bounds.len(), all.combinations.len());
        let mut admissible = 0;
        for ((modes, bound), c) in bounds.iter().zip(&all.combinations) {
            prop_assert_eq!(modes, &c.modes);
            let chosen = cert.choices.iter().find(|x| &x.modes == modes);
            match (bound, chosen) {
                (None, Some(x)) => prop_assert!(false, "{:?} admissible ({}) without a bound", modes, x.stability),
                (Some(b), Some(x)) => {
                    admissible += 1;
                    prop_assert!(x.stability <= b + 1e-6 * (1.0 + b.abs()), "{:?}: {} > bound {}", modes, x.stability, b);
                }
                _ => {}
            }
            if let Some(z) = c.stability() && graspless::modes::meets_stability(z, min) {
                prop_assert!(chosen.is_some(), "{:?} ({}) missing from the certificate", modes, z);
            }
        }
        prop_assert_eq!(admissible, cert.choices.len());
    }

    /// The lazy direction generation gives the full 76-direction LP's answer.
    #[test]
    fn lazy_equals_full(seed in any::<u64>()) {
        let scene = scene_from(seed, 2);
        let lazy = exhaustive(&scene, Strategy::Lazy);
        let full = exhaustive(&scene, Strategy::Full);
        for (a, b) in lazy.combinations.iter().zip(&full.combinations) {
            same_value(a, b)?;
        }
        for z_min in [0.3, 1.0] {
            let opts = DetermineOptions { criterion: Criterion::MinForce { z_min }, exhaustive: true, deadline: None };
            let l = Analyzer::new(scene.clone()).determine(&opts).unwrap();
            let f = Analyzer::new(scene.clone()).with_strategy(Strategy::Full).determine(&opts).unwrap();
            for (a, b) in l.combinations.iter().zip(&f.combinations) {
                prop_assert_eq!(a.status(), b.status());
                let sa: f64 = a.forces().into_iter().flatten().flatten().sum();
                let sb: f64 = b.forces().into_iter().flatten().flatten().sum();
                prop_assert!((sa - sb).abs() <= 1e-5 * (1.0 + sb), "force sums {} vs {}", sa, sb);
            }
        }
    }

    /// A disturbance of R-norm below the certified z is resisted with the commanded forces, checked
    /// by an independent feasibility LP in unscaled wrench space.
    #[test]
    fn certified_ball_is_resisted(seed in any::<u64>(), dir in prop::array::uniform6(-1.0f64..1.0), frac in 0.05f64..0.98) {
        let scene = scene_from(seed, 2);
        let d = Analyzer::new(scene.clone()).determine(&DetermineOptions::default()).unwrap();
        let Some(best) = d.best() else { return Ok(()); };
        let z = best.stability().unwrap();
        let u = Vector6::from(dir);
        prop_assume!(z > 1e-6 && u.norm() > 1e-3);
        let scaled = u.normalize() * (frac * z);
        let uu = scaling(scene.mass, &scene.inertia).unwrap();
        let disturbance = uu.try_inverse().unwrap() * scaled;
        prop_assert!(resisted(&scene, &best.modes, best.forces().unwrap(), &disturbance));
    }
}

/// Independent check: do contact forces exist with `Q_known + d + sum forces = 0`, within the finger
/// limits and at the commanded normal forces?
fn resisted(scene: &Scene, modes: &[Mode], forces: &[Option<f64>], d: &Vector6<f64>) -> bool {
    let mut lp = LinearProgram::default();
    let mut rows: [Vec<(usize, f64)>; 6] = Default::default();
    let add = |lp: &mut LinearProgram,
               rows: &mut [Vec<(usize, f64)>; 6],
               p: &Vector3<f64>,
               c: &Vector3<f64>| {
        let k = lp.add_nonnegative(1);
        let w = wrench(p, c);
        for r in 0..6 {
            rows[r].push((k, w[r]));
        }
        k
    };
    for e in &scene.environment {
        let edges = if e.is_sliding() {
            vec![sliding_edge(
                &e.contact.normal,
                e.contact.friction,
                &e.tangential_velocity,
            )]
        } else {
            cone_edges(&e.contact.normal, e.contact.friction, scene.cone_edges)
        };
        for c in &edges {
            add(&mut lp, &mut rows, &e.contact.point, c);
        }
    }
    for (i, f) in scene.fingers.iter().enumerate() {
        let mut normal_row = Vec::new();
        for c in cone_edges(&f.contact.normal, f.contact.friction, scene.cone_edges) {
            let k = add(&mut lp, &mut rows, &f.contact.point, &c);
            normal_row.push((k, c.dot(&f.contact.normal)));
        }
        match modes[i] {
            Mode::Force => lp.add_eq(normal_row, forces[i].unwrap()),
            Mode::Position => lp.add_le(normal_row, f.max_normal_force),
        }
    }
    let rhs = -(scene.known_wrench() + d);
    for (r, row) in rows.into_iter().enumerate() {
        lp.add_eq(row, rhs[r]);
    }
    matches!(
        lp::solve(&lp, "disturbance check"),
        Ok(LpOutcome::Optimal { .. })
    )
}
