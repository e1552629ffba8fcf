//! Why the search dropped motions, and its counters.

use std::collections::BTreeMap;

use crate::placement::PlacementStats;

/// Why a motion was dropped from the search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Rejection {
    /// The centre of mass would leave the table's reach.
    LeavesWorkspace,
    /// The motion is not possible from this contact state (e.g. a pivot tilt beyond the edge).
    Geometry,
    /// A finger would sit on the support or go below the table.
    FingerRule,
    /// No finger set makes every instant reach `min_stability` (with the fingers already placed,
    /// or at all).
    NoFingerSet,
}

impl Rejection {
    /// Human wording.
    pub fn describe(self) -> &'static str {
        match self {
            Rejection::LeavesWorkspace => "leaves the table's reach",
            Rejection::Geometry => "not possible from the contact state",
            Rejection::FingerRule => "a finger would touch or go below the table",
            Rejection::NoFingerSet => "no finger set keeps every instant at min_stability",
        }
    }
}

/// Counters of a search.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SearchStats {
    /// States expanded.
    pub expanded: usize,
    /// Motions checked for finger sets.
    pub checked: usize,
    /// LPs solved by the mode engine.
    pub lp_solves: usize,
    /// Dropped motions by primitive and reason.
    pub rejections: BTreeMap<(&'static str, Rejection), usize>,
    /// The placement module's counters.
    pub placement: PlacementStats,
}

impl SearchStats {
    /// Count a dropped motion.
    pub fn reject(&mut self, primitive: &'static str, why: Rejection) {
        *self.rejections.entry((primitive, why)).or_default() += 1;
    }

    /// The most common rejection and its count.
    pub fn most_common_rejection(&self) -> Option<((&'static str, Rejection), usize)> {
        self.rejections
            .iter()
            .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
            .map(|(k, v)| (*k, *v))
    }
}
