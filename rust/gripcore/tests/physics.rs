//! Closed-loop physics against closed-form solutions and convergence orders.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)] // test helpers: known-valid configs, logs they just filled

use gripcore::control::{Controller, ControllerKind, ForceGate};
use gripcore::plant::FrictionModel;
use gripcore::sim::log::Log;
use gripcore::sim::{ClosedLoop, Mode};
use gripcore::Config;
use gripcore::{Params, Vector6};

fn run<C: Controller>(p: &Params, c: C) -> Log {
    let mut log = Log::with_capacity(p.sim().log_len());
    let out = ClosedLoop::new(p, c).run(&mut log, || true);
    assert!(out.divergence.is_none(), "{:?}", out.divergence);
    log
}

fn row(buf: &[f64], k: usize) -> Vector6 {
    Vector6::from_column_slice(&buf[k * 6..k * 6 + 6])
}

/// PD on a plant without friction and contact is a linear second-order system:
/// `M e'' + Kv e' + Kv Lambda e = 0` on the ramp, `e(0) = 0`, `e'(0) = -v_d`.
#[test]
fn pd_without_friction_or_contact_matches_closed_form() {
    let mut cfg = Config::default();
    cfg.controller.kind = ControllerKind::Pd;
    cfg.friction.model = FrictionModel::None;
    cfg.contact.ks = Vector6::zeros();
    cfg.sim.t_end = 8.0; // inside the 10 s ramp
    cfg.sim.log_every = 1;
    let p = cfg.validate().unwrap();
    let log = run(&p, p.controller().pd());
    let m = p.plant().mass[0];
    let (kv, lam) = (20.0, 5.0);
    let wn = (kv * lam / m).sqrt();
    let zeta = kv / (2.0 * (kv * lam * m).sqrt());
    assert!(
        zeta < 1.0,
        "the paper's gains on the reflected mass are underdamped"
    );
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let mut worst: f64 = 0.0;
    for k in 0..log.len() {
        let t = log.t[k];
        let e = row(&log.q, k) - row(&log.q_des, k);
        for i in 0..6 {
            let vd = p.reference().end[i] / 10.0;
            let want = -vd / wd * (-zeta * wn * t).exp() * (wd * t).sin();
            worst = worst.max((e[i] - want).abs());
        }
    }
    assert!(worst < 1e-10, "max deviation from closed form: {worst}");
}

/// The exact model cancels f(h): `M r' = -Kv r`, so `r = r(0) exp(-Kv t / M)` off contact.
#[test]
fn exact_controller_makes_r_decay_exponentially() {
    let mut cfg = Config::default();
    cfg.controller.kind = ControllerKind::Exact;
    cfg.sim.t_end = 9.0; // before contact
    cfg.sim.log_every = 50;
    let p = cfg.validate().unwrap();
    let log = run(&p, p.controller().exact());
    let m = p.plant().mass[0];
    for k in 0..log.len() {
        let t = log.t[k];
        let e = row(&log.q, k) - row(&log.q_des, k);
        let ed = row(&log.v, k) - row(&log.v_des, k);
        let r = ed + e * 5.0;
        for i in 0..6 {
            let r0 = -p.reference().end[i] / 10.0;
            let want = r0 * (-20.0 * t / m).exp();
            assert!(
                (r[i] - want).abs() < 1e-9 * r0.abs(),
                "t={t} axis {i}: r={} want {want}",
                r[i]
            );
        }
        assert!(row(&log.force, k).iter().all(|&l| l == 0.0));
    }
}

fn final_q<C: Controller>(p: &Params, c: C) -> Vector6 {
    let log = run(p, c);
    row(&log.q, log.len() - 1)
}

/// Sampled mode (ZOH + forward Euler) converges to continuous mode as the rate grows,
/// at first order: ten times the rate, about a tenth of the deviation.
#[test]
fn sampled_mode_converges_to_continuous() {
    for kind in [ControllerKind::Pid, ControllerKind::Critic] {
        let mut cfg = Config::default();
        cfg.controller.kind = kind;
        cfg.sim.t_end = 9.0; // before contact: the switching at contact is not smooth
        cfg.sim.dt = 1e-4;
        let p = cfg.validate().unwrap();
        let reference = match kind {
            ControllerKind::Pid => final_q(&p, p.controller().pid()),
            _ => final_q(&p, p.controller().critic()),
        };
        let mut devs = Vec::new();
        for rate in [100.0, 1000.0, 10000.0] {
            let mut c = cfg;
            c.sim.mode = Mode::Sampled;
            c.sim.control_rate = rate;
            c.sim.substeps = 4;
            let p = c.validate().unwrap();
            let q = match kind {
                ControllerKind::Pid => final_q(&p, p.controller().pid()),
                _ => final_q(&p, p.controller().critic()),
            };
            devs.push((q - reference).amax());
        }
        for w in devs.windows(2) {
            let ratio = w[0] / w[1];
            assert!(
                (5.0..20.0).contains(&ratio),
                "{kind:?}: deviations {devs:?} do not shrink at first order"
            );
        }
        assert!(devs[2] < 1e-4, "{kind:?}: {devs:?}");
    }
}

/// With the force loop always on, the desired force is applied before contact (E7).
#[test]
fn force_gate_always_pushes_before_contact() {
    let mut cfg = Config::default();
    cfg.controller.kind = ControllerKind::Pd;
    cfg.force.gate = ForceGate::Always;
    cfg.sim.t_end = 0.5;
    cfg.sim.log_every = 1;
    let p = cfg.validate().unwrap();
    let log = run(&p, p.controller().pd());
    let f = row(&log.tau_force, 0);
    assert!((f - Vector6::repeat(0.5 + 64.0 * 0.5)).amax() < 1e-12);
    cfg.force.gate = ForceGate::Contact;
    let p = cfg.validate().unwrap();
    let log = run(&p, p.controller().pd());
    assert_eq!(row(&log.tau_force, 0), Vector6::zeros());
}

/// Logged samples: t = 0, every log_every-th step after it and the last; the torque is the
/// sum of its parts.
#[test]
fn log_layout_and_torque_breakdown() {
    let mut cfg = Config::default();
    cfg.controller.kind = ControllerKind::Critic;
    cfg.sim.t_end = 1.0;
    cfg.sim.log_every = 7;
    let p = cfg.validate().unwrap();
    let log = run(&p, p.controller().critic());
    assert_eq!(log.len(), 1000 / 7 + 2);
    assert_eq!(log.t[1], 7e-3);
    assert_eq!(*log.t.last().unwrap(), 1.0);
    for k in 0..log.len() {
        let sum = row(&log.tau_pd, k)
            + row(&log.tau_nn, k)
            + row(&log.tau_robust, k)
            + row(&log.tau_force, k);
        assert!((sum - row(&log.tau, k)).amax() < 1e-12);
    }
}

/// Largest deviation of q from `reference` at the reference's logged times, for a run at
/// step `dt` logging every 1 ms.
fn deviation_at_1ms(cfg: Config, dt: f64, reference: &Log) -> f64 {
    let mut c = cfg;
    c.sim.dt = dt;
    c.sim.log_every = (1e-3 / dt).round() as u32;
    let p = c.validate().unwrap();
    let log = run(&p, p.controller().pd());
    assert_eq!(log.len(), reference.len());
    log.q
        .iter()
        .zip(&reference.q)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

/// Across contact (the force gate's 32.5 N step, the kink of lambda) and the end of the
/// path, located switches keep RK4 fourth order: halving the step divides the error by
/// about 16. Plain RK4 across the switches is first order.
#[test]
fn located_switches_keep_rk4_fourth_order_across_contact() {
    use gripcore::sim::Switches;
    let mut cfg = Config::default();
    cfg.controller.kind = ControllerKind::Pd;
    cfg.sim.t_end = 12.0; // contact at about 9.84 s, path end at 10 s, 2 s in contact
    let mut fine = cfg;
    fine.sim.dt = 1e-5;
    fine.sim.log_every = 100;
    let p = fine.validate().unwrap();
    let reference = run(&p, p.controller().pd());
    let errs: Vec<f64> = [1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&dt| deviation_at_1ms(cfg, dt, &reference))
        .collect();
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (12.0..20.0).contains(&ratio),
            "error ratio {ratio}, not ~16: {errs:?}"
        );
    }
    assert!(errs[0] < 1e-9, "dt = 1 ms: {errs:?}");
    cfg.sim.switches = Switches::Ignore;
    let plain: Vec<f64> = [1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&dt| deviation_at_1ms(cfg, dt, &reference))
        .collect();
    assert!(
        plain[0] > 1e3 * errs[0],
        "plain {plain:?} vs located {errs:?}"
    );
}
