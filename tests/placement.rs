//! The placement module against brute force: on small candidate sets every finger set is decided by
//! the mode engine alone, and the placement module (finger rules, cuts, all-position bound, engine)
//! must admit exactly the same sets, whatever order they are asked in (cuts from earlier sets must
//! never reject a set the engine admits).

mod common;

use graspless::io::TaskSpec;
use graspless::placement::{
    Certificate, Combinations, FingerSet, PlacementLimits, Placer, certify,
};
use graspless::planner::{Lattice, SearchStats, Task};
use graspless::states::Instant;

fn task(name: &str, edit: impl Fn(&mut TaskSpec)) -> Task {
    common::plans_task(name, edit)
}

fn all_sets(n: usize, k: usize) -> Vec<FingerSet> {
    let sets: Vec<FingerSet> = Combinations::new(n, k)
        .map(|c| FingerSet(c.into_iter().map(|i| i as u16).collect()))
        .collect();
    assert_eq!(sets.len() as u64, graspless::placement::set_count(n, k));
    sets
}

/// The engine's verdict alone: finger rules, then every instant has an admissible mode vector;
/// the per-instant certificates (every admissible vector, evaluated at once) when it admits.
fn brute_force(task: &Task, instants: &[Instant], set: &FingerSet) -> Option<Vec<Certificate>> {
    let fingers: Vec<_> = set.indices().map(|i| task.candidates[i].clone()).collect();
    let mut certs = Vec::new();
    for i in instants {
        i.check_fingers(&task.object, &fingers).ok()?;
        let c = certify(
            i.scene(&task.object, &fingers, &task.params).unwrap(),
            task.min_stability,
            None,
        )
        .unwrap();
        if c.choices.is_empty() {
            return None;
        }
        certs.push(c);
    }
    Some(certs)
}

/// A placer for `task` without limits.
fn placer(task: &Task) -> Placer<'_> {
    let limits = PlacementLimits {
        max_set_checks: u64::MAX,
        deadline: None,
    };
    Placer::new(
        &task.object,
        task.params,
        &task.candidates,
        task.finger_count,
        task.min_stability,
        limits,
    )
}

/// Every motion out of the start state of `task`: placement verdicts equal brute force, in a
/// shuffled order and through `search`.
fn check_task(task: &Task, seed: u64) -> (usize, usize) {
    let lattice = Lattice::new(task);
    let edges = lattice.successors(&lattice.start(), false, &mut SearchStats::default());
    let sets = all_sets(task.candidates.len(), task.finger_count);
    let mut rng = common::Rng(seed);
    let (mut admitted, mut rejected) = (0, 0);
    for e in &edges {
        let eager: Vec<Option<Vec<Certificate>>> = sets
            .iter()
            .map(|s| brute_force(task, &e.instants, s))
            .collect();
        let truth: Vec<bool> = eager.iter().map(Option::is_some).collect();
        // Asked one by one in a random order.
        let mut p = placer(task);
        let m = p.motion(&e.instants);
        let mut order: Vec<usize> = (0..sets.len()).collect();
        for i in (1..order.len()).rev() {
            order.swap(i, rng.below(i + 1));
        }
        for &i in &order {
            assert_eq!(
                p.admits(m, &sets[i]).unwrap(),
                truth[i],
                "{}: {} with set {:?}",
                task.name,
                e.motion.name(),
                sets[i]
            );
        }
        // An admitted set's certificates, completed on demand from its screening, are the eager
        // ones: the same admissible vectors, forces and stabilities.
        for (set, want) in sets.iter().zip(&eager) {
            let got = p.certificates(m, set).unwrap();
            let pick = |c: &[Certificate]| -> Vec<_> {
                c.iter().map(|c| (c.choices.clone(), c.best)).collect()
            };
            assert_eq!(
                got.map(|c| pick(&c)),
                want.as_deref().map(pick),
                "{}: {} with set {set:?}",
                task.name,
                e.motion.name()
            );
        }
        // Through the enumeration with its partial-set pruning, from a fresh placer.
        let mut p = placer(task);
        let m = p.motion(&e.instants);
        let found = p.search(&[m], usize::MAX).unwrap();
        let want: Vec<FingerSet> = sets
            .iter()
            .zip(&truth)
            .filter(|(_, t)| **t)
            .map(|(s, _)| s.clone())
            .collect();
        assert_eq!(found, want, "{}: {}", task.name, e.motion.name());
        admitted += want.len();
        rejected += sets.len() - want.len();
    }
    (admitted, rejected)
}

#[test]
fn placement_equals_brute_force_on_tumbles_and_slides() {
    let mut totals = (0, 0);
    let cases: Vec<Task> = vec![
        // 2 fingers, grid 1 on the flat box: slides and tumbles from rest.
        task("flat_box_slide_tumble", |s| s.fingers.grid = Some(1)),
        // The tall box with weak fingers: most sets fail, cuts do most of the work.
        task("too_weak", |s| {
            s.fingers.grid = Some(1);
            s.fingers.max_normal_force = 12.0;
        }),
        // 3 fingers on the wedge (not symmetric), grid 1.
        task("wedge_flip", |s| s.fingers.grid = Some(1)),
        // The prism roll, grid 1, demanding stability.
        task("prism_roll", |s| {
            s.fingers.grid = Some(1);
            s.planner.min_stability = 0.5;
        }),
    ];
    for (i, t) in cases.iter().enumerate() {
        let (a, r) = check_task(t, 7 + i as u64);
        totals.0 += a;
        totals.1 += r;
    }
    // The comparison means something only if both verdicts occur often.
    assert!(
        totals.0 > 20 && totals.1 > 20,
        "admitted/rejected {totals:?}"
    );
}

#[test]
fn witness_is_the_first_admitted_set_and_respects_every_constraint() {
    let t = task("tall_box_end_over_end", |s| s.fingers.grid = Some(1));
    let lattice = Lattice::new(&t);
    let mut stats = SearchStats::default();
    let edges = lattice.successors(&lattice.start(), false, &mut stats);
    let mut p = placer(&t);
    let ids: Vec<usize> = edges
        .iter()
        .take(3)
        .map(|e| p.motion(&e.instants))
        .collect();
    let mut sorted = ids.clone();
    sorted.sort();
    sorted.dedup();
    let w = p.witness(&sorted).unwrap();
    let sets = all_sets(t.candidates.len(), t.finger_count);
    let first = sets.iter().find(|s| {
        edges
            .iter()
            .take(3)
            .all(|e| brute_force(&t, &e.instants, s).is_some())
    });
    assert_eq!(w.as_ref(), first);
}

/// A deadline stops the mode engine itself (before its next mode vector), and a placer whose
/// deadline has passed decides nothing: no verdict is cached, so the same pair gets its true
/// verdict once the limits are raised.
#[test]
fn a_passed_deadline_leaves_no_verdict() {
    let task = task("flat_box_slide_tumble", |s| s.fingers.grid = Some(1));
    let lattice = Lattice::new(&task);
    let edges = lattice.successors(&lattice.start(), false, &mut SearchStats::default());
    let e = &edges[0];
    let sets = all_sets(task.candidates.len(), task.finger_count);
    let set = sets
        .iter()
        .find(|s| brute_force(&task, &e.instants, s).is_some())
        .expect("some set does the first motion");
    let fingers: Vec<_> = set.indices().map(|i| task.candidates[i].clone()).collect();
    let scene = e.instants[0]
        .scene(&task.object, &fingers, &task.params)
        .unwrap();
    let past = Some(std::time::Instant::now());
    assert!(matches!(
        certify(scene, task.min_stability, past),
        Err(graspless::Error::Deadline)
    ));
    let mut p = Placer::new(
        &task.object,
        task.params,
        &task.candidates,
        task.finger_count,
        task.min_stability,
        PlacementLimits {
            max_set_checks: u64::MAX,
            deadline: past,
        },
    );
    let m = p.motion(&e.instants);
    assert!(!p.admits(m, set).unwrap());
    assert_eq!(
        p.limit_reached(),
        Some(graspless::placement::LimitReached::Time)
    );
    assert_eq!(p.stats().sets_decided, 0);
    p.extend_limits(1_000, 60.0);
    assert!(
        p.admits(m, set).unwrap(),
        "the true verdict after the limits are raised"
    );
}
