//! Controllers. Each is a continuous-time system with its own state: from a measurement
//! and a setpoint it gives its torque (with the breakdown into its loops) and its state's
//! derivative. The closed loop decides how that derivative is integrated: with the plant
//! by RK4 (continuous mode) or by forward Euler at the control rate (sampled mode).
//!
//! Every controller is generic over its scalar `T` ([`Real`]: `f64` by default, or `f32`),
//! built from validated `f64` parameters by `new` and converted by `cast`.

pub mod clocked;
pub mod critic;
pub mod critic_state;
pub mod design;
pub mod exact;
pub mod force;
pub mod law;
pub mod nn;
pub mod observer;
pub mod pd;
pub mod pid;
pub mod position;
pub mod sampled;
pub mod scalar;
pub mod signals;
pub mod squash;

use crate::integrate::State;
use crate::{Real, Vec6};

pub use force::{ForceGate, ForceLoop};
pub use law::{ControllerKind, ControllerParams};
pub use position::{f_of_h, Errors, PositionGains};
pub use signals::{Command, Desired, Measurement, Setpoint, Truth};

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

    /// [`evaluate`](Controller::evaluate) with the state's derivative written into `rate`
    /// instead of returned (RK4 keeps its stages in place): the same numbers.
    #[inline]
    fn evaluate_into(
        &self,
        x: &Self::State,
        m: &Measurement<T>,
        truth: &Truth<T>,
        s: &Setpoint<T>,
        rate: &mut Self::State,
    ) -> Command<T> {
        let (cmd, r) = self.evaluate(x, m, truth, s);
        *rate = r;
        cmd
    }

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
