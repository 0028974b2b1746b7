//! The weights of (3.26) through the stages of one continuous RK4 step, without forming
//! any stage's 144 weights.
//!
//! The weight law is linear with constant coefficients and a rank-one input,
//!
//! ```text
//! W' = F - kappa Gamma W,     F = Gamma phi s^T          (3.26)
//! ```
//!
//! so every weight matrix RK4 forms inside a step, each stage's `W_i` and the step's end,
//! is a combination `c_0 W + c_1 F_1 + ... + c_4 F_4` of the weights `W` at the step's
//! start and the stages' inputs `F_j = Gamma phi_j s_j^T`. A stage point carries only the
//! five coefficients `c` (RK4 combines them as it would combine the matrices: the stage
//! rate `k_i = F_i - kappa Gamma W_i` has the coefficients `e_i - kappa Gamma c`), the step
//! records each stage's `phi_j` and `s_j`, and
//!
//! - a stage's estimate (3.21) is `W_i^T phi = c_0 W^T phi + sum_j c_j Gamma (phi_j . phi) s_j`,
//! - the step's end is formed once: `W+ = c_0 W + sum_j (c_j Gamma s_j) phi_j^T`, column by
//!   column.
//!
//! This is RK4 of (3.26) exactly, rounded differently: a stage reads the 144 weights once
//! (for `W^T phi`) and the step writes them once, where the dense form streamed them
//! through the rate and each of RK4's passes at every stage.

use super::critic_state::CriticState;
use super::{Input, Weights, INPUTS};
use crate::dot::dot;
use crate::{Real, Vec6};
use nalgebra::SVector;

/// RK4's stages a step: the stage inputs `F_j` it records.
pub const STAGES: usize = 4;

/// The coefficients of a weight matrix inside a step: over `W` at its start (index 0) and
/// the stages' `F_1 .. F_4` (indices 1-4).
pub type Coefficients<T = f64> = SVector<T, { STAGES + 1 }>;

/// The critic's state at a stage point: its weights as [`Coefficients`].
pub type CriticStage<T = f64> = CriticState<T, Coefficients<T>>;

/// What a step's stages record: each stage's basis `phi_j` and signal `s_j`, in order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageInputs<T: Real = f64> {
    phi: [Input<T>; STAGES],
    s: [Vec6<T>; STAGES],
    taken: usize,
}

impl<T: Real> StageInputs<T> {
    /// None yet: the step's start.
    pub fn new() -> Self {
        StageInputs {
            phi: [Input::zeros(); STAGES],
            s: [Vec6::zeros(); STAGES],
            taken: 0,
        }
    }

    /// The estimate `W_i^T phi` (3.21) of the stage weights `c` over `w`:
    /// `c_0 W^T phi + sum_j c_j gamma (phi_j . phi) s_j`.
    #[inline(always)]
    pub fn estimate(
        &self,
        w: &Weights<T>,
        c: &Coefficients<T>,
        phi: &Input<T>,
        gamma: T,
    ) -> Vec6<T> {
        let (c0, c) = (c.x, c.as_slice().iter().skip(1));
        // W^T phi column by column (the bits of `w.tr_mul(phi)`), times c_0.
        let mut f_hat = Vec6::zeros();
        for (f, w_a) in f_hat.iter_mut().zip(w.as_slice().chunks_exact(INPUTS)) {
            *f = dot(w_a, phi.as_slice()) * c0;
        }
        let recorded = self.phi.iter().zip(&self.s).zip(c).take(self.taken);
        for ((phi_j, s_j), &c_j) in recorded {
            f_hat += s_j * (c_j * gamma * dot(phi_j.as_slice(), phi.as_slice()));
        }
        f_hat
    }

    /// Record this stage's `phi` and `s`, and write its rate's coefficients into `k`:
    /// `k_i = F_i - leak W_i` (3.26), with `leak = kappa Gamma`. Past RK4's four stages
    /// the last one is replaced (the loop never takes more).
    #[inline(always)]
    pub fn record(
        &mut self,
        phi: &Input<T>,
        s: &Vec6<T>,
        c: &Coefficients<T>,
        leak: T,
        k: &mut Coefficients<T>,
    ) {
        let i = self.taken.min(STAGES - 1);
        if let (Some(p), Some(q)) = (self.phi.get_mut(i), self.s.get_mut(i)) {
            (*p, *q) = (*phi, *s);
        }
        self.taken = i + 1;
        for (k_j, &c_j) in k.as_mut_slice().iter_mut().zip(c.as_slice()) {
            *k_j = c_j * -leak;
        }
        if let Some(k_i) = k.as_mut_slice().get_mut(i + 1) {
            *k_i += T::one();
        }
    }

    /// The weights at the step's end, `c_0 W + sum_j (c_j gamma s_j) phi_j^T`, written over
    /// `w`, the weights at its start, in one pass. Stages not recorded add exact zeros
    /// (their `c_j`, `phi_j`, `s_j` are 0).
    #[inline(always)]
    pub fn finish(&self, c: &Coefficients<T>, gamma: T, w: &mut Weights<T>) {
        // u_j = c_j gamma s_j; then column by column, each weight formed once as
        // c_0 w + u_0j phi_0 + u_1j phi_1 + ..., in that order (a loop over the rows that
        // vectorises, reading each input once and writing each weight where it was read).
        let mut u = [Vec6::zeros(); STAGES];
        for (u_j, (s_j, &c_j)) in u
            .iter_mut()
            .zip(self.s.iter().zip(c.as_slice().iter().skip(1)))
        {
            *u_j = s_j * (c_j * gamma);
        }
        let [p0, p1, p2, p3] = self.phi.each_ref().map(|p| p.as_slice());
        for (a, w_a) in w.as_mut_slice().chunks_exact_mut(INPUTS).enumerate() {
            let [u0, u1, u2, u3] = u.map(|u_j| u_j.get(a).copied().unwrap_or_else(T::zero));
            let inputs = p0.iter().zip(p1).zip(p2.iter().zip(p3));
            for (w_ra, ((&f0, &f1), (&f2, &f3))) in w_a.iter_mut().zip(inputs) {
                *w_ra = c.x * *w_ra + u0 * f0 + u1 * f1 + u2 * f2 + u3 * f3;
            }
        }
    }
}

impl<T: Real> Default for StageInputs<T> {
    fn default() -> Self {
        Self::new()
    }
}

/// The stage point of the weights `W` at a step's start: `c = e_0`.
pub fn start<T: Real>() -> Coefficients<T> {
    let mut c = Coefficients::zeros();
    c.x = T::one();
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::{rk4, rk4_in_place};
    use crate::Vector6;

    /// A stand-in for the closed loop around the weights: a stage's `phi` depends on the
    /// time and its `s` on the stage's own estimate `W_i^T phi`, as the critic's do.
    fn phi_at(t: f64) -> Input {
        Input::from_fn(|r, _| libm::sin(0.7 * r as f64 + 3.0 * t) * 0.2)
    }
    fn s_at(t: f64, f_hat: &Vector6) -> Vector6 {
        Vector6::from_fn(|a, _| libm::cos(a as f64 + t) * 1e-2 - 0.5 * f_hat[a])
    }

    /// One step from `t` in the coefficient form, through `rk4_in_place` as the closed
    /// loop takes it.
    fn coefficient_step(w: &Weights, t: f64, h: f64, gamma: f64, leak: f64) -> Weights {
        let mut memo = StageInputs::new();
        let mut rate = |c: f64, y: &Coefficients, k: &mut Coefficients| {
            let phi = phi_at(t + c);
            let s = s_at(t + c, &memo.estimate(w, y, &phi, gamma));
            memo.record(&phi, &s, y, leak, k);
        };
        let x = start::<f64>();
        let (mut k, mut y, mut end) = (x, x, x);
        rate(0.0, &x, &mut k);
        rk4_in_place(&x, h, &mut k, &mut y, &mut end, &mut rate);
        let mut out = *w;
        memo.finish(&end, gamma, &mut out);
        out
    }

    /// The coefficient form is RK4 of (3.26): the dense RK4 step of the same loop, every
    /// stage's 144 weights formed, to rounding (1e-12 relative after 400 steps), while
    /// RK4 at half the step, a method as good, differs by its truncation error.
    #[test]
    fn coefficient_form_is_rk4_of_the_weight_law() {
        let (gamma, leak) = (10.0, 10.0 * 0.3);
        let dense = |h: f64, n: usize| {
            let mut w = Weights::from_fn(|r, a| 0.01 * libm::sin(r as f64 - 2.0 * a as f64));
            for i in 0..n {
                let t = i as f64 * h;
                w = rk4(&w, h, |c, w: &Weights| {
                    let phi = phi_at(t + c);
                    let s = s_at(t + c, &w.tr_mul(&phi));
                    phi * s.transpose() * gamma - w * leak
                });
            }
            w
        };
        let h = 0.05;
        let mut coef = dense(h, 0);
        for i in 0..400 {
            coef = coefficient_step(&coef, i as f64 * h, h, gamma, leak);
        }
        let (same, finer) = (dense(h, 400), dense(h / 2.0, 800));
        let scale = same.amax();
        assert!(scale > 1e-3, "the weights moved: {scale}");
        let err = (same - coef).amax();
        let truncation = (same - finer).amax();
        assert!(err > 0.0 && err <= 1e-12 * scale, "{err} vs scale {scale}");
        assert!(truncation > 1e4 * err, "{truncation} vs {err}");
    }

    /// Without stage inputs (gamma = 0) the step is RK4 of the pure leak: the weights
    /// scale by RK4's stability polynomial of `-h leak`.
    #[test]
    fn without_input_the_weights_decay_by_rk4s_polynomial() {
        let (leak, h) = (3.0, 0.1);
        let w = Weights::from_fn(|r, a| (r + 24 * a) as f64);
        let out = coefficient_step(&w, 0.0, h, 0.0, leak);
        let z = -h * leak;
        let factor = 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
        assert!((out - w * factor).amax() <= 1e-13 * w.amax());
    }
}
