//! Parameters of the double-track vehicle dynamics (spec §4.1, §7.2).

use crate::model::ocd::params::schema::ocd_params;

/// Key prefix of the vehicle-dynamics parameters.
pub const VD_PREFIX: &str = "vehicle_dynamics_double_track.";

ocd_params! {
    /// Parameters of the DOUBLE_TRACK vehicle dynamics (spec §4.1, §7.2; prefix
    /// `vehicle_dynamics_double_track.`). Aero and tire parameters are separate.
    pub struct DoubleTrackParams {
        /// Total mass m, including the four wheels [kg].
        mass_vehicle_kg: f64 = "mass_vehicle_kg", Positive;
        /// Unsprung mass of one front wheel m_t,f [kg].
        mass_wheel_front_kg: f64 = "mass_wheel_kg.front", Positive;
        /// Unsprung mass of one rear wheel m_t,r [kg].
        mass_wheel_rear_kg: f64 = "mass_wheel_kg.rear", Positive;
        /// Roll inertia I_x [kg m²].
        inertia_x_kgm2: f64 = "moment_of_inertia_kgpm2.x", Positive;
        /// Pitch inertia I_y [kg m²].
        inertia_y_kgm2: f64 = "moment_of_inertia_kgpm2.y", Positive;
        /// Yaw inertia I_z [kg m²].
        inertia_z_kgm2: f64 = "moment_of_inertia_kgpm2.z", Positive;
        /// Wheelbase l [m].
        wheelbase_m: f64 = "wheelbase_m", Positive;
        /// Front track width b_f [m].
        track_front_m: f64 = "track_width_m.front", Positive;
        /// Rear track width b_r [m].
        track_rear_m: f64 = "track_width_m.rear", Positive;
        /// CoG to front axle l_f [m].
        cog_to_front_axle_m: f64 = "cog.distance_from_front_axle_m", Positive;
        /// CoG height h_cg [m].
        cog_height_m: f64 = "cog.height_m", Finite;
        /// Pitch-centre height h_pc,a [m] (see §4.6 for the branch rule).
        pitch_center_accel_m: f64 = "suspension.pitch_center_height_m.accel", Finite;
        /// Pitch-centre height h_pc,d [m].
        pitch_center_decel_m: f64 = "suspension.pitch_center_height_m.decel", Finite;
        /// Roll-centre height h_rc, both axles [m].
        roll_center_m: f64 = "suspension.roll_center_height_m", Finite;
        /// Front spring rate c_f at half track [N/m].
        spring_front_npm: f64 = "suspension.vehicle_spring_stiffness_Npm.front", Positive;
        /// Rear spring rate c_r at half track [N/m].
        spring_rear_npm: f64 = "suspension.vehicle_spring_stiffness_Npm.rear", Positive;
        /// Front damper rate d_f [N s/m].
        damper_front_nspm: f64 = "suspension.vehicle_damper_coefficient_Nspm.front", NonNegative;
        /// Rear damper rate d_r [N s/m].
        damper_rear_nspm: f64 = "suspension.vehicle_damper_coefficient_Nspm.rear", NonNegative;
        /// Front anti-roll bar rate c_ar,f [N/m].
        antiroll_front_npm: f64 = "suspension.antirollbar_virtual_spring_stiffness_Npm.front", NonNegative;
        /// Rear anti-roll bar rate c_ar,r [N/m].
        antiroll_rear_npm: f64 = "suspension.antirollbar_virtual_spring_stiffness_Npm.rear", NonNegative;
        /// Static toe-out τ, front left [rad].
        toe_out_fl_rad: f64 = "suspension.toe_out_rad.front_left", Finite;
        /// Static toe-out τ, front right [rad].
        toe_out_fr_rad: f64 = "suspension.toe_out_rad.front_right", Finite;
        /// Static toe-out τ, rear left [rad].
        toe_out_rl_rad: f64 = "suspension.toe_out_rad.rear_left", Finite;
        /// Static toe-out τ, rear right [rad].
        toe_out_rr_rad: f64 = "suspension.toe_out_rad.rear_right", Finite;
        /// Static camber-out ε, front left [rad].
        camber_out_fl_rad: f64 = "suspension.camber_out_rad.front_left", Finite;
        /// Static camber-out ε, front right [rad].
        camber_out_fr_rad: f64 = "suspension.camber_out_rad.front_right", Finite;
        /// Static camber-out ε, rear left [rad].
        camber_out_rl_rad: f64 = "suspension.camber_out_rad.rear_left", Finite;
        /// Static camber-out ε, rear right [rad].
        camber_out_rr_rad: f64 = "suspension.camber_out_rad.rear_right", Finite;
        /// Front rolling radius r_f [m].
        rolling_radius_front_m: f64 = "tire.rolling_radius_m.front", Positive;
        /// Rear rolling radius r_r [m].
        rolling_radius_rear_m: f64 = "tire.rolling_radius_m.rear", Positive;
        /// Radius-scale table breakpoints: body v_x [m/s].
        radius_scale_velocity_mps: Vec<f64> = "tire.rolling_radius_m.velocity_scaling.velocity_points_mps", Breakpoints;
        /// Radius-scale table values [–].
        radius_scale_factors: Vec<f64> = "tire.rolling_radius_m.velocity_scaling.factors", PositiveValues;
        /// Rolling-resistance coefficient c_rr = F_rr/F_z [–].
        rolling_resistance_coefficient: f64 = "tire.rolling_resistance_coefficient", NonNegative;
        /// Front vertical tire stiffness c_t,f [N/m].
        tire_stiffness_front_npm: f64 = "tire.spring_stiffness_Npm.front", Positive;
        /// Rear vertical tire stiffness c_t,r [N/m].
        tire_stiffness_rear_npm: f64 = "tire.spring_stiffness_Npm.rear", Positive;
    }
}

impl DoubleTrackParams {
    /// Toe-out per wheel, FL, FR, RL, RR [rad].
    pub fn toe_out_rad(&self) -> [f64; 4] {
        [
            self.toe_out_fl_rad,
            self.toe_out_fr_rad,
            self.toe_out_rl_rad,
            self.toe_out_rr_rad,
        ]
    }

    /// Camber-out per wheel, FL, FR, RL, RR [rad].
    pub fn camber_out_rad(&self) -> [f64; 4] {
        [
            self.camber_out_fl_rad,
            self.camber_out_fr_rad,
            self.camber_out_rl_rad,
            self.camber_out_rr_rad,
        ]
    }
}
