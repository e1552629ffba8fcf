//! # graspless
//!
//! The `graspless` command-line tool's package. The library is the `graspless-core` crate (no
//! command-line dependencies); it is re-exported here whole, so `graspless::planner::plan` and
//! `graspless_core::planner::plan` are the same item. Depend on `graspless-core` to use the library
//! without compiling clap, plotters or anyhow.

pub use graspless_core::*;
