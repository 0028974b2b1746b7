//! The interpreter's shutdown: no run in another thread touches Python once it has begun,
//! and the `atexit` hook waits for the runs over Python plants to stop first.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::OnceLock;

use pyo3::prelude::*;

/// Set by an `atexit` hook when the interpreter starts to shut down: from then on no run
/// in another thread touches Python again (a poll after finalization would panic in
/// PyO3, and attaching while the interpreter finalizes may end the thread inside Rust).
static EXITING: AtomicBool = AtomicBool::new(false);

/// The thread that runs the interpreter's shutdown (and so the `atexit` hooks): a run it
/// starts from an `atexit` hook may still poll, the interpreter being alive around it.
static EXIT_THREAD: OnceLock<std::thread::ThreadId> = OnceLock::new();

/// Run `f` with the GIL, from a thread that released it. Once the interpreter is shutting
/// down, a run in any other thread never attaches again: its thread parks for good (the
/// process is exiting; returning would make the run re-attach to a finalized interpreter).
pub(crate) fn attach<R>(f: impl FnOnce(Python<'_>) -> R) -> R {
    if exiting() {
        park_forever();
    }
    match Python::try_attach(f) {
        Some(r) => r,
        None => park_forever(),
    }
}

/// Poll Python for a pending signal (Ctrl-C) from a thread that released the GIL:
/// `Some(err)` to stop with that error (see [`attach`] for a shutting-down interpreter).
pub(crate) fn poll_signals() -> Option<PyErr> {
    attach(|py| py.check_signals()).err()
}

/// Never return (the interpreter is gone or going; the process exits around us).
fn park_forever() -> ! {
    loop {
        std::thread::park();
    }
}

/// Runs over a Python plant (`simulate_plant`) under way in threads, which hold the GIL
/// and call Python: the `atexit` hook waits for them to stop (they stop at their next
/// period once [`EXITING`] is set) before the interpreter finalizes, so that none is
/// inside Rust when a daemon thread is ended.
pub(crate) static PLANT_RUNS: AtomicUsize = AtomicUsize::new(0);

/// The longest the `atexit` hook waits for the plant runs to stop, s.
const PLANT_RUNS_WAIT: f64 = 10.0;

/// Whether a run in this thread must stop because the interpreter is shutting down (a
/// run started by an `atexit` hook, in the shutting-down thread, goes on).
pub(crate) fn exiting() -> bool {
    EXITING.load(Ordering::Acquire) && EXIT_THREAD.get() != Some(&std::thread::current().id())
}

/// Marks the interpreter as exiting (registered with `atexit` when the module loads),
/// then waits, without the GIL, for the runs over Python plants in other threads to stop.
#[pyfunction]
pub(crate) fn _at_exit(py: Python<'_>) {
    // Set once: the first shutdown is the only one (a second value is ignored).
    let _ = EXIT_THREAD.set(std::thread::current().id());
    EXITING.store(true, Ordering::Release);
    py.detach(|| {
        let start = std::time::Instant::now();
        while PLANT_RUNS.load(Ordering::Acquire) > 0
            && start.elapsed().as_secs_f64() < PLANT_RUNS_WAIT
        {
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    });
}
