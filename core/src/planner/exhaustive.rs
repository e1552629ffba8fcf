//! The reference planner: A* over the full product of object states, finger sets and current modes,
//! with every finger set a start state and every set a relocation target. It is optimal for the
//! lattice and the candidates (the cost includes mode switches exactly) but grows with `C(n, k)`, so
//! it serves only as ground truth for tests and the benchmark on small instances.

use std::collections::{BinaryHeap, HashMap, HashSet};

use super::assign::{Alternatives, PlannedMotion, PlannedPath, mode_switches};
use super::cheapest::Cheapest;
use super::lattice::{Lattice, ObjectState, StateKey};
use super::rejection::SearchStats;
use super::stop::{Budget, StopReason};
use super::task::Task;
use crate::error::Result;
use crate::modes::Mode;
use crate::modes::ModeChoice;
use crate::placement::{Combinations, FingerSet, MotionKey, certify};
use crate::states::Motion;
use crate::states::{FingerPlacement, Instant};

/// The reference search's limit on states expanded.
pub const EXHAUSTIVE_MAX_EXPANSIONS: usize = 200_000;

#[derive(Clone)]
struct Node {
    state: ObjectState,
    fingers: FingerSet,
    modes: Option<Vec<Mode>>,
    g: f64,
    parent: Option<usize>,
    motion: Option<PlannedMotion>,
    terminal: bool,
}

type Key = (StateKey, FingerSet, Option<Vec<Mode>>, bool);

/// The result of the reference search.
#[derive(Debug)]
pub struct ExhaustiveResult {
    /// The optimal plan, if one was found within the limit.
    pub path: Option<PlannedPath>,
    /// Counters.
    pub stats: SearchStats,
    /// Why it stopped without a plan.
    pub stop: Option<StopReason>,
}

fn combinations(n: usize, k: usize) -> Vec<FingerSet> {
    Combinations::new(n, k)
        .map(|c| FingerSet(c.into_iter().map(|i| i as u16).collect()))
        .collect()
}

/// Per final mode vector of a motion with `set`, the fewest switches from `start` and the choices.
fn best_per_final(
    layers: &[Vec<ModeChoice>],
    start: &Option<Vec<Mode>>,
) -> Vec<(usize, Vec<ModeChoice>)> {
    let mut best: Vec<(usize, f64, Vec<usize>)> = layers[0]
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let sw = start.as_ref().map_or(0, |m| mode_switches(m, &c.modes));
            (sw, -c.stability, vec![i])
        })
        .collect();
    for l in 1..layers.len() {
        best = layers[l]
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let (sw, neg, path) = best
                    .iter()
                    .map(|(sw, neg, path)| {
                        let prev = &layers[l - 1][*path.last().unwrap_or(&0)].modes;
                        (sw + mode_switches(prev, &c.modes), *neg, path)
                    })
                    .min_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)))
                    .expect("non-empty layer");
                let mut p = path.clone();
                p.push(i);
                (sw, neg - c.stability, p)
            })
            .collect();
    }
    best.into_iter()
        .map(|(sw, _, path)| {
            let choices = path
                .iter()
                .zip(layers)
                .map(|(&i, l)| l[i].clone())
                .collect();
            (sw, choices)
        })
        .collect()
}

/// Plan `task` by the reference search (see the module docs).
pub fn plan_exhaustive(
    task: &Task,
    max_expansions: usize,
    max_seconds: f64,
) -> Result<ExhaustiveResult> {
    let clock = std::time::Instant::now();
    let lattice = Lattice::new(task);
    let sets = combinations(task.candidates.len(), task.finger_count);
    let mut cache: HashMap<(MotionKey, FingerSet), Option<Vec<Vec<ModeChoice>>>> = HashMap::new();
    let mut stats = SearchStats::default();
    let mut nodes: Vec<Node> = Vec::new();
    let mut heap = BinaryHeap::new();
    let mut best_g: HashMap<Key, f64> = HashMap::new();
    let mut closed: HashSet<Key> = HashSet::new();
    let mut tick = 0u64;
    let start = lattice.start();
    let h0 = lattice.heuristic(&start);
    let on_face =
        |set: &FingerSet, face: usize| set.indices().any(|i| task.candidates[i].face == face);
    for set in sets.iter().filter(|s| !on_face(s, start.face)) {
        nodes.push(Node {
            state: start.clone(),
            fingers: set.clone(),
            modes: None,
            g: 0.0,
            parent: None,
            motion: None,
            terminal: false,
        });
        heap.push(Cheapest(h0, tick, nodes.len() - 1));
        tick += 1;
    }
    let mut choices_of = |instants: &[Instant],
                          set: &FingerSet,
                          stats: &mut SearchStats|
     -> Result<Option<Vec<Vec<ModeChoice>>>> {
        let key = (MotionKey::of(instants), set.clone());
        if let Some(c) = cache.get(&key) {
            return Ok(c.clone());
        }
        let fingers: Vec<FingerPlacement> =
            set.indices().map(|i| task.candidates[i].clone()).collect();
        let mut layers = Vec::new();
        let ok = instants
            .iter()
            .all(|i| i.check_fingers(&task.object, &fingers).is_ok());
        if ok {
            for i in instants {
                let c = certify(
                    i.scene(&task.object, &fingers, &task.params)?,
                    task.min_stability,
                    None,
                )?;
                stats.lp_solves += c.lp_solves;
                if c.choices.is_empty() {
                    layers.clear();
                    break;
                }
                layers.push(c.choices);
            }
        }
        let r = (!layers.is_empty()).then_some(layers);
        cache.insert(key, r.clone());
        Ok(r)
    };
    while let Some(Cheapest(_, _, index)) = heap.pop() {
        let node = nodes[index].clone();
        if node.terminal {
            let mut motions = Vec::new();
            let mut cur = Some(index);
            while let Some(i) = cur {
                motions.extend(nodes[i].motion.clone());
                cur = nodes[i].parent;
            }
            motions.reverse();
            let switches = plan_switches(&motions);
            return Ok(ExhaustiveResult {
                path: Some(PlannedPath {
                    motions,
                    switches,
                    cost: node.g,
                }),
                stats,
                stop: None,
            });
        }
        let key = (
            node.state.key(),
            node.fingers.clone(),
            node.modes.clone(),
            false,
        );
        if !closed.insert(key) {
            continue;
        }
        if stats.expanded >= max_expansions || clock.elapsed().as_secs_f64() > max_seconds {
            return Ok(ExhaustiveResult {
                path: None,
                stats,
                stop: Some(StopReason::Budget(
                    if clock.elapsed().as_secs_f64() <= max_seconds {
                        Budget::Expansions(max_expansions)
                    } else {
                        Budget::Time(max_seconds)
                    },
                )),
            });
        }
        stats.expanded += 1;
        for e in lattice.successors(&node.state, node.modes.is_some(), &mut stats) {
            let targets: Vec<FingerSet> = if e.motion.is_relocation() {
                sets.iter()
                    .filter(|s| **s != node.fingers && !on_face(s, node.state.face))
                    .cloned()
                    .collect()
            } else {
                vec![node.fingers.clone()]
            };
            for set in targets {
                stats.checked += 1;
                let Some(layers) = choices_of(&e.instants, &set, &mut stats)? else {
                    continue;
                };
                for (sw, choices) in best_per_final(&layers, &node.modes) {
                    let terminal = e.motion == Motion::Rest;
                    let g =
                        node.g + e.motion_cost + e.extra_cost + task.mode_switch_cost * sw as f64;
                    let modes = choices.last().map(|c| c.modes.clone());
                    let key = (e.end.key(), set.clone(), modes.clone(), terminal);
                    if best_g.get(&key).is_some_and(|&b| b <= g + 1e-12) {
                        continue;
                    }
                    best_g.insert(key, g);
                    let h = if terminal {
                        0.0
                    } else {
                        lattice.heuristic(&e.end)
                    };
                    if !h.is_finite() {
                        continue;
                    }
                    nodes.push(Node {
                        state: e.end.clone(),
                        fingers: set.clone(),
                        modes,
                        g,
                        parent: Some(index),
                        motion: Some(PlannedMotion {
                            motion: e.motion.clone(),
                            from: lattice.placement_of(&node.state),
                            instants: e.instants.clone(),
                            fingers: set.clone(),
                            choices,
                            admissible: layers.iter().cloned().map(Alternatives::Known).collect(),
                            motion_cost: e.motion_cost,
                            extra_cost: e.extra_cost,
                        }),
                        terminal,
                    });
                    heap.push(Cheapest(g + h, tick, nodes.len() - 1));
                    tick += 1;
                }
            }
        }
    }
    Ok(ExhaustiveResult {
        path: None,
        stats,
        stop: Some(StopReason::Infeasible(
            "every reachable state was explored".into(),
        )),
    })
}

/// Mode switches between consecutive instants of a sequence of motions.
pub fn plan_switches(motions: &[PlannedMotion]) -> usize {
    let modes: Vec<&Vec<Mode>> = motions
        .iter()
        .flat_map(|m| m.choices.iter().map(|c| &c.modes))
        .collect();
    modes.windows(2).map(|w| mode_switches(w[0], w[1])).sum()
}
