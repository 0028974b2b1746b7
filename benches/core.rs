//! criterion benches of the core: one control update, one plant RK4 step, and the whole
//! 12 s paper Case 2 run with the critic (continuous at dt = 1 ms; sampled at 1 kHz with
//! 10 plant substeps). `cargo bench`; divide the closed-loop times by 12 000 for a step.
#![allow(missing_docs, clippy::expect_used)] // a bench binary: criterion macros, a known-valid config

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use gripcore::control::{Controller, ControllerKind, Measurement, Setpoint, Truth};
use gripcore::integrate::rk4;
use gripcore::plant::PlantState;
use gripcore::sim::log::NullSink;
use gripcore::sim::{ClosedLoop, Mode};
use gripcore::Config;
use gripcore::{Params, Vector6};
use std::hint::black_box;

fn params(kind: ControllerKind, mode: Mode) -> Params {
    let mut c = Config::default();
    c.controller.kind = kind;
    c.sim.mode = mode;
    c.validate().expect("the default config is valid")
}

fn inputs() -> (Measurement, Truth, Setpoint) {
    let p = params(ControllerKind::Pd, Mode::Continuous);
    let m = Measurement {
        q: Vector6::repeat(0.01),
        v: Vector6::repeat(3e-3),
        lambda: Vector6::zeros(),
    };
    let truth = Truth {
        z: Vector6::repeat(1e-3),
        friction: Vector6::repeat(0.02),
    };
    (
        m,
        truth,
        Setpoint {
            desired: p.reference().at(3.0),
            lambda_d: *p.lambda_d(),
        },
    )
}

fn step<C: Controller>(c: &mut Criterion, name: &str, ctrl: C) {
    let (m, truth, s) = inputs();
    let x = ctrl.initial_state();
    c.bench_function(&format!("controller_step/{name}"), |b| {
        b.iter(|| {
            black_box(ctrl.evaluate(
                black_box(&x),
                black_box(&m),
                black_box(&truth),
                black_box(&s),
            ))
        })
    });
}

fn controller_step(c: &mut Criterion) {
    let p = params(ControllerKind::Critic, Mode::Continuous);
    step(c, "critic", p.controller().critic());
    step(c, "pd", p.controller().pd());
    step(c, "exact", p.controller().exact());
}

fn plant_rk4_step(c: &mut Criterion) {
    let p = params(ControllerKind::Pd, Mode::Continuous);
    let plant = *p.plant();
    let x = PlantState {
        q: Vector6::repeat(0.02),
        v: Vector6::repeat(4e-3),
        z: Vector6::repeat(1e-3),
    };
    let tau = Vector6::repeat(0.1);
    let tau_d = Vector6::zeros();
    c.bench_function("plant_rk4_step", |b| {
        b.iter(|| {
            black_box(rk4(black_box(&x), 1e-3, |_, y| {
                plant.derivative(y, &plant.eval(y), &tau, &tau_d)
            }))
        })
    });
}

fn closed_loop(c: &mut Criterion) {
    let mut g = c.benchmark_group("closed_loop");
    g.sample_size(20);
    for (name, mode) in [("continuous", Mode::Continuous), ("sampled", Mode::Sampled)] {
        let p = params(ControllerKind::Critic, mode);
        g.bench_with_input(BenchmarkId::from_parameter(name), &p, |b, p| {
            b.iter(|| {
                let mut sim = ClosedLoop::new(p, p.controller().critic());
                black_box(sim.run(&mut NullSink, || true))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, controller_step, plant_rk4_step, closed_loop);
criterion_main!(benches);
