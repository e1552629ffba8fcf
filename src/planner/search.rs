//! Lazy A* over contact states, finger placements and current modes.
//!
//! A search state is (resting face, centre-of-mass position, yaw, finger points, current modes).
//! Successors are generated with their geometry only (cheap) and pushed as *tentative* edges with an
//! optimistic cost; an edge is checked (every analysed instant through the mode engine) only when it is
//! popped. A checked edge yields one real state per admissible final mode vector, with the fewest mode
//! switches along the motion (a small dynamic programme over the instants). Mode-engine results are
//! cached by the contact scene in the object frame, so e.g. every straight slide in the same object-frame
//! direction with the same fingers is solved once.

use std::cmp::Ordering;
use std::collections::{BTreeMap, BinaryHeap, HashMap, HashSet};
use std::rc::Rc;

use nalgebra::Vector3;

use super::task::Task;
use crate::error::Result;
use crate::io::SceneSpec;
use crate::modes::{Analyzer, DetermineOptions, Mode, Status};
use crate::plan::clean_scene;
use crate::states::{
    FingerPlacement, Instant, Placement, Primitive, face_down_rotation, pivot, rotate, slide,
    tilt_down, tilt_up, tumble,
};

/// Positions and yaws are merged into one search state when they agree to this resolution (m, rad).
const KEY_RESOLUTION: f64 = 1e-6;

/// One admissible mode vector at an instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    /// Modes.
    pub modes: Vec<Mode>,
    /// Stability value.
    pub stability: f64,
    /// Commanded normal forces (N).
    pub forces: Vec<Option<f64>>,
}

/// A motion between search states.
#[derive(Debug, Clone, PartialEq)]
pub enum Transition {
    /// Initial finger placement (free, no instant).
    Place(Vec<usize>),
    /// Slide.
    Slide {
        /// Horizontal unit direction (world).
        dir: [f64; 2],
        /// Distance (m).
        dist: f64,
    },
    /// Rotate about the vertical axis through the centre of mass.
    Rotate {
        /// Angle (rad), counter-clockwise seen from above.
        angle: f64,
    },
    /// Tumble about a support edge.
    Tumble {
        /// Hull edge index.
        edge: usize,
    },
    /// Tilt up on `edge`, pivot about vertex `about` by `angle`, tilt down.
    Pivot {
        /// Hull edge index.
        edge: usize,
        /// Sticking endpoint (hull vertex).
        about: usize,
        /// Rotation (rad).
        angle: f64,
    },
    /// Move the fingers.
    Relocate(Vec<usize>),
    /// The final rest at the goal.
    Finish,
}

impl Transition {
    /// Short name for graphs and messages.
    pub fn name(&self) -> &'static str {
        match self {
            Transition::Place(_) => "place",
            Transition::Slide { .. } => "slide",
            Transition::Rotate { .. } => "rotate",
            Transition::Tumble { .. } => "tumble",
            Transition::Pivot { .. } => "pivot",
            Transition::Relocate(_) => "relocate",
            Transition::Finish => "rest",
        }
    }
}

/// A search state.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Resting face.
    pub face: usize,
    /// Centre of mass on the table (m).
    pub pos: [f64; 2],
    /// Yaw (rad) of `Rz(yaw) R_face`.
    pub yaw: f64,
    /// Candidate indices of the fingers (sorted), `None` before placement.
    pub fingers: Option<Vec<usize>>,
    /// Current modes, `None` before the first analysed instant.
    pub modes: Option<Vec<Mode>>,
}

#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
struct Key(
    usize,
    i64,
    i64,
    i64,
    Option<Vec<usize>>,
    Option<Vec<Mode>>,
    bool,
);

fn quantise(v: f64) -> i64 {
    (v / KEY_RESOLUTION).round() as i64
}

fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI { r - t } else { r }
}

impl State {
    fn key(&self, terminal: bool) -> Key {
        Key(
            self.face,
            quantise(self.pos[0]),
            quantise(self.pos[1]),
            quantise(wrap(self.yaw)),
            self.fingers.clone(),
            self.modes.clone(),
            terminal,
        )
    }
}

/// A checked node of the search.
#[derive(Debug, Clone)]
pub struct Node {
    /// The state reached.
    pub state: State,
    /// Cost so far.
    pub g: f64,
    /// Parent node.
    pub parent: Option<usize>,
    /// The motion from the parent.
    pub transition: Option<Transition>,
    /// Its analysed instants.
    pub instants: Vec<Instant>,
    /// The mode vector used at each instant.
    pub choices: Vec<Choice>,
    /// Motion cost of the transition.
    pub motion_cost: f64,
    /// The rest step at the goal has been checked: this is a plan.
    pub terminal: bool,
}

struct Tentative {
    parent: usize,
    transition: Transition,
    instants: Vec<Instant>,
    end: State,
    motion_cost: f64,
    extra_cost: f64,
}

#[derive(PartialEq)]
struct Entry {
    f: f64,
    tick: u64,
    tentative: bool,
    index: usize,
}

impl Eq for Entry {}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        // BinaryHeap is a max-heap: smallest f first, then FIFO.
        o.f.total_cmp(&self.f).then(o.tick.cmp(&self.tick))
    }
}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Counters of a search.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SearchStats {
    /// States expanded.
    pub expanded: usize,
    /// Edges checked.
    pub checked: usize,
    /// LPs solved by the mode engine.
    pub lp_solves: usize,
    /// Rejected edges by reason.
    pub rejections: BTreeMap<String, usize>,
}

impl SearchStats {
    fn reject(&mut self, why: String) {
        *self.rejections.entry(why).or_default() += 1;
    }

    /// The most common rejection and its count.
    pub fn most_common_rejection(&self) -> Option<(&str, usize)> {
        self.rejections
            .iter()
            .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
            .map(|(k, v)| (k.as_str(), *v))
    }
}

/// The result of a search.
#[derive(Debug)]
pub struct SearchResult {
    /// All checked nodes (the explored graph).
    pub nodes: Vec<Node>,
    /// The terminal node of the plan, if one was found.
    pub goal: Option<usize>,
    /// Counters.
    pub stats: SearchStats,
    /// Why the search stopped without a plan.
    pub gave_up: Option<String>,
}

/// The planner's search engine for one task.
pub struct Search<'a> {
    task: &'a Task,
    finger_sets: Vec<Vec<usize>>,
    cache: HashMap<String, Rc<Vec<Choice>>>,
    phi_min: f64,
    rate_min: f64,
    yaw_rate_min: f64,
    /// Worker threads for edge checks (the available cores, read once).
    threads: usize,
}

fn combinations(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut cur = Vec::with_capacity(k);
    fn rec(start: usize, n: usize, k: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == k {
            out.push(cur.clone());
            return;
        }
        for i in start..n {
            cur.push(i);
            rec(i + 1, n, k, cur, out);
            cur.pop();
        }
    }
    rec(0, n, k, &mut cur, &mut out);
    out
}

fn mode_switches(a: &[Mode], b: &[Mode]) -> usize {
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

impl<'a> Search<'a> {
    /// Prepare the search of `task`.
    pub fn new(task: &'a Task) -> Search<'a> {
        let o = &task.object;
        let phi_min = o
            .hull
            .edges
            .iter()
            .map(|e| e.rolling_angle)
            .fold(f64::INFINITY, f64::min);
        let r = o.radius().max(1e-9);
        let p = task.primitives;
        let mut rate_min = f64::INFINITY;
        if p.slide {
            rate_min = rate_min.min(1.0);
        }
        if p.tumble {
            rate_min = rate_min.min(phi_min / (2.0 * r));
        }
        if p.pivot {
            rate_min = rate_min.min(1.0 / r);
        }
        // Cost per radian of yaw change: rotations and pivots at least 1, a tumble at least
        // phi_min per (at most) half a turn.
        let mut yaw_rate_min = f64::INFINITY;
        if p.rotate || p.pivot {
            yaw_rate_min = 1.0;
        }
        if p.tumble {
            yaw_rate_min = yaw_rate_min.min(phi_min / std::f64::consts::PI);
        }
        Search {
            task,
            finger_sets: combinations(task.candidates.len(), task.finger_count),
            cache: HashMap::new(),
            phi_min,
            rate_min,
            yaw_rate_min,
            threads: crate::parallel::available_threads(),
        }
    }

    /// Use `threads` worker threads for edge checks (default: the available cores). The result does
    /// not depend on it.
    pub fn with_threads(mut self, threads: usize) -> Search<'a> {
        self.threads = threads.max(1);
        self
    }

    fn placements(&self, set: &[usize]) -> Vec<FingerPlacement> {
        set.iter()
            .map(|&i| self.task.candidates[i].clone())
            .collect()
    }

    fn at_goal(&self, s: &State) -> bool {
        let g = &self.task.goal;
        let d = ((s.pos[0] - g.position[0]).powi(2) + (s.pos[1] - g.position[1]).powi(2)).sqrt();
        s.face == g.face
            && d <= g.tolerance + 1e-9
            && g.yaw
                .is_none_or(|(y, tol)| wrap(s.yaw - y).abs() <= tol + 1e-9)
    }

    /// Admissible lower bound of the remaining cost: the largest of (distance beyond the tolerance) x
    /// (cheapest cost per metre of the allowed primitives), the smallest rolling angle when the face
    /// must change, and (yaw error beyond the tolerance) x (cheapest cost per radian of yaw).
    fn heuristic(&self, s: &State) -> f64 {
        let g = &self.task.goal;
        let d = ((s.pos[0] - g.position[0]).powi(2) + (s.pos[1] - g.position[1]).powi(2)).sqrt();
        let dist = (d - g.tolerance).max(0.0);
        let h1 = if dist > 0.0 {
            dist * self.rate_min
        } else {
            0.0
        };
        let h2 = if s.face != g.face { self.phi_min } else { 0.0 };
        let h3 = g.yaw.map_or(0.0, |(y, tol)| {
            let dy = (wrap(s.yaw - y).abs() - tol).max(0.0);
            if dy > 0.0 {
                dy * self.yaw_rate_min
            } else {
                0.0
            }
        });
        let h = h1.max(h2).max(h3);
        if h.is_finite() { h } else { 1e12 }
    }

    fn placement(&self, s: &State) -> Placement {
        Placement::resting(&self.task.object, s.face, s.yaw, s.pos)
    }

    /// Yaw of a resting pose on `face`.
    fn yaw_of(&self, p: &Placement, face: usize) -> f64 {
        let rz = p.pose.rotation
            * face_down_rotation(&self.task.object.hull.faces[face].normal).inverse();
        let x = rz * Vector3::x();
        x.y.atan2(x.x)
    }

    fn end_state(&self, from: &State, p: &Placement, fingers: Option<Vec<usize>>) -> State {
        let face = p.face("search").unwrap_or(from.face);
        let t = p.pose.translation.vector;
        State {
            face,
            pos: [t.x, t.y],
            yaw: self.yaw_of(p, face),
            fingers,
            modes: from.modes.clone(),
        }
    }

    /// The geometric successors of a checked node (no LP yet).
    fn successors(&self, index: usize, node: &Node, stats: &mut SearchStats) -> Vec<Tentative> {
        let task = self.task;
        let obj = &task.object;
        let s = &node.state;
        let mut out = Vec::new();
        let Some(fingers) = s.fingers.clone() else {
            return out;
        };
        let from = self.placement(s);
        let mut push = |transition: Transition,
                        r: Result<(Vec<Instant>, Placement)>,
                        motion: f64,
                        extra: f64,
                        fingers: Vec<usize>,
                        stats: &mut SearchStats| {
            match r {
                Ok((instants, p)) => {
                    let end = self.end_state(s, &p, Some(fingers));
                    if end.pos.iter().any(|c| c.abs() > task.workspace) {
                        stats.reject(format!("{} leaves the workspace", transition.name()));
                        return;
                    }
                    out.push(Tentative {
                        parent: index,
                        transition,
                        instants,
                        end,
                        motion_cost: motion,
                        extra_cost: extra,
                    });
                }
                Err(e) => stats.reject(format!("{}: {e}", transition.name())),
            }
        };
        if self.at_goal(s) {
            let inst = from
                .at_rest(obj, Primitive::Rest)
                .map(|i| (vec![i], from.clone()));
            push(Transition::Finish, inst, 0.0, 0.0, fingers.clone(), stats);
        }
        let goal = &task.goal;
        if task.primitives.slide {
            // The 8 lattice directions, plus a straight approach when on the goal face.
            let mut slides: Vec<([f64; 2], f64)> = (0..8)
                .map(|k| {
                    let a = std::f64::consts::FRAC_PI_4 * k as f64;
                    ([a.cos(), a.sin()], task.slide_step)
                })
                .collect();
            let d = [goal.position[0] - s.pos[0], goal.position[1] - s.pos[1]];
            let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if s.face == goal.face && dist > goal.tolerance && dist > 1e-9 {
                slides.push(([d[0] / dist, d[1] / dist], dist));
            }
            for (dir, dist) in slides {
                let r = slide(obj, &from, dir, dist);
                push(
                    Transition::Slide { dir, dist },
                    r,
                    dist,
                    0.0,
                    fingers.clone(),
                    stats,
                );
            }
        }
        if task.primitives.rotate {
            // Both yaw steps, plus a rotation straight to the goal yaw when on the goal face.
            let c = [s.pos[0], s.pos[1]];
            let mut angles = vec![task.yaw_step, -task.yaw_step];
            if let Some((y, tol)) = goal.yaw {
                let angle = wrap(y - s.yaw);
                if s.face == goal.face && angle.abs() > tol {
                    angles.push(angle);
                }
            }
            for angle in angles {
                let r = rotate(obj, &from, angle, c);
                push(
                    Transition::Rotate { angle },
                    r,
                    angle.abs(),
                    0.0,
                    fingers.clone(),
                    stats,
                );
            }
        }
        let face_edges: Vec<usize> = (0..obj.hull.edges.len())
            .filter(|&e| obj.hull.edges[e].faces.contains(&s.face))
            .collect();
        if task.primitives.tumble {
            for &e in &face_edges {
                let r = tumble(obj, &from, e, task.substeps);
                push(
                    Transition::Tumble { edge: e },
                    r,
                    obj.hull.edges[e].rolling_angle,
                    0.0,
                    fingers.clone(),
                    stats,
                );
            }
        }
        if task.primitives.pivot {
            for &e in &face_edges {
                if obj.hull.edges[e].rolling_angle <= task.pivot_tilt {
                    continue;
                }
                for &about in &obj.hull.edges[e].vertices {
                    for angle in [task.pivot_angle, -task.pivot_angle] {
                        let r = pivot_macro(
                            obj,
                            &from,
                            e,
                            about,
                            angle,
                            task.pivot_tilt,
                            task.substeps,
                        );
                        let motion = 2.0 * task.pivot_tilt + angle.abs();
                        push(
                            Transition::Pivot {
                                edge: e,
                                about,
                                angle,
                            },
                            r,
                            motion,
                            0.0,
                            fingers.clone(),
                            stats,
                        );
                    }
                }
            }
        }
        if obj.hull.faces[s.face].is_stable() && s.modes.is_some() {
            for set in &self.finger_sets {
                if *set != fingers && set.iter().all(|&i| task.candidates[i].face != s.face) {
                    let inst = from
                        .at_rest(obj, Primitive::Relocate)
                        .map(|i| (vec![i], from.clone()));
                    push(
                        Transition::Relocate(set.clone()),
                        inst,
                        0.0,
                        task.relocation_cost,
                        set.clone(),
                        stats,
                    );
                }
            }
        }
        out
    }

    /// The scene of an instant and its cache key.
    fn scene_of(
        &self,
        instant: &Instant,
        fingers: &[FingerPlacement],
    ) -> Result<(SceneSpec, String)> {
        let scene = instant.scene(&self.task.object, fingers, &self.task.params)?;
        let spec = clean_scene(SceneSpec::from(&scene));
        let key = scene_key(&spec);
        Ok((spec, key))
    }

    /// Evaluate the scenes not yet cached (in parallel over the available cores; each result depends
    /// only on its scene, so the outcome does not depend on the thread count) and cache them.
    fn evaluate(&mut self, scenes: &[(SceneSpec, String)], stats: &mut SearchStats) -> Result<()> {
        let mut todo: Vec<&(SceneSpec, String)> = Vec::new();
        for s in scenes {
            if !self.cache.contains_key(&s.1) && !todo.iter().any(|t| t.1 == s.1) {
                todo.push(s);
            }
        }
        let min = self.task.min_stability;
        let results = crate::parallel::map_in_order(&todo, self.threads, |s| admissible(&s.0, min));
        for (s, r) in todo.iter().zip(results) {
            let (choices, lps) = r?;
            stats.lp_solves += lps;
            self.cache.insert(s.1.clone(), Rc::new(choices));
        }
        Ok(())
    }

    /// Check a tentative edge: per final mode vector, the fewest switches and the choices.
    fn check(
        &mut self,
        t: &Tentative,
        start_modes: &Option<Vec<Mode>>,
        stats: &mut SearchStats,
    ) -> Result<Vec<(usize, Vec<Choice>)>> {
        stats.checked += 1;
        let fingers = self.placements(t.end.fingers.as_deref().unwrap_or(&[]));
        for inst in &t.instants {
            if let Err(e) = inst.check_fingers(&self.task.object, &fingers) {
                stats.reject(format!(
                    "{}: finger rule ({})",
                    t.transition.name(),
                    short(&e.to_string())
                ));
                return Ok(Vec::new());
            }
        }
        let scenes = t
            .instants
            .iter()
            .map(|i| self.scene_of(i, &fingers))
            .collect::<Result<Vec<_>>>()?;
        // The first instant alone first (most rejections happen there: lifting off a face), then
        // the rest together.
        self.evaluate(&scenes[..1.min(scenes.len())], stats)?;
        if scenes.first().is_some_and(|s| self.cache[&s.1].is_empty()) {
            stats.reject(format!(
                "{}: an instant below min_stability",
                t.transition.name()
            ));
            return Ok(Vec::new());
        }
        self.evaluate(&scenes, stats)?;
        let layers: Vec<Rc<Vec<Choice>>> =
            scenes.iter().map(|s| self.cache[&s.1].clone()).collect();
        if layers.iter().any(|l| l.is_empty()) {
            stats.reject(format!(
                "{}: an instant below min_stability",
                t.transition.name()
            ));
            return Ok(Vec::new());
        }
        // Dynamic programme: (switches, -sum of stability) per choice of the current layer.
        let mut best: Vec<(usize, f64, Vec<usize>)> = layers[0]
            .iter()
            .enumerate()
            .map(|(i, c)| {
                (
                    start_modes
                        .as_ref()
                        .map_or(0, |m| mode_switches(m, &c.modes)),
                    -c.stability,
                    vec![i],
                )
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
                            (
                                sw + mode_switches(
                                    &layers[l - 1][*path.last().unwrap_or(&0)].modes,
                                    &c.modes,
                                ),
                                *neg,
                                path,
                            )
                        })
                        .min_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)))
                        .expect("non-empty layer");
                    let mut p = path.clone();
                    p.push(i);
                    (sw, neg - c.stability, p)
                })
                .collect();
        }
        Ok(best
            .into_iter()
            .map(|(sw, _, path)| {
                (
                    sw,
                    path.iter()
                        .zip(&layers)
                        .map(|(&i, l)| l[i].clone())
                        .collect(),
                )
            })
            .collect())
    }

    /// Run the search. `progress` is called after every expansion with the expansion count.
    pub fn run(&mut self, progress: &mut dyn FnMut(usize)) -> Result<SearchResult> {
        let task = self.task;
        let mut stats = SearchStats::default();
        let mut nodes: Vec<Node> = Vec::new();
        let mut tentatives: Vec<Tentative> = Vec::new();
        let mut heap = BinaryHeap::new();
        let mut best_g: HashMap<Key, f64> = HashMap::new();
        let mut closed: HashSet<Key> = HashSet::new();
        let mut tick = 0u64;
        let root = State {
            face: task.start.0,
            pos: task.start.1,
            yaw: task.start.2,
            fingers: None,
            modes: None,
        };
        // Initial finger placements: free, no instant.
        for set in &self.finger_sets {
            if set.iter().any(|&i| task.candidates[i].face == task.start.0) {
                continue;
            }
            let state = State {
                fingers: Some(set.clone()),
                ..root.clone()
            };
            let h = self.heuristic(&state);
            nodes.push(Node {
                state,
                g: 0.0,
                parent: None,
                transition: Some(Transition::Place(set.clone())),
                instants: Vec::new(),
                choices: Vec::new(),
                motion_cost: 0.0,
                terminal: false,
            });
            heap.push(Entry {
                f: h,
                tick,
                tentative: false,
                index: nodes.len() - 1,
            });
            tick += 1;
        }
        while let Some(entry) = heap.pop() {
            if entry.tentative {
                let t = &tentatives[entry.index];
                let parent = &nodes[t.parent];
                let start_modes = parent.state.modes.clone();
                let g0 = parent.g;
                let results = self.check(t, &start_modes, &mut stats)?;
                let t = &tentatives[entry.index];
                for (switches, choices) in results {
                    let modes = choices.last().map(|c| c.modes.clone());
                    let state = State {
                        modes,
                        ..t.end.clone()
                    };
                    let terminal = t.transition == Transition::Finish;
                    let g =
                        g0 + t.motion_cost + t.extra_cost + task.mode_switch_cost * switches as f64;
                    let key = state.key(terminal);
                    if best_g.get(&key).is_some_and(|&b| b <= g + 1e-12) {
                        continue;
                    }
                    best_g.insert(key, g);
                    let h = if terminal {
                        0.0
                    } else {
                        self.heuristic(&state)
                    };
                    nodes.push(Node {
                        state,
                        g,
                        parent: Some(t.parent),
                        transition: Some(t.transition.clone()),
                        instants: t.instants.clone(),
                        choices,
                        motion_cost: t.motion_cost,
                        terminal,
                    });
                    heap.push(Entry {
                        f: g + h,
                        tick,
                        tentative: false,
                        index: nodes.len() - 1,
                    });
                    tick += 1;
                }
                continue;
            }
            let node = &nodes[entry.index];
            if node.terminal {
                return Ok(SearchResult {
                    goal: Some(entry.index),
                    nodes,
                    stats,
                    gave_up: None,
                });
            }
            let key = node.state.key(false);
            if !closed.insert(key) {
                continue;
            }
            if stats.expanded >= task.max_expansions {
                let reason = format!("expansion limit of {} states reached", task.max_expansions);
                return Ok(SearchResult {
                    goal: None,
                    nodes,
                    stats,
                    gave_up: Some(reason),
                });
            }
            stats.expanded += 1;
            progress(stats.expanded);
            let g = node.g;
            for t in self.successors(entry.index, &nodes[entry.index], &mut stats) {
                let f = g + t.motion_cost + t.extra_cost + self.heuristic(&t.end);
                tentatives.push(t);
                heap.push(Entry {
                    f,
                    tick,
                    tentative: true,
                    index: tentatives.len() - 1,
                });
                tick += 1;
            }
        }
        Ok(SearchResult {
            goal: None,
            nodes,
            stats,
            gave_up: Some("every reachable state was explored".into()),
        })
    }
}

fn short(s: &str) -> String {
    s.split(": ").last().unwrap_or(s).to_string()
}

/// The admissible mode vectors of a scene (stable and reaching `min`), and the LPs solved.
fn admissible(spec: &SceneSpec, min: f64) -> Result<(Vec<Choice>, usize)> {
    let analyzer = Analyzer::new(spec.to_scene()?);
    // Pruned determination first: if even the best vector misses min_stability, no vector reaches
    // it (the best is the maximum), and the exhaustive evaluation is not needed.
    let quick = analyzer.determine(&DetermineOptions::default())?;
    if quick
        .best()
        .and_then(|c| c.stability)
        .is_none_or(|z| z <= 0.0 || z < min - 1e-9)
    {
        return Ok((Vec::new(), quick.lp_solves));
    }
    let d = analyzer.determine(&DetermineOptions {
        exhaustive: true,
        ..Default::default()
    })?;
    let choices = d
        .combinations
        .iter()
        .filter(|c| c.status == Status::Evaluated)
        .filter_map(|c| {
            let z = c.stability?;
            (z > 0.0 && z >= min - 1e-9).then(|| Choice {
                modes: c.modes.clone(),
                stability: z,
                forces: c.forces.clone().unwrap_or_default(),
            })
        })
        .collect();
    Ok((choices, quick.lp_solves + d.lp_solves))
}

/// A cache key for a scene: its JSON with numbers rounded to 1e-9.
fn scene_key(s: &SceneSpec) -> String {
    let t = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{:.9}", crate::numeric::tidy(*x)))
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut k = format!("{}|{}|", t(&s.gravity), s.cone_edges);
    k += &format!(
        "{}|{}|",
        t(&[s.object.mass]),
        s.object
            .inertia
            .iter()
            .map(|r| t(r))
            .collect::<Vec<_>>()
            .join(";")
    );
    for e in &s.environment {
        k += &format!(
            "e{};{};{};{}|",
            t(&e.point),
            t(&e.normal),
            t(&[e.friction]),
            e.velocity.map_or(String::new(), |v| t(&v))
        );
    }
    for f in &s.fingers {
        k += &format!(
            "f{};{};{};{}|",
            t(&f.point),
            t(&f.normal),
            t(&[f.friction]),
            t(&[f.max_normal_force])
        );
    }
    k
}

/// Tilt up on `edge`, pivot about `about` by `angle`, tilt down: the instants of the whole macro.
fn pivot_macro(
    obj: &crate::geometry::RigidObject,
    from: &Placement,
    edge: usize,
    about: usize,
    angle: f64,
    tilt: f64,
    substeps: usize,
) -> Result<(Vec<Instant>, Placement)> {
    let (mut instants, p) = tilt_up(obj, from, edge, tilt, substeps)?;
    let (pi, p) = pivot(obj, &p, about, angle)?;
    instants.extend(pi);
    let (down, p) = tilt_down(obj, &p, substeps)?;
    instants.extend(down);
    Ok((instants, p))
}
