//! The adaptive critic NN controller (3.20)-(3.29), the paper's controller.
//!
//! ```text
//! h     = [v, v_d, e', z_hat]                       (24)
//! f_hat = W^T phi(h)                                (3.21)
//! hbar  = B h
//! R     = P sigma(r) + rho                          (3.20)
//! s     = M^-1 sigma'(hbar) P R + r
//! v     = -K s / (|s| + eps)                        (3.28)
//! tau   = -f_hat - Kv r + v + tau_f                 (3.24)
//! W'    = Gamma phi(h) (r + sigma'(hbar) M^-1 P R)^T - kappa Gamma W     (3.26)
//! rho'  = -P sigma'(hbar) M^-1 Kv r                 (3.29)
//! ```
//!
//! The paper's open choices are switches whose defaults are the printed equations:
//! [`Squash`] (the sigmoid `sigma`, erratum E9), `rho_leak` (a leakage `- rho_leak rho` on
//! (3.29), E10), [`SlopeOf`] (`sigma'(hbar)` or `sigma'(r)`, E11) and `bias` (a constant
//! input with its own weights `w0` beside `phi(h)`: `f_hat = W^T phi + w0 bias`,
//! `w0' = Gamma bias s - kappa Gamma w0`).
//!
//! The law is written once (`Critic::law`) for both forms of the weights: the dense
//! `W` of the state (its estimate and rate column by column, [`super::nn`]) and the coefficients
//! the continuous loop's RK4 stages carry ([`super::weight_stages`]).

use super::design::Design;
use super::nn::estimate_and_rate;
use super::observer::LugreObserver;
use super::weight_stages::{self, StageInputs};
use super::{recast, Command, Controller, ForceLoop, Measurement, PositionGains, Setpoint, Truth};
use crate::dot;
use crate::integrate::State;
use crate::{Real, Vec6};
use nalgebra::{SMatrix, SVector};

pub use super::critic_state::CriticState;
pub use super::squash::{logistic, logistic_slope, Basis, SlopeOf, Squash};
pub use super::weight_stages::CriticStage;

/// Width of the NN input `h = [v, v_d, e', z_hat]`.
pub const INPUTS: usize = 24;

/// NN input vector `h`.
pub type Input<T = f64> = SVector<T, INPUTS>;
/// Action NN weights `W` (24 x 6).
pub type Weights<T = f64> = SMatrix<T, INPUTS, 6>;
/// The critic's design matrix `B` (6 x 24), `hbar = B h`.
pub type DesignMatrix<T = f64> = SMatrix<T, 6, INPUTS>;

/// Where the NN's `z` input comes from (erratum E8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ZSource {
    /// The plant's true `z`, as the paper's simulation has it.
    True,
    /// The LuGre observer's estimate with the controller's nominal friction.
    Observer,
    /// Zero: the NN gets no friction state.
    Zero,
}

/// The default `B`: `hbar = v`, each axis's own velocity, so `sigma'(hbar)` is near its
/// peak of 1/4 at the task's speeds. The paper gives no `B`.
pub fn default_design_matrix() -> DesignMatrix {
    let mut b = DesignMatrix::zeros();
    b.fixed_view_mut::<6, 6>(0, 0).fill_with_identity();
    b
}

/// Critic parameters (validated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticParams<T: Real = f64> {
    /// Learning rate `Gamma` (scalar multiple of identity).
    pub gamma: T,
    /// Critic gain `P` (diagonal).
    pub p: Vec6<T>,
    /// Design matrix `B` (with its selection, when it only selects inputs).
    pub b: Design<T>,
    /// Robust gain `K` (diagonal).
    pub k: Vec6<T>,
    /// Boundary layer `eps` of the robust term, m/s (E6; 0 is the printed law).
    pub eps: T,
    /// Leakage `kappa` of the weight update (paper: 1).
    pub kappa: T,
    /// Basis `phi`.
    pub basis: Basis,
    /// Source of `z` in `h`.
    pub z_source: ZSource,
    /// The sigmoid of the critic signal (E9).
    pub squash: Squash,
    /// Leakage of `rho`, 1/s (E10; 0 as printed).
    pub rho_leak: T,
    /// The argument of `sigma'` (E11).
    pub slope_of: SlopeOf,
    /// The constant bias input of the NN (0: none).
    pub bias: T,
    /// Observer used when `z_source` is `Observer`.
    pub observer: LugreObserver<T>,
}

impl<T: Real> CriticParams<T> {
    /// In another scalar.
    pub fn cast<U: Real>(&self) -> CriticParams<U> {
        let c = |x: T| U::of(x.to_f64());
        CriticParams {
            gamma: c(self.gamma),
            p: recast(&self.p),
            b: self.b.cast(),
            k: recast(&self.k),
            eps: c(self.eps),
            kappa: c(self.kappa),
            basis: self.basis,
            z_source: self.z_source,
            squash: self.squash,
            rho_leak: c(self.rho_leak),
            slope_of: self.slope_of,
            bias: c(self.bias),
            observer: self.observer.cast(),
        }
    }
}

/// The adaptive critic NN hybrid position/force controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Critic<T: Real = f64> {
    /// `Kv`, `Lambda`.
    pub gains: PositionGains<T>,
    /// `M^-1` per axis.
    pub inv_mass: Vec6<T>,
    /// The force loop.
    pub force: ForceLoop<T>,
    /// NN, critic and robust-term parameters.
    pub params: CriticParams<T>,
}

impl<T: Real> Critic<T> {
    /// For firmware: the same critic with `z` always from its LuGre observer, whatever
    /// `controller.z_source` says, since no sensor measures it (erratum E8).
    pub fn embedded(mut self) -> Self {
        self.params.z_source = ZSource::Observer;
        self
    }
}

impl<T: Real> Critic<T> {
    /// In another scalar.
    pub fn cast<U: Real>(&self) -> Critic<U> {
        Critic {
            gains: self.gains.cast(),
            inv_mass: recast(&self.inv_mass),
            force: self.force.cast(),
            params: self.params.cast(),
        }
    }

    /// The robust term (3.28) with boundary layer: `-K s / (|s| + eps)`, and 0 at `s = 0`.
    #[inline]
    fn robust(&self, s: &Vec6<T>) -> Vec6<T> {
        let denom = s.norm() + self.params.eps;
        if denom > T::zero() {
            -self.params.k.component_mul(s) / denom
        } else {
            Vec6::zeros()
        }
    }

    /// `Gamma` and the leakage `kappa Gamma` of (3.26).
    #[inline(always)]
    fn learning_rates(&self) -> (T, T) {
        (self.params.gamma, self.params.kappa * self.params.gamma)
    }

    /// The law (3.20)-(3.29) at the state `x`, its rate into `rate`, with the weights in
    /// either form: `nn(w, phi, s, w_dot)` gives the estimate `W^T phi` (3.21) and writes
    /// the weights' rate (3.26), the rest is the same.
    #[inline(always)]
    fn law<W>(
        &self,
        x: &CriticState<T, W>,
        m: &Measurement<T>,
        truth: &Truth<T>,
        sp: &Setpoint<T>,
        rate: &mut CriticState<T, W>,
        nn: impl FnOnce(&W, &Input<T>, &Vec6<T>, &mut W) -> Vec6<T>,
    ) -> Command<T> {
        let cp = &self.params;
        let err = self.gains.errors(m, sp);
        let z_hat = match cp.z_source {
            ZSource::True => truth.z,
            ZSource::Observer => x.z_hat,
            ZSource::Zero => Vec6::zeros(),
        };
        let mut h = Input::zeros();
        h.fixed_rows_mut::<6>(0).copy_from(&m.v);
        h.fixed_rows_mut::<6>(6).copy_from(&sp.desired.v);
        h.fixed_rows_mut::<6>(12).copy_from(&err.e_dot);
        h.fixed_rows_mut::<6>(18).copy_from(&z_hat);
        // phi(h) (3.21); the identity basis reads h itself, not a copy.
        let squashed;
        let phi = match cp.basis {
            Basis::Identity => &h,
            basis => {
                squashed = basis.apply(&h);
                &squashed
            }
        };
        let sq = cp.squash;
        // sigma'(hbar), or sigma'(r) (E11)
        let slope = match cp.slope_of {
            SlopeOf::Hbar => sq.slope_each(&cp.b.apply(&h)),
            SlopeOf::R => sq.slope_each(&err.r),
        };
        // R (3.20)
        let critic = cp.p.component_mul(&sq.apply_each(&err.r)) + x.rho;
        let critic_term = slope
            .component_mul(&self.inv_mass)
            .component_mul(&cp.p)
            .component_mul(&critic);
        let s = critic_term + err.r;
        let robust = self.robust(&s); // (3.28)
        let force = self.force.torque(&m.lambda, &sp.lambda_d);
        let (gamma, leak) = self.learning_rates();
        let mut f_hat = nn(&x.w, phi, &s, &mut rate.w); // (3.21), (3.26)
        if cp.bias != T::zero() {
            f_hat += x.w0 * cp.bias;
        }
        // tau (3.24)
        let cmd = Command::from_parts(self.gains.pd(&err.r), -f_hat, robust, force, f_hat);
        rate.w0 = if cp.bias != T::zero() {
            s * (gamma * cp.bias) - x.w0 * leak
        } else {
            Vec6::zeros()
        };
        let mut rho_dot = -cp
            .p
            .component_mul(&slope)
            .component_mul(&self.inv_mass)
            .component_mul(&self.gains.kv)
            .component_mul(&err.r); // (3.29)
        if cp.rho_leak != T::zero() {
            rho_dot -= x.rho * cp.rho_leak; // E10
        }
        rate.rho = rho_dot;
        rate.z_hat = match cp.z_source {
            ZSource::Observer => cp.observer.rate(&m.v, &x.z_hat),
            _ => Vec6::zeros(),
        };
        cmd
    }
}

impl<T: Real> Controller<T> for Critic<T> {
    type State = CriticState<T>;

    fn initial_state(&self) -> CriticState<T> {
        CriticState {
            w: Weights::zeros(),
            w0: Vec6::zeros(),
            rho: Vec6::zeros(),
            z_hat: Vec6::zeros(),
        }
    }

    #[inline(always)]
    fn evaluate(
        &self,
        x: &CriticState<T>,
        m: &Measurement<T>,
        truth: &Truth<T>,
        sp: &Setpoint<T>,
    ) -> (Command<T>, CriticState<T>) {
        let mut rate = *x;
        let cmd = self.evaluate_into(x, m, truth, sp, &mut rate);
        (cmd, rate)
    }

    #[inline(always)]
    fn evaluate_into(
        &self,
        x: &CriticState<T>,
        m: &Measurement<T>,
        truth: &Truth<T>,
        sp: &Setpoint<T>,
        rate: &mut CriticState<T>,
    ) -> Command<T> {
        let (gamma, leak) = self.learning_rates();
        // (3.21) and (3.26): f_hat = W^T phi, W' = Gamma phi s^T - kappa Gamma W, by column.
        self.law(x, m, truth, sp, rate, |w, phi, s, w_dot| {
            estimate_and_rate(w, phi, s, gamma, leak, w_dot)
        })
    }

    type Stage = CriticStage<T>;
    type Memo = StageInputs<T>;

    #[inline(always)]
    fn stage_start(&self, x: &CriticState<T>) -> (CriticStage<T>, StageInputs<T>) {
        let point = CriticStage {
            w: weight_stages::start(),
            w0: x.w0,
            rho: x.rho,
            z_hat: x.z_hat,
        };
        (point, StageInputs::new())
    }

    #[inline(always)]
    fn evaluate_stage(
        &self,
        start: &CriticState<T>,
        memo: &mut StageInputs<T>,
        y: &CriticStage<T>,
        m: &Measurement<T>,
        truth: &Truth<T>,
        sp: &Setpoint<T>,
        rate: &mut CriticStage<T>,
    ) -> Command<T> {
        let (gamma, leak) = self.learning_rates();
        // (3.21) at the stage's weights and (3.26) as their coefficients' rate.
        self.law(y, m, truth, sp, rate, |c, phi, s, c_dot| {
            let f_hat = memo.estimate(&start.w, c, phi, gamma);
            memo.record(phi, s, c, leak, c_dot);
            f_hat
        })
    }

    #[inline(always)]
    fn stage_end(&self, memo: &StageInputs<T>, end: &CriticStage<T>, x: &mut CriticState<T>) {
        memo.finish(&end.w, self.params.gamma, &mut x.w);
        (x.w0, x.rho, x.z_hat) = (end.w0, end.rho, end.z_hat);
    }

    fn weights_norm(&self, x: &CriticState<T>) -> f64 {
        // The bits of nalgebra's `norm_squared` and `norm`, in dot products that vectorise.
        let w = dot::norm_squared(x.w.as_slice(), INPUTS);
        if self.params.bias != T::zero() {
            let w0 = dot::norm_squared(x.w0.as_slice(), crate::AXES);
            (w + w0).sqrt().to_f64()
        } else {
            w.sqrt().to_f64()
        }
    }

    /// The norm is finite exactly when every weight is and their squares do not overflow,
    /// so besides it only `w0`, `rho` and `z_hat` are tested: the check after each step
    /// reads the 144 weights once.
    #[inline]
    fn finite_weights_norm(&self, x: &CriticState<T>) -> f64 {
        if x.w0.all_finite() & x.rho.all_finite() & x.z_hat.all_finite() {
            self.weights_norm(x)
        } else {
            f64::NAN
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::control::Desired;
    use crate::Config;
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
}
