//! gripcore's sampled loop over any [`Plant`]: the reference, the controller at the
//! control rate, sensor noise, the metrics and the divergence checks of
//! [`ClosedLoop`](super::ClosedLoop)'s `sampled` mode, with the plant behind the trait (a
//! physics engine's, hardware, or gripcore's own [`Simulated`](crate::plant::Simulated)).
//!
//! Every period it reads the sensors, updates the controller, then steps the plant holding
//! the torque for the period: read, update, step, in that order (an extra tick of sensor
//! delay would destabilise the force loop in contact). With
//! [`Simulated`](crate::plant::Simulated) as the plant and no disturbance it is the
//! `sampled` mode of [`ClosedLoop`](super::ClosedLoop) to the last bit.
//!
//! What a plant cannot give: its [`Plant::internals`] (the bristle state `z` and the
//! friction) are logged as NaN when it says nothing, and so are `f(h)` and the NN error.
//! A disturbance `tau_d(t)` is held over the period with the torque: the plant is given
//! `tau - tau_d(t_k)`.

use super::closed_loop::Step;
use super::disturbance::Environment;
use super::divergence::{controller_fault, divergence_at, first_bad, sample_divergence};
use super::log::{Record, Sink};
use super::params::{Params, SimParams};
use super::reference::Reference;
use super::run::{drive, Outcome, Stepper};
use crate::control::sampled::{tick, SampledController};
use crate::control::{f_of_h, Command, Controller, Measurement, Setpoint, Truth};
use crate::error::{Divergence, Quantity, POSITION_BOUND};
use crate::plant::{Contact, Plant};
use crate::Vector6;

/// gripcore's sampled loop around an external plant.
#[derive(Debug, Clone)]
pub struct PlantLoop<C: Controller, P: Plant> {
    /// The plant.
    pub plant: P,
    /// The controller and its state.
    pub controller: SampledController<C>,
    reference: Reference,
    lambda_d: Vector6,
    lambda_gain: Vector6,
    mass: Vector6,
    contact: Contact,
    sim: SimParams,
    settling_band: f64,
    env: Environment,
    /// Control periods taken.
    pub taken: u64,
}

impl<C: Controller, P: Plant> PlantLoop<C, P> {
    /// A run at `t = 0` from wherever `plant` is. The timing is the config's: `sim.steps`
    /// periods of `sim.period` s (in `continuous` mode, steps of `sim.dt` with the
    /// controller updated every step).
    pub fn new(p: &Params, controller: C, plant: P) -> Self {
        let reference = *p.reference();
        let span = (reference.end - reference.start).amax();
        PlantLoop {
            plant,
            controller: SampledController::new(controller, p.sim().period),
            reference,
            lambda_d: *p.lambda_d(),
            lambda_gain: p.controller().gains.lambda_gain,
            mass: p.plant().mass,
            contact: p.plant().contact,
            sim: *p.sim(),
            settling_band: if span > 0.0 { 0.02 * span } else { 1e-6 },
            env: Environment::new(*p.disturbance(), *p.noise(), p.sim().seed),
            taken: 0,
        }
    }

    /// Time of period `k`, s: the closed loop's grid, `k * period`, ending at `t_end`
    /// exactly when it is not a whole number of periods.
    #[inline]
    fn time(&self, k: u64) -> f64 {
        self.sim.time(k)
    }

    fn check(&self, t: f64) -> Option<Divergence> {
        let r = self.plant.read();
        let found = first_bad(&r.q, POSITION_BOUND)
            .map(|i| (i, Quantity::Position))
            .or_else(|| first_bad(&r.v, f64::MAX).map(|i| (i, Quantity::Velocity)))
            .or_else(|| first_bad(&r.lambda, f64::MAX).map(|i| (i, Quantity::Force)))
            .or_else(|| {
                self.plant
                    .internals()
                    .and_then(|x| first_bad(&x.z, f64::MAX))
                    .map(|i| (i, Quantity::Bristle))
            })
            .or_else(|| controller_fault(&self.controller.controller, &self.controller.state));
        found.map(|fault| divergence_at(t, fault, &r.q))
    }

    /// One control period: read the sensors, update the controller, step the plant under
    /// the held torque. At the end of the run it samples the last instant without
    /// stepping, as often as it is called.
    pub fn step(&mut self) -> Step {
        let k = self.taken;
        let t = self.time(k);
        let reading = self.plant.read();
        let internals = self.plant.internals();
        let weights_norm = self
            .controller
            .controller
            .weights_norm(&self.controller.state);
        let draw = self.env.draw();
        let last = k >= self.sim.steps;
        let h = self.sim.step_length(k);
        let measurement = Measurement {
            q: reading.q + draw.position,
            v: reading.v + draw.velocity,
            lambda: reading.lambda + draw.force,
        };
        let truth = internals.unwrap_or_else(Truth::unknown);
        let setpoint = Setpoint {
            desired: self.reference.at(t),
            lambda_d: self.lambda_d,
        };
        let cmd: Command = if last {
            self.controller
                .controller
                .evaluate(&self.controller.state, &measurement, &truth, &setpoint)
                .0
        } else {
            // The last period may be shorter (t_end not a whole number of them): the
            // controller's Euler step is as long as the period it holds for.
            let c = &mut self.controller;
            tick(
                &c.controller,
                &mut c.state,
                h,
                &measurement,
                &truth,
                &setpoint,
            )
        };
        let d = &setpoint.desired;
        let nan = Vector6::repeat(f64::NAN);
        let f_true = internals.map_or(nan, |x| {
            f_of_h(
                &x.friction,
                &self.mass,
                &self.lambda_gain,
                &d.a,
                &(reading.v - d.v),
            )
        });
        let record = Record {
            t,
            q: reading.q,
            q_des: d.q,
            v: reading.v,
            v_des: d.v,
            z: internals.map_or(nan, |x| x.z),
            force: reading.lambda,
            force_des: self.lambda_d,
            command: cmd,
            f_true,
            weights_norm,
        };
        if let Some(divergence) = sample_divergence(&record, internals.is_some()) {
            return Step::Diverged(None, divergence);
        }
        if last {
            return Step::Finished(record);
        }
        let tau = cmd.tau - self.env.tau_d(t, &draw);
        self.plant.step(&tau, h);
        self.taken += 1;
        match self.check(self.time(self.taken)) {
            Some(divergence) => Step::Diverged(Some(record), divergence),
            None => Step::Advanced(record),
        }
    }
}

impl<C: Controller, P: Plant> Stepper for PlantLoop<C, P> {
    fn step(&mut self) -> Step {
        PlantLoop::step(self)
    }
    fn taken(&self) -> u64 {
        self.taken
    }
    fn sim(&self) -> &SimParams {
        &self.sim
    }
    fn contact(&self) -> &Contact {
        &self.contact
    }
    fn settling_band(&self) -> f64 {
        self.settling_band
    }
}

impl<C: Controller, P: Plant> PlantLoop<C, P> {
    /// Run to the end: [`drive`] over this loop, as [`ClosedLoop::run`](super::ClosedLoop::run).
    pub fn run<S: Sink>(&mut self, sink: &mut S, keep_going: impl FnMut() -> bool) -> Outcome {
        drive(self, sink, keep_going)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::critic::ZSource;
    use crate::control::law::WithController;
    use crate::control::ControllerKind;
    use crate::plant::Simulated;
    use crate::sim::{ClosedLoop, Mode};
    use crate::Config;

    struct Compare<'a>(&'a Params);

    impl WithController for Compare<'_> {
        type Output = u64;
        fn with<C: Controller + Copy>(self, controller: C) -> u64 {
            let p = self.0;
            let plant = Simulated::at_rest(*p.plant(), p.reference().start, p.sim().substeps);
            let mut a = ClosedLoop::new(p, controller);
            let mut b = PlantLoop::new(p, controller, plant);
            let mut n = 0;
            loop {
                let (x, y) = (a.step(), b.step());
                assert_eq!(x, y, "at period {n}");
                n += 1;
                if !matches!(x, Step::Advanced(_)) {
                    return n;
                }
            }
        }
    }

    /// With gripcore's own plant the loop is the sampled mode of the closed loop, bit for
    /// bit, for every law (the true `z` and friction come through `internals`).
    #[test]
    fn with_the_simulated_plant_it_is_the_sampled_closed_loop() {
        for kind in [
            ControllerKind::Pd,
            ControllerKind::Pid,
            ControllerKind::Exact,
            ControllerKind::Critic,
        ] {
            for z in [ZSource::True, ZSource::Observer] {
                let mut cfg = Config::default();
                cfg.controller.kind = kind;
                cfg.controller.z_source = z;
                cfg.sim.mode = Mode::Sampled;
                for t_end in [2.0, 0.0125] {
                    cfg.sim.t_end = t_end;
                    cfg.noise.force = Vector6::repeat(0.01);
                    let p = cfg.validate().unwrap();
                    let n = p.controller().dispatch(Compare(&p));
                    assert_eq!(n, p.sim().steps + 1);
                }
            }
        }
    }

    /// Both loops run through one `drive`: the same log (the last sample too, off the
    /// `log_every` grid) and the same outcome.
    #[cfg(feature = "std")]
    #[test]
    fn run_logs_and_measures_as_the_closed_loop() {
        let mut cfg = Config::default();
        cfg.sim.mode = Mode::Sampled;
        cfg.sim.t_end = 1.0;
        cfg.sim.log_every = 7;
        let p = cfg.validate().unwrap();
        let plant = Simulated::at_rest(*p.plant(), p.reference().start, p.sim().substeps);
        let (mut la, mut lb) = (
            crate::sim::log::Log::with_capacity(p.sim().log_len()),
            crate::sim::log::Log::with_capacity(p.sim().log_len()),
        );
        let a = ClosedLoop::new(&p, p.controller().pd()).run(&mut la, || true);
        let b = PlantLoop::new(&p, p.controller().pd(), plant).run(&mut lb, || true);
        assert_eq!(a, b);
        assert_eq!(la.t, lb.t);
        assert_eq!(la.q, lb.q);
        assert_eq!(la.t.last().copied(), Some(1.0));
        assert_eq!(la.len(), p.sim().log_len());
    }

    /// A plant that goes bad is reported, not propagated.
    #[test]
    fn a_plant_that_goes_bad_diverges() {
        struct Bad(u32);
        impl Plant for Bad {
            fn read(&self) -> crate::plant::Measurement {
                let x = if self.0 > 3 { f64::NAN } else { 0.0 };
                crate::plant::Measurement {
                    q: Vector6::zeros(),
                    v: Vector6::zeros(),
                    lambda: Vector6::repeat(x),
                }
            }
            fn step(&mut self, _: &Vector6, _: f64) {
                self.0 += 1;
            }
        }
        let mut cfg = Config::default();
        cfg.controller.kind = ControllerKind::Pd;
        cfg.sim.mode = Mode::Sampled;
        let p = cfg.validate().unwrap();
        let mut l = PlantLoop::new(&p, p.controller().pd(), Bad(0));
        let out = l.run(&mut crate::sim::log::NullSink, || true);
        let d = out.divergence.unwrap();
        assert_eq!(d.quantity, Quantity::Force);
        assert_eq!(out.steps, 4);
        assert!(out.metrics.rms_nn_error.is_nan());
    }
}
