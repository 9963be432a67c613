//! Long calls (a run, a sweep, the paper's studies) run on a worker thread of their own while the
//! calling thread, with the GIL released, waits for them in slices of 50 ms; between slices it
//! takes the GIL back just long enough to let Python run its signal handlers. A Ctrl-C there
//! (`KeyboardInterrupt`, or whatever a custom SIGINT handler raises) requests the engine's
//! [`Interrupt`]: the work's runs end at their next update, the worker is waited for, and the
//! exception is raised. Other Python threads run meanwhile.
//!
//! Signals reach only the main thread: a call from another Python thread runs the same way but
//! cannot be interrupted by Ctrl-C.

use std::panic::AssertUnwindSafe;
use std::sync::mpsc;
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use tvdsim_engine::sim::Interrupt;

/// How often the waiting thread looks for signals: short enough that Ctrl-C feels immediate.
const POLL: Duration = Duration::from_millis(50);

/// Whether the work uses the cores (rayon) or one thread.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Threads {
    /// The work runs on its worker thread alone (one scene).
    One,
    /// The work runs on a rayon pool of its own, every core (a sweep, the studies).
    AllCores,
}

/// Runs `work` off the interpreter's thread with the GIL released, answering signals; see the
/// module docs. A panic of the work (a bug: bad input is refused before it runs) is raised as
/// `RuntimeError`.
pub fn interruptible<R: Send + 'static>(
    py: Python<'_>,
    threads: Threads,
    work: impl FnOnce() -> anyhow::Result<R> + Send + 'static,
) -> PyResult<anyhow::Result<R>> {
    let interrupt = Interrupt::new();
    let (tx, rx) = mpsc::channel();
    let for_work = interrupt.clone();
    std::thread::Builder::new()
        .name("tvdsim-call".into())
        .spawn(move || {
            let done = std::panic::catch_unwind(AssertUnwindSafe(|| match threads {
                Threads::One => for_work.scope(work),
                Threads::AllCores => for_work.scope_parallel(work).and_then(|r| r),
            }));
            // The caller may be gone only if the interpreter is shutting down.
            let _ = tx.send(done);
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a worker thread: {e}")))?;
    // The receiver goes into each wait and comes back: it may cross threads but not be shared.
    let mut rx = rx;
    loop {
        let (back, received) = py.detach(move || {
            let r = rx.recv_timeout(POLL);
            (rx, r)
        });
        rx = back;
        match received {
            Ok(Ok(result)) => return Ok(result),
            Ok(Err(panic)) => {
                let what = panic
                    .downcast_ref::<String>()
                    .map(String::as_str)
                    .or_else(|| panic.downcast_ref::<&str>().copied())
                    .unwrap_or("a panic");
                return Err(PyRuntimeError::new_err(format!(
                    "internal error of tvdsim (please report it): {what}"
                )));
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(signal) = py.check_signals() {
                    interrupt.request();
                    // The runs stop at their next update: this wait is short.
                    let _ = py.detach(move || rx.recv());
                    return Err(signal);
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "internal error of tvdsim: the worker thread ended without a result",
                ));
            }
        }
    }
}
