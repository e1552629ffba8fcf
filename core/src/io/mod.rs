//! File formats: scene files (TOML/JSON), model files (OBJ, STL, URDF), scripts, plans and reports.

mod bounded;
mod model_file;
mod output;
mod report;
mod scene_file;
mod script_file;
mod task_file;
mod text;
mod xml_shape;

pub use bounded::{MAX_TEXT_BYTES, read_bounded, read_text};
pub use model_file::{CYLINDER_SIDES, LoadedModel, load_model, load_object, object_from_model};
pub use output::{refuse_overwrite, require_extension, write_atomic};
pub use report::{CombinationReport, ModesReport};
pub use scene_file::{
    EnvironmentSpec, FingerSpec, Format, ObjectSpec, SceneSpec, load_scene, parse,
};
pub use script_file::{
    AnalysisSection, EnvironmentSection, FingersSection, MotionSpec, ObjectSection, ScriptSpec,
    StartSection, VertexRef,
};
pub use task_file::{PlannerSection, TaskFingers, TaskPlacement, TaskSpec};
pub(crate) use text::escape_markup;
pub use text::{dot_string, to_json, visible, xml_text};
pub use xml_shape::{MAX_URDF_BYTES, MAX_XML_DEPTH, MAX_XML_ELEMENTS};

/// `true`: the default of the files' switches that are on unless turned off.
pub(crate) fn yes() -> bool {
    true
}

/// Whether a switch is `true` (its default: files omit it then).
pub(crate) fn is_true(b: &bool) -> bool {
    *b
}
