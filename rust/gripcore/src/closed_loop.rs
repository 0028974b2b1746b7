//! The closed loop: plant, controller, reference and environment, stepped at a fixed rate.
//!
//! - `continuous`: one RK4 step of the joined state `[plant; controller]`, the torque
//!   re-evaluated at every stage. With [`Switches::Locate`] (the default) the sides of
//!   the contacts and of the path's end are frozen over a step and every crossing inside
//!   it is located and met, so RK4 keeps fourth order across them.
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

/// The discrete side of each switch, frozen over a step when switches are located.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Modes {
    /// Which axes touch the object.
    pub touching: [bool; crate::AXES],
    /// Whether the reference is still travelling.
    pub moving: bool,
}

/// Most switches met inside one step (a contact on each axis and the path end, twice).
const MAX_SWITCHES_PER_STEP: usize = 14;

/// Regula falsi (Illinois) iterations that locate a contact inside a step.
const LOCATE_ITERATIONS: usize = 60;

/// A contact is located to this fraction of the step.
const LOCATE_TOLERANCE: f64 = 1e-12;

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

/// The joined state of plant and controller (continuous mode).
type Joined<C> = (PlantState, <C as Controller>::State);

/// A root of `g` in `[a, b]`, where `g(a)` and `g(b)` lie on the two sides of 0 (`> 0` or
/// not), by regula falsi (Illinois) to a bracket of `tol`.
fn locate(
    mut g: impl FnMut(f64) -> f64,
    (mut a, mut ga): (f64, f64),
    (mut b, mut gb): (f64, f64),
    tol: f64,
) -> f64 {
    let (mut a_stale, mut b_stale) = (0, 0);
    for _ in 0..LOCATE_ITERATIONS {
        if b - a <= tol {
            break;
        }
        // Illinois: halve the weight of an end that has stayed put twice.
        let wa = if a_stale >= 2 { 0.5 * ga } else { ga };
        let wb = if b_stale >= 2 { 0.5 * gb } else { gb };
        let mut c = b - wb * (b - a) / (wb - wa);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let gc = g(c);
        if (gc > 0.0) == (ga > 0.0) {
            (a, ga, a_stale, b_stale) = (c, gc, 0, b_stale + 1);
        } else {
            (b, gb, b_stale, a_stale) = (c, gc, 0, a_stale + 1);
        }
    }
    0.5 * (a + b)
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
    /// The sides of the switches, frozen over a step (continuous mode, `Locate`).
    pub modes: Modes,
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
            modes: Modes {
                touching: p.plant().contact.touching(&reference.start),
                moving: reference.duration > 0.0,
            },
            step: 0,
        }
    }

    /// The sides a step from `t` starts on: the carried ones when switches are located
    /// (a path that ended exactly at `t` has stopped), else those of the state.
    #[inline]
    fn modes_now(&self, locate: bool, t: f64, q: &Vector6) -> Modes {
        if locate {
            Modes {
                moving: self.modes.moving && t < self.reference.duration,
                ..self.modes
            }
        } else {
            self.modes_of(t, q)
        }
    }

    /// The sides of the switches at a state: what a stage sees when they are not frozen.
    #[inline]
    fn modes_of(&self, t: f64, q: &Vector6) -> Modes {
        Modes {
            touching: self.plant.contact.touching(q),
            moving: t < self.reference.duration,
        }
    }

    /// Time of step `k`, s.
    #[inline]
    fn time(&self, k: u64) -> f64 {
        k as f64 * self.sim.period
    }

    #[inline(always)]
    fn sense(&self, t: f64, x: &PlantState, draw: &Draw, modes: &Modes) -> Sensed {
        let mut plant = self.plant.eval(x);
        let (lambda, sensed) = self.plant.contact.force_on_side(&x.q, &modes.touching);
        plant.lambda = lambda;
        let measurement = Measurement {
            q: x.q + draw.position,
            v: x.v + draw.velocity,
            lambda: sensed + draw.force,
        };
        let truth = Truth {
            z: x.z,
            friction: plant.friction,
        };
        let setpoint = Setpoint {
            desired: self.reference.at_phase(t, modes.moving),
            lambda_d: self.lambda_d,
        };
        Sensed {
            plant,
            measurement,
            truth,
            setpoint,
        }
    }

    /// Joined right-hand side (continuous mode), on the frozen sides if given.
    #[inline(always)]
    fn joined_rate(&self, t: f64, x: &Joined<C>, draw: &Draw, frozen: Option<&Modes>) -> Joined<C> {
        let modes = frozen.copied().unwrap_or_else(|| self.modes_of(t, &x.0.q));
        let s = self.sense(t, &x.0, draw, &modes);
        let (cmd, xc_dot) =
            self.controller
                .controller
                .evaluate(&x.1, &s.measurement, &s.truth, &s.setpoint);
        (self.plant_rate(t, &x.0, &s.plant, &cmd.tau, draw), xc_dot)
    }

    /// One RK4 step of the joined state on frozen sides.
    #[inline]
    fn frozen_step(&self, t: f64, h: f64, x: &Joined<C>, draw: &Draw, modes: &Modes) -> Joined<C> {
        crate::integrate::rk4(x, h, |c, y| self.joined_rate(t + c, y, draw, Some(modes)))
    }

    /// Meet the switches inside the step `x -> full` of length `h` from `t` (taken on the
    /// sides `modes`): while the step ends on another side of a switch, locate the first
    /// crossing, step to it, flip that side and take the rest of the step.
    fn meet_switches(
        &self,
        mut t: f64,
        mut h: f64,
        mut x: Joined<C>,
        mut full: Joined<C>,
        draw: &Draw,
        mut modes: Modes,
    ) -> (Joined<C>, Modes) {
        let contact = self.plant.contact;
        for _ in 0..MAX_SWITCHES_PER_STEP {
            let end = contact.touching(&full.0.q);
            let path_ends = modes.moving && self.reference.duration < t + h;
            if end == modes.touching && !path_ends {
                break;
            }
            // The first crossing: the path's end is known; a contact is located.
            let path_at = if path_ends {
                (self.reference.duration - t).max(0.0)
            } else {
                f64::INFINITY
            };
            let mut at = [f64::INFINITY; crate::AXES];
            for (i, tau) in at.iter_mut().enumerate() {
                if end.get(i) == modes.touching.get(i) {
                    continue;
                }
                let (Some(&qs), Some(&q0), Some(&q1)) =
                    (contact.points.get(i), x.0.q.get(i), full.0.q.get(i))
                else {
                    continue;
                };
                let g = |tau: f64| {
                    self.frozen_step(t, tau, &x, draw, &modes)
                        .0
                        .q
                        .get(i)
                        .map_or(0.0, |q| q - qs)
                };
                // Already across at the start (the last step ended on the switch): now.
                *tau = if (q0 > qs) == (q1 > qs) {
                    0.0
                } else {
                    locate(g, (0.0, q0 - qs), (h, q1 - qs), LOCATE_TOLERANCE * h)
                };
            }
            let first = at.iter().copied().fold(path_at, f64::min).min(h);
            if first > 0.0 {
                x = self.frozen_step(t, first, &x, draw, &modes);
            }
            (t, h) = (t + first, h - first);
            // Flip every side that switches here.
            let here = first + 2.0 * LOCATE_TOLERANCE * (h + first);
            modes.moving = modes.moving && path_at > here;
            for ((side, &tau), &is) in modes.touching.iter_mut().zip(at.iter()).zip(end.iter()) {
                if tau <= here {
                    *side = is;
                }
            }
            full = self.frozen_step(t, h, &x, draw, &modes);
        }
        (full, modes)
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
        let h = self.sim.period;
        let locate = self.sim.switches == Switches::Locate && !self.sim.mode_is_sampled();
        let modes = self.modes_now(locate, t, &x.q);
        let s = self.sense(t, &x, draw, &modes);
        let cmd = match self.sim.mode_is_sampled() {
            false => {
                let xc = self.controller.state;
                let (cmd, xc_dot) =
                    self.controller
                        .controller
                        .evaluate(&xc, &s.measurement, &s.truth, &s.setpoint);
                let k1 = (self.plant_rate(t, &x, &s.plant, &cmd.tau, draw), xc_dot);
                let frozen = locate.then_some(&modes);
                let next = rk4_with_k1(&(x, xc), h, k1, |c, y| {
                    self.joined_rate(t + c, y, draw, frozen)
                });
                let (next, modes) = if locate {
                    self.meet_switches(t, h, (x, xc), next, draw, modes)
                } else {
                    (next, modes)
                };
                (self.plant_state, self.controller.state) = next;
                self.modes = modes;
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
        let locate = self.sim.switches == Switches::Locate && !self.sim.mode_is_sampled();
        let modes = self.modes_now(locate, t, &self.plant_state.q);
        let s = self.sense(t, &self.plant_state, draw, &modes);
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
