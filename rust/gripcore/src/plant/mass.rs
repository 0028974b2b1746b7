//! The axis mass (3.7a) and its readings (erratum E1).

/// Which mass formula (3.7a) uses (erratum E1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MassFormula {
    /// `M = J_G / gamma^2 + m`: the pinion's inertia reflected to the finger plus the
    /// finger's own mass (70.7 kg with the paper's values).
    Reflected,
    /// `M = J_G / (gamma^2 + m)` as printed (6.1e-5 kg).
    AsPrinted,
    /// `M = 1 kg` whatever `J_G`, `m`, `gamma`: the mass for which the paper's gains are
    /// the critical damping it says they are (`Kv = 2 sqrt(Kp)` with `Kp = Kv Lambda`).
    Unit,
}

impl MassFormula {
    /// The axis mass from (3.7a), kg.
    pub fn mass(self, j_g: f64, m: f64, gamma: f64) -> f64 {
        match self {
            MassFormula::Reflected => j_g / (gamma * gamma) + m,
            MassFormula::AsPrinted => j_g / (gamma * gamma + m),
            MassFormula::Unit => 1.0,
        }
    }
}
