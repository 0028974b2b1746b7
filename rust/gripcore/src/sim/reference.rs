//! Reference trajectories: the paper's straight line at constant speed and a minimum-jerk
//! alternative, each from `start` to `end` in `duration` seconds and then holding `end`.

use crate::control::Desired;
use crate::Vector6;

/// The reference's shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceKind {
    /// Constant speed (the paper): `q_d = q0 + (qf - q0) t / T`, `a_d = 0`.
    Line,
    /// Minimum jerk: `s = 10 u^3 - 15 u^4 + 6 u^5`, `u = t / T`, smooth at both ends.
    MinJerk,
}

/// A validated reference path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Shape.
    pub kind: ReferenceKind,
    /// Start `q0`, m.
    pub start: Vector6,
    /// End `qf`, m.
    pub end: Vector6,
    /// Travel time `T`, s (> 0).
    pub duration: f64,
}

impl Reference {
    /// The reference at time `t`.
    #[inline]
    pub fn at(&self, t: f64) -> Desired {
        self.at_phase(t, t < self.duration)
    }

    /// The reference at `t` on one side of the end of the path: `moving` continues the
    /// travel's formula past `duration` (the smooth continuation an integrator step that
    /// meets the end needs); otherwise it holds `end`.
    #[inline]
    pub fn at_phase(&self, t: f64, moving: bool) -> Desired {
        let span = self.end - self.start;
        let t_total = self.duration;
        if !moving {
            return Desired {
                q: self.end,
                v: Vector6::zeros(),
                a: Vector6::zeros(),
            };
        }
        let u = (t / t_total).max(0.0);
        let (s, ds, dds) = match self.kind {
            ReferenceKind::Line => (u, 1.0 / t_total, 0.0),
            ReferenceKind::MinJerk => {
                let (u2, u3) = (u * u, u * u * u);
                (
                    10.0 * u3 - 15.0 * u3 * u + 6.0 * u3 * u2,
                    (30.0 * u2 - 60.0 * u3 + 30.0 * u2 * u2) / t_total,
                    (60.0 * u - 180.0 * u2 + 120.0 * u3) / (t_total * t_total),
                )
            }
        };
        Desired {
            q: self.start + span * s,
            v: span * ds,
            a: span * dds,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference(kind: ReferenceKind) -> Reference {
        Reference {
            kind,
            start: Vector6::repeat(0.01),
            end: Vector6::repeat(0.05),
            duration: 2.0,
        }
    }

    #[test]
    fn line_is_constant_speed_then_holds() {
        let r = reference(ReferenceKind::Line);
        let d = r.at(0.5);
        assert!((d.q[0] - 0.02).abs() < 1e-15);
        assert!((d.v[3] - 0.02).abs() < 1e-15);
        assert_eq!(d.a, Vector6::zeros());
        let hold = r.at(3.0);
        assert_eq!(hold.q, Vector6::repeat(0.05));
        assert_eq!(hold.v, Vector6::zeros());
    }

    /// Min-jerk velocity and acceleration are the derivatives of its position.
    #[test]
    fn min_jerk_derivatives_match_finite_differences() {
        let r = reference(ReferenceKind::MinJerk);
        let h = 1e-5;
        for &t in &[0.1, 0.7, 1.0, 1.6, 1.99] {
            let fd_v = (r.at(t + h).q - r.at(t - h).q) / (2.0 * h);
            let fd_a = (r.at(t + h).v - r.at(t - h).v) / (2.0 * h);
            assert!((fd_v - r.at(t).v).norm() < 1e-8);
            assert!((fd_a - r.at(t).a).norm() < 1e-6);
        }
        assert!((r.at(1.0).q[0] - 0.03).abs() < 1e-15);
        assert!(r.at(0.0).v.norm() == 0.0 && (r.at(2.0 - 1e-9).v.norm() < 1e-9));
    }
}
