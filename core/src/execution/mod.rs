//! Execution: which of the balancing forces a plan's instants get when executed. The mode engine
//! certifies that balancing forces *exist*; executed, the fingers' and the table's stiffnesses and
//! the history of the motion choose one split (see [`instant`] for the model). This module solves
//! that split per instant and carries the elastic state along a plan.
//!
//! Status: the model of an instant, the state carried along a plan ([`Executor`], [`execute`]) and
//! the per-step check ([`check`]) are built. The planner and `run` write each step's check in the
//! plan (the step's `execution` record, with the plan's stiffnesses and limits) and,
//! unless the task or script turns `executable_modes` off, choose per step an admissible mode
//! vector that executes where the stability-optimal one does not ([`choose`]). They do not yet
//! change the motions, the finger set or the force commands for it.

pub mod active_set;
pub mod along;
pub mod cache;
pub mod check;
pub mod choose;
pub mod instant;
pub mod stiffness;

pub use along::{Executor, execute};
pub use cache::InstantCache;
pub use check::Limits;
pub use choose::{Admissible, CHOICE_USE, Chosen, StepOptions, choose_modes};

pub use instant::{ContactForce, ElasticContact, InstantOutcome, Load, Role, Split, solve_instant};
pub use stiffness::Stiffness;
