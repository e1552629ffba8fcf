//! Plans: the plan file format, scripted motions and their analysis.

mod analyse;
mod model;
mod script;
mod sweep;

pub use analyse::{analyse, analyse_instant};
pub use model::{
    FingerRecord, PLAN_FORMAT, Plan, PlanObject, PlanStatus, PoseRecord, Step, StepList, Summary,
    SupportRecord, clean_scene,
};
pub use script::{ExpandedInstant, Expansion, Script, place_fingers, resolve_face};
pub use sweep::{SweepRow, sweep};
