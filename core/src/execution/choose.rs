//! Choosing modes that execute: per step, among the admissible mode vectors, one that the model
//! (carried along the steps chosen so far) says executes with a friction margin.
//!
//! The stability-optimal assignment of the planner or of a script comes first: a step keeps its
//! assigned vector when that executes. Otherwise the step's other admissible vectors (each with
//! its own stability-optimal force commands) are tried, the fewest mode switches against the previous step's chosen vector and the next step's
//! assigned one first, then the largest stability (ties in the order given), and the first that
//! executes *with a friction margin* (every contact planned to stick uses at most [`CHOICE_USE`]
//! of its friction) is the candidate. Since the model carries its state, a vector that
//! helps one step can hurt the next ones: the candidate replaces the assigned vector only if, run
//! to the end of the step's motion with the later steps' assigned vectors, it leaves fewer steps
//! that do not execute, or as many and fewer without the margin. When no candidate wins, the step
//! keeps its assigned vector, and its record says whether and why it does not execute. The choice
//! is greedy along the plan: it never goes back to change an earlier step.
//!
//! Why a margin and a look-ahead: re-chosen vectors that merely execute in the model were mostly
//! at 80-100% of a finger's friction, and in the physics replay those fingers slipped; and without
//! the look-ahead a pivot walk switched a finger for one instant of each tumble and back, which
//! raised the friction use of every later instant of the tumble.

use super::along::Executor;
use super::cache::InstantCache;
use super::check::Limits;
use crate::error::Result;
use crate::geometry::RigidObject;
use crate::modes::ModeChoice;
use crate::plan::{ExecutionRecord, PlanObject, Step, mode_switches_between};

/// Largest friction use of a contact planned to stick at which a step counts as executing with a
/// margin, for the choice of its modes.
pub const CHOICE_USE: f64 = 0.75;

/// Motions after a step's own that the look-ahead runs through.
const LOOK_AHEAD: usize = 1;

/// One step of a plan being written, for the choice of its modes.
pub struct StepOptions<'a> {
    /// The step with its assigned vector (`modes: None` when it has no admissible one).
    pub step: Step,
    /// The assigned vector.
    pub assigned: Option<ModeChoice>,
    /// Every admissible vector of the step.
    pub admissible: Admissible<'a>,
}

/// A step's admissible vectors: known, or found when the step needs another vector than its
/// assigned one (a script's determination prunes the vectors that cannot beat the best).
pub enum Admissible<'a> {
    /// Every admissible vector.
    Known(Vec<ModeChoice>),
    /// Computes every admissible vector.
    Lazy(Box<dyn Fn() -> Result<Vec<ModeChoice>> + 'a>),
}

/// What the choice gives a step.
#[derive(Debug, Clone)]
pub struct Chosen {
    /// The vector (`None`: the step has no admissible one).
    pub choice: Option<ModeChoice>,
    /// The step's execution record with it.
    pub execution: ExecutionRecord,
    /// Whether it is another vector than the assigned one.
    pub rechosen: bool,
}

/// The vector chosen for each step of `steps` (in order, of a plan of `object`) and each step's
/// execution record with it, the instants solved with `instants` (whose stiffnesses are the plan's).
/// With `enabled: false` every step keeps its assigned vector and only gets its record.
pub fn choose_modes(
    steps: &[StepOptions<'_>],
    object: &RigidObject,
    instants: &InstantCache,
    limits: &Limits,
    enabled: bool,
    deadline: Option<std::time::Instant>,
) -> Result<(Vec<Chosen>, Option<usize>)> {
    // The plan file's vertices: the model that `verify` re-runs on the file sees the same ones.
    let vertices = PlanObject::from(object).vertices;
    let mut model = Executor::new(&vertices, instants, limits);
    let mut out: Vec<Chosen> = Vec::with_capacity(steps.len());
    let mut stopped = None;
    for (k, s) in steps.iter().enumerate() {
        let mut trial = model.clone();
        let record = trial.step(&s.step)?;
        let mut keep = !enabled || s.assigned.is_none() || record.executes != Some(false);
        if !keep && deadline.is_some_and(|d| std::time::Instant::now() >= d) {
            // Past the deadline: no more trials; the step keeps its assigned vector.
            stopped.get_or_insert(k);
            keep = true;
        }
        let better = if keep {
            None
        } else {
            let previous = out
                .last()
                .and_then(|c| c.choice.as_ref())
                .map(|c| &c.modes[..]);
            let next = steps
                .get(k + 1)
                .and_then(|n| n.assigned.as_ref())
                .map(|c| &c.modes[..]);
            candidate(&model, s, previous, next)?
                .map(|(c, r, m)| {
                    // Both run on to the end of the next motion with the later steps'
                    // assignments.
                    let end = steps[k..]
                        .iter()
                        .position(|n| n.step.motion.index > s.step.motion.index + LOOK_AHEAD)
                        .map_or(steps.len(), |p| k + p);
                    let rest = &steps[k + 1..end];
                    let ours = score(&r, m.clone(), rest)?;
                    let theirs = score(&record, trial.clone(), rest)?;
                    Ok::<_, crate::error::Error>((ours < theirs).then_some((c, r, m)))
                })
                .transpose()?
                .flatten()
        };
        match better {
            Some((c, r, m)) => {
                model = m;
                out.push(Chosen {
                    choice: Some(c),
                    execution: r,
                    rechosen: true,
                });
            }
            None => {
                model = trial;
                out.push(Chosen {
                    choice: s.assigned.clone(),
                    execution: record,
                    rechosen: false,
                });
            }
        }
    }
    Ok((out, stopped))
}

/// The first admissible vector other than the assigned one, in the order of the module's rule,
/// that executes with the margin after `model`'s steps: the vector, its record and the model
/// after it.
fn candidate<'a>(
    model: &Executor<'a>,
    s: &StepOptions<'_>,
    previous: Option<&[crate::modes::Mode]>,
    next: Option<&[crate::modes::Mode]>,
) -> Result<Option<(ModeChoice, ExecutionRecord, Executor<'a>)>> {
    let switches = |c: &ModeChoice| {
        mode_switches_between(previous, Some(&c.modes))
            + mode_switches_between(Some(&c.modes), next)
    };
    let found;
    let admissible = match &s.admissible {
        Admissible::Known(all) => all,
        Admissible::Lazy(find) => {
            found = find()?;
            &found
        }
    };
    let mut others: Vec<&ModeChoice> = admissible
        .iter()
        .filter(|c| s.assigned.as_ref().is_none_or(|a| a.modes != c.modes))
        .collect();
    others.sort_by(|a, b| {
        switches(a)
            .cmp(&switches(b))
            .then(b.stability.total_cmp(&a.stability))
    });
    for c in others {
        let mut trial = model.clone();
        let mut step = s.step.clone();
        step.set_choice(Some(c.clone()));
        let record = trial.step(&step)?;
        if with_margin(&record) {
            return Ok(Some((c.clone(), record, trial)));
        }
    }
    Ok(None)
}

/// How many of a step and the steps after it do not execute (after `model`, which has run the
/// step), the later ones with their assigned vectors.
fn score(first: &ExecutionRecord, mut model: Executor, rest: &[StepOptions<'_>]) -> Result<usize> {
    let fails = |r: &ExecutionRecord| usize::from(r.executes == Some(false));
    let mut n = fails(first);
    for s in rest {
        n += fails(&model.step(&s.step)?);
    }
    Ok(n)
}

/// Whether a step executes with the friction margin ([`CHOICE_USE`]).
fn with_margin(record: &ExecutionRecord) -> bool {
    record.executes == Some(true) && record.stick_use.is_none_or(|u| u <= CHOICE_USE)
}
