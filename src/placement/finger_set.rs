//! Finger sets: which candidate point each finger sits on.

/// The candidate indices of the fingers, sorted ascending: finger `i` of a plan sits on candidate
/// `self.0[i]`. Sets are compared and ordered lexicographically, which is the order in which the
/// placement module proposes them.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FingerSet(pub Vec<u16>);

impl FingerSet {
    /// The candidate indices as `usize`.
    pub fn indices(&self) -> impl Iterator<Item = usize> + '_ {
        self.0.iter().map(|&i| usize::from(i))
    }
}

/// The number of `k`-subsets of `n` candidates, saturating at `u64::MAX`.
pub fn set_count(n: usize, k: usize) -> u64 {
    if k > n {
        return 0;
    }
    let k = k.min(n - k);
    let mut c: u128 = 1;
    for i in 0..k {
        c = c * (n - i) as u128 / (i + 1) as u128;
        if c > u64::MAX as u128 {
            return u64::MAX;
        }
    }
    c as u64
}

#[cfg(test)]
mod tests {
    #[test]
    fn counts_subsets() {
        assert_eq!(super::set_count(54, 2), 1431);
        assert_eq!(super::set_count(54, 4), 316_251);
        assert_eq!(super::set_count(3, 4), 0);
        assert_eq!(super::set_count(10_000, 4000), u64::MAX);
    }
}
