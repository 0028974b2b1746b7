//! `gripcore._core`: the thin PyO3 layer over the `gripcore` core crate. It converts a
//! config dict, validates it once in the core, runs with the GIL released, and hands the
//! log to numpy without a copy.

mod arrays;
mod batch;
mod command;
mod controller;
mod convert;
mod errors;
mod output;
mod plant;
mod schema;
mod tick;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

use gripcore::sim::log::Log;
use gripcore::sim::{Outcome, Params};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use errors::{config_error, ConfigError, Violation};

/// A finished (or stopped) run: its log and how it ended.
pub struct Run {
    pub log: Log,
    pub outcome: Outcome,
}

/// Run validated parameters into their preallocated log, with no Python object in sight
/// (so it runs with the GIL released and on rayon's threads).
fn run(params: &Params, mut log: Log, keep_going: impl FnMut() -> bool) -> Run {
    let outcome = gripcore::sim::run(params, &mut log, keep_going);
    Run { log, outcome }
}

/// A validated run: parameters, the warnings they deserve, and its preallocated log.
struct Prepared {
    params: Params,
    warnings: Vec<String>,
    log: Log,
}

/// Validate a config dict into core parameters and allocate the run's log; every
/// violation is reported, prefixed by `prefix` (`configs[3]: `).
fn prepare(py: Python<'_>, cfg: &Bound<'_, PyAny>, prefix: &str) -> PyResult<Prepared> {
    let params = convert::params_from_dict(py, cfg)?
        .map_err(|violations| config_error(py, &violations, prefix))?;
    let warnings = gripcore::sim::warnings::warnings(&params)
        .map(|w| w.to_string())
        .collect();
    let n = params.sim().log_len();
    let log = Log::try_with_capacity(n).map_err(|_| {
        let rule = format!(
            "is too small for this run: its log of {n} samples would need {:.3} GB, more than \
             can be allocated; raise sim.log_every or shorten sim.t_end",
            Log::bytes_for(n) / 1e9
        );
        let message = format!("sim.log_every {rule}");
        config_error(
            py,
            &[Violation::bare("sim.log_every", &rule, message)],
            prefix,
        )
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
    } = prepare(py, cfg, "")?;
    let mut interrupt: Option<PyErr> = None;
    let run = py.detach(|| {
        run(&params, log, || {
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
        all.push(prepare(py, c, &format!("configs[{i}]: "))?);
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
                                    run(&params, log, || !stop.load(Ordering::Relaxed)),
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

/// Check a config dict against every rule of the core's schema; raises `ConfigError`
/// listing every violation.
#[pyfunction]
fn validate(py: Python<'_>, cfg: &Bound<'_, PyAny>) -> PyResult<()> {
    convert::params_from_dict(py, cfg)?
        .map(|_| ())
        .map_err(|violations| config_error(py, &violations, ""))
}

/// The native module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ConfigError", m.py().get_type::<ConfigError>())?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(schema::schema, m)?)?;
    m.add_function(wrap_pyfunction!(schema::default_config, m)?)?;
    m.add_class::<controller::PyController>()?;
    m.add_class::<batch::PyControllerBatch>()?;
    m.add_class::<command::PyCommand>()?;
    m.add_class::<plant::PyPlant>()?;
    m.add_class::<plant::PyFriction>()?;
    m.add_function(wrap_pyfunction!(plant::simulate_plant, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
