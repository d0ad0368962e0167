//! Everything the double-track equations derive from the parameters (spec §4.1), computed
//! once at construction and laid out per wheel (FL, FR, RL, RR).

use super::params::DoubleTrackParams;

/// Gravity in the dynamics [m/s²] (spec §4.1; a double, unlike the float32 output a_z).
pub use crate::model::G_MPS2;

/// Mirror factor q_i: +1 left, −1 right (spec §4.5).
pub const MIRROR: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// The derived constants of spec §4.1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constants {
    /// Total mass m [kg].
    pub m_kg: f64,
    /// Sprung mass m_s [kg].
    pub m_s_kg: f64,
    /// Inertias I_x, I_y, I_z [kg m²].
    pub i_x_kgm2: f64,
    /// Pitch inertia [kg m²].
    pub i_y_kgm2: f64,
    /// Yaw inertia [kg m²].
    pub i_z_kgm2: f64,
    /// CoG to front axle l_f [m].
    pub l_f_m: f64,
    /// CoG to rear axle l_r [m].
    pub l_r_m: f64,
    /// Half tracks b_f/2, b_r/2 [m].
    pub half_track_m: [f64; 2],
    /// CoG height h_cg [m].
    pub h_cg_m: f64,
    /// x-velocity lever per wheel: u_i = v_x + r·this (−b_f/2, b_f/2, −b_r/2, b_r/2) [m].
    pub u_lever_m: [f64; 4],
    /// y-velocity lever per wheel: w_i = v_y + r·this (l_f, l_f, −l_r, −l_r) [m].
    pub w_lever_m: [f64; 4],
    /// Roll lever in the spring travel (b_f/2, −b_f/2, b_r/2, −b_r/2) [m].
    pub roll_lever_m: [f64; 4],
    /// Pitch lever in the spring travel (−l_f,s, −l_f,s, l_r,s, l_r,s) [m].
    pub pitch_lever_m: [f64; 4],
    /// Static spring compression Δ^s per wheel [m].
    pub spring_static_m: [f64; 4],
    /// Static tire compression Δ^t per wheel [m].
    pub tire_static_m: [f64; 4],
    /// Vertical tire stiffness c_t per wheel [N/m].
    pub tire_stiffness_npm: [f64; 4],
    /// Spring rate c per wheel [N/m].
    pub spring_npm: [f64; 4],
    /// Damper rate d per wheel [N s/m].
    pub damper_nspm: [f64; 4],
    /// ½ c_ar per axle (front, rear) [N/m].
    pub half_antiroll_npm: [f64; 2],
    /// Unsprung mass m_t per wheel [kg].
    pub wheel_mass_kg: [f64; 4],
    /// m_t·g per wheel [N].
    pub wheel_weight_n: [f64; 4],
    /// Rolling radius per wheel before the speed scale [m].
    pub radius_m: [f64; 4],
    /// Roll-centre coefficients s_f, s_r [–].
    pub roll_center: [f64; 2],
    /// Front pitch-centre coefficients a_f^acc, a_f^dec [–].
    pub pitch_front: [f64; 2],
    /// Rear pitch-centre coefficients a_r^acc, a_r^dec [–].
    pub pitch_rear: [f64; 2],
    /// Rolling-resistance coefficient c_rr [–].
    pub c_rr: f64,
    /// m_s g [N].
    pub sprung_weight_n: f64,
    /// m_s g (l_f − l_f,s) [N m], the static pitch term.
    pub static_pitch_nm: f64,
    /// (sin, cos) of σ_i τ_i per wheel, the toe part of the effective steer angle.
    pub toe_sin_cos: [(f64, f64); 4],
    /// Tire-model camber γ_i = −ε_i [rad].
    pub camber_rad: [f64; 4],
}

impl Constants {
    /// Derives the constants from validated parameters.
    pub fn new(p: &DoubleTrackParams) -> Self {
        let g = G_MPS2;
        let m = p.mass_vehicle_kg;
        let (m_tf, m_tr) = (p.mass_wheel_front_kg, p.mass_wheel_rear_kg);
        let l = p.wheelbase_m;
        let l_f = p.cog_to_front_axle_m;
        let l_r = l - l_f;
        let m_s = m - 2.0 * m_tf - 2.0 * m_tr;
        let l_rs = (m * l_r - 2.0 * m_tf * l) / m_s;
        let l_fs = l - l_rs;
        let (bf2, br2) = (p.track_front_m / 2.0, p.track_rear_m / 2.0);
        let (ct_f, ct_r) = (p.tire_stiffness_front_npm, p.tire_stiffness_rear_npm);
        let (c_f, c_r) = (p.spring_front_npm, p.spring_rear_npm);
        let dt_f = m * g * l_r / (2.0 * l * ct_f);
        let dt_r = m * g * l_f / (2.0 * l * ct_r);
        let ds_f = m_s * g * l_rs / (2.0 * c_f * l);
        let ds_r = m_s * g * l_fs / (2.0 * c_r * l);
        let (r_f, r_r) = (p.rolling_radius_front_m, p.rolling_radius_rear_m);
        let (d_f, d_r) = (p.damper_front_nspm, p.damper_rear_nspm);
        let sigma = [1.0, -1.0, 1.0, -1.0];
        let toe = p.toe_out_rad();
        let toe_sin_cos = std::array::from_fn(|i| libm::sincos(0.0 + sigma[i] * toe[i]));
        let camber = p.camber_out_rad();
        Self {
            m_kg: m,
            m_s_kg: m_s,
            i_x_kgm2: p.inertia_x_kgm2,
            i_y_kgm2: p.inertia_y_kgm2,
            i_z_kgm2: p.inertia_z_kgm2,
            l_f_m: l_f,
            l_r_m: l_r,
            half_track_m: [bf2, br2],
            h_cg_m: p.cog_height_m,
            u_lever_m: [-bf2, bf2, -br2, br2],
            w_lever_m: [l_f, l_f, -l_r, -l_r],
            roll_lever_m: [bf2, -bf2, br2, -br2],
            pitch_lever_m: [-l_fs, -l_fs, l_rs, l_rs],
            spring_static_m: [ds_f, ds_f, ds_r, ds_r],
            tire_static_m: [dt_f, dt_f, dt_r, dt_r],
            tire_stiffness_npm: [ct_f, ct_f, ct_r, ct_r],
            spring_npm: [c_f, c_f, c_r, c_r],
            damper_nspm: [d_f, d_f, d_r, d_r],
            half_antiroll_npm: [0.5 * p.antiroll_front_npm, 0.5 * p.antiroll_rear_npm],
            wheel_mass_kg: [m_tf, m_tf, m_tr, m_tr],
            wheel_weight_n: [m_tf * g, m_tf * g, m_tr * g, m_tr * g],
            radius_m: [r_f, r_f, r_r, r_r],
            roll_center: [p.roll_center_m / bf2, p.roll_center_m / br2],
            pitch_front: [p.pitch_center_accel_m / l_f, p.pitch_center_decel_m / l_f],
            pitch_rear: [p.pitch_center_accel_m / l_r, p.pitch_center_decel_m / l_r],
            c_rr: p.rolling_resistance_coefficient,
            sprung_weight_n: m_s * g,
            static_pitch_nm: m_s * g * (l_f - l_fs),
            toe_sin_cos,
            camber_rad: camber.map(|e| -e),
        }
    }
}
