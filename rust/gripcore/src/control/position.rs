//! The position loop: the tracking errors (3.8), the PD term of (3.49) and the filtered
//! error dynamics `f(h)` (3.13) that the NN and the exact model compensate.

use super::{recast, Desired, Measurement, Setpoint};
use crate::{Real, Vec6};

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
/// `docs/design.md` section 2.4: `f(h) = -F - M a_d + M Lambda e'`, so that
/// `M r' = f(h) + tau - lambda - tau_d`.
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
