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

/// The `k`-subsets of `0..n` as ascending index vectors, in lexicographic order (`[0, 1], [0, 2], ...`);
/// lazily, so that taking the first few of a huge count costs only those.
#[derive(Debug, Clone)]
pub struct Combinations {
    n: usize,
    next: Option<Vec<usize>>,
}

impl Combinations {
    /// The `k`-subsets of `0..n` (none when `k > n`; one, empty, when `k = 0`).
    pub fn new(n: usize, k: usize) -> Combinations {
        Combinations {
            n,
            next: (k <= n).then(|| (0..k).collect()),
        }
    }
}

impl Iterator for Combinations {
    type Item = Vec<usize>;

    fn next(&mut self) -> Option<Vec<usize>> {
        let current = self.next.take()?;
        let (n, k) = (self.n, current.len());
        // Advance the last index that can still move right, and reset those after it.
        let mut idx = current.clone();
        if let Some(d) = (0..k).rev().find(|&d| idx[d] < n - k + d) {
            idx[d] += 1;
            for j in d + 1..k {
                idx[j] = idx[j - 1] + 1;
            }
            self.next = Some(idx);
        }
        Some(current)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_are_every_subset_once_in_lexicographic_order() {
        for n in 0..8 {
            for k in 0..=n + 1 {
                let all: Vec<Vec<usize>> = Combinations::new(n, k).collect();
                assert_eq!(all.len() as u64, set_count(n, k), "{n} choose {k}");
                assert!(all.windows(2).all(|w| w[0] < w[1]), "{n} choose {k}: order");
                assert!(all.iter().all(|c| c.len() == k
                    && c.windows(2).all(|p| p[0] < p[1])
                    && c.iter().all(|&i| i < n)));
            }
        }
        assert_eq!(
            Combinations::new(3, 2).collect::<Vec<_>>(),
            [vec![0, 1], vec![0, 2], vec![1, 2]]
        );
        assert_eq!(Combinations::new(1000, 4).nth(2), Some(vec![0, 1, 2, 5]));
    }

    #[test]
    fn counts_subsets() {
        assert_eq!(super::set_count(54, 2), 1431);
        assert_eq!(super::set_count(54, 4), 316_251);
        assert_eq!(super::set_count(3, 4), 0);
        assert_eq!(super::set_count(10_000, 4000), u64::MAX);
    }
}
