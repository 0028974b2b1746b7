//! The critic's parameters: the learning rate, gains, design matrix and the switches of the
//! paper's open choices (validated once, in `config::validate`).

use super::design::Design;
use super::squash::{Basis, RhoSign, SlopeOf, Squash};
use super::ZSource;
use crate::control::observer::LugreObserver;
use crate::control::recast;
use crate::{Real, Vec6};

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
    /// The sign of `rho'` (E12).
    pub rho_sign: RhoSign,
    /// The scale of the NN's input, `phi(input_scale h)` (1: as printed).
    pub input_scale: T,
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
            rho_sign: self.rho_sign,
            input_scale: c(self.input_scale),
            observer: self.observer.cast(),
        }
    }
}
