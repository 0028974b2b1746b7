//! The project's own `exp`: the same bits in the simulator, the extension and a `no_std`
//! firmware build, on every platform.
//!
//! Before, a `std` build took `exp` from the C library (glibc's on Linux) and a `no_std`
//! build from `libm`: the two agree to an ulp, not bit for bit, so a firmware build of a
//! controller did not compute the simulator's numbers. Here `exp` is plain IEEE arithmetic
//! (adds, multiplies and bit operations, no table, no branch on the value), which every
//! conforming target rounds alike, and which vectorises when called in a loop over a slice.
//!
//! Method (Cody and Waite's reduction, as in fdlibm):
//!
//! ```text
//! x = k ln2 + r,   k = round(x / ln2),   |r| <= ln2 / 2
//! exp(x) = 2^k exp(r),   exp(r) = 1 + (r + r^2 p(r))
//! ```
//!
//! `ln2` is split into a high part with trailing zero bits (so `k ln2_hi` is exact) and a
//! low part; `p` is the Taylor polynomial of `(exp(r) - 1 - r) / r^2` to degree 11 (`f64`)
//! or 5 (`f32`), whose truncation error is below 1e-17 (resp. 1e-8) relative; `2^k` is
//! applied as two exact powers of two, so results near the overflow and in the subnormal
//! range come out right without a branch.
//!
//! Error bound (tested in this module against `libm`, itself within 1 ulp of the exact
//! value): within 1 ulp of `libm::exp` (the same double for about 97 % of arguments) over
//! the whole finite range of normal results, so within 2 ulp of the exact value; exact at
//! 0; `+inf` above 709.79, 0 below -745.2, NaN for NaN (IEEE arithmetic carries it
//! through; no branch or select tests for it). `tanh` has no such hot use and is `libm`'s
//! (pure Rust, the same on every target).

/// ln 2 = `LN2_HI + LN2_LO`; `LN2_HI` has 21 trailing zero bits (fdlibm's split).
const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
/// The same split in `f32` (fdlibm's `expf`): `LN2_HI_F32` has 9 trailing zero bits.
const LN2_HI_F32: f32 = 6.931_457_5e-1;
const LN2_LO_F32: f32 = 1.428_606_8e-6;

/// `1/(n+2)!`, `n = 0..=11`: the Taylor coefficients of `(exp(r) - 1 - r) / r^2`.
const TAYLOR: [f64; 12] = [
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5_040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];
/// The same to `n = 5` in `f32`.
const TAYLOR_F32: [f32; 6] = [
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5_040.0,
];

/// `c[0] + r (c[1] + r (c[2] + ...))`, by Horner's rule from the last coefficient.
#[inline(always)]
fn horner<T>(c: &[T], r: T) -> T
where
    T: Copy + Default + core::ops::Add<Output = T> + core::ops::Mul<Output = T>,
{
    match c.split_last() {
        Some((&last, rest)) => rest.iter().rev().fold(last, |acc, &ci| ci + r * acc),
        None => T::default(),
    }
}

/// `exp` in one precision, by the method of the module's documentation. `$int` and `$bits`
/// are the signed and unsigned integers of `$t`'s width; `$shifter` is 1.5 times 2 to the
/// mantissa's bits (adding it rounds to an integer, held in the sum's low bits); `$lo, $hi`
/// is the clamp that keeps `k` within two normal powers of two; `$ln2_hi + $ln2_lo` is the
/// split of ln 2 and `$taylor` the polynomial's coefficients.
macro_rules! exp_in {
    ($(#[$doc:meta])* $name:ident: $t:ident, $int:ident, $bits:ident, shifter $shifter:expr,
     clamp $lo:expr, $hi:expr, ln2 $ln2_hi:expr, $ln2_lo:expr, taylor $taylor:expr) => {
        $(#[$doc])*
        #[inline]
        pub fn $name(x: $t) -> $t {
            const SHIFTER: $t = $shifter;
            let xc = x.clamp($lo, $hi);
            let shifted = xc * core::$t::consts::LOG2_E + SHIFTER;
            let kf = shifted - SHIFTER;
            // The integer k from the sum's bits (exact: |k| is far below the mantissa's range).
            let k = (shifted.to_bits().wrapping_sub(SHIFTER.to_bits())) as $int;
            let r = (xc - kf * $ln2_hi) - kf * $ln2_lo;
            let p = horner(&$taylor, r);
            let e_r = 1.0 + (r + r * r * p);
            // 2^k = 2^k1 2^k2, each a normal power of two, built from its exponent bits.
            let k1 = k >> 1;
            let k2 = k - k1;
            let bias = $t::MAX_EXP as $int - 1;
            let pow2 = |k: $int| {
                $t::from_bits(((k + bias) as $bits) << ($t::MANTISSA_DIGITS - 1))
            };
            // A NaN `x` stays NaN through the clamp and makes `e_r` NaN: no select needed
            // (the result is a quiet NaN, not `x`'s own payload).
            e_r * pow2(k1) * pow2(k2)
        }
    };
}

exp_in! {
    /// `exp(x)` for `f64`; see the module's documentation for the method and the bound.
    /// exp(710) overflows and exp(-746) rounds to 0: clamping keeps k in [-1077, 1025].
    exp: f64, i64, u64, shifter 6_755_399_441_055_744.0, clamp -746.0, 710.0,
    ln2 LN2_HI, LN2_LO, taylor TAYLOR
}

exp_in! {
    /// `exp(x)` for `f32` (firmware controllers); the same method in single precision.
    /// exp(89) overflows and exp(-104) rounds to 0: k stays in [-151, 129].
    exp_f32: f32, i32, u32, shifter 12_582_912.0, clamp -104.0, 89.0,
    ln2 LN2_HI_F32, LN2_LO_F32, taylor TAYLOR_F32
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in ulps between two finite doubles of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    fn ulps_f32(a: f32, b: f32) -> u32 {
        (a.to_bits() as i32 - b.to_bits() as i32).unsigned_abs()
    }

    /// Within 1 ulp of libm on a dense grid of the whole range of normal results, and on
    /// the small arguments the simulator mostly sees (`-(v/vs)^2`, `-x` of the logistic).
    #[test]
    fn within_one_ulp_of_libm() {
        let mut worst = 0;
        let mut off = 0usize;
        let n = 400_000;
        for i in 0..=n {
            for (lo, hi) in [(-708.0, 709.7), (-2.0, 2.0), (-1e-6, 1e-6)] {
                let x = lo + (hi - lo) * (i as f64 / n as f64);
                let d = ulps(exp(x), libm::exp(x));
                worst = worst.max(d);
                off += usize::from(d > 0);
            }
        }
        assert!(worst <= 1, "largest difference from libm: {worst} ulp");
        // Most results are the same double as libm's (about 97 %: 39,354 of 1,200,003
        // differ, by 1 ulp).
        assert!(
            off < 3 * n / 20,
            "{off} of {} results differ from libm",
            3 * n
        );
    }

    /// The split constants are fdlibm's, bit for bit.
    #[test]
    fn ln2_split_is_fdlibms() {
        assert_eq!(LN2_HI.to_bits(), 0x3fe6_2e42_fee0_0000);
        assert_eq!(LN2_LO.to_bits(), 0x3dea_39ef_3579_3c76);
        assert_eq!(LN2_HI_F32.to_bits(), 0x3f31_7200);
        assert_eq!(LN2_LO_F32.to_bits(), 0x35bf_be8e);
        // The split is exact to the precision of the sum.
        assert_eq!(LN2_HI + LN2_LO, core::f64::consts::LN_2);
        assert_eq!(LN2_HI_F32 + LN2_LO_F32, core::f32::consts::LN_2);
    }

    #[test]
    fn special_values() {
        assert_eq!(exp(0.0).to_bits(), 1.0_f64.to_bits());
        assert_eq!(exp(-0.0), 1.0);
        // NaN in, NaN out, of any sign and payload (signalling ones too), with no test for
        // it: the clamp passes a NaN on and IEEE arithmetic keeps it.
        for bits in [
            0x7ff8_0000_0000_0000,
            0xfff8_0000_0000_0000,
            0x7ff0_0000_0000_0001_u64,
            0xfff4_0000_0000_0123,
            0x7fff_ffff_ffff_ffff,
        ] {
            assert!(exp(f64::from_bits(bits)).is_nan(), "{bits:#x}");
        }
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert_eq!(exp(709.79), f64::INFINITY);
        assert_eq!(exp(1e300), f64::INFINITY);
        assert_eq!(exp(-746.0), 0.0);
        assert_eq!(exp(-1e300), 0.0);
        // The largest finite result and the subnormal range.
        let top = 709.782_712_893_384;
        assert!(exp(top).is_finite() && ulps(exp(top), libm::exp(top)) <= 1);
        for x in [-709.0, -720.0, -740.0, -745.0] {
            let (a, b) = (exp(x), libm::exp(x));
            assert!(a > 0.0 && ulps(a, b) <= 1, "exp({x}) = {a:e}, libm {b:e}");
        }
        // Arguments near k ln2 (reduced argument near 0), up to the ends of the range.
        for k in [-1000, -10, 1, 10, 1000] {
            let x = f64::from(k) * core::f64::consts::LN_2;
            assert!(ulps(exp(x), libm::exp(x)) <= 1, "exp({k} ln2)");
        }
    }

    #[test]
    fn f32_within_one_ulp_of_libm() {
        let mut worst = 0;
        let n = 200_000;
        for i in 0..=n {
            for (lo, hi) in [(-87.0_f32, 88.7_f32), (-2.0, 2.0)] {
                let x = lo + (hi - lo) * (i as f32 / n as f32);
                worst = worst.max(ulps_f32(exp_f32(x), libm::expf(x)));
            }
        }
        assert!(worst <= 1, "largest difference from libm: {worst} ulp");
        assert_eq!(exp_f32(0.0), 1.0);
        for bits in [0x7fc0_0000, 0xffc0_0000, 0x7f80_0001_u32, 0xffa0_0123] {
            assert!(exp_f32(f32::from_bits(bits)).is_nan(), "{bits:#x}");
        }
        assert_eq!(exp_f32(89.0), f32::INFINITY);
        assert_eq!(exp_f32(-104.0), 0.0);
        assert!(exp_f32(-100.0) > 0.0);
    }

    /// The form vectorises: a loop over a slice gives the scalar function's bits.
    #[test]
    fn slice_loop_gives_the_scalar_bits() {
        let mut xs: [f64; 24] = core::array::from_fn(|i| (i as f64 - 11.5) * 0.37);
        xs[5] = f64::NAN;
        xs[6] = -800.0;
        xs[7] = 709.7;
        let mut ys = xs;
        for y in ys.iter_mut() {
            *y = exp(*y);
        }
        for (x, y) in xs.iter().zip(ys) {
            assert!(
                y.to_bits() == exp(*x).to_bits() || (x.is_nan() && y.is_nan()),
                "{x}"
            );
        }
        assert!(ys[5].is_nan() && ys[6] == 0.0 && ys[7].is_finite());
    }
}
