//! gripcore's own plant behind the [`Plant`] interface: the six-axis gripper with its
//! state, advanced by RK4 substeps under a held torque, as a firmware loop or an external
//! driver would meet real hardware.

use super::{Gripper, Measurement, Plant, PlantState, Truth};
use crate::integrate::rk4;
use crate::Vector6;

/// The simulated gripper and its state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Simulated {
    /// The gripper (parameters).
    pub gripper: Gripper,
    /// Its state.
    pub state: PlantState,
    /// RK4 steps per [`Plant::step`].
    pub substeps: u32,
}

impl Simulated {
    /// At rest at `q0`.
    pub fn at_rest(gripper: Gripper, q0: Vector6, substeps: u32) -> Self {
        Simulated {
            gripper,
            state: PlantState::at_rest(q0),
            substeps: substeps.max(1),
        }
    }
}

impl Plant for Simulated {
    fn read(&self) -> Measurement {
        Measurement {
            q: self.state.q,
            v: self.state.v,
            lambda: self.gripper.contact.force(&self.state.q),
        }
    }

    /// (3.6) with `tau` held and no disturbance, by `substeps` RK4 steps.
    fn step(&mut self, tau: &Vector6, dt: f64) {
        let g = self.gripper;
        let h = dt / f64::from(self.substeps);
        let tau_d = Vector6::zeros();
        for _ in 0..self.substeps {
            self.state = rk4(&self.state, h, |_, y| {
                g.derivative(y, &g.eval(y), tau, &tau_d)
            });
        }
    }

    fn internals(&self) -> Option<Truth> {
        Some(Truth {
            z: self.state.z,
            friction: self.gripper.eval(&self.state).friction,
        })
    }
}
