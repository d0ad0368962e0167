//! LINEAR tire (spec §5.1): forces proportional to slip and load.

use super::TireModel;
use crate::model::ocd::params::schema::ocd_params;

ocd_params! {
    /// Parameters of the LINEAR tire (spec §5.1, §7.4), one set per wheel.
    pub struct LinearTireParams {
        /// Longitudinal slip stiffness per unit load C_sx [1/unit slip].
        c_sx_per_slip: f64 = "C_sx", Finite;
        /// Cornering stiffness per unit load C_α [1/rad] (the upstream default −0.1 has the
        /// destabilising sign, §5.1).
        c_alpha_per_rad: f64 = "C_alpha", Finite;
    }
}

/// The LINEAR tire of one wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearTire {
    c_sx: f64,
    c_alpha: f64,
}

impl TireModel for LinearTire {
    type Params = LinearTireParams;

    fn new(p: &LinearTireParams, _camber_rad: f64) -> Self {
        Self {
            c_sx: p.c_sx_per_slip,
            c_alpha: p.c_alpha_per_rad,
        }
    }

    #[inline(always)]
    fn forces(&self, kappa: f64, alpha_rad: f64, fz_n: f64) -> [f64; 2] {
        [self.c_sx * kappa * fz_n, self.c_alpha * alpha_rad * fz_n]
    }
}
