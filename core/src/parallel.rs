//! Order-preserving parallel maps on rayon's work-stealing pool (nested maps share its threads).

use rayon::prelude::*;

/// The number of threads rayon's pool runs (all cores unless `RAYON_NUM_THREADS` says otherwise).
pub fn available_threads() -> usize {
    rayon::current_num_threads()
}

/// `items.iter().map(f).collect()`, computed in parallel when `threads > 1` (sequentially
/// otherwise). The result is in input order and does not depend on `threads`. A panic in `f` is
/// re-raised.
pub fn map_in_order<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(&T) -> R + Sync + Send,
) -> Vec<R> {
    if threads <= 1 || items.len() <= 1 {
        return items.iter().map(f).collect();
    }
    items.par_iter().map(f).collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn order_is_kept() {
        let v: Vec<u64> = (0..101).collect();
        for threads in [1, 2, 3, 8, 200] {
            assert_eq!(
                super::map_in_order(&v, threads, |x| x * x),
                v.iter().map(|x| x * x).collect::<Vec<_>>()
            );
        }
    }
}
