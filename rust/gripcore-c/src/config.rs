//! The essential fields of a configuration as a C struct, filled from the core's defaults
//! (the schema of `gripcore::config`); every other field keeps its default. Validation is
//! the core's `Config::validate`, run once, before the loop.

use crate::{guard, GripcoreStatus};
use core::ffi::c_char;
use core::fmt::Write;
use gripcore::control::critic::{Basis, Squash};
use gripcore::control::ControllerKind;
use gripcore::sim::Mode;
use gripcore::{Config, Params};

/// `controller.kind`: the hybrid PD / proportional force baseline.
pub const GRIPCORE_KIND_PD: u32 = 0;
/// `controller.kind`: PID / PI force.
pub const GRIPCORE_KIND_PID: u32 = 1;
/// `controller.kind`: the exact-model oracle (needs the plant's truth: not for firmware).
pub const GRIPCORE_KIND_EXACT: u32 = 2;
/// `controller.kind`: the adaptive critic NN controller (z from its LuGre observer).
pub const GRIPCORE_KIND_CRITIC: u32 = 3;
/// `controller.basis`: `phi(h) = h`.
pub const GRIPCORE_BASIS_IDENTITY: u32 = 0;
/// `controller.basis`: `phi(h) = tanh(h)`.
pub const GRIPCORE_BASIS_TANH: u32 = 1;
/// `controller.basis`: `phi(h) = 1 / (1 + exp(-h))`.
pub const GRIPCORE_BASIS_SIGMOID: u32 = 2;
/// `controller.squash`: the logistic as printed.
pub const GRIPCORE_SQUASH_LOGISTIC: u32 = 0;
/// `controller.squash`: the logistic less 1/2.
pub const GRIPCORE_SQUASH_CENTERED: u32 = 1;
/// `controller.squash`: `tanh`.
pub const GRIPCORE_SQUASH_TANH: u32 = 2;

/// The fields a firmware loop sets; the rest of the configuration is the core's default.
/// Fill it with [`gripcore_config_default`], then change what differs.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripcoreConfig {
    /// `controller.kind`: a `GRIPCORE_KIND_*`.
    pub kind: u32,
    /// `controller.basis` (critic): a `GRIPCORE_BASIS_*`.
    pub basis: u32,
    /// `controller.squash` (critic): a `GRIPCORE_SQUASH_*`.
    pub squash: u32,
    /// `sim.substeps`: RK4 steps of the simulated plant per control period.
    pub substeps: u32,
    /// `sim.control_rate`, Hz.
    pub control_rate: f64,
    /// `sim.t_end`: the run's length, s (the number of ticks of a test loop).
    pub t_end: f64,
    /// `reference.duration`: the time the desired path takes to reach its end, s.
    pub reference_duration: f64,
}

fn kind_code(k: ControllerKind) -> u32 {
    match k {
        ControllerKind::Pd => GRIPCORE_KIND_PD,
        ControllerKind::Pid => GRIPCORE_KIND_PID,
        ControllerKind::Exact => GRIPCORE_KIND_EXACT,
        ControllerKind::Critic => GRIPCORE_KIND_CRITIC,
    }
}

fn basis_code(b: Basis) -> u32 {
    match b {
        Basis::Identity => GRIPCORE_BASIS_IDENTITY,
        Basis::Tanh => GRIPCORE_BASIS_TANH,
        Basis::Sigmoid => GRIPCORE_BASIS_SIGMOID,
    }
}

fn squash_code(s: Squash) -> u32 {
    match s {
        Squash::Logistic => GRIPCORE_SQUASH_LOGISTIC,
        Squash::Centered => GRIPCORE_SQUASH_CENTERED,
        Squash::Tanh => GRIPCORE_SQUASH_TANH,
    }
}

impl GripcoreConfig {
    /// The core's defaults.
    pub fn from_core(c: &Config) -> Self {
        GripcoreConfig {
            kind: kind_code(c.controller.kind),
            basis: basis_code(c.controller.basis),
            squash: squash_code(c.controller.squash),
            substeps: c.sim.substeps,
            control_rate: c.sim.control_rate,
            t_end: c.sim.t_end,
            reference_duration: c.reference.duration,
        }
    }

    /// The core's configuration: the defaults with these fields, in `sampled` mode. An
    /// unknown enum value is an error naming the field.
    pub fn to_core(&self) -> Result<Config, &'static str> {
        let mut c = Config::default();
        c.controller.kind = match self.kind {
            GRIPCORE_KIND_PD => ControllerKind::Pd,
            GRIPCORE_KIND_PID => ControllerKind::Pid,
            GRIPCORE_KIND_EXACT => ControllerKind::Exact,
            GRIPCORE_KIND_CRITIC => ControllerKind::Critic,
            _ => return Err("kind must be one of GRIPCORE_KIND_PD, _PID, _EXACT, _CRITIC"),
        };
        c.controller.basis = match self.basis {
            GRIPCORE_BASIS_IDENTITY => Basis::Identity,
            GRIPCORE_BASIS_TANH => Basis::Tanh,
            GRIPCORE_BASIS_SIGMOID => Basis::Sigmoid,
            _ => return Err("basis must be one of GRIPCORE_BASIS_IDENTITY, _TANH, _SIGMOID"),
        };
        c.controller.squash = match self.squash {
            GRIPCORE_SQUASH_LOGISTIC => Squash::Logistic,
            GRIPCORE_SQUASH_CENTERED => Squash::Centered,
            GRIPCORE_SQUASH_TANH => Squash::Tanh,
            _ => return Err("squash must be one of GRIPCORE_SQUASH_LOGISTIC, _CENTERED, _TANH"),
        };
        c.sim.mode = Mode::Sampled;
        c.sim.substeps = self.substeps;
        c.sim.control_rate = self.control_rate;
        c.sim.t_end = self.t_end;
        c.reference.duration = self.reference_duration;
        Ok(c)
    }
}

/// Writes `text` into C's buffer, cut to fit and always NUL-terminated.
struct Message<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl Write for Message<'_> {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        for &b in s.as_bytes() {
            // Keep the last byte for the NUL.
            if self.len + 1 < self.buf.len() {
                if let Some(slot) = self.buf.get_mut(self.len) {
                    *slot = b;
                }
                self.len += 1;
            }
        }
        if let Some(end) = self.buf.get_mut(self.len) {
            *end = 0;
        }
        Ok(())
    }
}

/// Writes a message into `(message, len)` when the buffer is given (null or 0: ignored).
///
/// # Safety
/// `message` is null or points to `len` writable bytes.
pub(crate) unsafe fn write_message(message: *mut c_char, len: usize, args: core::fmt::Arguments) {
    if message.is_null() || len == 0 {
        return;
    }
    // SAFETY: the caller's contract: `len` writable bytes.
    let buf = unsafe { core::slice::from_raw_parts_mut(message.cast::<u8>(), len) };
    let mut m = Message { buf, len: 0 };
    let _ = m.write_str("");
    let _ = m.write_fmt(args);
}

/// The validated parameters of `cfg`, or the status with the broken rule written out.
///
/// # Safety
/// `cfg` is null or points to a `GripcoreConfig`; `message` as [`write_message`].
pub(crate) unsafe fn params_of(
    cfg: *const GripcoreConfig,
    message: *mut c_char,
    len: usize,
) -> Result<Params, GripcoreStatus> {
    // SAFETY: null or a valid config (the caller's contract).
    let Some(cfg) = (unsafe { cfg.as_ref() }) else {
        unsafe { write_message(message, len, format_args!("cfg is null")) };
        return Err(GripcoreStatus::NullPointer);
    };
    let core = match cfg.to_core() {
        Ok(c) => c,
        Err(rule) => {
            unsafe { write_message(message, len, format_args!("{rule}")) };
            return Err(GripcoreStatus::InvalidArgument);
        }
    };
    core.validate().map_err(|e| {
        unsafe { write_message(message, len, format_args!("{e}")) };
        GripcoreStatus::InvalidConfig
    })
}

/// Fills `out` with the core's defaults (controller, basis, squash, rates, durations).
///
/// # Safety
/// `out` is null or points to a writable `GripcoreConfig`.
#[no_mangle]
pub unsafe extern "C" fn gripcore_config_default(out: *mut GripcoreConfig) -> GripcoreStatus {
    guard(|| {
        if out.is_null() {
            return GripcoreStatus::NullPointer;
        }
        // SAFETY: non-null and writable (the caller's contract).
        unsafe { out.write(GripcoreConfig::from_core(&Config::default())) };
        GripcoreStatus::Ok
    })
}

/// Checks every rule of the configuration `cfg` (the core's defaults with its fields). On
/// a broken rule returns `GRIPCORE_STATUS_INVALID_CONFIG` (an unknown enum value:
/// `_INVALID_ARGUMENT`) and writes the field, the rule and the value into `message`
/// (`len` bytes, NUL-terminated, cut to fit; null: no message).
///
/// # Safety
/// `cfg` is null or points to a `GripcoreConfig`; `message` is null or has `len` bytes.
#[no_mangle]
pub unsafe extern "C" fn gripcore_config_validate(
    cfg: *const GripcoreConfig,
    message: *mut c_char,
    len: usize,
) -> GripcoreStatus {
    guard(|| match unsafe { params_of(cfg, message, len) } {
        Ok(_) => {
            unsafe { write_message(message, len, format_args!("")) };
            GripcoreStatus::Ok
        }
        Err(s) => s,
    })
}
