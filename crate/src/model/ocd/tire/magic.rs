//! The magic-formula building blocks shared by the tire models (spec §5.2–§5.4), with the
//! exact identities that save transcendental calls:
//!
//! - sin(atan z) = z/√(1+z²), cos(atan z) = 1/√(1+z²);
//! - sin(2 atan z) = 2z/(1+z²), cos(2 atan z) = (1−z²)/(1+z²);
//! - B u − E (B u − atan B u) = B u when E = 0.
//!
//! They agree with the direct evaluation to round-off.

/// Which form `sin(C·atan z)` and `cos(C·atan z)` take for a shape factor C fixed at
/// construction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeFactor {
    /// C = 1: algebraic.
    One,
    /// C = 2: algebraic (double angle).
    Two,
    /// Any other C: one `sin`/`cos` call and one `atan`.
    General(f64),
}

impl ShapeFactor {
    /// Picks the form for C.
    pub fn new(c: f64) -> Self {
        if c == 1.0 {
            ShapeFactor::One
        } else if c == 2.0 {
            ShapeFactor::Two
        } else {
            ShapeFactor::General(c)
        }
    }

    /// sin(C·atan z).
    #[inline(always)]
    pub fn sin_c_atan(self, z: f64) -> f64 {
        match self {
            ShapeFactor::One => z / (1.0 + z * z).sqrt(),
            ShapeFactor::Two => 2.0 * z / (1.0 + z * z),
            ShapeFactor::General(c) => libm::sin(c * libm::atan(z)),
        }
    }

    /// cos(C·atan z).
    #[inline(always)]
    pub fn cos_c_atan(self, z: f64) -> f64 {
        match self {
            ShapeFactor::One => cos_atan(z),
            ShapeFactor::Two => {
                let z2 = z * z;
                (1.0 - z2) / (1.0 + z2)
            }
            ShapeFactor::General(c) => libm::cos(c * libm::atan(z)),
        }
    }
}

/// cos(atan z) = 1/√(1+z²).
#[inline(always)]
pub fn cos_atan(z: f64) -> f64 {
    1.0 / (1.0 + z * z).sqrt()
}

/// The magic-formula argument B u − E (B u − atan(B u)); just B u when E = 0.
#[inline(always)]
pub fn argument(b: f64, e: f64, u: f64) -> f64 {
    let bu = b * u;
    if e == 0.0 {
        bu
    } else {
        bu - e * (bu - libm::atan(bu))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identities_match_the_direct_form() {
        for &z in &[-30.0, -1.3, -0.2, 0.0, 0.05, 0.7, 4.0, 250.0] {
            for &c in &[1.0, 2.0, 1.6] {
                let s = ShapeFactor::new(c);
                let a = libm::atan(z);
                assert!((s.sin_c_atan(z) - libm::sin(c * a)).abs() < 1e-15);
                assert!((s.cos_c_atan(z) - libm::cos(c * a)).abs() < 1e-15);
            }
            let (b, u) = (10.0, z * 0.01);
            assert_eq!(argument(b, 0.0, u), b * u);
            let full = b * u - 0.7 * (b * u - libm::atan(b * u));
            assert_eq!(argument(b, 0.7, u), full);
        }
    }
}
