//! A sampled controller for a C firmware loop: built once from a validated configuration,
//! then every tick `gripcore_controller_update` with the measurements returns the torque
//! to hold until the next tick (the core's `SampledController::update`: forward Euler at
//! the control period, no allocation). The critic takes `z` from its LuGre observer.

use crate::config::{params_of, write_message, GripcoreConfig};
use crate::{guard, slot, GripcoreStatus};
use core::ffi::c_char;
use gripcore::control::critic::Critic;
use gripcore::control::pd::Pd;
use gripcore::control::pid::Pid;
use gripcore::control::sampled::SampledController;
use gripcore::control::{Command, ControllerKind, Measurement, Setpoint};
use gripcore::sim::reference::Reference;
use gripcore::Vector6;

/// Axes: `x1, y1, x2, y2, x3, y3`.
pub const GRIPCORE_AXES: usize = 6;
const _: () = assert!(GRIPCORE_AXES == gripcore::AXES);

/// The sensors at one tick, per axis `x1, y1, x2, y2, x3, y3`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GripcoreMeasurement {
    /// Position `q`, m.
    pub q: [f64; GRIPCORE_AXES],
    /// Velocity `v`, m/s.
    pub v: [f64; GRIPCORE_AXES],
    /// Contact force `lambda`, N.
    pub lambda: [f64; GRIPCORE_AXES],
}

/// A tick's command: the torque to apply and its parts (`tau = pd + nn + robust + force`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GripcoreCommand {
    /// Torque `tau`, N.
    pub tau: [f64; GRIPCORE_AXES],
    /// Position loop `-Kv r` (and `-Ki integral(r)` for pid).
    pub pd: [f64; GRIPCORE_AXES],
    /// NN compensation `-f_hat` (critic; zero otherwise).
    pub nn: [f64; GRIPCORE_AXES],
    /// Robust term `v` (3.28) (critic; zero otherwise).
    pub robust: [f64; GRIPCORE_AXES],
    /// Force loop `lambda_d + Kf lambda_e`, gated by contact.
    pub force: [f64; GRIPCORE_AXES],
}

/// Words of [`GripcoreController`]'s storage (8 KiB; the critic needs about 3 KiB).
pub const GRIPCORE_CONTROLLER_WORDS: usize = 1024;

/// A controller in caller memory: declare one (static, or on the stack) and build it with
/// [`gripcore_controller_init`]; its content is private.
#[repr(C)]
pub struct GripcoreController {
    /// Private.
    pub opaque: [u64; GRIPCORE_CONTROLLER_WORDS],
}

#[derive(Clone, Copy)]
#[allow(clippy::large_enum_variant)]
enum Law {
    Pd(SampledController<Pd>),
    Pid(SampledController<Pid>),
    Critic(SampledController<Critic>),
}

#[derive(Clone, Copy)]
struct Controller {
    law: Law,
    reference: Reference,
    lambda_d: Vector6,
    period: f64,
    ticks: u64,
}

const _: () = assert!(slot::fits::<Controller>(GRIPCORE_CONTROLLER_WORDS));

impl Controller {
    fn update(&mut self, t: f64, m: &Measurement) -> Command {
        let s = Setpoint {
            desired: self.reference.at(t),
            lambda_d: self.lambda_d,
        };
        match &mut self.law {
            Law::Pd(c) => c.update(m, &s),
            Law::Pid(c) => c.update(m, &s),
            Law::Critic(c) => c.update(m, &s),
        }
    }

    fn reset(&mut self) {
        match &mut self.law {
            Law::Pd(c) => c.reset(),
            Law::Pid(c) => c.reset(),
            Law::Critic(c) => c.reset(),
        }
    }
}

fn all_finite(xs: &[[f64; GRIPCORE_AXES]]) -> bool {
    xs.iter().flatten().all(|x| x.is_finite())
}

/// Builds the controller `cfg` names into `out`, at its initial state. Fails (and leaves
/// `out` uninitialised) on a broken rule, with the message in `message` (see
/// `gripcore_config_validate`), and with `GRIPCORE_STATUS_UNSUPPORTED` for `exact`.
///
/// # Safety
/// `out` is null or points to a writable `GripcoreController`; `cfg` and `message` as in
/// `gripcore_config_validate`.
#[no_mangle]
pub unsafe extern "C" fn gripcore_controller_init(
    out: *mut GripcoreController,
    cfg: *const GripcoreConfig,
    message: *mut c_char,
    len: usize,
) -> GripcoreStatus {
    guard(|| {
        if out.is_null() {
            return GripcoreStatus::NullPointer;
        }
        let storage = out.cast::<u64>();
        // SAFETY: non-null storage of the right size (the caller's contract).
        unsafe { slot::clear(storage) };
        let p = match unsafe { params_of(cfg, message, len) } {
            Ok(p) => p,
            Err(s) => return s,
        };
        let period = p.sim().period;
        let c = p.controller();
        let law = match c.kind {
            ControllerKind::Pd => Law::Pd(SampledController::new(c.pd(), period)),
            ControllerKind::Pid => Law::Pid(SampledController::new(c.pid(), period)),
            ControllerKind::Critic => {
                Law::Critic(SampledController::new(c.critic().embedded(), period))
            }
            ControllerKind::Exact => {
                let why = "controller.kind exact needs the plant's true friction and z, which no sensor measures";
                unsafe { write_message(message, len, format_args!("{why}")) };
                return GripcoreStatus::Unsupported;
            }
        };
        let value = Controller {
            law,
            reference: *p.reference(),
            lambda_d: *p.lambda_d(),
            period,
            ticks: p.sim().steps,
        };
        // SAFETY: as above; `fits` is checked at compile time.
        unsafe { slot::put(storage, value) };
        GripcoreStatus::Ok
    })
}

/// As [`gripcore_controller_init`], into a controller allocated here: `*out` is the new
/// handle (free it with [`gripcore_controller_free`]), or null on an error.
///
/// # Safety
/// `out` is null or points to a writable pointer; `cfg` and `message` as above.
#[no_mangle]
pub unsafe extern "C" fn gripcore_controller_new(
    out: *mut *mut GripcoreController,
    cfg: *const GripcoreConfig,
    message: *mut c_char,
    len: usize,
) -> GripcoreStatus {
    guard(|| {
        if out.is_null() {
            return GripcoreStatus::NullPointer;
        }
        let mut boxed = Box::new(GripcoreController {
            opaque: [0; GRIPCORE_CONTROLLER_WORDS],
        });
        let status = unsafe { gripcore_controller_init(&mut *boxed, cfg, message, len) };
        let handle = match status {
            GripcoreStatus::Ok => Box::into_raw(boxed),
            _ => core::ptr::null_mut(),
        };
        // SAFETY: non-null and writable (the caller's contract).
        unsafe { out.write(handle) };
        status
    })
}

/// Frees a controller of [`gripcore_controller_new`] (null: nothing).
///
/// # Safety
/// `c` is null or a handle of `gripcore_controller_new` not yet freed.
#[no_mangle]
pub unsafe extern "C" fn gripcore_controller_free(c: *mut GripcoreController) -> GripcoreStatus {
    guard(|| {
        if !c.is_null() {
            // SAFETY: a handle of `gripcore_controller_new` (the caller's contract).
            unsafe {
                slot::clear(c.cast());
                drop(Box::from_raw(c));
            }
        }
        GripcoreStatus::Ok
    })
}

/// One tick at time `t` (s, for the desired path): the command to hold for the next
/// period from the measurement `m`, into `out`; the controller's state advances one
/// period. A non-finite `t` or measurement is refused (`_INVALID_ARGUMENT`, nothing
/// changes); a non-finite command is written but returns `_NOT_FINITE`.
///
/// # Safety
/// `c` points to an initialised controller, `m` to a measurement, `out` to a writable
/// command (any of them null: `_NULL_POINTER`).
#[no_mangle]
pub unsafe extern "C" fn gripcore_controller_update(
    c: *mut GripcoreController,
    t: f64,
    m: *const GripcoreMeasurement,
    out: *mut GripcoreCommand,
) -> GripcoreStatus {
    guard(|| {
        // SAFETY: null or valid pointers (the caller's contract).
        let (Some(m), false) = (unsafe { m.as_ref() }, out.is_null()) else {
            return GripcoreStatus::NullPointer;
        };
        let ctl = match unsafe { slot::get::<Controller>(c.cast()) } {
            Ok(x) => x,
            Err(s) => return s,
        };
        if !t.is_finite() || !all_finite(&[m.q, m.v, m.lambda]) {
            return GripcoreStatus::InvalidArgument;
        }
        let meas = Measurement {
            q: Vector6::from(m.q),
            v: Vector6::from(m.v),
            lambda: Vector6::from(m.lambda),
        };
        let cmd = ctl.update(t, &meas);
        let o = GripcoreCommand {
            tau: cmd.tau.into(),
            pd: cmd.pd.into(),
            nn: cmd.nn.into(),
            robust: cmd.robust.into(),
            force: cmd.force.into(),
        };
        // SAFETY: non-null and writable (the caller's contract).
        unsafe { out.write(o) };
        if all_finite(&[o.tau, o.pd, o.nn, o.robust, o.force]) {
            GripcoreStatus::Ok
        } else {
            GripcoreStatus::NotFinite
        }
    })
}

/// The control period (s) and the number of ticks in the configuration's `t_end`; either
/// pointer may be null.
///
/// # Safety
/// `c` points to an initialised controller; `period` and `ticks` are null or writable.
#[no_mangle]
pub unsafe extern "C" fn gripcore_controller_timing(
    c: *mut GripcoreController,
    period: *mut f64,
    ticks: *mut u64,
) -> GripcoreStatus {
    guard(|| {
        let ctl = match unsafe { slot::get::<Controller>(c.cast()) } {
            Ok(x) => x,
            Err(s) => return s,
        };
        // SAFETY: null or writable (the caller's contract).
        unsafe {
            if let Some(p) = period.as_mut() {
                *p = ctl.period;
            }
            if let Some(k) = ticks.as_mut() {
                *k = ctl.ticks;
            }
        }
        GripcoreStatus::Ok
    })
}

/// Back to the initial state (the NN weights, integrals and observer as built).
///
/// # Safety
/// `c` points to an initialised controller (null: `_NULL_POINTER`).
#[no_mangle]
pub unsafe extern "C" fn gripcore_controller_reset(c: *mut GripcoreController) -> GripcoreStatus {
    guard(|| match unsafe { slot::get::<Controller>(c.cast()) } {
        Ok(ctl) => {
            ctl.reset();
            GripcoreStatus::Ok
        }
        Err(s) => s,
    })
}
