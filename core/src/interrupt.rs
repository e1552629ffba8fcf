//! A request to stop, for callers that cannot wait for a time limit (the Python package on Ctrl-C).
//!
//! The request is process-wide and is checked where the planner's deadline is: by the placement
//! module before each finger set it decides and by the mode engine before each mode vector. It has
//! the deadline's effect (the search stops as at its time limit); the caller that made the request
//! reports the interruption and clears it. Every request is counted ([`requests`]), so that a call
//! that overlapped one, in any thread, knows its result is an interrupted one and reports that
//! instead of a time limit it did not reach.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

static REQUESTED: AtomicBool = AtomicBool::new(false);
static REQUESTS: AtomicU64 = AtomicU64::new(0);

/// Ask every running search and mode determination to stop at its next check.
pub fn request() {
    REQUESTS.fetch_add(1, Ordering::SeqCst);
    REQUESTED.store(true, Ordering::SeqCst);
}

/// How many stops were requested since the process started: a call that reads a different count
/// at its end than at its start overlapped a request.
pub fn requests() -> u64 {
    REQUESTS.load(Ordering::SeqCst)
}

/// Withdraw the request (before the next call).
pub fn clear() {
    REQUESTED.store(false, Ordering::SeqCst);
}

/// Whether a stop was requested.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Whether work with this deadline must stop: the deadline passed, or a stop was requested.
pub(crate) fn must_stop(deadline: Option<Instant>) -> bool {
    requested() || deadline.is_some_and(|d| Instant::now() >= d)
}
