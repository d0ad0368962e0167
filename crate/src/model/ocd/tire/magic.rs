//! The magic-formula building blocks shared by the tire models (spec §5.2–§5.4), over the
//! four tires at once ([`F4`]), with the exact identities that save transcendental calls:
//!
//! - sin(atan z) = z/√(1+z²), cos(atan z) = 1/√(1+z²);
//! - sin(2 atan z) = 2z/(1+z²), cos(2 atan z) = (1−z²)/(1+z²);
//! - their ratios for two z as one fraction;
//! - B u − E (B u − atan B u) = B u when E = 0.
//!
//! They agree with the direct evaluation to round-off. atan is `libm`'s
//! ([`crate::model::ocd::lanes::fdlibm`], four lanes at a time); sin and cos are `libm`'s
//! too for |C| > 2, and [`bounded`]'s (within 2 ulp) for |C| ≤ 2, where |C·atan z| ≤ π.

use crate::model::ocd::lanes::fdlibm::{atan, cos, sin};
use crate::model::ocd::lanes::{bounded, F4};

/// Which form `sin(C·atan z)` and `cos(C·atan z)` take for the shape factors C of the four
/// tires, fixed at construction. The algebraic forms need the same C on all four; tires
/// with different C (a per-wheel parameter change) take the general form on every lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeFactor {
    /// C = 1 on every tire: algebraic.
    One,
    /// C = 2 on every tire: algebraic (double angle).
    Two,
    /// Any other C with |C| ≤ 2 on every tire: one `atan` and one `sin`/`cos` of
    /// |C·atan z| ≤ π ([`bounded`]).
    Bounded(F4),
    /// Any other C (per tire): one `atan` and one `sin`/`cos` (`libm`'s).
    General(F4),
}

impl ShapeFactor {
    /// Picks the form for the four tires' C.
    pub fn new(c: F4) -> Self {
        if c.eq(F4::splat(1.0)).all() {
            ShapeFactor::One
        } else if c.eq(F4::splat(2.0)).all() {
            ShapeFactor::Two
        } else if c.abs().le(F4::splat(2.0)).all() {
            ShapeFactor::Bounded(c)
        } else {
            ShapeFactor::General(c)
        }
    }

    /// sin(C·atan z).
    #[inline(always)]
    pub fn sin_c_atan(self, z: F4) -> F4 {
        match self {
            ShapeFactor::One => z / (1.0 + z * z).sqrt(),
            ShapeFactor::Two => 2.0 * z / (1.0 + z * z),
            ShapeFactor::Bounded(c) => bounded::sin(c * atan(z)),
            ShapeFactor::General(c) => sin(c * atan(z)),
        }
    }

    /// cos(C·atan z).
    #[inline(always)]
    pub fn cos_c_atan(self, z: F4) -> F4 {
        match self {
            ShapeFactor::One => cos_atan(z),
            ShapeFactor::Two => {
                let z2 = z * z;
                (1.0 - z2) / (1.0 + z2)
            }
            ShapeFactor::Bounded(c) => bounded::cos(c * atan(z)),
            ShapeFactor::General(c) => cos(c * atan(z)),
        }
    }
}

impl ShapeFactor {
    /// cos(C·atan z₁) / cos(C·atan z₂), the combined-slip weight g(z₁)/g(z₂): for C = 1
    /// √((1+z₂²)/(1+z₁²)), for C = 2 ((1−z₁²)(1+z₂²))/((1+z₁²)(1−z₂²)) (one division, no
    /// square root per cos).
    #[inline(always)]
    pub fn cos_c_atan_ratio(self, z1: F4, z2: F4) -> F4 {
        match self {
            ShapeFactor::One => ((1.0 + z2 * z2) / (1.0 + z1 * z1)).sqrt(),
            ShapeFactor::Two => {
                let (a, b) = (z1 * z1, z2 * z2);
                ((1.0 - a) * (1.0 + b)) / ((1.0 + a) * (1.0 - b))
            }
            _ => self.cos_c_atan(z1) / self.cos_c_atan(z2),
        }
    }
}

/// cos(atan z) = 1/√(1+z²).
#[inline(always)]
pub fn cos_atan(z: F4) -> F4 {
    1.0 / (1.0 + z * z).sqrt()
}

/// The magic-formula argument B u − E (B u − atan(B u)); just B u on the lanes where
/// E = 0 (and no atan at all when E = 0 on all four).
#[inline(always)]
pub fn argument(b: F4, e: F4, u: F4) -> F4 {
    let bu = b * u;
    let plain = e.eq(F4::splat(0.0));
    if plain.all() {
        bu
    } else {
        F4::select(plain, bu, bu - e * (bu - atan(bu)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identities_match_the_direct_form() {
        for &z in &[-30.0, -1.3, -0.2, 0.0, 0.05, 0.7, 4.0, 250.0] {
            for &c in &[1.0, 2.0, 1.6, -1.9, 2.4] {
                let s = ShapeFactor::new(F4::splat(c));
                let a = libm::atan(z);
                let zs = F4::splat(z);
                assert!((s.sin_c_atan(zs).lane(0) - libm::sin(c * a)).abs() < 1e-15);
                assert!((s.cos_c_atan(zs).lane(0) - libm::cos(c * a)).abs() < 1e-15);
                let (z2, a2) = (F4::splat(0.3), libm::atan(0.3));
                let ratio = s.cos_c_atan_ratio(zs, z2).lane(0);
                let want = libm::cos(c * a) / libm::cos(c * a2);
                assert!(
                    (ratio - want).abs() <= 4e-16 * want.abs().max(1.0),
                    "{c} {z}"
                );
            }
            let (b, u) = (F4::splat(10.0), F4::splat(z * 0.01));
            assert_eq!(argument(b, F4::splat(0.0), u), b * u);
            let full =
                10.0 * (z * 0.01) - 0.7 * (10.0 * (z * 0.01) - libm::atan(10.0 * (z * 0.01)));
            assert_eq!(argument(b, F4::splat(0.7), u).lane(2), full);
        }
        // Mixed shape factors take a general form on every lane; E = 0 lanes stay B u.
        assert!(matches!(
            ShapeFactor::new(F4::new([1.0, 1.0, 1.0, 1.6])),
            ShapeFactor::Bounded(_)
        ));
        assert!(matches!(
            ShapeFactor::new(F4::new([1.0, 2.5, 1.0, 1.6])),
            ShapeFactor::General(_)
        ));
        let e = F4::new([0.0, 0.7, 0.0, 0.7]);
        let got = argument(F4::splat(10.0), e, F4::splat(0.03));
        let bu = 10.0 * 0.03;
        assert_eq!(got.lane(0), bu);
        assert_eq!(got.lane(1), bu - 0.7 * (bu - libm::atan(bu)));
    }
}
