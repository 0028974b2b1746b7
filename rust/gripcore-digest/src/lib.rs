//! A firmware build computes the simulator's numbers: the same closed-loop trajectories,
//! bit for bit, with and without the core's `std` feature.
//!
//! `.ci/run` runs this crate's binary twice, as `cargo run -p gripcore-digest` (the core
//! without `std`, as a firmware build has it: `nalgebra` and `num-traits` on `libm`) and
//! with `--features std`, and fails when the two digests differ. It is a crate of its own,
//! without dev-dependencies, because the core's dev-dependencies (criterion, proptest)
//! turn on `num-traits/std` and would give its no_std test build the C library's maths.
//! Before the core had its own `exp`, the two digests differed (glibc's `exp` against
//! `libm`'s: about 7 % of arguments differ by an ulp).
#![no_std]
#![forbid(unsafe_code)]
#![allow(clippy::new_without_default)]
use gripcore::control::critic::{Basis, Squash};
use gripcore::control::law::WithController;
use gripcore::control::{Controller, ControllerKind};
use gripcore::sim::{ClosedLoop, Mode, Step};
use gripcore::{Config, Params};

pub mod firmware;
pub use firmware::firmware_digest;

/// FNV-1a (64-bit) over the bits of every sample's state, torque parts and weights' norm.
pub struct Digest(pub u64);

impl Digest {
    /// FNV-1a's offset basis.
    pub fn new() -> Self {
        Digest(0xcbf2_9ce4_8422_2325)
    }

    /// One more value: its 8 bytes, little-endian.
    pub fn add(&mut self, x: f64) {
        for byte in x.to_bits().to_le_bytes() {
            self.0 = (self.0 ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
}

struct Run<'a>(&'a Params, &'a mut Digest);

impl WithController for Run<'_> {
    type Output = ();
    fn with<C: Controller + Copy>(self, controller: C) {
        let mut sim = ClosedLoop::new(self.0, controller);
        while let Step::Advanced(record) = sim.step() {
            let c = &record.command;
            for v in [&record.q, &record.v, &record.z, &c.tau, &c.nn, &c.robust] {
                v.iter().for_each(|&x| self.1.add(x));
            }
            self.1.add(record.weights_norm);
        }
    }
}

/// The default config with a 2 s path and a 3 s run: every law, both modes, and the critic
/// with the sigmoid basis and the tanh squash, which reach `exp` and `tanh` at every stage.
pub fn digest() -> u64 {
    let mut d = Digest::new();
    let kinds = [
        ControllerKind::Pd,
        ControllerKind::Pid,
        ControllerKind::Exact,
        ControllerKind::Critic,
    ];
    for mode in [Mode::Continuous, Mode::Sampled] {
        for (kind, basis, squash) in kinds
            .map(|k| (k, Basis::Identity, Squash::Logistic))
            .into_iter()
            .chain([(ControllerKind::Critic, Basis::Sigmoid, Squash::Tanh)])
        {
            let mut c = Config::default();
            c.controller.kind = kind;
            c.controller.basis = basis;
            c.controller.squash = squash;
            c.reference.duration = 2.0;
            c.sim.t_end = 3.0;
            c.sim.mode = mode;
            let p = c.validate().unwrap();
            p.controller().dispatch(Run(&p, &mut d));
        }
    }
    d.0
}
