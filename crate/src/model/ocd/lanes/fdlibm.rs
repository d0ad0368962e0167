//! atan, sin, cos and exp of four lanes at once, **bit-identical** to the `libm` crate's
//! (FreeBSD's fdlibm, as musl has it): the same reductions, constants and polynomials in
//! the same operation order, with the interval and quadrant choices made per lane by
//! selects instead of branches, so the four lanes vectorise. A lane outside the range the
//! select form covers (sin/cos of |x| ≥ 2²⁰·π/2, a reduction that cancels to fewer than
//! 85 bits, exp of |x| ≥ 708.39, NaN, ±∞) is handed to `libm` itself, so every lane is
//! exactly `libm`'s result (the tests compare them bit for bit over many inputs and every
//! interval edge).
//!
//! Plain IEEE add, subtract, multiply, divide and comparisons only: the same bits natively
//! and in wasm, as the `libm` calls they replace.

// fdlibm's constants, digit for digit as `libm` has them.
#![allow(clippy::excessive_precision, clippy::approx_constant)]

use super::{F4, M4};
use wide::u64x4;

const ATANHI: [f64; 4] = [
    4.63647609000806093515e-01,
    7.85398163397448278999e-01,
    9.82793723247329054082e-01,
    1.57079632679489655800e+00,
];
const ATANLO: [f64; 4] = [
    2.26987774529616870924e-17,
    3.06161699786838301793e-17,
    1.39033110312309984516e-17,
    6.12323399573676603587e-17,
];
const AT: [f64; 11] = [
    3.33333333333329318027e-01,
    -1.99999999998764832476e-01,
    1.42857142725034663711e-01,
    -1.11111104054623557880e-01,
    9.09088713343650656196e-02,
    -7.69187620504482999495e-02,
    6.66107313738753120669e-02,
    -5.83357013379057348645e-02,
    4.97687799461593236017e-02,
    -3.65315727442169155270e-02,
    1.62858201153657823623e-02,
];

/// Every lane `v`.
#[inline(always)]
const fn k(v: f64) -> F4 {
    F4::splat(v)
}

/// The f64 whose high 32 bits are `hi` and low bits 0: `|x| < bound(h)` ⟺ the high word
/// of |x| is below `h` (for non-NaN x), fdlibm's interval tests as comparisons.
const fn bound(hi: u64) -> f64 {
    f64::from_bits(hi << 32)
}

/// atan of each lane (`libm::atan`'s bits), branch-free: fdlibm's five intervals of |x|
/// ([0, 7/16), [7/16, 11/16), [11/16, 19/16), [19/16, 39/16), [39/16, ∞)) map it to
/// t = (m|x| − c)/(c|x| + m) = |x|, (2|x| − 1)/(|x| + 2), (|x| − 1)/(|x| + 1),
/// (|x| − 1.5)/(1.5|x| + 1), −1/|x| (each formed exactly as fdlibm forms it), then
/// atan|x| = hi − ((t·S(t²) − lo) − t) with hi = lo = 0 on the first interval (the same
/// bits as fdlibm's t − t·S there) and the sign of x.
#[inline(always)]
pub fn atan(x: F4) -> F4 {
    let a = x.abs();
    let i0 = a.ge(k(bound(0x3fdc_0000))); // 7/16
    let i1 = a.ge(k(bound(0x3fe6_0000))); // 11/16
    let i2 = a.ge(k(bound(0x3ff3_0000))); // 19/16
    let i3 = a.ge(k(bound(0x4003_8000))); // 39/16
                                          // |x| ≥ 2⁶⁶ gives atan(∞)hi either way; the cap keeps 0·|x| finite for |x| = ∞.
    let ac = a.min(k(bound(0x4410_0000)));
    // Each lane's interval as 0/1 and its constants: m and c are small sums of those (exact),
    // hi and lo one masked constant each (the intervals are disjoint).
    let one = |m: M4| m.keep(k(1.0));
    let (b0, b1, b2, b3) = (one(i0), one(i1), one(i2), one(i3));
    let m = 1.0 + (b0 - b1) - b3;
    let c = b0 + (b2 - b3) * 0.5;
    let (e0, e1, e2) = (i0 & !i1, i1 & !i2, i2 & !i3);
    let pick = |of: [f64; 4]| {
        e0.keep(k(of[0])) | e1.keep(k(of[1])) | e2.keep(k(of[2])) | i3.keep(k(of[3]))
    };
    let hi = pick(ATANHI);
    let lo = pick(ATANLO);
    let t = (m * ac - c) / (c * ac + m);
    let z = t * t;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    let r = hi - (t * (s1 + s2) - lo - t);
    r.copysign(x)
}

const S1: f64 = -1.66666666666666324348e-01;
const S2: f64 = 8.33333333332248946124e-03;
const S3: f64 = -1.98412698298579493134e-04;
const S4: f64 = 2.75573137070700676789e-06;
const S5: f64 = -2.50507602534068634195e-08;
const S6: f64 = 1.58969099521155010221e-10;
const C1: f64 = 4.16666666666666019037e-02;
const C2: f64 = -1.38888888888741095749e-03;
const C3: f64 = 2.48015872894767294178e-05;
const C4: f64 = -2.75573143513906633035e-07;
const C5: f64 = 2.08757232129817482790e-09;
const C6: f64 = -1.13596475577881948265e-11;
const TO_INT: f64 = 1.5 / f64::EPSILON;
const INV_PIO2: f64 = 6.36619772367581382433e-01;
const PIO2_1: f64 = 1.57079632673412561417e+00;
const PIO2_1T: f64 = 6.07710050650619224932e-11;

/// The lanes reduced by π/2 as fdlibm's `rem_pio2` does in one round: x = n·π/2 + y₀ + y₁.
struct Reduced {
    y0: F4,
    y1: F4,
    /// n odd.
    odd: M4,
    /// n mod 4 ≥ 2.
    upper: M4,
    /// |x| ≤ π/4 (fdlibm's high-word test): no reduction, and sin uses its y = 0 kernel.
    small: M4,
    /// Lanes `libm` must do: |x| beyond the one-round range, NaN, ±∞, or a reduction that
    /// cancelled (fdlibm then takes a second round).
    fallback: M4,
}

/// fdlibm's `rem_pio2` without its second and third rounds (those lanes are `fallback`):
/// n is 0 for |x| ≤ π/4, ±1…±4 by fdlibm's high-word tests up to 9π/4 (where it uses
/// fixed multiples), rint(x·2/π) beyond; then r = x − n·pio2_1, w = n·pio2_1t, y₀ = r − w,
/// y₁ = (r − y₀) − w, which is each of fdlibm's first-round forms.
#[inline(always)]
fn reduce(x: F4) -> Reduced {
    let a = x.abs();
    let small = a.lt(k(bound(0x3fe9_21fc)));
    let fixed = F4::select(a.lt(k(bound(0x4015_fdbd))), k(3.0), k(4.0));
    let fixed = F4::select(a.lt(k(bound(0x400f_6a7b))), k(2.0), fixed);
    let fixed = F4::select(a.lt(k(bound(0x4002_d97d))), k(1.0), fixed);
    let rint = x * INV_PIO2 + TO_INT - TO_INT;
    let f_n = F4::select(a.lt(k(bound(0x401c_463c))), fixed.copysign(x), rint);
    let f_n = F4::select(small, k(0.0), f_n);
    let r = x - f_n * PIO2_1;
    let w = f_n * PIO2_1T;
    let y0 = r - w;
    let y1 = (r - y0) - w;
    // fdlibm's `ex − ey > 16`: |y₀| < 2^(exponent of x − 16).
    let exponent = F4::from_bits(a.to_bits() & u64x4::splat(0x7ff0_0000_0000_0000));
    let cancelled = y0.abs().lt(exponent * (1.0 / 65536.0));
    let in_range = a.lt(k(bound(0x4139_21fb)));
    // n mod 4 in the low bits of n + 1.5·2⁵² (n an integer).
    let n = (f_n + TO_INT).to_bits();
    let bit = |b: u64| F4::from_bits(n & u64x4::splat(b)).eq(k(0.0));
    Reduced {
        y0,
        y1,
        odd: !bit(1),
        upper: !bit(2),
        small,
        fallback: !in_range | (cancelled & !small),
    }
}

/// fdlibm's `__sin(x, y, 1)` and `__sin(x, 0, 0)` (the latter for |x| ≤ π/4 unreduced, y = 0,
/// and x itself below 2⁻²⁶ as `sin` has it), sharing their polynomial.
#[inline(always)]
fn k_sin(x: F4, y: F4) -> (F4, F4) {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    let reduced = x - ((z * (0.5 * y - v * r) - y) - v * S1);
    let unreduced = F4::select(x.abs().lt(k(bound(0x3e50_0000))), x, x + v * (S1 + z * r));
    (reduced, unreduced)
}

/// fdlibm's `__cos(x, y)` (for |x| ≤ π/4 unreduced it is `cos` itself, y = 0).
#[inline(always)]
fn k_cos(x: F4, y: F4) -> F4 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// The lanes of `fallback` computed by `f` (`libm`) instead: rare, so a branch.
#[inline(always)]
fn patch(out: F4, x: F4, fallback: M4, f: fn(f64) -> f64) -> F4 {
    if !fallback.any() {
        return out;
    }
    let (mut o, x, m) = (out.to_array(), x.to_array(), fallback.to_array());
    for i in 0..4 {
        if m[i] {
            o[i] = f(x[i]);
        }
    }
    F4::new(o)
}

/// sin of each lane (`libm::sin`'s bits): quadrants 0…3 give sin y, cos y, −sin y, −cos y.
#[inline(always)]
pub fn sin(x: F4) -> F4 {
    let q = reduce(x);
    // On the small lanes y₀ = x and y₁ = 0.
    let (s, s0) = k_sin(q.y0, q.y1);
    let v = F4::select(q.odd, k_cos(q.y0, q.y1), s);
    let v = F4::select(q.upper, -v, v);
    let v = F4::select(q.small, s0, v);
    patch(v, x, q.fallback, ::libm::sin)
}

/// cos of each lane (`libm::cos`'s bits): quadrants 0…3 give cos y, −sin y, −cos y, sin y.
#[inline(always)]
pub fn cos(x: F4) -> F4 {
    let q = reduce(x);
    let v = F4::select(q.odd, k_sin(q.y0, q.y1).0, k_cos(q.y0, q.y1));
    // Negative in quadrants 1 and 2: odd xor upper.
    let negative = (q.odd & !q.upper) | (!q.odd & q.upper);
    let v = F4::select(negative, -v, v);
    patch(v, x, q.fallback, ::libm::cos)
}

const LN2HI: f64 = 6.93147180369123816490e-01;
const LN2LO: f64 = 1.90821492927058770002e-10;
const INVLN2: f64 = 1.44269504088896338700e+00;
const P1: f64 = 1.66666666666666019037e-01;
const P2: f64 = -2.77777777770155933842e-03;
const P3: f64 = 6.61375632143793436117e-05;
const P4: f64 = -1.65339022054652515390e-06;
const P5: f64 = 4.13813679705723846039e-08;

/// exp of each lane (`libm::exp`'s bits): fdlibm's k = 0 below ½ln2, ±1 below 1.5 ln2,
/// trunc(x/ln2 ± ½) beyond, its rational form, and 2^k as one exact multiply (k ≥ −1022
/// for |x| < 708.39, the lanes' range; beyond it `libm`).
#[inline(always)]
pub fn exp(x: F4) -> F4 {
    let a = x.abs();
    let fallback = !a.lt(k(bound(0x4086_232b)));
    // trunc(v) for |v| < 2⁵¹: rint(v), one towards zero where rint rounded away.
    let v = INVLN2 * x + k(0.5).copysign(x);
    let rint = v + TO_INT - TO_INT;
    let trunc = F4::select(v.abs().lt(rint.abs()), rint - k(1.0).copysign(v), rint);
    let kf = F4::select(a.lt(k(bound(0x3ff0_a2b2))), k(1.0).copysign(x), trunc);
    let kf = F4::select(a.lt(k(bound(0x3fd6_2e43))), k(0.0), kf);
    let hi = x - kf * LN2HI;
    let lo = kf * LN2LO;
    let xr = hi - lo;
    let xx = xr * xr;
    let c = xr - xx * (P1 + xx * (P2 + xx * (P3 + xx * (P4 + xx * P5))));
    let y = 1. + (xr * c / (2. - c) - lo + hi);
    // 2^k from the low mantissa bits of k + 1.5·2⁵² + 1023 (k an integer, |k| ≤ 1022).
    let scale = F4::from_bits((kf + (TO_INT + 1023.0)).to_bits() << 52);
    let out = F4::select(kf.eq(k(0.0)), y, y * scale);
    let out = F4::select(a.lt(k(bound(0x3e30_0001))), 1. + x, out);
    patch(out, x, fallback, ::libm::exp)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reproducible spread of inputs: every interval edge of the functions (and its
    /// neighbours by a few ulps), zeros, tiny and huge values, ±∞, NaN, and pseudo-random
    /// values over many magnitudes.
    fn inputs() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e-310,
            5e-324,
        ];
        let edges: [u64; 24] = [
            0x3fdc_0000,
            0x3fe6_0000,
            0x3ff3_0000,
            0x4003_8000,
            0x4410_0000,
            0x3e40_0000,
            0x3fe9_21fb,
            0x3fe9_21fc,
            0x4002_d97c,
            0x4002_d97d,
            0x400f_6a7a,
            0x400f_6a7b,
            0x4015_fdbc,
            0x4015_fdbd,
            0x401c_463b,
            0x401c_463c,
            0x4139_21fb,
            0x3e50_0000,
            0x4086_232b,
            0x3fd6_2e42,
            0x3fd6_2e43,
            0x3ff0_a2b2,
            0x3e30_0000,
            0x3e30_0001,
        ];
        for e in edges {
            for d in -3i64..=3 {
                let b = ((e << 32) as i64 + d) as u64;
                v.push(f64::from_bits(b));
                v.push(f64::from_bits(b | 0xffff_ffff));
            }
        }
        for k in 1..=12 {
            // Multiples of π/2 and their neighbours: the cancelling reductions.
            let m = f64::from(k) * std::f64::consts::FRAC_PI_2;
            for d in -2i64..=2 {
                v.push(f64::from_bits((m.to_bits() as i64 + d) as u64));
            }
        }
        let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
        for _ in 0..200_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let mantissa = (s >> 11) as f64 / (1u64 << 53) as f64;
            let exponent = ((s & 0xff) as i64 - 128) / 8; // 2^-16 … 2^15
            let scale = f64::from_bits(((1023 + exponent) as u64) << 52);
            v.push((mantissa * 2.0 - 1.0) * scale);
        }
        v.iter().flat_map(|&x| [x, -x]).collect()
    }

    fn same(name: &str, lanes: fn(F4) -> F4, scalar: fn(f64) -> f64) {
        let xs = inputs();
        for chunk in xs.chunks(4) {
            let mut x = [1.0; 4];
            x[..chunk.len()].copy_from_slice(chunk);
            let got = lanes(F4::new(x)).to_array();
            for i in 0..chunk.len() {
                let want = scalar(x[i]);
                assert!(
                    got[i].to_bits() == want.to_bits() || (got[i].is_nan() && want.is_nan()),
                    "{name}({:e} = {:#x}): {:e} against libm's {:e}",
                    x[i],
                    x[i].to_bits(),
                    got[i],
                    want
                );
            }
        }
    }

    #[test]
    fn atan_is_libms() {
        same("atan", atan, ::libm::atan);
    }

    #[test]
    fn sin_is_libms() {
        same("sin", sin, ::libm::sin);
    }

    #[test]
    fn cos_is_libms() {
        same("cos", cos, ::libm::cos);
    }

    #[test]
    fn exp_is_libms() {
        same("exp", exp, ::libm::exp);
        // exp's own range too: the random inputs reach only 2^15.
        let xs: Vec<f64> = (-7100..=7100).map(|i| f64::from(i) * 0.1 + 0.013).collect();
        for x in xs {
            let got = exp(F4::splat(x)).lane(0);
            assert_eq!(got.to_bits(), ::libm::exp(x).to_bits(), "exp({x})");
        }
    }
}
