//! What counts as a divergence of a sample or of a controller, for every loop: the closed
//! loop and the sampled loop over any plant check the same things.

use super::log::Record;
use crate::control::Controller;
use crate::error::{Divergence, Quantity, Reason};
use crate::integrate::State;
use crate::Vector6;

/// The first non-finite value of a sample, as a divergence at its time: the command and
/// its parts and `f_hat` (`tau`), `f(h)`, the weights' norm (`controller state`), the
/// contact force and the setpoint. Every array a run returns is finite, or the run is a
/// divergence. `f(h)` is checked only where the plant's model is known (a plant behind
/// the `Plant` trait may not give its friction; then `f(h)` is NaN by design).
pub(super) fn sample_divergence(r: &Record, model_known: bool) -> Option<Divergence> {
    // The fast path: every value finite (one branch-free pass); only a failing sample is
    // searched for its first non-finite value. A NaN or an infinity makes a sum NaN or
    // infinite (IEEE sums never turn back to finite), so per-axis sums of the values are
    // all finite when every value is: one vectorised pass of adds and one reduction for
    // the whole sample. Finite values whose sum overflows are searched too, and found fine.
    let c = &r.command;
    let mut lanes = [0.0; crate::AXES];
    let mut add = |v: &Vector6| {
        for (l, a) in lanes.iter_mut().zip(v.as_slice()) {
            *l += a;
        }
    };
    for v in [&c.tau, &c.pd, &c.nn, &c.robust, &c.force, &c.f_hat] {
        add(v);
    }
    for v in [&r.force, &r.q_des, &r.v_des] {
        add(v);
    }
    if model_known {
        add(&r.f_true);
    }
    let finite = lanes
        .iter()
        .fold(r.weights_norm.is_finite(), |ok, l| ok & l.is_finite());
    if finite {
        return None;
    }
    let bad = |v: &Vector6| v.iter().position(|a| !a.is_finite());
    let c = &r.command;
    let found = bad(&c.tau)
        .or_else(|| bad(&c.pd))
        .or_else(|| bad(&c.nn))
        .or_else(|| bad(&c.robust))
        .or_else(|| bad(&c.force))
        .or_else(|| bad(&c.f_hat))
        .map(|axis| (axis, Quantity::Torque))
        .or_else(|| {
            let model = model_known.then(|| bad(&r.f_true)).flatten();
            model.map(|axis| (axis, Quantity::Model))
        })
        .or_else(|| (!r.weights_norm.is_finite()).then_some((0, Quantity::Controller)))
        .or_else(|| bad(&r.force).map(|axis| (axis, Quantity::Position)))
        .or_else(|| bad(&r.q_des).map(|axis| (axis, Quantity::Position)))
        .or_else(|| bad(&r.v_des).map(|axis| (axis, Quantity::Velocity)));
    found.map(|(axis, quantity)| Divergence {
        t: r.t,
        axis,
        quantity,
        reason: Reason::NotFinite,
    })
}

/// Whether every value of `v` lies within `bound`: `|a| <= bound` is false for NaN, so
/// this is "no `a` with `a.is_nan() || a.abs() > bound`" without a branch per value.
#[inline(always)]
pub(super) fn within(v: &Vector6, bound: f64) -> bool {
    v.as_slice()
        .iter()
        .fold(true, |ok, a| ok & (libm::fabs(*a) <= bound))
}

/// Finite weights whose norm overflows are a divergence of the controller's state too.
pub(super) fn weights_overflow<C: Controller>(
    c: &C,
    state: &C::State,
) -> Option<(usize, Quantity)> {
    let norm = c.weights_norm(state);
    (!norm.is_finite()).then_some((0, Quantity::Controller))
}

/// The first axis of `v` that is NaN or beyond `bound` (the search after a failed
/// fast path).
pub(super) fn first_bad(v: &Vector6, bound: f64) -> Option<usize> {
    v.iter().position(|a| a.is_nan() || a.abs() > bound)
}

/// The controller's state at fault: a non-finite value (its axis) or an overflowing
/// weights' norm.
pub(super) fn controller_fault<C: Controller>(
    c: &C,
    state: &C::State,
) -> Option<(usize, Quantity)> {
    state
        .first_non_finite()
        .map(|i| (i % crate::AXES, Quantity::Controller))
        .or_else(|| weights_overflow(c, state))
}

/// The divergence at `t` of the fault found, where a finite position beyond the bound is
/// out of bounds and every other fault is a value that stopped being finite.
pub(super) fn divergence_at(
    t: f64,
    (axis, quantity): (usize, Quantity),
    q: &Vector6,
) -> Divergence {
    let finite = quantity == Quantity::Position && q.get(axis).is_some_and(|q| q.is_finite());
    Divergence {
        t,
        axis,
        quantity,
        reason: if finite {
            Reason::OutOfBounds
        } else {
            Reason::NotFinite
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::Command;

    fn finite_record() -> Record {
        let v = Vector6::from_fn(|i, _| -1e300 + i as f64);
        let part = Vector6::repeat(-0.0);
        Record {
            t: 0.5,
            q: v,
            q_des: v,
            v,
            v_des: v,
            z: v,
            force: v,
            force_des: v,
            command: Command::from_parts(part, part, part, v, part),
            f_true: v,
            weights_norm: 1e308,
        }
    }

    /// Every checked value, made infinite or NaN on any axis, is found; finite extremes
    /// and negative zeros are not; `f(h)` counts only where the model is known.
    #[test]
    fn fast_path_finds_every_non_finite_value() {
        assert_eq!(sample_divergence(&finite_record(), true), None);
        // Finite values whose sums overflow are searched, and found fine.
        let mut big = finite_record();
        (big.command.tau, big.command.pd) = (Vector6::repeat(f64::MAX), Vector6::repeat(f64::MAX));
        big.f_true = Vector6::repeat(-f64::MAX);
        assert_eq!(sample_divergence(&big, true), None);
        for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            for axis in 0..crate::AXES {
                for field in 0..10 {
                    let mut r = finite_record();
                    let c = &mut r.command;
                    let v = match field {
                        0 => &mut c.tau,
                        1 => &mut c.pd,
                        2 => &mut c.nn,
                        3 => &mut c.robust,
                        4 => &mut c.force,
                        5 => &mut c.f_hat,
                        6 => &mut r.force,
                        7 => &mut r.q_des,
                        8 => &mut r.v_des,
                        _ => &mut r.f_true,
                    };
                    v[axis] = bad;
                    let d = sample_divergence(&r, true).expect("found");
                    assert_eq!((d.axis, d.reason), (axis, Reason::NotFinite));
                    assert_eq!(sample_divergence(&r, false).is_none(), field == 9);
                }
            }
            let mut r = finite_record();
            r.weights_norm = bad;
            assert_eq!(
                sample_divergence(&r, true).map(|d| d.quantity),
                Some(Quantity::Controller)
            );
        }
    }
}
