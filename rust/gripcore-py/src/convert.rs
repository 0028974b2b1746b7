//! Python dict -> core `Config`, driven by the core's schema: every key is looked up in
//! it, every value read by its field's kind. Nothing here knows a field by name. All
//! violations are collected (unknown sections, keys and words with "did you mean",
//! wrong types), and the core's rules are checked too.

use gripcore::config::schema::{FieldMut, Section};
use gripcore::config::SECTIONS;
use gripcore::control::critic::{DesignMatrix, INPUTS};
use gripcore::error::Index;
use gripcore::{Config, Params, Vector6};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString};

use crate::errors::{closest, from_core, hint, Violation};

/// Reads one field's value into its slot, recording what is wrong.
struct Reader<'a> {
    path: String,
    errors: &'a mut Vec<Violation>,
}

impl Reader<'_> {
    fn fail(&mut self, index: Option<Index>, value: &Bound<'_, PyAny>, rule: &str) {
        self.errors
            .push(Violation::new(&self.path, index, value, rule));
    }

    fn number(&mut self, index: Option<Index>, v: &Bound<'_, PyAny>) -> Option<f64> {
        let x = if v.is_instance_of::<PyString>() || v.is_instance_of::<PyBool>() {
            None
        } else {
            v.extract::<f64>().ok()
        };
        if x.is_none() {
            self.fail(index, v, "must be a number");
        }
        x
    }

    fn integer(&mut self, v: &Bound<'_, PyAny>) -> Option<u64> {
        let rule = "must be a non-negative integer";
        if v.is_instance_of::<PyBool>() || v.is_instance_of::<PyString>() {
            self.fail(None, v, rule);
            return None;
        }
        // An integral float (10.0) is the integer it spells.
        let n = v.extract::<u64>().ok().or_else(|| {
            v.extract::<f64>()
                .ok()
                // 2^64 itself is out of range (u64::MAX rounds up to it as a float).
                .filter(|x| x.fract() == 0.0 && *x >= 0.0 && *x < 18_446_744_073_709_551_616.0)
                .map(|x| x as u64)
        });
        if n.is_none() {
            let rule = match v.extract::<i128>() {
                Ok(i) if i > 0 => "is too large",
                _ => rule,
            };
            self.fail(None, v, rule);
        }
        n
    }

    /// The items of a sequence (not a string, a number or a mapping).
    fn items<'py>(
        &mut self,
        v: &Bound<'py, PyAny>,
        len: usize,
        rule: &str,
    ) -> Option<Vec<Bound<'py, PyAny>>> {
        self.items_at(None, v, len, rule)
    }

    /// The items of a sequence at `index` of its field.
    fn items_at<'py>(
        &mut self,
        index: Option<Index>,
        v: &Bound<'py, PyAny>,
        len: usize,
        rule: &str,
    ) -> Option<Vec<Bound<'py, PyAny>>> {
        let items = if v.is_instance_of::<PyString>() || v.is_instance_of::<PyDict>() {
            None
        } else {
            v.try_iter()
                .ok()
                .and_then(|it| it.collect::<PyResult<Vec<_>>>().ok())
        };
        match items {
            Some(items) if items.len() == len => Some(items),
            _ => {
                self.fail(index, v, rule);
                None
            }
        }
    }

    fn axes(&mut self, v: &Bound<'_, PyAny>) -> Option<Vector6> {
        if !(v.is_instance_of::<PyString>() || v.is_instance_of::<PyBool>()) {
            if let Ok(x) = v.extract::<f64>() {
                return Some(Vector6::repeat(x));
            }
        }
        let items = self.items(v, gripcore::AXES, "must be a number or a list of 6 numbers")?;
        let mut out = Vector6::zeros();
        let mut ok = true;
        for (i, (slot, item)) in out.iter_mut().zip(&items).enumerate() {
            match self.number(Some(Index::Axis(i)), item) {
                Some(x) => *slot = x,
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    fn matrix(&mut self, v: &Bound<'_, PyAny>) -> Option<DesignMatrix> {
        let (rows_n, cols_n) = (gripcore::AXES, INPUTS);
        let rule = "must be a 6 x 24 matrix (6 rows of 24 numbers)";
        let rows = self.items(v, rows_n, rule)?;
        let mut out = DesignMatrix::zeros();
        let mut ok = true;
        for (i, row) in rows.iter().enumerate() {
            let row_rule = "must be a row of 24 numbers";
            let Some(cols) = self.items_at(Some(Index::Axis(i)), row, cols_n, row_rule) else {
                ok = false;
                continue;
            };
            for (j, c) in cols.iter().enumerate() {
                match (
                    self.number(Some(Index::Entry(i, j)), c),
                    out.get_mut((i, j)),
                ) {
                    (Some(x), Some(slot)) => *slot = x,
                    _ => ok = false,
                }
            }
        }
        ok.then_some(out)
    }

    /// Read `v` into `slot` by the slot's kind; the slot keeps its value on error. Only an
    /// optional field takes None (its derived default).
    fn read(&mut self, slot: FieldMut<'_>, v: &Bound<'_, PyAny>) {
        if v.is_none() {
            match slot {
                FieldMut::OptionalAxis(x) => *x = None,
                _ => self.fail(None, v, "must be given (only an optional field takes None)"),
            }
            return;
        }
        match slot {
            FieldMut::Float(x) => {
                if let Some(n) = self.number(None, v) {
                    *x = n;
                }
            }
            FieldMut::Axis(x) => {
                if let Some(a) = self.axes(v) {
                    *x = a;
                }
            }
            FieldMut::OptionalAxis(x) => {
                if let Some(a) = self.axes(v) {
                    *x = Some(a);
                }
            }
            FieldMut::U32(x) => match self.integer(v).map(u32::try_from) {
                Some(Ok(n)) => *x = n,
                Some(Err(_)) => self.fail(None, v, "is too large"),
                None => {}
            },
            FieldMut::U64(x) => {
                if let Some(n) = self.integer(v) {
                    *x = n;
                }
            }
            FieldMut::Matrix(x) => {
                if let Some(m) = self.matrix(v) {
                    *x = m;
                }
            }
            FieldMut::Word(x) => {
                let words = x.words();
                let word = v.extract::<String>().ok();
                if !word.as_deref().is_some_and(|w| x.set(w)) {
                    let choices: Vec<String> = words.iter().map(|w| format!("\"{w}\"")).collect();
                    let hint = hint(word.and_then(|w| closest(&w, words.iter().copied())));
                    let rule = format!("must be one of {}", choices.join(" | "));
                    self.fail(None, v, &rule);
                    if let Some(last) = self.errors.last_mut() {
                        last.message += &hint;
                    }
                }
            }
        }
    }
}

fn key_of(k: &Bound<'_, PyAny>) -> String {
    k.extract::<String>()
        .unwrap_or_else(|_| k.repr().map(|r| r.to_string()).unwrap_or_default())
}

/// One `[section]` table into its section of `c`.
fn read_section(
    c: &mut Config,
    name: &str,
    table: &Bound<'_, PyDict>,
    errors: &mut Vec<Violation>,
) {
    let others: Vec<(&'static str, &'static str)> = c
        .sections()
        .iter()
        .flat_map(|s| s.fields().iter().map(|f| (f.name, f.path)))
        .collect();
    let Some(section) = c.section_mut(name) else {
        return;
    };
    for (k, v) in table.iter() {
        let key = key_of(&k);
        match section.get_mut(&key) {
            Some(slot) => Reader {
                path: format!("{name}.{key}"),
                errors,
            }
            .read(slot, &v),
            None => errors.push(unknown_key(section, name, &key, &others)),
        }
    }
}

fn unknown_key(
    section: &dyn Section,
    name: &str,
    key: &str,
    others: &[(&'static str, &'static str)],
) -> Violation {
    let path = format!("{name}.{key}");
    let here: Vec<&str> = section.fields().iter().map(|f| f.name).collect();
    // The same name but for case here, else the right field in the wrong section, else
    // the closest spelling here.
    let local = |f: &str| format!("{name}.{f}");
    let lower = key.to_lowercase();
    let suggestion = here
        .iter()
        .find(|f| f.to_lowercase() == lower)
        .map(|f| local(f))
        .or_else(|| {
            others
                .iter()
                .find(|(n, _)| *n == key)
                .map(|(_, p)| p.to_string())
        })
        .or_else(|| closest(key, here.iter().copied()).map(local));
    let hint = match suggestion {
        Some(_) => hint(suggestion),
        None => format!("; [{name}] has: {}", here.join(", ")),
    };
    Violation::bare(
        &path,
        "is not a field",
        format!("unknown key '{path}' in config{hint}"),
    )
}

/// The configuration a nested dict describes (missing sections and fields keep their
/// defaults; a field given wrongly keeps its default too), and every violation of the
/// dict's shape found on the way.
fn config_from_dict(cfg: &Bound<'_, PyAny>) -> (Config, Vec<Violation>) {
    let mut c = Config::default();
    let mut errors = Vec::new();
    let Ok(dict) = cfg.cast::<PyDict>() else {
        errors.push(Violation::new(
            "config",
            None,
            cfg,
            "must be a dict of sections",
        ));
        return (c, errors);
    };
    for (k, v) in dict.iter() {
        let name = key_of(&k);
        if !SECTIONS.contains(&name.as_str()) {
            let hint = hint(closest(&name, SECTIONS));
            let message = format!("unknown section '{name}' in config{hint}");
            errors.push(Violation::bare(&name, "is not a section", message));
        } else if let Ok(table) = v.cast::<PyDict>() {
            read_section(&mut c, &name, table, &mut errors);
        } else {
            errors.push(Violation::new(
                &name,
                None,
                &v,
                "must be a table (dict) of fields",
            ));
        }
    }
    (c, errors)
}

/// A config, converted (not yet validated): a nested dict, or a `gripcore.Config` (any
/// object with a `to_core()` method), whose sections are read as they are stored (a
/// `None` of a derived field is the core's "derive it", as `to_core` spells it out), and
/// that falls back to `to_core()` if they are not plainly readable.
pub fn config_from(cfg: &Bound<'_, PyAny>, memo: &mut Memo) -> PyResult<(Config, Vec<Violation>)> {
    if let Ok(dict) = cfg.cast::<PyDict>() {
        return Ok(read_dict(dict, memo));
    }
    let py = cfg.py();
    let to_core = pyo3::intern!(py, "to_core");
    if !cfg.hasattr(to_core)? {
        return Ok(config_from_dict(cfg));
    }
    if let Some(c) = fast::config_object(cfg, memo) {
        return Ok((c, Vec::new()));
    }
    Ok(config_from_dict(&cfg.call_method0(to_core)?))
}

pub use fast::Memo;

/// A dict read by the fast path when every key and value is plain, else by the path that
/// reports every violation (in the dict's order).
fn read_dict(dict: &Bound<'_, PyDict>, memo: &mut Memo) -> (Config, Vec<Violation>) {
    match fast::config_dict(dict, memo) {
        Some(c) => (c, Vec::new()),
        None => config_from_dict(dict.as_any()),
    }
}

/// Converted parameters: the run's parameters, or every violation (of the dict's shape
/// first, then of the core's rules).
pub fn params_from_config(
    py: Python<'_>,
    c: &Config,
    mut errors: Vec<Violation>,
) -> PyResult<Result<Params, Vec<Violation>>> {
    match c.validate() {
        Ok(p) if errors.is_empty() => Ok(Ok(p)),
        Ok(_) => Ok(Err(errors)),
        Err(core) => {
            from_core(py, &core, &mut errors)?;
            Ok(Err(errors))
        }
    }
}

/// A dict, converted and validated by the core: the run's parameters, or every violation
/// (of the dict's shape first, then of the core's rules).
pub fn params_from_dict(
    py: Python<'_>,
    cfg: &Bound<'_, PyAny>,
) -> PyResult<Result<Params, Vec<Violation>>> {
    let (c, errors) = match cfg.cast::<PyDict>() {
        Ok(dict) => read_dict(dict, &mut Memo::default()),
        Err(_) => config_from_dict(cfg),
    };
    params_from_config(py, &c, errors)
}

/// The fast path: the schema's fields looked up by interned name (no key is converted to
/// Rust, no path formatted, no error built), each value read only if it is plainly of its
/// kind (a float, an int, a list or tuple of them, a str word). `None` as soon as anything
/// is not: the caller then reads the dict again on the reporting path, so the errors are
/// exactly that path's. When it succeeds, the config is the one that path reads.
mod fast {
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
            if let Some((_, from)) = known.filter(|(seen, _)| seen.as_ptr() == section_obj.as_ptr())
            {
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
}
