//! The configurations the validation fuzz draws: special and random values, the fields
//! they go into, the switches, and the cases (a config with some fields set to a value).
use gripcore::control::critic::{Basis, ZSource};
use gripcore::control::{ControllerKind, ForceGate};
use gripcore::plant::friction::FrictionSign;
use gripcore::plant::FrictionModel;
use gripcore::plant::MassFormula;
use gripcore::sim::disturbance::DisturbanceKind;
use gripcore::sim::reference::ReferenceKind;
use gripcore::sim::Mode;
use gripcore::Config;
use gripcore::Vector6;
use proptest::prelude::*;

// ------------------------------------------------------------------ values

pub const SPECIAL: [f64; 16] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    -1.0,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    1e-300,
    -1e-300,
    1e300,
    -1e300,
    1e308,
    1e-160,
];

/// Any f64, weighted towards the interesting ones.
pub fn any_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => proptest::sample::select(SPECIAL.to_vec()),
        2 => proptest::num::f64::ANY,
        3 => -1e3..1e3_f64,
        3 => 1e-6..1e3_f64,
    ]
}

// ------------------------------------------------------------------ configurations

/// The f64 fields of a `Config`, by number, with their dotted names.
pub const FLOAT_FIELDS: [&str; 38] = [
    "gripper.J_G",
    "gripper.m",
    "gripper.gamma",
    "friction.sigma0",
    "friction.sigma1",
    "friction.fv",
    "friction.fc",
    "friction.fs",
    "friction.vs",
    "contact.ks",
    "contact.points",
    "reference.start",
    "reference.end",
    "reference.duration",
    "force.desired",
    "controller.Kv",
    "controller.Lambda",
    "controller.Kf",
    "controller.Ki",
    "controller.Kfi",
    "controller.Gamma",
    "controller.P",
    "controller.B",
    "controller.K",
    "controller.eps",
    "controller.kappa",
    "observer.sigma0",
    "observer.fc",
    "observer.fs",
    "observer.vs",
    "disturbance.amplitude",
    "disturbance.frequency",
    "noise.position",
    "noise.velocity",
    "noise.force",
    "sim.t_end",
    "sim.dt",
    "sim.control_rate",
];

/// Every dotted path a `ConfigError` may name (the float fields and the integer ones).
pub fn is_config_path(path: &str) -> bool {
    FLOAT_FIELDS.contains(&path) || ["sim.substeps", "sim.log_every", "sim.seed"].contains(&path)
}

/// Set field `id` (an index of `FLOAT_FIELDS`) to `x`: on one element (`at`, taken
/// modulo the length) or on all of them.
pub fn set(c: &mut Config, id: usize, at: Option<usize>, x: f64) {
    let vector = |v: &mut Vector6| match at {
        Some(i) => v[i % 6] = x,
        None => *v = Vector6::repeat(x),
    };
    let optional = |v: &mut Option<Vector6>| vector(v.get_or_insert(Vector6::zeros()));
    match id {
        0 => vector(&mut c.gripper.J_G),
        1 => vector(&mut c.gripper.m),
        2 => vector(&mut c.gripper.gamma),
        3 => vector(&mut c.friction.sigma0),
        4 => vector(&mut c.friction.sigma1),
        5 => vector(&mut c.friction.fv),
        6 => vector(&mut c.friction.fc),
        7 => vector(&mut c.friction.fs),
        8 => vector(&mut c.friction.vs),
        9 => vector(&mut c.contact.ks),
        10 => vector(&mut c.contact.points),
        11 => vector(&mut c.reference.start),
        12 => optional(&mut c.reference.end),
        13 => c.reference.duration = x,
        14 => vector(&mut c.force.desired),
        15 => vector(&mut c.controller.Kv),
        16 => vector(&mut c.controller.Lambda),
        17 => vector(&mut c.controller.Kf),
        18 => vector(&mut c.controller.Ki),
        19 => vector(&mut c.controller.Kfi),
        20 => c.controller.Gamma = x,
        21 => vector(&mut c.controller.P),
        22 => match at {
            Some(i) => c.controller.B[i % (6 * 24)] = x,
            None => c.controller.B.fill(x),
        },
        23 => vector(&mut c.controller.K),
        24 => c.controller.eps = x,
        25 => c.controller.kappa = x,
        26 => optional(&mut c.observer.sigma0),
        27 => optional(&mut c.observer.fc),
        28 => optional(&mut c.observer.fs),
        29 => optional(&mut c.observer.vs),
        30 => vector(&mut c.disturbance.amplitude),
        31 => vector(&mut c.disturbance.frequency),
        32 => vector(&mut c.noise.position),
        33 => vector(&mut c.noise.velocity),
        34 => vector(&mut c.noise.force),
        35 => c.sim.t_end = x,
        36 => c.sim.dt = x,
        37 => c.sim.control_rate = x,
        _ => unreachable!("field {id}"),
    }
}

#[derive(Debug, Clone)]
pub struct Switches {
    pub kind: ControllerKind,
    pub mode: Mode,
    pub mass_formula: MassFormula,
    pub friction_model: FrictionModel,
    pub friction_sign: FrictionSign,
    pub reference: ReferenceKind,
    pub gate: ForceGate,
    pub basis: Basis,
    pub z_source: ZSource,
    pub disturbance: DisturbanceKind,
}

pub fn switches() -> impl Strategy<Value = Switches> {
    use proptest::sample::select;
    (
        (
            select(vec![
                ControllerKind::Pd,
                ControllerKind::Pid,
                ControllerKind::Exact,
                ControllerKind::Critic,
            ]),
            select(vec![Mode::Continuous, Mode::Sampled]),
            select(vec![
                MassFormula::Reflected,
                MassFormula::AsPrinted,
                MassFormula::Unit,
            ]),
            select(vec![FrictionModel::Lugre, FrictionModel::None]),
            select(vec![FrictionSign::Standard, FrictionSign::AsPrinted]),
        ),
        (
            select(vec![ReferenceKind::Line, ReferenceKind::MinJerk]),
            select(vec![ForceGate::Contact, ForceGate::Always, ForceGate::Off]),
            select(vec![Basis::Identity, Basis::Tanh, Basis::Sigmoid]),
            select(vec![ZSource::True, ZSource::Observer, ZSource::Zero]),
            select(vec![
                DisturbanceKind::None,
                DisturbanceKind::Constant,
                DisturbanceKind::Sine,
                DisturbanceKind::Noise,
            ]),
        ),
    )
        .prop_map(
            |(
                (kind, mode, mass_formula, friction_model, friction_sign),
                (reference, gate, basis, z_source, disturbance),
            )| Switches {
                kind,
                mode,
                mass_formula,
                friction_model,
                friction_sign,
                reference,
                gate,
                basis,
                z_source,
                disturbance,
            },
        )
}

/// One change: field, element (or all), value.
type Mutation = (usize, Option<usize>, f64);

#[derive(Debug, Clone)]
pub struct Case {
    pub switches: Switches,
    /// `t_end`, `dt`, `control_rate`, `substeps`, `log_every`, `seed` of the base.
    pub sim: (f64, f64, f64, u32, u32, u64),
    /// Small positive noise / disturbance amplitudes of the base (so noise paths run).
    pub noise: (f64, f64),
    pub mutations: Vec<Mutation>,
}

/// A finite value of magnitude in [1e-6, 1e6] or 0, or a non-finite one, or -1.
pub fn moderate_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => proptest::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, -1.0, 1e6, -1e6, 1e-6, -1e-6]),
        3 => 1e-6..1e6_f64,
        1 => -1e6..-1e-6_f64,
        3 => 1e-6..1e3_f64,
    ]
}

pub fn cases(value: impl Strategy<Value = f64>) -> impl Strategy<Value = Case> {
    let sim = (
        prop_oneof![1 => 1e-4..0.2_f64, 4 => 5e-3..0.2_f64],
        prop_oneof![1e-4..0.05_f64, Just(0.2)],
        10.0..2e3_f64,
        prop_oneof![8 => 1_u32..8, 1 => Just(0_u32), 1 => Just(u32::MAX)],
        prop_oneof![8 => 1_u32..50, 1 => Just(0_u32), 1 => Just(u32::MAX)],
        any::<u64>(),
    );
    let mutation = (
        0..FLOAT_FIELDS.len(),
        proptest::option::of(0_usize..144),
        value,
    );
    (
        switches(),
        sim,
        (
            prop_oneof![Just(0.0), 0.0..1e-3_f64],
            prop_oneof![Just(0.0), 0.0..0.5_f64],
        ),
        proptest::collection::vec(mutation, 0..4),
    )
        .prop_map(|(switches, sim, noise, mutations)| Case {
            switches,
            sim,
            noise,
            mutations,
        })
}

pub fn config_of(case: &Case) -> Config {
    let mut c = Config::default();
    let s = &case.switches;
    c.controller.kind = s.kind;
    c.sim.mode = s.mode;
    c.gripper.mass_formula = s.mass_formula;
    c.friction.model = s.friction_model;
    c.friction.sign = s.friction_sign;
    c.reference.kind = s.reference;
    c.force.gate = s.gate;
    c.controller.basis = s.basis;
    c.controller.z_source = s.z_source;
    c.disturbance.kind = s.disturbance;
    let (t_end, dt, rate, substeps, log_every, seed) = case.sim;
    (c.sim.t_end, c.sim.dt, c.sim.control_rate) = (t_end, dt, rate);
    (c.sim.substeps, c.sim.log_every, c.sim.seed) = (substeps, log_every, seed);
    c.noise.position = Vector6::repeat(case.noise.0);
    c.noise.velocity = Vector6::repeat(case.noise.0 * 10.0);
    c.noise.force = Vector6::repeat(case.noise.0 * 100.0);
    c.disturbance.amplitude = Vector6::repeat(case.noise.1);
    for &(id, at, x) in &case.mutations {
        set(&mut c, id, at, x);
    }
    c
}
