//! The public step and the `Plant` trait: a loop of gripcore's own plant and the firmware
//! call, tick by tick, is the sampled closed loop to the last bit.
#![allow(clippy::unwrap_used, clippy::panic, missing_docs)]

use gripcore::control::critic::ZSource;
use gripcore::control::sampled::SampledController;
use gripcore::control::{ControllerKind, Measurement, Setpoint};
use gripcore::plant::{Plant, Simulated};
use gripcore::sim::log::Log;
use gripcore::sim::{ClosedLoop, Mode, Step};
use gripcore::Config;

#[test]
fn a_loop_of_plant_and_controller_is_the_sampled_closed_loop() {
    let mut cfg = Config::default();
    cfg.controller.kind = ControllerKind::Critic;
    cfg.controller.z_source = ZSource::Observer;
    cfg.sim.mode = Mode::Sampled;
    cfg.sim.t_end = 11.0;
    let p = cfg.validate().unwrap();
    let period = p.sim().period;
    let mut sim = ClosedLoop::new(&p, p.controller().critic());
    let mut plant = Simulated::at_rest(*p.plant(), p.reference().start, p.sim().substeps);
    let mut ctl = SampledController::new(p.controller().critic(), period);
    let mut ticks = 0;
    loop {
        let k = sim.taken;
        let r = plant.read();
        match sim.step() {
            Step::Advanced(sample) => {
                assert_eq!((r.q, r.v, r.lambda), (sample.q, sample.v, sample.force));
                let m = Measurement {
                    q: r.q,
                    v: r.v,
                    lambda: r.lambda,
                };
                let s = Setpoint {
                    desired: p.reference().at(k as f64 * period),
                    lambda_d: *p.lambda_d(),
                };
                let cmd = ctl.update(&m, &s);
                assert_eq!(cmd, sample.command, "tick {k}");
                plant.step(&cmd.tau, period);
                ticks += 1;
            }
            Step::Finished(sample) => {
                assert_eq!((r.q, r.v), (sample.q, sample.v));
                break;
            }
            Step::Diverged(_, d) => panic!("{d}"),
        }
    }
    assert_eq!(ticks, 11_000);
    // Every finger reached the object, so the comparison crossed the contact switch.
    assert!(
        plant.read().lambda.iter().all(|&l| l > 0.0),
        "{:?}",
        plant.read().lambda
    );
}

/// `run` is a loop over `step`: the same samples, logged every `log_every` steps and at
/// the end.
#[test]
fn run_logs_what_step_gives() {
    let mut cfg = Config::default();
    cfg.sim.t_end = 2.0;
    cfg.sim.log_every = 7;
    let p = cfg.validate().unwrap();
    let mut log = Log::with_capacity(p.sim().log_len());
    let outcome = gripcore::sim::run(&p, &mut log, || true);
    let mut sim = ClosedLoop::new(&p, p.controller().pd());
    let mut stepped = Vec::new();
    loop {
        let k = sim.taken;
        let (sample, more) = match sim.step() {
            Step::Advanced(s) => (s, true),
            Step::Finished(s) => (s, false),
            Step::Diverged(_, d) => panic!("{d}"),
        };
        if k % 7 == 0 || !more {
            stepped.push(sample);
        }
        if !more {
            break;
        }
    }
    assert_eq!(outcome.steps, sim.taken);
    assert_eq!(log.len(), stepped.len());
    for (i, s) in stepped.iter().enumerate() {
        assert_eq!(log.t[i], s.t);
        assert_eq!(&log.q[6 * i..6 * i + 6], s.q.as_slice());
        assert_eq!(&log.tau[6 * i..6 * i + 6], s.command.tau.as_slice());
    }
}
