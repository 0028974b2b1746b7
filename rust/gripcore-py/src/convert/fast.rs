//! The fast path: the schema's fields looked up by interned name (no key is converted to
//! Rust, no path formatted, no error built), each value read only if it is plainly of its
//! kind (a float, an int, a list or tuple of them, a str word). `None` as soon as anything
//! is not: the caller then reads the dict again on the reporting path, so the errors are
//! exactly that path's. When it succeeds, the config is the one that path reads.

use gripcore::config::schema::FieldMut;
use gripcore::config::SECTIONS;
use gripcore::control::critic::{DesignMatrix, INPUTS};
use gripcore::{Config, Vector6};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// Each section's name and its fields' names, interned once.
type Names = Vec<(Py<PyString>, Vec<Py<PyString>>)>;

/// A row of the design matrix.
type Row = [f64; INPUTS];

/// What a batch has read, by the identity of the Python objects: a Config's sections
/// are immutable, and the configs `replace` makes share every section (and every row
/// of `B`) they do not change, so each distinct one is read once. The memo holds the
/// objects it has read, so none of them can be freed and its address reused by
/// another while it is kept.
#[derive(Default)]
pub struct Memo {
    sections: Vec<Option<(Py<PyAny>, Config)>>,
    rows: [Option<(Py<PyAny>, Row)>; gripcore::AXES],
}

fn names(py: Python<'_>) -> &Names {
    static NAMES: PyOnceLock<Names> = PyOnceLock::new();
    NAMES.get_or_init(py, || {
        Config::default()
            .sections()
            .iter()
            .map(|s| {
                let fields = s.fields().iter();
                (
                    PyString::intern(py, s.name()).unbind(),
                    fields
                        .map(|f| PyString::intern(py, f.name).unbind())
                        .collect(),
                )
            })
            .collect()
    })
}

/// A plain number: a float (or subclass), or an int that is not a bool.
fn number(v: &Bound<'_, PyAny>) -> Option<f64> {
    if let Ok(f) = v.cast::<PyFloat>() {
        return Some(f.value());
    }
    if v.is_exact_instance_of::<PyInt>() {
        return v.extract::<f64>().ok();
    }
    None
}

/// The items of a list or tuple of exactly `len` items, into `out`.
fn each(
    v: &Bound<'_, PyAny>,
    len: usize,
    mut out: impl FnMut(usize, &Bound<'_, PyAny>) -> bool,
) -> bool {
    if let Ok(l) = v.cast::<PyList>() {
        l.len() == len && l.iter().enumerate().all(|(i, x)| out(i, &x))
    } else if let Ok(t) = v.cast::<PyTuple>() {
        t.len() == len && t.iter().enumerate().all(|(i, x)| out(i, &x))
    } else {
        false
    }
}

fn axes(v: &Bound<'_, PyAny>) -> Option<Vector6> {
    if let Some(x) = number(v) {
        return Some(Vector6::repeat(x));
    }
    let mut out = Vector6::zeros();
    each(v, gripcore::AXES, |i, x| {
        match (number(x), out.get_mut(i)) {
            (Some(x), Some(slot)) => {
                *slot = x;
                true
            }
            _ => false,
        }
    })
    .then_some(out)
}

/// One row of `B`: from the memo if it is the same tuple (immutable, unlike a list)
/// as the last row `i` read.
fn row(v: &Bound<'_, PyAny>, i: usize, memo: &mut Memo) -> Option<Row> {
    // A list is never looked up nor kept.
    let tuple = v.is_exact_instance_of::<PyTuple>();
    let known = memo.rows.get(i).and_then(|m| m.as_ref());
    if let Some((_, r)) = known.filter(|(seen, _)| tuple && seen.as_ptr() == v.as_ptr()) {
        return Some(*r);
    }
    let mut out = [0.0; INPUTS];
    let ok = each(v, INPUTS, |j, x| match (number(x), out.get_mut(j)) {
        (Some(x), Some(slot)) => {
            *slot = x;
            true
        }
        _ => false,
    });
    if let (true, true, Some(slot)) = (ok, tuple, memo.rows.get_mut(i)) {
        *slot = Some((v.clone().unbind(), out));
    }
    ok.then_some(out)
}

fn matrix(v: &Bound<'_, PyAny>, memo: &mut Memo) -> Option<DesignMatrix> {
    let mut out = DesignMatrix::zeros();
    each(v, gripcore::AXES, |i, r| match row(r, i, memo) {
        Some(r) => {
            for (j, x) in r.iter().enumerate() {
                if let Some(slot) = out.get_mut((i, j)) {
                    *slot = *x;
                }
            }
            true
        }
        None => false,
    })
    .then_some(out)
}

fn integer(v: &Bound<'_, PyAny>) -> Option<u64> {
    if v.is_exact_instance_of::<PyInt>() {
        v.extract::<u64>().ok()
    } else {
        None
    }
}

/// `v` into `slot`, or false (the slot may then hold anything: the caller starts over).
fn read(slot: FieldMut<'_>, v: &Bound<'_, PyAny>, memo: &mut Memo) -> bool {
    if v.is_none() {
        return match slot {
            FieldMut::OptionalAxis(x) => {
                *x = None;
                true
            }
            _ => false,
        };
    }
    match slot {
        FieldMut::Float(x) => number(v).map(|n| *x = n).is_some(),
        FieldMut::Axis(x) => axes(v).map(|a| *x = a).is_some(),
        FieldMut::OptionalAxis(x) => axes(v).map(|a| *x = Some(a)).is_some(),
        FieldMut::U32(x) => integer(v)
            .and_then(|n| u32::try_from(n).ok())
            .map(|n| *x = n)
            .is_some(),
        FieldMut::U64(x) => integer(v).map(|n| *x = n).is_some(),
        FieldMut::Matrix(x) => matrix(v, memo).map(|m| *x = m).is_some(),
        FieldMut::Word(x) => v
            .cast::<PyString>()
            .ok()
            .and_then(|s| s.to_cow().ok().map(|w| x.set(&w)))
            .unwrap_or(false),
    }
}

/// Every field of `table` into `c`'s section `index`; false if a key is not a field
/// of it or a value is not plain.
fn section(
    c: &mut Config,
    index: usize,
    fields: &[Py<PyString>],
    table: &Bound<'_, PyDict>,
    memo: &mut Memo,
) -> bool {
    let Some(section) = c.sections_mut().into_iter().nth(index) else {
        return false;
    };
    let mut found = 0;
    for (field, name) in section.fields().iter().zip(fields) {
        match table.get_item(name.bind(table.py())) {
            Ok(Some(v)) => {
                found += 1;
                let read_ok = section
                    .get_mut(field.name)
                    .is_some_and(|slot| read(slot, &v, memo));
                if !read_ok {
                    return false;
                }
            }
            Ok(None) => {}
            Err(_) => return false,
        }
    }
    found == table.len()
}

/// A nested dict of sections, if every part of it is plain.
pub fn config_dict(dict: &Bound<'_, PyDict>, memo: &mut Memo) -> Option<Config> {
    let py = dict.py();
    let mut c = Config::default();
    let mut found = 0;
    for (index, (name, fields)) in names(py).iter().enumerate() {
        let Ok(table) = dict.get_item(name.bind(py)) else {
            return None;
        };
        let Some(table) = table else { continue };
        found += 1;
        if !section(&mut c, index, fields, table.cast::<PyDict>().ok()?, memo) {
            return None;
        }
    }
    (found == dict.len()).then_some(c)
}

/// Section `index` of `from` into `to`; false for an index with no section.
fn copy_section(to: &mut Config, from: &Config, index: usize) -> bool {
    match SECTIONS.get(index).copied() {
        Some("gripper") => to.gripper = from.gripper,
        Some("friction") => to.friction = from.friction,
        Some("contact") => to.contact = from.contact,
        Some("reference") => to.reference = from.reference,
        Some("force") => to.force = from.force,
        Some("controller") => to.controller = from.controller,
        Some("observer") => to.observer = from.observer,
        Some("disturbance") => to.disturbance = from.disturbance,
        Some("noise") => to.noise = from.noise,
        Some("sim") => to.sim = from.sim,
        Some("object") => to.object = from.object,
        _ => return false,
    }
    true
}

/// A `gripcore.Config`, read from its sections' attribute dicts (a frozen dataclass
/// instance holds exactly its fields), if they are plain; a section object read
/// before in this batch is copied from the memo.
pub fn config_object(cfg: &Bound<'_, PyAny>, memo: &mut Memo) -> Option<Config> {
    let py = cfg.py();
    let dict_name = pyo3::intern!(py, "__dict__");
    let mut c = Config::default();
    let names = names(py);
    memo.sections.resize_with(names.len(), || None);
    for (index, (name, fields)) in names.iter().enumerate() {
        let section_obj = cfg.getattr(name.bind(py)).ok()?;
        let known = memo.sections.get(index).and_then(|m| m.as_ref());
        if let Some((_, from)) = known.filter(|(seen, _)| seen.as_ptr() == section_obj.as_ptr()) {
            if copy_section(&mut c, from, index) {
                continue;
            }
        }
        let table = section_obj.getattr(dict_name).ok()?;
        if !section(&mut c, index, fields, table.cast::<PyDict>().ok()?, memo) {
            return None;
        }
        if let Some(slot) = memo.sections.get_mut(index) {
            *slot = Some((section_obj.unbind(), c));
        }
    }
    Some(c)
}
