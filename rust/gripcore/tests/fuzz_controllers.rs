//! Property-based fuzzing of the controllers' step: each controller's `evaluate` (Pd, Pid,
//! Exact, Critic; f64 and f32) never panics, and on finite inputs of magnitude at most 1e6
//! (this includes subnormals and 1e-300) gives a finite torque, finite parts and a finite
//! state derivative. Beyond that, products of gains and inputs (Kv * r, W^T phi, phi s^T)
//! legitimately overflow f64 (or f32): only "no panic" is required there.
//!
//! The runs are deterministic (a fixed proptest seed, no failure persistence files).
#![allow(
    clippy::indexing_slicing,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    missing_docs
)]

use gripcore::control::critic::{Basis, CriticState, Weights, ZSource};
use gripcore::control::Desired;
use gripcore::control::{
    Command, Controller, ControllerKind, ForceGate, Measurement, Setpoint, Truth,
};
use gripcore::Config;
use gripcore::{Params, Real, Vec6, Vector6};
use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed};

fn proptest_config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(0x5eed_0005),
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..ProptestConfig::default()
    }
}

// ------------------------------------------------------------------ controllers

/// A finite value of magnitude at most 1e6, with the edges weighted in.
fn moderate() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        2 => proptest::sample::select(vec![0.0, -0.0, 1e6, -1e6, 1e-300, -1e-300, 5e-324, 1e-160, 1.0, -1.0]),
        3 => -1e6..1e6_f64,
        3 => -1.0..1.0_f64,
        1 => -1e-3..1e-3_f64,
    ]
}

/// Any f64 (NaN excluded: inputs are finite or infinite).
fn extreme() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        2 => proptest::sample::select(vec![f64::MAX, f64::MIN, 1e300, -1e300, 1e154, -1e154, 1e-300, f64::INFINITY, f64::NEG_INFINITY]),
        3 => proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO | proptest::num::f64::POSITIVE | proptest::num::f64::NEGATIVE,
        2 => moderate(),
    ]
}

fn vec6(v: impl Strategy<Value = f64> + Clone) -> impl Strategy<Value = Vector6> {
    proptest::array::uniform6(v).prop_map(Vector6::from)
}

#[derive(Debug, Clone)]
struct Inputs {
    m: Measurement,
    truth: Truth,
    s: Setpoint,
    /// Controller states built from these: PID integrals, critic W (24 x 6), rho, z_hat.
    int_r: Vector6,
    int_le: Vector6,
    w: Weights,
    rho: Vector6,
    z_hat: Vector6,
}

fn inputs(v: impl Strategy<Value = f64> + Clone + 'static) -> impl Strategy<Value = Inputs> {
    // Boxed: thirteen unboxed value trees of the extreme-value union made one frame of
    // `new_tree` overflow a test thread's 2 MiB stack in an optimised build.
    let six = || vec6(v.clone()).boxed();
    (
        (six(), six(), six(), six(), six()),
        (six(), six(), six(), six()),
        (six(), six(), six(), six()),
        proptest::collection::vec(v.clone(), 144),
    )
        .prop_map(
            |((q, vel, lambda, z, friction), (dq, dv, da, ld), (int_r, int_le, rho, z_hat), w)| {
                Inputs {
                    m: Measurement { q, v: vel, lambda },
                    truth: Truth { z, friction },
                    s: Setpoint {
                        desired: Desired {
                            q: dq,
                            v: dv,
                            a: da,
                        },
                        lambda_d: ld,
                    },
                    int_r,
                    int_le,
                    w: Weights::from_column_slice(&w),
                    rho,
                    z_hat,
                }
            },
        )
}

#[derive(Debug, Clone)]
struct Variant {
    basis: Basis,
    z_source: ZSource,
    eps: f64,
    gate: ForceGate,
}

fn variants() -> impl Strategy<Value = Variant> {
    use proptest::sample::select;
    (
        select(vec![Basis::Identity, Basis::Tanh, Basis::Sigmoid]),
        select(vec![ZSource::True, ZSource::Observer, ZSource::Zero]),
        select(vec![1e-3, 0.0]),
        select(vec![ForceGate::Contact, ForceGate::Always, ForceGate::Off]),
    )
        .prop_map(|(basis, z_source, eps, gate)| Variant {
            basis,
            z_source,
            eps,
            gate,
        })
}

fn params_for(kind: ControllerKind, v: &Variant) -> Params {
    let mut c = Config::default();
    c.controller.kind = kind;
    c.controller.basis = v.basis;
    c.controller.z_source = v.z_source;
    c.controller.eps = v.eps;
    c.force.gate = v.gate;
    c.validate().expect("default parameters are valid")
}

fn finite_command<T: Real>(c: &Command<T>) -> Option<&'static str> {
    let finite = |v: &Vec6<T>| v.iter().all(|x| x.is_finite());
    [
        ("tau", &c.tau),
        ("pd", &c.pd),
        ("nn", &c.nn),
        ("robust", &c.robust),
        ("force", &c.force),
        ("f_hat", &c.f_hat),
    ]
    .into_iter()
    .find(|(_, v)| !finite(v))
    .map(|(n, _)| n)
}

fn cast_inputs<T: Real>(i: &Inputs) -> (Measurement<T>, Truth<T>, Setpoint<T>) {
    let c = |v: &Vector6| gripcore::cast6::<T>(v);
    (
        Measurement {
            q: c(&i.m.q),
            v: c(&i.m.v),
            lambda: c(&i.m.lambda),
        },
        Truth {
            z: c(&i.truth.z),
            friction: c(&i.truth.friction),
        },
        Setpoint {
            desired: Desired {
                q: c(&i.s.desired.q),
                v: c(&i.s.desired.v),
                a: c(&i.s.desired.a),
            },
            lambda_d: c(&i.s.lambda_d),
        },
    )
}

/// Evaluate all four controllers in scalar `T` on the inputs; the non-finite outputs, if any.
fn evaluate_all<T: Real>(i: &Inputs, v: &Variant) -> Vec<String> {
    let (m, truth, s) = cast_inputs::<T>(i);
    let c = |x: &Vector6| gripcore::cast6::<T>(x);
    let mut bad = Vec::new();
    let mut note = |who: &str, cmd: &Command<T>, state_ok: bool| {
        if let Some(part) = finite_command(cmd) {
            bad.push(format!("{who}: {part} is not finite: {cmd:?}"));
        }
        if !state_ok {
            bad.push(format!("{who}: state derivative is not finite"));
        }
    };
    let p = params_for(ControllerKind::Pd, v);
    let (cmd, ()) = p
        .controller()
        .pd()
        .cast::<T>()
        .evaluate(&(), &m, &truth, &s);
    note("pd", &cmd, true);

    let p = params_for(ControllerKind::Pid, v);
    let (cmd, (dr, dle)) =
        p.controller()
            .pid()
            .cast::<T>()
            .evaluate(&(c(&i.int_r), c(&i.int_le)), &m, &truth, &s);
    note(
        "pid",
        &cmd,
        dr.iter().chain(dle.iter()).all(|x| x.is_finite()),
    );

    let p = params_for(ControllerKind::Exact, v);
    let (cmd, ()) = p
        .controller()
        .exact()
        .cast::<T>()
        .evaluate(&(), &m, &truth, &s);
    note("exact", &cmd, true);

    let p = params_for(ControllerKind::Critic, v);
    let x = CriticState {
        w: i.w.map(T::of),
        w0: Vec6::zeros(),
        rho: c(&i.rho),
        z_hat: c(&i.z_hat),
    };
    let (cmd, d) = p
        .controller()
        .critic()
        .cast::<T>()
        .evaluate(&x, &m, &truth, &s);
    let state_ok =
        d.w.iter()
            .chain(d.rho.iter())
            .chain(d.z_hat.iter())
            .all(|x| x.is_finite());
    note("critic", &cmd, state_ok);
    bad
}

proptest! {
    #![proptest_config(proptest_config(1024))]

    /// Finite inputs of magnitude <= 1e6: finite torque, parts and state derivative (f64).
    #[test]
    fn controllers_give_finite_torque_on_moderate_inputs(i in inputs(moderate()), v in variants()) {
        let bad = evaluate_all::<f64>(&i, &v);
        prop_assert!(bad.is_empty(), "{bad:#?}");
    }

    /// The same in f32 (the firmware scalar), on inputs of magnitude <= 1e3 (the f64
    /// values above scaled by 1e-3; tiny ones round to 0 or subnormals in the cast): the
    /// largest products with default gains (W^T phi, Gamma phi s^T) stay near 1e8, far
    /// below f32::MAX = 3.4e38.
    #[test]
    fn controllers_give_finite_torque_on_moderate_inputs_in_f32(i in inputs(moderate().prop_map(|x| x * 1e-3)), v in variants()) {
        let bad = evaluate_all::<f32>(&i, &v);
        prop_assert!(bad.is_empty(), "{bad:#?}");
    }

    /// Any inputs, infinities included: no panic (overflow to inf or NaN is allowed here).
    #[test]
    fn controllers_never_panic_on_extreme_inputs(i in inputs(extreme()), v in variants()) {
        let _ = evaluate_all::<f64>(&i, &v);
        let _ = evaluate_all::<f32>(&i, &v);
    }
}
