//! Validation of the `[object]` section and of `force.setpoint`: the shape's own rules,
//! the fingers' contacts where their approach lines meet it (each within the stroke), and
//! the desired forces of a normal setpoint.

use super::geometry::{finger_frames, START_RADIUS};
use super::Config;
use crate::control::ForceSetpoint;
use crate::error::{ConfigError, ConfigErrors, Index};
use crate::plant::object::approach::{Approach, Unreachable};
use crate::plant::object::{axes, pairs, ContactLaw, ObjectContact, ObjectShape, Pose, Shape};
use crate::Vector6;

/// A finger's travel along its approach line may reach the gripper's centre, m.
pub const STROKE: f64 = START_RADIUS;

/// What a shaped object gives the run: the object, the fingers' contacts, the path's end
/// and the desired forces.
pub(super) struct Object {
    pub(super) contact: ObjectContact,
    pub(super) approach: Approach,
    pub(super) end: Vector6,
    pub(super) lambda_d: Vector6,
}

fn error(
    errors: &mut ConfigErrors,
    field: &'static str,
    index: Option<Index>,
    value: f64,
    rule: &'static str,
) {
    errors.push(ConfigError {
        field,
        index,
        value,
        rule,
    });
}

/// The outline the section describes, if its rules hold.
fn shape(c: &Config, errors: &mut ConfigErrors) -> Option<Shape> {
    let o = &c.object;
    match o.shape {
        ObjectShape::Axes => None,
        ObjectShape::Disc => Some(Shape::Disc { radius: o.radius }),
        ObjectShape::Ellipse => Some(Shape::Ellipse {
            a: o.semi_x,
            b: o.semi_y,
        }),
        ObjectShape::Box => {
            if o.corner_radius > o.half_x.min(o.half_y) {
                let rule = "must be <= the smaller of object.half_x and object.half_y";
                error(errors, "object.corner_radius", None, o.corner_radius, rule);
                return None;
            }
            Some(Shape::RoundedBox {
                hx: o.half_x,
                hy: o.half_y,
                rc: o.corner_radius,
            })
        }
    }
}

/// The shaped object of a run (`None` for `shape = "axes"` or a broken rule, which is
/// then in `errors`). Call only when every field obeys its own rule.
pub(super) fn object(c: &Config, errors: &mut ConfigErrors) -> Option<Object> {
    let normal_setpoint = c.force.setpoint == ForceSetpoint::Normal;
    let Some(shape) = shape(c, errors) else {
        if normal_setpoint && c.object.shape == ObjectShape::Axes {
            let rule = "= \"normal\" needs an object.shape other than \"axes\" (a contact normal)";
            error(errors, "force.setpoint", None, f64::NAN, rule);
        }
        return None;
    };
    let o = &c.object;
    let (origin, sign, line) = finger_frames();
    let contact = ObjectContact {
        shape,
        pose: Pose::new(o.centre_x, o.centre_y, o.orientation),
        law: ContactLaw {
            ks: o.ks,
            damping: o.damping,
            mu: o.mu,
            slip_velocity: o.slip_velocity,
        },
        origin,
        sign,
    };
    let approach = match contact.approach(&c.reference.start, &line, STROKE) {
        Ok(a) => a,
        Err(why) => {
            let (i, value, rule) = match why {
                Unreachable::StartsInside(i) => (i, 0.0, "puts the object over a finger's start (index: the finger's x axis)"),
                Unreachable::Misses(i) => (i, f64::NAN, "puts the object off a finger's approach line: it cannot reach it (index: the finger's x axis)"),
                Unreachable::BeyondStroke(i, s) => (i, s, "puts a finger's contact beyond its stroke of 0.08 m along its approach line (value: the distance; index: the finger's x axis)"),
            };
            error(
                errors,
                "object.shape",
                Some(Index::Axis(2 * i)),
                value,
                rule,
            );
            return None;
        }
    };
    // The path ends `preload` past each contact along the approach line.
    let mut end = pairs(&approach.contact);
    for ((e, u), s) in end.iter_mut().zip(&line).zip(&sign) {
        *e = [
            e[0] + o.preload * u[0] * s[0],
            e[1] + o.preload * u[1] * s[1],
        ];
    }
    let lambda_d = if normal_setpoint {
        let d = pairs(&c.force.desired);
        for (i, [x, y]) in d.iter().enumerate() {
            if x.to_bits() != y.to_bits() {
                let rule = "must give each finger one normal force when force.setpoint = \"normal\": its y entry equal to its x entry";
                error(
                    errors,
                    "force.desired",
                    Some(Index::Axis(2 * i + 1)),
                    *y,
                    rule,
                );
            }
        }
        contact.normal_components(&approach.normal, &d.map(|[x, _]| x))
    } else {
        c.force.desired
    };
    Some(Object {
        contact,
        approach,
        end: c.reference.end.unwrap_or(axes(&end)),
        lambda_d,
    })
}
