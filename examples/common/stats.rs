//! Tick-time statistics shared by the examples.

use std::time::Duration;

/// Percentiles of a set of durations, in nanoseconds.
pub struct Stats {
    pub p50: f64,
    pub p99: f64,
    pub p999: f64,
    pub max: f64,
}

impl Stats {
    /// From the recorded durations (sorted in place).
    pub fn of(samples: &mut [Duration]) -> Stats {
        samples.sort_unstable();
        let ns = |d: Duration| d.as_secs_f64() * 1e9;
        let at = |q: f64| {
            let i = ((samples.len() as f64 - 1.0) * q).round() as usize;
            samples.get(i).map_or(f64::NAN, |&d| ns(d))
        };
        Stats {
            p50: at(0.5),
            p99: at(0.99),
            p999: at(0.999),
            max: samples.last().map_or(f64::NAN, |&d| ns(d)),
        }
    }
}
