//! The validated parameters of a whole run: every block's own parameters, side by side.
//! Built only by [`crate::config::Config::validate`], so every field obeys its rule.

use super::disturbance::{Disturbance, SensorNoise};
use super::reference::Reference;
use crate::control::ControllerParams;
use crate::plant::object::approach::Approach;
use crate::plant::Gripper;
use crate::Vector6;

/// What a continuous-mode step does where the right-hand side jumps inside it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Switches {
    /// Locate each switch and meet it: which axes touch the object (the force gate and
    /// the contact law) and whether the path is still moving are frozen over a step;
    /// where the step ends on the other side, the crossing is located by regula falsi on
    /// the frozen (smooth) dynamics, the step is taken to it, and the rest with the new
    /// side. RK4 keeps its order across contacts and the end of the path. The default.
    Locate,
    /// Plain fixed-step RK4 straight across, each stage on the side its state is on
    /// (first order at a switch).
    Ignore,
}

/// How the controller is coupled to the plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Controller and plant integrated together by RK4.
    Continuous,
    /// Controller at a fixed rate with zero-order hold.
    Sampled,
}

/// Timing of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimParams {
    /// Mode.
    pub mode: Mode,
    /// Steps (continuous) or control periods (sampled) in the run.
    pub steps: u64,
    /// Time advanced per step or period, s.
    pub period: f64,
    /// Length of the last step or period, s: `period`, or shorter when `t_end` is not a
    /// whole number of periods (the run then ends at `t_end` exactly).
    pub last: f64,
    /// The time the run ends, s: `steps * period` when `t_end` is a whole number of
    /// periods, else `t_end` exactly.
    pub end: f64,
    /// Plant RK4 steps per period (1 in continuous mode).
    pub substeps: u32,
    /// Log decimation.
    pub log_every: u32,
    /// Seed.
    pub seed: u64,
    /// Switch handling (continuous mode).
    pub switches: Switches,
}

impl SimParams {
    /// Number of logged samples: `t = 0`, every `log_every`-th step after it, and the
    /// last instant when it is not one of them.
    pub fn log_len(&self) -> usize {
        let every = u64::from(self.log_every);
        let tail = u64::from(self.steps % every != 0);
        (self.steps / every + 1 + tail) as usize
    }

    /// Time at the start of step `k` (`k = steps`: the end of the run), s.
    #[inline]
    pub fn time(&self, k: u64) -> f64 {
        if k >= self.steps {
            self.end
        } else {
            k as f64 * self.period
        }
    }

    /// Length of step `k`, s: `period`, or `last` for the last step.
    #[inline]
    pub fn step_length(&self, k: u64) -> f64 {
        if k + 1 == self.steps {
            self.last
        } else {
            self.period
        }
    }

    /// Whether the last step is shorter than the others (`t_end` not a whole number of
    /// periods).
    pub fn ends_short(&self) -> bool {
        self.last != self.period
    }

    /// Whether the controller runs at its own rate (zero-order hold).
    #[inline]
    pub fn is_sampled(&self) -> bool {
        self.mode == Mode::Sampled
    }
}

/// Validated parameters of a run, block by block (Fig. 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    pub(crate) plant: Gripper,
    pub(crate) reference: Reference,
    pub(crate) lambda_d: Vector6,
    pub(crate) controller: ControllerParams,
    pub(crate) disturbance: Disturbance,
    pub(crate) noise: SensorNoise,
    pub(crate) sim: SimParams,
    pub(crate) approach: Option<Approach>,
}

impl Params {
    /// The plant.
    pub fn plant(&self) -> &Gripper {
        &self.plant
    }
    /// The reference path.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }
    /// Desired force `lambda_d`.
    pub fn lambda_d(&self) -> &Vector6 {
        &self.lambda_d
    }
    /// The controller block.
    pub fn controller(&self) -> &ControllerParams {
        &self.controller
    }
    /// Disturbance.
    pub fn disturbance(&self) -> &Disturbance {
        &self.disturbance
    }
    /// Sensor noise.
    pub fn noise(&self) -> &SensorNoise {
        &self.noise
    }
    /// Timing.
    pub fn sim(&self) -> &SimParams {
        &self.sim
    }
    /// The fingers' contacts with a shaped object (`None`: the paper's walls).
    pub fn approach(&self) -> Option<&Approach> {
        self.approach.as_ref()
    }
}
