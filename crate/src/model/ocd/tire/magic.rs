//! The magic-formula building blocks shared by the tire models (spec §5.2–§5.4), over the
//! four tires at once ([`F4`]), with the exact identities that save transcendental calls:
//!
//! - sin(atan z) = z/√(1+z²), cos(atan z) = 1/√(1+z²);
//! - sin(2 atan z) = 2z/(1+z²), cos(2 atan z) = (1−z²)/(1+z²);
//! - B u − E (B u − atan B u) = B u when E = 0.
//!
//! They agree with the direct evaluation to round-off. atan, sin and cos are
//! [`crate::model::ocd::lanes::fdlibm`]'s: `libm`'s bits, four lanes at a time.

use crate::model::ocd::lanes::fdlibm::{atan, cos, sin};
use crate::model::ocd::lanes::F4;

/// Which form `sin(C·atan z)` and `cos(C·atan z)` take for the shape factors C of the four
/// tires, fixed at construction. The algebraic forms need the same C on all four; tires
/// with different C (a per-wheel parameter change) take the general form on every lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeFactor {
    /// C = 1 on every tire: algebraic.
    One,
    /// C = 2 on every tire: algebraic (double angle).
    Two,
    /// Any other C (per tire): one `sin`/`cos` and one `atan`.
    General(F4),
}

impl ShapeFactor {
    /// Picks the form for the four tires' C.
    pub fn new(c: F4) -> Self {
        if c.eq(F4::splat(1.0)).all() {
            ShapeFactor::One
        } else if c.eq(F4::splat(2.0)).all() {
            ShapeFactor::Two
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
            ShapeFactor::General(c) => cos(c * atan(z)),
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
            for &c in &[1.0, 2.0, 1.6] {
                let s = ShapeFactor::new(F4::splat(c));
                let a = libm::atan(z);
                let zs = F4::splat(z);
                assert!((s.sin_c_atan(zs).lane(0) - libm::sin(c * a)).abs() < 1e-15);
                assert!((s.cos_c_atan(zs).lane(0) - libm::cos(c * a)).abs() < 1e-15);
            }
            let (b, u) = (F4::splat(10.0), F4::splat(z * 0.01));
            assert_eq!(argument(b, F4::splat(0.0), u), b * u);
            let full =
                10.0 * (z * 0.01) - 0.7 * (10.0 * (z * 0.01) - libm::atan(10.0 * (z * 0.01)));
            assert_eq!(argument(b, F4::splat(0.7), u).lane(2), full);
        }
        // Mixed shape factors take the general form on every lane; E = 0 lanes stay B u.
        assert!(matches!(
            ShapeFactor::new(F4::new([1.0, 1.0, 1.0, 1.6])),
            ShapeFactor::General(_)
        ));
        let e = F4::new([0.0, 0.7, 0.0, 0.7]);
        let got = argument(F4::splat(10.0), e, F4::splat(0.03));
        let bu = 10.0 * 0.03;
        assert_eq!(got.lane(0), bu);
        assert_eq!(got.lane(1), bu - 0.7 * (bu - libm::atan(bu)));
    }
}
