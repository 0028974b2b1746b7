//! The contact / force-sensor law of Section IV.

use crate::Vector6;

/// Object contact: in each axis's own frame the finger approaches its contact point `qs`
/// in the + direction; the sensor reads `lambda = ks (q - qs)` if `q > qs`, else 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Sensor / object stiffness `ks`, N/m, per axis.
    pub ks: Vector6,
    /// Contact points `qs`, m, per axis.
    pub points: Vector6,
}

impl Contact {
    /// Contact force `lambda` (Section IV), N.
    #[inline]
    pub fn force(&self, q: &Vector6) -> Vector6 {
        let mut lambda = Vector6::zeros();
        let inputs = q.iter().zip(self.ks.iter().zip(self.points.iter()));
        for (l, (&qi, (&ks, &qs))) in lambda.iter_mut().zip(inputs) {
            *l = if qi > qs { ks * (qi - qs) } else { 0.0 };
        }
        lambda
    }

    /// Penetration `max(q - qs, 0)` per axis, m.
    #[inline]
    pub fn penetration(&self, q: &Vector6) -> Vector6 {
        (q - self.points).map(|d| d.max(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_is_zero_before_contact_and_linear_after() {
        let c = Contact {
            ks: Vector6::repeat(300.0),
            points: Vector6::repeat(0.02),
        };
        let q = Vector6::from_column_slice(&[0.0, 0.019_999, 0.02, 0.021, 0.03, -1.0]);
        let l = c.force(&q);
        assert_eq!(&l.as_slice()[..3], &[0.0, 0.0, 0.0]);
        assert!((l[3] - 0.3).abs() < 1e-12);
        assert!((l[4] - 3.0).abs() < 1e-12);
        assert_eq!(l[5], 0.0);
        assert!((c.penetration(&q)[4] - 0.01).abs() < 1e-15);
    }
}
