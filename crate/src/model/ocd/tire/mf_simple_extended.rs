//! MF_SIMPLE_EXTENDED tire (spec §5.3): MF_SIMPLE on the combined slip magnitude, with
//! load degression of both peaks.

use super::mf_simple::{MfSimpleParams, MfSimpleTire};
use super::TireModel;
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

/// The MF_SIMPLE_EXTENDED tire of one wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MfSimpleExtendedTire {
    simple: MfSimpleTire,
    fnomin_n: f64,
    pdy2: f64,
}

/// ±0.45π, the clamp of α before tan (spec §5.3).
const ALPHA_LIMIT_RAD: f64 = 0.45 * std::f64::consts::PI;

impl TireModel for MfSimpleExtendedTire {
    type Params = MfSimpleExtendedParams;

    fn new(p: &MfSimpleExtendedParams, camber_rad: f64) -> Self {
        Self {
            simple: MfSimpleTire::new(&p.simple, camber_rad),
            fnomin_n: p.extension.fnomin_n,
            pdy2: p.extension.pdy2,
        }
    }

    #[inline(always)]
    fn forces(&self, kappa: f64, alpha_rad: f64, fz_n: f64) -> [f64; 2] {
        let s_y = libm::tan(clamp(alpha_rad, -ALPHA_LIMIT_RAD, ALPHA_LIMIT_RAD));
        let s = (s_y * s_y + kappa * kappa).sqrt();
        let d = (fz_n - self.fnomin_n) / self.fnomin_n;
        let d_x = self.simple.x.d + self.pdy2 * d;
        let d_y = self.simple.y.d + self.pdy2 * d;
        // MF_SIMPLE at κ' = s and α' = atan s, whose tan is s again (exact identity).
        let [fx, fy] = self.simple.forces_tan(s, s, fz_n, d_x, d_y);
        if s < 1e-6 {
            [fx, fy]
        } else {
            [fx * kappa / s, fy * s_y / s]
        }
    }
}
