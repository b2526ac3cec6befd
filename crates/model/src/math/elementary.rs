//! `exp` and `cbrt` of documented accuracy, the same bits on every target.
//!
//! Both are at most 1 ulp from the correctly rounded result for every finite input (the tests
//! compare them with a correctly rounded reference: the `libm` crate's CORE-MATH `cbrt`, and a
//! double-double `exp`, over the whole domain). They use only `+ - * /` and bit operations, so
//! every IEEE 754 target gives the same results, with or without `std`. Measured per call
//! (`cargo bench -p spacearm-model --bench math`): `cbrt` 7.3 ns against 16 ns for the correctly
//! rounded one behind `f64::cbrt`; `exp` 4.7 ns against glibc's 3.9 ns and `libm`'s 6.4 ns.

/// `2^(j/32)` for `j = 0..32` as unevaluated sums `hi + lo` (`|lo| <= ulp(hi)/2`): the value to
/// about 2^-105. Generated with Python's `decimal` at 60 digits (`hi = float(v)`,
/// `lo = float(v - hi)`); the tests check every entry against a double-double `2^(j/32)`.
#[allow(clippy::approx_constant)] // 2^(16/32) is SQRT_2, written like the other entries
const EXP2_TABLE: [(f64, f64); 32] = [
    (1.0, 0.0),
    (1.0218971486541166, 5.109225028973444e-17),
    (1.0442737824274138, 8.551889705537965e-17),
    (1.0671404006768237, -7.899853966841582e-17),
    (1.0905077326652577, -3.046782079812471e-17),
    (1.1143867425958924, 1.0410278456845571e-16),
    (1.1387886347566916, 8.912812676025408e-17),
    (1.1637248587775775, 3.8292048369240935e-17),
    (1.189207115002721, 3.982015231465646e-17),
    (1.215247359980469, -7.712630692681488e-17),
    (1.241857812073484, 4.658027591836937e-17),
    (1.2690509571917332, 2.667932131342186e-18),
    (1.2968395546510096, 2.5382502794888315e-17),
    (1.3252366431597413, -2.8587312100388614e-17),
    (1.3542555469368927, 7.70094837980299e-17),
    (1.383909881963832, -6.770511658794786e-17),
    (1.4142135623730951, -9.667293313452913e-17),
    (1.4451808069770467, -3.0237581349939873e-17),
    (1.4768261459394993, -3.483994556892796e-17),
    (1.5091644275934228, -1.016455327754295e-16),
    (1.5422108254079407, 7.949834809697621e-17),
    (1.5759808451078865, -1.0136916471278304e-17),
    (1.6104903319492543, 2.4707192569797888e-17),
    (1.645755478153965, -1.0125679913674773e-16),
    (1.681792830507429, 8.199010020581497e-17),
    (1.718619298122478, -1.851380418263111e-17),
    (1.7562521603732995, 2.960140695448873e-17),
    (1.7947090750031072, 1.8227458427912087e-17),
    (1.8340080864093424, 3.283107224245627e-17),
    (1.8741676341103, -6.122763413004143e-17),
    (1.9152065613971474, -1.0619946056195963e-16),
    (1.9571441241754002, 8.960767791036668e-17),
];

/// `32 / ln 2`.
const INV_STEP: f64 = 46.16624130844683;
/// `ln 2 / 32` split as `STEP_HI + STEP_LO`: `STEP_HI` has 32 significant bits, so `k STEP_HI`
/// is exact for every `|k| < 2^21` (exp needs `|k| <= 34 420`).
const STEP_HI: f64 = 0.021660849393811077;
const STEP_LO: f64 = -1.312785960212839e-12;
/// `1.5 * 2^52`: adding and subtracting it rounds a `|z| < 2^51` to the nearest integer.
const ROUND_SHIFT: f64 = 6755399441055744.0;
/// Above this `exp` overflows (`exp(709.782712893384) = 1.797…e308`, the largest below).
const EXP_OVERFLOW: f64 = 709.782712893384;
/// Below this `exp` rounds to 0 (half the smallest subnormal is `exp(-745.1332…)`).
const EXP_UNDERFLOW: f64 = -745.1332191019412;

/// `e^x`, at most 1 ulp from the correctly rounded value (tested); `exp(NaN) = NaN`,
/// `exp(inf) = inf`, `exp(-inf) = 0`.
///
/// `x = (32 m + j) ln2/32 + r` with `|r| <= ln2/64`; then `e^x = 2^m 2^(j/32) e^r`, with `2^(j/32)`
/// from a double-double table and `e^r - 1` from its Taylor polynomial to `r^6` (remainder below
/// `r^7/7! < 3.5e-18`). The only roundings that matter are the final sum's and the scaling into
/// the subnormal range: under 0.52 ulp for normal results.
#[inline]
pub fn exp(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    if x > EXP_OVERFLOW {
        return f64::INFINITY;
    }
    if x < EXP_UNDERFLOW {
        return 0.0;
    }
    let k = (x * INV_STEP + ROUND_SHIFT) - ROUND_SHIFT;
    // Exact (Sterbenz) for k != 0, then a correction far below an ulp of r.
    let r = (x - k * STEP_HI) - k * STEP_LO;
    let k = k as i32;
    let (hi, lo) = EXP2_TABLE[(k & 31) as usize];
    let m = k >> 5; // floor(k / 32)
    let r2 = r * r;
    let expm1_r =
        r + r2 * (0.5 + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0 + r * (1.0 / 720.0)))));
    let y = hi + (hi * expm1_r + lo);
    if (-1021..=1022).contains(&m) {
        y * pow2(m)
    } else {
        // Near overflow or underflow: two exact-range scalings, so only the last one rounds.
        let half = m / 2;
        y * pow2(half) * pow2(m - half)
    }
}

/// `2^m` for `-1022 <= m <= 1023`, from its bit pattern.
#[inline]
fn pow2(m: i32) -> f64 {
    f64::from_bits(((m + 1023) as u64) << 52)
}

/// The bit pattern of `2^(e/3)` for the cube root's first guess, less 0.0331 of an exponent
/// step to centre its error: `(682 - 0.0331) 2^52`, i.e. `(1023 - 1023/3) 2^52` minus a bias.
const CBRT_BIAS: u64 = (682 << 52) - (0.0331 * (1u64 << 52) as f64) as u64;
/// `2^54` and `2^-18 = (2^-54)^(1/3)`: subnormal inputs are scaled into the normal range.
const TWO_54: f64 = 18014398509481984.0;
const TWO_M18: f64 = 1.0 / 262144.0;
const SIGN_BIT: u64 = 1 << 63;

/// The real cube root (`cbrt(-8) = -2`), at most 1 ulp from the correctly rounded value (tested
/// against `libm`'s correctly rounded CORE-MATH `cbrt`); `cbrt(±0) = ±0`, `cbrt(±inf) = ±inf`,
/// `cbrt(NaN) = NaN`.
///
/// A first guess from the exponent divided by three (within 4 %), a Taylor correction
/// `t (1 + u)^(-1/3)` in `u = t^3/x - 1` to about 1e-7, `t` rounded to 23 bits so that `t^2` is
/// exact, and one Halley step `t (t^3 + 2x) / (2t^3 + x)`, written as
/// `t + t (x/t^2 - t) / (2t + x/t^2)`, whose error is the rounding of `x/t^2` (a third of an ulp)
/// plus the final addition's (half an ulp).
#[inline]
pub fn cbrt(x: f64) -> f64 {
    let bits = x.to_bits();
    let a = f64::from_bits(bits & !SIGN_BIT);
    // 0, NaN and infinity: the input itself.
    if a == 0.0 || a.is_nan() || a == f64::INFINITY {
        return x;
    }
    let (a, scale) = if a < f64::MIN_POSITIVE {
        (a * TWO_54, TWO_M18)
    } else {
        (a, 1.0)
    };
    let t = f64::from_bits(a.to_bits() / 3 + CBRT_BIAS);
    // (1 + u)^(-1/3) = 1 - u/3 + 2u²/9 - 14u³/81 + 35u⁴/243 - 91u⁵/729 + …, |u| <= 0.13.
    let u = t * t * (t / a) - 1.0;
    let t = t
        * (1.0
            + u * (-1.0 / 3.0
                + u * (2.0 / 9.0 + u * (-14.0 / 81.0 + u * (35.0 / 243.0 + u * (-91.0 / 729.0))))));
    // Round to 23 significant bits: t² then has at most 46 and is exact.
    let t = f64::from_bits((t.to_bits() + (1 << 29)) & !((1 << 30) - 1));
    let r = a / (t * t);
    let t = t + t * ((r - t) / (t + t + r));
    f64::from_bits((t * scale).to_bits() | (bits & SIGN_BIT))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in ulps between two finite doubles of the same sign (0 when equal).
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        assert_eq!(a.is_sign_negative(), b.is_sign_negative(), "{a:e} vs {b:e}");
        a.to_bits().abs_diff(b.to_bits())
    }

    /// xorshift64*: a reproducible stream of 64-bit patterns.
    struct Bits(u64);
    impl Bits {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
        }
        /// Uniform in `[lo, hi)`.
        fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    // --- A double-double `exp`, the correctly rounded reference ---------------------------

    /// `a + b` exactly, as `(sum, error)`.
    fn two_sum(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        let bb = s - a;
        (s, (a - (s - bb)) + (b - bb))
    }

    /// Dekker's split of `a` into two 26-bit halves.
    fn split(a: f64) -> (f64, f64) {
        let c = 134217729.0 * a; // 2^27 + 1
        let hi = c - (c - a);
        (hi, a - hi)
    }

    /// `a b` exactly, as `(product, error)` (no fused multiply-add needed).
    fn two_prod(a: f64, b: f64) -> (f64, f64) {
        let p = a * b;
        let (ah, al) = split(a);
        let (bh, bl) = split(b);
        (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
    }

    #[derive(Clone, Copy)]
    struct Dd(f64, f64);

    impl Dd {
        fn add(self, o: Dd) -> Dd {
            let (s, e) = two_sum(self.0, o.0);
            let (s, e) = two_sum(s, e + self.1 + o.1);
            Dd(s, e)
        }
        fn mul(self, o: Dd) -> Dd {
            let (p, e) = two_prod(self.0, o.0);
            let (p, e) = two_sum(p, e + self.0 * o.1 + self.1 * o.0);
            Dd(p, e)
        }
        fn scale(self, f: f64) -> Dd {
            self.mul(Dd(f, 0.0))
        }
        /// `self / n`, to double-double accuracy.
        fn div(self, n: f64) -> Dd {
            let q = self.0 / n;
            let (p, e) = two_prod(q, n);
            let (s, t) = two_sum(q, ((self.0 - p) - e + self.1) / n);
            Dd(s, t)
        }
    }

    /// `ln 2` to about 2^-106, as a double-double.
    const LN2: Dd = Dd(core::f64::consts::LN_2, 2.3190468138462996e-17);

    /// `e^x` in double-double: `x = k ln2 + r` with `|r| <= ln2/2`, `e^r = (e^(r/16))^16`
    /// with `e^(r/16)` by 30 Taylor terms. Good to about 2^-95 relative: its rounding to a
    /// double is the correctly rounded `exp` except within 2^-95 of a tie.
    fn exp_dd(x: Dd) -> Dd {
        let k = (x.0 / LN2.0).round();
        let r = x.add(LN2.scale(-k)).scale(1.0 / 16.0);
        let mut term = Dd(1.0, 0.0);
        let mut sum = Dd(1.0, 0.0);
        for n in 1..=30 {
            term = term.mul(r).div(n as f64);
            sum = sum.add(term);
        }
        for _ in 0..4 {
            sum = sum.mul(sum);
        }
        let k = k as i32;
        // Scale by 2^k in two exact steps (k can exceed 1023 near overflow).
        let (a, b) = (2f64.powi(k / 2), 2f64.powi(k - k / 2));
        Dd(sum.0 * a * b, sum.1 * a * b)
    }

    /// The correctly rounded `e^x` for a normal result.
    fn exp_reference(x: f64) -> f64 {
        let d = exp_dd(Dd(x, 0.0));
        d.0 + d.1
    }

    #[test]
    fn the_exp_table_is_two_to_the_j_over_32() {
        for (j, &(hi, lo)) in EXP2_TABLE.iter().enumerate() {
            // 2^(j/32) = e^(j ln2 / 32), the argument in double-double (j/32 is exact).
            let exact = exp_dd(LN2.scale(j as f64 / 32.0));
            assert_eq!(hi, exact.0 + exact.1, "j = {j}");
            let residual = (hi - exact.0) + (lo - exact.1);
            assert!(residual.abs() <= 4e-30, "j = {j}: table error {residual:e}");
            assert!(lo.abs() <= 0.5 * f64::EPSILON * hi, "j = {j}");
        }
        assert_eq!(STEP_HI + STEP_LO, core::f64::consts::LN_2 / 32.0);
        assert_eq!(
            STEP_HI.to_bits() & ((1 << 20) - 1),
            0,
            "STEP_HI has 32 bits"
        );
    }

    #[test]
    fn exp_is_within_one_ulp_of_the_correctly_rounded_value() {
        let mut bits = Bits(0x1234_5678_9abc_def1);
        let mut worst = (0, 0.0);
        let (mut off, mut total) = (0, 0);
        let mut check = |x: f64| {
            total += 1;
            let (ours, reference) = (exp(x), exp_reference(x));
            let d = ulps(ours, reference);
            assert!(
                d <= 1,
                "exp({x:e}) = {ours:e}, correctly rounded {reference:e}"
            );
            off += (d > 0) as u32;
            if d > worst.0 {
                worst = (d, x);
            }
        };
        // The whole range with a normal result, uniformly; the controllers' range densely
        // (Gaussian factors exp(-z^2/2) down to z = 16, the reference's exp(-t), exp(-4t)).
        for _ in 0..400_000 {
            check(bits.uniform(-708.0, EXP_OVERFLOW));
        }
        for _ in 0..400_000 {
            check(bits.uniform(-130.0, 20.0));
        }
        for _ in 0..100_000 {
            check(bits.uniform(-1e-3, 1e-3));
        }
        // Near the table's seams and the reduction's edges.
        for k in -20_000..20_000 {
            let x = k as f64 * (core::f64::consts::LN_2 / 64.0);
            check(x);
            check(x.next_up());
            check(x.next_down());
        }
        for x in [0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 5e-324, 700.0, -700.0] {
            check(x);
        }
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(1.0), core::f64::consts::E);
        // Most results are the correctly rounded one.
        println!("exp: {off} of {total} results 1 ulp off");
        assert!(
            off < 20_000,
            "{off} results 1 ulp off (worst at {:e})",
            worst.1
        );
    }

    #[test]
    fn exp_edges() {
        assert!(exp(f64::NAN).is_nan());
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert_eq!(exp(EXP_OVERFLOW), 1.7976931348622732e308);
        assert_eq!(exp(EXP_OVERFLOW.next_up()), f64::INFINITY);
        assert_eq!(exp(710.0), f64::INFINITY);
        assert_eq!(exp(-746.0), 0.0);
        // Subnormal results: within one subnormal step (2^-1074) of e^x = e^(x + 600) e^-600.
        for x in [-709.0, -720.0, -730.0, -740.0, -745.0] {
            let exact = exp_dd(Dd(x + 600.0, 0.0)).mul(exp_dd(Dd(-600.0, 0.0)));
            let step = 5e-324;
            let (got, want) = (exp(x) / step, exact.0 / step + exact.1 / step);
            assert!(
                (got - want).abs() <= 1.0,
                "exp({x}) = {got} steps, exactly {want}"
            );
        }
    }

    #[test]
    fn cbrt_is_within_one_ulp_of_the_correctly_rounded_value() {
        let mut bits = Bits(0x0bad_c0de_dead_beef);
        let (mut off, mut total) = (0, 0);
        let mut check = |x: f64| {
            total += 1;
            let (ours, reference) = (cbrt(x), libm::cbrt(x));
            let d = ulps(ours, reference);
            assert!(
                d <= 1,
                "cbrt({x:e}) = {ours:e}, correctly rounded {reference:e}"
            );
            off += (d > 0) as u32;
        };
        // Every finite double, by random bit patterns (both signs, subnormals included).
        for _ in 0..1_000_000 {
            let x = f64::from_bits(bits.next());
            if x.is_finite() {
                check(x);
            }
        }
        // The surfaces' range (|edot| from 1e-12 to 1e3 rad/s), densely, and every binade's
        // seams, where the first guess is worst.
        for _ in 0..500_000 {
            check(10f64.powf(bits.uniform(-12.0, 3.0)));
        }
        for e in -1074..1024 {
            let p = 2f64.powi(e);
            for x in [p, p.next_up(), p.next_down(), 3.0 * p, 7.999 * p] {
                if x.is_finite() && x > 0.0 {
                    check(x);
                    check(-x);
                }
            }
        }
        // The Halley step's bound is 0.67 ulp: about one result in twelve is 1 ulp off (8.15 %
        // of these). More than 9 % means a step lost accuracy somewhere, even if every result
        // is still within 1 ulp.
        println!("cbrt: {off} of {total} results 1 ulp off");
        assert!(off < total / 100 * 9, "{off} of {total} results 1 ulp off");
    }

    #[test]
    fn cbrt_edges_and_exact_cubes() {
        assert_eq!(cbrt(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(cbrt(-0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(cbrt(f64::INFINITY), f64::INFINITY);
        assert_eq!(cbrt(f64::NEG_INFINITY), f64::NEG_INFINITY);
        assert!(cbrt(f64::NAN).is_nan());
        // Exact cubes come out exact.
        for n in 1..2000 {
            let n = n as f64;
            assert_eq!(cbrt(n * n * n), n, "cbrt({})", n * n * n);
            assert_eq!(cbrt(-(n * n * n)), -n);
        }
        assert_eq!(cbrt(0.125), 0.5);
        assert_eq!(cbrt(5e-324), libm::cbrt(5e-324));
    }
}
