//! A plan executed in the model: the elastic state carried from step to step.
//!
//! Contacts of a step: its scene's (table contacts, then fingers) and, where the scene's table
//! contacts all stick, every other hull vertex on the table (a tumble's first instant still stands
//! on its face).
//!
//! Each step's scene gives its contacts (object frame); a table contact is the same contact at the
//! next step when it is at the same object point, a finger when it has the same index and point
//! (a relocation starts a finger afresh). Carried to the next step: the deviation from the planned
//! pose, each contact's tangential stretch (transported through the world, so that a table
//! contact's stretch stays in the table's plane while the object turns) and its normal force (the
//! first friction bound). A table contact that sticks at both steps also takes up the planned
//! relative motion of its material point between them (zero on a tumble's edge; what a plan that
//! drags a sticking vertex would really do); one that slid at the earlier step has already
//! slipped it. Fingers move with the planned object pose, so they add none. A finger's slips add
//! up while it stays at its point: the check's slip limit is for its travel over the object since
//! it was placed.

use std::collections::HashMap;

use nalgebra::{Isometry3, Vector3, Vector6};

use super::cache::InstantCache;
use super::check::{Limits, check_step};
use super::instant::{ElasticContact, InstantOutcome, Load, MAX_DEVIATION, Role};
use super::stiffness::Stiffness;
use crate::error::{Error, Result};
use crate::modes::Mode;
use crate::plan::{ExecutionRecord, Plan, Step};

/// Distance from the table (relative to the object's radius) within which a hull vertex touches it.
const TOUCH: f64 = 1e-7;

/// What the model carries from a step to the next.
#[derive(Debug, Clone, Default)]
struct Carried {
    /// Deviation `(d, phi)` of the previous step, in the world frame.
    deviation: Vector6<f64>,
    /// Table contacts by object point: world stretch, normal force, whether it slid.
    table: HashMap<[i64; 3], (Vector3<f64>, f64, bool)>,
    /// Fingers by index.
    fingers: HashMap<usize, CarriedFinger>,
}

/// What the model carries of a finger from a step to the next.
#[derive(Debug, Clone, Copy)]
struct CarriedFinger {
    /// Its contact point (object frame, m).
    point: Vector3<f64>,
    /// Tangential stretch (world frame, m).
    stretch: Vector3<f64>,
    /// Normal force (N).
    normal: f64,
    /// Slip accumulated since it was placed at `point` (object frame, m).
    slipped: Vector3<f64>,
}

/// The model stepping along a plan: the elastic state of the steps so far. Cloning it tries a
/// step without committing to it (how the planner picks, among a step's admissible mode vectors,
/// one that executes).
#[derive(Debug, Clone)]
pub struct Executor<'a> {
    /// The object's hull vertices (object frame, m).
    vertices: &'a [[f64; 3]],
    /// The model of an instant (with the plan's stiffnesses), shared by the clones.
    model: &'a InstantCache,
    limits: &'a Limits,
    /// The object's radius (m): the scale of contact keys and of the deviation limit.
    radius: f64,
    carried: Carried,
    previous_pose: Option<Isometry3<f64>>,
}

impl<'a> Executor<'a> {
    /// A model at the start of a plan of an object with these vertices (object frame, m), solving
    /// its instants with `model`.
    pub fn new(
        vertices: &'a [[f64; 3]],
        model: &'a InstantCache,
        limits: &'a Limits,
    ) -> Executor<'a> {
        let radius = vertices
            .iter()
            .map(|v| Vector3::from(*v).norm())
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        Executor {
            vertices,
            model,
            limits,
            radius,
            carried: Carried::default(),
            previous_pose: None,
        }
    }

    fn key(&self, p: &Vector3<f64>) -> [i64; 3] {
        p.map(|c| (c / self.radius * 1e9).round() as i64).into()
    }

    /// Execute the next step: its record, with the elastic state carried on to the next step.
    /// Steps without admissible modes are reported as such and carry nothing.
    pub fn step(&mut self, step: &Step) -> Result<ExecutionRecord> {
        let pose = step.pose.isometry();
        let (record, next) = self.solve(step, &pose)?;
        self.carried = next;
        self.previous_pose = Some(pose);
        Ok(record)
    }

    fn solve(&self, step: &Step, pose: &Isometry3<f64>) -> Result<(ExecutionRecord, Carried)> {
        let radius = self.radius;
        let carried = &self.carried;
        let scene = step.scene.to_scene()?;
        let (Some(modes), Some(forces)) = (&step.modes, &step.commanded_normal_forces) else {
            return Ok((ExecutionRecord::no_modes(), Carried::default()));
        };
        // The step's modes are its fingers' (its scene's): a file that says otherwise is refused.
        let n = scene.fingers.len();
        if modes.len() != n || forces.len() != n {
            return Err(Error::invalid(
                format!("steps[{}].scene.fingers", step.index),
                format!(
                    "{n} fingers, but {} modes and {} commanded forces",
                    modes.len(),
                    forces.len()
                ),
            ));
        }
        let to_object = |v: &Vector3<f64>| pose.rotation.inverse_transform_vector(v);
        let to_world = |v: &Vector3<f64>| pose.rotation.transform_vector(v);
        let mut contacts = Vec::with_capacity(scene.environment.len() + scene.fingers.len());
        // Per contact, the slip accumulated before this step (fingers: since placed at their
        // point, as a finger's travel over the object is measured; table contacts: none).
        let mut slipped = vec![Vector3::zeros(); scene.environment.len()];
        let table_contact = |point: Vector3<f64>, normal: Vector3<f64>, friction, sliding| {
            let (mut stretch, mut previous_normal) = (Vector3::zeros(), None);
            if let Some(&(s, n, slid)) = carried.table.get(&self.key(&point)) {
                stretch = to_object(&s);
                previous_normal = Some(n);
                if let (false, Some(before)) = (slid, self.previous_pose) {
                    // The planned motion of the material point against the table since then.
                    let p = point.into();
                    stretch += to_object(&(pose.transform_point(&p) - before.transform_point(&p)));
                }
            }
            ElasticContact {
                role: Role::Table { sliding },
                point,
                normal,
                friction,
                carried: stretch - normal * normal.dot(&stretch),
                previous_normal,
            }
        };
        for e in &scene.environment {
            let c = &e.contact;
            let sliding = e.is_sliding().then(|| e.tangential_velocity.normalize());
            contacts.push(table_contact(c.point, c.normal, c.friction, sliding));
        }
        for (i, f) in scene.fingers.iter().enumerate() {
            let c = &f.contact;
            let role = match (modes[i], forces[i]) {
                (Mode::Force, Some(commanded)) => Role::Force { commanded },
                _ => Role::Position,
            };
            let (stretch, previous_normal, before) = match carried.fingers.get(&i) {
                Some(f) if (f.point - c.point).norm() <= 1e-9 * radius => {
                    (to_object(&f.stretch), Some(f.normal), f.slipped)
                }
                _ => (Vector3::zeros(), None, Vector3::zeros()),
            };
            slipped.push(before);
            contacts.push(ElasticContact {
                role,
                point: c.point,
                normal: c.normal,
                friction: c.friction,
                carried: stretch - c.normal * c.normal.dot(&stretch),
                previous_normal,
            });
        }
        // Hull vertices on the table besides the plan's support (a tumble's first instant still
        // stands on its face): unilateral sticking contacts, after the fingers; only where the
        // support sticks (a sliding support lists the vertices it slides on, and the planned
        // velocity of another one is not in the scene).
        let sticks = scene.environment.iter().all(|e| !e.is_sliding());
        if let (Some(first), true) = (scene.environment.first(), sticks) {
            let up = to_object(&Vector3::z());
            for v in self.vertices {
                let p = Vector3::from(*v);
                let on_table = pose.transform_point(&p.into()).z.abs() <= TOUCH * radius;
                let listed = scene
                    .environment
                    .iter()
                    .any(|e| (e.contact.point - p).norm() <= TOUCH * radius);
                if on_table && !listed {
                    contacts.push(table_contact(p, up, first.contact.friction, None));
                }
            }
        }
        let known = scene.known_wrench();
        let load = Load {
            force: Vector3::new(known[0], known[1], known[2]),
            moment: Vector3::new(known[3], known[4], known[5]),
            length: radius,
            force_scale: scene.force_scale().max(f64::MIN_POSITIVE),
        };
        let d = to_object(&carried.deviation.fixed_rows::<3>(0).into());
        let phi = to_object(&carried.deviation.fixed_rows::<3>(3).into());
        let previous = Vector6::new(d.x, d.y, d.z, phi.x, phi.y, phi.z);
        let task = format!("execution model of step {}", step.index);
        let outcome = match self.model.solve(&contacts, &load, &previous, &task) {
            Ok(outcome) => outcome,
            // A model the solver cannot answer is this step's finding, not the end of the run.
            Err(Error::Solver { status, .. }) => {
                return Ok((ExecutionRecord::unsolved(&status), Carried::default()));
            }
            Err(e) => return Err(e),
        };
        let mut next = Carried::default();
        if let InstantOutcome::Held(split) = &outcome {
            let (d, phi) = (to_world(&split.displacement), to_world(&split.rotation));
            next.deviation = Vector6::new(d.x, d.y, d.z, phi.x, phi.y, phi.z);
            let env = scene.environment.len();
            for (k, (c, f)) in contacts.iter().zip(&split.contacts).enumerate() {
                let stretch = to_world(&f.stretch);
                if let Role::Table { sliding } = c.role {
                    next.table
                        .insert(self.key(&c.point), (stretch, f.normal, sliding.is_some()));
                } else {
                    let finger = CarriedFinger {
                        point: c.point,
                        stretch,
                        normal: f.normal,
                        slipped: slipped[k] + f.slip,
                    };
                    next.fingers.insert(k - env, finger);
                }
            }
        }
        slipped.resize(contacts.len(), Vector3::zeros());
        let mut record = check_step(
            step,
            &scene,
            (&contacts, &slipped),
            &outcome,
            radius,
            self.limits,
        );
        // Not held because the springs are too soft for the load (a 1e12 kg cube at the default
        // stiffnesses): say so, with what to change.
        let stiffness = self.model.stiffness();
        let sag = load.force_scale / stiffness.table_normal.min(stiffness.position_normal);
        if matches!(outcome, InstantOutcome::NotHeld) && sag > MAX_DEVIATION * radius {
            record.problems.push(format!(
                "the stiffnesses deflect by about {} m under the step's force scale ({} N), more \
                 than {}% of the object's radius: raise them (`[execution]`)",
                crate::numeric::readable(sag),
                crate::numeric::readable(load.force_scale),
                100.0 * MAX_DEVIATION
            ));
        }
        Ok((record, next))
    }
}

/// Execute `plan` in the model: one [`ExecutionRecord`] per step, in order.
pub fn execute(
    plan: &Plan,
    stiffness: &Stiffness,
    limits: &Limits,
) -> Result<Vec<ExecutionRecord>> {
    let instants = InstantCache::new(*stiffness);
    let mut model = Executor::new(&plan.object.vertices, &instants, limits);
    plan.steps.iter().map(|s| model.step(s)).collect()
}
