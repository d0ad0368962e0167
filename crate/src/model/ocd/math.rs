//! Comparisons with a fixed result for every input, including signed zeros and NaN.
//!
//! `f64::min`, `max` and `clamp` may return either zero for (+0, −0), and the choice may
//! differ between targets. These helpers are the C++ `std::min`/`std::max` the upstream model
//! uses, written as plain comparisons, so the result (and the sign of a zero) is the same
//! natively and in wasm (spec §0 conventions, §8 item 12).

/// `std::max(a, b)`: `b` if `a < b`, else `a`.
#[inline(always)]
pub fn max(a: f64, b: f64) -> f64 {
    if a < b {
        b
    } else {
        a
    }
}

/// `std::min(a, b)`: `b` if `b < a`, else `a`.
#[inline(always)]
pub fn min(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
    }
}

/// clamp(v, lo, hi) = min(max(v, lo), hi) (spec §0).
#[inline(always)]
pub fn clamp(v: f64, lo: f64, hi: f64) -> f64 {
    min(max(v, lo), hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_signs_are_fixed() {
        assert!(max(0.0, -0.0).is_sign_positive());
        assert!(max(-0.0, 0.0).is_sign_negative());
        assert!(min(0.0, -0.0).is_sign_positive());
        assert_eq!(clamp(5.0, -1.0, 1.0), 1.0);
        assert_eq!(clamp(-5.0, -1.0, 1.0), -1.0);
        assert!(clamp(f64::NAN, -1.0, 1.0).is_nan());
    }
}
