//! RIDE_HEIGHT aerodynamics (spec §6.3): front and rear lift from cubic surfaces in the
//! ride heights, acting on the aero model's own axle positions.

use super::{clamp_lift, AeroCommonParams, AeroLoads, AeroModel, Drag};
use crate::model::ocd::params::schema::ocd_params;

ocd_params! {
    /// Parameters of the RIDE_HEIGHT aero model (spec §6.3, §7.3), besides ρ, A and c_d.
    /// c_l,f = c0 + c1_F h_f + c2_F h_f² + c3_F h_f³ + c1_R h_r + c2_R h_r² + c3_R h_r³
    /// + c4 h_f h_r + c5 h_f² h_r + c6 h_f h_r², and c_l,r likewise with the a-coefficients.
    pub struct RideHeightAeroParams {
        /// Aero front axle to CoG l^a_f [m] (independent of the vehicle's l_f).
        l_f_m: f64 = "l_f", Finite;
        /// Aero wheelbase l^a [m].
        l_m: f64 = "l", Positive;
        /// Static front ride height [m].
        static_ride_height_front_m: f64 = "static_ride_height_front_m", Finite;
        /// Static rear ride height [m].
        static_ride_height_rear_m: f64 = "static_ride_height_rear_m", Finite;
        /// Front lift surface: constant.
        c0: f64 = "c0", Finite;
        /// Front lift surface: h_f [1/m].
        c1_f: f64 = "c1_F", Finite;
        /// Front lift surface: h_f² [1/m²].
        c2_f: f64 = "c2_F", Finite;
        /// Front lift surface: h_f³ [1/m³].
        c3_f: f64 = "c3_F", Finite;
        /// Front lift surface: h_r [1/m].
        c1_r: f64 = "c1_R", Finite;
        /// Front lift surface: h_r² [1/m²].
        c2_r: f64 = "c2_R", Finite;
        /// Front lift surface: h_r³ [1/m³].
        c3_r: f64 = "c3_R", Finite;
        /// Front lift surface: h_f h_r [1/m²].
        c4: f64 = "c4", Finite;
        /// Front lift surface: h_f² h_r [1/m³].
        c5: f64 = "c5", Finite;
        /// Front lift surface: h_f h_r² [1/m³].
        c6: f64 = "c6", Finite;
        /// Rear lift surface: constant.
        a0: f64 = "a0", Finite;
        /// Rear lift surface: h_f [1/m].
        a1_f: f64 = "a1_F", Finite;
        /// Rear lift surface: h_f² [1/m²].
        a2_f: f64 = "a2_F", Finite;
        /// Rear lift surface: h_f³ [1/m³].
        a3_f: f64 = "a3_F", Finite;
        /// Rear lift surface: h_r [1/m].
        a1_r: f64 = "a1_R", Finite;
        /// Rear lift surface: h_r² [1/m²].
        a2_r: f64 = "a2_R", Finite;
        /// Rear lift surface: h_r³ [1/m³].
        a3_r: f64 = "a3_R", Finite;
        /// Rear lift surface: h_f h_r [1/m²].
        a4: f64 = "a4", Finite;
        /// Rear lift surface: h_f² h_r [1/m³].
        a5: f64 = "a5", Finite;
        /// Rear lift surface: h_f h_r² [1/m³].
        a6: f64 = "a6", Finite;
    }
}

/// One cubic lift surface c(h_f, h_r), coefficients in the order of the doc above.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Surface([f64; 10]);

impl Surface {
    #[inline(always)]
    fn eval(&self, hf: f64, hr: f64) -> f64 {
        let c = &self.0;
        let (hf2, hr2) = (hf * hf, hr * hr);
        clamp_lift(
            c[0] + c[1] * hf
                + c[2] * hf2
                + c[3] * hf2 * hf
                + c[4] * hr
                + c[5] * hr2
                + c[6] * hr2 * hr
                + c[7] * hf * hr
                + c[8] * hf2 * hr
                + c[9] * hf * hr2,
        )
    }
}

/// The RIDE_HEIGHT aero model, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct RideHeightAero {
    drag: Drag,
    l_f_m: f64,
    l_r_m: f64,
    static_front_m: f64,
    static_rear_m: f64,
    front: Surface,
    rear: Surface,
}

impl RideHeightAero {
    /// Resolves validated parameters.
    pub fn new(common: &AeroCommonParams, p: &RideHeightAeroParams) -> Self {
        Self {
            drag: Drag::new(common),
            l_f_m: p.l_f_m,
            l_r_m: p.l_m - p.l_f_m,
            static_front_m: p.static_ride_height_front_m,
            static_rear_m: p.static_ride_height_rear_m,
            front: Surface([
                p.c0, p.c1_f, p.c2_f, p.c3_f, p.c1_r, p.c2_r, p.c3_r, p.c4, p.c5, p.c6,
            ]),
            rear: Surface([
                p.a0, p.a1_f, p.a2_f, p.a3_f, p.a1_r, p.a2_r, p.a3_r, p.a4, p.a5, p.a6,
            ]),
        }
    }
}

impl AeroModel for RideHeightAero {
    #[inline(always)]
    fn loads(&self, v_x: f64, v_y: f64, wind_mps: [f64; 2], theta_rad: f64, z_m: f64) -> AeroLoads {
        let vx_rel = v_x - wind_mps[0];
        let vy_rel = v_y - wind_mps[1];
        let (fx_n, fy_n) = self.drag.forces(vx_rel, vy_rel);
        // Ride heights as upstream computes them: displacement minus static height.
        let h_f = (z_m - self.l_f_m * theta_rad) - self.static_front_m;
        let h_r = (z_m + self.l_r_m * theta_rad) - self.static_rear_m;
        let q = self.drag.half_rho_a * (vx_rel * vx_rel);
        let lift_f = -self.front.eval(h_f, h_r) * q;
        let lift_r = -self.rear.eval(h_f, h_r) * q;
        AeroLoads {
            fx_n,
            fy_n,
            fz_n: lift_f + lift_r,
            my_nm: lift_r * self.l_r_m - lift_f * self.l_f_m,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> RideHeightAeroParams {
        RideHeightAeroParams {
            l_f_m: 1.6,
            l_m: 3.0,
            c0: 1.0,
            a0: 2.0,
            c1_f: 10.0,
            ..RideHeightAeroParams::default()
        }
    }

    #[test]
    fn lift_split_and_clamp() {
        let common = AeroCommonParams {
            air_density_kgpm3: 1.2,
            a_m2: 1.0,
            c_d: 0.0,
        };
        let aero = RideHeightAero::new(&common, &params());
        let l = aero.loads(10.0, 0.0, [0.0, 0.0], 0.0, 0.0);
        // q = ½·1.2·100 = 60: L_f = −60, L_r = −120.
        assert_eq!(l.fz_n, -180.0);
        assert_eq!(l.my_nm, -120.0 * 1.4 + 60.0 * 1.6);
        // Raised front: c_l,f = 1 + 10·1 = 11, clamped to 5.
        let l = aero.loads(10.0, 0.0, [0.0, 0.0], 0.0, 1.0);
        assert_eq!(l.fz_n, -60.0 * 5.0 - 120.0);
    }
}
