//! A request to stop the analyses of one job (Ctrl-C, in the command line and in the Python
//! module). A job installs its own flag on every thread that works for it ([`install`]: its
//! thread and its thread pool's); the integrators check the flag of the thread they run on every
//! [`CHECK_EVERY`] steps and fail with
//! [`IntegrationError::Interrupted`](crate::solver::IntegrationError::Interrupted); the
//! optimisers stop their generations and the spectra their periods. Such cut-short results are
//! never written: the `seismic` crate's output folders and a sweep's journal refuse them. Threads without a flag (tests) are never interrupted.

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Steps between two checks of the flag.
pub const CHECK_EVERY: usize = 256;

thread_local! {
    static FLAG: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

/// Makes `flag` the stop request of the analyses run on this thread.
pub fn install(flag: Arc<AtomicBool>) {
    FLAG.with(|f| *f.borrow_mut() = Some(flag));
}

/// Whether the job this thread works for was asked to stop.
pub fn requested() -> bool {
    FLAG.with(|f| f.borrow().as_ref().is_some_and(|flag| flag.load(Ordering::Relaxed)))
}

/// [`Error::Interrupted`](crate::Error::Interrupted) when the job this thread works for was asked
/// to stop: what it computed since may be cut short (a GA's best so far, a spectrum's periods
/// left out), so it must be neither written nor shown.
pub fn check() -> crate::error::Result<()> {
    if requested() {
        Err(crate::error::Error::Interrupted)
    } else {
        Ok(())
    }
}
