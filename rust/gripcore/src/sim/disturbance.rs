//! The unknown environment: the bounded disturbance torque `tau_d` of (3.1) and sensor
//! noise, both drawn from one seeded generator so a run is reproducible.

use crate::Vector6;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;

/// Shape of the disturbance `tau_d`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DisturbanceKind {
    /// `tau_d = 0`.
    None,
    /// `tau_d = amplitude`.
    Constant,
    /// `tau_d = amplitude sin(2 pi frequency t)`.
    Sine,
    /// Gaussian, standard deviation `amplitude`, drawn once per step and held over it.
    Noise,
}

/// Disturbance parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disturbance {
    /// Shape.
    pub kind: DisturbanceKind,
    /// Amplitude (or standard deviation), N.
    pub amplitude: Vector6,
    /// Frequency of the sine, Hz.
    pub frequency: Vector6,
}

/// Standard deviations of the sensor noise added to what the controller reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorNoise {
    /// Position noise, m.
    pub position: Vector6,
    /// Velocity noise, m/s.
    pub velocity: Vector6,
    /// Force-sensor noise, N.
    pub force: Vector6,
}

/// Random draws held over one step (continuous mode) or one control period (sampled).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Draw {
    /// Added to the measured position.
    pub position: Vector6,
    /// Added to the measured velocity.
    pub velocity: Vector6,
    /// Added to the measured force.
    pub force: Vector6,
    /// The held noise disturbance (kind `Noise`).
    pub tau_d: Vector6,
}

impl Draw {
    /// No noise at all.
    pub const ZERO: Draw = Draw {
        position: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        velocity: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        force: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        tau_d: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };
}

/// The seeded source of every random number in a run (PCG-64 MCG).
#[derive(Debug, Clone)]
pub struct Environment {
    disturbance: Disturbance,
    noise: SensorNoise,
    rng: rand_pcg::Pcg64Mcg,
    noisy: bool,
}

impl Environment {
    /// A fresh environment; the same `seed` gives the same draws.
    pub fn new(disturbance: Disturbance, noise: SensorNoise, seed: u64) -> Self {
        let any = |v: &Vector6| v.iter().any(|&s| s > 0.0);
        let noisy = any(&noise.position)
            || any(&noise.velocity)
            || any(&noise.force)
            || (disturbance.kind == DisturbanceKind::Noise && any(&disturbance.amplitude));
        Environment {
            disturbance,
            noise,
            rng: rand_pcg::Pcg64Mcg::seed_from_u64(seed),
            noisy,
        }
    }

    fn gaussian(&mut self, std: &Vector6) -> Vector6 {
        let mut out = Vector6::zeros();
        for (o, &s) in out.iter_mut().zip(std.iter()) {
            if s > 0.0 {
                let n: f64 = self.rng.sample(StandardNormal);
                *o = s * n;
            }
        }
        out
    }

    /// The draws for the next step.
    pub fn draw(&mut self) -> Draw {
        if !self.noisy {
            return Draw::ZERO;
        }
        let noise = self.noise;
        let tau_d = match self.disturbance.kind {
            DisturbanceKind::Noise => self.gaussian(&self.disturbance.amplitude.clone()),
            _ => Vector6::zeros(),
        };
        Draw {
            position: self.gaussian(&noise.position),
            velocity: self.gaussian(&noise.velocity),
            force: self.gaussian(&noise.force),
            tau_d,
        }
    }

    /// The disturbance `tau_d` at time `t` with this step's draw.
    #[inline]
    pub fn tau_d(&self, t: f64, draw: &Draw) -> Vector6 {
        let d = &self.disturbance;
        match d.kind {
            DisturbanceKind::None => Vector6::zeros(),
            DisturbanceKind::Constant => d.amplitude,
            DisturbanceKind::Sine => d.amplitude.zip_map(&d.frequency, |a, f| {
                a * libm::sin(2.0 * core::f64::consts::PI * f * t)
            }),
            DisturbanceKind::Noise => draw.tau_d,
        }
    }
}
