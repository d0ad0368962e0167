//! Initial states from the parameter file (spec §1.2, §7.1; prefix `initial_state.`).

use super::schema::{Rule, Visitor};
use crate::model::ocd::state::{State, N, OMEGA, STATE_NAMES};

/// The initial value of every state, by its upstream key
/// `initial_state.<vehicle_dynamics|drivetrain|steering_actuator>.<state name>`.
///
/// [`crate::model::VehicleModel::reset`] does not use these (it starts from its own
/// [`crate::model::InitialState`]); [`crate::model::ocd::OcdModel::reset_to_params`] does.
#[derive(Clone, Debug, PartialEq)]
pub struct InitialStateParams {
    /// Values in state order (spec §1.2).
    pub values: [f64; N],
}

impl Default for InitialStateParams {
    fn default() -> Self {
        Self { values: [0.0; N] }
    }
}

impl InitialStateParams {
    /// The full key of state `i`.
    pub fn key(i: usize) -> String {
        let submodel = if i < OMEGA {
            "vehicle_dynamics"
        } else if i < N - 1 {
            "drivetrain"
        } else {
            "steering_actuator"
        };
        format!("initial_state.{submodel}.{}", STATE_NAMES[i])
    }

    /// Hands every value, with its full key, to `v`.
    pub fn visit(&mut self, v: &mut dyn Visitor) {
        for (i, value) in self.values.iter_mut().enumerate() {
            v.number(&Self::key(i), value, Rule::Finite);
        }
    }

    /// The values as a state vector.
    pub fn state(&self) -> State {
        State::from_column_slice(&self.values)
    }
}
