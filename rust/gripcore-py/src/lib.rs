//! `gripcore._core`: the thin PyO3 layer over the `gripcore` core crate. It converts a
//! config dict, validates it once in the core, runs with the GIL released, and hands the
//! log to numpy without a copy.

mod convert;
mod output;
mod run;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

use gripcore::log::Log;
use gripcore::Params;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

create_exception!(
    gripcore._core,
    ConfigError,
    PyValueError,
    "An invalid configuration field: names the field, its value and the rule."
);

/// A validated run: parameters, the warnings they deserve, and its preallocated log.
struct Prepared {
    params: Params,
    warnings: Vec<String>,
    log: Log,
}

/// Validate a config dict into core parameters and allocate the run's log.
fn prepare(cfg: &Bound<'_, PyAny>) -> PyResult<Prepared> {
    let config = convert::config_from_dict(cfg)?;
    let params = Params::new(config).map_err(|e| ConfigError::new_err(e.to_string()))?;
    let warnings = gripcore::warnings::warnings(&params)
        .map(|w| w.to_string())
        .collect();
    let n = params.sim().log_len();
    let log = Log::try_with_capacity(n).map_err(|_| {
        ConfigError::new_err(format!(
            "sim.log_every is too small for this run: its log of {n} samples would need {:.3} GB, \
             more than can be allocated; raise sim.log_every or shorten sim.t_end",
            Log::bytes_for(n) / 1e9
        ))
    })?;
    Ok(Prepared {
        params,
        warnings,
        log,
    })
}

/// Run one simulation. The GIL is released for the run; Ctrl-C is polled while it goes.
#[pyfunction]
fn simulate<'py>(py: Python<'py>, cfg: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let Prepared {
        params,
        warnings,
        log,
    } = prepare(cfg)?;
    let mut interrupt: Option<PyErr> = None;
    let run = py.detach(|| {
        run::run(&params, log, || {
            match Python::attach(|py| py.check_signals()) {
                Ok(()) => true,
                Err(e) => {
                    interrupt = Some(e);
                    false
                }
            }
        })
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    output::to_dict(py, run, &warnings)
}

/// Run many simulations in parallel on rayon's threads, the GIL released; results in
/// input order, each identical to a single `simulate` of the same config.
#[pyfunction]
#[pyo3(signature = (cfgs, threads=None))]
fn simulate_many<'py>(
    py: Python<'py>,
    cfgs: Vec<Bound<'py, PyAny>>,
    threads: Option<usize>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let mut all = Vec::with_capacity(cfgs.len());
    for (i, c) in cfgs.iter().enumerate() {
        let prepared = prepare(c).map_err(|e| {
            let msg = e.value(py).to_string();
            if e.is_instance_of::<ConfigError>(py) {
                ConfigError::new_err(format!("configs[{i}]: {msg}"))
            } else {
                e
            }
        })?;
        all.push(prepared);
    }
    if threads == Some(0) {
        return Err(ConfigError::new_err("threads must be >= 1 or None, got 0"));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    let stop = AtomicBool::new(false);
    let mut interrupt: Option<PyErr> = None;
    let runs = py.detach(|| {
        std::thread::scope(|scope| {
            let (done, finished) = mpsc::channel();
            let (pool, stop) = (&pool, &stop);
            let worker = scope.spawn(move || {
                let runs = pool.install(|| {
                    all.into_par_iter()
                        .map(
                            |Prepared {
                                 params,
                                 warnings,
                                 log,
                             }| {
                                (
                                    run::run(&params, log, || !stop.load(Ordering::Relaxed)),
                                    warnings,
                                )
                            },
                        )
                        .collect::<Vec<_>>()
                });
                // The receiver may be gone only if the caller stopped waiting; nothing to do then.
                let _ = done.send(());
                runs
            });
            // Wake at once when the batch is done; every 20 ms otherwise, to poll Ctrl-C.
            while let Err(RecvTimeoutError::Timeout) =
                finished.recv_timeout(Duration::from_millis(20))
            {
                if let Err(e) = Python::attach(|py| py.check_signals()) {
                    interrupt = Some(e);
                    stop.store(true, Ordering::Relaxed);
                }
            }
            worker.join()
        })
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    let runs = runs
        .map_err(|_| pyo3::exceptions::PyRuntimeError::new_err("a batch worker thread failed"))?;
    runs.into_iter()
        .map(|(r, w)| output::to_dict(py, r, &w))
        .collect()
}

/// The native module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ConfigError", m.py().get_type::<ConfigError>())?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_many, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
