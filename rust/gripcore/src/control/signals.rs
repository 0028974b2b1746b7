//! The signals at the controller's boundary: what the sensors give ([`Measurement`]), what
//! only a simulation knows ([`Truth`]), what is asked ([`Desired`], [`Setpoint`]) and
//! what the controller answers ([`Command`]).

use super::recast;
use crate::{Real, Vec6};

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

/// A desired position, velocity and acceleration per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Desired<T: Real = f64> {
    /// `q_d`, m.
    pub q: Vec6<T>,
    /// `v_d`, m/s.
    pub v: Vec6<T>,
    /// `a_d`, m/s^2.
    pub a: Vec6<T>,
}

impl Desired<f64> {
    /// In another scalar.
    pub fn cast<U: Real>(&self) -> Desired<U> {
        Desired {
            q: crate::cast6(&self.q),
            v: crate::cast6(&self.v),
            a: crate::cast6(&self.a),
        }
    }
}
