//! Exact-model computed torque (3.15): `tau = -f(h) - Kv r + tau_f`, with `f(h)` (3.13)
//! from the true plant. An oracle: the best a perfect model could do.

use super::{f_of_h, Command, Controller, ForceLoop, Measurement, PositionGains, Setpoint, Truth};
use crate::params::Params;
use crate::Vector6;

/// Computed-torque controller with the plant's own masses and friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exact {
    /// `Kv`, `Lambda`.
    pub gains: PositionGains,
    /// The plant's masses `M`.
    pub mass: Vector6,
    /// The force loop.
    pub force: ForceLoop,
}

impl Exact {
    /// From validated parameters.
    pub fn new(p: &Params) -> Self {
        Exact {
            gains: p.controller().gains,
            mass: p.plant().mass,
            force: p.force_loop(),
        }
    }
}

impl Controller for Exact {
    type State = ();

    fn initial_state(&self) {}

    #[inline]
    fn evaluate(&self, _: &(), m: &Measurement, truth: &Truth, s: &Setpoint) -> (Command, ()) {
        let err = self.gains.errors(m, s);
        let f = f_of_h(
            &truth.friction,
            &self.mass,
            &self.gains.lambda_gain,
            &s.desired.a,
            &err.e_dot,
        );
        let z = Vector6::zeros();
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
