//! The critic controller: the law (3.20)-(3.29) written once for the dense weights of the
//! state and the coefficients of the RK4 stages (see the module above for the equations).

use super::critic_state::CriticState;
use super::nn::estimate_and_rate;
use super::params::CriticParams;
use super::squash::{Basis, RhoSign, SlopeOf};
use super::weight_stages::{self, CriticStage, StageInputs};
use super::{Input, Weights, ZSource, INPUTS};
use crate::control::{
    recast, Command, Controller, ForceLoop, Measurement, PositionGains, Setpoint, Truth,
};
use crate::dot;
use crate::integrate::State;
use crate::{Real, Vec6};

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
    pub(super) fn robust(&self, s: &Vec6<T>) -> Vec6<T> {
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
        // phi(h) (3.21) of the scaled input; the identity basis reads h itself, not a copy.
        let scaled;
        let h_in = if cp.input_scale == T::one() {
            &h
        } else {
            scaled = h * cp.input_scale;
            &scaled
        };
        let squashed;
        let phi = match cp.basis {
            Basis::Identity => h_in,
            basis => {
                squashed = basis.apply(h_in);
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
        if cp.rho_sign == RhoSign::Proof {
            rho_dot = -rho_dot; // E12: the sign (3.37) needs
        }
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
