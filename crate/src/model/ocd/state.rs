//! The 33-dimensional state of the composed model (spec §1.2): vehicle dynamics (28), then
//! drivetrain (4), then steering actuator (1).

/// The state vector.
pub type State = nalgebra::SVector<f64, N>;

/// Dimension of the state.
pub const N: usize = 33;

/// CoG position X, inertial [m].
pub const X: usize = 0;
/// CoG position Y, inertial [m].
pub const Y: usize = 1;
/// Heave z of the sprung body from static equilibrium, up [m].
pub const Z: usize = 2;
/// Yaw angle ψ [rad].
pub const PSI: usize = 3;
/// Roll angle φ (positive: right side down) [rad].
pub const PHI: usize = 4;
/// Pitch angle θ (positive: nose down) [rad].
pub const THETA: usize = 5;
/// Body velocity v_x [m/s].
pub const VX: usize = 6;
/// Body velocity v_y [m/s].
pub const VY: usize = 7;
/// Heave rate ż [m/s].
pub const VZ: usize = 8;
/// Yaw rate r [rad/s].
pub const R: usize = 9;
/// Roll rate p [rad/s].
pub const P: usize = 10;
/// Pitch rate q [rad/s].
pub const Q: usize = 11;
/// First of the four wheel vertical positions z_w [m].
pub const ZW: usize = 12;
/// First of the four wheel vertical velocities [m/s].
pub const VZW: usize = 16;
/// First of the four relaxed longitudinal slips κ.
pub const KAPPA: usize = 20;
/// First of the four relaxed slip angles α (OCD sign) [rad].
pub const ALPHA: usize = 24;
/// First of the four wheel speeds ω [rad/s].
pub const OMEGA: usize = 28;
/// Steering actuator position δ [rad].
pub const DELTA: usize = 32;

/// The scale of each state's local integration error ([`crate::model::VehicleModel::step_with_error`]):
/// its size that matters for the outputs; ∞ for the positions and the yaw angle, which feed
/// nothing back.
pub const ERROR_SCALE: [f64; N] = [
    f64::INFINITY, // x
    f64::INFINITY, // y
    1e-3,          // z
    f64::INFINITY, // ψ
    1e-3,          // φ
    1e-3,          // θ
    1e-2,          // v_x
    1e-2,          // v_y
    1e-3,          // v_z
    1e-3,          // r
    1e-2,          // p
    1e-2,          // q
    1e-4,          // z_w FL
    1e-4,          // z_w FR
    1e-4,          // z_w RL
    1e-4,          // z_w RR
    1e-2,          // v_z,w FL
    1e-2,          // v_z,w FR
    1e-2,          // v_z,w RL
    1e-2,          // v_z,w RR
    1e-3,          // κ FL
    1e-3,          // κ FR
    1e-3,          // κ RL
    1e-3,          // κ RR
    1e-3,          // α FL
    1e-3,          // α FR
    1e-3,          // α RL
    1e-3,          // α RR
    1e-1,          // ω FL
    1e-1,          // ω FR
    1e-1,          // ω RL
    1e-1,          // ω RR
    1e-4,          // δ
];

/// Upstream state names, in state order (the keys after `initial_state.<submodel>.`).
pub const STATE_NAMES: [&str; N] = [
    "x_m",
    "y_m",
    "z_m",
    "psi_rad",
    "phi_rad",
    "theta_rad",
    "v_x_mps",
    "v_y_mps",
    "v_z_mps",
    "psi_dot_radps",
    "phi_dot_radps",
    "theta_dot_radps",
    "z_w_FL_m",
    "z_w_FR_m",
    "z_w_RL_m",
    "z_w_RR_m",
    "v_z_w_FL_mps",
    "v_z_w_FR_mps",
    "v_z_w_RL_mps",
    "v_z_w_RR_mps",
    "kappa_tire_FL",
    "kappa_tire_FR",
    "kappa_tire_RL",
    "kappa_tire_RR",
    "alpha_tire_FL",
    "alpha_tire_FR",
    "alpha_tire_RL",
    "alpha_tire_RR",
    "omega_FL_radps",
    "omega_FR_radps",
    "omega_RL_radps",
    "omega_RR_radps",
    "position_rad",
];

/// Index of a state by its upstream name.
pub fn index_of(name: &str) -> Option<usize> {
    STATE_NAMES.iter().position(|&n| n == name)
}
