//! Rigid-body statics of graspless manipulation: contacts, friction cones, wrenches (`docs/design.md` section 2).
//!
//! Everything is expressed in the **object frame**: origin at the centre of mass, axes of the model file.

mod cone;
mod contact;
mod directions;
mod scene;
mod statics;
mod wrench;

pub use cone::{cone_edges, sliding_edge, tangent_basis};
pub use contact::{Contact, EnvironmentContact, Finger};
pub use directions::{DIRECTION_COUNT, directions};
pub use scene::{ContactInput, MAX_FINGERS, Scene};
pub use statics::{FingerColumns, Statics};
pub use wrench::{scaling, wrench};
