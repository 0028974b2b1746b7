//! LuGre observer for the bristle state, which no sensor measures (erratum E8):
//! `z_hat' = v - |v| z_hat / g_nom(v)`, with the controller's nominal friction parameters.

use crate::plant::friction::LugreAxis;
use crate::{Real, Vec6};

/// The observer, one nominal LuGre axis per axis (only `sigma0`, `fc`, `fs`, `vs` matter).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LugreObserver<T: Real = f64> {
    /// Nominal friction parameters.
    pub nominal: [LugreAxis<T>; crate::AXES],
}

impl<T: Real> LugreObserver<T> {
    /// In another scalar.
    pub fn cast<U: Real>(&self) -> LugreObserver<U> {
        LugreObserver {
            nominal: self.nominal.map(|a| a.cast()),
        }
    }

    /// `z_hat'` from the measured velocity and the current estimate.
    #[inline]
    pub fn rate(&self, v: &Vec6<T>, z_hat: &Vec6<T>) -> Vec6<T> {
        let mut out = Vec6::zeros();
        for (o, (p, (&vi, &zi))) in out
            .iter_mut()
            .zip(self.nominal.iter().zip(v.iter().zip(z_hat.iter())))
        {
            *o = p.bristle_rate(vi, zi);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::rk4;
    use crate::Vector6;

    /// With the plant's own parameters the observer's error obeys `d' = -|v| / g(v) d`
    /// exactly (z' is linear in z), so `d(T) = d(0) exp(-integral |v|/g dt)`: it converges.
    #[test]
    fn observer_converges_to_the_true_bristle_state() {
        let p = LugreAxis::PAPER;
        let obs = LugreObserver {
            nominal: [p; crate::AXES],
        };
        let v = |t: f64| Vector6::from_fn(|i, _| 0.1 * libm::sin(t + i as f64));
        let (mut z, mut z_hat, mut decay) =
            (Vector6::zeros(), Vector6::repeat(0.15), Vector6::zeros());
        let h = 1e-3;
        for k in 0..100_000 {
            let t = k as f64 * h;
            z = rk4(&z, h, |c, z| obs.rate(&v(t + c), z));
            z_hat = rk4(&z_hat, h, |c, zh| obs.rate(&v(t + c), zh));
            decay = rk4(&decay, h, |c, _| {
                v(t + c).map(|vi| libm::fabs(vi) / p.g(vi))
            });
        }
        for i in 0..6 {
            let want = 0.15 * libm::exp(-decay[i]);
            assert!(
                ((z_hat[i] - z[i]) - want).abs() < 1e-9,
                "axis {i}: {} vs {want}",
                z_hat[i] - z[i]
            );
            assert!(want < 0.01 * 0.15, "axis {i}: error only fell to {want}");
        }
    }
}
