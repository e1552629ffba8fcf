//! Execution: which of the balancing forces a plan's instants get when executed. The mode engine
//! certifies that balancing forces *exist*; executed, the fingers' and the table's stiffnesses and
//! the history of the motion choose one split (see [`instant`] for the model). This module solves
//! that split per instant and carries the elastic state along a plan.
//!
//! Status: the model of an instant, the state carried along a plan ([`execute`]) and the per-step
//! check ([`check`]) are built, and the planner and `run` store each step's check in the plan
//! ([`record_execution`], the step's `execution` record, with the plan's stiffnesses and the
//! default limits); they do not yet use it to choose plans.

pub mod active_set;
pub mod along;
pub mod check;
pub mod instant;
pub mod stiffness;

pub use along::{execute, record_execution};
pub use check::Limits;

pub use instant::{ContactForce, ElasticContact, InstantOutcome, Load, Role, Split, solve_instant};
pub use stiffness::Stiffness;
