//! # gripcore
//!
//! The simulation and control core of gripcore: a three-finger gripper (six axes,
//! ordered `x1, y1, x2, y2, x3, y3`) with LuGre friction and a contact/force sensor, driven
//! by the hybrid position/force controllers of Jagannathan and Galan, *Adaptive Critic
//! Neural Network-Based Object Grasping Control Using a Three-Finger Gripper*.
//!
//! Equation numbers in the documentation are the paper's. Where gripcore departs from the
//! printed paper (the errata E1-E8 of the design document) a switch keeps the printed
//! variant runnable.
//!
//! The crate is `no_std` unless its `std` feature is on (the default). Every type in a
//! control step has a fixed size; a step never allocates and cannot fail once its
//! parameters have been validated by [`params::Params::new`].
//!
//! ```
//! use gripcore::control::ControllerKind;
//! use gripcore::params::{Config, Params};
//! use gripcore::closed_loop::ClosedLoop;
//! use gripcore::control::pd::Pd;
//!
//! let mut cfg = Config::default();
//! cfg.controller.kind = ControllerKind::Pd;
//! cfg.sim.t_end = 1.0;
//! let params = Params::new(cfg).unwrap();
//! let mut sim = ClosedLoop::new(&params, Pd::new(&params));
//! let mut sink = gripcore::log::NullSink;
//! let outcome = sim.run(&mut sink, || true);
//! assert!(outcome.divergence.is_none());
//! assert!(outcome.metrics.max_tracking_error < 0.05);
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod closed_loop;
pub mod contact;
pub mod control;
pub mod disturbance;
pub mod error;
pub mod friction;
pub mod integrate;
pub mod log;
pub mod metrics;
pub mod params;
pub mod plant;
pub mod reference;
pub mod warnings;

/// A per-axis quantity: one value for each of the six axes `x1, y1, x2, y2, x3, y3`.
pub type Vector6 = nalgebra::SVector<f64, 6>;

/// A per-axis quantity in the scalar `T` (the controllers run in `f32` or `f64`).
pub type Vec6<T> = nalgebra::SVector<T, 6>;

/// The scalar a controller computes in: `f64` (the simulator) or `f32` (small firmware).
pub trait Real: nalgebra::RealField + Copy {
    /// From an `f64` (rounded for `f32`).
    fn of(x: f64) -> Self;
    /// To an `f64` (exact).
    fn to_f64(self) -> f64;
}

impl Real for f64 {
    #[inline]
    fn of(x: f64) -> Self {
        x
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
}

impl Real for f32 {
    #[inline]
    fn of(x: f64) -> Self {
        x as f32
    }
    #[inline]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
}

/// A per-axis `f64` vector in another scalar.
#[inline]
pub fn cast6<T: Real>(v: &Vector6) -> Vec6<T> {
    v.map(T::of)
}

/// Number of axes: three fingers, each moving in its x-y plane.
pub const AXES: usize = 6;

/// The axes' names, in state order.
pub const AXIS_NAMES: [&str; AXES] = ["x1", "y1", "x2", "y2", "x3", "y3"];

pub use closed_loop::ClosedLoop;
pub use error::{ConfigError, Divergence};
pub use params::{Config, Params};
