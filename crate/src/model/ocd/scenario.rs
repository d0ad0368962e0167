//! The start of the spec's scenarios S1 and S2 (§10.3, §10.4), shared by the reference tests,
//! the step benchmark and the determinism tests.

use crate::model::{InitialState, Inputs, VehicleModel};

/// Puts `model` at the S1/S2 start: v_x = 20 m/s, all four ω = 20/0.3 rad/s, every other
/// state 0; inputs held from t = 0: `torque_rear_nm` on each rear wheel, `steering_rad`
/// requested (S1: 150 N m and 0.05 rad).
pub fn start_s1<M: VehicleModel>(model: &mut M, torque_rear_nm: f64, steering_rad: f64) {
    model.reset(&InitialState {
        v_x_mps: 20.0,
        wheel_speed_radps: [20.0 / 0.3; 4],
    });
    model.set_inputs(&Inputs {
        steering_rad,
        wheel_torque_nm: [0.0, 0.0, torque_rear_nm, torque_rear_nm],
        ..Inputs::default()
    });
}
