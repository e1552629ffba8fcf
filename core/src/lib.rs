//! # graspless-core
//!
//! Finger control modes for graspless manipulation (Maeda & Arai): for one instant of a motion in
//! which robot fingers and the environment together support a rigid object, decide which fingers are
//! position-controlled and which force-controlled, with what commanded normal force, so that the
//! object resists the largest disturbance without the fingers being able to squeeze it with
//! unbounded internal force.
//!
//! This crate is the library alone (no command-line, plotting or error-reporting crates): the
//! `graspless` package adds the command-line tool and re-exports everything here as `graspless`, and
//! the Python package builds on this crate.
//!
//! Conventions (see `docs/design.md` section 2): everything is in the **object frame**, origin at the
//! centre of mass; SI units (m, kg, N, N m); contact normals point **into** the object.
//!
//! ```
//! use graspless_core::io::load_scene;
//! use graspless_core::modes::{Analyzer, DetermineOptions, Mode};
//! let scene = load_scene("../examples/scenes/case1_push.toml".as_ref()).unwrap();
//! let d = Analyzer::new(scene).determine(&DetermineOptions::default()).unwrap();
//! let best = d.best().unwrap();
//! assert_eq!(best.modes, [Mode::Position, Mode::Position]);
//! assert!((best.stability().unwrap() - 0.635).abs() < 0.005);
//! ```
//!
//! Modules: [`mechanics`] (contacts, cones, wrenches, scenes), [`lp`] (the solver adapter),
//! [`modes`] (the mode engine), [`geometry`] (meshes, mass properties, hulls), [`states`] (poses,
//! contact states, primitives), [`plan`] (plan files, scripted motions, sweeps), [`planner`] (tasks,
//! search), [`verify`] (checking plan files), [`show`] (the plan viewer and storyboard), [`io`] (files and reports).

#![warn(missing_docs)]

pub mod error;
pub mod execution;
pub mod geometry;
pub mod interrupt;
pub mod io;
pub mod lp;
pub mod mechanics;
pub mod modes;
pub mod numeric;
pub(crate) mod parallel;
pub mod placement;
pub mod plan;
pub mod planner;
pub mod show;
pub mod states;
pub(crate) mod validate;
pub mod verify;

pub use error::{Error, Result};
