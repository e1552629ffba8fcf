//! Execution: which of the balancing forces a plan's instants get when executed. The mode engine
//! certifies that balancing forces *exist*; executed, the fingers' and the table's stiffnesses and
//! the history of the motion choose one split (see [`instant`] for the model). This module solves
//! that split per instant and carries the elastic state along a plan.
//!
//! Status: the model of an instant and its solve are built and tested; carrying the state along
//! a plan, the per-step execution check, and the planner's use of it are not yet.

pub mod instant;
pub mod stiffness;

pub use instant::{ContactForce, ElasticContact, InstantOutcome, Load, Role, Split, solve_instant};
pub use stiffness::Stiffness;
