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
