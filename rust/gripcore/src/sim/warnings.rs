//! Inputs that are legal but suspicious: reported, never refused.

use super::params::Params;
use crate::control::ControllerKind;
use crate::plant::Friction;
use crate::Vector6;
use core::fmt;

/// A suspicious input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Warning {
    /// `fs < fc` on an axis: the Stribeck curve has no stiction peak (erratum E4).
    NoStictionPeak {
        /// First axis where it holds.
        axis: usize,
    },
    /// The integration step is large against the loop's fastest time constant.
    StepTooLarge {
        /// The plant's RK4 step, s.
        step: f64,
        /// The fastest time constant estimate, s.
        time_constant: f64,
    },
    /// The reference starts inside the object (`start > contact.points`).
    StartsInsideObject {
        /// First axis where it does.
        axis: usize,
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Warning::NoStictionPeak { axis } => write!(
                f,
                "friction.fs < friction.fc on axis {axis} (and maybe others): the Stribeck curve has no stiction peak (the paper's values, erratum E4)"
            ),
            Warning::StepTooLarge { step, time_constant } => write!(
                f,
                "the RK4 step {step:e} s is large against the loop's fastest time constant, about {time_constant:e} s: the run may be inaccurate or diverge (the as-printed mass needs steps of about 1e-6 s)"
            ),
            Warning::StartsInsideObject { axis } => {
                write!(f, "reference.start is inside the object on axis {axis}: start > contact.points")
            }
        }
    }
}

/// The loop's fastest time constant, estimated per axis from its linearisation: the
/// damping rate `(Kv + sigma1 + fv + K / eps) / M`, the contact stiffness frequency
/// `sqrt((ks (1 + Kf) + Kv Lambda) / M)`, and for the critic the leakage rate
/// `kappa Gamma` of (3.26).
pub fn fastest_time_constant(p: &Params) -> f64 {
    let k = p.controller();
    let critic = &k.critic;
    let robust = if k.kind == ControllerKind::Critic && critic.eps > 0.0 {
        critic.k / critic.eps
    } else {
        Vector6::zeros()
    };
    let plant = p.plant();
    let viscous = match &plant.friction {
        Friction::Lugre { axes, .. } => {
            Vector6::from_fn(|i, _| axes.get(i).map_or(0.0, |a| a.sigma1 + a.fv))
        }
        Friction::None => Vector6::zeros(),
    };
    let damping = k.gains.kv + viscous + robust;
    let stiffness = plant
        .contact
        .ks
        .component_mul(&(k.force.kf.add_scalar(1.0)))
        + k.gains.kv.component_mul(&k.gains.lambda_gain);
    let mass = plant.mass;
    let rate = damping
        .component_div(&mass)
        .zip_map(&stiffness.component_div(&mass), |d, s| d.max(libm::sqrt(s)));
    let leakage = if k.kind == ControllerKind::Critic {
        critic.kappa * critic.gamma
    } else {
        0.0
    };
    1.0 / rate.max().max(leakage)
}

/// The warnings a run's parameters deserve, at most one of each kind.
pub fn warnings(p: &Params) -> impl Iterator<Item = Warning> {
    let first = |v: Vector6| v.iter().position(|&x| x > 0.0);
    let stiction = match &p.plant().friction {
        Friction::Lugre { axes, .. } => axes.iter().position(|a| a.fc > a.fs),
        Friction::None => None,
    }
    .map(|axis| Warning::NoStictionPeak { axis });
    let step = p.sim().period / f64::from(p.sim().substeps);
    let tc = fastest_time_constant(p);
    let large = (step > tc).then_some(Warning::StepTooLarge {
        step,
        time_constant: tc,
    });
    let inside = first(p.reference().start - p.plant().contact.points)
        .map(|axis| Warning::StartsInsideObject { axis });
    [stiction, large, inside].into_iter().flatten()
}
