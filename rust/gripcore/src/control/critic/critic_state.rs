//! The adaptive critic's state `(W, w0, rho, z_hat)`: the weights of (3.26), the
//! auxiliary critic signal of (3.29) and the observer's estimate, with the integrator's
//! operations on it, field by field. The weights are a type parameter: the dense 24 x 6
//! matrix as the state is kept, or their coefficients at the stages of a continuous RK4
//! step ([`super::weight_stages`]).

use super::{Weights, INPUTS};
use crate::integrate::State;
use crate::{Real, Vec6};

/// The critic controller's state: weights `W` and `w0`, auxiliary critic signal `rho`,
/// and the observer's `z_hat`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticState<T: Real = f64, W = Weights<T>> {
    /// Action NN weights `W` (or their stage coefficients).
    pub w: W,
    /// Weights of the bias input (stay 0 when `bias = 0`).
    pub w0: Vec6<T>,
    /// Auxiliary critic signal `rho` (3.29).
    pub rho: Vec6<T>,
    /// Observer estimate of `z`.
    pub z_hat: Vec6<T>,
}

impl<T: Real, W: State> State for CriticState<T, W> {
    #[inline]
    fn axpy(&self, a: f64, d: &Self) -> Self {
        CriticState {
            w: self.w.axpy(a, &d.w),
            w0: self.w0.axpy(a, &d.w0),
            rho: self.rho.axpy(a, &d.rho),
            z_hat: self.z_hat.axpy(a, &d.z_hat),
        }
    }
    #[inline]
    fn split(&self, k: &Self, a: f64, b: f64, y: &mut Self, acc: &mut Self) {
        self.w.split(&k.w, a, b, &mut y.w, &mut acc.w);
        self.w0.split(&k.w0, a, b, &mut y.w0, &mut acc.w0);
        self.rho.split(&k.rho, a, b, &mut y.rho, &mut acc.rho);
        self.z_hat
            .split(&k.z_hat, a, b, &mut y.z_hat, &mut acc.z_hat);
    }
    #[inline]
    fn advance(&self, k: &Self, a: f64, b: f64, y: &mut Self, acc: &mut Self) {
        self.w.advance(&k.w, a, b, &mut y.w, &mut acc.w);
        self.w0.advance(&k.w0, a, b, &mut y.w0, &mut acc.w0);
        self.rho.advance(&k.rho, a, b, &mut y.rho, &mut acc.rho);
        self.z_hat
            .advance(&k.z_hat, a, b, &mut y.z_hat, &mut acc.z_hat);
    }
    #[inline]
    fn accumulate(acc: &mut Self, b: f64, k: &Self) {
        W::accumulate(&mut acc.w, b, &k.w);
        Vec6::accumulate(&mut acc.w0, b, &k.w0);
        Vec6::accumulate(&mut acc.rho, b, &k.rho);
        Vec6::accumulate(&mut acc.z_hat, b, &k.z_hat);
    }
    #[inline]
    fn all_finite(&self) -> bool {
        self.w.all_finite() & self.w0.all_finite() & self.rho.all_finite() & self.z_hat.all_finite()
    }
    fn first_non_finite(&self) -> Option<usize> {
        // Report the axis: the column of W, or the index of rho / z_hat.
        let w_axis = self.w.first_non_finite().map(|i| i / INPUTS);
        w_axis
            .or(self.w0.first_non_finite())
            .or(self.rho.first_non_finite())
            .or(self.z_hat.first_non_finite())
    }
}
