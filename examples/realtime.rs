//! Real-time report: the critic in a fixed-rate loop at 1 kHz and 10 kHz, run as fast as
//! it goes. Per control cycle it prints the p50 / p99 / p99.9 / max compute time of the
//! controller update, the share of the cycle budget that uses, and the real-time factor
//! of the whole sampled closed loop (controller + plant, 10 RK4 substeps per period).
//! Run: `cargo run --release --example realtime`.

#[path = "common/stats.rs"]
mod stats;

use gripcore::control::sampled::SampledController;
use gripcore::control::{ControllerKind, Measurement, Setpoint};
use gripcore::sim::log::NullSink;
use gripcore::sim::{ClosedLoop, Mode};
use gripcore::Config;
use gripcore::{Params, Vector6};
use std::hint::black_box;
use std::time::Instant;

fn params(rate: f64) -> Option<Params> {
    let mut c = Config::default();
    c.controller.kind = ControllerKind::Critic;
    c.sim.mode = Mode::Sampled;
    c.sim.control_rate = rate;
    c.validate()
        .map_err(|e| eprintln!("invalid parameters: {e}"))
        .ok()
}

fn main() {
    println!(
        "| rate | cycles | p50 | p99 | p99.9 | max | budget used (p99.9) | real-time factor |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for rate in [1_000.0, 10_000.0] {
        let Some(p) = params(rate) else { return };
        // Controller update alone, timed per cycle over the 12 s task.
        let mut ctrl = SampledController::new(p.controller().critic(), 1.0 / rate);
        let n = (p.sim().steps) as usize;
        let mut times = Vec::with_capacity(n);
        let mut q = p.reference().start;
        for k in 0..n {
            let t = k as f64 / rate;
            let d = p.reference().at(t);
            q += (d.q - q) * 0.5; // a plausible measurement near the path
            let m = Measurement {
                q,
                v: d.v,
                lambda: Vector6::zeros(),
            };
            let s = Setpoint {
                desired: d,
                lambda_d: *p.lambda_d(),
            };
            let t0 = Instant::now();
            black_box(ctrl.update(black_box(&m), &s));
            times.push(t0.elapsed());
        }
        let st = stats::Stats::of(&mut times);
        // Whole sampled closed loop: simulated seconds per wall second.
        let t0 = Instant::now();
        let out = ClosedLoop::new(&p, p.controller().critic()).run(&mut NullSink, || true);
        let wall = t0.elapsed().as_secs_f64();
        let rtf = out.steps as f64 / rate / wall;
        let budget_ns = 1e9 / rate;
        println!(
            "| {rate:.0} Hz | {n} | {:.0} ns | {:.0} ns | {:.0} ns | {:.0} ns | {:.2} % | {rtf:.0} |",
            st.p50,
            st.p99,
            st.p999,
            st.max,
            100.0 * st.p999 / budget_ns
        );
    }
}
