//! Stopping long work early from outside: an embedding (the Python package on Ctrl-C) requests an
//! [`Interrupt`], and every headless run started under it ([`Interrupt::scope`]) ends at its next
//! update (100 ms of simulated time, well under a millisecond of wall time for one car), alone or
//! in a batch. `analysis` then answers each such run with the error [`Interrupted`], so a study,
//! a sweep or a maneuver suite stops at its first `?` instead of going on with the next scenes.
//!
//! The request is per call, not per process: two calls from two threads each have their own, and
//! a run that no scope covers (the command line's) never stops early. Nothing in a tick reads it:
//! the runners look once per update.

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

thread_local! {
    /// The interrupt in force on this thread, if a scope set one.
    static CURRENT: RefCell<Option<Interrupt>> = const { RefCell::new(None) };
}

/// A request to stop, shared between whoever may ask for it and the work it covers.
#[derive(Debug, Clone, Default)]
pub struct Interrupt(Arc<AtomicBool>);

/// The error of a run that an [`Interrupt`] stopped before its end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("interrupted")]
pub struct Interrupted;

impl Interrupt {
    /// A request not yet made.
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks the covered work to stop.
    pub fn request(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether the stop was asked for.
    pub fn is_requested(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// Runs `work` on this thread with this interrupt in force: its runs stop once it is
    /// requested. Work that uses rayon's threads needs [`Interrupt::scope_parallel`].
    pub fn scope<R>(&self, work: impl FnOnce() -> R) -> R {
        let previous = CURRENT.with(|c| c.replace(Some(self.clone())));
        // Restores the previous one even if `work` unwinds.
        struct Restore(Option<Interrupt>);
        impl Drop for Restore {
            fn drop(&mut self) {
                let previous = self.0.take();
                CURRENT.with(|c| *c.borrow_mut() = previous);
            }
        }
        let _restore = Restore(previous);
        work()
    }

    /// Runs `work` on a rayon thread pool of its own, as many threads as rayon's global one
    /// would have (`RAYON_NUM_THREADS`, else one per core), each with this interrupt in force, so the parallel runs of a sweep or a study stop too.
    /// Fails only when the pool's threads cannot be started.
    pub fn scope_parallel<R: Send>(&self, work: impl FnOnce() -> R + Send) -> anyhow::Result<R> {
        let for_threads = self.clone();
        let pool = rayon::ThreadPoolBuilder::new()
            .thread_name(|i| format!("tvdsim-{i}"))
            .start_handler(move |_| {
                CURRENT.with(|c| *c.borrow_mut() = Some(for_threads.clone()));
            })
            .build()?;
        Ok(pool.install(work))
    }
}

/// Whether the interrupt in force on this thread, if any, was requested.
pub(crate) fn requested() -> bool {
    CURRENT.with(|c| c.borrow().as_ref().is_some_and(Interrupt::is_requested))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_reaches_its_scope_and_its_pool_but_no_other_thread() {
        let i = Interrupt::new();
        i.request();
        assert!(!requested(), "no scope: nothing is in force");
        assert!(i.scope(requested));
        assert!(!requested(), "the scope ends with its work");
        let pooled = i
            .scope_parallel(|| {
                use rayon::prelude::*;
                (0..64)
                    .into_par_iter()
                    .map(|_| requested())
                    .collect::<Vec<_>>()
            })
            .unwrap();
        assert!(pooled.iter().all(|&r| r));
        let other = Interrupt::new();
        assert!(
            !other.scope(requested),
            "another call's interrupt is its own"
        );
    }
}
