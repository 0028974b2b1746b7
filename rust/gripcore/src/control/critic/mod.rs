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
//! `W` of the state (its estimate and rate column by column, [`nn`]) and the coefficients
//! the continuous loop's RK4 stages carry ([`weight_stages`]).

mod controller;
pub mod critic_state;
pub mod design;
pub mod nn;
mod params;
pub mod squash;
#[cfg(test)]
mod tests;
pub mod weight_stages;

use nalgebra::{SMatrix, SVector};

pub use controller::Critic;
pub use critic_state::CriticState;
pub use params::CriticParams;
pub use squash::{logistic, logistic_slope, Basis, RhoSign, SlopeOf, Squash};
pub use weight_stages::CriticStage;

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
