//! One value per wheel (FL, FR, RL, RR) as one value: [`F4`], four `f64` lanes with the
//! arithmetic of `f64` applied lane by lane, so the four tires are written once, as the
//! scalar formula, and evaluated as a group.
//!
//! [`F4`] is `wide::f64x4`: two SSE2 registers natively, two `simd128` registers in the
//! page's wasm build, four scalars where neither is enabled. Every operation is the plain
//! IEEE operation on each lane (add, subtract, multiply, divide, square root, comparisons,
//! bit operations; no fused multiply-add, no reassociation, no `min`/`max` whose NaN or
//! signed-zero rules differ between targets), so a lane's result is the bits of the scalar
//! code on that lane on every target. Branches that would differ between lanes are selects.
//! [`fdlibm`] holds the transcendental functions over four lanes, bit-identical to the
//! `libm` crate's; [`bounded`] a cheaper sin and cos for |x| ≤ π.

pub mod bounded;
pub mod fdlibm;

use std::ops::{Add, BitAnd, Div, Mul, Neg, Not, Sub};
use wide::{f64x4, u64x4};

/// Four `f64` lanes, one per wheel in the order FL, FR, RL, RR.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct F4(f64x4);

/// A lane-wise condition (each lane all ones or all zeros).
#[derive(Clone, Copy, Debug)]
pub struct M4(f64x4);

impl F4 {
    /// The lanes `v`.
    #[inline(always)]
    pub fn new(v: [f64; 4]) -> Self {
        Self(f64x4::from(v))
    }

    /// Every lane `v`.
    #[inline(always)]
    pub const fn splat(v: f64) -> Self {
        Self(f64x4::splat(v))
    }

    /// The four lanes.
    #[inline(always)]
    pub fn to_array(self) -> [f64; 4] {
        self.0.to_array()
    }

    /// Lane `i`.
    #[inline(always)]
    pub fn lane(self, i: usize) -> f64 {
        self.0.as_array()[i]
    }

    /// `f` on every lane, one lane after the other (for what has no lane form).
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let a = self.to_array();
        Self::new([f(a[0]), f(a[1]), f(a[2]), f(a[3])])
    }

    /// The bits of each lane.
    #[inline(always)]
    pub fn to_bits(self) -> u64x4 {
        self.0.to_bits()
    }

    /// Lanes from their bits.
    #[inline(always)]
    pub fn from_bits(b: u64x4) -> Self {
        Self(f64x4::from_bits(b))
    }

    /// |x| (the sign bit cleared).
    #[inline(always)]
    pub fn abs(self) -> Self {
        Self::from_bits(self.to_bits() & u64x4::splat(!SIGN))
    }

    /// The magnitude of `self` with the sign of `sign`.
    #[inline(always)]
    pub fn copysign(self, sign: Self) -> Self {
        Self::from_bits(
            (self.to_bits() & u64x4::splat(!SIGN)) | (sign.to_bits() & u64x4::splat(SIGN)),
        )
    }

    /// √x (correctly rounded on every target).
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        Self(self.0.sqrt())
    }

    /// sgn(x) = copysign(1, x): +1 for +0, −1 for −0 (spec §5.4, §8 item 12).
    #[inline(always)]
    pub fn sgn(self) -> Self {
        Self::splat(1.0).copysign(self)
    }

    /// `a` where `m`, else `b`.
    #[inline(always)]
    pub fn select(m: M4, a: Self, b: Self) -> Self {
        Self(m.0.select(a.0, b.0))
    }

    /// x < o.
    #[inline(always)]
    pub fn lt(self, o: Self) -> M4 {
        M4(self.0.simd_lt(o.0))
    }

    /// x ≤ o.
    #[inline(always)]
    pub fn le(self, o: Self) -> M4 {
        M4(self.0.simd_le(o.0))
    }

    /// x ≥ o.
    #[inline(always)]
    pub fn ge(self, o: Self) -> M4 {
        M4(self.0.simd_ge(o.0))
    }

    /// x == o.
    #[inline(always)]
    pub fn eq(self, o: Self) -> M4 {
        M4(self.0.simd_eq(o.0))
    }

    /// C++ `std::max(x, o)`: `o` if x < o, else x (`math::max`, lane-wise).
    #[inline(always)]
    pub fn max(self, o: Self) -> Self {
        Self::select(self.lt(o), o, self)
    }

    /// C++ `std::min(x, o)`: `o` if o < x, else x (`math::min`, lane-wise).
    #[inline(always)]
    pub fn min(self, o: Self) -> Self {
        Self::select(o.lt(self), o, self)
    }

    /// min(max(x, lo), hi) (`math::clamp`, lane-wise).
    #[inline(always)]
    pub fn clamp(self, lo: f64, hi: f64) -> Self {
        self.max(Self::splat(lo)).min(Self::splat(hi))
    }

    /// The sum of the four lanes, left to right.
    #[inline(always)]
    pub fn sum(self) -> f64 {
        let a = self.to_array();
        a[0] + a[1] + a[2] + a[3]
    }
}

/// The sign bit of an f64.
const SIGN: u64 = 1 << 63;

impl M4 {
    /// The lanes `m`.
    pub fn new(m: [bool; 4]) -> Self {
        let all = f64::from_bits(u64::MAX);
        Self(f64x4::from(m.map(|b| if b { all } else { 0.0 })))
    }

    /// Whether any lane holds.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.any()
    }

    /// Whether every lane holds.
    #[inline(always)]
    pub fn all(self) -> bool {
        self.0.all()
    }

    /// The lanes as booleans.
    #[inline(always)]
    pub fn to_array(self) -> [bool; 4] {
        let a = self.0.to_bits().to_array();
        [a[0] != 0, a[1] != 0, a[2] != 0, a[3] != 0]
    }
}

impl M4 {
    /// `v` on the lanes that hold, +0 on the others.
    #[inline(always)]
    pub fn keep(self, v: F4) -> F4 {
        F4(self.0 & v.0)
    }
}

/// Bitwise or: merges values kept on disjoint lanes ([`M4::keep`]).
impl std::ops::BitOr for F4 {
    type Output = F4;
    #[inline(always)]
    fn bitor(self, o: F4) -> F4 {
        F4(self.0 | o.0)
    }
}

impl PartialEq for M4 {
    fn eq(&self, o: &M4) -> bool {
        self.to_array() == o.to_array()
    }
}

impl BitAnd for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitand(self, o: M4) -> M4 {
        M4(self.0 & o.0)
    }
}

impl std::ops::BitOr for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitor(self, o: M4) -> M4 {
        M4(self.0 | o.0)
    }
}

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        M4(!self.0)
    }
}

impl From<[f64; 4]> for F4 {
    #[inline(always)]
    fn from(v: [f64; 4]) -> Self {
        Self::new(v)
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident) => {
        impl $trait for F4 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, o: F4) -> F4 {
                F4($trait::$method(self.0, o.0))
            }
        }
        impl $trait<f64> for F4 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, o: f64) -> F4 {
                F4($trait::$method(self.0, f64x4::splat(o)))
            }
        }
        impl $trait<F4> for f64 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, o: F4) -> F4 {
                F4($trait::$method(f64x4::splat(self), o.0))
            }
        }
    };
}

lane_op!(Add, add);
lane_op!(Sub, sub);
lane_op!(Mul, mul);
lane_op!(Div, div);

impl Neg for F4 {
    type Output = F4;
    /// The sign bit flipped (as scalar negation).
    #[inline(always)]
    fn neg(self) -> F4 {
        F4::from_bits(self.to_bits() ^ u64x4::splat(SIGN))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ocd::math;

    #[test]
    fn lanes_are_the_scalar_operations() {
        let a = F4::new([1.0, -2.0, 0.5, -0.0]);
        let b = F4::new([3.0, 0.25, -4.0, 0.0]);
        assert_eq!((a + b).to_array(), [4.0, -1.75, -3.5, 0.0]);
        assert_eq!((a - b).to_array(), [-2.0, -2.25, 4.5, -0.0]);
        assert_eq!((a * 2.0).to_array(), [2.0, -4.0, 1.0, -0.0]);
        assert_eq!((1.0 / b).lane(1), 4.0);
        assert_eq!(a.sgn().to_array(), [1.0, -1.0, 1.0, -1.0]);
        assert_eq!((-a).sgn().to_array(), [-1.0, 1.0, -1.0, 1.0]);
        assert!((-a).lane(3).is_sign_positive() && (-a).lane(0) == -1.0);
        let m = a.ge(F4::splat(0.5));
        assert_eq!(m.to_array(), [true, false, true, false]);
        assert_eq!(F4::select(m, a, b).to_array(), [1.0, 0.25, 0.5, 0.0]);
        assert!(m.any() && !m.all() && (m | !m).all());
        // min, max and clamp as `math`'s, zeros and NaN included.
        let x = F4::new([0.0, -0.0, f64::NAN, 7.0]);
        let y = F4::new([-0.0, 0.0, 1.0, f64::NAN]);
        for i in 0..4 {
            let (xi, yi) = (x.lane(i), y.lane(i));
            let same = |p: f64, q: f64| p.to_bits() == q.to_bits() || (p.is_nan() && q.is_nan());
            assert!(same(x.max(y).lane(i), math::max(xi, yi)));
            assert!(same(x.min(y).lane(i), math::min(xi, yi)));
            assert!(same(x.clamp(-1.0, 1.0).lane(i), math::clamp(xi, -1.0, 1.0)));
        }
    }
}
