//! Fixed-step classical Runge-Kutta (RK4) over fixed-size state.

use crate::Real;
use nalgebra::SMatrix;

/// A state that RK4 can integrate: a point of a real vector space of fixed size.
pub trait State: Copy + core::fmt::Debug {
    /// `self + a * d`.
    fn axpy(&self, a: f64, d: &Self) -> Self;
    /// Index of the first non-finite component, if any.
    fn first_non_finite(&self) -> Option<usize>;
}

impl State for f64 {
    #[inline]
    fn axpy(&self, a: f64, d: &Self) -> Self {
        self + a * d
    }
    fn first_non_finite(&self) -> Option<usize> {
        (!self.is_finite()).then_some(0)
    }
}

impl<T: Real, const R: usize, const C: usize> State for SMatrix<T, R, C> {
    #[inline]
    fn axpy(&self, a: f64, d: &Self) -> Self {
        let a = T::of(a);
        let mut out = *self;
        out.zip_apply(d, |o, di| *o += a * di);
        out
    }
    fn first_non_finite(&self) -> Option<usize> {
        self.iter().position(|x| !x.to_f64().is_finite())
    }
}

impl State for () {
    #[inline]
    fn axpy(&self, _: f64, _: &Self) -> Self {}
    fn first_non_finite(&self) -> Option<usize> {
        None
    }
}

impl<A: State, B: State> State for (A, B) {
    #[inline]
    fn axpy(&self, a: f64, d: &Self) -> Self {
        (self.0.axpy(a, &d.0), self.1.axpy(a, &d.1))
    }
    fn first_non_finite(&self) -> Option<usize> {
        self.0
            .first_non_finite()
            .or_else(|| self.1.first_non_finite())
    }
}

/// One classical RK4 step of `x' = f(c, x)` from `x` with step `h`, where `c` is the
/// stage's time offset within the step (0, h/2, h).
#[inline]
pub fn rk4<S: State>(x: &S, h: f64, mut f: impl FnMut(f64, &S) -> S) -> S {
    let k1 = f(0.0, x);
    rk4_with_k1(x, h, k1, f)
}

/// RK4 with the first stage `k1 = f(0, x)` already evaluated (the closed loop evaluates it
/// anyway to log and measure the sample).
#[inline]
pub fn rk4_with_k1<S: State>(x: &S, h: f64, k1: S, mut f: impl FnMut(f64, &S) -> S) -> S {
    let half = 0.5 * h;
    let k2 = f(half, &x.axpy(half, &k1));
    let k3 = f(half, &x.axpy(half, &k2));
    let k4 = f(h, &x.axpy(h, &k3));
    let sixth = h / 6.0;
    x.axpy(sixth, &k1)
        .axpy(2.0 * sixth, &k2)
        .axpy(2.0 * sixth, &k3)
        .axpy(sixth, &k4)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// Harmonic oscillator with forcing: x'' = -x + sin(2t), known solution; halving the
    /// step divides the error by ~16 (fourth order).
    #[test]
    fn rk4_is_fourth_order() {
        // x(t) = cos t + (2/3) sin t - (1/3) sin 2t solves x'' + x = sin 2t, x(0)=1, x'(0)=0.
        let exact = |t: f64| libm::cos(t) + 2.0 / 3.0 * libm::sin(t) - libm::sin(2.0 * t) / 3.0;
        let err = |n: usize| {
            let h = 4.0 / n as f64;
            let mut x = Vector2::new(1.0, 0.0);
            for k in 0..n {
                let t = k as f64 * h;
                x = rk4(&x, h, |c, x: &Vector2<f64>| {
                    Vector2::new(x[1], -x[0] + libm::sin(2.0 * (t + c)))
                });
            }
            (x[0] - exact(4.0)).abs()
        };
        let errs: Vec<f64> = [20, 40, 80, 160].iter().map(|&n| err(n)).collect();
        for w in errs.windows(2) {
            let ratio = w[0] / w[1];
            assert!(
                (14.0..18.5).contains(&ratio),
                "error ratio {ratio} not ~16: {errs:?}"
            );
        }
    }

    #[test]
    fn tuple_state_integrates_both_parts() {
        let x = (1.0_f64, Vector2::new(1.0, 2.0));
        let y = rk4(&x, 0.1, |_, s: &(f64, Vector2<f64>)| (-s.0, -s.1));
        let decay = libm::exp(-0.1);
        assert!((y.0 - decay).abs() < 1e-6);
        assert!((y.1[1] - 2.0 * decay).abs() < 2e-6);
        assert_eq!(
            (f64::NAN, Vector2::new(0.0, 0.0)).first_non_finite(),
            Some(0)
        );
        assert_eq!(
            (0.0, Vector2::new(0.0, f64::INFINITY)).first_non_finite(),
            Some(1)
        );
    }
}
