//! The validated parameters of a whole run: every block's own parameters, side by side.
//! Built only by [`crate::config::Config::validate`], so every field obeys its rule.

use super::disturbance::{Disturbance, SensorNoise};
use super::reference::Reference;
use super::switches::Switches;
use crate::control::ControllerParams;
use crate::plant::Gripper;
use crate::Vector6;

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
    /// Number of logged samples: `t = 0` and every `log_every`-th step after it.
    pub fn log_len(&self) -> usize {
        (self.steps / u64::from(self.log_every)) as usize + 1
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
}
