//! Plans: the plan file format, scripted motions and their analysis.

mod analyse;
mod execution_record;
mod model;
mod motion_record;
mod script;
mod sweep;

pub use analyse::{analyse, analyse_instant};
pub use execution_record::{ContactKind, ExecutionRecord, MAX_USE, RealisedForce};
pub use model::{
    AnalysisRecord, ClosestRecord, FingerRecord, NoPlanRecord, OLDER_PLAN_FORMATS, PLAN_FORMAT,
    Plan, PlanObject, PlanStatus, PoseRecord, Step, StepList, StopKind, Summary, SupportRecord,
    Totals, clean_scene, mode_switches_between,
};
pub use motion_record::{MotionParams, MotionRecord, motion_records};
pub use script::{ExpandedInstant, Expansion, Script, place_fingers, resolve_face};
pub use sweep::{SweepRow, sweep};
