//! PD position + proportional force controller (3.49): `tau = -Kv r + tau_f`.

use super::{Command, Controller, ForceLoop, Measurement, PositionGains, Setpoint, Truth};
use crate::{Real, Vec6};

/// The hybrid PD / proportional force controller, the paper's baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pd<T: Real = f64> {
    /// `Kv`, `Lambda`.
    pub gains: PositionGains<T>,
    /// The force loop.
    pub force: ForceLoop<T>,
}

impl<T: Real> Pd<T> {
    /// In another scalar.
    pub fn cast<U: Real>(&self) -> Pd<U> {
        Pd {
            gains: self.gains.cast(),
            force: self.force.cast(),
        }
    }
}

impl<T: Real> Controller<T> for Pd<T> {
    type State = ();
    crate::dense_stages!((), T);

    fn initial_state(&self) {}

    #[inline]
    fn evaluate(
        &self,
        _: &(),
        m: &Measurement<T>,
        _: &Truth<T>,
        s: &Setpoint<T>,
    ) -> (Command<T>, ()) {
        let err = self.gains.errors(m, s);
        let z = Vec6::zeros();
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
