//! Exact-model computed torque (3.15): `tau = -f(h) - Kv r + tau_f`, with `f(h)` (3.13)
//! from the true plant. An oracle: the best a perfect model could do.

use super::{
    f_of_h, recast, Command, Controller, ForceLoop, Measurement, PositionGains, Setpoint, Truth,
};
use crate::{Real, Vec6};

/// Computed-torque controller with the plant's own masses and friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exact<T: Real = f64> {
    /// `Kv`, `Lambda`.
    pub gains: PositionGains<T>,
    /// The plant's masses `M`.
    pub mass: Vec6<T>,
    /// The force loop.
    pub force: ForceLoop<T>,
}

impl<T: Real> Exact<T> {
    /// In another scalar.
    pub fn cast<U: Real>(&self) -> Exact<U> {
        Exact {
            gains: self.gains.cast(),
            mass: recast(&self.mass),
            force: self.force.cast(),
        }
    }
}

impl<T: Real> Controller<T> for Exact<T> {
    type State = ();
    crate::dense_stages!((), T);

    fn initial_state(&self) {}

    #[inline]
    fn evaluate(
        &self,
        _: &(),
        m: &Measurement<T>,
        truth: &Truth<T>,
        s: &Setpoint<T>,
    ) -> (Command<T>, ()) {
        let err = self.gains.errors(m, s);
        let f = f_of_h(
            &truth.friction,
            &self.mass,
            &self.gains.lambda_gain,
            &s.desired.a,
            &err.e_dot,
        );
        let z = Vec6::zeros();
        let cmd = Command::from_parts(
            self.gains.pd(&err.r),
            -f,
            z,
            self.force.torque(&m.lambda, &s.lambda_d),
            f,
        );
        (cmd, ())
    }
}
