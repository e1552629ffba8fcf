//! Linear programming: a small problem type, the adapter to the solver, and a feasibility-certificate
//! search for tiny systems.

mod clarabel;
mod feasibility;
mod problem;

pub use clarabel::solve;
pub use feasibility::{SmallLpResult, find_feasible_point, maximise};
pub use problem::{LinearProgram, LpOutcome, Row};
