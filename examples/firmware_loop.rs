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
use gripcore::control::{ControllerKind, Measurement, Setpoint, Truth};
use gripcore::integrate::rk4;
use gripcore::plant::PlantState;
use gripcore::sim::Mode;
use gripcore::Config;
use gripcore::{Params, Vector6};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// The hardware: the simulated gripper, its sensors and its actuators.
struct Hardware {
    params: Params,
    state: PlantState,
    command: Vector6,
}

impl Hardware {
    fn read_sensors(&self) -> Measurement {
        let e = self.params.plant().eval(&self.state);
        Measurement {
            q: self.state.q,
            v: self.state.v,
            lambda: e.lambda,
        }
    }

    fn write_actuators(&mut self, tau: Vector6) {
        self.command = tau;
    }

    /// The world moves on for one period with the held command (10 RK4 substeps).
    fn advance(&mut self, period: f64) {
        let plant = *self.params.plant();
        let tau = self.command;
        let h = period / 10.0;
        for _ in 0..10 {
            self.state = rk4(&self.state, h, |_, y| {
                plant.derivative(y, &plant.eval(y), &tau, &Vector6::zeros())
            });
        }
    }
}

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
    let mut controller = SampledController::new(params.controller().critic().embedded(), period); // z from the observer
    let mut hw = Hardware {
        params,
        state: PlantState::at_rest(params.reference().start),
        command: Vector6::zeros(),
    };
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
        let m = hw.read_sensors();
        let t = k as f64 * period;
        let s = Setpoint {
            desired: params.reference().at(t),
            lambda_d: *params.lambda_d(),
        };
        let cmd = controller.update(black_box(&m), &Truth::unknown(), &s);
        hw.write_actuators(cmd.tau);
        compute.push(t0.elapsed());
        hw.advance(period);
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
