//! Fingers and modes along a found path of object motions: a dynamic programme over the instants
//! that picks, per segment between relocations, one finger set among the admitted ones and, per
//! instant, one admissible mode vector, with the least mode-switch cost (ties, and every choice when
//! switches are free: the largest sum of stability values, sums within a relative 1e-7 being equal;
//! then the fewest switches).

use crate::modes::{Mode, ModeChoice};
use crate::placement::{FingerSet, Screening};
use crate::states::Motion;
use crate::states::{Instant, Placement};

/// Stability sums closer than this (relative) are equal to the assignment: the LPs decide stability to
/// about 1e-9 relative, so a smaller difference is solver noise, not a better plan.
const STABILITY_TIE: f64 = 1e-7;

/// One motion of a plan with its fingers and, per instant, its modes.
#[derive(Debug, Clone)]
pub struct PlannedMotion {
    /// The motion.
    pub motion: Motion,
    /// Where it starts.
    pub from: Placement,
    /// Its analysed instants.
    pub instants: Vec<Instant>,
    /// The finger set in effect.
    pub fingers: FingerSet,
    /// The mode vector used at each instant.
    pub choices: Vec<ModeChoice>,
    /// Every admissible mode vector of the finger set at each instant (the alternatives the
    /// execution model may choose among), or what they are found from.
    pub admissible: Vec<Alternatives>,
    /// Motion cost.
    pub motion_cost: f64,
    /// Other cost (relocation).
    pub extra_cost: f64,
}

/// The admissible mode vectors of one instant of a planned motion.
#[derive(Debug, Clone)]
pub enum Alternatives {
    /// Every one, in enumeration order.
    Known(Vec<ModeChoice>),
    /// Not evaluated yet: the instant's pruned determination, which admits the assigned vector
    /// alone; every admissible vector is found from it ([`Screening::complete`]) if the execution
    /// model needs another one.
    Screened(Screening),
}

/// A complete plan: motions with fingers and modes, and its cost.
#[derive(Debug, Clone)]
pub struct PlannedPath {
    /// The motions in order (the last is the rest at the goal).
    pub motions: Vec<PlannedMotion>,
    /// Mode switches along the plan.
    pub switches: usize,
    /// Cost: motion costs + relocation costs + `mode_switch_cost` per switch.
    pub cost: f64,
}

/// One motion of a segment, for the programme: per candidate set, the choices at each instant.
pub struct SegmentMotion<'a> {
    /// The motion.
    pub motion: &'a Motion,
    /// Where it starts.
    pub from: Placement,
    /// Its instants.
    pub instants: &'a [Instant],
    /// Motion cost.
    pub motion_cost: f64,
    /// Other cost.
    pub extra_cost: f64,
    /// `choices[s][i]`: the admissible vectors of set `s` (of the segment) at instant `i`.
    pub choices: Vec<Vec<&'a [ModeChoice]>>,
}

/// A run of motions with one finger set (between relocations).
pub struct Segment<'a> {
    /// The candidate sets.
    pub sets: Vec<FingerSet>,
    /// The motions.
    pub motions: Vec<SegmentMotion<'a>>,
}

/// Number of fingers whose mode differs.
pub fn mode_switches(a: &[Mode], b: &[Mode]) -> usize {
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

/// The best assignment, or `None` if some segment has no set with choices at every instant.
pub fn assign(segments: &[Segment], switch_cost: f64) -> Option<PlannedPath> {
    // Layers: one per instant, in plan order; an option is (segment set, choice index).
    struct Layer<'a> {
        segment: usize,
        motion: usize,
        options: Vec<(usize, usize, &'a ModeChoice)>,
    }
    let mut layers: Vec<Layer> = Vec::new();
    for (si, seg) in segments.iter().enumerate() {
        for (mi, m) in seg.motions.iter().enumerate() {
            for i in 0..m.instants.len() {
                let options = m
                    .choices
                    .iter()
                    .enumerate()
                    .flat_map(|(s, per)| per[i].iter().enumerate().map(move |(c, ch)| (s, c, ch)))
                    .collect::<Vec<_>>();
                layers.push(Layer {
                    segment: si,
                    motion: mi,
                    options,
                });
            }
        }
    }
    if layers.is_empty() || layers.iter().any(|l| l.options.is_empty()) {
        return None;
    }
    // value[l][o] = (switches, -sum of stability), parent option; compared by switch cost first,
    // then by the stability sum, where sums within a relative STABILITY_TIE are equal (they differ by
    // solver precision only, e.g. for mirror-image mode vectors) and fewer switches win; a full tie
    // keeps the earlier option (`min_by` returns the first minimum).
    let better = |a: &(usize, f64, usize), b: &(usize, f64, usize)| {
        let tie = STABILITY_TIE * a.1.abs().max(b.1.abs());
        let by_stability = if (a.1 - b.1).abs() <= tie {
            std::cmp::Ordering::Equal
        } else {
            a.1.total_cmp(&b.1)
        };
        (switch_cost * a.0 as f64)
            .total_cmp(&(switch_cost * b.0 as f64))
            .then(by_stability)
            .then(a.0.cmp(&b.0))
    };
    let mut value: Vec<Vec<Option<(usize, f64, usize)>>> = Vec::with_capacity(layers.len());
    value.push(
        layers[0]
            .options
            .iter()
            .map(|o| Some((0, -o.2.stability, 0)))
            .collect(),
    );
    for l in 1..layers.len() {
        let (prev, cur) = (&layers[l - 1], &layers[l]);
        let same_segment = prev.segment == cur.segment;
        let row = cur
            .options
            .iter()
            .map(|o| {
                prev.options
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| !same_segment || p.0 == o.0)
                    .filter_map(|(pi, p)| {
                        let (sw, neg, _) = value[l - 1][pi]?;
                        Some((
                            sw + mode_switches(&p.2.modes, &o.2.modes),
                            neg - o.2.stability,
                            pi,
                        ))
                    })
                    .min_by(&better)
            })
            .collect();
        value.push(row);
    }
    let last = value.len() - 1;
    let (mut at, &(switches, _, _)) = value[last]
        .iter()
        .enumerate()
        .filter_map(|(i, v)| v.as_ref().map(|v| (i, v)))
        .min_by(|a, b| better(a.1, b.1))?;
    let mut picked = vec![0usize; layers.len()];
    for l in (0..layers.len()).rev() {
        picked[l] = at;
        at = value[l][at].map_or(0, |v| v.2);
    }
    let mut motions: Vec<PlannedMotion> = Vec::new();
    let mut cost = switch_cost * switches as f64;
    for (l, layer) in layers.iter().enumerate() {
        let (s, _, choice) = layer.options[picked[l]];
        let seg = &segments[layer.segment];
        let m = &seg.motions[layer.motion];
        let first = l == 0
            || layers[l - 1].segment != layer.segment
            || layers[l - 1].motion != layer.motion;
        if first {
            cost += m.motion_cost + m.extra_cost;
            motions.push(PlannedMotion {
                motion: m.motion.clone(),
                from: m.from.clone(),
                instants: m.instants.to_vec(),
                fingers: seg.sets[s].clone(),
                choices: Vec::new(),
                admissible: Vec::new(),
                motion_cost: m.motion_cost,
                extra_cost: m.extra_cost,
            });
        }
        if let Some(pm) = motions.last_mut() {
            pm.choices.push(choice.clone());
            pm.admissible.push(Alternatives::Known(
                m.choices[s][pm.admissible.len()].to_vec(),
            ));
        }
    }
    Some(PlannedPath {
        motions,
        switches,
        cost,
    })
}
