//! sin and cos of four lanes on |x| ≤ π, the range of C·atan z for a magic-formula shape
//! factor |C| ≤ 2: no reduction by π/2 and no quadrants, one polynomial. Not `libm`'s bits
//! (within 2 ulp of them, see the test), and the same bits on every target (plain IEEE add
//! and multiply).

use super::F4;

/// (−1)ᵏ/(2k+1)! for k = 1…10, correctly rounded: sin's Taylor polynomial to x²¹, whose
/// remainder on |x| ≤ π/2 is below (π/2)²³/23! = 1.2e-18.
const S: [f64; 10] = [
    -0.16666666666666666,
    0.008333333333333333,
    -0.0001984126984126984,
    2.7557319223985893e-06,
    -2.505210838544172e-08,
    1.6059043836821613e-10,
    -7.647163731819816e-13,
    2.8114572543455206e-15,
    -8.22063524662433e-18,
    1.9572941063391263e-20,
];
/// π and π/2 as a double plus the double nearest the rest.
const PI_HI: f64 = std::f64::consts::PI;
const PI_LO: f64 = 1.2246467991473532e-16;
const PIO2_HI: f64 = std::f64::consts::FRAC_PI_2;
const PIO2_LO: f64 = 6.123233995736766e-17;

/// sin y for |y| ≤ π/2 (y itself below 2⁻²⁶, which keeps −0): y + y z p(z), z = y², with
/// p's even and odd powers of z as two Horner chains in z² (half the latency of one).
#[inline(always)]
fn kernel(y: F4) -> F4 {
    let z = y * y;
    let w = z * z;
    let even = S[0] + w * (S[2] + w * (S[4] + w * (S[6] + w * S[8])));
    let odd = S[1] + w * (S[3] + w * (S[5] + w * (S[7] + w * S[9])));
    let p = even + z * odd;
    F4::select(
        y.abs().lt(F4::splat(1.0 / 67_108_864.0)),
        y,
        y + (y * z) * p,
    )
}

/// sin x for |x| ≤ π: sin x = sin(π − x) beyond π/2, where π − |x| is exact (Sterbenz) and
/// the low part of π is added once.
#[inline(always)]
pub fn sin(x: F4) -> F4 {
    let a = x.abs();
    let folded = ((PI_HI - a) + PI_LO).copysign(x);
    kernel(F4::select(a.lt(F4::splat(PIO2_HI)), x, folded))
}

/// cos x = sin(π/2 − |x|) for |x| ≤ π (π/2 − |x| exact for |x| ≥ π/4, and where it is
/// not, sin is flat).
#[inline(always)]
pub fn cos(x: F4) -> F4 {
    kernel((PIO2_HI - x.abs()) + PIO2_LO)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Within 2 ulp of `libm` over [−π, π] (sin: relative to the value; cos near its zero at
    /// π/2, where the input's own rounding dominates, within 2 ulp of 1).
    #[test]
    fn close_to_libm() {
        let ulp = |v: f64| f64::from_bits(v.abs().to_bits() + 1) - v.abs();
        let n = 400_000;
        let mut worst = [0.0f64; 2];
        for i in 0..=n {
            let x = -PI_HI + 2.0 * PI_HI * f64::from(i) / f64::from(n);
            let x = F4::new([x, x * 0.5, x * 1e-3, -x]);
            let (s, c) = (sin(x), cos(x));
            for l in 0..4 {
                let xl = x.lane(l);
                let (ws, wc) = (libm::sin(xl), libm::cos(xl));
                let es = (s.lane(l) - ws).abs() / ulp(ws).max(f64::MIN_POSITIVE);
                let ec = (c.lane(l) - wc).abs() / ulp(wc).max(ulp(1.0) * 0.5);
                worst = [worst[0].max(es), worst[1].max(ec)];
            }
        }
        assert!(worst[0] <= 2.0 && worst[1] <= 2.0, "{worst:?} ulp");
        assert!(sin(F4::splat(-0.0)).lane(0).is_sign_negative());
        assert_eq!(cos(F4::splat(0.0)).lane(0), 1.0);
        assert_eq!(sin(F4::splat(PIO2_HI)).lane(0), 1.0);
    }
}
