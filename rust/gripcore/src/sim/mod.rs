//! The simulation around the blocks: the reference path, the disturbance and sensor
//! noise, the closed loop with its public [`ClosedLoop::step`], the location of the
//! switches inside a step, [`run()`] (a loop over `step` with a sink, the metrics and a
//! poll), the same sampled loop over any [`crate::plant::Plant`] ([`PlantLoop`]), the
//! metrics, the log and the warnings.

pub mod closed_loop;
pub mod disturbance;
mod divergence;
pub mod log;
pub mod metric_schema;
pub mod metrics;
pub mod outputs;
pub mod params;
pub mod plant_loop;
pub mod reference;
pub mod run;
pub mod warnings;

pub use closed_loop::{ClosedLoop, Step};
pub use params::Switches;
pub use params::{Mode, Params, SimParams};
pub use plant_loop::PlantLoop;
pub use run::{run, Outcome};
