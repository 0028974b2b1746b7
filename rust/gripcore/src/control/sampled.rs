//! A controller run at a fixed period, as firmware runs it: every tick it reads the
//! sensors, returns the command to hold until the next tick, and advances its own state
//! by forward Euler. The simulator's `sampled` mode calls exactly this.

use super::{Command, Controller, Measurement, Setpoint, Truth};
use crate::integrate::State;
use crate::Real;
use core::marker::PhantomData;

/// A controller with its state, stepped at a fixed period, computing in `T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledController<C: Controller<T>, T: Real = f64> {
    /// The controller (parameters only).
    pub controller: C,
    /// Its state.
    pub state: C::State,
    /// The control period, s.
    pub period: f64,
    scalar: PhantomData<T>,
}

impl<C: Controller<T>, T: Real> SampledController<C, T> {
    /// A controller at its initial state, updated every `period` seconds.
    pub fn new(controller: C, period: f64) -> Self {
        let state = controller.initial_state();
        SampledController {
            controller,
            state,
            period,
            scalar: PhantomData,
        }
    }

    /// One tick from the sensors alone, as firmware runs it: the command to hold for the
    /// next period. Never fails, never allocates.
    #[inline]
    pub fn update(&mut self, m: &Measurement<T>, s: &Setpoint<T>) -> Command<T> {
        self.update_with_truth(m, &Truth::unknown(), s)
    }

    /// One tick that also hands the controller what only a simulation knows (the true
    /// `z` and friction, for the exact-model oracle and `z_source = "true"`).
    #[inline]
    pub fn update_with_truth(
        &mut self,
        m: &Measurement<T>,
        truth: &Truth<T>,
        s: &Setpoint<T>,
    ) -> Command<T> {
        tick(&self.controller, &mut self.state, self.period, m, truth, s)
    }

    /// Back to the initial state.
    pub fn reset(&mut self) {
        self.state = self.controller.initial_state();
    }
}

/// One tick of `controller` from `state`: the command to hold, and the state advanced
/// over `period` by forward Euler in place, `x += period x'` (the operations of
/// `x.axpy(period, &x')`).
#[inline]
pub fn tick<C: Controller<T>, T: Real>(
    controller: &C,
    state: &mut C::State,
    period: f64,
    m: &Measurement<T>,
    truth: &Truth<T>,
    s: &Setpoint<T>,
) -> Command<T> {
    let mut rate = *state;
    let cmd = controller.evaluate_into(state, m, truth, s, &mut rate);
    C::State::accumulate(state, period, &rate);
    cmd
}
