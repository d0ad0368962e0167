//! MF_SIMPLE tire (spec §5.2): constant-coefficient magic formula, normalised by load.

use super::magic::{argument, ShapeFactor};
use super::TireModel;
use crate::model::ocd::params::schema::ocd_params;

ocd_params! {
    /// Parameters of the MF_SIMPLE tire (spec §5.2, §7.4), one set per wheel.
    pub struct MfSimpleParams {
        /// Longitudinal stiffness factor B_x [–].
        b_x: f64 = "longitudinal.B", Finite;
        /// Longitudinal shape factor C_x [–].
        c_x: f64 = "longitudinal.C", Finite;
        /// Longitudinal peak factor D_x (friction coefficient) [–].
        d_x: f64 = "longitudinal.D", Finite;
        /// Longitudinal curvature factor E_x [–].
        e_x: f64 = "longitudinal.E", Finite;
        /// Lateral stiffness factor B_y [–].
        b_y: f64 = "lateral.B", Finite;
        /// Lateral shape factor C_y [–].
        c_y: f64 = "lateral.C", Finite;
        /// Lateral peak factor D_y (friction coefficient) [–].
        d_y: f64 = "lateral.D", Finite;
        /// Lateral curvature factor E_y [–].
        e_y: f64 = "lateral.E", Finite;
    }
}

/// One magic-formula curve D sin(C atan(B u − E(B u − atan B u))) with C resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Curve {
    /// Stiffness factor B.
    pub b: f64,
    /// Shape factor C.
    pub c: ShapeFactor,
    /// Peak factor D.
    pub d: f64,
    /// Curvature factor E.
    pub e: f64,
}

impl Curve {
    /// MF(B, C, D, E; u) with the peak `d` given (MF_SIMPLE_EXTENDED changes it with load).
    #[inline(always)]
    pub fn eval_with_peak(&self, d: f64, u: f64) -> f64 {
        d * self.c.sin_c_atan(argument(self.b, self.e, u))
    }
}

/// The MF_SIMPLE tire of one wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MfSimpleTire {
    /// Longitudinal curve.
    pub x: Curve,
    /// Lateral curve (in tan α).
    pub y: Curve,
}

impl MfSimpleTire {
    /// (F_x, F_y) for slip κ and tan α with the peaks `d_x`, `d_y`.
    #[inline(always)]
    pub fn forces_tan(
        &self,
        kappa: f64,
        tan_alpha: f64,
        fz_n: f64,
        d_x: f64,
        d_y: f64,
    ) -> [f64; 2] {
        [
            fz_n * self.x.eval_with_peak(d_x, kappa),
            fz_n * self.y.eval_with_peak(d_y, tan_alpha),
        ]
    }
}

impl TireModel for MfSimpleTire {
    type Params = MfSimpleParams;

    fn new(p: &MfSimpleParams, _camber_rad: f64) -> Self {
        Self {
            x: Curve {
                b: p.b_x,
                c: ShapeFactor::new(p.c_x),
                d: p.d_x,
                e: p.e_x,
            },
            y: Curve {
                b: p.b_y,
                c: ShapeFactor::new(p.c_y),
                d: p.d_y,
                e: p.e_y,
            },
        }
    }

    #[inline(always)]
    fn forces(&self, kappa: f64, alpha_rad: f64, fz_n: f64) -> [f64; 2] {
        self.forces_tan(kappa, libm::tan(alpha_rad), fz_n, self.x.d, self.y.d)
    }
}
