//! Pictures of plans: the interactive 3D viewer (one self-contained HTML file) and the storyboard
//! (one SVG), both drawn from a [`View`] of a plan file, and the colour scheme of modes that every
//! picture of the tool shares (sweep charts too).

pub mod colour;
mod html;
mod projection;
mod storyboard;
mod view;

pub use html::html;
pub use projection::Projection;
pub use storyboard::storyboard;
pub use view::{View, ViewFinger, ViewStep, ViewSupport, title};
