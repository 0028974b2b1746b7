//! A controller driven by a clock it does not own: every update carries its time `t`, and
//! the controller's state is integrated over the time that really passed since the last
//! update (real loops jitter), by forward Euler as [`SampledController`] integrates it.
//!
//! The integration is deferred: an update at `t_k` first advances the state by
//! `(t_k - t_{k-1})` times the rate of the previous update, then evaluates the law at the
//! advanced state. A first update (and the first after [`Clocked::reset`]) integrates
//! nothing. When every gap equals the nominal period the states and torques are those of
//! [`SampledController::update`] to the last bit: a gap within rounding of the period (the
//! difference of two times `k * period`) is taken to be the period exactly.

use super::sampled::SampledController;
use super::{Command, Controller, Measurement, Setpoint, Truth};
use crate::integrate::State;
use crate::Real;

/// Why a clocked update was refused (nothing changed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClockError {
    /// `t` is NaN or infinite.
    NotFinite {
        /// The time given.
        t: f64,
    },
    /// `t` is not later than the last update's.
    Backwards {
        /// The time given.
        t: f64,
        /// The last update's time.
        last: f64,
    },
    /// The gap since the last update is beyond `max_gap` control periods.
    Gap {
        /// The time given.
        t: f64,
        /// The last update's time.
        last: f64,
        /// The largest gap accepted, s.
        limit: f64,
    },
    /// The law's command (or its state's rate) at `t` is not finite: readings too large
    /// for it. A controller never commands a non-finite torque.
    Unsafe {
        /// The time given.
        t: f64,
        /// The first axis whose torque is not finite (`None`: the torque is finite, the
        /// state's rate is not).
        axis: Option<usize>,
    },
}

impl core::fmt::Display for ClockError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            ClockError::NotFinite { t } => write!(f, "t must be finite, got {t}"),
            ClockError::Backwards { t, last } => write!(
                f,
                "t must increase from one update to the next: got t = {t} after t = {last}"
            ),
            ClockError::Gap { t, last, limit } => write!(
                f,
                "t = {t} is {} s after the last update (t = {last}), more than the {limit} s \
                 (max_gap control periods) the controller integrates over; reset() to start \
                 again",
                t - last
            ),
            ClockError::Unsafe { t, axis } => match axis {
                Some(i) => write!(
                    f,
                    "the command at t = {t} is not finite (tau[{i}]): refused, the state is kept"
                ),
                None => write!(
                    f,
                    "the controller's state would stop being finite at t = {t}: refused, the \
                     state is kept"
                ),
            },
        }
    }
}

/// A law with its state, updated at the times the caller gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clocked<C: Controller<T>, T: Real = f64> {
    /// The law, its state (at the last update) and its nominal period.
    pub sampled: SampledController<C, T>,
    /// The last update's time and the state's rate there, still to be integrated.
    pub pending: Option<(f64, C::State)>,
    /// The largest gap between updates integrated, in control periods.
    pub max_gap: f64,
}

impl<C: Controller<T>, T: Real> Clocked<C, T> {
    /// A law at its initial state, with nominal period `period` s, refusing gaps beyond
    /// `max_gap` periods (`f64::INFINITY`: any gap).
    pub fn new(controller: C, period: f64, max_gap: f64) -> Self {
        Clocked {
            sampled: SampledController::new(controller, period),
            pending: None,
            max_gap,
        }
    }

    /// The step the state is integrated over if the next update comes at `t`: 0 for a
    /// first update, else `t - last` (the period itself when within rounding of it).
    pub fn gap(&self, t: f64) -> Result<f64, ClockError> {
        if !t.is_finite() {
            return Err(ClockError::NotFinite { t });
        }
        let Some((last, _)) = self.pending else {
            return Ok(0.0);
        };
        let dt = t - last;
        if dt.is_nan() || dt <= 0.0 {
            return Err(ClockError::Backwards { t, last });
        }
        let period = self.sampled.period;
        let limit = self.max_gap * period;
        if dt > limit {
            return Err(ClockError::Gap { t, last, limit });
        }
        // Two times k * period differ from the period by a few of their ulps.
        let rounding = 8.0 * f64::EPSILON * t.abs().max(last.abs()).max(period);
        Ok(if (dt - period).abs() <= rounding {
            period
        } else {
            dt
        })
    }

    /// One update at time `t`: integrate the state over the gap since the last update,
    /// then the command at `t`. An error changes nothing: a command or a rate that is not
    /// finite ([`ClockError::Unsafe`]) is refused with the state kept.
    #[inline]
    pub fn update_at(
        &mut self,
        t: f64,
        m: &Measurement<T>,
        truth: &Truth<T>,
        s: &Setpoint<T>,
    ) -> Result<Command<T>, ClockError> {
        let dt = self.gap(t)?;
        let state = match &self.pending {
            Some((_, rate)) => self.sampled.state.axpy(dt, rate),
            None => self.sampled.state,
        };
        let (cmd, rate) = self.sampled.controller.evaluate(&state, m, truth, s);
        if !(cmd.tau.iter().all(|x| x.is_finite()) && rate.all_finite() && state.all_finite()) {
            let axis = cmd.tau.iter().position(|x| !x.is_finite());
            return Err(ClockError::Unsafe { t, axis });
        }
        self.sampled.state = state;
        self.pending = Some((t, rate));
        Ok(cmd)
    }

    /// The command at the current state, without updating anything.
    pub fn peek(&self, m: &Measurement<T>, truth: &Truth<T>, s: &Setpoint<T>) -> Command<T> {
        self.sampled
            .controller
            .evaluate(&self.sampled.state, m, truth, s)
            .0
    }

    /// Back to the initial state; the next update is a first one.
    pub fn reset(&mut self) {
        self.sampled.reset();
        self.pending = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::ControllerKind;
    use crate::{Config, Vec6};

    fn inputs(k: u32) -> (Measurement, Setpoint) {
        let x = f64::from(k) * 1e-3;
        let m = Measurement {
            q: Vec6::repeat(0.01 + x * 1e-3),
            v: Vec6::repeat(0.004 - x * 1e-4),
            lambda: Vec6::repeat(if k > 50 { 0.2 } else { 0.0 }),
        };
        let desired = crate::control::Desired {
            q: Vec6::repeat(0.01 + x * 2e-3),
            v: Vec6::repeat(0.004),
            a: Vec6::zeros(),
        };
        (
            m,
            Setpoint {
                desired,
                lambda_d: Vec6::repeat(0.5),
            },
        )
    }

    /// At the nominal period the clocked controller is the sampled one, bit for bit.
    #[test]
    fn at_the_period_it_is_the_sampled_controller() -> Result<(), ClockError> {
        let mut cfg = Config::default();
        cfg.controller.kind = ControllerKind::Critic;
        let params = cfg
            .validate()
            .map_err(|_| ClockError::NotFinite { t: 0.0 })?;
        let law = params.controller().critic().embedded();
        let period = 1e-3;
        let mut sampled = SampledController::new(law, period);
        let mut clocked = Clocked::new(law, period, 10.0);
        for k in 0..200 {
            let (m, s) = inputs(k);
            let a = sampled.update(&m, &s);
            let b = clocked.update_at(f64::from(k) * period, &m, &Truth::unknown(), &s)?;
            assert_eq!(a, b);
        }
        Ok(())
    }

    #[test]
    fn refuses_backwards_times_and_large_gaps_without_changing() -> Result<(), ClockError> {
        let mut cfg = Config::default();
        cfg.controller.kind = ControllerKind::Pid;
        let params = cfg
            .validate()
            .map_err(|_| ClockError::NotFinite { t: 0.0 })?;
        let mut c = Clocked::new(params.controller().pid(), 1e-3, 10.0);
        let (m, s) = inputs(3);
        let u = Truth::unknown();
        // A first update at any time integrates nothing.
        c.update_at(100.0, &m, &u, &s)?;
        assert_eq!(c.sampled.state, c.sampled.controller.initial_state());
        let before = c;
        assert!(matches!(
            c.update_at(99.0, &m, &u, &s),
            Err(ClockError::Backwards { .. })
        ));
        assert!(matches!(
            c.update_at(100.0, &m, &u, &s),
            Err(ClockError::Backwards { .. })
        ));
        assert!(matches!(
            c.update_at(100.5, &m, &u, &s),
            Err(ClockError::Gap { .. })
        ));
        assert!(matches!(
            c.update_at(f64::NAN, &m, &u, &s),
            Err(ClockError::NotFinite { .. })
        ));
        assert_eq!(c, before);
        // A jittered gap is integrated as it is.
        c.update_at(100.0017, &m, &u, &s)?;
        let rate = before.pending.map(|p| p.1).unwrap_or_default();
        let gap = 100.0017 - 100.0;
        assert_eq!(c.sampled.state, before.sampled.state.axpy(gap, &rate));
        c.reset();
        assert_eq!(c.pending, None);
        Ok(())
    }

    /// A finite reading too large for the law (a velocity of 1e160) is refused, never a
    /// non-finite torque, and the state stays as it was.
    #[test]
    fn refuses_a_command_that_is_not_finite() -> Result<(), ClockError> {
        let mut cfg = Config::default();
        cfg.controller.kind = ControllerKind::Critic;
        let params = cfg
            .validate()
            .map_err(|_| ClockError::NotFinite { t: 0.0 })?;
        let mut c = Clocked::new(params.controller().critic(), 1e-3, 10.0);
        let (m, s) = inputs(3);
        let u = Truth::unknown();
        c.update_at(0.0, &m, &u, &s)?;
        let before = c;
        let huge = Measurement {
            v: Vec6::repeat(1e160),
            ..m
        };
        let refused = c.update_at(1e-3, &huge, &u, &s);
        assert!(
            matches!(refused, Err(ClockError::Unsafe { .. })),
            "{refused:?}"
        );
        assert_eq!(c, before);
        let next = c.update_at(1e-3, &m, &u, &s)?;
        assert!(next.tau.iter().all(|x| x.is_finite()));
        Ok(())
    }
}
