//! Order-preserving parallel map over the available cores (std threads, no extra crate).

/// The number of cores to use (read once per call site; the OS query is not free).
pub fn available_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `items.iter().map(f).collect()`, computed in up to `threads` contiguous chunks in parallel. The
/// result is in input order and does not depend on `threads`. A panic in `f` is re-raised.
pub fn map_in_order<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let threads = threads.min(items.len());
    if threads <= 1 {
        return items.iter().map(f).collect();
    }
    let chunk = items.len().div_ceil(threads);
    let f = &f;
    std::thread::scope(|s| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .map(|part| s.spawn(move || part.iter().map(f).collect::<Vec<R>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            .collect()
    })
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
