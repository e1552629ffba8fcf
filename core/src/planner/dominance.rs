//! Pruning of dominated search nodes.
//!
//! A node's future is decided by its object state and by which finger sets its current segment
//! still admits, not by the order of the motions that got it there. A node with motions `C2` and
//! cost `g2` is dominated by one at the same state (and terminal flag) with `C1 ⊆ C2` and
//! `g1 <= g2`: every set admitted by `C2` is admitted by `C1`, so every completion of the second is
//! a completion of the first at no more cost, and dropping the second loses no plan and no optimum.

use std::collections::HashMap;
use std::rc::Rc;

use super::lattice::StateKey;
use crate::placement::MotionId;

/// Whether the sorted list `a` is a subset of the sorted list `b`.
fn is_subset(a: &[MotionId], b: &[MotionId]) -> bool {
    let mut it = b.iter();
    a.iter().all(|x| it.by_ref().any(|y| y == x))
}

/// A segment's motions and the cost at which a node with them was reached.
type Recorded = (Rc<Vec<MotionId>>, f64);

/// The undominated (motions, cost) pairs recorded per state.
#[derive(Default)]
pub(crate) struct Dominance {
    by_state: HashMap<(StateKey, bool), Vec<Recorded>>,
}

impl Dominance {
    /// Record `(constraints, g)` at `key` unless a recorded pair dominates it (then `false`);
    /// recorded pairs it dominates are dropped.
    pub(crate) fn admit(&mut self, key: (StateKey, bool), c: &Rc<Vec<MotionId>>, g: f64) -> bool {
        let list = self.by_state.entry(key).or_default();
        if list
            .iter()
            .any(|(c1, g1)| *g1 <= g + 1e-12 && is_subset(c1, c))
        {
            return false;
        }
        list.retain(|(c2, g2)| !(g <= *g2 + 1e-12 && is_subset(c, c2)));
        list.push((c.clone(), g));
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subsets_with_less_cost_dominate() {
        let k = ((0, 0, 0, 0), false);
        let mut d = Dominance::default();
        assert!(d.admit(k, &Rc::new(vec![1, 3]), 1.0));
        assert!(!d.admit(k, &Rc::new(vec![1, 2, 3]), 1.5));
        assert!(d.admit(k, &Rc::new(vec![1, 2, 3]), 0.5));
        assert!(d.admit(k, &Rc::new(vec![2]), 2.0));
        assert!(d.admit(k, &Rc::new(vec![]), 0.4));
        assert!(!d.admit(k, &Rc::new(vec![4]), 0.4));
        assert!(
            is_subset(&[], &[1]) && !is_subset(&[2], &[1, 3]) && is_subset(&[1, 3], &[1, 2, 3])
        );
    }
}
