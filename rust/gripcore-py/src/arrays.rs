//! Per-tick inputs from Python: arrays (or lists) of six finite numbers, or `(n, 6)` rows,
//! checked before anything changes; a `ValueError` names the argument.

use gripcore::Vector6;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

fn shape_of(obj: &Bound<'_, PyAny>) -> String {
    match obj.cast::<PyUntypedArray>() {
        Ok(a) => {
            let dims: Vec<String> = a.shape().iter().map(|d| d.to_string()).collect();
            match dims.len() {
                1 => format!("({},)", dims.join("")),
                _ => format!("({})", dims.join(", ")),
            }
        }
        Err(_) => match obj.len() {
            Ok(n) => format!("a sequence of {n}"),
            Err(_) => format!(
                "a {}",
                obj.get_type().name().map_or("?".into(), |n| n.to_string())
            ),
        },
    }
}

/// The first non-finite entry, as a `ValueError` naming `name[i]`.
fn finite(values: &[f64], name: &str, row: Option<usize>) -> PyResult<()> {
    match values.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => {
            let at = match row {
                Some(r) => format!("{name}[{r}, {i}]"),
                None => format!("{name}[{i}]"),
            };
            Err(PyValueError::new_err(format!(
                "{at} is {}: {name} must be finite",
                values.get(i).copied().unwrap_or(f64::NAN)
            )))
        }
    }
}

/// Six finite numbers from an array of shape `(6,)` or a sequence of 6.
pub fn vec6(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector6> {
    let out = vec6_any(obj, name)?;
    finite(out.as_slice(), name, None)?;
    Ok(out)
}

/// Six numbers, finite or not (what a plant reports: non-finite is a divergence).
pub fn vec6_any(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector6> {
    let mut out = Vector6::zeros();
    let wrong = || {
        PyValueError::new_err(format!(
            "{name} must be an array of shape (6,) (one value per axis x1, y1, x2, y2, x3, y3), got {}",
            shape_of(obj)
        ))
    };
    if let Ok(a) = obj.cast::<PyArray1<f64>>() {
        let r = a.readonly();
        let v = r.as_array();
        if v.len() != gripcore::AXES {
            return Err(wrong());
        }
        for (o, x) in out.iter_mut().zip(v.iter()) {
            *o = *x;
        }
    } else if obj.cast::<PyUntypedArray>().is_ok() {
        let converted = obj.call_method1("astype", ("f8",)).map_err(|_| wrong())?;
        let a = converted.cast::<PyArray1<f64>>().map_err(|_| wrong())?;
        let r = a.readonly();
        let v = r.as_array();
        if v.len() != gripcore::AXES {
            return Err(wrong());
        }
        for (o, x) in out.iter_mut().zip(v.iter()) {
            *o = *x;
        }
    } else {
        let v: Vec<f64> = obj.extract().map_err(|_| wrong())?;
        if v.len() != gripcore::AXES {
            return Err(wrong());
        }
        for (o, x) in out.iter_mut().zip(v.iter()) {
            *o = *x;
        }
    }
    Ok(out)
}

/// `n` rows of six finite numbers from an array of shape `(n, 6)` (or anything numpy
/// reads as one).
pub fn rows(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<Vector6>> {
    let wrong = || {
        PyValueError::new_err(format!(
            "{name} must be an array of shape ({n}, 6) (a row per controller), got {}",
            shape_of(obj)
        ))
    };
    let converted;
    let a = match obj.cast::<PyArray2<f64>>() {
        Ok(a) => a,
        Err(_) => {
            let np = obj.py().import("numpy")?;
            converted = np
                .call_method1("asarray", (obj, "f8"))
                .map_err(|_| wrong())?;
            converted.cast::<PyArray2<f64>>().map_err(|_| wrong())?
        }
    };
    let r = a.readonly();
    let v = r.as_array();
    if v.shape() != [n, gripcore::AXES] {
        return Err(wrong());
    }
    let mut out = Vec::with_capacity(n);
    for (i, row) in v.rows().into_iter().enumerate() {
        let mut x = Vector6::zeros();
        for (o, y) in x.iter_mut().zip(row.iter()) {
            *o = *y;
        }
        finite(x.as_slice(), name, Some(i))?;
        out.push(x);
    }
    Ok(out)
}

/// A finite time.
pub fn time(t: f64, name: &str) -> PyResult<f64> {
    if t.is_finite() {
        Ok(t)
    } else {
        Err(PyValueError::new_err(format!(
            "{name} must be finite, got {t}"
        )))
    }
}
