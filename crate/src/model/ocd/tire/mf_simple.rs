//! MF_SIMPLE tire (spec §5.2): constant-coefficient magic formula, normalised by load.

use super::magic::{argument, ShapeFactor};
use super::TireModel;
use crate::model::ocd::lanes::F4;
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

/// One magic-formula curve D sin(C atan(B u − E(B u − atan B u))) with C resolved, of
/// the four tires.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Curve {
    /// Stiffness factor B.
    pub b: F4,
    /// Shape factor C.
    pub c: ShapeFactor,
    /// Peak factor D.
    pub d: F4,
    /// Curvature factor E.
    pub e: F4,
}

impl Curve {
    /// MF(B, C, D, E; u) with the peak `d` given (MF_SIMPLE_EXTENDED changes it with load).
    #[inline(always)]
    pub fn eval_with_peak(&self, d: F4, u: F4) -> F4 {
        d * self.c.sin_c_atan(argument(self.b, self.e, u))
    }
}

/// The four MF_SIMPLE tires, one lane each.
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
    pub fn forces_tan(&self, kappa: F4, tan_alpha: F4, fz_n: F4, d_x: F4, d_y: F4) -> [F4; 2] {
        [
            fz_n * self.x.eval_with_peak(d_x, kappa),
            fz_n * self.y.eval_with_peak(d_y, tan_alpha),
        ]
    }
}

impl TireModel for MfSimpleTire {
    type Params = MfSimpleParams;

    fn new(p: &[MfSimpleParams; 4], _camber_rad: [f64; 4]) -> Self {
        // A coefficient of the four wheels, one lane each.
        macro_rules! w {
            ($field:ident) => {
                F4::new(p.each_ref().map(|p| p.$field))
            };
        }
        Self {
            x: Curve {
                b: w!(b_x),
                c: ShapeFactor::new(w!(c_x)),
                d: w!(d_x),
                e: w!(e_x),
            },
            y: Curve {
                b: w!(b_y),
                c: ShapeFactor::new(w!(c_y)),
                d: w!(d_y),
                e: w!(e_y),
            },
        }
    }

    #[inline(always)]
    fn forces(&self, kappa: F4, alpha_rad: F4, fz_n: F4) -> [F4; 2] {
        self.forces_tan(kappa, alpha_rad.map(libm::tan), fz_n, self.x.d, self.y.d)
    }
}
