//! Python dict -> core `Config`: types and enum words are checked here (naming the field);
//! value rules are the core's (`Params::new`). A missing field keeps the core's default.

use gripcore::closed_loop::{Mode, Switches};
use gripcore::control::critic::{Basis, DesignMatrix, ZSource};
use gripcore::control::{ControllerKind, ForceGate};
use gripcore::disturbance::DisturbanceKind;
use gripcore::friction::FrictionSign;
use gripcore::params::{Config, FrictionModel};
use gripcore::plant::MassFormula;
use gripcore::reference::ReferenceKind;
use gripcore::Vector6;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::ConfigError;

fn type_error(path: &str, rule: &str, value: &Bound<'_, PyAny>) -> PyErr {
    let shown = value
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".into());
    ConfigError::new_err(format!("{path} {rule}, got {shown}"))
}

/// One section of the config dict, with its name for error messages.
pub struct Section<'py> {
    name: &'static str,
    dict: Option<Bound<'py, PyDict>>,
}

impl<'py> Section<'py> {
    pub fn of(cfg: &Bound<'py, PyDict>, name: &'static str) -> PyResult<Self> {
        let dict = match cfg.get_item(name)? {
            None => None,
            Some(v) if v.is_none() => None,
            Some(v) => match v.cast::<PyDict>() {
                Ok(d) => Some(d.clone()),
                Err(_) => return Err(type_error(name, "must be a table (dict)", &v)),
            },
        };
        Ok(Section { name, dict })
    }

    fn get(&self, field: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        match &self.dict {
            None => Ok(None),
            Some(d) => Ok(d.get_item(field)?.filter(|v| !v.is_none())),
        }
    }

    fn path(&self, field: &str) -> String {
        format!("{}.{}", self.name, field)
    }

    fn number(&self, field: &str, v: &Bound<'py, PyAny>) -> PyResult<f64> {
        if v.is_instance_of::<PyString>() || v.is_instance_of::<pyo3::types::PyBool>() {
            return Err(type_error(&self.path(field), "must be a number", v));
        }
        v.extract::<f64>()
            .map_err(|_| type_error(&self.path(field), "must be a number", v))
    }

    /// A scalar float field.
    pub fn f64(&self, field: &str, into: &mut f64) -> PyResult<()> {
        if let Some(v) = self.get(field)? {
            *into = self.number(field, &v)?;
        }
        Ok(())
    }

    /// A non-negative integer field.
    pub fn uint<T: TryFrom<u64>>(&self, field: &str, into: &mut T) -> PyResult<()> {
        if let Some(v) = self.get(field)? {
            let rule = "must be a non-negative integer";
            if v.is_instance_of::<pyo3::types::PyBool>() {
                return Err(type_error(&self.path(field), rule, &v));
            }
            let n: u64 = v
                .extract()
                .map_err(|_| type_error(&self.path(field), rule, &v))?;
            *into =
                T::try_from(n).map_err(|_| type_error(&self.path(field), "is too large", &v))?;
        }
        Ok(())
    }

    /// A per-axis field: a number (same on all six axes) or a sequence of six numbers.
    pub fn vec6(&self, field: &str, into: &mut Vector6) -> PyResult<()> {
        let Some(v) = self.get(field)? else {
            return Ok(());
        };
        let rule = "must be a number or a list of 6 numbers";
        if let Ok(x) = self.number(field, &v) {
            *into = Vector6::repeat(x);
            return Ok(());
        }
        if v.is_instance_of::<PyString>() {
            return Err(type_error(&self.path(field), rule, &v));
        }
        let items: Vec<Bound<'py, PyAny>> = v
            .try_iter()
            .map_err(|_| type_error(&self.path(field), rule, &v))?
            .collect::<PyResult<_>>()?;
        if items.len() != gripcore::AXES {
            return Err(type_error(&self.path(field), rule, &v));
        }
        for (i, (slot, item)) in into.iter_mut().zip(items.iter()).enumerate() {
            *slot = self.number(&format!("{field}[{i}]"), item)?;
        }
        Ok(())
    }

    /// `controller.B`: a 6 x 24 nested sequence (None keeps the default).
    pub fn design_matrix(&self, field: &str, into: &mut DesignMatrix) -> PyResult<()> {
        let Some(v) = self.get(field)? else {
            return Ok(());
        };
        let rule = "must be a 6 x 24 matrix (6 rows of 24 numbers)";
        let rows: Vec<Bound<'py, PyAny>> = match v.try_iter() {
            Ok(it) if !v.is_instance_of::<PyString>() => it.collect::<PyResult<_>>()?,
            _ => return Err(type_error(&self.path(field), rule, &v)),
        };
        if rows.len() != 6 {
            return Err(type_error(&self.path(field), rule, &v));
        }
        for (i, row) in rows.iter().enumerate() {
            let cols: Vec<Bound<'py, PyAny>> = match row.try_iter() {
                Ok(it) if !row.is_instance_of::<PyString>() => it.collect::<PyResult<_>>()?,
                _ => return Err(type_error(&self.path(field), rule, &v)),
            };
            if cols.len() != 24 {
                return Err(type_error(
                    &self.path(&format!("{field}[{i}]")),
                    "must have 24 numbers",
                    row,
                ));
            }
            for (j, c) in cols.iter().enumerate() {
                if let Some(slot) = into.get_mut((i, j)) {
                    *slot = self.number(&format!("{field}[{i}][{j}]"), c)?;
                }
            }
        }
        Ok(())
    }

    /// An enumerated word.
    pub fn word<T: Copy>(&self, field: &str, words: &[(&str, T)], into: &mut T) -> PyResult<()> {
        let Some(v) = self.get(field)? else {
            return Ok(());
        };
        let choices = words
            .iter()
            .map(|(w, _)| format!("\"{w}\""))
            .collect::<Vec<_>>()
            .join(" | ");
        let rule = format!("must be one of {choices}");
        let s: String = v
            .extract()
            .map_err(|_| type_error(&self.path(field), &rule, &v))?;
        match words.iter().find(|(w, _)| *w == s) {
            Some((_, t)) => {
                *into = *t;
                Ok(())
            }
            None => Err(type_error(&self.path(field), &rule, &v)),
        }
    }
}

/// Build a core `Config` from the nested dict of `gripcore.Config.to_core()`.
pub fn config_from_dict(cfg: &Bound<'_, PyAny>) -> PyResult<Config> {
    let cfg = cfg
        .cast::<PyDict>()
        .map_err(|_| type_error("config", "must be a dict of sections", cfg))?;
    let mut c = Config::default();

    let s = Section::of(cfg, "gripper")?;
    s.vec6("J_G", &mut c.gripper.J_G)?;
    s.vec6("m", &mut c.gripper.m)?;
    s.vec6("gamma", &mut c.gripper.gamma)?;
    s.word(
        "mass_formula",
        &[
            ("reflected", MassFormula::Reflected),
            ("as-printed", MassFormula::AsPrinted),
        ],
        &mut c.gripper.mass_formula,
    )?;

    let s = Section::of(cfg, "friction")?;
    s.word(
        "model",
        &[
            ("lugre", FrictionModel::Lugre),
            ("none", FrictionModel::None),
        ],
        &mut c.friction.model,
    )?;
    for (name, slot) in [
        ("sigma0", &mut c.friction.sigma0),
        ("sigma1", &mut c.friction.sigma1),
        ("fv", &mut c.friction.fv),
        ("fc", &mut c.friction.fc),
        ("fs", &mut c.friction.fs),
        ("vs", &mut c.friction.vs),
    ] {
        s.vec6(name, slot)?;
    }
    s.word(
        "sign",
        &[
            ("standard", FrictionSign::Standard),
            ("as-printed", FrictionSign::AsPrinted),
        ],
        &mut c.friction.sign,
    )?;

    let s = Section::of(cfg, "contact")?;
    s.vec6("ks", &mut c.contact.ks)?;
    s.vec6("points", &mut c.contact.points)?;
    c.reference.end = c.contact.points;

    let s = Section::of(cfg, "reference")?;
    s.word(
        "kind",
        &[
            ("line", ReferenceKind::Line),
            ("min_jerk", ReferenceKind::MinJerk),
        ],
        &mut c.reference.kind,
    )?;
    s.vec6("start", &mut c.reference.start)?;
    s.vec6("end", &mut c.reference.end)?;
    s.f64("duration", &mut c.reference.duration)?;

    let s = Section::of(cfg, "force")?;
    s.vec6("desired", &mut c.force.desired)?;
    s.word(
        "gate",
        &[
            ("contact", ForceGate::Contact),
            ("always", ForceGate::Always),
            ("off", ForceGate::Off),
        ],
        &mut c.force.gate,
    )?;

    let s = Section::of(cfg, "controller")?;
    let k = &mut c.controller;
    s.word(
        "kind",
        &[
            ("critic", ControllerKind::Critic),
            ("pd", ControllerKind::Pd),
            ("pid", ControllerKind::Pid),
            ("exact", ControllerKind::Exact),
        ],
        &mut k.kind,
    )?;
    for (name, slot) in [
        ("Kv", &mut k.Kv),
        ("Lambda", &mut k.Lambda),
        ("Kf", &mut k.Kf),
        ("Ki", &mut k.Ki),
        ("Kfi", &mut k.Kfi),
        ("P", &mut k.P),
        ("K", &mut k.K),
    ] {
        s.vec6(name, slot)?;
    }
    s.f64("Gamma", &mut k.Gamma)?;
    s.f64("eps", &mut k.eps)?;
    s.f64("kappa", &mut k.kappa)?;
    s.design_matrix("B", &mut k.B)?;
    s.word(
        "basis",
        &[
            ("identity", Basis::Identity),
            ("tanh", Basis::Tanh),
            ("sigmoid", Basis::Sigmoid),
        ],
        &mut k.basis,
    )?;
    s.word(
        "z_source",
        &[
            ("true", ZSource::True),
            ("observer", ZSource::Observer),
            ("zero", ZSource::Zero),
        ],
        &mut k.z_source,
    )?;

    // The observer's nominal friction defaults to the plant's.
    let o = &mut c.observer;
    (o.sigma0, o.fc, o.fs, o.vs) = (
        c.friction.sigma0,
        c.friction.fc,
        c.friction.fs,
        c.friction.vs,
    );
    let s = Section::of(cfg, "observer")?;
    for (name, slot) in [
        ("sigma0", &mut o.sigma0),
        ("fc", &mut o.fc),
        ("fs", &mut o.fs),
        ("vs", &mut o.vs),
    ] {
        s.vec6(name, slot)?;
    }

    let s = Section::of(cfg, "disturbance")?;
    s.word(
        "kind",
        &[
            ("none", DisturbanceKind::None),
            ("constant", DisturbanceKind::Constant),
            ("sine", DisturbanceKind::Sine),
            ("noise", DisturbanceKind::Noise),
        ],
        &mut c.disturbance.kind,
    )?;
    s.vec6("amplitude", &mut c.disturbance.amplitude)?;
    s.vec6("frequency", &mut c.disturbance.frequency)?;

    let s = Section::of(cfg, "noise")?;
    s.vec6("position", &mut c.noise.position)?;
    s.vec6("velocity", &mut c.noise.velocity)?;
    s.vec6("force", &mut c.noise.force)?;

    let s = Section::of(cfg, "sim")?;
    s.f64("t_end", &mut c.sim.t_end)?;
    s.f64("dt", &mut c.sim.dt)?;
    s.word(
        "mode",
        &[("continuous", Mode::Continuous), ("sampled", Mode::Sampled)],
        &mut c.sim.mode,
    )?;
    s.f64("control_rate", &mut c.sim.control_rate)?;
    s.uint("substeps", &mut c.sim.substeps)?;
    s.uint("log_every", &mut c.sim.log_every)?;
    s.uint("seed", &mut c.sim.seed)?;
    s.word(
        "switches",
        &[("locate", Switches::Locate), ("ignore", Switches::Ignore)],
        &mut c.sim.switches,
    )?;
    Ok(c)
}
