//! LuGre observer for the bristle state, which no sensor measures (erratum E8):
//! `z_hat' = v - |v| z_hat / g_nom(v)`, with the controller's nominal friction parameters.

use crate::friction::LugreAxis;
use crate::Vector6;

/// The observer, one nominal LuGre axis per axis (only `sigma0`, `fc`, `fs`, `vs` matter).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LugreObserver {
    /// Nominal friction parameters.
    pub nominal: [LugreAxis; crate::AXES],
}

impl LugreObserver {
    /// `z_hat'` from the measured velocity and the current estimate.
    #[inline]
    pub fn rate(&self, v: &Vector6, z_hat: &Vector6) -> Vector6 {
        let mut out = Vector6::zeros();
        for (o, (p, (&vi, &zi))) in out
            .iter_mut()
            .zip(self.nominal.iter().zip(v.iter().zip(z_hat.iter())))
        {
            *o = p.bristle_rate(vi, zi);
        }
        out
    }
}
