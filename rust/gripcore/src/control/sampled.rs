//! A controller run at a fixed period, as firmware runs it: every tick it reads the
//! sensors, returns the command to hold until the next tick, and advances its own state
//! by forward Euler. The simulator's `sampled` mode calls exactly this.

use super::{Command, Controller, Measurement, Setpoint, Truth};
use crate::integrate::State;

/// A controller with its state, stepped at a fixed period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledController<C: Controller> {
    /// The controller (parameters only).
    pub controller: C,
    /// Its state.
    pub state: C::State,
    /// The control period, s.
    pub period: f64,
}

impl<C: Controller> SampledController<C> {
    /// A controller at its initial state, updated every `period` seconds.
    pub fn new(controller: C, period: f64) -> Self {
        let state = controller.initial_state();
        SampledController {
            controller,
            state,
            period,
        }
    }

    /// One tick: the command to hold for the next period. Never fails, never allocates.
    #[inline]
    pub fn update(&mut self, m: &Measurement, truth: &Truth, s: &Setpoint) -> Command {
        let (cmd, rate) = self.controller.evaluate(&self.state, m, truth, s);
        self.state = self.state.axpy(self.period, &rate);
        cmd
    }

    /// Back to the initial state.
    pub fn reset(&mut self) {
        self.state = self.controller.initial_state();
    }
}
