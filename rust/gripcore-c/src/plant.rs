//! The core's simulated gripper for testing a C loop without the hardware: (3.6) with the
//! held torque, by `sim.substeps` RK4 steps per call, no disturbance, no sensor noise.

use crate::config::{params_of, GripcoreConfig};
use crate::controller::{GripcoreMeasurement, GRIPCORE_AXES};
use crate::{guard, slot, GripcoreStatus};
use core::ffi::c_char;
use gripcore::plant::{Plant, Simulated};
use gripcore::Vector6;

/// Words of [`GripcorePlant`]'s storage (2 KiB).
pub const GRIPCORE_PLANT_WORDS: usize = 256;

/// A simulated gripper in caller memory: declare one and build it with
/// [`gripcore_plant_init`]; its content is private.
#[repr(C)]
pub struct GripcorePlant {
    /// Private.
    pub opaque: [u64; GRIPCORE_PLANT_WORDS],
}

const _: () = assert!(slot::fits::<Simulated>(GRIPCORE_PLANT_WORDS));

/// Builds the gripper of `cfg` into `out`, at rest at the desired path's start.
///
/// # Safety
/// `out` is null or points to a writable `GripcorePlant`; `cfg` and `message` as in
/// `gripcore_config_validate`.
#[no_mangle]
pub unsafe extern "C" fn gripcore_plant_init(
    out: *mut GripcorePlant,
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
        match unsafe { params_of(cfg, message, len) } {
            Ok(p) => {
                let plant = Simulated::at_rest(*p.plant(), p.reference().start, p.sim().substeps);
                unsafe { slot::put(storage, plant) };
                GripcoreStatus::Ok
            }
            Err(s) => s,
        }
    })
}

/// The sensors: position, velocity and contact force, into `out`.
///
/// # Safety
/// `p` points to an initialised plant, `out` to a writable measurement.
#[no_mangle]
pub unsafe extern "C" fn gripcore_plant_read(
    p: *mut GripcorePlant,
    out: *mut GripcoreMeasurement,
) -> GripcoreStatus {
    guard(|| {
        if out.is_null() {
            return GripcoreStatus::NullPointer;
        }
        match unsafe { slot::get::<Simulated>(p.cast()) } {
            Ok(plant) => {
                let r = plant.read();
                let m = GripcoreMeasurement {
                    q: r.q.into(),
                    v: r.v.into(),
                    lambda: r.lambda.into(),
                };
                // SAFETY: non-null and writable (the caller's contract).
                unsafe { out.write(m) };
                GripcoreStatus::Ok
            }
            Err(s) => s,
        }
    })
}

/// Advances the gripper `dt` seconds holding the torque `tau` (6 values, N). A
/// non-finite torque or a `dt` not finite and positive is refused, changing nothing.
///
/// # Safety
/// `p` points to an initialised plant, `tau` to 6 readable doubles.
#[no_mangle]
pub unsafe extern "C" fn gripcore_plant_step(
    p: *mut GripcorePlant,
    tau: *const f64,
    dt: f64,
) -> GripcoreStatus {
    guard(|| {
        if tau.is_null() {
            return GripcoreStatus::NullPointer;
        }
        let plant = match unsafe { slot::get::<Simulated>(p.cast()) } {
            Ok(x) => x,
            Err(s) => return s,
        };
        // SAFETY: 6 readable doubles (the caller's contract).
        let tau =
            Vector6::from_column_slice(unsafe { core::slice::from_raw_parts(tau, GRIPCORE_AXES) });
        if !(dt.is_finite() && dt > 0.0 && tau.iter().all(|x| x.is_finite())) {
            return GripcoreStatus::InvalidArgument;
        }
        plant.step(&tau, dt);
        GripcoreStatus::Ok
    })
}
