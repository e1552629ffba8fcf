//! Linear programming: a small problem type, the adapter to the solver, and a feasibility-certificate
//! search for tiny systems.

mod clarabel;
mod feasibility;
mod problem;

pub use clarabel::solve;
pub use feasibility::{Basis, DenseProgram, DenseSystem, Failure, SmallLpResult};
pub use problem::{LinearProgram, LpOutcome, Row};
