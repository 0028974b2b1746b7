//! The firmware loop's digest: what a C program computes through the C API (the
//! `gripcore-c` crate; `examples/c/firmware_loop.c`), here with the core's Rust API.
//!
//! For pd, pid and the critic (the identity basis with the logistic squash, and the
//! sigmoid basis with the tanh squash), each from the defaults with a 2 s path and 3 s of
//! ticks at the control rate: every tick read the simulated gripper, update the sampled
//! controller (the critic's `z` from its observer) with the setpoint at `t = k * period`,
//! then step the gripper one period holding the torque. The digest is FNV-1a over the bits
//! of every tick's measurement (`q`, `v`, `lambda`) and command (`tau`, `pd`, `nn`,
//! `robust`, `force`), in that order.

use crate::Digest;
use gripcore::control::critic::{Basis, Squash};
use gripcore::control::sampled::SampledController;
use gripcore::control::{Command, Controller, ControllerKind, Measurement, Setpoint};
use gripcore::plant::{Plant, Simulated};
use gripcore::sim::Mode;
use gripcore::{Config, Params};

/// The laws of the firmware digest, in its order.
pub const LAWS: [(ControllerKind, Basis, Squash); 4] = [
    (ControllerKind::Pd, Basis::Identity, Squash::Logistic),
    (ControllerKind::Pid, Basis::Identity, Squash::Logistic),
    (ControllerKind::Critic, Basis::Identity, Squash::Logistic),
    (ControllerKind::Critic, Basis::Sigmoid, Squash::Tanh),
];

fn run<C: Controller + Copy>(p: &Params, law: C, d: &mut Digest) {
    let period = p.sim().period;
    let mut controller = SampledController::new(law, period);
    let mut hw = Simulated::at_rest(*p.plant(), p.reference().start, p.sim().substeps);
    for k in 0..p.sim().steps {
        let r = hw.read();
        let m = Measurement {
            q: r.q,
            v: r.v,
            lambda: r.lambda,
        };
        let s = Setpoint {
            desired: p.reference().at(k as f64 * period),
            lambda_d: *p.lambda_d(),
        };
        let c: Command = controller.update(&m, &s);
        for v in [
            &m.q, &m.v, &m.lambda, &c.tau, &c.pd, &c.nn, &c.robust, &c.force,
        ] {
            v.iter().for_each(|&x| d.add(x));
        }
        hw.step(&c.tau, period);
    }
}

/// The digest of the firmware loops of [`LAWS`].
pub fn firmware_digest() -> u64 {
    let mut d = Digest::new();
    for (kind, basis, squash) in LAWS {
        let mut c = Config::default();
        c.controller.kind = kind;
        c.controller.basis = basis;
        c.controller.squash = squash;
        c.reference.duration = 2.0;
        c.sim.t_end = 3.0;
        c.sim.mode = Mode::Sampled;
        let p = c.validate().unwrap();
        let laws = p.controller();
        match kind {
            ControllerKind::Pd => run(&p, laws.pd(), &mut d),
            ControllerKind::Pid => run(&p, laws.pid(), &mut d),
            _ => run(&p, laws.critic().embedded(), &mut d),
        }
    }
    d.0
}
