//! The black-box vehicle-model interface and the models behind it.
//!
//! The QSS driver sees a model only through [`VehicleModel`]: it sets [`Inputs`], calls
//! [`VehicleModel::step`], and reads [`Outputs`]. Nothing else about the model is used, so
//! any model that implements the trait (the paper's point) can be swept.

pub mod ocd;
pub mod validation;

pub use ocd::{OcdModel, OcdParams};
pub use validation::{PointMassValidation, ValidationParams};

/// Gravity of the model frame [m/s²], the one constant every model and the driver share:
/// the driver's F_z,ext emulates g̃ − `G_MPS2`.
pub const G_MPS2: f64 = 9.81;

/// Wheel order used everywhere: front-left, front-right, rear-left, rear-right.
pub const WHEELS: [&str; 4] = ["FL", "FR", "RL", "RR"];

/// The tires a friction scale μ applies to (`grid.mu_axles`); the others keep λ = 1.
///
/// Its names (`both`, `front`, `rear`) are serde's and strum's from one rule: [`FromStr`],
/// [`FrictionAxles::NAMES`] and `as_str` read the derived table.
///
/// [`FromStr`]: std::str::FromStr
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    serde::Serialize,
    serde::Deserialize,
    strum::IntoStaticStr,
    strum::VariantNames,
    strum::VariantArray,
)]
#[serde(rename_all = "lowercase")]
#[strum(serialize_all = "lowercase")]
pub enum FrictionAxles {
    /// All four tires (the default).
    #[default]
    Both,
    /// The front tires only.
    Front,
    /// The rear tires only.
    Rear,
}

impl FrictionAxles {
    /// The names `--mu-axles` and the setup accept.
    pub const NAMES: &'static [&'static str] = <Self as strum::VariantNames>::VARIANTS;

    /// The name of `self` (one of [`FrictionAxles::NAMES`]).
    pub fn as_str(self) -> &'static str {
        self.into()
    }

    /// The friction scale of each wheel (FL, FR, RL, RR) for an axle scale μ.
    pub fn wheel_scales(self, mu: f64) -> [f64; 4] {
        match self {
            FrictionAxles::Both => [mu; 4],
            FrictionAxles::Front => [mu, mu, 1.0, 1.0],
            FrictionAxles::Rear => [1.0, 1.0, mu, mu],
        }
    }
}

impl std::str::FromStr for FrictionAxles {
    type Err = crate::Error;

    fn from_str(s: &str) -> crate::Result<Self> {
        <Self as strum::VariantArray>::VARIANTS
            .iter()
            .copied()
            .find(|a| a.as_str() == s)
            .ok_or_else(|| {
                crate::Error::invalid(
                    "axles",
                    format!("{s:?}"),
                    format!("allowed: {}", FrictionAxles::NAMES.join(", ")),
                )
            })
    }
}

/// What the driver commands during one step (held constant over the step).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    /// Requested road-wheel steering angle δ [rad], positive turns left.
    pub steering_rad: f64,
    /// Drive (positive) or brake (negative) torque per wheel, FL, FR, RL, RR [N·m].
    pub wheel_torque_nm: [f64; 4],
    /// External force at the CoG along body x [N] (F_x,ext = −m·a_x, paper eq. 1).
    pub ext_force_x_n: f64,
    /// External force at the CoG along body z, z up [N] (F_z,ext = −m·(g̃ − 9.81)).
    pub ext_force_z_n: f64,
}

/// What the driver reads after a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    /// Body-frame velocity, forward [m/s].
    pub v_x_mps: f64,
    /// Body-frame velocity, left [m/s].
    pub v_y_mps: f64,
    /// Body-frame acceleration without gravity, forward [m/s²]; the net acceleration
    /// including the external force.
    pub a_x_mps2: f64,
    /// Body-frame acceleration without gravity, left [m/s²].
    pub a_y_mps2: f64,
    /// Yaw rate ψ̇ [rad/s], counter-clockwise seen from above.
    pub yaw_rate_radps: f64,
}

/// The state a run starts from: straight driving at `v_x_mps` with rolling wheels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialState {
    /// Forward speed [m/s].
    pub v_x_mps: f64,
    /// Wheel angular speeds FL, FR, RL, RR [rad/s] (v / r for rolling wheels).
    pub wheel_speed_radps: [f64; 4],
}

/// A vehicle model driven as a black box: set inputs, step by `dt`, read outputs.
///
/// `step` cannot fail; a model that diverges reports non-finite outputs and the driver marks
/// the run as failed. Implementations keep all their memory in `self`, so two runs never share
/// state. Models are `Clone`: a clone is a saved state, from which the stability search holds
/// the steering (nothing else of the model is read).
pub trait VehicleModel: Clone {
    /// Total mass m [kg], used for the external forces.
    fn mass_kg(&self) -> f64;
    /// Rolling radii (front, rear) [m], used to initialise the wheel speeds.
    fn rolling_radii_m(&self) -> (f64, f64);
    /// Puts the model into `initial`, everything else at rest / static equilibrium.
    fn reset(&mut self, initial: &InitialState);
    /// Scales the grip of every tire (or of the model's force limit) by `mu` > 0 for the
    /// following steps; 1 is the model as parametrised. The driver calls it once per run,
    /// right after [`VehicleModel::reset`], with the target's μ (`grid.mu`). The default
    /// ignores it: a model without a notion of friction gives the same limit for every μ, so
    /// a model that should honour a μ sweep must implement it.
    fn set_friction_scale(&mut self, _mu: f64) {}
    /// Whether each evaluation of the model's right-hand side may see the wheel speeds of the
    /// evaluation before it (`true`, upstream's order of evaluation, the model as specified)
    /// or must see those of the state it evaluates (`false`: the same equations without the
    /// one-stage lag, so the step converges to the model's continuous motion at the integrator's
    /// order). The driver calls it once per run with
    /// `maneuver.integration.lagged_wheel_speeds`. The default ignores it: a model without
    /// such a lag.
    fn set_wheel_speed_lag(&mut self, _lagged: bool) {}
    /// Sets the inputs for the following steps (zero-order hold).
    fn set_inputs(&mut self, inputs: &Inputs);
    /// Advances the model by `dt_s` seconds (one step of its integrator).
    fn step(&mut self, dt_s: f64);
    /// [`VehicleModel::step`] (the same bits), returning an estimate of the step's local
    /// error, scaled so that 1 is the model's own accuracy target: the driver calls it now and
    /// then and halves its substeps for the rest of the run while it passes
    /// `maneuver.integration.step_tol`. It catches what the stable step does not foresee (a spurious fixed point of a step too
    /// long for the model's state: the map stops while the model's derivative is not zero).
    /// The default, 0, is a model whose step needs no check.
    fn step_with_error(&mut self, dt_s: f64) -> f64 {
        self.step(dt_s);
        0.0
    }
    /// The longest step [s] at which the model's integration stays stable in its current
    /// state; the driver divides each control period into equal substeps of at most
    /// `maneuver.integration.substep_margin` times this. The default, ∞, never asks for
    /// substeps (a model whose integration is stable at any step gggv allows).
    fn stable_step_s(&mut self) -> f64 {
        f64::INFINITY
    }
    /// The outputs after the last step (or after `reset`).
    fn outputs(&self) -> Outputs;
    /// The wheel speeds ω (FL, FR, RL, RR) [rad/s], for a model that has wheels: the driver
    /// reads the wheels' slip from them to name a locked or spinning wheel. The default, `None`,
    /// is a model without wheels.
    fn wheel_speeds_radps(&self) -> Option<[f64; 4]> {
        None
    }
    /// Names (with units) of the extra signals [`VehicleModel::signals`] writes.
    fn signal_names(&self) -> &'static [&'static str] {
        &[]
    }
    /// Writes the extra inspection signals, in the order of `signal_names`, into `out`.
    fn signals(&self, _out: &mut [f64]) {}
}
