//! The critic's design matrix `B` of `hbar = B h` ((3.26), (3.28), (3.29)), with what the
//! product needs of it derived once: where every row of `B` has at most one non-zero entry
//! (the default `B` selects `v`), `B h` picks those entries instead of a dense 6 x 24
//! product.

use super::{DesignMatrix, Input};
use crate::{Real, Vec6};

/// The design matrix `B` and, when it only selects (and scales) inputs, which one each
/// row takes. Built by [`Design::new`]; the two cannot disagree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Design<T: Real = f64> {
    matrix: DesignMatrix<T>,
    /// Row `i`'s only non-zero entry `(column, value)`, or `(0, 0)` for a zero row; `None`
    /// when a row has two or more.
    selection: Option<[(usize, T); crate::AXES]>,
}

impl<T: Real> Design<T> {
    /// `B`, with its selection found.
    pub fn new(matrix: DesignMatrix<T>) -> Self {
        let mut selection = [(0, T::zero()); crate::AXES];
        let mut selects = true;
        for (sel, row) in selection.iter_mut().zip(matrix.row_iter()) {
            let mut nonzero = row.iter().enumerate().filter(|(_, b)| **b != T::zero());
            if let Some((j, &b)) = nonzero.next() {
                *sel = (j, b);
            }
            selects &= nonzero.next().is_none();
        }
        Design {
            matrix,
            selection: selects.then_some(selection),
        }
    }

    /// The matrix `B`.
    pub fn matrix(&self) -> &DesignMatrix<T> {
        &self.matrix
    }

    /// Whether `B` only selects inputs (at most one non-zero entry per row).
    pub fn selects(&self) -> bool {
        self.selection.is_some()
    }

    /// `hbar = B h`. A selecting `B` takes `b_ij h_j` for row `i`'s one entry: the dense
    /// sum's value, since the other terms are zeros (only a zero's sign may differ, and
    /// `sigma'` is even at 0). A non-finite `h` makes the zero terms NaN, so then, as for a
    /// dense `B`, the full product is formed.
    ///
    /// `h` is tested by its sum, one add per input (two partial sums, of the even and the
    /// odd inputs, so a pair is one two-wide add): a NaN or an infinity in `h` makes the
    /// sum NaN or infinite (IEEE sums never turn back to finite). A finite `h` whose sum
    /// overflows takes the full product too, which gives the selection's values.
    #[inline]
    pub fn apply(&self, h: &Input<T>) -> Vec6<T> {
        let pairs = h.as_slice().chunks_exact(2);
        let [even, odd] = pairs.fold([T::zero(); 2], |[e, o], p| match p {
            [x, y] => [e + *x, o + *y],
            _ => [e, o],
        });
        let sum = even + odd;
        match &self.selection {
            Some(selection) if sum.is_finite() => {
                let mut hbar = Vec6::zeros();
                for (o, &(j, b)) in hbar.as_mut_slice().iter_mut().zip(selection) {
                    *o = h.as_slice().get(j).map_or(T::zero(), |&hj| b * hj);
                }
                hbar
            }
            _ => self.matrix * h,
        }
    }

    /// In another scalar.
    pub fn cast<U: Real>(&self) -> Design<U> {
        Design::new(self.matrix.map(|x| U::of(x.to_f64())))
    }
}

#[cfg(test)]
mod tests {
    use super::super::default_design_matrix;
    use super::*;

    /// A selecting `B` gives the dense product's values, and a non-finite input the
    /// dense product's NaNs.
    #[test]
    fn selection_is_the_dense_product() {
        let b = default_design_matrix();
        let mut scaled = DesignMatrix::zeros();
        scaled[(0, 13)] = 2.5;
        scaled[(4, 23)] = -0.3;
        let mut dense = b;
        dense[(2, 5)] = 0.1;
        let h = Input::from_fn(|i, _| libm::sin(i as f64 + 0.3) * 1e-2);
        for (m, selects) in [(b, true), (scaled, true), (dense, false)] {
            let d = Design::new(m);
            assert_eq!(d.selects(), selects);
            assert_eq!(d.apply(&h), m * h);
            // Non-finite inputs (one infinity, opposite ones, a NaN) give the dense NaNs;
            // a finite h whose sum overflows gives the dense values.
            let mut overflow = h;
            (overflow[0], overflow[20]) = (f64::MAX, f64::MAX);
            let bad = |i: usize, x: f64| {
                let mut b = h;
                b[i] = x;
                b
            };
            let mut opposite = bad(3, f64::INFINITY);
            opposite[9] = f64::NEG_INFINITY;
            for input in [bad(17, f64::INFINITY), bad(2, f64::NAN), opposite, overflow] {
                let (got, want) = (d.apply(&input), m * input);
                for (g, w) in got.iter().zip(want.iter()) {
                    assert!(g == w || (g.is_nan() && w.is_nan()), "{got} vs {want}");
                }
            }
        }
    }
}
