//! MF_SIMPLE_EXTENDED tire (spec §5.3): MF_SIMPLE on the combined slip magnitude, with
//! load degression of both peaks.

use super::mf_simple::{MfSimpleParams, MfSimpleTire};
use super::TireModel;
use crate::model::ocd::lanes::F4;
use crate::model::ocd::math::clamp;
use crate::model::ocd::params::schema::{ocd_params, Visitor};

ocd_params! {
    /// The two keys MF_SIMPLE_EXTENDED adds to MF_SIMPLE (spec §5.3, §7.4).
    pub struct MfSimpleExtensionParams {
        /// Nominal load F_N [N].
        fnomin_n: f64 = "FNOMIN", Positive;
        /// Peak degression with load, applied to both D_x and D_y [–].
        pdy2: f64 = "PDY2", Finite;
    }
}

/// Parameters of the MF_SIMPLE_EXTENDED tire, one set per wheel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MfSimpleExtendedParams {
    /// The 8 MF_SIMPLE coefficients.
    pub simple: MfSimpleParams,
    /// FNOMIN and PDY2.
    pub extension: MfSimpleExtensionParams,
}

impl MfSimpleExtendedParams {
    /// Hands every field, with its full key, to `v`.
    pub fn visit(&mut self, prefix: &str, v: &mut dyn Visitor) {
        self.simple.visit(prefix, v);
        self.extension.visit(prefix, v);
    }
}

/// The four MF_SIMPLE_EXTENDED tires, one lane each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MfSimpleExtendedTire {
    simple: MfSimpleTire,
    fnomin_n: F4,
    pdy2: F4,
}

/// ±0.45π, the clamp of α before tan (spec §5.3).
const ALPHA_LIMIT_RAD: f64 = 0.45 * std::f64::consts::PI;

impl TireModel for MfSimpleExtendedTire {
    type Params = MfSimpleExtendedParams;

    fn new(p: &[MfSimpleExtendedParams; 4], camber_rad: [f64; 4]) -> Self {
        Self {
            simple: MfSimpleTire::new(&p.each_ref().map(|p| p.simple.clone()), camber_rad),
            fnomin_n: F4::new(p.each_ref().map(|p| p.extension.fnomin_n)),
            pdy2: F4::new(p.each_ref().map(|p| p.extension.pdy2)),
        }
    }

    #[inline(always)]
    fn forces(&self, kappa: F4, alpha_rad: F4, fz_n: F4) -> [F4; 2] {
        let s_y = alpha_rad.map(|a| libm::tan(clamp(a, -ALPHA_LIMIT_RAD, ALPHA_LIMIT_RAD)));
        let s = (s_y * s_y + kappa * kappa).sqrt();
        let d = (fz_n - self.fnomin_n) / self.fnomin_n;
        let d_x = self.simple.x.d + self.pdy2 * d;
        let d_y = self.simple.y.d + self.pdy2 * d;
        // MF_SIMPLE at κ' = s and α' = atan s, whose tan is s again (exact identity).
        let [fx, fy] = self.simple.forces_tan(s, s, fz_n, d_x, d_y);
        let tiny = s.lt(F4::splat(1e-6));
        [
            F4::select(tiny, fx, fx * kappa / s),
            F4::select(tiny, fy, fy * s_y / s),
        ]
    }
}
