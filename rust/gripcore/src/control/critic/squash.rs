//! The critic's squashing functions: the action NN's basis `phi` (3.21), the sigmoid
//! `sigma` of the critic signal `R = P sigma(r) + rho` (3.20) and its slope `sigma'` of
//! (3.26), (3.28), (3.29), with the switches that choose them (errata E9, E11).

use super::Input;
use crate::{Real, Vec6};

/// The basis `phi` of the action NN (3.21).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Basis {
    /// `phi(h) = h`: `f(h)` is nearly linear in `h` (`M Lambda e'`, `fv v`, `sigma0 z`).
    Identity,
    /// `phi(h) = tanh(h)`.
    Tanh,
    /// `phi(h) = 1 / (1 + exp(-h))`.
    Sigmoid,
}

impl Basis {
    /// `phi(h)`.
    #[inline]
    pub fn apply<T: Real>(self, h: &Input<T>) -> Input<T> {
        match self {
            Basis::Identity => *h,
            Basis::Tanh => h.map(Real::hyperbolic_tangent),
            Basis::Sigmoid => h.map(logistic),
        }
    }
}

/// The sigmoid `sigma` of the critic signal (3.20) and of its slope `sigma'` (erratum E9).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Squash {
    /// `1 / (1 + exp(-x))` as printed: `sigma(0) = 1/2`, so `R = P/2` at `r = 0`.
    Logistic,
    /// `1 / (1 + exp(-x)) - 1/2`: odd, `sigma(0) = 0`, the same slope as the logistic.
    Centered,
    /// `tanh(x)`: odd, slope `1 - tanh^2(x)` (peak 1, four times the logistic's).
    Tanh,
}

impl Squash {
    /// `sigma(x)`.
    #[inline]
    pub fn apply<T: Real>(self, x: T) -> T {
        match self {
            Squash::Logistic => logistic(x),
            Squash::Centered => logistic(x) - T::of(0.5),
            Squash::Tanh => x.hyperbolic_tangent(),
        }
    }

    /// `sigma'(x)`.
    #[inline]
    pub fn slope<T: Real>(self, x: T) -> T {
        match self {
            Squash::Logistic | Squash::Centered => logistic_slope(x),
            Squash::Tanh => tanh_slope(x),
        }
    }

    /// `sigma` of each axis: [`Squash::apply`] with the choice made once, not per axis,
    /// so each map is a loop of one function.
    #[inline(always)]
    pub fn apply_each<T: Real>(self, x: &Vec6<T>) -> Vec6<T> {
        match self {
            Squash::Logistic => x.map(logistic),
            Squash::Centered => x.map(|x| logistic(x) - T::of(0.5)),
            Squash::Tanh => x.map(Real::hyperbolic_tangent),
        }
    }

    /// `sigma'` of each axis: [`Squash::slope`] with the choice made once.
    #[inline(always)]
    pub fn slope_each<T: Real>(self, x: &Vec6<T>) -> Vec6<T> {
        match self {
            Squash::Logistic | Squash::Centered => x.map(logistic_slope),
            Squash::Tanh => x.map(tanh_slope),
        }
    }
}

/// `tanh'(x) = 1 - tanh^2(x)`.
#[inline]
fn tanh_slope<T: Real>(x: T) -> T {
    let t = x.hyperbolic_tangent();
    T::one() - t * t
}

/// The argument of `sigma'` in (3.26), (3.28), (3.29) (erratum E11).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlopeOf {
    /// `sigma'(hbar)`, `hbar = B h`, as (3.26), (3.28), (3.29) print it.
    Hbar,
    /// `sigma'(r)`, as (3.33) differentiates `R = P sigma(r) + rho`: the proof's
    /// cancellation needs this one.
    R,
}

/// The sign of the critic signal's update `rho'` (erratum E12).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RhoSign {
    /// `rho' = -P sigma'(hbar) M^-1 Kv r`, as (3.29) prints it: chosen to cancel the term
    /// of (3.38), whose sign is flipped against (3.37).
    AsPrinted,
    /// `rho' = +P sigma'(hbar) M^-1 Kv r`: the sign that cancels
    /// `R^T P sigma'(hbar) [-M^-1 Kv r]` of (3.37), as the proof needs.
    Proof,
}

/// The logistic sigmoid `sigma(x) = 1 / (1 + exp(-x))` of (3.20).
#[inline]
pub fn logistic<T: Real>(x: T) -> T {
    T::one() / (T::one() + (-x).exponential())
}

/// Its derivative `sigma'(x) = sigma(x) (1 - sigma(x))`.
#[inline]
pub fn logistic_slope<T: Real>(x: T) -> T {
    let s = logistic(x);
    s * (T::one() - s)
}
