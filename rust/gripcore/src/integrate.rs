//! Fixed-step classical Runge-Kutta (RK4) over fixed-size state.

use crate::Real;
use nalgebra::SMatrix;

/// A state that RK4 can integrate: a point of a real vector space of fixed size.
///
/// Besides `axpy`, the in-place passes [`rk4_in_place`] makes over the state: each writes
/// its outputs component by component with the same floating-point operations, in the same
/// order, as the by-value `axpy` chain of the classical formula, so the results are the same
/// to the last bit; they only avoid the copies.
pub trait State: Copy + core::fmt::Debug {
    /// `self + a * d`.
    fn axpy(&self, a: f64, d: &Self) -> Self;
    /// RK4's first pass: `y = self + a k` (the next stage's point) and
    /// `acc = self + b k` (the first term of the weighted sum).
    fn split(&self, k: &Self, a: f64, b: f64, y: &mut Self, acc: &mut Self);
    /// RK4's middle passes: `y = self + a k` and `acc = acc + b k`.
    fn advance(&self, k: &Self, a: f64, b: f64, y: &mut Self, acc: &mut Self);
    /// RK4's last pass: `acc = acc + b k`.
    fn accumulate(acc: &mut Self, b: f64, k: &Self);
    /// Index of the first non-finite component, if any.
    fn first_non_finite(&self) -> Option<usize>;
    /// Whether every component is finite: `first_non_finite(..).is_none()` without a
    /// branch per component (the fast path of the divergence checks).
    fn all_finite(&self) -> bool;
}

impl State for f64 {
    #[inline(always)]
    fn axpy(&self, a: f64, d: &Self) -> Self {
        self + a * d
    }
    #[inline(always)]
    fn split(&self, k: &Self, a: f64, b: f64, y: &mut Self, acc: &mut Self) {
        *y = self + a * k;
        *acc = self + b * k;
    }
    #[inline(always)]
    fn advance(&self, k: &Self, a: f64, b: f64, y: &mut Self, acc: &mut Self) {
        *y = self + a * k;
        *acc += b * k;
    }
    #[inline(always)]
    fn accumulate(acc: &mut Self, b: f64, k: &Self) {
        *acc += b * k;
    }
    fn first_non_finite(&self) -> Option<usize> {
        (!self.is_finite()).then_some(0)
    }
    #[inline(always)]
    fn all_finite(&self) -> bool {
        self.is_finite()
    }
}

/// Whether every value of `x` is finite, with one comparison per value folded by `&`
/// (no early exit: the loop vectorises).
#[inline(always)]
pub fn all_finite<T: Real>(x: &[T]) -> bool {
    x.iter().fold(true, |ok, v| ok & v.is_finite())
}

impl<T: Real, const R: usize, const C: usize> State for SMatrix<T, R, C> {
    #[inline(always)]
    fn axpy(&self, a: f64, d: &Self) -> Self {
        let a = T::of(a);
        let mut out = *self;
        out.zip_apply(d, |o, di| *o += a * di);
        out
    }
    #[inline(always)]
    fn split(&self, k: &Self, a: f64, b: f64, y: &mut Self, acc: &mut Self) {
        let (a, b) = (T::of(a), T::of(b));
        let outs = y.as_mut_slice().iter_mut().zip(acc.as_mut_slice());
        for ((yi, ci), (&xi, &ki)) in outs.zip(self.as_slice().iter().zip(k.as_slice())) {
            *yi = xi + a * ki;
            *ci = xi + b * ki;
        }
    }
    #[inline(always)]
    fn advance(&self, k: &Self, a: f64, b: f64, y: &mut Self, acc: &mut Self) {
        let (a, b) = (T::of(a), T::of(b));
        let outs = y.as_mut_slice().iter_mut().zip(acc.as_mut_slice());
        for ((yi, ci), (&xi, &ki)) in outs.zip(self.as_slice().iter().zip(k.as_slice())) {
            *yi = xi + a * ki;
            *ci += b * ki;
        }
    }
    #[inline(always)]
    fn accumulate(acc: &mut Self, b: f64, k: &Self) {
        let b = T::of(b);
        for (ci, &ki) in acc.as_mut_slice().iter_mut().zip(k.as_slice()) {
            *ci += b * ki;
        }
    }
    fn first_non_finite(&self) -> Option<usize> {
        self.iter().position(|x| !x.to_f64().is_finite())
    }
    #[inline(always)]
    fn all_finite(&self) -> bool {
        all_finite(self.as_slice())
    }
}

impl State for () {
    #[inline(always)]
    fn axpy(&self, _: f64, _: &Self) -> Self {}
    #[inline(always)]
    fn split(&self, _: &Self, _: f64, _: f64, _: &mut Self, _: &mut Self) {}
    #[inline(always)]
    fn advance(&self, _: &Self, _: f64, _: f64, _: &mut Self, _: &mut Self) {}
    #[inline(always)]
    fn accumulate(_: &mut Self, _: f64, _: &Self) {}
    fn first_non_finite(&self) -> Option<usize> {
        None
    }
    #[inline(always)]
    fn all_finite(&self) -> bool {
        true
    }
}

impl<A: State, B: State> State for (A, B) {
    #[inline]
    fn axpy(&self, a: f64, d: &Self) -> Self {
        (self.0.axpy(a, &d.0), self.1.axpy(a, &d.1))
    }
    #[inline]
    fn split(&self, k: &Self, a: f64, b: f64, y: &mut Self, acc: &mut Self) {
        self.0.split(&k.0, a, b, &mut y.0, &mut acc.0);
        self.1.split(&k.1, a, b, &mut y.1, &mut acc.1);
    }
    #[inline]
    fn advance(&self, k: &Self, a: f64, b: f64, y: &mut Self, acc: &mut Self) {
        self.0.advance(&k.0, a, b, &mut y.0, &mut acc.0);
        self.1.advance(&k.1, a, b, &mut y.1, &mut acc.1);
    }
    #[inline]
    fn accumulate(acc: &mut Self, b: f64, k: &Self) {
        A::accumulate(&mut acc.0, b, &k.0);
        B::accumulate(&mut acc.1, b, &k.1);
    }
    fn first_non_finite(&self) -> Option<usize> {
        self.0
            .first_non_finite()
            .or_else(|| self.1.first_non_finite())
    }
    #[inline]
    fn all_finite(&self) -> bool {
        self.0.all_finite() & self.1.all_finite()
    }
}

/// One classical RK4 step of `x' = f(c, x)` from `x` with step `h`, where `c` is the
/// stage's time offset within the step (0, h/2, h).
#[inline(always)]
pub fn rk4<S: State>(x: &S, h: f64, mut f: impl FnMut(f64, &S) -> S) -> S {
    let k1 = f(0.0, x);
    rk4_with_k1(x, h, k1, f)
}

/// RK4 with the first stage `k1 = f(0, x)` already evaluated (the closed loop evaluates it
/// anyway to log and measure the sample).
#[inline(always)]
pub fn rk4_with_k1<S: State>(x: &S, h: f64, k1: S, mut f: impl FnMut(f64, &S) -> S) -> S {
    let (mut k, mut y, mut out) = (k1, *x, *x);
    rk4_in_place(
        x,
        h,
        &mut k,
        &mut y,
        &mut out,
        |c: f64, y: &S, k: &mut S| *k = f(c, y),
    );
    out
}

/// One classical RK4 step in place:
///
/// ```text
/// k1 = f(0, x)           (given in `k`)
/// k2 = f(h/2, x + h/2 k1)
/// k3 = f(h/2, x + h/2 k2)
/// k4 = f(h, x + h k3)
/// x(t + h) = x + h/6 k1 + 2h/6 k2 + 2h/6 k3 + h/6 k4      (written to `out`)
/// ```
///
/// `f.rate(c, y, k)` writes the rate at the stage point `y` into `k`; `k` and `y` are
/// scratch. The stage points and the sum are formed in four passes over the state with
/// the operations of `x.axpy(h/6, k1).axpy(2h/6, k2).axpy(2h/6, k3).axpy(h/6, k4)` in
/// that order, so the result is that of [`rk4_with_k1`] to the bit.
#[inline(always)]
pub fn rk4_in_place<S: State>(
    x: &S,
    h: f64,
    k: &mut S,
    y: &mut S,
    out: &mut S,
    mut f: impl Rate<S>,
) {
    let half = 0.5 * h;
    let sixth = h / 6.0;
    let third = 2.0 * sixth;
    x.split(k, half, sixth, y, out);
    f.rate(half, y, k);
    x.advance(k, half, third, y, out);
    f.rate(half, y, k);
    x.advance(k, h, third, y, out);
    f.rate(h, y, k);
    S::accumulate(out, sixth, k);
}

/// The right-hand side of [`rk4_in_place`]: `rate(c, y, k)` writes the rate at the stage
/// point `y`, `c` after the step's start, into `k`. A closure is one; the sampled loop's
/// plant stages are a type of their own, whose `rate` is always inlined (a closure's body
/// cannot be marked, and a call per stage cost that loop 5 %).
pub trait Rate<S> {
    /// The rate at `y`, time offset `c`, into `k`.
    fn rate(&mut self, c: f64, y: &S, k: &mut S);
}

impl<S, F: FnMut(f64, &S, &mut S)> Rate<S> for F {
    #[inline(always)]
    fn rate(&mut self, c: f64, y: &S, k: &mut S) {
        self(c, y, k)
    }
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

    /// The in-place step is the by-value formula to the bit: the stage points
    /// `x + h/2 k1`, `x + h/2 k2`, `x + h k3` and the chain
    /// `x.axpy(h/6, k1).axpy(2h/6, k2).axpy(2h/6, k3).axpy(h/6, k4)`.
    #[test]
    fn in_place_step_is_the_axpy_chain_bit_for_bit() {
        type S = (Vector2<f64>, nalgebra::SMatrix<f64, 3, 2>);
        let f = |c: f64, y: &S| -> S {
            let a = Vector2::new(libm::sin(y.0[1] + c), -y.0[0] * y.1[(2, 1)]);
            (a, y.1.map(|w| libm::cos(w) * 0.3 - w * y.0[0]))
        };
        let x: S = (
            Vector2::new(0.3, -1.7),
            nalgebra::SMatrix::from_fn(|i, j| 0.1 * i as f64 - 0.7 * j as f64 + 0.05),
        );
        let h = 0.013;
        let (half, sixth) = (0.5 * h, h / 6.0);
        let k1 = f(0.0, &x);
        let k2 = f(half, &x.axpy(half, &k1));
        let k3 = f(half, &x.axpy(half, &k2));
        let k4 = f(h, &x.axpy(h, &k3));
        let want = x
            .axpy(sixth, &k1)
            .axpy(2.0 * sixth, &k2)
            .axpy(2.0 * sixth, &k3)
            .axpy(sixth, &k4);
        let got = rk4(&x, h, f);
        let bits =
            |s: &S| -> Vec<u64> { s.0.iter().chain(s.1.iter()).map(|v| v.to_bits()).collect() };
        assert_eq!(bits(&got), bits(&want));
        assert!(got.all_finite() && got.first_non_finite().is_none());
    }

    /// Stepping in place gives the by-value steps' states, bit for bit.
    #[test]
    fn in_place_stepping_is_the_by_value_step() {
        let f = |c: f64, y: &Vector2<f64>, k: &mut Vector2<f64>| {
            *k = Vector2::new(y[1], -libm::sin(y[0]) + c);
        };
        let h = 0.05;
        let mut by_value = Vector2::new(0.4, -0.2);
        let mut x = by_value;
        for _ in 0..5 {
            by_value = rk4(&by_value, h, |c, y: &Vector2<f64>| {
                let mut k = Vector2::zeros();
                f(c, y, &mut k);
                k
            });
            let (mut k, mut y, mut next) = (x, x, x);
            f(0.0, &x, &mut k);
            rk4_in_place(&x, h, &mut k, &mut y, &mut next, f);
            x = next;
            assert_eq!(x.map(f64::to_bits), by_value.map(f64::to_bits));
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
