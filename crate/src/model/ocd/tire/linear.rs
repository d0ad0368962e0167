//! LINEAR tire (spec §5.1): forces proportional to slip and load.

use super::TireModel;
use crate::model::ocd::lanes::F4;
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

/// The four LINEAR tires, one lane each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearTire {
    c_sx: F4,
    c_alpha: F4,
}

impl TireModel for LinearTire {
    type Params = LinearTireParams;

    fn new(p: &[LinearTireParams; 4], _camber_rad: [f64; 4]) -> Self {
        Self {
            c_sx: F4::new(p.each_ref().map(|p| p.c_sx_per_slip)),
            c_alpha: F4::new(p.each_ref().map(|p| p.c_alpha_per_rad)),
        }
    }

    #[inline(always)]
    fn forces(&self, kappa: F4, alpha_rad: F4, fz_n: F4) -> [F4; 2] {
        [self.c_sx * kappa * fz_n, self.c_alpha * alpha_rad * fz_n]
    }
}
