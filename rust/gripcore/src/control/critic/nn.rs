//! The action NN's two passes over its weights, column by column: the estimate
//! `f_hat = W^T phi(h)` (3.21) and the weight update `W' = Gamma phi s^T - kappa Gamma W`
//! (3.26), so each column is read while it is in cache.

use super::{Input, Weights, INPUTS};
use crate::{Real, Vec6};

/// `f_hat = W^T phi` (3.21), returned, and `W' = gamma phi s^T - leak W` (3.26, with
/// `leak = kappa Gamma`), written into `w_dot`, column by column.
///
/// Each column's dot product is [`crate::dot::dot`] (nalgebra's order for
/// `W.tr_mul(&phi)`), and each rate is `gamma (phi_i s_j) - leak w_ij` as `phi * s^T` then
/// the leak gave it, so both are those of the separate products to the bit.
#[inline(always)]
pub fn estimate_and_rate<T: Real>(
    w: &Weights<T>,
    phi: &Input<T>,
    s: &Vec6<T>,
    gamma: T,
    leak: T,
    w_dot: &mut Weights<T>,
) -> Vec6<T> {
    let mut f_hat = Vec6::zeros();
    let columns = w_dot.as_mut_slice().chunks_exact_mut(INPUTS);
    let given = w.as_slice().chunks_exact(INPUTS).zip(s.as_slice());
    for ((wd_col, (w_col, &sj)), f) in columns.zip(given).zip(f_hat.as_mut_slice()) {
        *f = T::dot(w_col, phi.as_slice());
        for ((wd, &wi), &p) in wd_col.iter_mut().zip(w_col).zip(phi.as_slice()) {
            *wd = gamma * (p * sj) - leak * wi;
        }
    }
    f_hat
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The column passes give the separate products' values, bit for bit.
    #[test]
    fn column_passes_are_the_separate_products() {
        let w = Weights::from_fn(|i, j| libm::sin(1.3 * i as f64 + 0.7 * j as f64) * 0.1);
        let phi = Input::from_fn(|i, _| libm::cos(0.9 * i as f64) * 1e-2);
        let s = Vec6::from_fn(|j, _| libm::sin(j as f64 - 2.0) * 3e-3);
        let (gamma, leak) = (10.0, 10.0 * 0.3);
        let mut w_dot = Weights::zeros();
        let f_hat = estimate_and_rate(&w, &phi, &s, gamma, leak, &mut w_dot);
        assert_eq!(f_hat, w.tr_mul(&phi));
        let mut want = phi * s.transpose();
        want.zip_apply(&w, |wd, wi| *wd = gamma * *wd - leak * wi);
        assert_eq!(w_dot, want);
    }
}
