//! `Command`, a controller's answer, and the `out=` and setpoint outputs.

use gripcore::control::{Command as CoreCommand, Setpoint};
use gripcore::Vector6;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::tick::array;

/// A controller's answer: the torque and its parts (`tau = pd + nn + robust + force`) and
/// its estimate of `f(h)`, float64 arrays of 6 (or `(n, 6)` from a `ControllerBatch`).
#[pyclass(module = "gripcore._core", name = "Command", frozen)]
pub struct PyCommand {
    pub(crate) cmds: Vec<CoreCommand>,
    pub(crate) batch: bool,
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
pub(crate) fn write_out(out: &Bound<'_, PyAny>, cmds: &[CoreCommand], batch: bool) -> PyResult<()> {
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
pub(crate) fn check_out(out: Option<&Bound<'_, PyAny>>, n: usize, batch: bool) -> PyResult<()> {
    let Some(out) = out.filter(|o| !o.is_none()) else {
        return Ok(());
    };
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
        // The same error as a failed write, without writing anything.
        let shape = if batch {
            format!("({n}, 6)")
        } else {
            "(6,)".into()
        };
        Err(PyValueError::new_err(format!(
            "out must be a writeable, C-contiguous float64 array of shape {shape}"
        )))
    }
}

pub(crate) fn setpoint_dict<'py>(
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
