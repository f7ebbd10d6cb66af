//! A process-wide request to stop every running analysis (Ctrl-C in the Python module): the
//! integrators check it once per step and fail with
//! [`IntegrationError::Interrupted`](super::IntegrationError::Interrupted).

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Asks every running and later analysis to stop, until [`clear`].
pub fn request() {
    REQUESTED.store(true, Ordering::Relaxed);
}

/// Withdraws the request (before new work starts).
pub fn clear() {
    REQUESTED.store(false, Ordering::Relaxed);
}

/// Whether a stop was requested.
#[inline]
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}
