//! The per-tick face: `Controller` (one control tick from Python, the core's clocked
//! `SampledController`), `ControllerBatch` (many in one call) and their `Command`.
//!
//! Every input is checked (shapes, finiteness, the clock, the `z=` / `friction=` rules)
//! before anything changes, so a refused update leaves the controller as it was. The GIL
//! is not released: of an update's 1-2 us from Python (benches/controller_tick.py) the
//! law itself is 16 ns (pd) to 246 ns (critic) (`cargo bench`); the rest reads the
//! arguments and builds the `Command`, which needs the GIL, so releasing it cannot pay.

use gripcore::control::clocked::{ClockError, Clocked};
use gripcore::control::critic::{Critic, CriticState, Weights, ZSource, INPUTS};
use gripcore::control::exact::Exact;
use gripcore::control::pd::Pd;
use gripcore::control::pid::Pid;
use gripcore::control::{Command as CoreCommand, ControllerKind, Measurement, Setpoint, Truth};
use gripcore::sim::reference::Reference;
use gripcore::{Params, Vector6};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays::{rows, time, vec6};
use crate::errors::config_error;

/// A Config, preset, dict or TOML path as the core's dict (Python's own coercion).
pub fn core_dict<'py>(py: Python<'py>, cfg: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    py.import("gripcore._sources")?
        .getattr("coerce_config")?
        .call1((cfg,))?
        .call_method0("to_core")
}

/// Validated parameters of a core dict (a `ConfigError` listing every violation).
pub fn params_of(py: Python<'_>, dict: &Bound<'_, PyAny>, prefix: &str) -> PyResult<Params> {
    crate::convert::params_from_dict(py, dict)?.map_err(|v| config_error(py, &v, prefix))
}

/// A controller state as named arrays.
trait Named: Copy {
    /// name, shape (`cols == 0`: a vector of `rows`).
    const FIELDS: &'static [(&'static str, usize, usize)];
    /// Field `i`, row-major.
    fn get(&self, i: usize) -> Vec<f64>;
    /// Set field `i` from row-major data of its size.
    fn set(&mut self, i: usize, data: &[f64]);
}

impl Named for () {
    const FIELDS: &'static [(&'static str, usize, usize)] = &[];
    fn get(&self, _: usize) -> Vec<f64> {
        Vec::new()
    }
    fn set(&mut self, _: usize, _: &[f64]) {}
}

impl Named for (Vector6, Vector6) {
    const FIELDS: &'static [(&'static str, usize, usize)] =
        &[("integral_r", 6, 0), ("integral_force_error", 6, 0)];
    fn get(&self, i: usize) -> Vec<f64> {
        match i {
            0 => self.0.as_slice().to_vec(),
            _ => self.1.as_slice().to_vec(),
        }
    }
    fn set(&mut self, i: usize, data: &[f64]) {
        let v = Vector6::from_column_slice(data);
        match i {
            0 => self.0 = v,
            _ => self.1 = v,
        }
    }
}

impl Named for CriticState {
    const FIELDS: &'static [(&'static str, usize, usize)] =
        &[("W", INPUTS, 6), ("rho", 6, 0), ("z_hat", 6, 0)];
    fn get(&self, i: usize) -> Vec<f64> {
        match i {
            // nalgebra is column-major: the transpose's storage is W row by row.
            0 => self.w.transpose().as_slice().to_vec(),
            1 => self.rho.as_slice().to_vec(),
            _ => self.z_hat.as_slice().to_vec(),
        }
    }
    fn set(&mut self, i: usize, data: &[f64]) {
        match i {
            0 => self.w = Weights::from_row_slice(data),
            1 => self.rho = Vector6::from_column_slice(data),
            _ => self.z_hat = Vector6::from_column_slice(data),
        }
    }
}

/// One of the four laws, clocked. Not boxed: the critic's 3 kB by value keeps an update
/// free of indirection and allocation.
#[derive(Clone, Copy)]
#[allow(clippy::large_enum_variant)]
enum Law {
    Pd(Clocked<Pd>),
    Pid(Clocked<Pid>),
    Exact(Clocked<Exact>),
    Critic(Clocked<Critic>),
}

macro_rules! each {
    ($law:expr, $c:ident => $body:expr) => {
        match $law {
            Law::Pd($c) => $body,
            Law::Pid($c) => $body,
            Law::Exact($c) => $body,
            Law::Critic($c) => $body,
        }
    };
}

/// The inputs of one update, checked.
struct Inputs {
    t: f64,
    m: Measurement,
    z: Option<Vector6>,
    friction: Option<Vector6>,
}

fn clock_error(e: ClockError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn z_source_name(z: ZSource) -> &'static str {
    match z {
        ZSource::True => "true",
        ZSource::Observer => "observer",
        ZSource::Zero => "zero",
    }
}

fn kind_name(k: ControllerKind) -> &'static str {
    match k {
        ControllerKind::Pd => "pd",
        ControllerKind::Pid => "pid",
        ControllerKind::Exact => "exact",
        ControllerKind::Critic => "critic",
    }
}

/// A named array as numpy: a vector, or a matrix of `rows x cols`.
fn array<'py>(py: Python<'py>, data: Vec<f64>, r: usize, c: usize) -> PyResult<Bound<'py, PyAny>> {
    if c == 0 {
        return Ok(data.into_pyarray(py).into_any());
    }
    let a = Array2::from_shape_vec((r, c), data)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

fn named_dict<'py, S: Named>(py: Python<'py>, s: &S) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (i, &(name, r, c)) in S::FIELDS.iter().enumerate() {
        d.set_item(name, array(py, s.get(i), r, c)?)?;
    }
    Ok(d)
}

/// Named arrays into a copy of `base`, every field required and checked.
fn named_from<S: Named>(d: &Bound<'_, PyAny>, base: S, what: &str) -> PyResult<S> {
    let np = d.py().import("numpy")?;
    let mut s = base;
    for (i, &(name, r, c)) in S::FIELDS.iter().enumerate() {
        let item = d.get_item(name).map_err(|_| {
            let names: Vec<&str> = S::FIELDS.iter().map(|f| f.0).collect();
            PyValueError::new_err(format!(
                "{what} is missing '{name}' (this controller's state is {})",
                names.join(", ")
            ))
        })?;
        let a = np.call_method1("asarray", (item, "f8"))?;
        let a = a.cast::<numpy::PyArrayDyn<f64>>()?;
        let shape: Vec<usize> = if c == 0 { vec![r] } else { vec![r, c] };
        if a.shape() != shape.as_slice() {
            return Err(PyValueError::new_err(format!(
                "{what}['{name}'] must have shape {shape:?}, got {:?}",
                a.shape()
            )));
        }
        let data: Vec<f64> = a.readonly().as_array().iter().copied().collect();
        if let Some(j) = data.iter().position(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "{what}['{name}'] must be finite: entry {j} is {}",
                data.get(j).copied().unwrap_or(f64::NAN)
            )));
        }
        s.set(i, &data);
    }
    Ok(s)
}

/// One controller and what it needs around it: the reference and `lambda_d` (for the
/// setpoint at `t`) and the configured source of `z`.
#[derive(Clone, Copy)]
pub struct Tick {
    law: Law,
    reference: Reference,
    lambda_d: Vector6,
    kind: ControllerKind,
    z_source: ZSource,
}

impl Tick {
    pub fn new(p: &Params, max_gap: f64) -> Self {
        let c = p.controller();
        let period = p.sim().period;
        let law = match c.kind {
            ControllerKind::Pd => Law::Pd(Clocked::new(c.pd(), period, max_gap)),
            ControllerKind::Pid => Law::Pid(Clocked::new(c.pid(), period, max_gap)),
            ControllerKind::Exact => Law::Exact(Clocked::new(c.exact(), period, max_gap)),
            ControllerKind::Critic => Law::Critic(Clocked::new(c.critic(), period, max_gap)),
        };
        Tick {
            law,
            reference: *p.reference(),
            lambda_d: *p.lambda_d(),
            kind: c.kind,
            z_source: c.critic.z_source,
        }
    }

    /// Where the critic's `z` comes from when the caller passes none.
    fn z_default(&self) -> ZSource {
        match self.z_source {
            ZSource::True => ZSource::Observer,
            z => z,
        }
    }

    fn setpoint(&self, t: f64) -> Setpoint {
        Setpoint {
            desired: self.reference.at(t),
            lambda_d: self.lambda_d,
        }
    }

    fn period(&self) -> f64 {
        each!(&self.law, c => c.sampled.period)
    }

    fn last_t(&self) -> Option<f64> {
        each!(&self.law, c => c.pending.map(|p| p.0))
    }

    /// Everything that could refuse the update, checked without changing anything.
    fn check(&self, x: &Inputs) -> PyResult<()> {
        each!(&self.law, c => c.gap(x.t).map_err(clock_error))?;
        if x.z.is_some() && self.kind == ControllerKind::Critic && self.z_source != ZSource::True {
            return Err(PyValueError::new_err(format!(
                "z= is used only by a critic with controller.z_source = 'true'; this one takes \
                 z from its {} (controller.z_source = '{}')",
                if self.z_source == ZSource::Zero {
                    "zero input"
                } else {
                    "observer"
                },
                z_source_name(self.z_source)
            )));
        }
        if x.friction.is_none() && self.kind == ControllerKind::Exact {
            return Err(PyValueError::new_err(
                "the exact-model controller (3.15) needs the plant's friction force: pass \
                 friction= (an array of 6, N) to every update",
            ));
        }
        Ok(())
    }

    /// The update, once checked.
    fn apply(&mut self, x: &Inputs) -> PyResult<CoreCommand> {
        let truth = Truth {
            z: x.z.unwrap_or_else(Vector6::zeros),
            friction: x.friction.unwrap_or_else(Vector6::zeros),
        };
        let s = self.setpoint(x.t);
        let z_source = match x.z {
            Some(_) => ZSource::True,
            None => self.z_default(),
        };
        if let Law::Critic(c) = &mut self.law {
            c.sampled.controller.params.z_source = z_source;
        }
        each!(&mut self.law, c => c.update_at(x.t, &x.m, &truth, &s)).map_err(clock_error)
    }

    fn reset(&mut self) {
        each!(&mut self.law, c => c.reset());
    }

    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        fn of<'py, C, S>(py: Python<'py>, c: &Clocked<C>) -> PyResult<Bound<'py, PyDict>>
        where
            C: gripcore::control::Controller<State = S>,
            S: Named + gripcore::integrate::State,
        {
            let d = named_dict(py, &c.sampled.state)?;
            match &c.pending {
                Some((t, rate)) => {
                    d.set_item("t", *t)?;
                    d.set_item("rate", named_dict(py, rate)?)?;
                }
                None => {
                    d.set_item("t", py.None())?;
                    d.set_item("rate", py.None())?;
                }
            }
            Ok(d)
        }
        each!(&self.law, c => of(py, c))
    }

    fn set_state(&mut self, d: &Bound<'_, PyAny>, what: &str) -> PyResult<()> {
        fn into<C, S>(c: &mut Clocked<C>, d: &Bound<'_, PyAny>, what: &str) -> PyResult<()>
        where
            C: gripcore::control::Controller<State = S>,
            S: Named + gripcore::integrate::State,
        {
            let state = named_from(d, c.sampled.state, what)?;
            let t = match d.get_item("t") {
                Ok(t) if !t.is_none() => Some(time(t.extract::<f64>()?, &format!("{what}['t']"))?),
                _ => None,
            };
            let pending = match (t, d.get_item("rate")) {
                (Some(t), Ok(r)) if !r.is_none() => Some((
                    t,
                    named_from(&r, c.sampled.state, &format!("{what}['rate']"))?,
                )),
                (None, Ok(r)) if !r.is_none() => {
                    return Err(PyValueError::new_err(format!(
                        "{what}['rate'] needs {what}['t'], the time of the update it was taken at"
                    )))
                }
                (Some(_), _) => {
                    return Err(PyValueError::new_err(format!(
                        "{what}['t'] needs {what}['rate'], the state's rate at that update"
                    )))
                }
                _ => None,
            };
            c.sampled.state = state;
            c.pending = pending;
            Ok(())
        }
        if d.cast::<PyDict>().is_err() {
            return Err(PyValueError::new_err(format!(
                "{what} must be a dict of named arrays (as Controller.state gives)"
            )));
        }
        each!(&mut self.law, c => into(c, d, what))
    }
}

fn inputs(
    t: f64,
    q: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    force: &Bound<'_, PyAny>,
    z: Option<&Bound<'_, PyAny>>,
    friction: Option<&Bound<'_, PyAny>>,
) -> PyResult<Inputs> {
    Ok(Inputs {
        t: time(t, "t")?,
        m: Measurement {
            q: vec6(q, "q")?,
            v: vec6(v, "v")?,
            lambda: vec6(force, "force")?,
        },
        z: z.filter(|z| !z.is_none())
            .map(|z| vec6(z, "z"))
            .transpose()?,
        friction: friction
            .filter(|f| !f.is_none())
            .map(|f| vec6(f, "friction"))
            .transpose()?,
    })
}

fn max_gap_of(max_gap: Option<f64>) -> PyResult<f64> {
    match max_gap {
        None => Ok(f64::INFINITY),
        Some(g) if g >= 1.0 => Ok(g),
        Some(g) => Err(PyValueError::new_err(format!(
            "max_gap must be >= 1 (control periods) or None (any gap), got {g}"
        ))),
    }
}

/// A controller's answer: the torque and its parts (`tau = pd + nn + robust + force`) and
/// its estimate of `f(h)`, float64 arrays of 6 (or `(n, 6)` from a `ControllerBatch`).
#[pyclass(module = "gripcore._core", name = "Command", frozen)]
pub struct PyCommand {
    cmds: Vec<CoreCommand>,
    batch: bool,
}

impl PyCommand {
    fn part<'py>(
        &self,
        py: Python<'py>,
        f: fn(&CoreCommand) -> &Vector6,
    ) -> PyResult<Bound<'py, PyAny>> {
        if !self.batch {
            let v = self
                .cmds
                .first()
                .map(f)
                .copied()
                .unwrap_or_else(Vector6::zeros);
            return Ok(PyArray1::from_slice(py, v.as_slice()).into_any());
        }
        let mut data = Vec::with_capacity(self.cmds.len() * gripcore::AXES);
        for c in &self.cmds {
            data.extend_from_slice(f(c).as_slice());
        }
        array(py, data, self.cmds.len(), gripcore::AXES)
    }
}

#[pymethods]
impl PyCommand {
    /// Total torque `tau`, N.
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, |c| &c.tau)
    }
    /// Position loop `-Kv r` (and `-Ki integral(r)` for pid), N.
    #[getter]
    fn pd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, |c| &c.pd)
    }
    /// Model compensation `-f_hat` (critic) or `-f(h)` (exact), N.
    #[getter]
    fn nn<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, |c| &c.nn)
    }
    /// Robust term (3.28), N.
    #[getter]
    fn robust<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, |c| &c.robust)
    }
    /// Force loop, N.
    #[getter]
    fn force<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, |c| &c.force)
    }
    /// The controller's estimate of `f(h)`, N.
    #[getter]
    fn f_hat<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, |c| &c.f_hat)
    }
    fn __repr__(&self) -> String {
        match (self.batch, self.cmds.first()) {
            (false, Some(c)) => format!("Command(tau={:?})", c.tau.as_slice()),
            _ => format!("Command(n={}, batch)", self.cmds.len()),
        }
    }
}

/// Write `tau` into a preallocated float64 array of shape `(6,)` (or `(n, 6)`).
fn write_out(out: &Bound<'_, PyAny>, cmds: &[CoreCommand], batch: bool) -> PyResult<()> {
    let n = cmds.len();
    let wrong = || {
        let shape = if batch {
            format!("({n}, 6)")
        } else {
            "(6,)".into()
        };
        PyValueError::new_err(format!(
            "out must be a writeable, C-contiguous float64 array of shape {shape}"
        ))
    };
    if batch {
        let a = out.cast::<PyArray2<f64>>().map_err(|_| wrong())?;
        let mut w = a.try_readwrite().map_err(|_| wrong())?;
        let s = w.as_slice_mut().map_err(|_| wrong())?;
        if s.len() != n * gripcore::AXES {
            return Err(wrong());
        }
        for (chunk, c) in s.chunks_exact_mut(gripcore::AXES).zip(cmds) {
            chunk.copy_from_slice(c.tau.as_slice());
        }
    } else {
        let a = out.cast::<PyArray1<f64>>().map_err(|_| wrong())?;
        let mut w = a.try_readwrite().map_err(|_| wrong())?;
        let s = w.as_slice_mut().map_err(|_| wrong())?;
        match (s.len() == gripcore::AXES, cmds.first()) {
            (true, Some(c)) => s.copy_from_slice(c.tau.as_slice()),
            _ => return Err(wrong()),
        }
    }
    Ok(())
}

/// Check that `out` can be written, before anything changes.
fn check_out(out: Option<&Bound<'_, PyAny>>, n: usize, batch: bool) -> PyResult<()> {
    let Some(out) = out.filter(|o| !o.is_none()) else {
        return Ok(());
    };
    let fake = vec![
        CoreCommand::from_parts(
            Vector6::zeros(),
            Vector6::zeros(),
            Vector6::zeros(),
            Vector6::zeros(),
            Vector6::zeros()
        );
        n
    ];
    // Probe shape, dtype and writeability without writing: a read-write borrow suffices.
    let ok = if batch {
        out.cast::<PyArray2<f64>>().ok().is_some_and(|a| {
            a.shape() == [n, gripcore::AXES] && a.is_c_contiguous() && a.try_readwrite().is_ok()
        })
    } else {
        out.cast::<PyArray1<f64>>().ok().is_some_and(|a| {
            a.shape() == [gripcore::AXES] && a.is_c_contiguous() && a.try_readwrite().is_ok()
        })
    };
    if ok {
        Ok(())
    } else {
        write_out(out, &fake, batch).and(Err(PyValueError::new_err("out is not writeable")))
    }
}

fn setpoint_dict<'py>(
    py: Python<'py>,
    s: &[Setpoint],
    batch: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    type Part = fn(&Setpoint) -> &Vector6;
    let parts: [(&str, Part); 4] = [
        ("q", |s| &s.desired.q),
        ("v", |s| &s.desired.v),
        ("a", |s| &s.desired.a),
        ("lambda_d", |s| &s.lambda_d),
    ];
    for (name, f) in parts {
        let mut data = Vec::with_capacity(s.len() * gripcore::AXES);
        for x in s {
            data.extend_from_slice(f(x).as_slice());
        }
        if batch {
            d.set_item(name, array(py, data, s.len(), gripcore::AXES)?)?;
        } else {
            d.set_item(name, data.into_pyarray(py))?;
        }
    }
    Ok(d)
}

/// One control tick from Python: the core's `SampledController` with `dt` taken from `t`.
#[pyclass(module = "gripcore._core", name = "Controller")]
pub struct PyController {
    tick: Tick,
    config: Py<PyAny>,
    max_gap: Option<f64>,
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (cfg, max_gap = Some(10.0)))]
    fn new(py: Python<'_>, cfg: &Bound<'_, PyAny>, max_gap: Option<f64>) -> PyResult<Self> {
        let dict = core_dict(py, cfg)?;
        let params = params_of(py, &dict, "")?;
        Ok(PyController {
            tick: Tick::new(&params, max_gap_of(max_gap)?),
            config: dict.unbind(),
            max_gap,
        })
    }

    /// One tick at time `t` from the sensors: integrate the controller's state over the
    /// time since the last update, then return the command to hold until the next.
    #[pyo3(signature = (t, q, v, force, out = None, z = None, friction = None))]
    #[allow(clippy::too_many_arguments)]
    fn update(
        &mut self,
        t: f64,
        q: &Bound<'_, PyAny>,
        v: &Bound<'_, PyAny>,
        force: &Bound<'_, PyAny>,
        out: Option<&Bound<'_, PyAny>>,
        z: Option<&Bound<'_, PyAny>>,
        friction: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyCommand> {
        let x = inputs(t, q, v, force, z, friction)?;
        self.tick.check(&x)?;
        check_out(out, 1, false)?;
        let cmd = self.tick.apply(&x)?;
        let cmds = vec![cmd];
        if let Some(o) = out.filter(|o| !o.is_none()) {
            write_out(o, &cmds, false)?;
        }
        Ok(PyCommand { cmds, batch: false })
    }

    /// Back to the initial state; the next update is a first one (it integrates nothing).
    fn reset(&mut self) {
        self.tick.reset();
    }

    /// The controller's state at the last update as named arrays (critic: `W` (24, 6),
    /// `rho`, `z_hat`; pid: `integral_r`, `integral_force_error`; pd, exact: none), with
    /// `t`, the last update's time, and `rate`, the state's rate there (`None` before the
    /// first update).
    #[getter]
    fn get_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.tick.state(py)
    }

    #[setter]
    fn set_state(&mut self, state: &Bound<'_, PyAny>) -> PyResult<()> {
        let mut next = self.tick;
        next.set_state(state, "state")?;
        self.tick = next;
        Ok(())
    }

    /// The setpoint at `t`: desired `q`, `v`, `a` and `lambda_d`.
    fn setpoint<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Bound<'py, PyDict>> {
        setpoint_dict(py, &[self.tick.setpoint(time(t, "t")?)], false)
    }

    /// The control law: "pd", "pid", "exact" or "critic".
    #[getter]
    fn kind(&self) -> &'static str {
        kind_name(self.tick.kind)
    }

    /// Where the critic's `z` comes from when `update` gets no `z=`.
    #[getter]
    fn z_source(&self) -> &'static str {
        z_source_name(self.tick.z_default())
    }

    /// The nominal control period, s.
    #[getter]
    fn period(&self) -> f64 {
        self.tick.period()
    }

    /// The last update's time (`None` before the first).
    #[getter]
    fn t(&self) -> Option<f64> {
        self.tick.last_t()
    }

    /// The config (the core's dict).
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.config.bind(py).clone()
    }

    /// The largest gap between updates integrated, in control periods (`None`: any).
    #[getter]
    fn max_gap(&self) -> Option<f64> {
        self.max_gap
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.borrow();
        let args = PyTuple::new(
            py,
            [
                this.config.bind(py).clone(),
                this.max_gap.into_pyobject(py)?.into_any(),
            ],
        )?;
        PyTuple::new(
            py,
            [
                slf.get_type().into_any(),
                args.into_any(),
                this.tick.state(py)?.into_any(),
            ],
        )
    }

    fn __setstate__(&mut self, state: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_state(state)
    }

    fn __repr__(&self) -> String {
        let t = self.tick.last_t().map_or("None".into(), |t| format!("{t}"));
        format!(
            "Controller(kind={:?}, period={}, t={t})",
            kind_name(self.tick.kind),
            self.tick.period(),
        )
    }
}

/// Many controllers stepped in one call: inputs and outputs of shape `(n, 6)`.
#[pyclass(module = "gripcore._core", name = "ControllerBatch")]
pub struct PyControllerBatch {
    ticks: Vec<Tick>,
    configs: Vec<Py<PyAny>>,
    max_gap: Option<f64>,
}

impl PyControllerBatch {
    fn times(&self, t: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        let n = self.ticks.len();
        if let Ok(x) = t.extract::<f64>() {
            return Ok(vec![time(x, "t")?; n]);
        }
        let np = t.py().import("numpy")?;
        let wrong =
            || PyValueError::new_err(format!("t must be a number or an array of shape ({n},)"));
        let a = np.call_method1("asarray", (t, "f8")).map_err(|_| wrong())?;
        let a = a.cast::<PyArray1<f64>>().map_err(|_| wrong())?;
        let v: Vec<f64> = a.readonly().as_array().iter().copied().collect();
        if v.len() != n {
            return Err(wrong());
        }
        for (i, x) in v.iter().enumerate() {
            time(*x, &format!("t[{i}]"))?;
        }
        Ok(v)
    }
}

#[pymethods]
impl PyControllerBatch {
    #[new]
    #[pyo3(signature = (cfgs, max_gap = Some(10.0)))]
    fn new(py: Python<'_>, cfgs: &Bound<'_, PyAny>, max_gap: Option<f64>) -> PyResult<Self> {
        let gap = max_gap_of(max_gap)?;
        let (mut ticks, mut configs) = (Vec::new(), Vec::new());
        for (i, c) in cfgs.try_iter()?.enumerate() {
            let c = c?;
            let dict = core_dict(py, &c).map_err(|e| {
                let msg = format!("configs[{i}]: {}", e.value(py));
                if e.is_instance_of::<crate::errors::ConfigError>(py) {
                    crate::errors::ConfigError::new_err(msg)
                } else {
                    e
                }
            })?;
            let params = params_of(py, &dict, &format!("configs[{i}]: "))?;
            ticks.push(Tick::new(&params, gap));
            configs.push(dict.unbind());
        }
        if ticks.is_empty() {
            return Err(PyValueError::new_err(
                "ControllerBatch needs at least one config",
            ));
        }
        Ok(PyControllerBatch {
            ticks,
            configs,
            max_gap,
        })
    }

    fn __len__(&self) -> usize {
        self.ticks.len()
    }

    /// One tick of every controller: `t` a number or `(n,)`; `q`, `v`, `force` (and `z`,
    /// `friction`, `out`) of shape `(n, 6)`. Every input is checked before any
    /// controller changes.
    #[pyo3(signature = (t, q, v, force, out = None, z = None, friction = None))]
    #[allow(clippy::too_many_arguments)]
    fn update(
        &mut self,
        t: &Bound<'_, PyAny>,
        q: &Bound<'_, PyAny>,
        v: &Bound<'_, PyAny>,
        force: &Bound<'_, PyAny>,
        out: Option<&Bound<'_, PyAny>>,
        z: Option<&Bound<'_, PyAny>>,
        friction: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyCommand> {
        let n = self.ticks.len();
        let ts = self.times(t)?;
        let (q, v, f) = (rows(q, "q", n)?, rows(v, "v", n)?, rows(force, "force", n)?);
        let opt = |x: Option<&Bound<'_, PyAny>>, name| {
            x.filter(|x| !x.is_none())
                .map(|x| rows(x, name, n))
                .transpose()
        };
        let (z, fr) = (opt(z, "z")?, opt(friction, "friction")?);
        let mut all = Vec::with_capacity(n);
        for (i, tick) in self.ticks.iter().enumerate() {
            let pick = |rows: &Option<Vec<Vector6>>| rows.as_ref().and_then(|r| r.get(i).copied());
            let x = Inputs {
                t: ts.get(i).copied().unwrap_or(f64::NAN),
                m: Measurement {
                    q: q.get(i).copied().unwrap_or_else(Vector6::zeros),
                    v: v.get(i).copied().unwrap_or_else(Vector6::zeros),
                    lambda: f.get(i).copied().unwrap_or_else(Vector6::zeros),
                },
                z: pick(&z),
                friction: pick(&fr),
            };
            tick.check(&x).map_err(|e| {
                PyValueError::new_err(format!("controller {i}: {}", e.value(t.py())))
            })?;
            all.push(x);
        }
        check_out(out, n, true)?;
        let mut cmds = Vec::with_capacity(n);
        for (tick, x) in self.ticks.iter_mut().zip(&all) {
            cmds.push(tick.apply(x)?);
        }
        if let Some(o) = out.filter(|o| !o.is_none()) {
            write_out(o, &cmds, true)?;
        }
        Ok(PyCommand { cmds, batch: true })
    }

    /// Every controller back to its initial state.
    fn reset(&mut self) {
        for t in &mut self.ticks {
            t.reset();
        }
    }

    /// Every controller's state (a list of `Controller.state` dicts).
    #[getter]
    fn get_state<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.ticks.iter().map(|t| t.state(py)).collect()
    }

    #[setter]
    fn set_state(&mut self, states: &Bound<'_, PyAny>) -> PyResult<()> {
        let items: Vec<Bound<'_, PyAny>> = states.try_iter()?.collect::<PyResult<_>>()?;
        if items.len() != self.ticks.len() {
            return Err(PyValueError::new_err(format!(
                "state must be a list of {} dicts, got {}",
                self.ticks.len(),
                items.len()
            )));
        }
        let mut next = self.ticks.clone();
        for (i, (t, s)) in next.iter_mut().zip(&items).enumerate() {
            t.set_state(s, &format!("state[{i}]"))?;
        }
        self.ticks = next;
        Ok(())
    }

    /// The setpoints at `t`: desired `q`, `v`, `a` and `lambda_d`, each `(n, 6)`.
    fn setpoint<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let ts = self.times(t)?;
        let s: Vec<Setpoint> = self
            .ticks
            .iter()
            .zip(ts)
            .map(|(tick, t)| tick.setpoint(t))
            .collect();
        setpoint_dict(py, &s, true)
    }

    /// The configs (the core's dicts).
    #[getter]
    fn configs<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyAny>> {
        self.configs.iter().map(|c| c.bind(py).clone()).collect()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.borrow();
        let cfgs = pyo3::types::PyList::new(py, this.configs.iter().map(|c| c.bind(py)))?;
        let args = PyTuple::new(
            py,
            [cfgs.into_any(), this.max_gap.into_pyobject(py)?.into_any()],
        )?;
        let state = pyo3::types::PyList::new(py, this.get_state(py)?)?;
        PyTuple::new(
            py,
            [slf.get_type().into_any(), args.into_any(), state.into_any()],
        )
    }

    fn __setstate__(&mut self, state: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_state(state)
    }

    fn __repr__(&self) -> String {
        format!("ControllerBatch(n={})", self.ticks.len())
    }
}
