//! What blocked a search that found no plan: the first motion that no finger set could do, the best
//! set the mode engine saw for it, and what limited that set, with what to change.

use super::edge::EdgeRecord;
use super::lattice::ObjectState;
use super::task::Task;
use crate::error::Result;
use crate::placement::{FingerSet, PlacementLimits, Placer};
use crate::states::{ContactParams, Instant};

/// Finger sets the diagnosis evaluates with the mode engine when the cheap tests rejected them all.
const SAMPLE_SETS: usize = 64;

/// What limits the best finger set of a blocked motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limitation {
    /// Fewer candidates than fingers stay off the table through the motion.
    FingerRules,
    /// A larger force limit (up to 1000 times) would make a set admissible.
    ForceLimit,
    /// Twice the friction (fingers and table) would make the set admissible.
    Friction,
    /// No equilibrium at an instant even so: the support and fingers cannot hold the object there.
    Support,
    /// The best stability is positive but below `min_stability`, and neither change reaches it.
    Stability,
    /// The time limit passed before the what-if checks (more force, more friction) were done.
    Undecided,
}

/// The report of a blocked search.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnosis {
    /// The motion, in words.
    pub motion: String,
    /// Where it starts.
    pub from: ObjectState,
    /// Instants of the motion.
    pub instants: usize,
    /// The best finger set seen (candidate indices) and its object-frame points.
    pub best_set: Option<(FingerSet, Vec<[f64; 3]>)>,
    /// Its smallest best stability over the instants (`None`: no equilibrium at some instant).
    pub best_stability: Option<f64>,
    /// The instant with that value.
    pub instant: usize,
    /// The required stability.
    pub min_stability: f64,
    /// What limited it.
    pub limitation: Limitation,
    /// The what-if that worked: the changed parameter and a finger set it makes admissible.
    pub remedy: Option<(String, Vec<[f64; 3]>)>,
}

impl Diagnosis {
    /// One paragraph for the user: the motion, the best set, what limited it and what to change.
    pub fn message(&self) -> String {
        let s = &self.from;
        let mut out = format!(
            "the first motion no finger set could do: {} from face {} at ({:.3}, {:.3}) m, yaw {:.1} deg",
            self.motion,
            s.face,
            s.pos[0],
            s.pos[1],
            s.yaw.to_degrees()
        );
        if let Some((_, points)) = &self.best_set {
            let pts: Vec<String> = points
                .iter()
                .map(|p| format!("({:.3}, {:.3}, {:.3})", p[0], p[1], p[2]))
                .collect();
            let z = self
                .best_stability
                .map_or("no equilibrium".to_string(), |z| {
                    format!("stability {z:.3}")
                });
            out += &format!(
                "; best finger set {} reaches {z} at instant {} of {} (min_stability {})",
                pts.join(" "),
                self.instant + 1,
                self.instants,
                self.min_stability
            );
        }
        let remedy = self.remedy.as_ref().map_or(String::new(), |(change, pts)| {
            let pts: Vec<String> = pts
                .iter()
                .map(|p| format!("({:.3}, {:.3}, {:.3})", p[0], p[1], p[2]))
                .collect();
            format!(" (with {change}, fingers at {} do it)", pts.join(" "))
        });
        out += match self.limitation {
            Limitation::FingerRules => {
                "; limited by the finger rules: too few candidate points stay off the table through the motion (add candidates on other faces, a finer fingers.grid, or use fewer fingers)"
            }
            Limitation::ForceLimit => {
                "; limited by the force limit: a larger fingers.max_normal_force makes it admissible"
            }
            Limitation::Friction => {
                "; limited by friction: more friction (fingers.friction or environment.friction) makes it admissible"
            }
            Limitation::Undecided => {
                "; what limits it is undecided: the time limit passed before more force and more friction were tried (raise planner.time_limit_s for a full diagnosis)"
            }
            Limitation::Support => {
                "; limited by the support: at that instant the object has no equilibrium with any of these fingers even with 10x force and 2x friction (the contacts would separate; try other candidates or another motion)"
            }
            Limitation::Stability => {
                "; the stability stays below min_stability even with 10x force and 2x friction (lower planner.min_stability or add candidates)"
            }
        };
        out + &remedy
    }
}

/// Diagnose the blocked motion `edge` out of `from`.
pub fn diagnose(
    task: &Task,
    placer: &mut Placer,
    from: &ObjectState,
    edge: &EdgeRecord,
    instants: &[Instant],
) -> Result<Diagnosis> {
    let m = edge.motion_id;
    // One deadline for the whole diagnosis: the placer's when it is still ahead (the search's, or
    // the one the search set for its diagnosis), else `Task::diagnosis_seconds` from now.
    let now = std::time::Instant::now();
    let deadline = match placer.deadline() {
        Some(d) if d > now => Some(d),
        _ => now.checked_add(std::time::Duration::from_secs_f64(task.diagnosis_seconds())),
    };
    placer.extend_limits_until(SAMPLE_SETS as u64, deadline);
    let placement = crate::states::Placement::resting(&task.object, from.face, from.yaw, from.pos);
    let mut report = Diagnosis {
        motion: edge.motion.describe(&task.object, &placement),
        from: from.clone(),
        instants: instants.len(),
        best_set: None,
        best_stability: None,
        instant: 0,
        min_stability: task.min_stability,
        limitation: Limitation::FingerRules,
        remedy: None,
    };
    if placer.too_few_candidates(m) {
        return Ok(report);
    }
    let sample = placer.promising_sets(m, SAMPLE_SETS);
    for set in &sample {
        if placer.evaluate(m, set)?.is_none() {
            break;
        }
    }
    let points = |set: &FingerSet| -> Vec<[f64; 3]> {
        set.indices()
            .map(|i| {
                let p = task.candidates[i].point + task.object.mass.center_of_mass;
                [p.x, p.y, p.z]
            })
            .collect()
    };
    let take_best = |report: &mut Diagnosis, placer: &Placer| {
        if let Some(best) = placer.best_set(m) {
            report.best_set = Some((best.set.clone(), points(&best.set)));
            report.best_stability = best.stability;
            report.instant = best.instant;
        }
    };
    take_best(&mut report, placer);
    // What-if: a placement search of its own with more force (10, 100, 1000 times), then with
    // more friction.
    let p = task.params;
    let grippier = ContactParams {
        finger_friction: p.finger_friction * 2.0,
        table_friction: p.table_friction * 2.0,
        ..p
    };
    let mut changes: Vec<(ContactParams, Limitation, String)> = [10.0, 100.0, 1000.0]
        .iter()
        .map(|k| {
            let stronger = ContactParams {
                max_normal_force: p.max_normal_force * k,
                ..p
            };
            (
                stronger,
                Limitation::ForceLimit,
                format!("fingers.max_normal_force = {} N", stronger.max_normal_force),
            )
        })
        .collect();
    changes.push((
        grippier,
        Limitation::Friction,
        format!(
            "fingers.friction = {} and environment.friction = {}",
            grippier.finger_friction, grippier.table_friction
        ),
    ));
    for (params, limitation, change) in changes {
        let mut what_if = task.placer(
            params,
            PlacementLimits {
                max_set_checks: 20_000,
                deadline,
            },
        );
        let wm = what_if.motion(instants);
        let found = what_if.witness(&[wm])?;
        if found.is_none() && what_if.limit_reached().is_some() {
            report.limitation = Limitation::Undecided;
            return Ok(report);
        }
        if let Some(set) = found {
            report.limitation = limitation;
            report.remedy = Some((change, points(&set)));
            placer.evaluate(m, &set)?;
            take_best(&mut report, placer);
            if report.best_stability.is_none() {
                report.best_set = Some((set.clone(), points(&set)));
            }
            return Ok(report);
        }
    }
    report.limitation = if report.best_stability.is_none() {
        Limitation::Support
    } else {
        Limitation::Stability
    };
    Ok(report)
}
