//! The parallel part of `simulate_many`: the core's checks of many configs on worker
//! threads, and the runs on `workers` threads that each take the next run when they are
//! free, while the calling thread turns finished runs into their dicts (the GIL taken
//! only for that, every 20 ms), polls Ctrl-C and reports progress.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::Mutex;
use std::time::Duration;

use gripcore::sim::log::Log;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{attach, not_allocated, output, run, run_prefix, Checked, Run};

/// Configs checked by the core on this many threads only when there are at least this
/// many of them: below it, starting the threads costs more than the checks.
pub const PARALLEL_CHECKS: usize = 64;

/// `f` of every item, on `workers` threads (each takes the next item when it is free), in
/// input order; None if a thread panicked.
pub fn par_map<T: Sync, R: Send>(
    workers: usize,
    items: &[T],
    f: impl Fn(&T) -> R + Sync,
) -> Option<Vec<R>> {
    let workers = workers.min(items.len());
    if workers <= 1 {
        return Some(items.iter().map(f).collect());
    }
    let next = AtomicUsize::new(0);
    let work = || {
        let mut out = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(item) = items.get(i) else { break };
            out.push((i, f(item)));
        }
        out
    };
    let parts = std::thread::scope(|s| {
        // A thread that cannot be started leaves its share to the others (or to this one).
        let handles: Vec<_> = (0..workers)
            .filter_map(|_| {
                let builder = std::thread::Builder::new().name("gripcore-check".into());
                builder.spawn_scoped(s, work).ok()
            })
            .collect();
        let mine = if handles.is_empty() {
            Some(work())
        } else {
            None
        };
        // Every thread joined (one not joined that panicked would resume at the scope's end).
        let joined: Vec<_> = handles.into_iter().map(|h| h.join().ok()).collect();
        joined
            .into_iter()
            .chain(mine.map(Some))
            .collect::<Option<Vec<_>>>()
    })?;
    let mut slots: Vec<Option<R>> = std::iter::repeat_with(|| None).take(items.len()).collect();
    for (i, r) in parts.into_iter().flatten() {
        if let Some(slot) = slots.get_mut(i) {
            *slot = Some(r);
        }
    }
    slots.into_iter().collect()
}

/// How often a batch's calling thread polls Ctrl-C and reports progress.
const POLL: Duration = Duration::from_millis(20);

/// A finished run on its way from a worker to the calling thread: its index, the run (or
/// the size of the log that could not be allocated) and its warnings.
type Finished = (usize, Result<Run, usize>, Vec<String>);

/// Run `all` on `workers` threads; the calling thread (the GIL released but for short
/// moments) turns each finished run into its dict, polls Ctrl-C and reports progress.
pub fn run_batch<'py>(
    py: Python<'py>,
    all: Vec<Checked>,
    workers: usize,
    progress: Option<&Py<PyAny>>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let n = all.len();
    if n == 0 {
        return Ok(Vec::new());
    }
    let jobs = Mutex::new(all.into_iter().enumerate());
    let stop = AtomicBool::new(false);
    let mut slots: Vec<Option<Py<PyDict>>> = std::iter::repeat_with(|| None).take(n).collect();
    let mut failure: Option<PyErr> = None;
    // Workers leave finished runs in `outbox`; `alive` only tells, by its senders all
    // being dropped, that every worker is done. The calling thread wakes every POLL, not
    // at every run.
    let outbox: Mutex<Vec<Finished>> = Mutex::new(Vec::with_capacity(n));
    let panicked = py.detach(|| {
        std::thread::scope(|scope| {
            let (alive, all_done) = mpsc::channel::<()>();
            let handles: Vec<_> = (0..workers)
                .map(|_| {
                    let alive = alive.clone();
                    let (jobs, stop, outbox) = (&jobs, &stop, &outbox);
                    let builder = std::thread::Builder::new().name("gripcore-run".into());
                    builder.spawn_scoped(scope, move || {
                        while !stop.load(Ordering::Relaxed) {
                            // The lock is held only to take the next run.
                            let next = jobs.lock().ok().and_then(|mut j| j.next());
                            let Some((i, job)) = next else { break };
                            let Checked {
                                params,
                                warnings,
                                samples,
                            } = job;
                            let r = match Log::try_with_capacity(samples) {
                                Ok(log) => Ok(run(&params, log, || !stop.load(Ordering::Relaxed))),
                                Err(_) => Err(samples),
                            };
                            match outbox.lock() {
                                Ok(mut o) => o.push((i, r, warnings)),
                                Err(_) => break,
                            }
                        }
                        drop(alive);
                    })
                })
                .filter_map(Result::ok) // a thread that cannot start leaves its runs to the others
                .collect();
            drop(alive);
            if handles.is_empty() {
                failure = Some(pyo3::exceptions::PyRuntimeError::new_err(
                    "simulate_many could not start a worker thread",
                ));
                return false;
            }
            collect(
                &all_done,
                &outbox,
                &mut slots,
                &stop,
                progress,
                &mut failure,
            );
            // Every worker is joined here (all of them: a panic in one not joined would
            // resume at the end of the scope), so none can panic past this point.
            let failed: Vec<bool> = handles.into_iter().map(|h| h.join().is_err()).collect();
            failed.contains(&true)
        })
    });
    if let Some(e) = failure {
        return Err(e);
    }
    if panicked {
        return Err(pyo3::exceptions::PyRuntimeError::new_err(
            "a batch worker thread failed",
        ));
    }
    slots
        .into_iter()
        .map(|d| {
            d.map(|d| d.into_bound(py)).ok_or_else(|| {
                pyo3::exceptions::PyRuntimeError::new_err("a run of the batch did not finish")
            })
        })
        .collect()
}

/// The calling thread's side of a batch, until every worker is done (`all_done`
/// disconnects): every [`POLL`], the runs finished since into their slots' dicts (the
/// GIL taken once for them all), Ctrl-C checked and `progress` called with the count if it
/// changed. The first error (an interrupt, or one the callback raised) stops the batch:
/// the runs in flight stop at their next poll, no other starts, and their outputs are
/// dropped.
fn collect(
    all_done: &mpsc::Receiver<()>,
    outbox: &Mutex<Vec<Finished>>,
    slots: &mut [Option<Py<PyDict>>],
    stop: &AtomicBool,
    progress: Option<&Py<PyAny>>,
    failure: &mut Option<PyErr>,
) {
    let (mut count, mut reported) = (0usize, 0usize);
    loop {
        let over = matches!(
            all_done.recv_timeout(POLL),
            Err(RecvTimeoutError::Disconnected)
        );
        let arrived = match outbox.lock() {
            Ok(mut o) => std::mem::take(&mut *o),
            Err(_) => Vec::new(), // a worker panicked holding it: reported when joined
        };
        if failure.is_some() {
            if over {
                return;
            }
            continue;
        }
        let result = attach(|py| -> PyResult<()> {
            for (i, r, warnings) in arrived {
                let r = r.map_err(|samples| not_allocated(py, samples, &run_prefix(i, true)))?;
                let d = output::to_dict(py, r, &warnings)?;
                if let Some(slot) = slots.get_mut(i) {
                    *slot = Some(d.unbind());
                }
                count += 1;
            }
            if !over {
                py.check_signals()?;
            }
            if let Some(p) = progress {
                if count != reported {
                    reported = count;
                    p.call1(py, (count,))?;
                }
            }
            Ok(())
        });
        if let Err(e) = result {
            *failure = Some(e);
            stop.store(true, Ordering::Relaxed);
        }
        if over {
            return;
        }
    }
}
