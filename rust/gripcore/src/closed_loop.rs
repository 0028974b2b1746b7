//! The closed loop: plant, controller, reference and environment, stepped at a fixed rate.
//!
//! - `continuous`: one RK4 step of the joined state `[plant; controller]`, the torque
//!   re-evaluated at every stage.
//! - `sampled`: every `1 / control_rate` s the controller reads the sensors and updates
//!   its state by forward Euler ([`SampledController::update`]); the torque is held (zero-
//!   order hold) while the plant takes `substeps` RK4 steps.

use crate::control::sampled::SampledController;
use crate::control::{f_of_h, Command, Controller, Measurement, Setpoint, Truth};
use crate::disturbance::{Draw, Environment};
use crate::error::{Divergence, Quantity, Reason};
use crate::integrate::{rk4_with_k1, State};
use crate::log::{Record, Sink};
use crate::metrics::{Metrics, MetricsAccumulator, Observation};
use crate::params::{Params, SimParams};
use crate::plant::{Plant, PlantEval, PlantState};
use crate::reference::{Desired, Reference};
use crate::Vector6;

/// How the controller is coupled to the plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Controller and plant integrated together by RK4.
    Continuous,
    /// Controller at a fixed rate with zero-order hold.
    Sampled,
}

/// A position beyond this (m) is physically absurd for a gripper: the run has diverged.
pub const POSITION_BOUND: f64 = 1e3;

/// Plant RK4 steps between two calls of the run's `keep_going` poll.
pub const POLL_EVERY: u64 = 1 << 14;

/// The first non-finite value of a sample's command or `f(h)`, as a divergence at `t`.
fn sample_divergence(t: f64, cmd: &Command, f_true: &Vector6) -> Option<Divergence> {
    let bad = |v: &Vector6| v.iter().position(|a| !a.is_finite());
    let found = bad(&cmd.tau)
        .or_else(|| bad(&cmd.f_hat))
        .map(|axis| (axis, Quantity::Torque))
        .or_else(|| bad(f_true).map(|axis| (axis, Quantity::Model)));
    found.map(|(axis, quantity)| Divergence {
        t,
        axis,
        quantity,
        reason: Reason::NotFinite,
    })
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// Metrics over the steps taken.
    pub metrics: Metrics,
    /// Set when the state stopped being finite (the run stopped there).
    pub divergence: Option<Divergence>,
    /// Set when the `keep_going` poll returned false.
    pub interrupted: bool,
    /// Steps (or control periods) taken.
    pub steps: u64,
}

/// What the loop senses at an instant: plant internals, measurement, setpoint.
struct Sensed {
    plant: PlantEval,
    measurement: Measurement,
    truth: Truth,
    setpoint: Setpoint,
}

/// A closed-loop simulation. Parameters (plant, reference, timing) apart from state
/// (plant state, controller state, step count).
#[derive(Debug, Clone)]
pub struct ClosedLoop<C: Controller> {
    plant: Plant,
    reference: Reference,
    lambda_d: Vector6,
    lambda_gain: Vector6,
    sim: SimParams,
    settling_band: f64,
    env: Environment,
    /// The controller and its state.
    pub controller: SampledController<C>,
    /// The plant state.
    pub plant_state: PlantState,
    /// Steps (or control periods) taken.
    pub step: u64,
}

impl<C: Controller> ClosedLoop<C> {
    /// A run at `t = 0`: the fingers at rest at the reference's start.
    pub fn new(p: &Params, controller: C) -> Self {
        let reference = *p.reference();
        let span = (reference.end - reference.start).amax();
        ClosedLoop {
            plant: *p.plant(),
            reference,
            lambda_d: *p.lambda_d(),
            lambda_gain: p.controller().gains.lambda_gain,
            sim: *p.sim(),
            settling_band: if span > 0.0 { 0.02 * span } else { 1e-6 },
            env: Environment::new(*p.disturbance(), *p.noise(), p.sim().seed),
            controller: SampledController::new(controller, p.sim().period),
            plant_state: PlantState::at_rest(reference.start),
            step: 0,
        }
    }

    /// Time of step `k`, s.
    #[inline]
    fn time(&self, k: u64) -> f64 {
        k as f64 * self.sim.period
    }

    #[inline(always)]
    fn sense(&self, t: f64, x: &PlantState, draw: &Draw) -> Sensed {
        let plant = self.plant.eval(x);
        let measurement = Measurement {
            q: x.q + draw.position,
            v: x.v + draw.velocity,
            lambda: plant.lambda + draw.force,
        };
        let truth = Truth {
            z: x.z,
            friction: plant.friction,
        };
        Sensed {
            plant,
            measurement,
            truth,
            setpoint: Setpoint {
                desired: self.reference.at(t),
                lambda_d: self.lambda_d,
            },
        }
    }

    /// Joined right-hand side (continuous mode).
    #[inline(always)]
    fn joined_rate(
        &self,
        t: f64,
        x: &(PlantState, C::State),
        draw: &Draw,
    ) -> (PlantState, C::State) {
        let s = self.sense(t, &x.0, draw);
        let (cmd, xc_dot) =
            self.controller
                .controller
                .evaluate(&x.1, &s.measurement, &s.truth, &s.setpoint);
        (self.plant_rate(t, &x.0, &s.plant, &cmd.tau, draw), xc_dot)
    }

    #[inline(always)]
    fn plant_rate(
        &self,
        t: f64,
        x: &PlantState,
        e: &PlantEval,
        tau: &Vector6,
        draw: &Draw,
    ) -> PlantState {
        self.plant.derivative(x, e, tau, &self.env.tau_d(t, draw))
    }

    /// The true `f(h)` (3.13) at a state, for the log and `rms_nn_error`.
    fn f_true(&self, x: &PlantState, e: &PlantEval, d: &Desired) -> Vector6 {
        f_of_h(
            &e.friction,
            &self.plant.mass,
            &self.lambda_gain,
            &d.a,
            &(x.v - d.v),
        )
    }

    /// Advance one step (or control period) from time `t`; returns the command applied at
    /// its start, with the sensed instant, so the caller can log and measure it.
    fn advance(&mut self, t: f64, draw: &Draw) -> (Command, Sensed) {
        let x = self.plant_state;
        let s = self.sense(t, &x, draw);
        let h = self.sim.period;
        let cmd = match self.sim.mode_is_sampled() {
            false => {
                let xc = self.controller.state;
                let (cmd, xc_dot) =
                    self.controller
                        .controller
                        .evaluate(&xc, &s.measurement, &s.truth, &s.setpoint);
                let k1 = (self.plant_rate(t, &x, &s.plant, &cmd.tau, draw), xc_dot);
                let next = rk4_with_k1(&(x, xc), h, k1, |c, y| self.joined_rate(t + c, y, draw));
                (self.plant_state, self.controller.state) = next;
                cmd
            }
            true => {
                let cmd = self
                    .controller
                    .update(&s.measurement, &s.truth, &s.setpoint);
                let hs = h / f64::from(self.sim.substeps);
                let mut y = x;
                let mut k1 = self.plant_rate(t, &x, &s.plant, &cmd.tau, draw);
                for j in 0..self.sim.substeps {
                    let t0 = t + f64::from(j) * hs;
                    y = rk4_with_k1(&y, hs, k1, |c, y| {
                        self.plant_rate(t0 + c, y, &self.plant.eval(y), &cmd.tau, draw)
                    });
                    k1 = self.plant_rate(t0 + hs, &y, &self.plant.eval(&y), &cmd.tau, draw);
                }
                self.plant_state = y;
                cmd
            }
        };
        (cmd, s)
    }

    /// The command the controller would give now, without stepping (for the last sample).
    fn peek(&self, t: f64, draw: &Draw) -> (Command, Sensed) {
        let s = self.sense(t, &self.plant_state, draw);
        let (cmd, _) = self.controller.controller.evaluate(
            &self.controller.state,
            &s.measurement,
            &s.truth,
            &s.setpoint,
        );
        (cmd, s)
    }

    fn check(&self, t: f64) -> Option<Divergence> {
        let x = &self.plant_state;
        let bad = |v: &Vector6, bound: f64| v.iter().position(|a| a.is_nan() || a.abs() > bound);
        let found = bad(&x.q, POSITION_BOUND)
            .map(|i| (i, Quantity::Position))
            .or_else(|| bad(&x.v, f64::MAX).map(|i| (i, Quantity::Velocity)))
            .or_else(|| bad(&x.z, f64::MAX).map(|i| (i, Quantity::Bristle)))
            .or_else(|| {
                self.controller
                    .state
                    .first_non_finite()
                    .map(|i| (i % crate::AXES, Quantity::Controller))
            });
        found.map(|(axis, quantity)| {
            let finite = match quantity {
                Quantity::Position => x.q.get(axis).is_some_and(|q| q.is_finite()),
                _ => false,
            };
            Divergence {
                t,
                axis,
                quantity,
                reason: if finite {
                    Reason::OutOfBounds
                } else {
                    Reason::NotFinite
                },
            }
        })
    }

    /// Run to the end (or until `keep_going` returns false, polled about every
    /// [`POLL_EVERY`] plant steps, or until the state, the command or `f(h)` stops being
    /// finite), logging `t = 0` and every `log_every`-th step.
    pub fn run<S: Sink>(&mut self, sink: &mut S, mut keep_going: impl FnMut() -> bool) -> Outcome {
        let mut acc = MetricsAccumulator::new(self.settling_band);
        let log_every = u64::from(self.sim.log_every);
        let mut interrupted = false;
        let mut divergence;
        // Poll after about POLL_EVERY plant RK4 steps, whatever the substeps.
        let poll_every = (POLL_EVERY / u64::from(self.sim.substeps)).max(1);
        loop {
            let k = self.step;
            let t = self.time(k);
            let x = self.plant_state;
            let weights_norm = self
                .controller
                .controller
                .weights_norm(&self.controller.state);
            let draw = self.env.draw();
            let last = k >= self.sim.steps;
            let (cmd, s) = if last {
                self.peek(t, &draw)
            } else {
                self.advance(t, &draw)
            };
            let d = &s.setpoint.desired;
            let f_true = self.f_true(&x, &s.plant, d);
            // A finite state can still give a non-finite command or f(h): stop before it
            // reaches the log or the metrics.
            divergence = sample_divergence(t, &cmd, &f_true);
            if divergence.is_some() {
                break;
            }
            let e = x.q - d.q;
            let penetration = self.plant.contact.penetration(&x.q);
            acc.observe(&Observation {
                t,
                e: &e,
                lambda: &s.plant.lambda,
                lambda_d: &self.lambda_d,
                penetration: &penetration,
                nn_error: &(f_true - cmd.f_hat),
            });
            if k % log_every == 0 {
                sink.record(&Record {
                    t,
                    q: x.q,
                    q_des: d.q,
                    v: x.v,
                    v_des: d.v,
                    z: x.z,
                    force: s.plant.lambda,
                    force_des: self.lambda_d,
                    command: cmd,
                    f_true,
                    weights_norm,
                });
            }
            if last {
                break;
            }
            self.step += 1;
            divergence = self.check(self.time(self.step));
            if divergence.is_some() {
                break;
            }
            if self.step % poll_every == 0 && !keep_going() {
                interrupted = true;
                break;
            }
        }
        Outcome {
            metrics: acc.metrics(),
            divergence,
            interrupted,
            steps: self.step,
        }
    }
}

impl SimParams {
    #[inline]
    fn mode_is_sampled(&self) -> bool {
        self.mode == Mode::Sampled
    }
}
