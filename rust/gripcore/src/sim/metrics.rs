//! Online metrics, updated at every step (not only at logged samples), allocation-free.

use crate::Vector6;

/// One instant as the metrics see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation<'a> {
    /// Time, s.
    pub t: f64,
    /// Tracking error `e = q - q_d`, m.
    pub e: &'a Vector6,
    /// True contact force, N.
    pub lambda: &'a Vector6,
    /// Desired force, N.
    pub lambda_d: &'a Vector6,
    /// Penetration into the object, m.
    pub penetration: &'a Vector6,
    /// NN approximation error `f(h) - f_hat`, N.
    pub nn_error: &'a Vector6,
}

/// The metrics of a run. Times are `inf` for events that never happened.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// RMS of `e` over all steps and axes, m.
    pub rms_tracking_error: f64,
    /// Largest `|e|` over the run, m.
    pub max_tracking_error: f64,
    /// Largest `|e|` for `t >= 1 s`, m (the paper's "within about 1 s"); NaN for a run
    /// that ends before 1 s (nothing measured, rather than a perfect 0).
    pub max_tracking_error_after_1s: f64,
    /// Time after which `max |e|` stays within the settling band, s.
    pub settling_time: f64,
    /// The settling band: 2 % of the longest path, m.
    pub settling_band: f64,
    /// First time each axis's force sensor read contact, s (`inf`: never).
    pub contact_time: Vector6,
    /// Whether each axis ever made contact.
    pub contact_made: [bool; crate::AXES],
    /// `lambda_d - lambda` at the end, N.
    pub final_force_error: Vector6,
    /// Largest `lambda - lambda_d` over the run, clipped at 0, N.
    pub force_overshoot: Vector6,
    /// Largest penetration into the object over all axes, m.
    pub max_penetration: f64,
    /// RMS of `f(h) - f_hat` over all steps and axes, N.
    pub rms_nn_error: f64,
}

/// A sum of squares kept as `scale^2 * ssq`, so that it cannot overflow for any finite
/// terms (the scaling of LAPACK's `dnrm2`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct SumOfSquares {
    scale: f64,
    ssq: f64,
}

/// `v.amax()` to the bit, NaNs included: nalgebra's fold `a = if a >= |b| { a } else { |b| }`
/// from `|v_0|`, written `a > |b|`, which picks the same value (two equal absolute values
/// have the same bits) and the same NaN (`|b|` when either is NaN), as one max instruction
/// per component where nalgebra's form compiled to a compare and a blend.
#[inline(always)]
fn amax(v: &Vector6) -> f64 {
    let mut abs = v.iter().map(|x| x.abs());
    let first = abs.next().unwrap_or(0.0);
    abs.fold(first, |a, b| if a > b { a } else { b })
}

impl SumOfSquares {
    const ZERO: SumOfSquares = SumOfSquares {
        scale: 0.0,
        ssq: 0.0,
    };

    /// Add the squares of `v`, whose largest absolute value is `a` (`amax(v)`).
    #[inline]
    fn add(&mut self, v: &Vector6, a: f64) {
        if a == 0.0 {
            return;
        }
        let s = (v / a).norm_squared(); // in [1, 6]
        if a > self.scale {
            let r = self.scale / a;
            self.ssq = self.ssq * r * r + s;
            self.scale = a;
        } else {
            let r = a / self.scale;
            self.ssq += s * r * r;
        }
    }

    /// `sqrt(sum / n)`.
    fn rms(&self, n: f64) -> f64 {
        self.scale * libm::sqrt(self.ssq / n)
    }
}

/// Accumulates [`Metrics`] one observation at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricsAccumulator {
    m: Metrics,
    sum_e2: SumOfSquares,
    sum_nn2: SumOfSquares,
    count: u64,
    settle_pending: bool,
}

impl MetricsAccumulator {
    /// Fresh accumulator; `settling_band` is the tolerance on `max |e|`, m.
    pub fn new(settling_band: f64) -> Self {
        MetricsAccumulator {
            m: Metrics {
                rms_tracking_error: 0.0,
                max_tracking_error: 0.0,
                // NaN until an instant at t >= 1 s: `max` takes the other operand
                max_tracking_error_after_1s: f64::NAN,
                settling_time: 0.0,
                settling_band,
                contact_time: Vector6::repeat(f64::INFINITY),
                contact_made: [false; crate::AXES],
                final_force_error: Vector6::zeros(),
                force_overshoot: Vector6::zeros(),
                max_penetration: 0.0,
                rms_nn_error: 0.0,
            },
            sum_e2: SumOfSquares::ZERO,
            sum_nn2: SumOfSquares::ZERO,
            count: 0,
            settle_pending: false,
        }
    }

    /// Add one instant.
    #[inline]
    pub fn observe(&mut self, o: &Observation<'_>) {
        let m = &mut self.m;
        let e_max = amax(o.e);
        self.sum_e2.add(o.e, e_max);
        self.sum_nn2.add(o.nn_error, amax(o.nn_error));
        self.count += 1;
        m.max_tracking_error = m.max_tracking_error.max(e_max);
        if o.t >= 1.0 {
            m.max_tracking_error_after_1s = m.max_tracking_error_after_1s.max(e_max);
        }
        if self.settle_pending {
            m.settling_time = o.t;
        }
        self.settle_pending = e_max.is_nan() || e_max > m.settling_band;
        for (i, &l) in o.lambda.iter().enumerate() {
            if l > 0.0 {
                if let (Some(made), Some(t)) =
                    (m.contact_made.get_mut(i), m.contact_time.get_mut(i))
                {
                    if !*made {
                        *made = true;
                        *t = o.t;
                    }
                }
            }
        }
        m.final_force_error = o.lambda_d - o.lambda;
        m.force_overshoot = m
            .force_overshoot
            .zip_map(&(o.lambda - o.lambda_d), f64::max);
        m.max_penetration = m.max_penetration.max(o.penetration.max());
    }

    /// The metrics of a run that stopped at a divergence: those of its finite samples,
    /// except that it never settled (`settling_time = inf`); with only its initial
    /// instant (a divergence at the first step) nothing was measured, so every measure
    /// is NaN rather than the perfect zeros of a run that has not started.
    pub fn diverged(&self) -> Metrics {
        if self.count <= 1 {
            return MetricsAccumulator { count: 0, ..*self }.metrics();
        }
        let mut m = self.metrics();
        m.settling_time = f64::INFINITY;
        m
    }

    /// The metrics so far.
    ///
    /// With no observation at all (a run that diverged at its first step) every measure
    /// is NaN: nothing was measured, and nothing reads as perfect.
    pub fn metrics(&self) -> Metrics {
        let mut m = self.m;
        if self.count == 0 {
            let nan = f64::NAN;
            m.rms_tracking_error = nan;
            m.max_tracking_error = nan;
            m.max_tracking_error_after_1s = nan;
            m.settling_time = nan;
            m.final_force_error = Vector6::repeat(nan);
            m.force_overshoot = Vector6::repeat(nan);
            m.max_penetration = nan;
            m.rms_nn_error = nan;
            return m;
        }
        let n = (self.count.max(1) * crate::AXES as u64) as f64;
        m.rms_tracking_error = self.sum_e2.rms(n);
        m.rms_nn_error = self.sum_nn2.rms(n);
        if self.settle_pending {
            m.settling_time = f64::INFINITY;
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest::proptest! {
        /// `amax` is nalgebra's, bit for bit, for any values: signed zeros, infinities
        /// and NaNs of any sign and payload included.
        #[test]
        fn amax_is_nalgebras(bits in proptest::array::uniform6(proptest::prop_oneof![
            proptest::num::u64::ANY,
            proptest::sample::select(vec![0u64, 1 << 63, 0x7ff0 << 48, 0xfff0 << 48,
                0x7ff8 << 48, 0xfff8_0000_0000_0001, 0x3ff0 << 48, 0xbff0 << 48]),
        ])) {
            let v = Vector6::from_fn(|i, _| f64::from_bits(bits[i]));
            proptest::prop_assert_eq!(amax(&v).to_bits(), v.amax().to_bits());
        }
    }

    #[test]
    fn metrics_of_a_known_sequence() {
        let mut acc = MetricsAccumulator::new(0.01);
        let ld = Vector6::repeat(1.0);
        let zero = Vector6::zeros();
        for k in 0..=30 {
            let t = k as f64 * 0.1;
            let e = Vector6::repeat(if t < 1.55 { 0.1 } else { 0.001 });
            let mut lambda = Vector6::zeros();
            if t >= 2.0 {
                lambda[2] = 1.5;
            }
            let pen = lambda / 300.0;
            acc.observe(&Observation {
                t,
                e: &e,
                lambda: &lambda,
                lambda_d: &ld,
                penetration: &pen,
                nn_error: &zero,
            });
        }
        let m = acc.metrics();
        assert_eq!(m.max_tracking_error, 0.1);
        assert_eq!(m.max_tracking_error_after_1s, 0.1);
        assert!((m.settling_time - 1.6).abs() < 1e-12);
        assert!(m.contact_made[2] && !m.contact_made[0]);
        assert!((m.contact_time[2] - 2.0).abs() < 1e-12 && m.contact_time[0].is_infinite());
        assert!((m.force_overshoot[2] - 0.5).abs() < 1e-12 && m.force_overshoot[0] == 0.0);
        assert!((m.final_force_error[2] + 0.5).abs() < 1e-12 && m.final_force_error[0] == 1.0);
        assert!((m.max_penetration - 0.005).abs() < 1e-15);
        let want = ((16.0 * 0.01 + 15.0 * 1e-6) / 31.0_f64).sqrt();
        assert!((m.rms_tracking_error - want).abs() < 1e-12);
    }

    /// The RMS of huge finite errors is finite (no overflow of the sum of squares).
    #[test]
    fn rms_of_huge_values_does_not_overflow() {
        let mut acc = MetricsAccumulator::new(0.01);
        let z = Vector6::zeros();
        for k in 0..10 {
            let e = Vector6::repeat(1e300 * (1.0 + k as f64));
            acc.observe(&Observation {
                t: k as f64,
                e: &e,
                lambda: &z,
                lambda_d: &z,
                penetration: &z,
                nn_error: &e,
            });
        }
        let want = 1e300 * ((1..=10).map(|k| (k * k) as f64).sum::<f64>() / 10.0).sqrt();
        let m = acc.metrics();
        assert!(
            (m.rms_tracking_error / want - 1.0).abs() < 1e-12,
            "{}",
            m.rms_tracking_error
        );
        assert!((m.rms_nn_error / want - 1.0).abs() < 1e-12);
    }

    /// No observation, or only the initial instant of a run that diverged at its first
    /// step, measures nothing: NaN, not 0.
    #[test]
    fn metrics_of_nothing_are_nan_not_perfect() {
        let mut acc = MetricsAccumulator::new(0.01);
        let z = Vector6::zeros();
        acc.observe(&Observation {
            t: 0.0,
            e: &z,
            lambda: &z,
            lambda_d: &z,
            penetration: &z,
            nn_error: &z,
        });
        assert_eq!(acc.metrics().rms_tracking_error, 0.0);
        let m = acc.diverged();
        assert!(m.rms_tracking_error.is_nan() && m.max_tracking_error.is_nan());
        assert!(m.settling_time.is_nan() && m.rms_nn_error.is_nan());
        assert!(m.final_force_error.iter().all(|x| x.is_nan()));
        assert!(!m.contact_made.iter().any(|&c| c));
    }
}
