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

/// The continuous loop carries the critic's weights through a step's stages as
/// coefficients (`control::critic::weight_stages`); the same law with its 144 weights formed at
/// every stage (the dense form: the critic behind `InScalar` in `f64`, whose stages are
/// its state) is the same RK4, rounded differently, so a 12 s run of each agrees to
/// rounding at every logged sample: positions to 1e-13 m (here they are equal) and the
/// weights' norm to 1e-12 relative (about 1e-15: not equal, the two forms ran), while
/// the weights grow to |W| = 2e-3 and 2.5e-2. Both with the defaults and with the
/// observer's `z`, the tanh basis and the bias input.
#[test]
fn weights_as_stage_coefficients_are_the_dense_rk4() {
    use gripcore::control::critic::{Basis, ZSource};
    use gripcore::control::scalar::InScalar;
    let mut other = Config::default();
    (
        other.controller.z_source,
        other.controller.basis,
        other.controller.bias,
    ) = (ZSource::Observer, Basis::Tanh, 1.0);
    for case in [Config::default(), other] {
        let mut cfg = case;
        cfg.controller.kind = gripcore::control::ControllerKind::Critic;
        cfg.sim.t_end = 12.0;
        cfg.sim.log_every = 10;
        let p = cfg.validate().unwrap();
        let (mut a, mut b) = (
            Log::with_capacity(p.sim().log_len()),
            Log::with_capacity(p.sim().log_len()),
        );
        let critic = p.controller().critic();
        ClosedLoop::new(&p, critic).run(&mut a, || true);
        ClosedLoop::new(&p, InScalar::<_, f64>::new(critic)).run(&mut b, || true);
        assert_eq!(a.len(), b.len());
        let dq =
            a.q.iter()
                .zip(&b.q)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
        let (wa, wb) = (&a.weights_norm, &b.weights_norm);
        let dw = wa
            .iter()
            .zip(wb)
            .map(|(x, y)| (x - y).abs() / y.max(1e-300))
            .fold(0.0, f64::max);
        let w_end = *wa.last().unwrap();
        assert!(w_end > 1e-3, "the weights moved: |W| = {w_end}");
        assert!(dq <= 1e-13, "max |dq| = {dq} m");
        assert!(dw > 0.0 && dw <= 1e-12, "max relative d|W| = {dw}");
    }
}
