//! PID position + PI force, the stronger baseline the paper mentions after (3.50):
//! `tau = -Kv r - Ki integral(r) + gate (lambda_d + Kf lambda_e + Kfi integral(lambda_e))`.
//! The force integral runs only while the gate is open (no wind-up before contact).

use super::{recast, Command, Controller, ForceLoop, Measurement, PositionGains, Setpoint, Truth};
use crate::{Real, Vec6};

/// The hybrid PID / PI-force controller. State: `(integral of r, integral of lambda_e)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid<T: Real = f64> {
    /// `Kv`, `Lambda`.
    pub gains: PositionGains<T>,
    /// Integral gain on `r`, `Ki`.
    pub ki: Vec6<T>,
    /// Integral gain on the force error, `Kfi`.
    pub kfi: Vec6<T>,
    /// The proportional force loop and its gate.
    pub force: ForceLoop<T>,
}

impl<T: Real> Pid<T> {
    /// In another scalar.
    pub fn cast<U: Real>(&self) -> Pid<U> {
        Pid {
            gains: self.gains.cast(),
            ki: recast(&self.ki),
            kfi: recast(&self.kfi),
            force: self.force.cast(),
        }
    }
}

impl<T: Real> Controller<T> for Pid<T> {
    type State = (Vec6<T>, Vec6<T>);
    crate::dense_stages!((Vec6<T>, Vec6<T>), T);

    fn initial_state(&self) -> Self::State {
        (Vec6::zeros(), Vec6::zeros())
    }

    #[inline]
    fn evaluate(
        &self,
        x: &Self::State,
        m: &Measurement<T>,
        _: &Truth<T>,
        s: &Setpoint<T>,
    ) -> (Command<T>, Self::State) {
        let (int_r, int_le) = x;
        let err = self.gains.errors(m, s);
        let pd = self.gains.pd(&err.r) - self.ki.component_mul(int_r);
        let gate = self.force.active(&m.lambda);
        let lambda_e = ForceLoop::error(&m.lambda, &s.lambda_d);
        let force = self.force.torque(&m.lambda, &s.lambda_d)
            + self.kfi.component_mul(int_le).component_mul(&gate);
        let z = Vec6::zeros();
        (
            Command::from_parts(pd, z, z, force, z),
            (err.r, lambda_e.component_mul(&gate)),
        )
    }
}
