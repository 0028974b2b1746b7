//! What a firmware engineer needs to know before embedding the core: no allocation in a
//! step, the controller's size, and an f32 build that tracks the f64 one.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)] // test helpers: known-valid configs, logs they just filled

use gripcore::control::critic::{CriticState, ZSource};
use gripcore::control::sampled::SampledController;
use gripcore::control::scalar::InScalar;
use gripcore::control::{Controller, ControllerKind, Measurement, Setpoint};
use gripcore::integrate::rk4;
use gripcore::plant::PlantState;
use gripcore::sim::log::{Log, NullSink};
use gripcore::sim::{ClosedLoop, Mode};
use gripcore::Config;
use gripcore::{Params, Vector6};

fn case2(mode: Mode) -> Params {
    let mut c = Config::default();
    c.controller.kind = ControllerKind::Critic;
    c.controller.z_source = ZSource::Observer; // firmware has no true z
    c.sim.mode = mode;
    c.validate().unwrap()
}

/// 100,000 control updates and plant steps allocate nothing.
#[test]
fn control_updates_and_plant_steps_do_not_allocate() {
    let p = case2(Mode::Sampled);
    let plant = *p.plant();
    let mut ctrl = SampledController::new(p.controller().critic(), 1e-3);
    let mut x = PlantState::at_rest(p.reference().start);
    let info = allocation_counter::measure(|| {
        for k in 0..100_000u32 {
            let t = f64::from(k) * 1e-3;
            let e = plant.eval(&x);
            let m = Measurement {
                q: x.q,
                v: x.v,
                lambda: e.lambda,
            };
            let s = Setpoint {
                desired: p.reference().at(t % 12.0),
                lambda_d: *p.lambda_d(),
            };
            let cmd = ctrl.update(&m, &s);
            x = rk4(&x, 1e-3, |_, y| {
                plant.derivative(y, &plant.eval(y), &cmd.tau, &Vector6::zeros())
            });
        }
    });
    assert_eq!(info.count_total, 0, "{info:?}");
    assert!(x.q.iter().all(|q| q.is_finite()));
}

/// A whole closed-loop run with a sink that stores nothing allocates nothing either.
#[test]
fn a_closed_loop_run_does_not_allocate() {
    for mode in [Mode::Continuous, Mode::Sampled] {
        let p = case2(mode);
        let mut sim = ClosedLoop::new(&p, p.controller().critic());
        let info = allocation_counter::measure(|| {
            let out = sim.run(&mut NullSink, || true);
            assert!(out.divergence.is_none());
        });
        assert_eq!(info.count_total, 0, "{mode:?}: {info:?}");
    }
}

/// The sizes a firmware engineer budgets for (printed; the docs quote them).
#[test]
fn sizes_in_memory() {
    let p = case2(Mode::Sampled);
    let c64 = SampledController::new(p.controller().critic(), 1e-3);
    let c32 = SampledController::new(p.controller().critic().cast::<f32>(), 1e-3);
    let s64 = core::mem::size_of_val(&c64);
    let s32 = core::mem::size_of_val(&c32);
    println!(
        "SampledController<Critic<f64>>: {s64} bytes (state {} bytes)",
        core::mem::size_of::<CriticState<f64>>()
    );
    println!(
        "SampledController<Critic<f32>>: {s32} bytes (state {} bytes)",
        core::mem::size_of::<CriticState<f32>>()
    );
    println!(
        "PlantState: {} bytes; RK4 step of the plant holds 4 stages + 1 trial state: {} bytes",
        core::mem::size_of::<PlantState>(),
        5 * core::mem::size_of::<PlantState>()
    );
    assert_eq!(core::mem::size_of::<CriticState<f64>>(), (24 * 6 + 18) * 8);
    assert_eq!(core::mem::size_of::<CriticState<f32>>(), (24 * 6 + 18) * 4);
    assert!(s32 < s64);
}

fn final_log<C: Controller>(p: &Params, c: C) -> Log {
    let mut log = Log::with_capacity(p.sim().log_len());
    let out = ClosedLoop::new(p, c).run(&mut log, || true);
    assert!(out.divergence.is_none());
    log
}

/// The critic in f32 tracks the f64 one on paper Case 2 (sampled at 1 kHz, observer z).
/// Measured: the largest difference of q over the 12 s run is 9.4e-11 m (finger paths of
/// 13-48 mm) and of the torque 3.3e-6 N; the test allows 1e-8 m.
#[test]
fn f32_critic_tracks_the_f64_critic() {
    let p = case2(Mode::Sampled);
    let a = final_log(&p, p.controller().critic());
    let b = final_log(&p, InScalar::new(p.controller().critic().cast::<f32>()));
    let dq =
        a.q.iter()
            .zip(&b.q)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
    let dtau = a
        .tau
        .iter()
        .zip(&b.tau)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    println!("f32 vs f64 critic, Case 2: max |dq| = {dq:e} m, max |dtau| = {dtau:e} N");
    assert!(dq > 0.0, "the f32 controller must actually round");
    assert!(dq < 1e-8, "max |dq| = {dq} m");
}
