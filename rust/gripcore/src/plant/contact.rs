//! The contact / force-sensor law of Section IV, or a shaped object along its normal.

use super::object::ObjectContact;
use crate::Vector6;

/// Object contact: in each axis's own frame the finger approaches its contact point `qs`
/// in the + direction; the sensor reads `lambda = ks (q - qs)` if `q > qs`, else 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Sensor / object stiffness `ks`, N/m, per axis.
    pub ks: Vector6,
    /// Contact points `qs`, m, per axis.
    pub points: Vector6,
    /// A shaped object (`object.shape` other than `"axes"`), which then replaces the
    /// per-axis walls: the fingertips meet its outline along its normal.
    pub object: Option<ObjectContact>,
}

impl Contact {
    /// Contact force `lambda` at positions `q` and velocities `v`, N: the walls' (Section
    /// IV), or a shaped object's components on the axes.
    #[inline(always)]
    pub fn force_at(&self, q: &Vector6, v: &Vector6) -> Vector6 {
        match &self.object {
            None => self.force(q),
            Some(o) => o.force_on_side(q, v, &o.touching(q)).0,
        }
    }

    /// Contact force `lambda` of the walls (Section IV), N.
    #[inline(always)]
    pub fn force(&self, q: &Vector6) -> Vector6 {
        let mut lambda = Vector6::zeros();
        let inputs = q
            .as_slice()
            .iter()
            .zip(self.ks.as_slice().iter().zip(self.points.as_slice()));
        for (l, (&qi, (&ks, &qs))) in lambda.as_mut_slice().iter_mut().zip(inputs) {
            *l = if qi > qs { ks * (qi - qs) } else { 0.0 };
        }
        lambda
    }

    /// Which axes are in contact at `q`: `q > qs` where `ks > 0`.
    #[inline(always)]
    pub fn touching(&self, q: &Vector6) -> [bool; crate::AXES] {
        if let Some(o) = &self.object {
            return o.touching(q);
        }
        let mut on = [false; crate::AXES];
        let inputs = q
            .as_slice()
            .iter()
            .zip(self.ks.as_slice().iter().zip(self.points.as_slice()));
        for (o, (&qi, (&ks, &qs))) in on.iter_mut().zip(inputs) {
            *o = ks > 0.0 && qi > qs;
        }
        on
    }

    /// The contact force of each axis on its side of the contact, `ks (q - qs)` where
    /// `touching` (continued smoothly a little past `qs`, as an integrator step that
    /// meets the contact needs), else 0; and what the force sensor reads, the same but at
    /// least the smallest positive number where touching (so the force gate sees contact).
    #[inline(always)]
    pub fn force_on_side(
        &self,
        q: &Vector6,
        v: &Vector6,
        touching: &[bool; crate::AXES],
    ) -> (Vector6, Vector6) {
        if let Some(o) = &self.object {
            return o.force_on_side(q, v, touching);
        }
        let (mut lambda, mut sensed) = (Vector6::zeros(), Vector6::zeros());
        let inputs = touching.iter().zip(
            q.as_slice()
                .iter()
                .zip(self.ks.as_slice().iter().zip(self.points.as_slice())),
        );
        let outputs = lambda.as_mut_slice().iter_mut().zip(sensed.as_mut_slice());
        for ((l, s), (&on, (&qi, (&ks, &qs)))) in outputs.zip(inputs) {
            if on {
                *l = ks * (qi - qs);
                *s = l.max(f64::MIN_POSITIVE);
            }
        }
        (lambda, sensed)
    }

    /// Penetration `max(q - qs, 0)` per axis (a shaped object: its finger's), m.
    #[inline(always)]
    pub fn penetration(&self, q: &Vector6) -> Vector6 {
        match &self.object {
            None => (q - self.points).map(|d| d.max(0.0)),
            Some(o) => o.penetration(q),
        }
    }

    /// How far past its contact each axis is, m (`> 0` touching): `q - qs`, or for a
    /// shaped object its finger's depth into it; the function whose sign change a step
    /// locates.
    #[inline(always)]
    pub fn gaps(&self, q: &Vector6) -> Vector6 {
        match &self.object {
            None => q - self.points,
            Some(o) => o.depths(q),
        }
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
            object: None,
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
