//! Finger control-mode determination (paper section III): the stability LP (eq. 5), the
//! internal-force test (eq. 8) and the enumeration with pruning.

mod acceptance;
mod analyzer;
mod choice;
mod equilibrium;
mod internal_force;
mod lazy;
mod mode;
mod stability;

pub use acceptance::{STABILITY_SLACK, meets_stability};
pub use analyzer::{
    Analyzer, Combination, Criterion, Determination, DetermineOptions, Evaluation, Outcome, Status,
    Strategy, TIE_TOLERANCE,
};
pub use choice::ModeChoice;
pub use equilibrium::{contact_system, no_equilibrium};
pub use internal_force::EXCESS_THRESHOLD;
pub use lazy::VERIFY_SLACK;
pub use mode::{Mode, enumerate_mode_vectors, mode_string};
pub use stability::TIE_WEIGHT;
