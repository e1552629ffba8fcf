//! The planner's search: lazy A* over object contact states whose edges are kept when the placement
//! module finds a finger set for them, then an assignment of finger sets and modes along the path.
//!
//! A node is an object state (face, position, yaw) plus the *constraints* of its current segment:
//! the object-frame motions done since the fingers were placed (or last relocated). Its fingers are
//! not fixed: any finger set admitted by every constraint will do, and the node carries one such set
//! (a witness). A motion out of a node is kept when the parent's witness, one of the
//! [`RECENT_WITNESSES`] sets found last, or else the first set in the placement module's order is
//! admitted by the motion and all the constraints; a relocation starts a new segment. Edges are
//! pushed with an optimistic cost and checked only when popped.
//!
//! The A* cost is motion cost + relocation cost, with the admissible heuristic of the lattice, so
//! the first goal popped has the least such cost over all plans (a plan's fingers satisfy its
//! segments' constraints, so its path is in this graph). Each goal popped is completed by the
//! assignment (see `assign`): finger sets per segment (among the first [`ASSIGN_SETS`] admitted
//! ones) and modes per instant with the fewest mode switches. The search goes on while a node could
//! still lead to a cheaper complete plan. Guarantee, stated in the summary: the optimal cost lies
//! in `[lower_bound, cost]`, where `lower_bound` is the motion + relocation cost of the first goal;
//! the gap is at most the plan's mode-switch cost, and the plan is optimal (for the lattice and the
//! candidates) when `mode_switch_cost = 0`. (When the whole-lattice phase ends on its own budget
//! the bound is the least estimate left open and the gap can be larger:
//! [`SearchResult::improvement_stopped`].) Complete: if some single finger set makes a lattice
//! path stable, every prefix of that path keeps a witness, so a plan is found (within the limits).
//!
//! Before the search, `prove_unreachable` looks for a local proof that no plan exists (see
//! `StopReason::Infeasible`) and narrows the heuristic to the tumbles some finger set can do. Nodes
//! dominated by another at the same state (a subset of its motions at no more cost, see
//! `dominance`) are dropped; ties in `f` go to the deepest node. The search runs in two phases:
//! first the skeleton (tumbles, direct motions, relocations, and without slides the pivots heading
//! best to the goal: a subgraph, at most [`SKELETON_EXPANSIONS`]), whose plan, if any, is the one
//! to beat; then the whole lattice, pruned by that plan's cost and given at most
//! [`IMPROVE_EXPANSIONS`] to improve it by more than [`IMPROVE_GAP`] of its cost (the stated bound
//! is then the least `f` left open). That phase is skipped when the finger-free lattice already
//! shows it cannot succeed: A* over the object lattice alone (no finger set checked, at most
//! [`FREE_BOUND_EXPANSIONS`] states, [`Lattice::bound_below`]) that reaches an estimate of
//! `(1 - IMPROVE_GAP)` times the plan's cost before any goal proves that no plan costs less, and
//! that estimate is the stated bound. Each
//! phase starts as plain A*; after [`WEIGHTED_AFTER`] expansions of the whole lattice without a
//! plan its priority becomes `g + WEIGHT h` (weighted A*: with a consistent heuristic a plan then
//! costs at most [`WEIGHT`] times the optimum, and the stated lower bound is divided by it). A
//! skeleton that walks by pivots goes weighted the same way: a pivot walk's depth is unbounded and
//! plain A* would spread over every near-equal walk; it only finds the plan to beat. A search that ends without a plan says
//! why: proved infeasible, or which budget ran out, with the checked state nearest the goal by the
//! heuristic.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};
use std::rc::Rc;

use super::assign::{Alternatives, PlannedPath, Segment, SegmentMotion, assign};
use super::diagnosis::{Diagnosis, diagnose};
use super::dominance::Dominance;
use super::edge::EdgeRecord;
use super::lattice::{FreeBound, Lattice, ObjectState, wrap};
use super::rejection::{Rejection, SearchStats};
use super::stop::{Budget, StopReason};
use super::task::Task;
use crate::error::Result;
use crate::modes::Mode;
use crate::placement::{Certificate, FingerSet, LimitReached, MotionId, PlacementLimits, Placer};
use crate::plan::ClosestRecord;
use crate::states::Instant;
use crate::states::Motion;

/// Most expansions of the skeleton phase (see [`Lattice::skeleton_successors`]).
pub const SKELETON_EXPANSIONS: usize = 2_000;

/// Most expansions of the whole-lattice phase spent improving a plan the skeleton found; the
/// stated lower bound is then the least `f` left open.
pub const IMPROVE_EXPANSIONS: usize = 2_000;

/// Most expansions of the finger-free lattice's A* that may show, before the whole-lattice phase,
/// that the skeleton's plan cannot be beaten by more than [`IMPROVE_GAP`] (see
/// [`Lattice::bound_below`]). A finger-free expansion checks no finger set and builds no instant
/// (~25 us, against ~70 us with the instants): `cube_flip_yaw_far` needs between 17,500 and 20,000
/// (then 0.9 s instead of 1.1-1.5 s, bound 6.052 for cost 6.058 instead of 5.196), the other tasks
/// of `plans/` that it bounds fewer than 2,000.
pub const FREE_BOUND_EXPANSIONS: usize = 20_000;

/// Relative gap at which the whole-lattice phase stops improving a plan: once the least `f` left
/// open is at least `(1 - IMPROVE_GAP)` times the plan's cost, the plan stands and that `f` is the
/// stated lower bound.
pub const IMPROVE_GAP: f64 = 1e-3;

/// Expansions of plain A* before the search turns to weighted A* when it has found no plan.
pub const WEIGHTED_AFTER: usize = 1_000;
/// The heuristic's weight after [`WEIGHTED_AFTER`] expansions: a plan then costs at most this many
/// times the optimum (weighted A* with a consistent heuristic).
pub const WEIGHT: f64 = 3.0;

/// Recent witnesses a motion's check tries (after the parent's) before enumerating finger sets.
/// Measured over 97 tasks (the regression set and a fresh user's): 2 solve 12% fewer LPs than
/// none, 4 no fewer than 2; the plans written are the same (the assignment picks the fingers).
pub const RECENT_WITNESSES: usize = 2;

/// Finger sets per segment offered to the assignment.
pub const ASSIGN_SETS: usize = 24;

/// A set's certificates for one motion and whether they are complete (see [`Search::assign_runs`]).
type Known = (Rc<Vec<Certificate>>, bool);

/// Relative margin by which every other mode vector's bounded stability sum must fall short of
/// the assigned vector's for an assignment over the pruned determinations to stand (wider than the
/// assignment's tie, 1e-7, and the LPs' accuracy).
pub const ONE_VECTOR_MARGIN: f64 = 1e-6;

/// Most motions (edges) the search keeps: each costs about 200 bytes with its heap entry, so the
/// store stays near 500 MB however many successors a state has (a 24-sided prism has ~100).
pub const MAX_EDGES: usize = 2_500_000;

/// A checked node of the search.
#[derive(Debug, Clone)]
pub struct Node {
    /// The object state reached.
    pub state: ObjectState,
    /// Motion + relocation cost so far.
    pub g: f64,
    /// Parent node.
    pub parent: Option<usize>,
    /// The motion from the parent.
    pub edge: Option<Rc<EdgeRecord>>,
    /// The motions of the current segment (sorted, no repeats).
    pub constraints: Rc<Vec<MotionId>>,
    /// A finger set admitted by every constraint (`None` before the first motion).
    pub witness: Option<FingerSet>,
    /// The rest step at the goal has been checked: this is a plan.
    pub terminal: bool,
}

struct Tentative {
    parent: usize,
    edge: Rc<EdgeRecord>,
    end: ObjectState,
}

/// What a heap entry stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Item {
    /// An edge pushed with its optimistic cost, checked when popped (index into the tentatives).
    Tentative(usize),
    /// A checked node (index into the nodes).
    Node(usize),
}

#[derive(PartialEq)]
struct Entry {
    f: f64,
    g: f64,
    h: f64,
    tick: u64,
    item: Item,
}

/// `f` to 1e-9: values that differ only by rounding are ties.
fn tie_key(f: f64) -> i64 {
    (f * 1e9).round() as i64
}

impl Eq for Entry {}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        // BinaryHeap is a max-heap: smallest f first, then the deepest (largest g: among plans of
        // equal estimated cost, the one nearest completion), then FIFO.
        tie_key(o.f)
            .cmp(&tie_key(self.f))
            .then(self.g.total_cmp(&o.g))
            .then(o.tick.cmp(&self.tick))
    }
}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// The result of a search.
#[derive(Debug)]
pub struct SearchResult {
    /// All checked nodes (the explored graph).
    pub nodes: Vec<Node>,
    /// The plan, if one was found.
    pub found: Option<Found>,
    /// A lower bound of the optimal cost: the motion + relocation cost of the first goal reached,
    /// divided by `weight`.
    pub lower_bound: Option<f64>,
    /// The heuristic's weight when the search ended: 1 (A*), or [`WEIGHT`] once the search went
    /// past [`WEIGHTED_AFTER`] expansions without a plan.
    pub weight: f64,
    /// Counters.
    pub stats: SearchStats,
    /// Why the search stopped without a plan (or stopped early with one).
    pub stop: Option<StopReason>,
    /// The checked state nearest the goal by the cost-to-go bound.
    pub closest: Option<ClosestRecord>,
    /// What blocked the search, when there is no plan.
    pub diagnosis: Option<Diagnosis>,
    /// The task's deadline (its time limit from the search's start), which writing the plan
    /// honours too.
    pub deadline: Option<std::time::Instant>,
    /// Whether the whole-lattice phase ended after its [`IMPROVE_EXPANSIONS`] with open nodes that
    /// could still beat the skeleton's plan by more than [`IMPROVE_GAP`]: the plan may not be the
    /// best, and `lower_bound` (the least estimate left open) says how far it can be from it.
    pub improvement_stopped: bool,
}

/// A plan the search found.
#[derive(Debug)]
pub struct Found {
    /// Its terminal node.
    pub goal: usize,
    /// Fingers and modes along the path.
    pub path: PlannedPath,
}

/// The search's growing state: the explored graph, the open list and what was found so far.
#[derive(Default)]
struct Frontier {
    nodes: Vec<Node>,
    tentatives: Vec<Tentative>,
    heap: BinaryHeap<Entry>,
    tick: u64,
    /// The heuristic's weight: 1, or [`WEIGHT`] once the search went weighted.
    weight: f64,
    /// The cheapest plan so far.
    best: Option<Found>,
    /// The motion + relocation cost of the first goal the whole-lattice phase popped.
    first_goal: Option<f64>,
    /// The least unweighted `f` left unexpanded when the whole-lattice phase stopped.
    open_bound: Option<f64>,
    /// See [`SearchResult::improvement_stopped`].
    improvement_stopped: bool,
    /// Tentatives that no finger set could do (for the diagnosis).
    rejected: Vec<usize>,
    /// The checked state with the least cost-to-go bound, and that bound.
    closest: Option<(f64, usize)>,
    stats: SearchStats,
}

impl Frontier {
    /// Push `item` with cost so far `g` and cost-to-go bound `h`.
    fn push(&mut self, g: f64, h: f64, item: Item) {
        self.heap.push(Entry {
            f: g + self.weight * h,
            g,
            h,
            tick: self.tick,
            item,
        });
        self.tick += 1;
    }

    fn best_cost(&self) -> Option<f64> {
        self.best.as_ref().map(|b| b.path.cost)
    }

    /// From now on the priority is `g + WEIGHT h` (see the module docs).
    fn go_weighted(&mut self) {
        self.weight = WEIGHT;
        let w = self.weight;
        self.heap = std::mem::take(&mut self.heap)
            .into_iter()
            .map(|e| Entry {
                f: e.g + w * e.h,
                ..e
            })
            .collect();
    }
}

/// The planner's search engine for one task.
pub struct Search<'a> {
    task: &'a Task,
    lattice: Lattice<'a>,
    placer: Placer<'a>,
    heuristic: bool,
    deadline: Option<std::time::Instant>,
    /// Expansions a run may make (the task's `max_expansions` unless lowered).
    max_expansions: usize,
    /// The witnesses most recently found, newest first (see [`RECENT_WITNESSES`]).
    recent: std::collections::VecDeque<FingerSet>,
    /// Never assign over pruned determinations (see [`Search::with_complete_certificates`]).
    complete_certificates: bool,
}

fn with(constraints: &[MotionId], m: MotionId) -> Vec<MotionId> {
    let mut c = constraints.to_vec();
    if let Err(at) = c.binary_search(&m) {
        c.insert(at, m);
    }
    c
}

impl<'a> Search<'a> {
    /// Prepare the search of `task`.
    pub fn new(task: &'a Task) -> Search<'a> {
        let deadline = std::time::Instant::now()
            .checked_add(std::time::Duration::from_secs_f64(task.time_limit));
        let placer = task.placer(
            task.params,
            PlacementLimits {
                max_set_checks: task.max_set_checks,
                deadline,
            },
        );
        Search {
            task,
            lattice: Lattice::new(task),
            placer,
            heuristic: true,
            deadline,
            max_expansions: task.max_expansions,
            recent: std::collections::VecDeque::new(),
            complete_certificates: false,
        }
    }

    /// Use `threads` worker threads for the mode engine (default: the available cores). The result
    /// does not depend on it.
    pub fn with_threads(mut self, threads: usize) -> Search<'a> {
        self.placer = self.placer.with_threads(threads);
        self
    }

    /// Search without the heuristic (Dijkstra's algorithm on the same graph; for tests).
    pub fn without_heuristic(mut self) -> Search<'a> {
        self.heuristic = false;
        self
    }

    /// Evaluate every admissible vector of every set a plan is assigned from, even where the
    /// assignment over the pruned determinations provably stands (see `assign_runs`; for tests).
    pub fn with_complete_certificates(mut self) -> Search<'a> {
        self.complete_certificates = true;
        self
    }

    /// Let the next runs expand at most `expansions` states each (at most the task's
    /// `max_expansions`) and decide at most `set_checks` more (motion, finger set) pairs in all.
    pub fn limit_work(&mut self, expansions: usize, set_checks: u64) {
        self.max_expansions = expansions.min(self.task.max_expansions);
        self.placer.limit_work(set_checks);
    }

    /// (Motion, finger set) pairs decided so far.
    pub fn sets_decided(&self) -> usize {
        self.placer.stats().sets_decided
    }

    /// Refuse finger set `set` for the motion with these instants in the runs from now on (see
    /// [`Placer::ban`]); `false` when it was refused already.
    pub fn ban(&mut self, instants: &[Instant], set: &FingerSet) -> bool {
        self.placer.ban(instants, set)
    }

    fn h(&self, s: &ObjectState) -> f64 {
        if self.heuristic {
            self.lattice.heuristic(s)
        } else {
            0.0
        }
    }

    /// Check a popped tentative edge: the constraints and a witness of the child, or `None`.
    fn check(
        &mut self,
        parent: &Node,
        edge: &EdgeRecord,
        stats: &mut SearchStats,
    ) -> Result<Option<(Vec<MotionId>, FingerSet)>> {
        stats.checked += 1;
        let m = edge.motion_id;
        let name = edge.motion.name();
        if self.placer.too_few_candidates(m) {
            stats.reject(name, Rejection::FingerRule);
            return Ok(None);
        }
        let constraints = if edge.motion.is_relocation() {
            vec![m]
        } else {
            with(&parent.constraints, m)
        };
        if edge.motion.is_relocation()
            && let Some(w) = &parent.witness
            && self.placer.admits(m, w)?
        {
            return Ok(Some((constraints, w.clone())));
        }
        // The parent's witness and the sets that were witnesses lately first: a motion like
        // one done before (the same slide in another direction) is usually admitted by the same
        // fingers, and trying them costs a decision each where the enumeration may take dozens.
        let tried: Vec<FingerSet> = parent
            .witness
            .iter()
            .chain(self.recent.iter())
            .cloned()
            .collect();
        for w in tried {
            if self.admits_all(&constraints, &w)? {
                self.remember(&w);
                return Ok(Some((constraints, w)));
            }
        }
        match self.placer.witness(&constraints)? {
            Some(w) => {
                self.remember(&w);
                Ok(Some((constraints, w)))
            }
            None => {
                stats.reject(name, Rejection::NoFingerSet);
                Ok(None)
            }
        }
    }

    /// Whether `set` is admitted by every motion of `constraints` (newest first).
    fn admits_all(&mut self, constraints: &[MotionId], set: &FingerSet) -> Result<bool> {
        for &m in constraints.iter().rev() {
            if !self.placer.admits(m, set)? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Put `w` first among the recent witnesses.
    fn remember(&mut self, w: &FingerSet) {
        self.recent.retain(|x| x != w);
        self.recent.push_front(w.clone());
        self.recent.truncate(RECENT_WITNESSES);
    }

    /// The lower bound stated with the plan found: the motion + relocation cost of the first goal
    /// the whole-lattice phase popped; when it popped none (the skeleton's plan stood), the least
    /// unweighted `f` it left unexpanded (no unfound plan costs less), at most the plan's cost.
    /// Divided by the weight once the search went weighted.
    fn stated_bound(fr: &Frontier) -> Option<f64> {
        let best = fr.best_cost()?;
        let b = match fr.first_goal {
            Some(g) => g,
            None => {
                let open = fr
                    .heap
                    .iter()
                    .map(|e| e.g + e.h)
                    .chain(fr.open_bound)
                    .fold(f64::INFINITY, f64::min);
                open.min(best)
            }
        };
        Some(b / fr.weight)
    }

    /// The progress record of state `s` whose cost-to-go bound is `h`.
    fn closest_record(&self, s: &ObjectState, h: f64) -> ClosestRecord {
        let g = &self.task.goal;
        ClosestRecord {
            face: s.face,
            position: s.pos.map(crate::numeric::tidy),
            yaw_deg: crate::numeric::tidy(wrap(s.yaw).to_degrees()),
            distance: crate::numeric::tidy(
                (s.pos[0] - g.position[0]).hypot(s.pos[1] - g.position[1]),
            ),
            face_change_deg: crate::numeric::tidy(
                self.lattice.bound().face_angle(s.face).to_degrees(),
            ),
            cost_to_go_bound: crate::numeric::tidy(h),
        }
    }

    /// The placement module's budget that ran out, if one did.
    fn placer_budget(&self) -> Option<Budget> {
        self.placer.limit_reached().map(|limit| match limit {
            LimitReached::Time => Budget::Time(self.task.time_limit),
            LimitReached::SetChecks => Budget::SetChecks,
        })
    }

    /// Can some finger set do `motion` out of `s` (alone)? `None`: a budget ran out first.
    fn can_do(&mut self, s: &ObjectState, motion: &Motion) -> Result<Option<bool>> {
        let instants = self.lattice.instants(s, motion)?;
        let m = self.placer.motion(&instants);
        if self.placer.too_few_candidates(m) {
            return Ok(Some(false));
        }
        let w = self.placer.witness(&[m])?;
        Ok(if w.is_none() && self.placer.limit_reached().is_some() {
            None
        } else {
            Some(w.is_some())
        })
    }

    /// The diagnosis of `motion` out of `s`, which no finger set can do.
    fn diagnose_motion(&mut self, s: &ObjectState, motion: Motion) -> Result<Diagnosis> {
        let instants = self.lattice.instants(s, &motion)?;
        let edge = EdgeRecord {
            motion_id: self.placer.motion(&instants),
            motion,
            motion_cost: 0.0,
            extra_cost: 0.0,
        };
        diagnose(self.task, &mut self.placer, s, &edge, &instants)
    }

    /// Before any search, a proof that the goal cannot be reached, where a local one exists: the
    /// face must change but no tumble is allowed; the goal yaw cannot be reached by the allowed
    /// primitives; no finger set holds the object at rest on the goal face; or no finger set can
    /// do any tumble route from the start face to the goal face (each tumble is the same
    /// object-frame motion at every position and yaw, so one check per tumble decides it
    /// everywhere). Found tumbles that no set can do leave the heuristic's face graph, which
    /// keeps it admissible and makes it larger. Returns the proof in words and a diagnosis.
    fn prove_unreachable(
        &mut self,
        stats: &mut SearchStats,
    ) -> Result<Option<(String, Option<Diagnosis>)>> {
        let task = self.task;
        let start = self.lattice.start();
        let goal = task.goal.face;
        if start.face != goal && !task.primitives.tumble {
            return Ok(Some((
                format!(
                    "the goal face {goal} differs from the start face {} and only tumbles change \
                     the face, but planner.primitives has no `tumble`",
                    start.face
                ),
                None,
            )));
        }
        if let Some(why) = self.lattice.unreachable_yaw() {
            return Ok(Some((why, None)));
        }
        let at_goal = ObjectState {
            face: goal,
            pos: task.goal.position,
            yaw: task.goal.yaw.map_or(0.0, |y| y.0),
        };
        if self.can_do(&at_goal, &Motion::Rest)? == Some(false) {
            let d = self.diagnose_motion(&at_goal, Motion::Rest)?;
            return Ok(Some((
                format!("no finger set holds the object at rest on the goal face {goal}"),
                Some(d),
            )));
        }
        // Breadth first over the tumbles some finger set can do, until the goal face is reached.
        // When only tumbles can turn the object (a goal yaw, no rotations or pivots), every
        // tumble out of every reachable face is decided instead: which turns the routes to the goal
        // face give then decides whether the goal yaw can be reached at all.
        let turns_by_tumbles_only = task.primitives.tumble
            && task.goal.yaw.is_some()
            && !task.primitives.rotate
            && !task.primitives.pivot;
        if start.face == goal && !turns_by_tumbles_only {
            return Ok(None);
        }
        let graph = self.lattice.face_graph().clone();
        let mut reached = vec![false; graph.faces()];
        reached[start.face] = true;
        let mut queue = std::collections::VecDeque::from([start.face]);
        let mut infeasible: Vec<(usize, usize)> = Vec::new();
        let mut complete = true;
        let tumble = |edge: usize| Motion::Tumble {
            edge: crate::states::EdgeRef::Index(edge),
            substeps: task.substeps,
        };
        'faces: while let Some(f) = queue.pop_front() {
            for (next, t) in graph.tumbles_out(f) {
                let edge = t.edge;
                if reached[next] && !turns_by_tumbles_only {
                    continue;
                }
                let from = ObjectState {
                    face: f,
                    pos: [0.0, 0.0],
                    yaw: 0.0,
                };
                let motion = tumble(edge);
                match self.can_do(&from, &motion)? {
                    Some(true) => {
                        if reached[next] {
                            continue;
                        }
                        reached[next] = true;
                        if next == goal && !turns_by_tumbles_only {
                            break 'faces;
                        }
                        queue.push_back(next);
                    }
                    Some(false) => {
                        stats.reject(motion.name(), Rejection::NoFingerSet);
                        infeasible.push((f, edge));
                    }
                    None => {
                        complete = false;
                        break 'faces;
                    }
                }
            }
        }
        let feasible = graph.filtered(|f, e| !infeasible.contains(&(f, e)));
        if complete && !reached[goal] {
            let faces: Vec<String> = (0..graph.faces())
                .filter(|&f| reached[f])
                .map(|f| f.to_string())
                .collect();
            let diagnosis = match infeasible.first() {
                Some(&(f, e)) => {
                    let from = ObjectState {
                        face: f,
                        pos: if f == start.face {
                            start.pos
                        } else {
                            [0.0, 0.0]
                        },
                        yaw: if f == start.face { start.yaw } else { 0.0 },
                    };
                    Some(self.diagnose_motion(&from, tumble(e))?)
                }
                None => None,
            };
            return Ok(Some((
                format!(
                    "the goal face {goal} cannot be reached: no finger set can do any tumble \
                     route to it from the start face {}; the faces that tumbles can reach are {}",
                    start.face,
                    faces.join(", ")
                ),
                diagnosis,
            )));
        }
        self.lattice.use_feasible_faces(&feasible);
        if turns_by_tumbles_only
            && complete
            && let (Some((yaw, tol)), Some(turns)) =
                (task.goal.yaw, self.lattice.bound().route_turns(start.face))
            && !turns
                .iter()
                .any(|t| wrap(start.yaw + t - yaw).abs() <= tol + super::heuristic::SAME_TURN)
        {
            let mut yaws: Vec<f64> = turns
                .iter()
                .map(|t| wrap(start.yaw + t).to_degrees())
                .collect();
            yaws.sort_by(f64::total_cmp);
            let landing: Vec<String> = yaws.iter().take(12).map(|y| format!("{y:.1}")).collect();
            return Ok(Some((
                format!(
                    "the goal yaw {:.1} deg cannot be reached: without `rotate` or `pivot` only \
                     tumbles turn the object, and the tumble routes some finger set can do from \
                     the start face {} land on the goal face {goal} at yaw {}{} deg only",
                    yaw.to_degrees(),
                    start.face,
                    landing.join(", "),
                    if turns.len() > 12 { ", ..." } else { "" }
                ),
                None,
            )));
        }
        Ok(None)
    }

    /// The first rejected motion (in search order) that no finger set can do even alone.
    fn blocked_motion<'t>(
        &mut self,
        tentatives: &'t [Tentative],
        rejected: &[usize],
    ) -> Result<Option<&'t Tentative>> {
        self.placer
            .extend_limits(20_000, self.task.diagnosis_seconds());
        let mut seen = HashSet::new();
        for &i in rejected {
            let t = &tentatives[i];
            if !seen.insert(t.edge.motion_id) || seen.len() > 64 {
                continue;
            }
            if self.placer.witness(&[t.edge.motion_id])?.is_none() {
                return Ok(Some(t));
            }
        }
        Ok(None)
    }

    /// Complete the path ending at `goal` with finger sets and modes.
    fn complete(&mut self, nodes: &[Node], goal: usize) -> Result<Option<PlannedPath>> {
        let mut path = Vec::new();
        let mut cur = Some(goal);
        while let Some(i) = cur {
            path.push(i);
            cur = nodes[i].parent;
        }
        path.reverse();
        // Segments: runs of edges, a relocation starting a new one; each ends at a node whose
        // constraints are the whole segment's.
        let mut runs: Vec<(Vec<usize>, usize)> = Vec::new();
        for &i in &path[1..] {
            let edge = nodes[i].edge.as_ref().expect("non-root node has an edge");
            if runs.is_empty() || edge.motion.is_relocation() {
                runs.push((Vec::new(), i));
            }
            let run = runs.last_mut().expect("a run");
            run.0.push(i);
            run.1 = i;
        }
        // First with each segment's witness alone: if that needs no mode switch, no other set
        // can do better. Otherwise offer the assignment the first ASSIGN_SETS admitted sets.
        let witnesses: Vec<Vec<FingerSet>> = runs
            .iter()
            .map(|(_, last)| nodes[*last].witness.iter().cloned().collect())
            .collect();
        let quick = self.assign_runs(nodes, &runs, witnesses)?;
        if quick
            .as_ref()
            .is_some_and(|p| p.switches == 0 || self.task.mode_switch_cost == 0.0)
        {
            return Ok(quick);
        }
        let mut sets_per_run = Vec::with_capacity(runs.len());
        for (_, last) in &runs {
            let sets = self.placer.search(&nodes[*last].constraints, ASSIGN_SETS)?;
            if sets.is_empty() {
                return Ok(quick);
            }
            sets_per_run.push(sets);
        }
        let full = self.assign_runs(nodes, &runs, sets_per_run)?;
        Ok(match (quick, full) {
            (Some(q), Some(f)) => Some(if f.cost < q.cost - 1e-12 { f } else { q }),
            (q, f) => f.or(q),
        })
    }

    /// The assignment over `runs` (segments of path node indices) with these sets per segment.
    ///
    /// The sets' certificates are completed (every admissible vector evaluated, once per pair)
    /// unless the assignment over what admission found is provably the assignment over every
    /// vector: one set per run, switches costing something, and that assignment one vector `w`
    /// at every step with no mode switch, while every other vector either has force fingers
    /// wherever `w` has them (then it is no more stable at any step, by the paper's first
    /// monotonicity fact, and comes after `w` in enumeration order, so the tie rule keeps `w`),
    /// or, with its stability bounded from above by what admission evaluated
    /// ([`Placer::stability_bounds`]), is not admissible at some step or sums to clearly less
    /// stability than `w` (the assignment's rule: no switch, then the largest sum). Such a plan's
    /// alternatives are found from the screenings if the execution model needs them.
    fn assign_runs(
        &mut self,
        nodes: &[Node],
        runs: &[(Vec<usize>, usize)],
        sets_per_run: Vec<Vec<FingerSet>>,
    ) -> Result<Option<PlannedPath>> {
        if sets_per_run.iter().any(|s| s.is_empty()) {
            return Ok(None);
        }
        let motion_of = |i: usize| nodes[i].edge.as_ref().expect("edge").motion_id;
        // Per run, per member motion, per set: the certificates known, and whether complete.
        let mut certs = Vec::with_capacity(runs.len());
        for ((members, _), sets) in runs.iter().zip(&sets_per_run) {
            let mut per_member = Vec::with_capacity(members.len());
            for &i in members {
                let mut per_set = Vec::with_capacity(sets.len());
                for s in sets {
                    let Some(c) = self.placer.known_certificates(motion_of(i), s) else {
                        return Ok(None);
                    };
                    per_set.push(c);
                }
                per_member.push(per_set);
            }
            certs.push(per_member);
        }
        let instants: Vec<Vec<Vec<Instant>>> = runs
            .iter()
            .map(|(members, _)| {
                members
                    .iter()
                    .map(|&i| self.instants_of(nodes, i))
                    .collect::<Result<Vec<_>>>()
            })
            .collect::<Result<Vec<_>>>()?;
        let complete = certs.iter().flatten().flatten().all(|(_, done)| *done);
        if !complete
            && !self.complete_certificates
            && self.task.mode_switch_cost > 0.0
            && sets_per_run.iter().all(|s| s.len() == 1)
            && let Some(mut path) = self.assign_with(nodes, runs, &sets_per_run, &certs, &instants)
            && path.switches == 0
            && self.no_other_vector(&path, runs, &sets_per_run, &motion_of)
        {
            let ids = runs.iter().flat_map(|(members, _)| members);
            for (pm, &i) in path.motions.iter_mut().zip(ids) {
                if let Some(s) = self.placer.screenings(motion_of(i), &pm.fingers) {
                    pm.admissible = s.iter().cloned().map(Alternatives::Screened).collect();
                }
            }
            return Ok(Some(path));
        }
        for (((members, _), sets), per_member) in runs.iter().zip(&sets_per_run).zip(&mut certs) {
            for (&i, per_set) in members.iter().zip(per_member) {
                for (s, (c, done)) in sets.iter().zip(per_set) {
                    if !*done {
                        let Some(all) = self.placer.certificates(motion_of(i), s)? else {
                            return Ok(None);
                        };
                        *c = all;
                    }
                }
            }
        }
        Ok(self.assign_with(nodes, runs, &sets_per_run, &certs, &instants))
    }

    /// [`assign`] over `runs` with these sets and certificates (per run, member, set).
    fn assign_with(
        &self,
        nodes: &[Node],
        runs: &[(Vec<usize>, usize)],
        sets_per_run: &[Vec<FingerSet>],
        certs: &[Vec<Vec<Known>>],
        instants: &[Vec<Vec<Instant>>],
    ) -> Option<PlannedPath> {
        let segments: Vec<Segment> = runs
            .iter()
            .zip(sets_per_run)
            .zip(certs)
            .zip(instants)
            .map(|((((members, _), sets), certs), instants)| Segment {
                sets: sets.clone(),
                motions: members
                    .iter()
                    .zip(certs)
                    .zip(instants)
                    .map(|((&i, per_set), instants)| {
                        let e = nodes[i].edge.as_ref().expect("edge");
                        let parent = nodes[i].parent.expect("non-root node has a parent");
                        SegmentMotion {
                            motion: &e.motion,
                            from: self.lattice.placement_of(&nodes[parent].state),
                            instants,
                            motion_cost: e.motion_cost,
                            extra_cost: e.extra_cost,
                            choices: per_set
                                .iter()
                                .map(|(c, _)| c.iter().map(|c| c.choices.as_slice()).collect())
                                .collect(),
                        }
                    })
                    .collect(),
            })
            .collect();
        assign(&segments, self.task.mode_switch_cost)
    }

    /// Whether no mode vector but the one of `path` (the same at every step) can be admissible
    /// at every step of `runs` (one set each) with a stability sum within
    /// [`ONE_VECTOR_MARGIN`] of its own (see [`Search::assign_runs`]).
    fn no_other_vector(
        &self,
        path: &PlannedPath,
        runs: &[(Vec<usize>, usize)],
        sets_per_run: &[Vec<FingerSet>],
        motion_of: &dyn Fn(usize) -> MotionId,
    ) -> bool {
        let Some(w) = path.motions.first().and_then(|m| m.choices.first()) else {
            return false;
        };
        let own: f64 = path
            .motions
            .iter()
            .flat_map(|m| &m.choices)
            .map(|c| c.stability)
            .sum();
        let vectors = crate::modes::enumerate_mode_vectors(w.modes.len());
        let mut sums: Vec<Option<f64>> = vec![Some(0.0); vectors.len()];
        for ((members, _), sets) in runs.iter().zip(sets_per_run) {
            for &i in members {
                let Some(bounds) = self.placer.stability_bounds(motion_of(i), &sets[0]) else {
                    return false;
                };
                for b in bounds {
                    for (sum, z) in sums.iter_mut().zip(b) {
                        *sum = sum.zip(z).map(|(a, z)| a + z);
                    }
                }
            }
        }
        // A vector with force fingers where `w` has them and more is no more stable at any step
        // and comes after `w` in enumeration order: a tie keeps `w`.
        let more_force = |v: &[Mode]| {
            v != w.modes.as_slice()
                && v.iter()
                    .zip(&w.modes)
                    .all(|(a, b)| *b != Mode::Force || *a == Mode::Force)
        };
        vectors.iter().zip(sums).all(|(v, sum)| {
            *v == w.modes
                || more_force(v)
                || sum.is_none_or(|t| t < own * (1.0 - ONE_VECTOR_MARGIN))
        })
    }

    /// The instants of node `i`'s edge, recomputed from its parent's state.
    fn instants_of(&self, nodes: &[Node], i: usize) -> Result<Vec<Instant>> {
        let (Some(p), Some(e)) = (nodes[i].parent, nodes[i].edge.as_ref()) else {
            return Ok(Vec::new());
        };
        self.lattice.instants(&nodes[p].state, &e.motion)
    }

    /// Run the search. `progress` is called after every expansion with the expansion count.
    pub fn run(&mut self, progress: &mut dyn FnMut(usize)) -> Result<SearchResult> {
        let mut fr = Frontier {
            weight: 1.0,
            ..Frontier::default()
        };
        let start = self.lattice.start();
        let proof = self.prove_unreachable(&mut fr.stats)?;
        let h0 = self.h(&start);
        let proof = proof.or_else(|| {
            (!h0.is_finite()).then(|| {
                (
                    "no allowed primitive covers what the goal needs from the start (distance, \
                     yaw or face)"
                        .to_string(),
                    None,
                )
            })
        });
        if let Some((why, diagnosis)) = proof {
            self.count_placement(&mut fr.stats);
            return Ok(self.finish(fr, Some(StopReason::Infeasible(why)), diagnosis));
        }
        fr.nodes.push(Node {
            state: start,
            g: 0.0,
            parent: None,
            edge: None,
            constraints: Rc::new(Vec::new()),
            witness: None,
            terminal: false,
        });
        // The skeleton first (a plan to beat, found in few expansions when the route is the face
        // graph's), then the whole lattice, pruned by that plan's cost. Without tumbles, slides,
        // rotations or pivots there is no skeleton.
        let p = self.task.primitives;
        let phases: &[Phase] = if (p.tumble || p.slide || p.rotate || p.pivot) && self.heuristic {
            &[Phase::Skeleton, Phase::Lattice]
        } else {
            &[Phase::Lattice]
        };
        let mut stop = None;
        for &phase in phases {
            if phase == Phase::Lattice && self.free_bound_settles(&mut fr) {
                break;
            }
            stop = self.run_phase(&mut fr, phase, h0, progress)?;
            if stop.is_some() {
                break;
            }
        }
        if fr.best.is_none() && stop.is_none() {
            stop = Some(StopReason::Infeasible(
                "every reachable state was explored: no finger set (or sequence of sets with \
                 relocations) makes any route to the goal stable"
                    .into(),
            ));
        }
        // The counters are the search's; the diagnosis' own work is not counted.
        self.count_placement(&mut fr.stats);
        let diagnosis = if fr.best.is_none() {
            self.diagnose_search(&fr)?
        } else {
            None
        };
        Ok(self.finish(fr, stop, diagnosis))
    }

    /// Whether the finger-free lattice shows that no plan beats the skeleton's by more than
    /// [`IMPROVE_GAP`] of its cost (the whole-lattice phase could then find nothing better): its
    /// A* stopped at that cost, within [`FREE_BOUND_EXPANSIONS`]. The bound it proves becomes the
    /// stated one.
    fn free_bound_settles(&self, fr: &mut Frontier) -> bool {
        let Some(c) = fr.best_cost() else {
            return false;
        };
        let limit = c * (1.0 - IMPROVE_GAP);
        let bound = match self.lattice.bound_below(FREE_BOUND_EXPANSIONS, limit) {
            FreeBound::Optimum(l) | FreeBound::AtLeast(l) if l >= limit - 1e-12 => l,
            _ => return false,
        };
        fr.heap.clear();
        fr.weight = 1.0;
        fr.open_bound = Some(bound.min(c));
        true
    }

    /// One phase of the search from the root; `Some` when a budget ends the whole search.
    fn run_phase(
        &mut self,
        fr: &mut Frontier,
        phase: Phase,
        h0: f64,
        progress: &mut dyn FnMut(usize),
    ) -> Result<Option<StopReason>> {
        let lattice_phase = phase == Phase::Lattice;
        fr.heap.clear();
        // Each phase starts as plain A*: a skeleton that went weighted only found a plan to beat.
        fr.weight = 1.0;
        let mut seen = Dominance::default();
        let mut closed = Dominance::default();
        fr.push(0.0, h0, Item::Node(0));
        let mut expanded = 0usize;
        while let Some(entry) = fr.heap.pop() {
            // The whole lattice stops improving once no open node can beat the plan by more than
            // IMPROVE_GAP of its cost (a plateau of equal estimates can hold thousands of nodes).
            if fr.best_cost().is_some_and(|c| {
                entry.f >= c - 1e-12 || (lattice_phase && entry.f >= c * (1.0 - IMPROVE_GAP))
            }) {
                if lattice_phase {
                    fr.open_bound = Some(entry.g + entry.h);
                }
                return Ok(None);
            }
            if let Some(b) = self.placer_budget() {
                return Ok(Some(StopReason::Budget(b)));
            }
            let index = match entry.item {
                Item::Tentative(t) => {
                    self.accept(fr, &mut seen, t)?;
                    continue;
                }
                Item::Node(i) if fr.nodes[i].terminal => {
                    self.reach_goal(fr, i, lattice_phase)?;
                    continue;
                }
                Item::Node(i) => i,
            };
            let n = &fr.nodes[index];
            if !closed.admit((n.state.key(), false), &n.constraints, n.g) {
                continue;
            }
            if fr.stats.expanded >= self.max_expansions {
                if lattice_phase {
                    fr.open_bound = Some(entry.g + entry.h);
                }
                return Ok(Some(StopReason::Budget(Budget::Expansions(
                    self.max_expansions,
                ))));
            }
            if fr.tentatives.len() >= MAX_EDGES {
                return Ok(Some(StopReason::Budget(Budget::Motions(MAX_EDGES))));
            }
            if phase == Phase::Skeleton && expanded >= SKELETON_EXPANSIONS {
                return Ok(None);
            }
            if lattice_phase && fr.best.is_some() && expanded >= IMPROVE_EXPANSIONS {
                // A plan to beat exists: stop improving it, stating the least f left open.
                fr.open_bound = Some(entry.g + entry.h);
                fr.improvement_stopped = fr.first_goal.is_none();
                return Ok(None);
            }
            fr.stats.expanded += 1;
            expanded += 1;
            progress(fr.stats.expanded);
            if expanded == WEIGHTED_AFTER
                && fr.best.is_none()
                && self.heuristic
                && (lattice_phase || self.lattice.walks())
            {
                fr.go_weighted();
            }
            self.expand(fr, index, phase);
        }
        Ok(None)
    }

    /// Push the successors of node `index` as tentatives.
    fn expand(&mut self, fr: &mut Frontier, index: usize, phase: Phase) {
        let node = &fr.nodes[index];
        let placed = node.witness.is_some();
        let g = node.g;
        let successors = match phase {
            Phase::Skeleton => self
                .lattice
                .skeleton_successors(&node.state, placed, &mut fr.stats),
            Phase::Lattice => self.lattice.successors(&node.state, placed, &mut fr.stats),
        };
        for e in successors {
            let h = self.h(&e.end);
            if !h.is_finite() {
                continue;
            }
            let motion_id = self.placer.motion(&e.instants);
            fr.tentatives.push(Tentative {
                parent: index,
                end: e.end,
                edge: Rc::new(EdgeRecord {
                    motion: e.motion,
                    motion_id,
                    motion_cost: e.motion_cost,
                    extra_cost: e.extra_cost,
                }),
            });
            let t = fr.tentatives.len() - 1;
            fr.push(g + e.motion_cost + e.extra_cost, h, Item::Tentative(t));
        }
    }

    /// Check the popped tentative `t`; a motion some finger set can do becomes a node.
    fn accept(&mut self, fr: &mut Frontier, seen: &mut Dominance, t: usize) -> Result<()> {
        let (parent, edge, end) = {
            let t = &fr.tentatives[t];
            (t.parent, t.edge.clone(), t.end.clone())
        };
        let Some((constraints, witness)) = self.check(&fr.nodes[parent], &edge, &mut fr.stats)?
        else {
            fr.rejected.push(t);
            return Ok(());
        };
        let terminal = edge.motion == Motion::Rest;
        let g = fr.nodes[parent].g + edge.motion_cost + edge.extra_cost;
        let constraints = Rc::new(constraints);
        if !seen.admit((end.key(), terminal), &constraints, g) {
            return Ok(());
        }
        let h = if terminal { 0.0 } else { self.h(&end) };
        if !h.is_finite() {
            return Ok(());
        }
        if !terminal && fr.closest.is_none_or(|(b, _)| h < b - 1e-12) {
            fr.closest = Some((h, fr.nodes.len()));
        }
        fr.nodes.push(Node {
            state: end,
            g,
            parent: Some(parent),
            edge: Some(edge),
            constraints,
            witness: Some(witness),
            terminal,
        });
        fr.push(g, h, Item::Node(fr.nodes.len() - 1));
        Ok(())
    }

    /// A terminal node popped: complete it with fingers and modes; keep it if it is cheaper.
    fn reach_goal(&mut self, fr: &mut Frontier, index: usize, lattice_phase: bool) -> Result<()> {
        if lattice_phase {
            fr.first_goal.get_or_insert(fr.nodes[index].g);
        }
        if let Some(path) = self.complete(&fr.nodes, index)?
            && fr.best_cost().is_none_or(|c| path.cost < c - 1e-12)
        {
            fr.best = Some(Found { goal: index, path });
        }
        Ok(())
    }

    /// The diagnosis of a search without a plan: the first rejected motion no set can do alone.
    fn diagnose_search(&mut self, fr: &Frontier) -> Result<Option<Diagnosis>> {
        let Some(t) = self.blocked_motion(&fr.tentatives, &fr.rejected)? else {
            return Ok(None);
        };
        let from = &fr.nodes[t.parent].state;
        let instants = self.lattice.instants(from, &t.edge.motion)?;
        Ok(Some(diagnose(
            self.task,
            &mut self.placer,
            from,
            &t.edge,
            &instants,
        )?))
    }

    /// Copy the placement module's counters into `stats`.
    fn count_placement(&self, stats: &mut SearchStats) {
        stats.placement = self.placer.stats().clone();
        stats.lp_solves = stats.placement.lp_solves;
    }

    /// The result of the search that ended with `stop`.
    fn finish(
        &self,
        fr: Frontier,
        stop: Option<StopReason>,
        diagnosis: Option<Diagnosis>,
    ) -> SearchResult {
        let closest = fr
            .closest
            .map(|(h, i)| self.closest_record(&fr.nodes[i].state, h));
        let lower_bound = Self::stated_bound(&fr);
        SearchResult {
            nodes: fr.nodes,
            found: fr.best,
            lower_bound,
            weight: fr.weight,
            stats: fr.stats,
            stop,
            closest,
            diagnosis,
            deadline: self.deadline,
            improvement_stopped: fr.improvement_stopped,
        }
    }
}

/// The two phases of a search (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Tumbles, direct motions and relocations only, at most [`SKELETON_EXPANSIONS`].
    Skeleton,
    /// The whole lattice, pruned by the skeleton's plan.
    Lattice,
}
