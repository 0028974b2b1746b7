//! The force loop of (3.24) / (3.49): `tau_f = lambda_d + Kf (lambda_d - lambda)`, gated.

use super::recast;
use crate::{Real, Vec6};

/// When the force loop acts on an axis (erratum E7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceGate {
    /// Only while the axis's force sensor reads contact (`lambda > 0`); the default.
    Contact,
    /// Always, as (3.24) is printed: before contact it pushes the finger off its path.
    Always,
    /// Never: the force loop is removed (the paper's Case 1, object contact).
    Off,
}

/// What `force.desired` means (`force.setpoint`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceSetpoint {
    /// The desired force of each axis, as the paper sets it.
    Axes,
    /// The desired normal force of each finger (on its x axis's entry; its y entry must
    /// be the same); each axis's desired force is that force's component on it at the
    /// finger's contact normal. Needs an object shape.
    Normal,
}

/// Proportional force loop with its gate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceLoop<T: Real = f64> {
    /// Force gain `Kf` per axis.
    pub kf: Vec6<T>,
    /// Gate.
    pub gate: ForceGate,
}

impl<T: Real> ForceLoop<T> {
    /// 1 where the loop acts on the axis, 0 where it does not.
    #[inline]
    pub fn active(&self, lambda: &Vec6<T>) -> Vec6<T> {
        match self.gate {
            ForceGate::Always => Vec6::repeat(T::one()),
            ForceGate::Off => Vec6::zeros(),
            ForceGate::Contact => lambda.map(|l| if l > T::zero() { T::one() } else { T::zero() }),
        }
    }

    /// Force error `lambda_e = lambda_d - lambda`.
    #[inline]
    pub fn error(lambda: &Vec6<T>, lambda_d: &Vec6<T>) -> Vec6<T> {
        lambda_d - lambda
    }

    /// In another scalar.
    pub fn cast<U: Real>(&self) -> ForceLoop<U> {
        ForceLoop {
            kf: recast(&self.kf),
            gate: self.gate,
        }
    }

    /// `tau_f = lambda_d + Kf lambda_e` where the gate is open, 0 where it is shut, N.
    #[inline]
    pub fn torque(&self, lambda: &Vec6<T>, lambda_d: &Vec6<T>) -> Vec6<T> {
        let f = lambda_d + self.kf.component_mul(&Self::error(lambda, lambda_d));
        // Select, not multiply by the gate: a shut gate gives 0 even for an infinite term.
        // The rule of `active`, as one select per axis.
        match self.gate {
            ForceGate::Always => f,
            ForceGate::Off => Vec6::zeros(),
            ForceGate::Contact => {
                f.zip_map(lambda, |f, l| if l > T::zero() { f } else { T::zero() })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vector6;

    #[test]
    fn gate_decides_where_the_force_loop_acts() {
        let ld = Vector6::repeat(0.5);
        let lambda = Vector6::from_column_slice(&[0.0, 0.2, 0.0, 0.5, 1.0, 0.0]);
        let kf = Vector6::repeat(64.0);
        let on_contact = ForceLoop {
            kf,
            gate: ForceGate::Contact,
        }
        .torque(&lambda, &ld);
        let always = ForceLoop {
            kf,
            gate: ForceGate::Always,
        }
        .torque(&lambda, &ld);
        let off = ForceLoop {
            kf,
            gate: ForceGate::Off,
        }
        .torque(&lambda, &ld);
        for i in 0..6 {
            let full = 0.5 + 64.0 * (0.5 - lambda[i]);
            assert!((always[i] - full).abs() < 1e-12);
            let want = if lambda[i] > 0.0 { full } else { 0.0 };
            assert!((on_contact[i] - want).abs() < 1e-12);
        }
        assert_eq!(off, Vector6::zeros());
        // Where the gate is shut the torque is 0 even for an infinite term, and it is
        // open exactly where `active` says.
        let huge = Vector6::repeat(f64::INFINITY);
        for gate in [ForceGate::Contact, ForceGate::Always, ForceGate::Off] {
            let fl = ForceLoop { kf, gate };
            let tau = fl.torque(&lambda, &huge);
            for (t, on) in tau.iter().zip(fl.active(&lambda).iter()) {
                assert_eq!(*t, if *on > 0.0 { f64::INFINITY } else { 0.0 });
            }
        }
    }
}
