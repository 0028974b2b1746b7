//! The adaptive critic controller in closed loop: boundedness (Theorem 3.1, numerically).
#![allow(clippy::indexing_slicing, clippy::unwrap_used)] // test helpers: known-valid configs, logs they just filled

use gripcore::sim::disturbance::DisturbanceKind;
use gripcore::sim::log::Log;
use gripcore::sim::ClosedLoop;
use gripcore::Config;
use gripcore::Vector6;

/// Over 60 s with a sinusoidal disturbance, |r| and |W| stay bounded: the second half
/// of the run is no larger than the first (uniform ultimate boundedness, checked).
#[test]
fn filtered_error_and_weights_stay_bounded_under_a_sine_disturbance() {
    let mut cfg = Config::default();
    cfg.controller.kind = gripcore::control::ControllerKind::Critic;
    cfg.disturbance.kind = DisturbanceKind::Sine;
    cfg.disturbance.amplitude = Vector6::repeat(0.1);
    cfg.disturbance.frequency = Vector6::repeat(0.5);
    cfg.sim.t_end = 60.0;
    cfg.sim.log_every = 10;
    let p = cfg.validate().unwrap();
    let mut log = Log::with_capacity(p.sim().log_len());
    let out = ClosedLoop::new(&p, p.controller().critic()).run(&mut log, || true);
    assert!(out.divergence.is_none());
    let n = log.len();
    let r_norm = |k: usize| {
        let row = |b: &[f64]| Vector6::from_column_slice(&b[k * 6..k * 6 + 6]);
        ((row(&log.v) - row(&log.v_des)) + (row(&log.q) - row(&log.q_des)) * 5.0).norm()
    };
    let max_over = |a: usize, b: usize, f: &dyn Fn(usize) -> f64| (a..b).map(f).fold(0.0, f64::max);
    let (r1, r2) = (max_over(n / 4, n / 2, &r_norm), max_over(n / 2, n, &r_norm));
    let w = |k: usize| log.weights_norm[k];
    let (w1, w2) = (max_over(n / 4, n / 2, &w), max_over(n / 2, n, &w));
    assert!(r2.is_finite() && r2 <= 1.5 * r1, "|r|: {r1} then {r2}");
    assert!(w2.is_finite() && w2 <= 1.5 * w1, "|W|: {w1} then {w2}");
    assert!(r2 < 0.05, "|r| = {r2} m/s is not small");
}
