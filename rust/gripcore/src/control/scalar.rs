//! A controller that computes in `f32` (or any [`Real`]) seen by the `f64` simulator: its
//! inputs are rounded to `T`, its command widened back, its state kept in `T`. This is how
//! the simulator checks a firmware build of a controller against the `f64` one.

use super::{Command, Controller, Measurement, Setpoint, Truth};
use crate::Real;
use core::marker::PhantomData;

/// `inner`, computing in `T`, behind an `f64` interface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InScalar<C, T> {
    /// The controller in `T`.
    pub inner: C,
    scalar: PhantomData<T>,
}

impl<C: Controller<T>, T: Real> InScalar<C, T> {
    /// Wrap a controller computing in `T`.
    pub fn new(inner: C) -> Self {
        InScalar {
            inner,
            scalar: PhantomData,
        }
    }
}

impl<C: Controller<T>, T: Real> Controller<f64> for InScalar<C, T> {
    type State = C::State;
    crate::dense_stages!(C::State, f64);

    fn initial_state(&self) -> C::State {
        self.inner.initial_state()
    }

    #[inline]
    fn evaluate(
        &self,
        x: &C::State,
        m: &Measurement,
        truth: &Truth,
        s: &Setpoint,
    ) -> (Command, C::State) {
        let (cmd, rate) = self.inner.evaluate(x, &m.cast(), &truth.cast(), &s.cast());
        (cmd.to_f64(), rate)
    }

    fn weights_norm(&self, x: &C::State) -> f64 {
        self.inner.weights_norm(x)
    }

    fn finite_weights_norm(&self, x: &C::State) -> f64 {
        self.inner.finite_weights_norm(x)
    }
}
