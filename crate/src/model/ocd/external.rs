//! `ExternalInfluences` of upstream (spec §1.3): forces, torques, wind and friction scales.

/// External influences, held constant over a step. Defaults: no force, torque or wind,
/// λ = 1 on every wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalInfluences {
    /// External force at the CoG, body frame, z up [N]. x and y fade in between 2 and 7 m/s
    /// (spec §4.9); z does not.
    pub force_n: [f64; 3],
    /// External torque, body frame [N m].
    pub torque_nm: [f64; 3],
    /// Air velocity in the body frame [m/s]; only x and y are used.
    pub wind_mps: [f64; 3],
    /// Friction (force) scale λ per wheel, FL, FR, RL, RR [–].
    pub lambda_mue: [f64; 4],
}

impl Default for ExternalInfluences {
    fn default() -> Self {
        Self {
            force_n: [0.0; 3],
            torque_nm: [0.0; 3],
            wind_mps: [0.0; 3],
            lambda_mue: [1.0; 4],
        }
    }
}
