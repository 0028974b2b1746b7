//! Property-based fuzzing of validation, the closed loop and the controllers' step.
//!
//! - `Params::new` on random configurations (extreme and non-finite values included)
//!   either refuses with a `ConfigError` that names a `section.field` path, or accepts;
//!   an accepted configuration runs (short: at most `MAX_WORK` RK4 steps) without a panic
//!   and either reports a divergence or ends with finite metrics and a finite log.
//! - Each controller's `evaluate` (Pd, Pid, Exact, Critic; f64 and f32) never panics, and
//!   on finite inputs of magnitude at most 1e6 (this includes subnormals and 1e-300) gives a
//!   finite torque, finite parts and a finite state derivative. Beyond that, products of
//!   gains and inputs (Kv * r, W^T phi, phi s^T) legitimately overflow f64 (or f32):
//!   only "no panic" is required there.
//!
//! The defects this fuzz found are fixed; the tests at the end keep each one fixed.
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
use gripcore::plant::friction::FrictionSign;
use gripcore::plant::FrictionModel;
use gripcore::plant::MassFormula;
use gripcore::sim::disturbance::DisturbanceKind;
use gripcore::sim::log::Log;
use gripcore::sim::reference::ReferenceKind;
use gripcore::sim::{Mode, Outcome};
use gripcore::Config;
use gripcore::{ConfigError, ConfigErrors, Params, Real, Vec6, Vector6};
use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed};

/// Most RK4 steps one fuzzed run may take (steps x substeps).
const MAX_WORK: u64 = 4000;

fn proptest_config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(0x5eed_0005),
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..ProptestConfig::default()
    }
}

// ------------------------------------------------------------------ values

const SPECIAL: [f64; 16] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    -1.0,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    1e-300,
    -1e-300,
    1e300,
    -1e300,
    1e308,
    1e-160,
];

/// Any f64, weighted towards the interesting ones.
fn any_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => proptest::sample::select(SPECIAL.to_vec()),
        2 => proptest::num::f64::ANY,
        3 => -1e3..1e3_f64,
        3 => 1e-6..1e3_f64,
    ]
}

// ------------------------------------------------------------------ configurations

/// The f64 fields of a `Config`, by number, with their dotted names.
const FLOAT_FIELDS: [&str; 38] = [
    "gripper.J_G",
    "gripper.m",
    "gripper.gamma",
    "friction.sigma0",
    "friction.sigma1",
    "friction.fv",
    "friction.fc",
    "friction.fs",
    "friction.vs",
    "contact.ks",
    "contact.points",
    "reference.start",
    "reference.end",
    "reference.duration",
    "force.desired",
    "controller.Kv",
    "controller.Lambda",
    "controller.Kf",
    "controller.Ki",
    "controller.Kfi",
    "controller.Gamma",
    "controller.P",
    "controller.B",
    "controller.K",
    "controller.eps",
    "controller.kappa",
    "observer.sigma0",
    "observer.fc",
    "observer.fs",
    "observer.vs",
    "disturbance.amplitude",
    "disturbance.frequency",
    "noise.position",
    "noise.velocity",
    "noise.force",
    "sim.t_end",
    "sim.dt",
    "sim.control_rate",
];

/// Every dotted path a `ConfigError` may name (the float fields and the integer ones).
fn is_config_path(path: &str) -> bool {
    FLOAT_FIELDS.contains(&path) || ["sim.substeps", "sim.log_every", "sim.seed"].contains(&path)
}

/// Set field `id` (an index of `FLOAT_FIELDS`) to `x`: on one element (`at`, taken
/// modulo the length) or on all of them.
fn set(c: &mut Config, id: usize, at: Option<usize>, x: f64) {
    let vector = |v: &mut Vector6| match at {
        Some(i) => v[i % 6] = x,
        None => *v = Vector6::repeat(x),
    };
    let optional = |v: &mut Option<Vector6>| vector(v.get_or_insert(Vector6::zeros()));
    match id {
        0 => vector(&mut c.gripper.J_G),
        1 => vector(&mut c.gripper.m),
        2 => vector(&mut c.gripper.gamma),
        3 => vector(&mut c.friction.sigma0),
        4 => vector(&mut c.friction.sigma1),
        5 => vector(&mut c.friction.fv),
        6 => vector(&mut c.friction.fc),
        7 => vector(&mut c.friction.fs),
        8 => vector(&mut c.friction.vs),
        9 => vector(&mut c.contact.ks),
        10 => vector(&mut c.contact.points),
        11 => vector(&mut c.reference.start),
        12 => optional(&mut c.reference.end),
        13 => c.reference.duration = x,
        14 => vector(&mut c.force.desired),
        15 => vector(&mut c.controller.Kv),
        16 => vector(&mut c.controller.Lambda),
        17 => vector(&mut c.controller.Kf),
        18 => vector(&mut c.controller.Ki),
        19 => vector(&mut c.controller.Kfi),
        20 => c.controller.Gamma = x,
        21 => vector(&mut c.controller.P),
        22 => match at {
            Some(i) => c.controller.B[i % (6 * 24)] = x,
            None => c.controller.B.fill(x),
        },
        23 => vector(&mut c.controller.K),
        24 => c.controller.eps = x,
        25 => c.controller.kappa = x,
        26 => optional(&mut c.observer.sigma0),
        27 => optional(&mut c.observer.fc),
        28 => optional(&mut c.observer.fs),
        29 => optional(&mut c.observer.vs),
        30 => vector(&mut c.disturbance.amplitude),
        31 => vector(&mut c.disturbance.frequency),
        32 => vector(&mut c.noise.position),
        33 => vector(&mut c.noise.velocity),
        34 => vector(&mut c.noise.force),
        35 => c.sim.t_end = x,
        36 => c.sim.dt = x,
        37 => c.sim.control_rate = x,
        _ => unreachable!("field {id}"),
    }
}

#[derive(Debug, Clone)]
struct Switches {
    kind: ControllerKind,
    mode: Mode,
    mass_formula: MassFormula,
    friction_model: FrictionModel,
    friction_sign: FrictionSign,
    reference: ReferenceKind,
    gate: ForceGate,
    basis: Basis,
    z_source: ZSource,
    disturbance: DisturbanceKind,
}

fn switches() -> impl Strategy<Value = Switches> {
    use proptest::sample::select;
    (
        (
            select(vec![
                ControllerKind::Pd,
                ControllerKind::Pid,
                ControllerKind::Exact,
                ControllerKind::Critic,
            ]),
            select(vec![Mode::Continuous, Mode::Sampled]),
            select(vec![
                MassFormula::Reflected,
                MassFormula::AsPrinted,
                MassFormula::Unit,
            ]),
            select(vec![FrictionModel::Lugre, FrictionModel::None]),
            select(vec![FrictionSign::Standard, FrictionSign::AsPrinted]),
        ),
        (
            select(vec![ReferenceKind::Line, ReferenceKind::MinJerk]),
            select(vec![ForceGate::Contact, ForceGate::Always, ForceGate::Off]),
            select(vec![Basis::Identity, Basis::Tanh, Basis::Sigmoid]),
            select(vec![ZSource::True, ZSource::Observer, ZSource::Zero]),
            select(vec![
                DisturbanceKind::None,
                DisturbanceKind::Constant,
                DisturbanceKind::Sine,
                DisturbanceKind::Noise,
            ]),
        ),
    )
        .prop_map(
            |(
                (kind, mode, mass_formula, friction_model, friction_sign),
                (reference, gate, basis, z_source, disturbance),
            )| Switches {
                kind,
                mode,
                mass_formula,
                friction_model,
                friction_sign,
                reference,
                gate,
                basis,
                z_source,
                disturbance,
            },
        )
}

/// One change: field, element (or all), value.
type Mutation = (usize, Option<usize>, f64);

#[derive(Debug, Clone)]
struct Case {
    switches: Switches,
    /// `t_end`, `dt`, `control_rate`, `substeps`, `log_every`, `seed` of the base.
    sim: (f64, f64, f64, u32, u32, u64),
    /// Small positive noise / disturbance amplitudes of the base (so noise paths run).
    noise: (f64, f64),
    mutations: Vec<Mutation>,
}

/// A finite value of magnitude in [1e-6, 1e6] or 0, or a non-finite one, or -1.
fn moderate_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => proptest::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, -1.0, 1e6, -1e6, 1e-6, -1e-6]),
        3 => 1e-6..1e6_f64,
        1 => -1e6..-1e-6_f64,
        3 => 1e-6..1e3_f64,
    ]
}

fn cases(value: impl Strategy<Value = f64>) -> impl Strategy<Value = Case> {
    let sim = (
        prop_oneof![1 => 1e-4..0.2_f64, 4 => 5e-3..0.2_f64],
        prop_oneof![1e-4..0.05_f64, Just(0.2)],
        10.0..2e3_f64,
        prop_oneof![8 => 1_u32..8, 1 => Just(0_u32), 1 => Just(u32::MAX)],
        prop_oneof![8 => 1_u32..50, 1 => Just(0_u32), 1 => Just(u32::MAX)],
        any::<u64>(),
    );
    let mutation = (
        0..FLOAT_FIELDS.len(),
        proptest::option::of(0_usize..144),
        value,
    );
    (
        switches(),
        sim,
        (
            prop_oneof![Just(0.0), 0.0..1e-3_f64],
            prop_oneof![Just(0.0), 0.0..0.5_f64],
        ),
        proptest::collection::vec(mutation, 0..4),
    )
        .prop_map(|(switches, sim, noise, mutations)| Case {
            switches,
            sim,
            noise,
            mutations,
        })
}

fn config_of(case: &Case) -> Config {
    let mut c = Config::default();
    let s = &case.switches;
    c.controller.kind = s.kind;
    c.sim.mode = s.mode;
    c.gripper.mass_formula = s.mass_formula;
    c.friction.model = s.friction_model;
    c.friction.sign = s.friction_sign;
    c.reference.kind = s.reference;
    c.force.gate = s.gate;
    c.controller.basis = s.basis;
    c.controller.z_source = s.z_source;
    c.disturbance.kind = s.disturbance;
    let (t_end, dt, rate, substeps, log_every, seed) = case.sim;
    (c.sim.t_end, c.sim.dt, c.sim.control_rate) = (t_end, dt, rate);
    (c.sim.substeps, c.sim.log_every, c.sim.seed) = (substeps, log_every, seed);
    c.noise.position = Vector6::repeat(case.noise.0);
    c.noise.velocity = Vector6::repeat(case.noise.0 * 10.0);
    c.noise.force = Vector6::repeat(case.noise.0 * 100.0);
    c.disturbance.amplitude = Vector6::repeat(case.noise.1);
    for &(id, at, x) in &case.mutations {
        set(&mut c, id, at, x);
    }
    c
}

/// The error names a `section.field` path (its first word) and its Display shows it,
/// the index, the rule and the value.
fn check_error(e: &ConfigError) -> Result<(), TestCaseError> {
    prop_assert!(!e.field.is_empty(), "empty field: {e:?}");
    prop_assert!(!e.rule.is_empty(), "empty rule: {e:?}");
    let text = e.to_string();
    prop_assert!(
        text.contains(e.field),
        "{text:?} does not name {:?}",
        e.field
    );
    prop_assert!(
        text.contains(e.rule),
        "{text:?} does not state {:?}",
        e.rule
    );
    prop_assert!(
        text.contains(&format!("{:?}", e.value)),
        "{text:?} does not show the value"
    );
    if let Some(i) = e.index {
        prop_assert!(
            text.contains(&format!("{}{}", e.field, i)),
            "{text:?}: no index {i}"
        );
    }
    let head = e.field.split_whitespace().next().unwrap_or("");
    prop_assert!(
        is_config_path(head) || KNOWN_UNDOTTED.contains(&e.field),
        "field {:?} is not a section.field path (first word {head:?})",
        e.field
    );
    Ok(())
}

/// Error fields that are not a single `section.field` (none: every error names its field).
const KNOWN_UNDOTTED: [&str; 0] = [];

/// Every violation is well formed, there is at least one, and the message lists the first.
fn check_errors(errors: &ConfigErrors) -> Result<(), TestCaseError> {
    prop_assert!(errors.count() >= 1);
    prop_assert_eq!(
        errors.iter().count(),
        errors.count().min(ConfigErrors::CAPACITY)
    );
    for e in errors.iter() {
        check_error(e)?;
    }
    let first = errors.first().map(|e| e.to_string()).unwrap_or_default();
    prop_assert!(errors.to_string().contains(&first));
    Ok(())
}

fn run(p: &Params) -> (Outcome, Log) {
    let mut log = Log::with_capacity(p.sim().log_len());
    let out = gripcore::sim::run(p, &mut log, || true);
    (out, log)
}

fn log_columns(log: &Log) -> Vec<(&'static str, &Vec<f64>)> {
    vec![
        ("t", &log.t),
        ("q", &log.q),
        ("q_des", &log.q_des),
        ("v", &log.v),
        ("v_des", &log.v_des),
        ("z", &log.z),
        ("force", &log.force),
        ("force_des", &log.force_des),
        ("tau", &log.tau),
        ("tau_pd", &log.tau_pd),
        ("tau_nn", &log.tau_nn),
        ("tau_robust", &log.tau_robust),
        ("tau_force", &log.tau_force),
        ("f_true", &log.f_true),
        ("f_hat", &log.f_hat),
        ("weights_norm", &log.weights_norm),
    ]
}

fn first_non_finite_in_log(log: &Log) -> Option<(&'static str, usize)> {
    log_columns(log)
        .into_iter()
        .find_map(|(name, col)| col.iter().position(|x| !x.is_finite()).map(|i| (name, i)))
}

/// Metrics of a run that did not diverge: finite, except the documented `inf` for events
/// that never happened (`contact_time` of an axis without contact, `settling_time` of a
/// run that never settled).
fn check_metrics(out: &Outcome) -> Result<(), TestCaseError> {
    let m = &out.metrics;
    for (name, x) in [
        ("rms_tracking_error", m.rms_tracking_error),
        ("max_tracking_error", m.max_tracking_error),
        ("max_tracking_error_after_1s", m.max_tracking_error_after_1s),
        ("settling_band", m.settling_band),
        ("max_penetration", m.max_penetration),
        ("rms_nn_error", m.rms_nn_error),
    ] {
        prop_assert!(x.is_finite(), "metric {name} = {x}");
    }
    prop_assert!(
        m.settling_time.is_finite() || m.settling_time == f64::INFINITY,
        "settling_time = {}",
        m.settling_time
    );
    for i in 0..6 {
        prop_assert!(
            m.final_force_error[i].is_finite() && m.force_overshoot[i].is_finite(),
            "force metrics, axis {i}: {m:?}"
        );
        prop_assert_eq!(
            m.contact_made[i],
            m.contact_time[i].is_finite(),
            "contact_time[{}] = {}",
            i,
            m.contact_time[i]
        );
    }
    Ok(())
}

/// Validate; on Ok run (if short enough). `None` for a refused or too long config.
fn validate_and_run(case: &Case) -> Result<Option<(Params, Outcome, Log)>, TestCaseError> {
    let p = match config_of(case).validate() {
        Err(errors) => return check_errors(&errors).map(|()| None),
        Ok(p) => p,
    };
    let sim = *p.sim();
    prop_assert!(sim.steps >= 1 && sim.substeps >= 1 && sim.log_every >= 1);
    prop_assert!(sim.period.is_finite() && sim.period > 0.0);
    if sim.steps.saturating_mul(u64::from(sim.substeps)) > MAX_WORK {
        return Ok(None); // valid but too long for a fuzz case
    }
    // The warnings of an accepted config can be computed and shown.
    for w in gripcore::sim::warnings::warnings(&p) {
        prop_assert!(!w.to_string().is_empty());
    }
    let (out, log) = run(&p);
    prop_assert!(!out.interrupted);
    match out.divergence {
        Some(d) => {
            prop_assert!(d.axis < 6 && d.t.is_finite() && d.t >= 0.0, "{d:?}");
            prop_assert!(!d.to_string().is_empty());
            prop_assert!(out.steps <= sim.steps);
            prop_assert!(log.len() <= sim.log_len());
        }
        None => {
            prop_assert_eq!(out.steps, sim.steps);
            prop_assert_eq!(log.len(), sim.log_len());
        }
    }
    Ok(Some((p, out, log)))
}

proptest! {
    #![proptest_config(proptest_config(2048))]

    /// The whole f64 range (NaN, inf, 1e308, subnormals) in up to three fields: validation
    /// refuses naming a `section.field`, or accepts and the run ends without a panic,
    /// reporting the divergence or taking every step, and its log is finite.
    #[test]
    fn params_refuse_by_name_or_run_without_panic(case in cases(any_value())) {
        if let Some((_, _, log)) = validate_and_run(&case)? {
            let bad = first_non_finite_in_log(&log);
            prop_assert!(bad.is_none(), "log {:?} not finite", bad);
        }
    }

    /// Finite values of magnitude in [1e-6, 1e6] (or 0), NaN, inf and negatives in up to
    /// three fields: refused by name, or run to a reported divergence, or to finite
    /// metrics (but the documented `inf` of "never") and a finite log.
    #[test]
    fn params_moderate_refuse_by_name_or_run_to_a_divergence_or_finite_metrics(case in cases(moderate_value())) {
        if let Some((_, out, log)) = validate_and_run(&case)? {
            if out.divergence.is_none() {
                check_metrics(&out)?;
                let bad = first_non_finite_in_log(&log);
                prop_assert!(bad.is_none(), "no divergence reported, but the log's {:?} is not finite", bad);
            }
        }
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

// ------------------------------------------------------------------ fixed defects

fn short(mut c: Config) -> Config {
    c.sim.t_end = 0.01;
    c.sim.log_every = 1;
    c
}

/// The derived mass (3.7a) overflows only through gamma: the error names `gripper.gamma`.
#[test]
fn mass_overflow_error_names_a_config_field() {
    let mut c = Config::default();
    c.gripper.gamma = Vector6::repeat(1e-300);
    let errors = c.validate().expect_err("the mass overflows");
    assert_eq!(errors.count(), 6, "{errors}");
    assert!(
        errors.iter().all(|e| e.field == "gripper.gamma"),
        "{errors}"
    );
    assert!(
        errors
            .to_string()
            .starts_with("6 errors: gripper.gamma[0] (x1) "),
        "{errors}"
    );
}

/// min-jerk's acceleration goes as 1 / duration^2: a duration below 1e-6 s is refused.
#[test]
fn a_vanishing_reference_duration_is_refused() {
    let mut c = short(Config::default());
    c.reference.kind = ReferenceKind::MinJerk;
    c.reference.duration = 1e-300;
    let errors = c.validate().expect_err("refused");
    assert_eq!(errors.first().map(|e| e.field), Some("reference.duration"));
}

/// A shut force gate gives 0 even for an infinite force term, and a non-finite command
/// from a finite state stops the run before it reaches the log.
#[test]
fn no_non_finite_value_reaches_the_log() {
    let mut c = short(Config::default());
    c.force.desired = Vector6::repeat(1e308);
    let (_, log) = run(&c.validate().expect("accepted"));
    assert!(first_non_finite_in_log(&log).is_none());
    let mut c = short(Config::default());
    c.controller.kind = gripcore::control::ControllerKind::Critic;
    c.controller.P = Vector6::repeat(1e300);
    let (out, log) = run(&c.validate().expect("accepted"));
    assert!(first_non_finite_in_log(&log).is_none(), "{out:?}");
}

/// The RMS metrics of a huge but valid mass are finite (scaled sums of squares).
#[test]
fn rms_metrics_do_not_overflow_for_a_huge_but_valid_mass() {
    let mut c = short(Config::default());
    c.gripper.m = Vector6::repeat(1e300);
    let (out, log) = run(&c.validate().expect("accepted"));
    assert!(out.divergence.is_none());
    assert!(first_non_finite_in_log(&log).is_none());
    assert!(
        out.metrics.rms_nn_error.is_finite(),
        "{}",
        out.metrics.rms_nn_error
    );
}
