//! A fixed-rate control loop as firmware writes it, with a simulated plant standing in
//! for the hardware:
//!
//! - the controller is built once, before the loop, from validated parameters, and lives
//!   on the stack: no heap, no locks, nothing that can fail inside the loop;
//! - every tick: wait for the deadline, read the sensors, `update` the controller, write the
//!   actuator command; the tick's compute time (read + update + write) is measured against
//!   the period's budget;
//! - the plant (the "hardware") then advances one period with the held command.
//!
//! At the end it prints the tick-time statistics (p50, p99, max, overruns) at 1 kHz and
//! 10 kHz. Run: `cargo run --release --example firmware_loop`.

#[path = "common/stats.rs"]
mod stats;

use gripcore::control::sampled::SampledController;
use gripcore::control::{ControllerKind, Measurement, Setpoint};
use gripcore::plant::{Plant, Simulated};
use gripcore::sim::Mode;
use gripcore::Config;
use std::hint::black_box;
use std::time::{Duration, Instant};

fn run(rate_hz: f64, seconds: f64) {
    let mut cfg = Config::default();
    cfg.controller.kind = ControllerKind::Critic;
    cfg.sim.mode = Mode::Sampled;
    cfg.sim.control_rate = rate_hz;
    let params = match cfg.validate() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("invalid parameters: {e}");
            return;
        }
    };
    let period = 1.0 / rate_hz;
    let budget = Duration::from_secs_f64(period);
    // z from the observer: no sensor measures it.
    let critic = params.controller().critic().embedded();
    let mut controller = SampledController::new(critic, period);
    // The hardware: here the simulated gripper, 10 RK4 substeps per period.
    let mut hw = Simulated::at_rest(*params.plant(), params.reference().start, 10);
    let ticks = (seconds * rate_hz) as usize;
    let mut compute = Vec::with_capacity(ticks); // allocated once, before the loop
    let mut late = 0usize;

    let start = Instant::now();
    for k in 0..ticks {
        let deadline = start + budget.mul_f64(k as f64);
        while Instant::now() < deadline {
            std::hint::spin_loop(); // a timer interrupt, in firmware
        }
        if Instant::now() > deadline + budget / 10 {
            late += 1; // woke more than 10 % of a period late
        }
        let t0 = Instant::now();
        let r = hw.read();
        let m = Measurement {
            q: r.q,
            v: r.v,
            lambda: r.lambda,
        };
        let t = k as f64 * period;
        let s = Setpoint {
            desired: params.reference().at(t),
            lambda_d: *params.lambda_d(),
        };
        let cmd = controller.update(black_box(&m), &s);
        compute.push(t0.elapsed());
        hw.step(&cmd.tau, period);
    }
    let overruns = compute.iter().filter(|&&d| d > budget).count();
    let st = stats::Stats::of(&mut compute);
    println!(
        "{:>6.0} Hz, {} ticks: compute p50 {:.0} ns, p99 {:.0} ns, p99.9 {:.0} ns, max {:.0} ns; budget {:.0} ns; overruns {overruns}; late wake-ups {late}; final max |q - q_d| {:.2e} m",
        rate_hz,
        ticks,
        st.p50,
        st.p99,
        st.p999,
        st.max,
        budget.as_secs_f64() * 1e9,
        (hw.state.q - params.reference().at(seconds).q).amax()
    );
}

fn main() {
    println!(
        "gripcore firmware-like loop: critic (observer z), simulated plant, deadline per tick"
    );
    run(1_000.0, 3.0);
    run(10_000.0, 1.0);
}
