//! Controllers. Each is a continuous-time system with its own state: from a measurement
//! and a setpoint it gives its torque (with the breakdown into its loops) and its state's
//! derivative. The closed loop decides how that derivative is integrated: with the plant
//! by RK4 (continuous mode) or by forward Euler at the control rate (sampled mode).

pub mod critic;
pub mod exact;
pub mod force;
pub mod observer;
pub mod pd;
pub mod pid;
pub mod sampled;

use crate::integrate::State;
use crate::reference::Desired;
use crate::Vector6;

pub use force::{ForceGate, ForceLoop};

/// What the sensors give: position, velocity and contact force per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Position `q`, m.
    pub q: Vector6,
    /// Velocity `v`, m/s.
    pub v: Vector6,
    /// Contact force `lambda`, N.
    pub lambda: Vector6,
}

/// Plant quantities no sensor measures, which only a simulation can hand to a controller:
/// the exact-model oracle (3.15) needs the friction force, and the critic with
/// `z_source = "true"` (the paper's simulation, erratum E8) the bristle state. Firmware
/// passes [`Truth::UNKNOWN`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    /// Bristle state `z`, m.
    pub z: Vector6,
    /// Friction force `F`, N.
    pub friction: Vector6,
}

impl Truth {
    /// Nothing known beyond the sensors (zeros).
    pub const UNKNOWN: Truth = Truth {
        z: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        friction: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };
}

/// The setpoint of one instant: the desired motion and the desired force `lambda_d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setpoint {
    /// Desired position, velocity, acceleration.
    pub desired: Desired,
    /// Desired contact force `lambda_d`, N.
    pub lambda_d: Vector6,
}

/// A controller's output: the torque and what each loop contributed
/// (`tau = pd + nn + robust + force`), and its estimate of `f(h)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Total torque `tau`, N.
    pub tau: Vector6,
    /// Position loop: `-Kv r` (and `-Ki integral(r)` for PID).
    pub pd: Vector6,
    /// Model compensation: `-f_hat` (critic) or `-f(h)` (exact model).
    pub nn: Vector6,
    /// Robust term `v` (3.28).
    pub robust: Vector6,
    /// Force loop: `lambda_d + Kf lambda_e` (+ `Kfi integral(lambda_e)` for PID), gated.
    pub force: Vector6,
    /// The controller's estimate of `f(h)` (zero for controllers without one).
    pub f_hat: Vector6,
}

impl Command {
    /// A command from its parts; the total is their sum.
    #[inline]
    pub fn from_parts(
        pd: Vector6,
        nn: Vector6,
        robust: Vector6,
        force: Vector6,
        f_hat: Vector6,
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
}

/// Tracking errors (3.8): `e = q - q_d`, `e' = v - v_d`, `r = e' + Lambda e`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    /// Position error `e`, m.
    pub e: Vector6,
    /// Velocity error `e'`, m/s.
    pub e_dot: Vector6,
    /// Filtered tracking error `r`, m/s.
    pub r: Vector6,
}

impl Errors {
    /// The errors (3.8) of a measurement against a desired motion with gain `Lambda`.
    #[inline]
    pub fn new(m: &Measurement, d: &Desired, lambda_gain: &Vector6) -> Self {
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
pub fn f_of_h(
    friction: &Vector6,
    mass: &Vector6,
    lambda_gain: &Vector6,
    a_d: &Vector6,
    e_dot: &Vector6,
) -> Vector6 {
    mass.component_mul(&(lambda_gain.component_mul(e_dot) - a_d)) - friction
}

/// The position-loop gains shared by every controller: `Kv` and `Lambda` (3.8), per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionGains {
    /// Derivative gain `Kv`.
    pub kv: Vector6,
    /// Error filter gain `Lambda` (so `Kp = Kv Lambda`).
    pub lambda_gain: Vector6,
}

impl PositionGains {
    /// The tracking errors (3.8) of a measurement against a setpoint.
    #[inline]
    pub fn errors(&self, m: &Measurement, s: &Setpoint) -> Errors {
        Errors::new(m, &s.desired, &self.lambda_gain)
    }

    /// The PD term `-Kv r` of (3.49).
    #[inline]
    pub fn pd(&self, r: &Vector6) -> Vector6 {
        -self.kv.component_mul(r)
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

/// A controller as a continuous-time system with its own state.
pub trait Controller {
    /// The controller's own state (`()` for a static controller).
    type State: State;

    /// The state it starts from.
    fn initial_state(&self) -> Self::State;

    /// Torque and state derivative at one instant. Never fails: every parameter was
    /// validated when the controller was built.
    fn evaluate(
        &self,
        x: &Self::State,
        m: &Measurement,
        truth: &Truth,
        s: &Setpoint,
    ) -> (Command, Self::State);

    /// Frobenius norm of the NN weights, for controllers that learn (else 0).
    fn weights_norm(&self, _x: &Self::State) -> f64 {
        0.0
    }
}
