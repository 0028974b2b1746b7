//! The action NN's two passes over its weights fused into one: the estimate
//! `f_hat = W^T phi(h)` (3.21) and the weight update `W' = Gamma phi s^T - kappa Gamma W`
//! (3.26), column by column, so a stage reads the 144 weights once.

use super::critic::{Input, Weights, INPUTS};
use crate::{Real, Vec6};

/// `f_hat = W^T phi` (3.21), returned, and `W' = gamma phi s^T - leak W` (3.26, with
/// `leak = kappa Gamma`), written into `w_dot`, in one pass over `W`.
///
/// Each column's dot product is summed in nalgebra's order for `W.tr_mul(&phi)` (eight
/// partial sums over the rows `i mod 8`, joined as `(a0 + a4) + (a1 + a5) + ...`), and
/// each rate is `gamma (phi_i s_j) - leak w_ij` as `phi * s^T` then the leak gave it, so
/// both are those of the separate products to the bit.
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
        let mut acc = [T::zero(); 8];
        let rows = wd_col.chunks_exact_mut(8).zip(w_col.chunks_exact(8));
        for ((wd8, w8), phi8) in rows.zip(phi.as_slice().chunks_exact(8)) {
            let terms = wd8.iter_mut().zip(w8).zip(phi8);
            for (((wd, &wi), &p), a) in terms.zip(acc.iter_mut()) {
                *a += wi * p;
                *wd = gamma * (p * sj) - leak * wi;
            }
        }
        let [a0, a1, a2, a3, a4, a5, a6, a7] = acc;
        let mut dot = T::zero();
        dot += a0 + a4;
        dot += a1 + a5;
        dot += a2 + a6;
        dot += a3 + a7;
        *f = dot;
    }
    f_hat
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fused pass gives the separate products' values, bit for bit.
    #[test]
    fn fused_pass_is_the_separate_products() {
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
