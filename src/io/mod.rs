//! File formats: scene files (TOML/JSON) and the machine-readable reports.

mod report;
mod scene_file;

pub use report::{CombinationReport, ModesReport, SolutionReport};
pub use scene_file::{
    EnvironmentSpec, FingerSpec, Format, ObjectSpec, SceneSpec, load_scene, parse, read_text,
};
