//! DEFAULT aerodynamics (spec §6.2): constant c_l plus a Δc_l table versus relative v_x and an
//! aero-centre shift table versus pitch.

use super::{AeroCommonParams, AeroLoads, AeroModel, Drag};
use crate::model::ocd::params::schema::ocd_params;
use crate::model::ocd::table::Table;

ocd_params! {
    /// Parameters of the DEFAULT aero model (spec §6.2, §7.3), besides ρ, A and c_d.
    pub struct DefaultAeroParams {
        /// Lift coefficient c_l (negative: downforce) [–].
        c_l: f64 = "c_l", Finite;
        /// Aero centre ahead of the CoG d_ac [m].
        d_aero_center_cog_m: f64 = "d_aero_center_cog_m", Finite;
        /// Δc_l table breakpoints: relative v_x [m/s].
        c_l_velocity_scaling_vel_mps: Vec<f64> = "c_l_velocity_scaling.vel_mps", Breakpoints;
        /// Δc_l table values (additive to c_l) [–].
        c_l_velocity_scaling_delta_c_l: Vec<f64> = "c_l_velocity_scaling.delta_c_l", Values;
        /// Aero-centre shift table breakpoints: pitch θ [rad].
        pitch_aero_center_translation_pitch_rad: Vec<f64> = "pitch_aero_center_translation.pitch_rad", Breakpoints;
        /// Aero-centre shift table values Δd [m].
        pitch_aero_center_translation_m: Vec<f64> = "pitch_aero_center_translation.aero_center_translation_m", Values;
    }
}

/// The DEFAULT aero model, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct DefaultAero {
    drag: Drag,
    c_l: f64,
    d_ac_m: f64,
    delta_c_l: Table,
    center_shift_m: Table,
}

impl DefaultAero {
    /// Resolves validated parameters.
    pub fn new(common: &AeroCommonParams, p: &DefaultAeroParams) -> Self {
        Self {
            drag: Drag::new(common),
            c_l: p.c_l,
            d_ac_m: p.d_aero_center_cog_m,
            delta_c_l: Table::new(
                &p.c_l_velocity_scaling_vel_mps,
                &p.c_l_velocity_scaling_delta_c_l,
            ),
            center_shift_m: Table::new(
                &p.pitch_aero_center_translation_pitch_rad,
                &p.pitch_aero_center_translation_m,
            ),
        }
    }
}

impl AeroModel for DefaultAero {
    #[inline(always)]
    fn loads(
        &self,
        v_x: f64,
        v_y: f64,
        wind_mps: [f64; 2],
        theta_rad: f64,
        _z_m: f64,
    ) -> AeroLoads {
        let vx_rel = v_x - wind_mps[0];
        let vy_rel = v_y - wind_mps[1];
        let delta_c_l = self.delta_c_l.eval(vx_rel);
        let delta_d = self.center_shift_m.eval(theta_rad);
        let (fx_n, fy_n) = self.drag.forces(vx_rel, vy_rel);
        let fz_n = (self.c_l + delta_c_l) * (self.drag.half_rho_a * (vx_rel * vx_rel));
        AeroLoads {
            fx_n,
            fy_n,
            fz_n,
            my_nm: -fz_n * (self.d_ac_m + delta_d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spec_check_values() {
        // Spec §6.2: v_x = 50, v_y = 1, θ = 0.01 with the defaults.
        let aero = DefaultAero::new(
            &AeroCommonParams {
                air_density_kgpm3: 1.225,
                a_m2: 1.0,
                c_d: 1.0,
            },
            &DefaultAeroParams {
                c_l: -1.5,
                d_aero_center_cog_m: 0.0,
                c_l_velocity_scaling_vel_mps: vec![0.0, 100.0],
                c_l_velocity_scaling_delta_c_l: vec![0.0, 0.0],
                pitch_aero_center_translation_pitch_rad: vec![
                    -std::f64::consts::PI,
                    std::f64::consts::PI,
                ],
                pitch_aero_center_translation_m: vec![0.0, 0.0],
            },
        );
        let l = aero.loads(50.0, 1.0, [0.0, 0.0], 0.01, 0.0);
        assert_eq!(l.fx_n, -1531.25);
        assert_eq!(l.fy_n, -0.6125);
        assert_eq!(l.fz_n, -2296.875);
        assert_eq!(l.my_nm, 0.0);
        let back = aero.loads(-10.0, -2.0, [0.0, 0.0], 0.0, 0.0);
        assert!(back.fx_n > 0.0 && back.fy_n > 0.0);
    }
}
