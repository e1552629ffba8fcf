//! Finger placement: for one object motion (the object-frame instants of a slide, rotation, tumble
//! or pivot), which sets of candidate finger points make every instant admissible.
//!
//! Finger sets are never materialised as all `C(n, k)` subsets. [`Placer::search`] enumerates them
//! depth first in lexicographic order and decides each set with the cheapest sound test first:
//!
//! 1. the finger rules per candidate (not on a face touching the table, above the table at every
//!    instant), computed once per motion;
//! 2. cuts (see the `bound` module): necessary conditions `sum_i h_i(y) >= y . t` left by earlier failures,
//!    which also prune *partial* sets during the enumeration (the `r` largest remaining gains bound
//!    any completion);
//! 3. the all-position check at `min_stability`: an upper bound of every mode vector's stability,
//!    answered per direction by the dense simplex; a failure comes with a checked Farkas vector and
//!    becomes a new cut;
//! 4. the mode engine on every instant: the only test that admits a set. Admission needs only the
//!    pruned determination (the best vector); the other admissible vectors, which the assignment
//!    and the execution model choose among, are evaluated when a plan is assigned from the set
//!    ([`Placer::certificates`]), so the sets a search admits and never uses cost a fraction
//!    (on `plans/` the summed planning time fell by about a fifth, every plan the same).
//!
//! Results are cached per object-frame motion ([`MotionKey`]), so the same slide at another place or
//! yaw costs nothing. Soundness: tests 1-3 reject a set only when no mode vector can reach
//! `min_stability - 1e-6 max(1, min_stability)` (a slack wider than the engine's accuracy), so every
//! set the engine would admit survives them.

pub(crate) mod bound;
mod certify;
mod finger_set;
mod motion_key;
mod placer;

pub use certify::{Certificate, Screening, certify};
pub use finger_set::{Combinations, FingerSet, set_count};
pub use motion_key::MotionKey;
pub use placer::{BestSet, LimitReached, MotionId, PlacementLimits, PlacementStats, Placer};
