//! The placement module's engine: per object-frame motion, which finger sets make every instant
//! admissible, found lazily by a branch-and-bound over the sets with sound cheap rejections first.

use std::collections::HashMap;
use std::rc::Rc;
use std::time::Instant as Clock;

use super::bound::{BoundOutcome, Cut, InstantBound};
use super::certify::{Certificate, Screening};
use super::finger_set::{Combinations, FingerSet};
use super::motion_key::MotionKey;
use crate::error::Result;
use crate::geometry::RigidObject;
use crate::mechanics::{FingerColumns, Statics};
use crate::modes::{Analyzer, enumerate_mode_vectors};
use crate::states::{ContactParams, FingerPlacement, Instant};

/// Most cuts kept per motion (more make the enumeration's pruning test slower than it saves).
const MAX_CUTS_PER_MOTION: usize = 400;
/// Most cut entries (cuts x candidates) kept in all: 128 MB of gains.
const MAX_CUT_ENTRIES: usize = 16_000_000;

/// Index of an object-frame motion known to a [`Placer`].
pub type MotionId = usize;

/// How a finger set was rejected for a motion (cheapest test first).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SetRejection {
    /// A finger sits on a face touching the table, or at or below the table, at some instant.
    FingerRule,
    /// A cut left by an earlier all-position check.
    Cut,
    /// The all-position check (a Farkas certificate) at some instant.
    Bound,
    /// The mode engine: no mode vector reaches the required stability at some instant.
    ModeEngine,
}

/// Counters of the placement module.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlacementStats {
    /// Distinct object-frame motions.
    pub motions: usize,
    /// (motion, finger set) pairs decided.
    pub sets_decided: usize,
    /// Rejections by kind.
    pub rejected_by_rule: usize,
    /// Rejections by a cut.
    pub rejected_by_cut: usize,
    /// Rejections by the all-position check.
    pub rejected_by_bound: usize,
    /// Rejections by the mode engine.
    pub rejected_by_engine: usize,
    /// Sets the mode engine certified.
    pub admitted: usize,
    /// Cuts kept.
    pub cuts: usize,
    /// LPs solved by the mode engine.
    pub lp_solves: usize,
    /// Instants whose LPs the solver could not decide (the set is then not admitted).
    pub solver_failures: usize,
}

/// The best finger set the mode engine evaluated for a motion: what a "no plan" report names.
#[derive(Debug, Clone, PartialEq)]
pub struct BestSet {
    /// The set.
    pub set: FingerSet,
    /// The smallest over the instants of the best admissible-or-not stability (`None`: some
    /// instant has no equilibrium).
    pub stability: Option<f64>,
    /// The instant with that smallest value.
    pub instant: usize,
}

/// What is known about one object-frame motion.
struct MotionModel {
    instants: Vec<Instant>,
    /// Candidates that pass the finger rules at every instant.
    allowed: Vec<bool>,
    /// The all-position check per instant, built on first use.
    bounds: Option<Vec<InstantBound>>,
    cuts: Vec<Cut>,
    verdicts: HashMap<FingerSet, Verdict>,
    best: Option<BestSet>,
    /// Sets refused for this motion whatever their verdict (see [`Placer::ban`]).
    banned: Vec<FingerSet>,
}

/// The placer's verdict on one (motion, finger set) pair.
enum Verdict {
    /// Some instant has no admissible mode vector (or a cheaper test said so).
    Rejected,
    /// Every instant has one: the screenings, completed when a plan is assigned from the set.
    Admitted(Vec<Screening>),
    /// Completed: every admissible mode vector of every instant.
    Certified(Rc<Vec<Certificate>>),
}

/// Proposes and certifies finger sets for object-frame motions (see the module docs).
pub struct Placer<'a> {
    object: &'a RigidObject,
    params: ContactParams,
    candidates: &'a [FingerPlacement],
    columns: Vec<FingerColumns>,
    fingers: usize,
    min_stability: f64,
    threads: usize,
    motions: Vec<MotionModel>,
    index: HashMap<MotionKey, MotionId>,
    witnesses: HashMap<Vec<MotionId>, Option<FingerSet>>,
    stats: PlacementStats,
    work_left: u64,
    deadline: Option<Clock>,
    limit: Option<LimitReached>,
}

/// Which of a placer's limits stopped it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitReached {
    /// `max_set_checks` pairs were decided.
    SetChecks,
    /// The deadline passed.
    Time,
}

impl std::fmt::Display for LimitReached {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LimitReached::SetChecks => "the work limit (planner.max_set_checks) was reached",
            LimitReached::Time => "the time limit (planner.time_limit_s) was reached",
        })
    }
}

/// Limits of a placer's work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacementLimits {
    /// At most this many (motion, finger set) pairs are decided.
    pub max_set_checks: u64,
    /// Stop when this moment has passed.
    pub deadline: Option<Clock>,
}

impl<'a> Placer<'a> {
    /// A placer for `fingers` fingers on `candidates` (object frame) of `object`, requiring
    /// stability `min_stability` at every instant.
    pub fn new(
        object: &'a RigidObject,
        params: ContactParams,
        candidates: &'a [FingerPlacement],
        fingers: usize,
        min_stability: f64,
        limits: PlacementLimits,
    ) -> Placer<'a> {
        let u = *object.scaling();
        let columns = candidates
            .iter()
            .map(|c| {
                FingerColumns::new(
                    &u,
                    &c.point,
                    &c.normal,
                    params.finger_friction,
                    params.cone_edges,
                    params.max_normal_force,
                )
            })
            .collect();
        Placer {
            object,
            params,
            candidates,
            columns,
            fingers,
            min_stability,
            threads: crate::parallel::available_threads(),
            motions: Vec::new(),
            index: HashMap::new(),
            witnesses: HashMap::new(),
            stats: PlacementStats::default(),
            work_left: limits.max_set_checks,
            deadline: limits.deadline,
            limit: None,
        }
    }

    /// Use `threads` worker threads for the mode engine (the results do not depend on it).
    pub fn with_threads(mut self, threads: usize) -> Placer<'a> {
        self.threads = threads.max(1);
        self
    }

    /// Counters.
    pub fn stats(&self) -> &PlacementStats {
        &self.stats
    }

    /// Why the placer stopped working (a work or time limit), if it did.
    pub fn limit_reached(&self) -> Option<LimitReached> {
        self.limit
    }

    /// Register the motion with these instants (object frame decides; see [`MotionKey`]).
    pub fn motion(&mut self, instants: &[Instant]) -> MotionId {
        let key = MotionKey::of(instants);
        if let Some(&id) = self.index.get(&key) {
            return id;
        }
        let allowed = self
            .candidates
            .iter()
            .map(|c| {
                instants.iter().all(|i| {
                    i.check_fingers(self.object, std::slice::from_ref(c))
                        .is_ok()
                })
            })
            .collect();
        self.motions.push(MotionModel {
            instants: instants.to_vec(),
            allowed,
            bounds: None,
            cuts: Vec::new(),
            verdicts: HashMap::new(),
            best: None,
            banned: Vec::new(),
        });
        self.stats.motions += 1;
        let id = self.motions.len() - 1;
        self.index.insert(key, id);
        id
    }

    /// Refuse `set` for the motion with these instants from now on, whatever its verdict (the
    /// planner bans a motion's set that does not execute; see `planner::plan`). Forgets the
    /// witnesses found so far, since the banned set may be one. `false` when it was banned
    /// already.
    pub fn ban(&mut self, instants: &[Instant], set: &FingerSet) -> bool {
        let m = self.motion(instants);
        if self.motions[m].banned.contains(set) {
            return false;
        }
        self.motions[m].banned.push(set.clone());
        self.witnesses.clear();
        true
    }

    /// Whether no candidate at all passes the finger rules of motion `m` with `fingers` fingers.
    pub fn too_few_candidates(&self, m: MotionId) -> bool {
        self.motions[m].allowed.iter().filter(|a| **a).count() < self.fingers
    }

    /// The best set the mode engine has seen for motion `m`.
    pub fn best_set(&self, m: MotionId) -> Option<&BestSet> {
        self.motions[m].best.as_ref()
    }

    /// What is known of an admitted set's admissible vectors without evaluating more: per instant,
    /// the certificate (`true`: every admissible vector; `false`: those of the pruned determination
    /// only, see [`Screening`]). `None` for a set not admitted or banned.
    pub fn known_certificates(
        &self,
        m: MotionId,
        set: &FingerSet,
    ) -> Option<(Rc<Vec<Certificate>>, bool)> {
        if self.motions[m].banned.contains(set) {
            return None;
        }
        match self.motions[m].verdicts.get(set)? {
            Verdict::Rejected => None,
            Verdict::Certified(c) => Some((c.clone(), true)),
            Verdict::Admitted(s) => Some((
                Rc::new(
                    s.iter()
                        .map(|s| s.pruned_certificate(self.min_stability))
                        .collect(),
                ),
                false,
            )),
        }
    }

    /// Per instant of motion `m` with admitted `set`, per mode vector in enumeration order: an
    /// upper bound of its stability if it may be admissible, `None` if it is not (exact once the
    /// set's certificates are complete; see [`Screening::stability_bounds`]).
    pub fn stability_bounds(&self, m: MotionId, set: &FingerSet) -> Option<Vec<Vec<Option<f64>>>> {
        let min = self.min_stability;
        match self.motions[m].verdicts.get(set)? {
            Verdict::Rejected => None,
            Verdict::Admitted(s) => Some(
                s.iter()
                    .map(|s| s.stability_bounds(min).into_iter().map(|b| b.1).collect())
                    .collect(),
            ),
            Verdict::Certified(c) => {
                let vectors = enumerate_mode_vectors(set.0.len());
                Some(
                    c.iter()
                        .map(|c| {
                            vectors
                                .iter()
                                .map(|v| {
                                    c.choices
                                        .iter()
                                        .find(|x| &x.modes == v)
                                        .map(|x| x.stability)
                                })
                                .collect()
                        })
                        .collect(),
                )
            }
        }
    }

    /// The screenings of an admitted set not completed yet (see [`Placer::certificates`]).
    pub fn screenings(&self, m: MotionId, set: &FingerSet) -> Option<&[Screening]> {
        match self.motions[m].verdicts.get(set)? {
            Verdict::Admitted(s) => Some(s),
            _ => None,
        }
    }

    /// The per-instant certificates of an admitted set (after [`Placer::admits`] said yes): every
    /// admissible mode vector of every instant, evaluated on the first call (the vectors the
    /// admission's pruned determination skipped; no deadline: a plan being assigned is finished).
    /// A solver failure on a skipped vector leaves that vector out. `None` for a set not admitted
    /// or banned.
    pub fn certificates(
        &mut self,
        m: MotionId,
        set: &FingerSet,
    ) -> Result<Option<Rc<Vec<Certificate>>>> {
        if self.motions[m].banned.contains(set) {
            return Ok(None);
        }
        let screenings = match self.motions[m].verdicts.get(set) {
            None | Some(Verdict::Rejected) => return Ok(None),
            Some(Verdict::Certified(c)) => return Ok(Some(c.clone())),
            Some(Verdict::Admitted(s)) => s.clone(),
        };
        let fingers = self.placements(set);
        let (object, params, min) = (self.object, self.params, self.min_stability);
        let work: Vec<(&Instant, Screening)> =
            self.motions[m].instants.iter().zip(screenings).collect();
        let results = crate::parallel::map_in_order(&work, self.threads, |(i, s)| {
            let analyzer = Analyzer::new(i.scene(object, &fingers, &params)?);
            let before = s.lp_solves;
            match s.clone().complete(&analyzer, min, None) {
                Ok(c) => Ok((c.lp_solves - before, c, false)),
                Err(crate::error::Error::Solver { .. }) => {
                    Ok((0, s.clone().pruned_certificate(min), true))
                }
                Err(e) => Err(e),
            }
        });
        let mut certs = Vec::with_capacity(results.len());
        for r in results {
            let (lps, c, failed) = r?;
            self.stats.lp_solves += lps;
            self.stats.solver_failures += usize::from(failed);
            certs.push(c);
        }
        let certs = Rc::new(certs);
        self.motions[m]
            .verdicts
            .insert(set.clone(), Verdict::Certified(certs.clone()));
        Ok(Some(certs))
    }

    fn placements(&self, set: &FingerSet) -> Vec<FingerPlacement> {
        set.indices().map(|i| self.candidates[i].clone()).collect()
    }

    fn bounds(&mut self, m: MotionId) -> Result<()> {
        if self.motions[m].bounds.is_some() {
            return Ok(());
        }
        // The environment part of a scene does not depend on the fingers; any one candidate
        // completes the scene.
        let dummy = self.candidates[..1].to_vec();
        // Relative slack, the same in any units of force.
        let z = (self.min_stability * (1.0 - 1e-6)).max(0.0);
        let bounds = self.motions[m]
            .instants
            .iter()
            .map(|i| {
                let scene = i.scene(self.object, &dummy, &self.params)?;
                Ok(InstantBound::new(&Statics::new(&scene), z))
            })
            .collect::<Result<Vec<_>>>()?;
        self.motions[m].bounds = Some(bounds);
        Ok(())
    }

    fn reject(&mut self, m: MotionId, set: &FingerSet, why: SetRejection) -> Result<bool> {
        self.motions[m]
            .verdicts
            .insert(set.clone(), Verdict::Rejected);
        match why {
            SetRejection::FingerRule => self.stats.rejected_by_rule += 1,
            SetRejection::Cut => self.stats.rejected_by_cut += 1,
            SetRejection::Bound => self.stats.rejected_by_bound += 1,
            SetRejection::ModeEngine => self.stats.rejected_by_engine += 1,
        }
        Ok(false)
    }

    fn out_of_work(&mut self) -> bool {
        if self.limit.is_some() {
            return true;
        }
        if self.work_left == 0 {
            self.limit = Some(LimitReached::SetChecks);
        } else if crate::interrupt::must_stop(self.deadline) {
            self.limit = Some(LimitReached::Time);
        }
        self.limit.is_some()
    }

    /// Does `set` make every instant of motion `m` admissible? Decided once per pair, by the finger
    /// rules, the cuts, the all-position check and finally the mode engine (only a set the engine
    /// certifies is admitted). `false` without a verdict once a limit is reached.
    pub fn admits(&mut self, m: MotionId, set: &FingerSet) -> Result<bool> {
        if self.motions[m].banned.contains(set) {
            return Ok(false);
        }
        if let Some(v) = self.motions[m].verdicts.get(set) {
            return Ok(!matches!(v, Verdict::Rejected));
        }
        if self.out_of_work() {
            return Ok(false);
        }
        self.work_left -= 1;
        self.stats.sets_decided += 1;
        if !set.indices().all(|i| self.motions[m].allowed[i]) {
            return self.reject(m, set, SetRejection::FingerRule);
        }
        let k = set.0.len();
        let cut_rejects = self.motions[m].cuts.iter().any(|c| {
            let s: f64 = set.indices().map(|i| c.gains[i]).sum();
            !c.may_pass(s, 0)
        });
        if cut_rejects || k == 0 {
            return self.reject(m, set, SetRejection::Cut);
        }
        self.bounds(m)?;
        let cols: Vec<&FingerColumns> = set.indices().map(|i| &self.columns[i]).collect();
        let model = &mut self.motions[m];
        let failed =
            model
                .bounds
                .iter_mut()
                .flatten()
                .find_map(|b| match b.check(&cols, &self.columns) {
                    BoundOutcome::Fails(cut) => Some(cut),
                    _ => None,
                });
        if let Some(cut) = failed {
            // The set is rejected by its certificate either way; the cut is kept while there is
            // room, so that memory stays bounded.
            let entries = (self.stats.cuts + 1) * self.columns.len();
            if model.cuts.len() < MAX_CUTS_PER_MOTION && entries <= MAX_CUT_ENTRIES {
                model.cuts.push(cut);
                self.stats.cuts += 1;
            }
            return self.reject(m, set, SetRejection::Bound);
        }
        let Some(screenings) = self.engine(m, set)? else {
            // The deadline passed inside the engine: no verdict.
            self.stats.sets_decided -= 1;
            return Ok(false);
        };
        if !screenings.iter().all(|s| s.admits(self.min_stability)) {
            return self.reject(m, set, SetRejection::ModeEngine);
        }
        self.stats.admitted += 1;
        self.motions[m]
            .verdicts
            .insert(set.clone(), Verdict::Admitted(screenings));
        Ok(true)
    }

    /// Raise the work and time limits (for a diagnosis after the search stopped).
    pub fn extend_limits(&mut self, set_checks: u64, seconds: f64) {
        let deadline = Clock::now().checked_add(std::time::Duration::from_secs_f64(seconds));
        self.extend_limits_until(set_checks, deadline);
    }

    /// Raise the work limit by `set_checks` and set the deadline to `deadline`.
    pub fn extend_limits_until(&mut self, set_checks: u64, deadline: Option<Clock>) {
        self.work_left = self.work_left.saturating_add(set_checks);
        self.deadline = deadline;
        self.limit = None;
    }

    /// Lower the work limit to at most `set_checks` more (motion, finger set) pairs.
    pub fn limit_work(&mut self, set_checks: u64) {
        self.work_left = self.work_left.min(set_checks);
    }

    /// The current deadline.
    pub fn deadline(&self) -> Option<Clock> {
        self.deadline
    }

    /// Up to `n` finger sets of motion `m` that pass the finger rules, the most promising first:
    /// candidates are ranked by their summed gains over the motion's cuts (relative to each cut's
    /// requirement; candidate order when there are no cuts) and the subsets of the best-ranked ones
    /// are taken. Used to explain a motion that no set can do.
    pub fn promising_sets(&self, m: MotionId, n: usize) -> Vec<FingerSet> {
        let model = &self.motions[m];
        let mut ranked: Vec<(f64, usize)> = (0..self.candidates.len())
            .filter(|&c| model.allowed[c])
            .map(|c| {
                let score: f64 = model
                    .cuts
                    .iter()
                    .map(|cut| cut.gains[c] / (cut.rhs.abs() + cut.tol))
                    .sum();
                (score, c)
            })
            .collect();
        ranked.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let k = self.fingers;
        let mut top = k;
        while top < ranked.len() && super::set_count(top, k) < n as u64 {
            top += 1;
        }
        let pool: Vec<u16> = ranked.iter().take(top).map(|r| r.1 as u16).collect();
        if k == 0 {
            return Vec::new();
        }
        Combinations::new(pool.len(), k)
            .take(n)
            .map(|idx| {
                let mut set: Vec<u16> = idx.iter().map(|&i| pool[i]).collect();
                set.sort_unstable();
                FingerSet(set)
            })
            .collect()
    }

    /// Run the mode engine on motion `m` with `set`, recording the motion's best set, and say
    /// whether every instant has an admissible vector (no verdict is cached). Counts against the
    /// work limit like a decided set; `None` once a limit is reached (before or during the run).
    pub fn evaluate(&mut self, m: MotionId, set: &FingerSet) -> Result<Option<bool>> {
        if self.out_of_work() {
            return Ok(None);
        }
        self.work_left -= 1;
        Ok(self
            .engine(m, set)?
            .map(|s| s.iter().all(|s| s.admits(self.min_stability))))
    }

    /// The mode engine on every instant of `m` with `set`; records the motion's best set.
    /// A solver failure on some instant counts as "not admitted" (and is counted), so that one
    /// numerically difficult set never aborts a search. `None` when the deadline passed during the
    /// run (the time limit is then reached and nothing is recorded).
    fn engine(&mut self, m: MotionId, set: &FingerSet) -> Result<Option<Vec<Screening>>> {
        let fingers = self.placements(set);
        let (object, params) = (self.object, self.params);
        let deadline = self.deadline;
        let results = crate::parallel::map_in_order(&self.motions[m].instants, self.threads, |i| {
            Screening::of(
                &Analyzer::new(i.scene(object, &fingers, &params)?),
                deadline,
            )
        });
        if results
            .iter()
            .any(|r| matches!(r, Err(crate::error::Error::Deadline)))
        {
            self.stats.lp_solves += results.iter().flatten().map(|c| c.lp_solves).sum::<usize>();
            self.limit = Some(LimitReached::Time);
            return Ok(None);
        }
        let mut screenings = Vec::with_capacity(results.len());
        for r in results {
            match r {
                Ok(c) => screenings.push(c),
                Err(crate::error::Error::Solver { .. }) => {
                    self.stats.solver_failures += 1;
                    screenings.push(Screening::unsolved());
                }
                Err(e) => return Err(e),
            }
        }
        self.stats.lp_solves += screenings.iter().map(|c| c.lp_solves).sum::<usize>();
        let (instant, worst) = screenings
            .iter()
            .enumerate()
            .map(|(i, c)| (i, c.best))
            .min_by(|a, b| {
                a.1.unwrap_or(f64::NEG_INFINITY)
                    .total_cmp(&b.1.unwrap_or(f64::NEG_INFINITY))
            })
            .unwrap_or((0, None));
        let model = &mut self.motions[m];
        if model.best.as_ref().is_none_or(|b| {
            worst.unwrap_or(f64::NEG_INFINITY) > b.stability.unwrap_or(f64::NEG_INFINITY)
        }) {
            model.best = Some(BestSet {
                set: set.clone(),
                stability: worst,
                instant,
            });
        }
        Ok(Some(screenings))
    }

    /// The first finger set (in lexicographic order) admitted by every motion of `constraints`,
    /// cached per constraint list.
    pub fn witness(&mut self, constraints: &[MotionId]) -> Result<Option<FingerSet>> {
        if let Some(w) = self.witnesses.get(constraints) {
            return Ok(w.clone());
        }
        let found = self.search(constraints, 1)?.pop();
        if self.limit.is_none() {
            self.witnesses.insert(constraints.to_vec(), found.clone());
        }
        Ok(found)
    }

    /// Up to `limit` finger sets admitted by every motion of `constraints`, in lexicographic order:
    /// a depth-first enumeration of the candidate subsets that prunes a partial set as soon as a cut
    /// of any of the motions shows that no completion can pass it. Sets are never materialised
    /// beyond the current one.
    pub fn search(&mut self, constraints: &[MotionId], limit: usize) -> Result<Vec<FingerSet>> {
        let k = self.fingers;
        let allowed: Vec<u16> = (0..self.candidates.len())
            .filter(|&c| constraints.iter().all(|&m| self.motions[m].allowed[c]))
            .map(|c| c as u16)
            .collect();
        let mut found = Vec::new();
        if allowed.len() < k || k == 0 || limit == 0 {
            return Ok(found);
        }
        let mut idx = vec![0usize; k];
        let mut d = 0;
        loop {
            if idx[d] + (k - d) > allowed.len() {
                if d == 0 {
                    break;
                }
                d -= 1;
                idx[d] += 1;
                continue;
            }
            if !self.may_complete(constraints, &allowed, &idx[..=d], k - d - 1) {
                idx[d] += 1;
                continue;
            }
            if d + 1 < k {
                d += 1;
                idx[d] = idx[d - 1] + 1;
                continue;
            }
            let set = FingerSet(idx.iter().map(|&i| allowed[i]).collect());
            let mut ok = true;
            for &m in constraints.iter().rev() {
                if !self.admits(m, &set)? {
                    ok = false;
                    break;
                }
            }
            if ok {
                found.push(set);
                if found.len() >= limit {
                    break;
                }
            }
            if self.limit.is_some() {
                break;
            }
            idx[d] += 1;
        }
        Ok(found)
    }

    fn may_complete(
        &self,
        constraints: &[MotionId],
        allowed: &[u16],
        partial: &[usize],
        remaining: usize,
    ) -> bool {
        constraints.iter().all(|&m| {
            self.motions[m].cuts.iter().all(|c| {
                let s: f64 = partial
                    .iter()
                    .map(|&i| c.gains[usize::from(allowed[i])])
                    .sum();
                c.may_pass(s, remaining)
            })
        })
    }
}
