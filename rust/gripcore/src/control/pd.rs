//! PD position + proportional force controller (3.49): `tau = -Kv r + tau_f`.

use super::{Command, Controller, ForceLoop, Measurement, PositionGains, Setpoint, Truth};
use crate::params::Params;
use crate::Vector6;

/// The hybrid PD / proportional force controller, the paper's baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pd {
    /// `Kv`, `Lambda`.
    pub gains: PositionGains,
    /// The force loop.
    pub force: ForceLoop,
}

impl Pd {
    /// From validated parameters.
    pub fn new(p: &Params) -> Self {
        Pd {
            gains: p.controller().gains,
            force: p.force_loop(),
        }
    }
}

impl Controller for Pd {
    type State = ();

    fn initial_state(&self) {}

    #[inline]
    fn evaluate(&self, _: &(), m: &Measurement, _: &Truth, s: &Setpoint) -> (Command, ()) {
        let err = self.gains.errors(m, s);
        let z = Vector6::zeros();
        let cmd = Command::from_parts(
            self.gains.pd(&err.r),
            z,
            z,
            self.force.torque(&m.lambda, &s.lambda_d),
            z,
        );
        (cmd, ())
    }
}
