//! The default geometry (the paper gives neither the object's size nor the fingers'
//! start): a disc of radius [`OBJECT_RADIUS`] at the origin; fingers at
//! [`FINGER_ANGLES_DEG`] start [`START_RADIUS`] from its centre and move radially inward.
//! In each axis's own frame the start is 0 and the contact point is the distance
//! travelled along that axis: `qs_x = 0.05 |cos th|`, `qs_y = 0.05 |sin th|`.

use crate::Vector6;

/// The names of the six axes, in the order of every per-axis value: finger `i` (1-based)
/// owns axes `2 (i - 1)` (its x) and `2 (i - 1) + 1` (its y).
pub const AXIS_NAMES: [&str; crate::AXES] = ["x1", "y1", "x2", "y2", "x3", "y3"];

/// The number of fingers, each with an x and a y axis.
pub const FINGERS: usize = crate::AXES / 2;

/// Angular positions of fingers 1, 2, 3 around the object, degrees.
pub const FINGER_ANGLES_DEG: [f64; 3] = [45.0, 165.0, 285.0];

/// Radius of the default disc object, m.
pub const OBJECT_RADIUS: f64 = 0.03;

/// Distance of the fingers' start from the object's centre, m.
pub const START_RADIUS: f64 = 0.08;

/// The contact point `qs` of each axis for the default geometry, m.
pub fn default_contact_points() -> Vector6 {
    let travel = START_RADIUS - OBJECT_RADIUS;
    let mut qs = Vector6::zeros();
    for (pair, deg) in qs.as_mut_slice().chunks_exact_mut(2).zip(FINGER_ANGLES_DEG) {
        let th = deg.to_radians();
        for (q, c) in pair.iter_mut().zip([libm::cos(th), libm::sin(th)]) {
            *q = travel * libm::fabs(c);
        }
    }
    qs
}

/// One `(x, y)` pair per finger.
pub type FingerPairs = [[f64; 2]; 3];

/// The fingers' frames in the world (the default object's centre at the origin): the
/// world point of each finger's `q = 0`, the world direction (`+1` or `-1`) of the `+` of
/// its two axes (towards the centre), and its approach line's unit direction (radially
/// inward).
pub fn finger_frames() -> (FingerPairs, FingerPairs, FingerPairs) {
    let (mut origin, mut sign, mut line) = ([[0.0; 2]; 3], [[0.0; 2]; 3], [[0.0; 2]; 3]);
    let each = origin.iter_mut().zip(sign.iter_mut()).zip(line.iter_mut());
    for (((o, s), u), deg) in each.zip(FINGER_ANGLES_DEG) {
        let th = deg.to_radians();
        let (c, sn) = (libm::cos(th), libm::sin(th));
        *o = [START_RADIUS * c, START_RADIUS * sn];
        *s = [-libm::copysign(1.0, c), -libm::copysign(1.0, sn)];
        *u = [-c, -sn];
    }
    (origin, sign, line)
}
