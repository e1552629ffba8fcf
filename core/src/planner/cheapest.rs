//! The priority entry of the planner's small best-first searches (the exhaustive planner, the
//! finger-free lattice optimum, the heuristic's yaw routes).

use std::cmp::Ordering;

/// A `BinaryHeap` entry that pops the smallest key first, ties in insertion order (`tick`), so a
/// search pops the same sequence on every run. The payload takes no part in the order.
pub(super) struct Cheapest<T>(pub f64, pub u64, pub T);

impl<T> PartialEq for Cheapest<T> {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl<T> Eq for Cheapest<T> {}
impl<T> Ord for Cheapest<T> {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
impl<T> PartialOrd for Cheapest<T> {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
