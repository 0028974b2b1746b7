//! LuGre friction per axis: (3.2), (3.3) with the errata E2 (sign) and E3 (velocity in the
//! Stribeck exponent).

use crate::{Real, Vector6};

/// `friction.model`: which friction law the axes have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionModel {
    /// LuGre (3.2).
    Lugre,
    /// No friction.
    None,
}

/// Which sign the bristle term takes in the dynamics (erratum E2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionSign {
    /// Standard LuGre (Canudas de Wit et al., 1995): `F = sigma0 z + sigma1 z' + fv v`
    /// opposes the motion.
    Standard,
    /// As printed in (3.2) and (3.5): `+(sigma0 - sigma1 |v| / g) z` enters the dynamics,
    /// pushing along the motion.
    AsPrinted,
}

/// LuGre parameters of one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LugreAxis<T: Real = f64> {
    /// Bristle stiffness `sigma0`, N/m.
    pub sigma0: T,
    /// Bristle damping `sigma1`, N s/m.
    pub sigma1: T,
    /// Viscous coefficient `fv`, N s/m.
    pub fv: T,
    /// Coulomb level `fc`, N.
    pub fc: T,
    /// Static (stiction) level `fs`, N.
    pub fs: T,
    /// Stribeck velocity `vs`, m/s.
    pub vs: T,
}

impl<T: Real> LugreAxis<T> {
    /// `g(v) = (fc + (fs - fc) exp(-(v/vs)^2)) / sigma0` (3.3), m.
    #[inline(always)]
    pub fn g(&self, v: T) -> T {
        let x = v / self.vs;
        (self.fc + (self.fs - self.fc) * (-x * x).exponential()) / self.sigma0
    }

    /// Bristle rate `z' = v - |v| z / g(v)` (3.2), m/s.
    #[inline(always)]
    pub fn bristle_rate(&self, v: T, z: T) -> T {
        v - v.abs() / self.g(v) * z
    }

    /// In another scalar.
    pub fn cast<U: Real>(&self) -> LugreAxis<U> {
        let c = |x: T| U::of(x.to_f64());
        LugreAxis {
            sigma0: c(self.sigma0),
            sigma1: c(self.sigma1),
            fv: c(self.fv),
            fc: c(self.fc),
            fs: c(self.fs),
            vs: c(self.vs),
        }
    }
}

impl LugreAxis {
    /// The paper's values (Section IV), the same on every axis.
    pub const PAPER: LugreAxis = LugreAxis {
        sigma0: 0.1,
        sigma1: 0.2,
        fv: 2.1e-3,
        fc: 0.17,
        fs: 0.02,
        vs: 0.08,
    };

    /// The Stribeck curve, the steady-state friction at constant velocity:
    /// `(fc + (fs - fc) exp(-(v/vs)^2)) sgn(v) + fv v`, N.
    pub fn stribeck(&self, v: f64) -> f64 {
        self.sigma0 * self.g(v) * signum0(v) + self.fv * v
    }

    /// Friction force and bristle rate at velocity `v` and bristle state `z`:
    /// `z' = v - |v| z / g(v)` and `F = sigma0 z + sigma1 z' + fv v` (standard sign), or
    /// as printed, `F = -(sigma0 - sigma1 |v| / g) z + (sigma1 + fv) v` (3.2).
    #[inline(always)]
    pub fn eval(&self, v: f64, z: f64, sign: FrictionSign) -> (f64, f64) {
        self.eval_at_rate(v, z, self.rate(v), sign)
    }

    /// The bristles' relaxation rate `|v| / g(v)` of (3.2), 1/s, with one division:
    /// `g = (fc + (fs - fc) exp(-(v/vs)^2)) / sigma0` (3.3).
    #[inline(always)]
    pub fn rate(&self, v: f64) -> f64 {
        let x = v / self.vs;
        libm::fabs(v) * self.sigma0 / (self.fc + (self.fs - self.fc) * crate::math::exp(-x * x))
    }

    /// [`eval`](Self::eval) given the relaxation [`rate`](Self::rate) `|v| / g(v)`:
    /// `z' = v - rate z` (3.2) and the force.
    #[inline(always)]
    pub fn eval_at_rate(&self, v: f64, z: f64, rate: f64, sign: FrictionSign) -> (f64, f64) {
        let z_dot = v - rate * z;
        let force = self.force(v, z, z_dot, rate, sign);
        (force, z_dot)
    }

    #[inline(always)]
    fn force(&self, v: f64, z: f64, z_dot: f64, rate: f64, sign: FrictionSign) -> f64 {
        match sign {
            FrictionSign::Standard => self.sigma0 * z + self.sigma1 * z_dot + self.fv * v,
            FrictionSign::AsPrinted => {
                -(self.sigma0 - self.sigma1 * rate) * z + (self.sigma1 + self.fv) * v
            }
        }
    }
}

/// `sgn(v)` with `sgn(0) = 0`.
#[inline(always)]
pub(crate) fn signum0(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Friction of the six axes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(clippy::large_enum_variant)] // parameters, built once: no boxing in a no_std core
pub enum Friction {
    /// No friction: `F = 0`, `z' = 0` (`friction.model = "none"`).
    None,
    /// LuGre on every axis.
    Lugre {
        /// Per-axis parameters.
        axes: [LugreAxis; crate::AXES],
        /// Sign convention (E2).
        sign: FrictionSign,
    },
}

impl Friction {
    /// Friction force `F` (opposing motion in the standard convention) and bristle rate
    /// `z'` of every axis.
    #[inline(always)]
    pub fn eval(&self, v: &Vector6, z: &Vector6) -> (Vector6, Vector6) {
        let mut force = Vector6::zeros();
        let mut z_dot = Vector6::zeros();
        if let Friction::Lugre { axes, sign } = self {
            // Slices, not nalgebra's iterators, and the six exponentials in a loop of their
            // own: the loops over the axes compile flat, nothing live across the calls.
            let mut rates = [0.0; crate::AXES];
            for ((r, p), &vi) in rates.iter_mut().zip(axes).zip(v.as_slice()) {
                *r = p.rate(vi);
            }
            let outputs = force.as_mut_slice().iter_mut().zip(z_dot.as_mut_slice());
            let inputs = axes.iter().zip(v.as_slice().iter().zip(z.as_slice()));
            for (((f, zd), (p, (&vi, &zi))), &r) in outputs.zip(inputs).zip(&rates) {
                (*f, *zd) = p.eval_at_rate(vi, zi, r, *sign);
            }
        }
        (force, z_dot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::rk4;

    fn paper() -> LugreAxis {
        LugreAxis::PAPER
    }

    /// At constant velocity, z settles to g(v) sgn(v) and F to the Stribeck curve.
    #[test]
    fn constant_velocity_settles_to_stribeck_curve() {
        for &p in &[paper(), LugreAxis { fs: 0.3, ..paper() }] {
            for &v in &[-0.2, -0.05, -1e-3, 2e-3, 0.01, 0.08, 0.3] {
                let mut z = 0.0;
                let h = 1e-2 * p.g(v) / libm::fabs(v);
                for _ in 0..4000 {
                    z = rk4(&z, h, |_, z: &f64| p.eval(v, *z, FrictionSign::Standard).1);
                }
                let (force, z_dot) = p.eval(v, z, FrictionSign::Standard);
                assert!(z_dot.abs() < 1e-12, "z' = {z_dot} at v = {v}");
                let want = p.stribeck(v);
                assert!(
                    (force - want).abs() < 1e-9 * want.abs().max(1.0),
                    "F={force} want {want} at v={v}"
                );
            }
        }
    }

    /// |z| <= max g for all time when it starts inside that bound (the LuGre invariant).
    #[test]
    fn bristle_state_stays_inside_max_g() {
        let p = LugreAxis { fs: 0.3, ..paper() };
        let g_max = p.g(0.0).max(p.g(1e6));
        let mut z = 0.9 * g_max;
        let h = 1e-3;
        let mut worst: f64 = 0.0;
        for k in 0..200_000 {
            let t = k as f64 * h;
            // A velocity that sweeps both directions and through zero.
            let v = |t: f64| 0.3 * libm::sin(3.0 * t) + 0.05 * libm::sin(17.0 * t);
            z = rk4(&z, h, |c, z: &f64| {
                p.eval(v(t + c), *z, FrictionSign::Standard).1
            });
            worst = worst.max(z.abs());
        }
        assert!(worst <= g_max * (1.0 + 1e-9), "max |z| = {worst} > {g_max}");
    }

    #[test]
    fn as_printed_sign_flips_the_bristle_term_only() {
        let p = paper();
        let (v, z): (f64, f64) = (0.03, 0.05);
        let rate = v.abs() / p.g(v);
        let (std_f, zd) = p.eval(v, z, FrictionSign::Standard);
        let (pr_f, zd2) = p.eval(v, z, FrictionSign::AsPrinted);
        assert_eq!(zd, zd2);
        let bristle = (p.sigma0 - p.sigma1 * rate) * z;
        let viscous = (p.sigma1 + p.fv) * v;
        assert!((std_f - (bristle + viscous)).abs() < 1e-15);
        assert!((pr_f - (-bristle + viscous)).abs() < 1e-15);
    }

    #[test]
    fn no_friction_is_zero() {
        let (f, zd) = Friction::None.eval(&Vector6::repeat(1.0), &Vector6::repeat(1.0));
        assert_eq!(f, Vector6::zeros());
        assert_eq!(zd, Vector6::zeros());
    }
}
