//! Controllers. Each is a continuous-time system with its own state: from a measurement
//! and a setpoint it gives its torque (with the breakdown into its loops) and its state's
//! derivative. The closed loop decides how that derivative is integrated: with the plant
//! by RK4 (continuous mode) or by forward Euler at the control rate (sampled mode).
//!
//! Every controller is generic over its scalar `T` ([`Real`]: `f64` by default, or `f32`),
//! built from validated `f64` parameters by `new` and converted by `cast`.

pub mod critic;
pub mod exact;
pub mod force;
pub mod observer;
pub mod pd;
pub mod pid;
pub mod sampled;
pub mod scalar;

use crate::integrate::State;
use crate::reference::Desired;
use crate::{Real, Vec6};

pub use force::{ForceGate, ForceLoop};

/// What the sensors give: position, velocity and contact force per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<T: Real = f64> {
    /// Position `q`, m.
    pub q: Vec6<T>,
    /// Velocity `v`, m/s.
    pub v: Vec6<T>,
    /// Contact force `lambda`, N.
    pub lambda: Vec6<T>,
}

/// Plant quantities no sensor measures, which only a simulation can hand to a controller:
/// the exact-model oracle (3.15) needs the friction force, and the critic with
/// `z_source = "true"` (the paper's simulation, erratum E8) the bristle state. Firmware
/// passes [`Truth::unknown`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth<T: Real = f64> {
    /// Bristle state `z`, m.
    pub z: Vec6<T>,
    /// Friction force `F`, N.
    pub friction: Vec6<T>,
}

impl<T: Real> Truth<T> {
    /// Nothing known beyond the sensors (zeros).
    pub fn unknown() -> Self {
        Truth {
            z: Vec6::zeros(),
            friction: Vec6::zeros(),
        }
    }
}

impl Measurement<f64> {
    /// In another scalar.
    pub fn cast<U: Real>(&self) -> Measurement<U> {
        Measurement {
            q: recast(&self.q),
            v: recast(&self.v),
            lambda: recast(&self.lambda),
        }
    }
}

impl Truth<f64> {
    /// In another scalar.
    pub fn cast<U: Real>(&self) -> Truth<U> {
        Truth {
            z: recast(&self.z),
            friction: recast(&self.friction),
        }
    }
}

impl Setpoint<f64> {
    /// In another scalar.
    pub fn cast<U: Real>(&self) -> Setpoint<U> {
        Setpoint {
            desired: self.desired.cast(),
            lambda_d: recast(&self.lambda_d),
        }
    }
}

/// The setpoint of one instant: the desired motion and the desired force `lambda_d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setpoint<T: Real = f64> {
    /// Desired position, velocity, acceleration.
    pub desired: Desired<T>,
    /// Desired contact force `lambda_d`, N.
    pub lambda_d: Vec6<T>,
}

/// A controller's output: the torque and what each loop contributed
/// (`tau = pd + nn + robust + force`), and its estimate of `f(h)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command<T: Real = f64> {
    /// Total torque `tau`, N.
    pub tau: Vec6<T>,
    /// Position loop: `-Kv r` (and `-Ki integral(r)` for PID).
    pub pd: Vec6<T>,
    /// Model compensation: `-f_hat` (critic) or `-f(h)` (exact model).
    pub nn: Vec6<T>,
    /// Robust term `v` (3.28).
    pub robust: Vec6<T>,
    /// Force loop: `lambda_d + Kf lambda_e` (+ `Kfi integral(lambda_e)` for PID), gated.
    pub force: Vec6<T>,
    /// The controller's estimate of `f(h)` (zero for controllers without one).
    pub f_hat: Vec6<T>,
}

impl<T: Real> Command<T> {
    /// A command from its parts; the total is their sum.
    #[inline]
    pub fn from_parts(
        pd: Vec6<T>,
        nn: Vec6<T>,
        robust: Vec6<T>,
        force: Vec6<T>,
        f_hat: Vec6<T>,
    ) -> Self {
        Command {
            tau: pd + nn + robust + force,
            pd,
            nn,
            robust,
            force,
            f_hat,
        }
    }

    /// The command in `f64`.
    pub fn to_f64(&self) -> Command<f64> {
        let c = |v: &Vec6<T>| v.map(T::to_f64);
        Command {
            tau: c(&self.tau),
            pd: c(&self.pd),
            nn: c(&self.nn),
            robust: c(&self.robust),
            force: c(&self.force),
            f_hat: c(&self.f_hat),
        }
    }
}

/// Tracking errors (3.8): `e = q - q_d`, `e' = v - v_d`, `r = e' + Lambda e`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors<T: Real = f64> {
    /// Position error `e`, m.
    pub e: Vec6<T>,
    /// Velocity error `e'`, m/s.
    pub e_dot: Vec6<T>,
    /// Filtered tracking error `r`, m/s.
    pub r: Vec6<T>,
}

impl<T: Real> Errors<T> {
    /// The errors (3.8) of a measurement against a desired motion with gain `Lambda`.
    #[inline]
    pub fn new(m: &Measurement<T>, d: &Desired<T>, lambda_gain: &Vec6<T>) -> Self {
        let e = m.q - d.q;
        let e_dot = m.v - d.v;
        Errors {
            e,
            e_dot,
            r: e_dot + lambda_gain.component_mul(&e),
        }
    }
}

/// The nonlinear dynamics of the filtered error system (3.13), with the friction sign of
/// DESIGN.md: `f(h) = -F - M a_d + M Lambda e'`, so that `M r' = f(h) + tau - lambda - tau_d`.
#[inline]
pub fn f_of_h<T: Real>(
    friction: &Vec6<T>,
    mass: &Vec6<T>,
    lambda_gain: &Vec6<T>,
    a_d: &Vec6<T>,
    e_dot: &Vec6<T>,
) -> Vec6<T> {
    mass.component_mul(&(lambda_gain.component_mul(e_dot) - a_d)) - friction
}

/// The position-loop gains shared by every controller: `Kv` and `Lambda` (3.8), per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionGains<T: Real = f64> {
    /// Derivative gain `Kv`.
    pub kv: Vec6<T>,
    /// Error filter gain `Lambda` (so `Kp = Kv Lambda`).
    pub lambda_gain: Vec6<T>,
}

impl<T: Real> PositionGains<T> {
    /// The tracking errors (3.8) of a measurement against a setpoint.
    #[inline]
    pub fn errors(&self, m: &Measurement<T>, s: &Setpoint<T>) -> Errors<T> {
        Errors::new(m, &s.desired, &self.lambda_gain)
    }

    /// The PD term `-Kv r` of (3.49).
    #[inline]
    pub fn pd(&self, r: &Vec6<T>) -> Vec6<T> {
        -self.kv.component_mul(r)
    }

    /// In another scalar.
    pub fn cast<U: Real>(&self) -> PositionGains<U> {
        PositionGains {
            kv: recast(&self.kv),
            lambda_gain: recast(&self.lambda_gain),
        }
    }
}

/// Which controller a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerKind {
    /// The adaptive critic NN controller (3.20)-(3.29).
    Critic,
    /// PD position + proportional force (3.49).
    Pd,
    /// PID position + PI force, the stronger baseline.
    Pid,
    /// Exact model, computed torque (3.15): an oracle.
    Exact,
}

/// A controller as a continuous-time system with its own state, computing in `T`.
pub trait Controller<T: Real = f64> {
    /// The controller's own state (`()` for a static controller).
    type State: State;

    /// The state it starts from.
    fn initial_state(&self) -> Self::State;

    /// Torque and state derivative at one instant. Never fails: every parameter was
    /// validated when the controller was built.
    fn evaluate(
        &self,
        x: &Self::State,
        m: &Measurement<T>,
        truth: &Truth<T>,
        s: &Setpoint<T>,
    ) -> (Command<T>, Self::State);

    /// Frobenius norm of the NN weights, for controllers that learn (else 0).
    fn weights_norm(&self, _x: &Self::State) -> f64 {
        0.0
    }
}

/// Vectors of one scalar in another (for `cast`).
#[inline]
pub(crate) fn recast<T: Real, U: Real>(v: &Vec6<T>) -> Vec6<U> {
    v.map(|x| U::of(x.to_f64()))
}
