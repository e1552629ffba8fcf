//! The model of an instant for one set of stiffnesses, remembering the instants it has solved.
//!
//! [`solve_instant`] is a function of its contacts (with their carried state), its load and the
//! previous deviation: the same inputs, bit for bit, give the same split. The planner runs the
//! model over a plan several times (the choice of modes runs each step's assigned vector, then
//! tries others with a look-ahead over the next motion, then runs on from the one kept; each
//! execution round runs it over a plan that mostly starts like the previous round's), and every
//! step that starts from the same elastic state as before is an instant solved already. The cache
//! answers those from memory: exactly the split the solver gave, so a plan is the same with or
//! without it.
//!
//! Bounded: at most [`CACHE_ENTRIES`] instants are kept; when it is full it starts afresh (a pass
//! over a plan re-uses the instants of the pass before, not of much older ones).

use std::cell::{Cell, RefCell};
use std::collections::HashMap;

use nalgebra::Vector6;

use super::instant::{ElasticContact, InstantOutcome, Load, Role, solve_instant};
use super::stiffness::Stiffness;
use crate::error::Result;

/// Most instants a cache keeps (each a few kilobytes: its contacts and their forces).
pub const CACHE_ENTRIES: usize = 20_000;

/// The model of an instant under fixed stiffnesses, with the instants solved so far.
#[derive(Debug)]
pub struct InstantCache {
    stiffness: Stiffness,
    solved: RefCell<HashMap<Vec<u64>, InstantOutcome>>,
    hits: Cell<u64>,
    misses: Cell<u64>,
}

impl InstantCache {
    /// An empty cache for contacts of these stiffnesses.
    pub fn new(stiffness: Stiffness) -> InstantCache {
        InstantCache {
            stiffness,
            solved: RefCell::new(HashMap::new()),
            hits: Cell::new(0),
            misses: Cell::new(0),
        }
    }

    /// The stiffnesses the instants are solved with.
    pub fn stiffness(&self) -> &Stiffness {
        &self.stiffness
    }

    /// [`solve_instant`] with these stiffnesses, from memory when the same instant (every input
    /// bit for bit) was solved before. Solver errors are not remembered.
    pub fn solve(
        &self,
        contacts: &[ElasticContact],
        load: &Load,
        previous: &Vector6<f64>,
        task: &str,
    ) -> Result<InstantOutcome> {
        let key = instant_key(contacts, load, previous);
        if let Some(found) = self.solved.borrow().get(&key) {
            self.hits.set(self.hits.get() + 1);
            return Ok(found.clone());
        }
        self.misses.set(self.misses.get() + 1);
        let outcome = solve_instant(contacts, load, previous, &self.stiffness, task)?;
        let mut solved = self.solved.borrow_mut();
        if solved.len() >= CACHE_ENTRIES {
            solved.clear();
        }
        solved.insert(key, outcome.clone());
        Ok(outcome)
    }

    /// Instants answered from memory, and instants solved, so far.
    pub fn counts(&self) -> (u64, u64) {
        (self.hits.get(), self.misses.get())
    }
}

/// Every input of an instant as bits, in a fixed order (a tag before each variant and option, so
/// that different inputs never give the same key).
fn instant_key(contacts: &[ElasticContact], load: &Load, previous: &Vector6<f64>) -> Vec<u64> {
    let mut key = Vec::with_capacity(16 * contacts.len() + 16);
    let mut put = |values: &[f64]| key.extend(values.iter().map(|v| v.to_bits()));
    for c in contacts {
        match c.role {
            Role::Table { sliding: None } => put(&[0.0]),
            Role::Table { sliding: Some(s) } => put(&[1.0, s.x, s.y, s.z]),
            Role::Position => put(&[2.0]),
            Role::Force { commanded } => put(&[3.0, commanded]),
        }
        put(c.point.as_slice());
        put(c.normal.as_slice());
        put(&[c.friction]);
        put(c.carried.as_slice());
        match c.previous_normal {
            None => put(&[0.0]),
            Some(n) => put(&[1.0, n]),
        }
    }
    put(load.force.as_slice());
    put(load.moment.as_slice());
    put(&[load.length, load.force_scale]);
    put(previous.as_slice());
    key
}
