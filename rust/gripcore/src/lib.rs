//! # gripcore
//!
//! The simulation and control core of gripcore: a three-finger gripper (six axes,
//! ordered `x1, y1, x2, y2, x3, y3`) with LuGre friction and a contact/force sensor, driven
//! by the hybrid position/force controllers of Jagannathan and Galan, *Adaptive Critic
//! Neural Network-Based Object Grasping Control Using a Three-Finger Gripper*.
//!
//! Equation numbers in the documentation are the paper's. Where gripcore departs from the
//! printed paper (the errata, `docs/design.md` section 3) a switch keeps the printed variant
//! runnable.
//!
//! ## Layout: the block diagram (Fig. 2 of the paper)
//!
//! - [`config`]: the one schema (every field's name, default, unit, rule, description;
//!   every enum's words) and [`Config::validate`], which checks every rule once and gives
//!   each block its own parameters.
//! - [`plant`]: mass (3.7a), LuGre friction, contact, the six-axis gripper, and the
//!   [`plant::Plant`] trait any plant implements.
//! - [`control`]: the [`control::Controller`] trait and its signals; the position loop,
//!   the force loop, the critic (NN, critic signal, robust term) and its observer; the laws
//!   pd, pid, exact and critic, built and dispatched by [`control::ControllerParams`]; the
//!   fixed-rate wrapper firmware calls.
//! - [`sim`]: reference, disturbance and noise, the closed loop with its public
//!   [`sim::ClosedLoop::step`], switch location, [`sim::run()`], metrics, log, warnings.
//! - [`error`], [`integrate`] (RK4), [`dot`] (dot products in nalgebra's order that
//!   vectorise) and [`math`] (the project's own `exp`) at the root.
//!
//! Dependencies point down the list only: no block reaches back into the configuration.
//!
//! ## Simulating
//!
//! ```
//! use gripcore::control::ControllerKind;
//! use gripcore::sim::ClosedLoop;
//! use gripcore::Config;
//!
//! let mut cfg = Config::default();
//! cfg.controller.kind = ControllerKind::Pd;
//! cfg.sim.t_end = 1.0;
//! let params = cfg.validate().unwrap();
//! let mut sim = ClosedLoop::new(&params, params.controller().pd());
//! let mut sink = gripcore::sim::log::NullSink;
//! let outcome = sim.run(&mut sink, || true);
//! assert!(outcome.divergence.is_none());
//! assert!(outcome.metrics.max_tracking_error < 0.05);
//!
//! // Or any controller the config names, stepped by hand: `run` is a loop over `step`.
//! cfg.controller.kind = ControllerKind::Critic;
//! let params = cfg.validate().unwrap();
//! let mut sim = ClosedLoop::new(&params, params.controller().critic());
//! while let gripcore::sim::Step::Advanced(sample) = sim.step() {
//!     assert!(sample.command.tau.iter().all(|x| x.is_finite()));
//! }
//! assert_eq!(sim.taken, params.sim().steps);
//! ```
//!
//! ## Embedding gripcore
//!
//! Depend on the crate with `default-features = false`: it is then `no_std` (nalgebra
//! fixed-size types, `libm` for the elementary functions) and has no heap at all; the
//! `std` feature only adds the heap-backed [`sim::log::Log`]. Validate the parameters
//! once with [`Config::validate`]; build the controller once from its own block's
//! parameters ([`control::ControllerParams`]); then every tick read the sensors and call
//! [`control::sampled::SampledController::update`] with the measurement and the setpoint,
//! which returns the torque to hold until the next tick and its parts. No sensor measures
//! the LuGre state `z`, so an embedded critic ([`control::critic::Critic::embedded`])
//! takes it from its observer. The controllers compute in `f64` or, after
//! `.cast::<f32>()`, in `f32`.
//!
//! ```
//! use gripcore::control::critic::ZSource;
//! use gripcore::control::sampled::SampledController;
//! use gripcore::control::{ControllerKind, Measurement, Setpoint};
//! use gripcore::{Config, Vec6};
//!
//! let mut cfg = Config::default();
//! cfg.controller.kind = ControllerKind::Critic;
//! let params = cfg.validate().expect("validated once, before the loop");
//!
//! // Built once; 1552 bytes on the stack in f32, 3088 in f64. Then it cannot fail.
//! let critic = params.controller().critic().embedded(); // z from its LuGre observer
//! assert_eq!(critic.params.z_source, ZSource::Observer);
//! let mut controller = SampledController::new(critic.cast::<f32>(), 1e-3);
//!
//! for tick in 0..1000 {
//!     let t = tick as f64 * 1e-3;
//!     // Read the sensors (here: a finger that sits at its start).
//!     let m = Measurement { q: Vec6::<f32>::zeros(), v: Vec6::zeros(), lambda: Vec6::zeros() };
//!     let desired = params.reference().at(t).cast::<f32>();
//!     let s = Setpoint { desired, lambda_d: Vec6::repeat(0.5) };
//!     let cmd = controller.update(&m, &s);
//!     // Write cmd.tau to the actuators; cmd.pd, cmd.nn, cmd.robust, cmd.force are its parts.
//!     assert!(cmd.tau.iter().all(|x| x.is_finite()));
//! }
//! controller.reset();
//! ```
//!
//! What the step never does: allocate (a test counts allocations over 100,000 updates and
//! plant steps: zero), panic (the crate denies `unwrap`, `expect`, `panic` and unchecked
//! indexing by clippy lints, and a proptest feeds it extreme inputs), block, or use
//! `unsafe` (`#![forbid(unsafe_code)]`). What it costs: see the README's speed table
//! (`cargo bench`; `cargo run --release --example firmware_loop`).
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod config;
pub mod control;
pub mod dot;
pub mod error;
pub mod integrate;
pub mod math;
pub mod plant;
pub mod sim;

/// A per-axis quantity: one value for each of the six axes `x1, y1, x2, y2, x3, y3`.
pub type Vector6 = Vec6<f64>;

/// A per-axis quantity in the scalar `T` (the controllers run in `f32` or `f64`).
pub type Vec6<T> = nalgebra::SVector<T, 6>;

/// The scalar a controller computes in: `f64` (the simulator) or `f32` (small firmware).
pub trait Real: nalgebra::RealField + Copy {
    /// From an `f64` (rounded for `f32`).
    fn of(x: f64) -> Self;
    /// To an `f64` (exact).
    fn to_f64(self) -> f64;
    /// `exp`, the project's own ([`math`]): the same bits with and without `std`.
    fn exponential(self) -> Self;
    /// `tanh`, `libm`'s: the same bits with and without `std`.
    fn hyperbolic_tangent(self) -> Self;
    /// `a . b` in nalgebra's order ([`dot`]), in the form that vectorises for this scalar.
    fn dot(a: &[Self], b: &[Self]) -> Self;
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
    #[inline]
    fn exponential(self) -> Self {
        math::exp(self)
    }
    #[inline]
    fn hyperbolic_tangent(self) -> Self {
        libm::tanh(self)
    }
    #[inline(always)]
    fn dot(a: &[f64], b: &[f64]) -> f64 {
        dot::dot_f64(a, b)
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
    #[inline]
    fn exponential(self) -> Self {
        math::exp_f32(self)
    }
    #[inline]
    fn hyperbolic_tangent(self) -> Self {
        libm::tanhf(self)
    }
    #[inline(always)]
    fn dot(a: &[f32], b: &[f32]) -> f32 {
        dot::dot_scalar(a, b)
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

pub use config::Config;
pub use error::{ConfigError, ConfigErrors, Divergence};
pub use sim::{ClosedLoop, Params};
