//! The four control laws as one choice: [`ControllerKind`] names a law, and
//! [`ControllerParams`] holds the validated parameters of every law and builds the chosen
//! one. [`ControllerParams::dispatch`] hands it, with its own type, to generic code (the
//! closed loop, the bindings), so no caller writes the match again.

use super::critic::{Critic, CriticParams};
use super::exact::Exact;
use super::pd::Pd;
use super::pid::Pid;
use super::{Controller, ForceLoop, PositionGains};
use crate::Vector6;

/// Which controller a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerKind {
    /// The adaptive critic NN controller (3.20)-(3.29).
    Critic,
    /// PD position + proportional force (3.49).
    Pd,
    /// PID position + PI force, the stronger baseline.
    Pid,
    /// Exact model, computed torque (3.15): an oracle.
    Exact,
}

/// The validated parameters of the controller block: what any of the four laws needs,
/// and nothing of the simulation around it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerParams {
    /// Which controller.
    pub kind: ControllerKind,
    /// `Kv`, `Lambda`.
    pub gains: PositionGains,
    /// The force loop and its gate.
    pub force: ForceLoop,
    /// PID `Ki`.
    pub ki: Vector6,
    /// PID `Kfi`.
    pub kfi: Vector6,
    /// The critic's NN, critic-signal and robust-term parameters.
    pub critic: CriticParams,
    /// The axis masses `M` (3.7a) the model-based laws assume, kg.
    pub mass: Vector6,
    /// `1 / M`, kg^-1.
    pub inv_mass: Vector6,
}

/// Work done with the configured controller, whatever its type: the static-dispatch
/// visitor of [`ControllerParams::dispatch`].
pub trait WithController {
    /// What the work gives.
    type Output;
    /// Do it with `controller`.
    fn with<C: Controller + Copy>(self, controller: C) -> Self::Output;
}

impl ControllerParams {
    /// PD position + proportional force (3.49).
    pub fn pd(&self) -> Pd {
        Pd {
            gains: self.gains,
            force: self.force,
        }
    }

    /// PID position + PI force.
    pub fn pid(&self) -> Pid {
        Pid {
            gains: self.gains,
            ki: self.ki,
            kfi: self.kfi,
            force: self.force,
        }
    }

    /// Computed torque with the true model (3.15).
    pub fn exact(&self) -> Exact {
        Exact {
            gains: self.gains,
            mass: self.mass,
            force: self.force,
        }
    }

    /// The adaptive critic (3.20)-(3.29).
    pub fn critic(&self) -> Critic {
        Critic {
            gains: self.gains,
            inv_mass: self.inv_mass,
            force: self.force,
            params: self.critic,
        }
    }

    /// Build the configured law and hand it to `work`.
    pub fn dispatch<W: WithController>(&self, work: W) -> W::Output {
        match self.kind {
            ControllerKind::Pd => work.with(self.pd()),
            ControllerKind::Pid => work.with(self.pid()),
            ControllerKind::Exact => work.with(self.exact()),
            ControllerKind::Critic => work.with(self.critic()),
        }
    }
}
