//! Plants from Python: gripcore's own as `Plant` (the `reset` / `step` interface any
//! external plant offers), the LuGre law as `Friction` (for plants that have none, such
//! as MuJoCo), and `simulate_plant`, gripcore's loop over any object with
//! `reset(cfg) -> (q, v, force)` and `step(tau, dt) -> (q, v, force)`.

use gripcore::control::critic::ZSource;
use gripcore::control::law::WithController;
use gripcore::control::{Controller, ControllerKind};
use gripcore::plant::{Internals, Plant, Reading, Simulated};
use gripcore::sim::log::Log;
use gripcore::sim::{Outcome, PlantLoop};
use gripcore::{Params, Vector6};
use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::sync::atomic::Ordering;

use crate::arrays::{vec6, vec6_any};
use crate::tick::{core_dict, params_of};

fn arr<'py>(py: Python<'py>, v: &Vector6) -> Bound<'py, PyAny> {
    PyArray1::from_slice(py, v.as_slice()).into_any()
}

fn reading_tuple<'py>(py: Python<'py>, r: &Reading) -> PyResult<Bound<'py, PyTuple>> {
    PyTuple::new(py, [arr(py, &r.q), arr(py, &r.v), arr(py, &r.lambda)])
}

fn simulated(p: &Params) -> Simulated {
    Simulated::at_rest(*p.plant(), p.reference().start, p.sim().substeps)
}

/// gripcore's own plant: the six-axis gripper with LuGre friction and contact, at rest at
/// the reference's start, advanced by `sim.substeps` RK4 steps per `step` under a held
/// torque (no disturbance: that is the loop's).
#[pyclass(module = "gripcore._core", name = "Plant")]
pub struct PyPlant {
    sim: Simulated,
    start: Vector6,
}

#[pymethods]
impl PyPlant {
    #[new]
    fn new(py: Python<'_>, cfg: &Bound<'_, PyAny>) -> PyResult<Self> {
        let p = params_of(py, &core_dict(py, cfg)?, "")?;
        Ok(PyPlant {
            sim: simulated(&p),
            start: p.reference().start,
        })
    }

    /// Back at rest at the start (of `cfg`'s gripper and path, if given); the sensors.
    #[pyo3(signature = (cfg = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        cfg: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        match cfg.filter(|c| !c.is_none()) {
            Some(c) => {
                let p = params_of(py, &core_dict(py, c)?, "")?;
                self.sim = simulated(&p);
                self.start = p.reference().start;
            }
            None => self.sim = Simulated::at_rest(self.sim.gripper, self.start, self.sim.substeps),
        }
        reading_tuple(py, &self.sim.read())
    }

    /// Advance `dt` seconds holding `tau` (N, an array of 6); the sensors after.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
        dt: f64,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let tau = vec6(tau, "tau")?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PyValueError::new_err(format!(
                "dt must be a finite number of seconds > 0, got {dt}"
            )));
        }
        self.sim.step(&tau, dt);
        reading_tuple(py, &self.sim.read())
    }

    /// The sensors now: `(q, v, force)`.
    fn read<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        reading_tuple(py, &self.sim.read())
    }

    /// What no sensor measures: `(z, friction)`, the bristle state (m) and friction force (N).
    fn internals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let i = self.sim.internals().unwrap_or(Internals {
            z: Vector6::zeros(),
            friction: Vector6::zeros(),
        });
        PyTuple::new(py, [arr(py, &i.z), arr(py, &i.friction)])
    }

    /// The axis masses `M` (3.7a), kg.
    #[getter]
    fn mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        arr(py, &self.sim.gripper.mass)
    }

    /// RK4 steps per `step`.
    #[getter]
    fn substeps(&self) -> u32 {
        self.sim.substeps
    }

    /// The full state: `q`, `v`, `z`.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("q", arr(py, &self.sim.state.q))?;
        d.set_item("v", arr(py, &self.sim.state.v))?;
        d.set_item("z", arr(py, &self.sim.state.z))?;
        Ok(d)
    }
}

/// The configured LuGre law (3.2), (3.3), computed by the core, for plants that have none.
#[pyclass(module = "gripcore._core", name = "Friction", frozen)]
pub struct PyFriction {
    friction: gripcore::plant::Friction,
}

#[pymethods]
impl PyFriction {
    #[new]
    fn new(py: Python<'_>, cfg: &Bound<'_, PyAny>) -> PyResult<Self> {
        let p = params_of(py, &core_dict(py, cfg)?, "")?;
        Ok(PyFriction {
            friction: p.plant().friction,
        })
    }

    /// The friction force `F` (N, opposing motion: `M v' = tau - F - ...`) and the
    /// bristle rate `z'` (m/s) at velocity `v` and bristle state `z`.
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        v: &Bound<'py, PyAny>,
        z: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let (f, z_dot) = self.friction.eval(&vec6(v, "v")?, &vec6(z, "z")?);
        PyTuple::new(py, [arr(py, &f), arr(py, &z_dot)])
    }

    /// For a plant that integrates the rest itself: write the generalized force the
    /// friction applies, `-F` (N), at velocity `v` and bristle state `z` into `out`, and
    /// advance `z` in place by one Euler step of `dt` s. Both float64 arrays of 6. Every
    /// argument is checked first (`dt` positive and finite, `v` and `z` finite, the new
    /// `z` finite): an error, naming the argument, writes nothing.
    fn apply(
        &self,
        v: &Bound<'_, PyAny>,
        z: &Bound<'_, PyAny>,
        dt: f64,
        out: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PyValueError::new_err(format!(
                "dt must be a positive, finite step in s, got {dt}"
            )));
        }
        let v = vec6(v, "v")?;
        let z = writeable6(z, "z")?;
        let out = writeable6(out, "out")?;
        let mut zw = z.try_readwrite().map_err(|_| not_writeable("z", &z))?;
        let zs = zw.as_slice_mut().map_err(|_| not_writeable("z", &z))?;
        let zv = Vector6::from_column_slice(zs);
        if let Some(i) = zv.iter().position(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "z must be finite: z[{i}] is {}",
                zv[i]
            )));
        }
        let (f, z_dot) = self.friction.eval(&v, &zv);
        let next = zv + z_dot * dt;
        if let Some(i) = next.iter().chain(f.iter()).position(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "the step would make z or the friction force not finite (entry {}): \
                 dt = {dt} is too long for v and z",
                i % gripcore::AXES
            )));
        }
        zs.copy_from_slice(next.as_slice());
        drop(zw);
        let mut ow = out.try_readwrite().map_err(|_| not_writeable("out", &out))?;
        let os = ow.as_slice_mut().map_err(|_| not_writeable("out", &out))?;
        for (o, x) in os.iter_mut().zip(f.iter()) {
            *o = -x;
        }
        Ok(())
    }
}

fn not_writeable(name: &str, _a: &Bound<'_, PyArray1<f64>>) -> PyErr {
    PyValueError::new_err(format!(
        "{name} must be a writeable, contiguous float64 array of 6 (it is not writeable)"
    ))
}

/// `obj` as a writeable, contiguous float64 array of 6, or an error that names it and
/// says what it is instead.
fn writeable6<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let what = || -> String {
        let dtype = obj
            .getattr("dtype")
            .map_or_else(|_| obj.get_type().to_string(), |d| format!("dtype {d}"));
        let shape = obj
            .getattr("shape")
            .map_or_else(|_| String::new(), |s| format!(", shape {s}"));
        format!("{dtype}{shape}")
    };
    let a = obj.cast::<PyArray1<f64>>().map_err(|_| {
        PyValueError::new_err(format!(
            "{name} must be a writeable, contiguous float64 array of 6, got {}",
            what()
        ))
    })?;
    let writeable = a.try_readwrite().is_ok();
    if a.len() != gripcore::AXES || !a.is_c_contiguous() || !writeable {
        return Err(PyValueError::new_err(format!(
            "{name} must be a writeable, contiguous float64 array of 6, got {}{}",
            what(),
            if writeable { "" } else { " (read-only)" }
        )));
    }
    Ok(a.clone())
}

/// A Python object behind the core's `Plant` trait. The trait cannot fail: a Python error
/// is kept, the reading turns NaN (so the loop stops at once) and the error is raised
/// after the loop.
struct External<'py> {
    obj: Bound<'py, PyAny>,
    reading: Reading,
    internals: Option<Internals>,
    has_internals: bool,
    error: Option<PyErr>,
}

fn parse_reading(out: &Bound<'_, PyAny>, call: &str) -> PyResult<Reading> {
    let wrong = || {
        PyValueError::new_err(format!(
            "plant.{call} must return (q, v, force), three arrays of 6; got {}",
            out.repr().map_or("?".into(), |r| r.to_string())
        ))
    };
    let t = out.cast::<PyTuple>().map_err(|_| wrong())?;
    if t.len() != 3 {
        return Err(wrong());
    }
    let item = |i: usize, name: &str| -> PyResult<Vector6> {
        let x = t.get_item(i)?;
        vec6_any(&x, &format!("plant.{call}'s {name}"))
    };
    Ok(Reading {
        q: item(0, "q")?,
        v: item(1, "v")?,
        lambda: item(2, "force")?,
    })
}

fn parse_internals(obj: &Bound<'_, PyAny>) -> PyResult<Option<Internals>> {
    let out = obj.call_method0("internals")?;
    if out.is_none() {
        return Ok(None);
    }
    let wrong = || {
        PyValueError::new_err(
            "plant.internals() must return (z, friction), two arrays of 6, or None",
        )
    };
    let t = out.cast::<PyTuple>().map_err(|_| wrong())?;
    if t.len() != 2 {
        return Err(wrong());
    }
    Ok(Some(Internals {
        z: vec6_any(&t.get_item(0)?, "plant.internals()'s z")?,
        friction: vec6_any(&t.get_item(1)?, "plant.internals()'s friction")?,
    }))
}

impl External<'_> {
    fn try_step(&mut self, tau: &Vector6, dt: f64) -> PyResult<()> {
        let py = self.obj.py();
        let out = self.obj.call_method1("step", (arr(py, tau), dt))?;
        self.reading = parse_reading(&out, "step(tau, dt)")?;
        if self.has_internals {
            self.internals = parse_internals(&self.obj)?;
        }
        Ok(())
    }
}

impl Plant for External<'_> {
    fn read(&self) -> Reading {
        self.reading
    }
    fn step(&mut self, tau: &Vector6, dt: f64) {
        if self.error.is_some() {
            return;
        }
        if let Err(e) = self.try_step(tau, dt) {
            self.error = Some(e);
            let nan = Vector6::repeat(f64::NAN);
            self.reading = Reading {
                q: nan,
                v: nan,
                lambda: nan,
            };
        }
    }
    fn internals(&self) -> Option<Internals> {
        self.internals
    }
}

struct Work<'a, 'py, K: FnMut() -> bool> {
    params: &'a Params,
    plant: External<'py>,
    log: &'a mut Log,
    keep_going: K,
}

impl<'py, K: FnMut() -> bool> WithController for Work<'_, 'py, K> {
    type Output = (Outcome, Option<PyErr>);
    fn with<C: Controller + Copy>(self, controller: C) -> Self::Output {
        let mut l = PlantLoop::new(self.params, controller, self.plant);
        let outcome = l.run(self.log, self.keep_going);
        (outcome, l.plant.error)
    }
}

/// Control periods between two releases of the GIL in a run over a plant.
const YIELD_EVERY: u32 = 64;

/// gripcore's sampled loop (reference, controller, metrics, divergence checks) over a
/// Python plant: `plant.reset(reset_arg)`, then every control period `plant.step(tau,
/// period)`. The run's dict, as `simulate` gives it.
#[pyfunction]
pub fn simulate_plant<'py>(
    py: Python<'py>,
    cfg: &Bound<'py, PyAny>,
    plant: &Bound<'py, PyAny>,
    reset_arg: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let crate::Prepared {
        params,
        mut warnings,
        mut log,
    } = crate::prepare(py, cfg)?;
    for method in ["reset", "step"] {
        if !plant.hasattr(method)? {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "plant must have reset(cfg) -> (q, v, force) and step(tau, dt) -> (q, v, force); \
                 {} has no {method}",
                plant.get_type().name()?
            )));
        }
    }
    let reading = parse_reading(&plant.call_method1("reset", (reset_arg,))?, "reset(cfg)")?;
    let has_internals = plant.hasattr("internals")?;
    let internals = if has_internals {
        parse_internals(plant)?
    } else {
        None
    };
    let mut c = *params.controller();
    if internals.is_none() {
        if c.kind == ControllerKind::Exact {
            return Err(PyValueError::new_err(
                "the exact-model controller (3.15) needs the plant's friction force, and this \
                 plant gives none (no internals() -> (z, friction)); use another controller",
            ));
        }
        if c.kind == ControllerKind::Critic && c.critic.z_source == ZSource::True {
            c.critic.z_source = ZSource::Observer;
            warnings.push(
                "controller.z_source = 'true' but the plant gives no bristle state (no \
                 internals() -> (z, friction)): the critic takes z from its LuGre observer"
                    .into(),
            );
        }
    }
    let external = External {
        obj: plant.clone(),
        reading,
        internals,
        has_internals,
        error: None,
    };
    let mut interrupt: Option<PyErr> = None;
    let mut periods: u32 = YIELD_EVERY;
    let work = Work {
        params: &params,
        plant: external,
        log: &mut log,
        keep_going: || {
            // The GIL is held for the run: let the other threads in now and then (the
            // interpreter's shutdown among them), and stop once it has begun.
            periods -= 1;
            if periods == 0 {
                periods = YIELD_EVERY;
                if !crate::exiting() {
                    py.detach(|| ());
                }
            }
            if crate::exiting() {
                interrupt = Some(pyo3::exceptions::PySystemExit::new_err(
                    "the interpreter is exiting: the run over the plant stopped",
                ));
                return false;
            }
            match py.check_signals() {
                Ok(()) => true,
                Err(e) => {
                    interrupt = Some(e);
                    false
                }
            }
        },
    };
    crate::PLANT_RUNS.fetch_add(1, Ordering::AcqRel);
    let (outcome, error) = c.dispatch(work);
    crate::PLANT_RUNS.fetch_sub(1, Ordering::AcqRel);
    if let Some(e) = error.or(interrupt) {
        return Err(e);
    }
    crate::output::to_dict(py, crate::Run { log, outcome }, &warnings)
}
