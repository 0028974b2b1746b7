//! Dot products in nalgebra's order of summation, in a form that vectorises.
//!
//! `Matrix::dot` (and so `tr_mul` and `norm_squared`) sums the products of two vectors in
//! eight partial sums over the indices mod 8, joins them as
//! `((((0 + (a0 + a4)) + (a1 + a5)) + (a2 + a6)) + (a3 + a7))` and adds the tail (the
//! last `len mod 8` products) in order. [`dot`] does the same operations in the same
//! order, so it gives the same bits. For `f64` it keeps the eight partial sums as four
//! SIMD pairs of neighbours (`wide::f64x2`, SSE2 on x86-64, plain pairs elsewhere): each
//! chunk of eight is four two-wide loads, products and sums. The compiler did not find
//! that packing in nalgebra's eight scalars: there a dot of 24 compiled to scalar code of
//! about 70 instructions, and the continuous critic takes 36 such dots a step (`W^T phi`
//! at four stages, the stages' `phi_j . phi` and the weights' norm).
//!
//! No fused multiply-add is used anywhere: every product is rounded before it is added,
//! as in nalgebra, so the bits are the same on every target.

use crate::Real;

/// `a . b` in nalgebra's order (see the module): the same bits as `a.dot(b)` of nalgebra
/// vectors with these components (its general path: dynamic vectors, and fixed ones of 5
/// or more; it sums 2-4 fixed components in other ways). Over the common length if the
/// lengths differ. [`Real::dot`] picks the form that vectorises for `f64`.
#[inline(always)]
pub fn dot<T: Real>(a: &[T], b: &[T]) -> T {
    T::dot(a, b)
}

/// [`dot`] in scalars (any [`Real`]).
#[inline(always)]
pub fn dot_scalar<T: Real>(a: &[T], b: &[T]) -> T {
    let (eights, tail) = split(a, b);
    let mut acc = [T::zero(); 8];
    for (a8, b8) in eights {
        for (s, (&x, &y)) in acc.iter_mut().zip(a8.iter().zip(b8)) {
            *s += x * y;
        }
    }
    let [a0, a1, a2, a3, a4, a5, a6, a7] = acc;
    join(T::zero(), [a0, a1, a2, a3, a4, a5, a6, a7], tail)
}

/// [`dot`] of `f64` with the eight partial sums as four SIMD pairs of neighbours
/// (`wide::f64x2`, of the version nalgebra's `simba` already depends on): two-wide loads,
/// products and sums, IEEE in each lane.
#[inline(always)]
pub fn dot_f64(a: &[f64], b: &[f64]) -> f64 {
    use wide::f64x2;
    let (eights, tail) = split(a, b);
    let two = |p: &[f64]| f64x2::from(<[f64; 2]>::try_from(p).unwrap_or_default());
    // acc[m] holds nalgebra's partial sums 2m and 2m + 1.
    let mut acc = [f64x2::ZERO; 4];
    for (a8, b8) in eights {
        let pairs = a8.chunks_exact(2).zip(b8.chunks_exact(2));
        for (s, (a2, b2)) in acc.iter_mut().zip(pairs) {
            *s += two(a2) * two(b2);
        }
    }
    let [p0, p1, p2, p3] = acc.map(f64x2::to_array);
    let ([a0, a1], [a2, a3], [a4, a5], [a6, a7]) = (p0, p1, p2, p3);
    join(0.0, [a0, a1, a2, a3, a4, a5, a6, a7], tail)
}

/// Two vectors' chunks of eight, side by side.
type Eights<'a, T> =
    core::iter::Zip<core::slice::ChunksExact<'a, T>, core::slice::ChunksExact<'a, T>>;
/// Two vectors' last `len mod 8` components, side by side.
type Tail<'a, T> = core::iter::Zip<core::slice::Iter<'a, T>, core::slice::Iter<'a, T>>;

/// `a` and `b` over their common length: their chunks of eight and their tail.
#[inline(always)]
fn split<'a, T>(a: &'a [T], b: &'a [T]) -> (Eights<'a, T>, Tail<'a, T>) {
    let n = a.len().min(b.len());
    let (a, b) = (
        a.get(..n).unwrap_or_default(),
        b.get(..n).unwrap_or_default(),
    );
    let (a8, b8) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail = a8.remainder().iter().zip(b8.remainder());
    (a8.zip(b8), tail)
}

/// nalgebra's end of a dot: `res += a0 + a4; ...; res += a3 + a7`, then the tail.
#[inline(always)]
fn join<'a, T: Real>(
    mut res: T,
    [a0, a1, a2, a3, a4, a5, a6, a7]: [T; 8],
    tail: impl Iterator<Item = (&'a T, &'a T)>,
) -> T {
    res += a0 + a4;
    res += a1 + a5;
    res += a2 + a6;
    res += a3 + a7;
    for (&x, &y) in tail {
        res += x * y;
    }
    res
}

/// `sum_j (c_j . c_j)` over the columns `c_j` of a column-major matrix with `rows` rows:
/// the same bits as nalgebra's `norm_squared` of that matrix.
#[inline(always)]
pub fn norm_squared<T: Real>(columns: &[T], rows: usize) -> T {
    columns
        .chunks_exact(rows.max(1))
        .fold(T::zero(), |res, c| res + dot(c, c))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};
    use proptest::prelude::*;

    fn values(n: usize) -> impl Strategy<Value = Vec<f64>> {
        proptest::collection::vec(
            prop_oneof![-1e3..1e3f64, -1e-3..1e-3f64, Just(0.0), Just(-0.0)],
            n,
        )
    }

    proptest! {
        /// The same bits as nalgebra's `dot`, at every length from 0 to 40 (whole chunks
        /// of 8, a tail, both, neither), with signed zeros and mixed magnitudes: the SIMD
        /// form of `f64`, the scalar one, and `f32`'s.
        #[test]
        fn dot_is_nalgebras_to_the_bit((a, b) in (0usize..40).prop_flat_map(|n| (values(n), values(n)))) {
            let want = DVector::from_vec(a.clone()).dot(&DVector::from_vec(b.clone()));
            prop_assert_eq!(dot(&a, &b).to_bits(), want.to_bits());
            prop_assert_eq!(dot_scalar(&a, &b).to_bits(), want.to_bits());
            let (a32, b32): (Vec<f32>, Vec<f32>) =
                (a.iter().map(|&x| x as f32).collect(), b.iter().map(|&x| x as f32).collect());
            let want32 = DVector::from_vec(a32.clone()).dot(&DVector::from_vec(b32.clone()));
            prop_assert_eq!(dot(&a32, &b32).to_bits(), want32.to_bits());
        }

        /// The same bits as nalgebra's `norm_squared` of a matrix of 1 to 30 rows.
        #[test]
        fn norm_squared_is_nalgebras_to_the_bit(
            (rows, m) in (1usize..30, 1usize..8).prop_flat_map(|(r, c)| (Just(r), values(r * c)))
        ) {
            let want = DMatrix::from_column_slice(rows, m.len() / rows, &m).norm_squared();
            prop_assert_eq!(norm_squared(&m, rows).to_bits(), want.to_bits());
        }
    }

    /// A common length is taken when the lengths differ.
    #[test]
    fn unequal_lengths_take_the_common_one() {
        let a = [1.0, 2.0, 3.0];
        assert_eq!(dot(&a, &[1.0, 1.0]), 3.0);
        assert_eq!(dot(&a, &[]), 0.0);
    }
}
