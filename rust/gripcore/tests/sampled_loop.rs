//! The time grid honours `t_end` exactly, the last sample is always logged, every
//! returned value is finite or the run is a divergence, and the warnings see the sampled
//! loop (forward Euler of the controller's state at the control rate) and the LuGre
//! bristle rate.
#![allow(
    clippy::unwrap_used,
    clippy::panic,
    clippy::indexing_slicing,
    missing_docs
)]

use gripcore::control::ControllerKind;
use gripcore::sim::log::Log;
use gripcore::sim::warnings::{warnings, ControlTerm, Warning};
use gripcore::sim::Mode;
use gripcore::{Config, Vector6};

fn pd(t_end: f64, dt: f64) -> Config {
    let mut c = Config::default();
    c.controller.kind = ControllerKind::Pd;
    c.sim.log_every = 1;
    c.sim.t_end = t_end;
    c.sim.dt = dt;
    c
}

fn run(c: &Config) -> (Log, gripcore::sim::Outcome) {
    let p = c.validate().unwrap();
    let mut log = Log::with_capacity(p.sim().log_len());
    let out = gripcore::sim::run(&p, &mut log, || true);
    (log, out)
}

#[test]
fn t_end_not_a_whole_number_of_steps_ends_with_a_shorter_step_at_t_end() {
    let (log, out) = run(&pd(0.105, 0.01));
    assert_eq!(out.steps, 11);
    assert_eq!(*log.t.last().unwrap(), 0.105);
    let t = &log.t;
    assert!((t[10] - 0.1).abs() < 1e-15 && t.len() == 12, "{t:?}");
}

#[test]
fn a_step_longer_than_t_end_takes_one_step_of_t_end() {
    let (log, out) = run(&pd(0.004, 0.01));
    assert_eq!(out.steps, 1);
    assert_eq!(log.t, vec![0.0, 0.004]);
}

#[test]
fn sampled_t_end_not_a_whole_number_of_periods_ends_at_t_end() {
    let mut c = pd(0.0125, 1e-3);
    c.sim.mode = Mode::Sampled;
    c.sim.control_rate = 1000.0;
    let (log, out) = run(&c);
    assert_eq!(out.steps, 13);
    assert_eq!(*log.t.last().unwrap(), 0.0125);
}

#[test]
fn whole_number_of_steps_is_unchanged() {
    let p = pd(11.0, 1e-3).validate().unwrap();
    assert_eq!(p.sim().steps, 11_000);
    assert_eq!(p.sim().time(p.sim().steps), 11_000.0 * 1e-3);
    assert!(!p.sim().ends_short());
}

#[test]
fn the_last_sample_is_logged_when_not_a_multiple_of_log_every() {
    let mut c = pd(0.1, 0.01); // 10 steps
    c.sim.log_every = 3;
    let (log, _) = run(&c);
    let want = [0.0, 0.03, 0.06, 0.09, 0.1];
    assert_eq!(log.len(), want.len(), "{:?}", log.t);
    for (a, b) in log.t.iter().zip(want) {
        assert!((a - b).abs() < 1e-12, "{:?}", log.t);
    }
    assert_eq!(c.validate().unwrap().sim().log_len(), 5);
}

#[test]
fn a_stiff_lugre_bristle_is_in_the_step_check() {
    let mut c = pd(1.0, 1e-3);
    c.friction.fs = Vector6::repeat(0.3); // no stiction warning in the way
    let quiet: Vec<Warning> = warnings(&c.validate().unwrap()).collect();
    assert!(quiet.is_empty(), "{quiet:?}");
    c.friction.sigma0 = Vector6::repeat(1e6);
    let loud: Vec<Warning> = warnings(&c.validate().unwrap()).collect();
    assert!(
        loud.iter()
            .any(|w| matches!(w, Warning::StepTooLarge { .. })),
        "{loud:?}"
    );
}

fn sampled_critic(gamma: f64, rate: f64) -> Config {
    let mut c = Config::default();
    c.controller.kind = ControllerKind::Critic;
    c.friction.fs = Vector6::repeat(0.3);
    c.controller.Gamma = gamma;
    c.sim.mode = Mode::Sampled;
    c.sim.control_rate = rate;
    c.sim.substeps = 10;
    c.sim.t_end = 1.0;
    c
}

fn period_warning(c: &Config) -> Option<ControlTerm> {
    warnings(&c.validate().unwrap()).find_map(|w| match w {
        Warning::ControlPeriodTooLarge { term, .. } => Some(term),
        _ => None,
    })
}

#[test]
fn a_control_period_beyond_the_leakage_euler_limit_is_a_warning() {
    assert_eq!(period_warning(&sampled_critic(10.0, 1000.0)), None);
    // kappa Gamma T = 1 * 1e4 * 1e-3 = 10 > 2.
    assert!(period_warning(&sampled_critic(1e4, 1000.0)).is_some());
    // And the run does diverge.
    let (_, out) = run(&sampled_critic(1e4, 1000.0));
    assert!(out.divergence.is_some());
}

#[test]
fn the_position_loop_held_over_a_period_is_in_the_check() {
    let mut c = sampled_critic(10.0, 1000.0);
    c.controller.kind = ControllerKind::Pd;
    c.controller.Kv = Vector6::repeat(1e6); // Kv / M = 1.4e4 /s: T must be < 1.4e-4 s
    assert_eq!(period_warning(&c), Some(ControlTerm::Damping));
    c.sim.control_rate = 1e5;
    assert_eq!(period_warning(&c), None);
}

#[test]
fn continuous_mode_has_no_control_period_warning() {
    let mut c = sampled_critic(1e4, 1000.0);
    c.sim.mode = Mode::Continuous;
    assert_eq!(period_warning(&c), None);
}

#[test]
fn a_run_diverged_at_its_first_step_has_nan_metrics_not_perfect_ones() {
    let mut c = pd(1.0, 1e-3);
    c.controller.Kv = Vector6::repeat(1e308);
    let (log, out) = run(&c);
    assert!(out.divergence.is_some());
    assert_eq!(log.len(), 1); // the initial instant, where e = 0
    assert!(out.metrics.rms_tracking_error.is_nan());
    assert!(out.metrics.max_tracking_error.is_nan());
    assert!(out.metrics.settling_time.is_nan());
}

#[test]
fn a_diverged_run_never_settled() {
    let mut c = sampled_critic(1e4, 1000.0);
    c.sim.log_every = 1;
    let (log, out) = run(&c);
    assert!(out.divergence.is_some() && log.len() > 1, "{}", log.len());
    assert!(out.metrics.settling_time.is_infinite());
}
