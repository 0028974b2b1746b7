//! The contact law along a fingertip's normal and tangent.
//!
//! Normal: a spring-damper on the penetration `delta = -d` (`d` the signed distance),
//! `f_n = ks delta + c delta'`, where the damping may at most cancel the spring (no pull).
//!
//! Tangent: a regularised Coulomb law, `f_t = -mu f_n v_t / sqrt(v_t^2 + v_eps^2)`. Its
//! magnitude stays below `mu f_n`, inside the friction cone, and it is smooth in `v_t`:
//! fixed-step RK4 keeps its order through stick and slip with no switch to locate, and the
//! law needs no state of its own. (A LuGre law along the tangent would model true
//! stiction but add a bristle state per finger and stiff dynamics at the contact; the
//! regularised law creeps at `|v_t| ~ v_eps` under a tangential load below the cone, which
//! `slip_velocity` bounds.)

/// Parameters of the contact law, shared by the three fingers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// Normal stiffness `ks`, N/m.
    pub ks: f64,
    /// Normal damping `c`, N s/m.
    pub damping: f64,
    /// Coulomb coefficient `mu` of the surface.
    pub mu: f64,
    /// Regularising slip velocity `v_eps`, m/s.
    pub slip_velocity: f64,
}

impl ContactLaw {
    /// Normal force `f_n = ks delta + c delta'`, the damping clipped so that it cannot
    /// pull (at `delta < 0`, a step's continuation past the touch, the spring alone), N.
    #[inline(always)]
    pub fn normal(&self, delta: f64, delta_rate: f64) -> f64 {
        let spring = self.ks * delta;
        spring + (self.damping * delta_rate).max(-spring.max(0.0))
    }

    /// Tangential force `-mu f_n v_t / sqrt(v_t^2 + v_eps^2)` at slip velocity `v_t`, N.
    #[inline(always)]
    pub fn tangential(&self, f_n: f64, v_t: f64) -> f64 {
        // hypot: no underflow to 0 / 0 for a tiny v_eps at v_t = 0.
        -self.mu * f_n * v_t / libm::hypot(v_t, self.slip_velocity)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAW: ContactLaw = ContactLaw {
        ks: 300.0,
        damping: 2.0,
        mu: 0.5,
        slip_velocity: 1e-3,
    };

    #[test]
    fn the_normal_force_pushes_and_never_pulls() {
        assert!((LAW.normal(1e-3, 0.0) - 0.3).abs() < 1e-15);
        assert!((LAW.normal(1e-3, 0.01) - 0.32).abs() < 1e-15);
        // Leaving fast: the damping cancels the spring, no more.
        assert_eq!(LAW.normal(1e-3, -1.0), 0.0);
    }

    #[test]
    fn the_friction_stays_inside_the_cone_and_opposes_slip() {
        let f_n = 2.0;
        for v in [-1.0, -1e-3, -1e-6, 0.0, 1e-6, 1e-3, 1.0] {
            let f = LAW.tangential(f_n, v);
            assert!(f.abs() < LAW.mu * f_n || v == 0.0 && f == 0.0);
            assert!(f * v <= 0.0);
        }
        // At v_t = v_eps: mu f_n / sqrt 2.
        let f = LAW.tangential(f_n, 1e-3);
        assert!((f + LAW.mu * f_n * core::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15);
    }
}
