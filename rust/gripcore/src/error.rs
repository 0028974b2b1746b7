//! Errors: invalid parameters (caught once, at validation) and divergence of a run.

use core::fmt;

/// A parameter broke a rule. Carries the dotted field path (`friction.sigma0`), the axis
/// when the field is per-axis, the offending value and the rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConfigError {
    /// Dotted field path, as in the TOML layout: `section.field`.
    pub field: &'static str,
    /// Index of the axis (0..6) for per-axis fields, or of the element for matrices.
    pub index: Option<usize>,
    /// The value that broke the rule.
    pub value: f64,
    /// The rule, phrased to follow the field: `"must be > 0"`.
    pub rule: &'static str,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.index {
            Some(i) => write!(
                f,
                "{}[{}] {}, got {:?}",
                self.field, i, self.rule, self.value
            ),
            None => write!(f, "{} {}, got {:?}", self.field, self.rule, self.value),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ConfigError {}

/// Which part of the state stopped being finite (or left its physical bound).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Finger position `q`.
    Position,
    /// Finger velocity `v`.
    Velocity,
    /// LuGre bristle state `z`.
    Bristle,
    /// The controller's own state (NN weights, critic, integrators, observer).
    Controller,
    /// The controller's torque `tau` (or its estimate `f_hat`) at a finite state.
    Torque,
    /// The true `f(h)` (3.13) at a finite state.
    Model,
}

impl Quantity {
    /// The quantity's name as the Python API spells it.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Position => "q",
            Quantity::Velocity => "v",
            Quantity::Bristle => "z",
            Quantity::Controller => "controller state",
            Quantity::Torque => "tau",
            Quantity::Model => "f(h)",
        }
    }
}

/// Why a quantity counts as diverged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reason {
    /// NaN or infinite.
    NotFinite,
    /// Finite, but a position beyond [`crate::closed_loop::POSITION_BOUND`].
    OutOfBounds,
}

/// The run stopped because the state became non-finite or absurd, at time `t` on `axis`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divergence {
    /// Time of the first bad state, s.
    pub t: f64,
    /// Axis (0..6) on which it was seen.
    pub axis: usize,
    /// The quantity that went bad.
    pub quantity: Quantity,
    /// How.
    pub reason: Reason,
}

impl fmt::Display for Divergence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let axis = crate::AXIS_NAMES.get(self.axis).copied().unwrap_or("?");
        write!(
            f,
            "simulation diverged at t={} s on axis {} ({}): {} ",
            self.t,
            self.axis,
            axis,
            self.quantity.name()
        )?;
        match self.reason {
            Reason::NotFinite => write!(f, "is not finite"),
            Reason::OutOfBounds => write!(f, "is beyond {} m", crate::closed_loop::POSITION_BOUND),
        }
    }
}
