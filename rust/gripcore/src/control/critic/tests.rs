//! Tests of the critic controller.

use super::*;

use crate::control::{Command, Controller, Desired, Measurement, Setpoint, Truth};
use crate::integrate::State;
use crate::Config;
use crate::Vec6;
use crate::Vector6;

/// The check's norm: the weights' norm of a finite state (nalgebra's `norm`, to the
/// bit, with and without the bias weights), not finite when any value of the state is
/// not, and infinite when finite weights overflow their sum of squares: the same
/// verdicts as the default, which tests the whole state first.
#[test]
fn finite_weights_norm_is_the_norm_of_a_finite_state_only() {
    struct WholeState<'a>(&'a Critic);
    impl Controller for WholeState<'_> {
        type State = CriticState;
        crate::dense_stages!(CriticState, f64);
        fn initial_state(&self) -> CriticState {
            self.0.initial_state()
        }
        fn evaluate(
            &self,
            x: &CriticState,
            m: &Measurement,
            truth: &Truth,
            s: &Setpoint,
        ) -> (Command, CriticState) {
            self.0.evaluate(x, m, truth, s)
        }
        fn weights_norm(&self, x: &CriticState) -> f64 {
            self.0.weights_norm(x)
        }
    }
    for bias in [0.0, 1.0] {
        let mut cfg = Config::default();
        cfg.controller.bias = bias;
        let p = cfg.validate().unwrap();
        let critic = p.controller().critic();
        let mut x = critic.initial_state();
        x.w = Weights::from_fn(|i, j| libm::sin(1.7 * i as f64 - 0.3 * j as f64));
        x.w0 = Vec6::from_fn(|i, _| 0.1 * i as f64 - 0.2);
        let want = if bias == 0.0 {
            x.w.norm()
        } else {
            (x.w.norm_squared() + x.w0.norm_squared()).sqrt()
        };
        assert_eq!(critic.weights_norm(&x).to_bits(), want.to_bits());
        assert_eq!(critic.finite_weights_norm(&x).to_bits(), want.to_bits());
        let default = WholeState(&critic);
        let verdict = |x: &CriticState| {
            let (a, b) = (
                critic.finite_weights_norm(x),
                default.finite_weights_norm(x),
            );
            assert_eq!(a.is_finite(), b.is_finite());
            a
        };
        for bad in [f64::NAN, f64::INFINITY] {
            for field in 0..4 {
                let mut y = x;
                match field {
                    0 => y.w[(7, 3)] = bad,
                    1 => y.w0[2] = bad,
                    2 => y.rho[4] = bad,
                    _ => y.z_hat[5] = bad,
                }
                assert!(!verdict(&y).is_finite(), "{bad} in field {field}");
            }
        }
        let mut huge = x;
        huge.w.fill(1e160);
        let n = verdict(&huge);
        assert_eq!(n, f64::INFINITY);
        assert!(huge.all_finite());
    }
}

/// With Gamma = 0, P = 0 and K = 0 the critic is the PD controller (3.49).
#[test]
fn critic_without_learning_critic_or_robust_term_is_pd() {
    let mut cfg = Config::default();
    (cfg.controller.Gamma, cfg.controller.P, cfg.controller.K) =
        (0.0, Vector6::zeros(), Vector6::zeros());
    let p = cfg.validate().unwrap();
    let (critic, pd) = (p.controller().critic(), p.controller().pd());
    let x = critic.initial_state();
    for k in 0..50 {
        let a = k as f64 * 0.37;
        let wave = |phase: f64, scale: f64| {
            Vector6::from_fn(|i, _| scale * libm::sin(a + phase + i as f64))
        };
        let m = Measurement {
            q: wave(0.0, 0.04),
            v: wave(1.0, 0.01),
            lambda: wave(2.0, 1.0).map(|l| l.max(0.0)),
        };
        let s = Setpoint {
            desired: Desired {
                q: wave(3.0, 0.04),
                v: wave(4.0, 0.005),
                a: wave(5.0, 0.001),
            },
            lambda_d: Vector6::repeat(0.5),
        };
        let truth = Truth {
            z: wave(6.0, 0.1),
            friction: wave(7.0, 0.1),
        };
        let (c1, rate) = critic.evaluate(&x, &m, &truth, &s);
        let (c2, ()) = pd.evaluate(&(), &m, &truth, &s);
        assert!((c1.tau - c2.tau).amax() < 1e-12);
        assert_eq!(rate.w, Weights::zeros());
        assert_eq!(rate.rho, Vector6::zeros());
    }
}

/// The printed switching law (eps = 0) gives v = 0 at s = 0 and |v_i| = K_i |s_i| / |s|.
#[test]
fn robust_term_with_and_without_boundary_layer() {
    let mut cfg = Config::default();
    cfg.controller.eps = 0.0;
    let p = cfg.validate().unwrap();
    let c = p.controller().critic();
    assert_eq!(c.robust(&Vector6::zeros()), Vector6::zeros());
    let s = Vector6::new(3.0, 4.0, 0.0, 0.0, 0.0, 0.0);
    let v = c.robust(&s);
    assert!((v[0] + 0.2 * 0.6).abs() < 1e-15 && (v[1] + 0.2 * 0.8).abs() < 1e-15);
}

fn at_rest() -> (Measurement<f64>, Truth<f64>, Setpoint<f64>) {
    let m = Measurement {
        q: Vector6::zeros(),
        v: Vector6::zeros(),
        lambda: Vector6::zeros(),
    };
    let truth = Truth {
        z: Vector6::zeros(),
        friction: Vector6::zeros(),
    };
    let sp = Setpoint {
        desired: Desired {
            q: Vector6::zeros(),
            v: Vector6::zeros(),
            a: Vector6::zeros(),
        },
        lambda_d: Vector6::zeros(),
    };
    (m, truth, sp)
}

/// E9: at perfect tracking (r = 0, rho = 0) the printed logistic gives R = P/2, so
/// s > 0 and the robust term pushes in -q (away from the object); an odd sigmoid
/// gives s = 0 and no push.
#[test]
fn the_logistic_critic_pushes_at_rest_and_an_odd_one_does_not() {
    let (m, truth, sp) = at_rest();
    for (squash, pushes) in [
        (Squash::Logistic, true),
        (Squash::Centered, false),
        (Squash::Tanh, false),
    ] {
        let mut cfg = Config::default();
        cfg.controller.squash = squash;
        let p = cfg.validate().unwrap();
        let c = p.controller().critic();
        let (cmd, _) = c.evaluate(&c.initial_state(), &m, &truth, &sp);
        if pushes {
            assert!(cmd.robust.iter().all(|&v| v < -0.05), "{squash:?}: {cmd:?}");
        } else {
            assert_eq!(cmd.robust, Vector6::zeros(), "{squash:?}");
        }
    }
}

/// E11 and E10: sigma' of r instead of hbar, and the leakage of rho, enter rho'.
#[test]
fn slope_argument_and_rho_leakage_enter_rho_rate() {
    let (mut m, truth, sp) = at_rest();
    m.q = Vector6::repeat(-0.01); // e = -0.01, e' = 0, v = 0: r = -0.05
    let mut cfg = Config::default();
    cfg.controller.slope_of = SlopeOf::R;
    cfg.controller.rho_leak = 2.0;
    let p = cfg.validate().unwrap();
    let c = p.controller().critic();
    let mut x = c.initial_state();
    x.rho = Vector6::repeat(0.3);
    let (_, rate) = c.evaluate(&x, &m, &truth, &sp);
    let r = -0.05;
    let want = -logistic_slope(r) * c.inv_mass[0] * 20.0 * r - 2.0 * 0.3;
    assert!(
        (rate.rho[0] - want).abs() < 1e-15,
        "{} vs {want}",
        rate.rho[0]
    );
    // With sigma'(hbar), hbar = v = 0: the slope is 1/4.
    cfg.controller.slope_of = SlopeOf::Hbar;
    let p = cfg.validate().unwrap();
    let c = p.controller().critic();
    let (_, rate) = c.evaluate(&x, &m, &truth, &sp);
    let want = -0.25 * c.inv_mass[0] * 20.0 * r - 2.0 * 0.3;
    assert!((rate.rho[0] - want).abs() < 1e-15);
}

/// E12: the proof's sign flips the (3.29) term and leaves the leakage; the input
/// scale multiplies h in phi only (identity basis: W^T phi and W' scale by it).
#[test]
fn rho_sign_and_input_scale() {
    let (mut m, truth, sp) = at_rest();
    m.q = Vector6::repeat(-0.01); // r = -0.05, hbar = v = 0: sigma' = 1/4
    m.v = Vector6::repeat(0.002);
    let mut cfg = Config::default();
    cfg.controller.rho_leak = 2.0;
    let rates = |cfg: &Config| {
        let c = cfg.validate().unwrap().controller().critic();
        let mut x = c.initial_state();
        x.rho = Vector6::repeat(0.3);
        x.w = Weights::from_fn(|i, j| 0.01 * (i as f64 - j as f64));
        let (cmd, rate) = c.evaluate(&x, &m, &truth, &sp);
        (cmd, rate, c.inv_mass[0])
    };
    let (cmd1, printed, inv_m) = rates(&cfg);
    cfg.controller.rho_sign = RhoSign::Proof;
    let (cmd2, proof, _) = rates(&cfg);
    let r = -0.05 + 0.002;
    let slope = logistic_slope(0.002);
    let term = slope * inv_m * 20.0 * r;
    assert!((printed.rho[0] - (-term - 0.6)).abs() < 1e-15);
    assert!((proof.rho[0] - (term - 0.6)).abs() < 1e-15);
    assert_eq!(cmd1.tau, cmd2.tau);
    cfg.controller.input_scale = 3.0;
    let (cmd3, scaled, _) = rates(&cfg);
    assert!((cmd3.nn - cmd2.nn * 3.0).amax() < 1e-15);
    let rate_w = scaled.w + Weights::from_fn(|i, j| 0.01 * (i as f64 - j as f64)) * 10.0;
    let base_w = proof.w + Weights::from_fn(|i, j| 0.01 * (i as f64 - j as f64)) * 10.0;
    assert!((rate_w - base_w * 3.0).amax() < 1e-12);
}

/// The bias input: f_hat gains w0 bias and w0 learns Gamma bias s - kappa Gamma w0;
/// with bias = 0 its weights never move.
#[test]
fn bias_input_has_its_own_weights() {
    let (m, truth, sp) = at_rest();
    let mut cfg = Config::default();
    cfg.controller.bias = 1.0;
    let p = cfg.validate().unwrap();
    let c = p.controller().critic();
    let mut x = c.initial_state();
    x.w0 = Vector6::repeat(0.1);
    let (cmd, rate) = c.evaluate(&x, &m, &truth, &sp);
    assert_eq!(cmd.nn, Vector6::repeat(-0.1));
    let s0 = 0.25 * c.inv_mass[0] * 0.5; // sigma'(0) M^-1 P R, R = P/2
    let want = 10.0 * s0 - 10.0 * 0.1;
    assert!(
        (rate.w0[0] - want).abs() < 1e-12,
        "{} vs {want}",
        rate.w0[0]
    );
    cfg.controller.bias = 0.0;
    let p = cfg.validate().unwrap();
    let c = p.controller().critic();
    let (cmd, rate) = c.evaluate(&x, &m, &truth, &sp);
    assert_eq!(rate.w0, Vector6::zeros());
    assert_eq!(cmd.nn, Vector6::zeros());
}
