//! Configuration (what a user writes) and parameters (what a run uses), validated once.
//!
//! [`Config`] mirrors the TOML layout of DESIGN.md section 5 field for field, with the
//! paper's values as defaults. [`Params::new`] checks every rule once and builds the
//! plant, reference, force loop and controller parameters; after that no step can fail.

use crate::closed_loop::{Mode, Switches};
use crate::contact::Contact;
use crate::control::critic::{default_design_matrix, Basis, CriticParams, DesignMatrix, ZSource};
use crate::control::observer::LugreObserver;
use crate::control::{ControllerKind, ForceGate, ForceLoop, PositionGains};
use crate::disturbance::{Disturbance, DisturbanceKind, SensorNoise};
use crate::error::ConfigError;
use crate::friction::{Friction, FrictionSign, LugreAxis};
use crate::plant::{MassFormula, Plant};
use crate::reference::{Reference, ReferenceKind};
use crate::Vector6;

/// `[gripper]`: the finger drive (3.7a).
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(non_snake_case)]
pub struct GripperConfig {
    /// Pinion moment of inertia `J_G`, kg m^2.
    pub J_G: Vector6,
    /// Finger mass `m`, kg.
    pub m: Vector6,
    /// Outer pinion radius `gamma`, m (erratum E5: the paper prints N/m).
    pub gamma: Vector6,
    /// Mass formula (erratum E1).
    pub mass_formula: MassFormula,
}

/// `friction.model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionModel {
    /// LuGre (3.2).
    Lugre,
    /// No friction.
    None,
}

/// `[friction]`: LuGre parameters (3.2), (3.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionConfig {
    /// Model.
    pub model: FrictionModel,
    /// `sigma0`, N/m.
    pub sigma0: Vector6,
    /// `sigma1`, N s/m.
    pub sigma1: Vector6,
    /// `fv`, N s/m.
    pub fv: Vector6,
    /// `fc`, N.
    pub fc: Vector6,
    /// `fs`, N.
    pub fs: Vector6,
    /// `vs`, m/s.
    pub vs: Vector6,
    /// Sign of the bristle term (erratum E2).
    pub sign: FrictionSign,
}

/// `[contact]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactConfig {
    /// Sensor stiffness `ks`, N/m.
    pub ks: Vector6,
    /// Contact points `qs`, m.
    pub points: Vector6,
}

/// `[reference]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceConfig {
    /// Shape.
    pub kind: ReferenceKind,
    /// Start `q0`, m; the fingers start there at rest.
    pub start: Vector6,
    /// End `qf`, m (the Python layer defaults it to `contact.points`).
    pub end: Vector6,
    /// Travel time, s.
    pub duration: f64,
}

/// `[force]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceConfig {
    /// Desired force `lambda_d`, N.
    pub desired: Vector6,
    /// When the force loop acts (erratum E7).
    pub gate: ForceGate,
}

/// `[controller]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(non_snake_case)]
pub struct ControllerConfig {
    /// Which controller.
    pub kind: ControllerKind,
    /// `Kv`.
    pub Kv: Vector6,
    /// `Lambda`.
    pub Lambda: Vector6,
    /// `Kf`.
    pub Kf: Vector6,
    /// PID only: `Ki`.
    pub Ki: Vector6,
    /// PID only: `Kfi`.
    pub Kfi: Vector6,
    /// Critic: learning rate `Gamma`.
    pub Gamma: f64,
    /// Critic: `P`.
    pub P: Vector6,
    /// Critic: `B` (6 x 24).
    pub B: DesignMatrix,
    /// Critic: robust gain `K`.
    pub K: Vector6,
    /// Critic: boundary layer `eps`.
    pub eps: f64,
    /// Critic: leakage `kappa`.
    pub kappa: f64,
    /// Critic: basis `phi`.
    pub basis: Basis,
    /// Critic: source of `z` in `h`.
    pub z_source: ZSource,
}

/// `[observer]`: the nominal friction the LuGre observer assumes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverConfig {
    /// Nominal `sigma0`.
    pub sigma0: Vector6,
    /// Nominal `fc`.
    pub fc: Vector6,
    /// Nominal `fs`.
    pub fs: Vector6,
    /// Nominal `vs`.
    pub vs: Vector6,
}

/// `[disturbance]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisturbanceConfig {
    /// Shape.
    pub kind: DisturbanceKind,
    /// Amplitude (std for noise), N.
    pub amplitude: Vector6,
    /// Frequency, Hz.
    pub frequency: Vector6,
}

/// `[noise]`: sensor noise standard deviations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseConfig {
    /// On `q`, m.
    pub position: Vector6,
    /// On `v`, m/s.
    pub velocity: Vector6,
    /// On `lambda`, N.
    pub force: Vector6,
}

/// `[sim]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Duration, s.
    pub t_end: f64,
    /// RK4 step (continuous mode), s.
    pub dt: f64,
    /// Continuous or sampled.
    pub mode: Mode,
    /// Control rate (sampled mode), Hz.
    pub control_rate: f64,
    /// Plant RK4 steps per control period (sampled mode).
    pub substeps: u32,
    /// Log every n-th step (or control period).
    pub log_every: u32,
    /// Seed of the noise generator.
    pub seed: u64,
    /// Continuous mode: locate and meet the switches inside a step, or not.
    pub switches: Switches,
}

/// A whole configuration, section by section, as in the TOML layout.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    /// `[gripper]`.
    pub gripper: GripperConfig,
    /// `[friction]`.
    pub friction: FrictionConfig,
    /// `[contact]`.
    pub contact: ContactConfig,
    /// `[reference]`.
    pub reference: ReferenceConfig,
    /// `[force]`.
    pub force: ForceConfig,
    /// `[controller]`.
    pub controller: ControllerConfig,
    /// `[observer]`.
    pub observer: ObserverConfig,
    /// `[disturbance]`.
    pub disturbance: DisturbanceConfig,
    /// `[noise]`.
    pub noise: NoiseConfig,
    /// `[sim]`.
    pub sim: SimConfig,
}

/// The default geometry: a disc of radius 30 mm; fingers at 45, 165 and 285 degrees start
/// 50 mm outside it and move radially inward. In each axis's own frame the start is 0 and
/// the contact point is the distance travelled along that axis.
pub fn default_contact_points() -> Vector6 {
    let travel = 0.05;
    let mut qs = Vector6::zeros();
    for (pair, deg) in qs
        .as_mut_slice()
        .chunks_exact_mut(2)
        .zip([45.0_f64, 165.0, 285.0])
    {
        let th = deg.to_radians();
        for (q, c) in pair.iter_mut().zip([libm::cos(th), libm::sin(th)]) {
            *q = travel * libm::fabs(c);
        }
    }
    qs
}

impl Default for Config {
    /// The paper's values (Section IV) with gripcore's documented choices for what the
    /// paper leaves open; paper Case 2 with the PD controller.
    fn default() -> Self {
        let all = Vector6::repeat;
        let points = default_contact_points();
        Config {
            gripper: GripperConfig {
                J_G: all(6.1e-6),
                m: all(0.10),
                gamma: all(0.294e-3),
                mass_formula: MassFormula::Reflected,
            },
            friction: FrictionConfig {
                model: FrictionModel::Lugre,
                sigma0: all(0.1),
                sigma1: all(0.2),
                fv: all(2.1e-3),
                fc: all(0.17),
                fs: all(0.02),
                vs: all(0.08),
                sign: FrictionSign::Standard,
            },
            contact: ContactConfig {
                ks: all(300.0),
                points,
            },
            reference: ReferenceConfig {
                kind: ReferenceKind::Line,
                start: all(0.0),
                end: points,
                duration: 10.0,
            },
            force: ForceConfig {
                desired: all(0.5),
                gate: ForceGate::Contact,
            },
            controller: ControllerConfig {
                kind: ControllerKind::Pd,
                Kv: all(20.0),
                Lambda: all(5.0),
                Kf: all(64.0),
                Ki: all(10.0),
                Kfi: all(10.0),
                Gamma: 10.0,
                P: all(1.0),
                B: default_design_matrix(),
                K: all(0.2),
                eps: 1e-3,
                kappa: 1.0,
                basis: Basis::Identity,
                z_source: ZSource::True,
            },
            observer: ObserverConfig {
                sigma0: all(0.1),
                fc: all(0.17),
                fs: all(0.02),
                vs: all(0.08),
            },
            disturbance: DisturbanceConfig {
                kind: DisturbanceKind::None,
                amplitude: all(0.0),
                frequency: all(1.0),
            },
            noise: NoiseConfig {
                position: all(0.0),
                velocity: all(0.0),
                force: all(0.0),
            },
            sim: SimConfig {
                t_end: 12.0,
                dt: 1e-3,
                mode: Mode::Continuous,
                control_rate: 1000.0,
                substeps: 10,
                log_every: 10,
                seed: 0,
                switches: Switches::Locate,
            },
        }
    }
}

/// Controller parameters, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerParams {
    /// Which controller.
    pub kind: ControllerKind,
    /// `Kv`, `Lambda`.
    pub gains: PositionGains,
    /// PID `Ki`.
    pub ki: Vector6,
    /// PID `Kfi`.
    pub kfi: Vector6,
    /// Critic parameters.
    pub critic: CriticParams,
}

/// Timing of a run, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimParams {
    /// Mode.
    pub mode: Mode,
    /// Steps (continuous) or control periods (sampled) in the run.
    pub steps: u64,
    /// Time advanced per step or period, s.
    pub period: f64,
    /// Plant RK4 steps per period (1 in continuous mode).
    pub substeps: u32,
    /// Log decimation.
    pub log_every: u32,
    /// Seed.
    pub seed: u64,
    /// Switch handling (continuous mode).
    pub switches: Switches,
}

impl SimParams {
    /// Number of logged samples: `t = 0` and every `log_every`-th step after it.
    pub fn log_len(&self) -> usize {
        (self.steps / u64::from(self.log_every)) as usize + 1
    }
}

/// Validated parameters of a run: built once by [`Params::new`]; every field obeys its rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    config: Config,
    plant: Plant,
    reference: Reference,
    force: ForceLoop,
    lambda_d: Vector6,
    controller: ControllerParams,
    disturbance: Disturbance,
    noise: SensorNoise,
    sim: SimParams,
}

/// Shortest path a reference may take, s (its acceleration goes as 1 / duration^2).
pub const MIN_DURATION: f64 = 1e-6;

/// Largest number of steps a run may take (about 10^12: hours of wall time).
pub const MAX_STEPS: f64 = 1e12;

fn check(
    field: &'static str,
    index: Option<usize>,
    value: f64,
    ok: bool,
    rule: &'static str,
) -> Result<(), ConfigError> {
    if ok && value.is_finite() {
        Ok(())
    } else if !value.is_finite() {
        Err(ConfigError {
            field,
            index,
            value,
            rule: "must be finite",
        })
    } else {
        Err(ConfigError {
            field,
            index,
            value,
            rule,
        })
    }
}

fn each(
    field: &'static str,
    v: &Vector6,
    ok: impl Fn(f64) -> bool,
    rule: &'static str,
) -> Result<(), ConfigError> {
    v.iter()
        .enumerate()
        .try_for_each(|(i, &x)| check(field, Some(i), x, ok(x), rule))
}

fn positive(field: &'static str, v: &Vector6) -> Result<(), ConfigError> {
    each(field, v, |x| x > 0.0, "must be > 0")
}

fn non_negative(field: &'static str, v: &Vector6) -> Result<(), ConfigError> {
    each(field, v, |x| x >= 0.0, "must be >= 0")
}

fn finite(field: &'static str, v: &Vector6) -> Result<(), ConfigError> {
    each(field, v, |_| true, "must be finite")
}

fn scalar(field: &'static str, x: f64, ok: bool, rule: &'static str) -> Result<(), ConfigError> {
    check(field, None, x, ok, rule)
}

fn lugre_axes(
    sigma0: &Vector6,
    sigma1: &Vector6,
    fv: &Vector6,
    fc: &Vector6,
    fs: &Vector6,
    vs: &Vector6,
) -> [LugreAxis; crate::AXES] {
    let mut axes = [LugreAxis {
        sigma0: 1.0,
        sigma1: 0.0,
        fv: 0.0,
        fc: 1.0,
        fs: 1.0,
        vs: 1.0,
    }; crate::AXES];
    for (i, a) in axes.iter_mut().enumerate() {
        let at = |v: &Vector6| v.get(i).copied().unwrap_or_default();
        *a = LugreAxis {
            sigma0: at(sigma0),
            sigma1: at(sigma1),
            fv: at(fv),
            fc: at(fc),
            fs: at(fs),
            vs: at(vs),
        };
    }
    axes
}

impl Params {
    /// Validate a configuration. The error names the field, the value and the rule.
    #[allow(non_snake_case)]
    pub fn new(config: Config) -> Result<Self, ConfigError> {
        let c = &config;
        // [gripper]
        positive("gripper.J_G", &c.gripper.J_G)?;
        non_negative("gripper.m", &c.gripper.m)?;
        positive("gripper.gamma", &c.gripper.gamma)?;
        let g = &c.gripper;
        let mass = g.J_G.zip_zip_map(&g.m, &g.gamma, |j, m, gamma| {
            g.mass_formula.mass(j, m, gamma)
        });
        // M of (3.7a) overflows (or vanishes) only through a tiny or huge gamma: name it.
        for (i, (&mi, &gi)) in mass.iter().zip(g.gamma.iter()).enumerate() {
            if !(mi.is_finite() && mi > 0.0) {
                let rule =
                    "gives (with gripper.J_G and gripper.m) no finite axis mass M > 0 in (3.7a)";
                return Err(ConfigError {
                    field: "gripper.gamma",
                    index: Some(i),
                    value: gi,
                    rule,
                });
            }
        }
        // [friction]
        let f = &c.friction;
        positive("friction.sigma0", &f.sigma0)?;
        non_negative("friction.sigma1", &f.sigma1)?;
        non_negative("friction.fv", &f.fv)?;
        positive("friction.fc", &f.fc)?;
        positive("friction.fs", &f.fs)?;
        positive("friction.vs", &f.vs)?;
        let friction = match f.model {
            FrictionModel::None => Friction::None,
            FrictionModel::Lugre => Friction::Lugre {
                axes: lugre_axes(&f.sigma0, &f.sigma1, &f.fv, &f.fc, &f.fs, &f.vs),
                sign: f.sign,
            },
        };
        // [contact]
        non_negative("contact.ks", &c.contact.ks)?;
        finite("contact.points", &c.contact.points)?;
        // [reference]
        finite("reference.start", &c.reference.start)?;
        finite("reference.end", &c.reference.end)?;
        scalar(
            "reference.duration",
            c.reference.duration,
            c.reference.duration >= MIN_DURATION,
            "must be >= 1e-6 s",
        )?;
        // [force]
        non_negative("force.desired", &c.force.desired)?;
        // [controller]
        let k = &c.controller;
        non_negative("controller.Kv", &k.Kv)?;
        non_negative("controller.Lambda", &k.Lambda)?;
        non_negative("controller.Kf", &k.Kf)?;
        non_negative("controller.Ki", &k.Ki)?;
        non_negative("controller.Kfi", &k.Kfi)?;
        scalar("controller.Gamma", k.Gamma, k.Gamma >= 0.0, "must be >= 0")?;
        non_negative("controller.P", &k.P)?;
        non_negative("controller.K", &k.K)?;
        scalar("controller.eps", k.eps, k.eps >= 0.0, "must be >= 0")?;
        scalar("controller.kappa", k.kappa, k.kappa >= 0.0, "must be >= 0")?;
        k.B.iter()
            .enumerate()
            .try_for_each(|(i, &b)| check("controller.B", Some(i), b, true, "must be finite"))?;
        // [observer]
        let o = &c.observer;
        positive("observer.sigma0", &o.sigma0)?;
        positive("observer.fc", &o.fc)?;
        positive("observer.fs", &o.fs)?;
        positive("observer.vs", &o.vs)?;
        let zeros = Vector6::zeros();
        let observer = LugreObserver {
            nominal: lugre_axes(&o.sigma0, &zeros, &zeros, &o.fc, &o.fs, &o.vs),
        };
        // [disturbance], [noise]
        let d = &c.disturbance;
        match d.kind {
            DisturbanceKind::Noise => non_negative("disturbance.amplitude", &d.amplitude)?,
            _ => finite("disturbance.amplitude", &d.amplitude)?,
        }
        non_negative("disturbance.frequency", &d.frequency)?;
        non_negative("noise.position", &c.noise.position)?;
        non_negative("noise.velocity", &c.noise.velocity)?;
        non_negative("noise.force", &c.noise.force)?;
        // [sim]
        let s = &c.sim;
        scalar("sim.t_end", s.t_end, s.t_end > 0.0, "must be > 0")?;
        scalar("sim.dt", s.dt, s.dt > 0.0, "must be > 0")?;
        scalar(
            "sim.control_rate",
            s.control_rate,
            s.control_rate > 0.0,
            "must be > 0",
        )?;
        scalar(
            "sim.substeps",
            f64::from(s.substeps),
            s.substeps >= 1,
            "must be >= 1",
        )?;
        scalar(
            "sim.log_every",
            f64::from(s.log_every),
            s.log_every >= 1,
            "must be >= 1",
        )?;
        let (period, substeps, steps) = match s.mode {
            Mode::Continuous => (s.dt, 1, libm::round(s.t_end / s.dt)),
            Mode::Sampled => (
                1.0 / s.control_rate,
                s.substeps,
                libm::round(s.t_end * s.control_rate),
            ),
        };
        let field = match s.mode {
            Mode::Continuous => "sim.t_end / sim.dt (number of steps)",
            Mode::Sampled => "sim.t_end * sim.control_rate (number of control periods)",
        };
        scalar(
            field,
            steps,
            (1.0..=MAX_STEPS).contains(&steps),
            "must be between 1 and 1e12",
        )?;

        Ok(Params {
            plant: Plant {
                mass,
                inv_mass: mass.map(|m| 1.0 / m),
                friction,
                contact: Contact {
                    ks: c.contact.ks,
                    points: c.contact.points,
                },
            },
            reference: Reference {
                kind: c.reference.kind,
                start: c.reference.start,
                end: c.reference.end,
                duration: c.reference.duration,
            },
            force: ForceLoop {
                kf: k.Kf,
                gate: c.force.gate,
            },
            lambda_d: c.force.desired,
            controller: ControllerParams {
                kind: k.kind,
                gains: PositionGains {
                    kv: k.Kv,
                    lambda_gain: k.Lambda,
                },
                ki: k.Ki,
                kfi: k.Kfi,
                critic: CriticParams {
                    gamma: k.Gamma,
                    p: k.P,
                    b: k.B,
                    k: k.K,
                    eps: k.eps,
                    kappa: k.kappa,
                    basis: k.basis,
                    z_source: k.z_source,
                    observer,
                },
            },
            disturbance: Disturbance {
                kind: d.kind,
                amplitude: d.amplitude,
                frequency: d.frequency,
            },
            noise: SensorNoise {
                position: c.noise.position,
                velocity: c.noise.velocity,
                force: c.noise.force,
            },
            sim: SimParams {
                mode: s.mode,
                steps: steps as u64,
                period,
                substeps,
                log_every: s.log_every,
                seed: s.seed,
                switches: s.switches,
            },
            config,
        })
    }

    /// The configuration these parameters were validated from.
    pub fn config(&self) -> &Config {
        &self.config
    }
    /// The plant.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }
    /// The reference path.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }
    /// The force loop.
    pub fn force_loop(&self) -> ForceLoop {
        self.force
    }
    /// Desired force `lambda_d`.
    pub fn lambda_d(&self) -> &Vector6 {
        &self.lambda_d
    }
    /// Controller parameters.
    pub fn controller(&self) -> &ControllerParams {
        &self.controller
    }
    /// Disturbance.
    pub fn disturbance(&self) -> &Disturbance {
        &self.disturbance
    }
    /// Sensor noise.
    pub fn noise(&self) -> &SensorNoise {
        &self.noise
    }
    /// Timing.
    pub fn sim(&self) -> &SimParams {
        &self.sim
    }
}
