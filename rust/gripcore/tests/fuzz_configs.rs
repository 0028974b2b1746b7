//! Property-based fuzzing of validation and the closed loop (the controllers' step is in
//! `fuzz_controllers.rs`).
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

mod fuzz_cases;

use fuzz_cases::*;
use gripcore::sim::log::Log;
use gripcore::sim::reference::ReferenceKind;
use gripcore::sim::Outcome;
use gripcore::Config;
use gripcore::{ConfigError, ConfigErrors, Params, Vector6};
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
/// run that never settled) and the NaN of `max_tracking_error_after_1s` for a run that
/// ended (at `t_last`) before 1 s.
fn check_metrics(out: &Outcome, t_last: f64) -> Result<(), TestCaseError> {
    let m = &out.metrics;
    let after = m.max_tracking_error_after_1s;
    prop_assert!(
        if t_last >= 1.0 {
            after.is_finite()
        } else {
            after.is_nan()
        },
        "max_tracking_error_after_1s = {after} for a run to t = {t_last}"
    );
    for (name, x) in [
        ("rms_tracking_error", m.rms_tracking_error),
        ("max_tracking_error", m.max_tracking_error),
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
                check_metrics(&out, log.t.last().copied().unwrap_or(0.0))?;
                let bad = first_non_finite_in_log(&log);
                prop_assert!(bad.is_none(), "no divergence reported, but the log's {:?} is not finite", bad);
            }
        }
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
