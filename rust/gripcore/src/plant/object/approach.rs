//! Where each finger meets the object: its tip leaves its start along its approach line
//! (towards the gripper's centre) until the line meets the outline. That point, the
//! outward normal there and the distance travelled (the approach depth) are the finger's
//! contact; the reference path ends there, `preload` further on.

use super::{axes, pairs, ObjectContact, FINGERS};
use crate::Vector6;

/// Each finger's contact with the object, as its approach line meets the outline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach {
    /// Contact points, world, m.
    pub point: [[f64; 2]; FINGERS],
    /// Outward normals there, world.
    pub normal: [[f64; 2]; FINGERS],
    /// Distance along the approach line from the tip's start to the contact, m.
    pub depth: [f64; FINGERS],
    /// The positions `q` (axis frames) of the contacts, m.
    pub contact: Vector6,
}

/// Why a finger cannot make its contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Unreachable {
    /// The tip starts inside the object (finger index).
    StartsInside(usize),
    /// The approach line misses the object within `2 stroke` (finger index).
    Misses(usize),
    /// The contact lies beyond the stroke (finger index, depth in m).
    BeyondStroke(usize, f64),
}

impl ObjectContact {
    /// The fingers' contacts from `start` (axis frames) along the unit world directions
    /// `line`, each within `stroke` metres of travel.
    pub fn approach(
        &self,
        start: &Vector6,
        line: &[[f64; 2]; FINGERS],
        stroke: f64,
    ) -> Result<Approach, Unreachable> {
        let tips = self.tips(start);
        let mut a = Approach {
            point: [[0.0; 2]; FINGERS],
            normal: [[0.0; 2]; FINGERS],
            depth: [0.0; FINGERS],
            contact: *start,
        };
        let mut q = pairs(start);
        let each = tips.iter().zip(line).zip(&self.sign).zip(q.iter_mut());
        let out = a
            .point
            .iter_mut()
            .zip(a.normal.iter_mut())
            .zip(a.depth.iter_mut());
        for (i, ((((tip, u), sign), q), ((point, normal), depth))) in each.zip(out).enumerate() {
            let local = self.pose.to_local(*tip);
            let u_local = {
                let (c, s) = (self.pose.cos, self.pose.sin);
                [c * u[0] + s * u[1], -s * u[0] + c * u[1]]
            };
            let s = match self.shape.ray_hit(local, u_local, 2.0 * stroke) {
                None => return Err(Unreachable::Misses(i)),
                Some(s) if s <= 0.0 => return Err(Unreachable::StartsInside(i)),
                Some(s) if s > stroke => return Err(Unreachable::BeyondStroke(i, s)),
                Some(s) => s,
            };
            *point = [tip[0] + s * u[0], tip[1] + s * u[1]];
            *normal = self.distance(*point).1;
            *depth = s;
            // The tip moves sign_j dq_j along world axis j: dq = s u sign.
            *q = [q[0] + s * u[0] * sign[0], q[1] + s * u[1] * sign[1]];
        }
        a.contact = axes(&q);
        Ok(a)
    }

    /// Each axis's share of a normal force `lambda_n` per finger at normals `normal`: the
    /// components its sensor reads, `-sign_j n_j lambda_n`, N.
    pub fn normal_components(
        &self,
        normal: &[[f64; 2]; FINGERS],
        lambda_n: &[f64; FINGERS],
    ) -> Vector6 {
        let mut out = [[0.0; 2]; FINGERS];
        for (((o, n), s), &l) in out.iter_mut().zip(normal).zip(&self.sign).zip(lambda_n) {
            *o = [-s[0] * n[0] * l, -s[1] * n[1] * l];
        }
        axes(&out)
    }
}
