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
mod fast;
