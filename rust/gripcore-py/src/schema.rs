//! The core's schema for Python: every field with its kind, shape, default, unit, rule,
//! description and words, and the defaults as a nested dict.

use gripcore::config::schema::{Field, FieldRef, Kind, Rule};
use gripcore::config::words::UnknownWord;
use gripcore::config::DERIVED;
use gripcore::Config;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// A field's value as Python sees it: a float (an axis value the same on every axis), a
/// list of 6, an int, a word, a 6 x 24 list of lists, or None.
pub fn value<'py>(py: Python<'py>, r: FieldRef<'_>) -> PyResult<Bound<'py, PyAny>> {
    let axes = |v: &gripcore::Vector6| -> PyResult<Bound<'py, PyAny>> {
        match v.iter().all(|&x| x == v[0]) {
            true => Ok(v[0].into_pyobject(py)?.into_any()),
            false => Ok(PyList::new(py, v.iter())?.into_any()),
        }
    };
    match r {
        FieldRef::Float(x) => Ok(x.into_pyobject(py)?.into_any()),
        FieldRef::Axis(v) | FieldRef::OptionalAxis(Some(v)) => axes(v),
        FieldRef::OptionalAxis(None) => Ok(py.None().into_bound(py)),
        FieldRef::Int(n) => Ok(n.into_pyobject(py)?.into_any()),
        FieldRef::Word(w) => Ok(w.into_pyobject(py)?.into_any()),
        FieldRef::Matrix(b) => {
            let rows: PyResult<Vec<_>> = b
                .row_iter()
                .map(|row| PyList::new(py, row.iter()))
                .collect();
            Ok(PyList::new(py, rows?)?.into_any())
        }
    }
}

fn kind_name(kind: Kind) -> (&'static str, Vec<usize>, bool) {
    match kind {
        Kind::Float => ("float", vec![], false),
        Kind::Axis => ("axis", vec![gripcore::AXES], false),
        Kind::OptionalAxis => ("axis", vec![gripcore::AXES], true),
        Kind::Int => ("int", vec![], false),
        Kind::Word(_) => ("word", vec![], false),
        Kind::Matrix => ("matrix", vec![gripcore::AXES, 24], false),
    }
}

/// The rule as it follows the field's name: for words, the words; for integers, their
/// range.
fn rule_text(f: &Field) -> String {
    match (f.kind, f.rule) {
        (Kind::Word(words), _) => UnknownWord { words }.to_string(),
        (Kind::Int, Rule::Finite) => "must be a non-negative integer".into(),
        (_, rule) => rule.text().into(),
    }
}

/// Every field of the schema, in TOML order.
#[pyfunction]
pub fn schema(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let defaults = Config::default();
    let out = PyList::empty(py);
    for section in defaults.sections() {
        for f in section.fields() {
            let d = PyDict::new(py);
            let (kind, shape, optional) = kind_name(f.kind);
            d.set_item("section", section.name())?;
            d.set_item("name", f.name)?;
            d.set_item("path", f.path)?;
            d.set_item("kind", kind)?;
            d.set_item("shape", shape)?;
            d.set_item("optional", optional)?;
            let default = section.get(f.name).map(|r| value(py, r)).transpose()?;
            d.set_item("default", default)?;
            let derived = DERIVED
                .iter()
                .find(|(p, _)| *p == f.path)
                .map(|(_, from)| *from);
            d.set_item("derived", derived)?;
            d.set_item("unit", f.unit)?;
            d.set_item("description", f.description)?;
            d.set_item("rule", rule_text(f))?;
            let words = match f.kind {
                Kind::Word(w) => Some(w.to_vec()),
                _ => None,
            };
            d.set_item("words", words)?;
            out.append(d)?;
        }
    }
    Ok(out)
}

/// The defaults, as a nested dict of sections.
#[pyfunction]
pub fn default_config(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let defaults = Config::default();
    let out = PyDict::new(py);
    for section in defaults.sections() {
        let d = PyDict::new(py);
        for f in section.fields() {
            let v = section.get(f.name).map(|r| value(py, r)).transpose()?;
            d.set_item(f.name, v)?;
        }
        out.set_item(section.name(), d)?;
    }
    Ok(out)
}

/// Every metric's name, unit, shape and description, in the order a run reports them.
#[pyfunction]
pub fn metrics_schema(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let out = PyList::empty(py);
    for m in gripcore::sim::metric_schema::METRICS.iter() {
        let d = PyDict::new(py);
        d.set_item("name", m.name)?;
        d.set_item("unit", m.unit)?;
        d.set_item("per_axis", m.per_axis)?;
        d.set_item("nn_only", m.nn_only)?;
        d.set_item("description", m.description)?;
        out.append(d)?;
    }
    Ok(out)
}
