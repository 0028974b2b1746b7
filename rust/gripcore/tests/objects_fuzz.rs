//! Fuzzed objects: any `[object]` section (and force setpoint) is either refused with a
//! `ConfigError` naming an `object.*` or `force.*` field, or runs to its end without a
//! panic, with a divergence reported or finite metrics.
#![allow(clippy::unwrap_used, clippy::panic, missing_docs)]

use gripcore::control::{ControllerKind, ForceSetpoint};
use gripcore::plant::object::ObjectShape;
use gripcore::sim::log::NullSink;
use gripcore::Config;
use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed};

/// A fraction of the field's range, or now and then a value no field should take.
fn value() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![
        1 => Just(Some(f64::NAN)),
        1 => Just(Some(-1.0)),
        1 => Just(Some(1e300)),
        1 => Just(Some(1e-300)),
        60 => Just(None),
    ]
}

/// `lo + u (hi - lo)`, or the odd value.
fn pick(odd: Option<f64>, u: f64, lo: f64, hi: f64) -> f64 {
    odd.unwrap_or(lo + u * (hi - lo))
}

fn shape() -> impl Strategy<Value = ObjectShape> {
    prop_oneof![
        Just(ObjectShape::Axes),
        Just(ObjectShape::Disc),
        Just(ObjectShape::Ellipse),
        Just(ObjectShape::Box)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 96,
        rng_seed: RngSeed::Fixed(24),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn objects_refuse_by_name_or_run_without_panic(
        shape in shape(),
        odd in proptest::collection::vec(value(), 14),
        u in proptest::collection::vec(0.0..1.0_f64, 14),
        normal in any::<bool>(),
        kind in 0..4_usize,
    ) {
        let mut c = Config::default();
        let o = &mut c.object;
        o.shape = shape;
        let ranges = [(-0.03, 0.03), (-0.03, 0.03), (-3.2, 3.2), (0.002, 0.07),
                      (0.002, 0.07), (0.002, 0.07), (0.002, 0.07), (0.002, 0.07),
                      (0.0, 0.01), (0.0, 50.0), (0.0, 1.0), (1e-5, 1e-2), (0.0, 3e-3),
                      (10.0, 3000.0)];
        let v: Vec<f64> = ranges.iter().zip(odd.iter().zip(&u))
            .map(|(&(lo, hi), (&odd, &u))| pick(odd, u, lo, hi)).collect();
        [o.centre_x, o.centre_y, o.orientation, o.radius, o.semi_x, o.semi_y, o.half_x,
         o.half_y, o.corner_radius, o.damping, o.mu, o.slip_velocity, o.preload, o.ks] =
            [v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11], v[12],
             v[13]];
        if normal {
            c.force.setpoint = ForceSetpoint::Normal;
        }
        c.controller.kind = [ControllerKind::Pd, ControllerKind::Pid, ControllerKind::Exact,
                             ControllerKind::Critic][kind];
        c.reference.duration = 0.5;
        c.sim.t_end = 0.8;
        match c.validate() {
            Err(errors) => {
                for e in errors.iter() {
                    prop_assert!(e.field.starts_with("object.") || e.field.starts_with("force."),
                                 "{e:?}");
                }
            }
            Ok(p) => {
                let out = gripcore::sim::run(&p, &mut NullSink, || true);
                if out.divergence.is_none() {
                    prop_assert!(out.metrics.max_tracking_error.is_finite());
                    prop_assert!(out.metrics.max_penetration.is_finite());
                }
            }
        }
    }
}
