//! PID position + PI force, the stronger baseline the paper mentions after (3.50):
//! `tau = -Kv r - Ki integral(r) + gate (lambda_d + Kf lambda_e + Kfi integral(lambda_e))`.
//! The force integral runs only while the gate is open (no wind-up before contact).

use super::{Command, Controller, ForceLoop, Measurement, PositionGains, Setpoint, Truth};
use crate::params::Params;
use crate::Vector6;

/// The hybrid PID / PI-force controller. State: `(integral of r, integral of lambda_e)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    /// `Kv`, `Lambda`.
    pub gains: PositionGains,
    /// Integral gain on `r`, `Ki`.
    pub ki: Vector6,
    /// Integral gain on the force error, `Kfi`.
    pub kfi: Vector6,
    /// The proportional force loop and its gate.
    pub force: ForceLoop,
}

impl Pid {
    /// From validated parameters.
    pub fn new(p: &Params) -> Self {
        let c = p.controller();
        Pid {
            gains: c.gains,
            ki: c.ki,
            kfi: c.kfi,
            force: p.force_loop(),
        }
    }
}

impl Controller for Pid {
    type State = (Vector6, Vector6);

    fn initial_state(&self) -> Self::State {
        (Vector6::zeros(), Vector6::zeros())
    }

    #[inline]
    fn evaluate(
        &self,
        x: &Self::State,
        m: &Measurement,
        _: &Truth,
        s: &Setpoint,
    ) -> (Command, Self::State) {
        let (int_r, int_le) = x;
        let err = self.gains.errors(m, s);
        let pd = self.gains.pd(&err.r) - self.ki.component_mul(int_r);
        let gate = self.force.active(&m.lambda);
        let lambda_e = ForceLoop::error(&m.lambda, &s.lambda_d);
        let force = self.force.torque(&m.lambda, &s.lambda_d)
            + self.kfi.component_mul(int_le).component_mul(&gate);
        let z = Vector6::zeros();
        (
            Command::from_parts(pd, z, z, force, z),
            (err.r, lambda_e.component_mul(&gate)),
        )
    }
}
