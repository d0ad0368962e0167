//! Open Car Dynamics (OCD) double-track vehicle model: WHEEL_TORQUE drivetrain + PT1
//! steering + DOUBLE_TRACK dynamics with one of four tire and two aero models, written from
//! `ocd-double-track-spec.md` (section numbers in the docs refer to it).
//!
//! [`OcdModel`] picks the tire/aero combination once, at construction; inside a step every
//! call is static (`Ocd<T, A>` is generic over both), so there is no virtual call per tire.
//!
//! ```
//! use gggv::model::ocd::{OcdModel, OcdParams};
//! use gggv::model::{InitialState, VehicleModel};
//!
//! let mut params = OcdParams::builtin("ocd-mf52").unwrap();
//! params.set("vehicle_dynamics_double_track.z.tire_model.*.LMUY", "1.0").unwrap();
//! let mut model = OcdModel::new(&params).unwrap();
//! model.reset(&InitialState { v_x_mps: 20.0, wheel_speed_radps: [20.0 / 0.3; 4] });
//! model.step(0.0008);
//! // The start-up transient of the lagged wheel speeds (spec §8.1): a_x ≈ −14.7 m/s².
//! assert!(model.outputs().a_x_mps2 < -14.0);
//! assert!(model.state()[gggv::model::ocd::state::VX] < 20.0);
//! ```

pub mod aero;
pub mod double_track;
pub mod drivetrain;
pub mod external;
mod math;
mod model;
pub mod params;
pub mod state;
pub mod steering;
pub mod table;
pub mod tire;

pub use aero::{AeroKind, AeroModel, DefaultAero, RideHeightAero};
pub use external::ExternalInfluences;
pub use model::{Ocd, Report};
pub use params::{OcdParams, BUILTIN_NAMES};
pub use state::State;
pub use tire::{LinearTire, Mf52Tire, MfSimpleExtendedTire, MfSimpleTire, TireKind, TireModel};

use aero::AeroModelParams;
use tire::TireParams;

use crate::error::{Error, Result};
use crate::model::{FrictionAxles, InitialState, Inputs, Outputs, VehicleModel};

/// The composed OCD model with its tire/aero combination chosen at construction.
#[derive(Clone, Debug)]
pub enum OcdModel {
    /// LINEAR tires, DEFAULT aero.
    LinearDefault(Box<Ocd<LinearTire, DefaultAero>>),
    /// LINEAR tires, RIDE_HEIGHT aero.
    LinearRideHeight(Box<Ocd<LinearTire, RideHeightAero>>),
    /// MF_SIMPLE tires, DEFAULT aero.
    MfSimpleDefault(Box<Ocd<MfSimpleTire, DefaultAero>>),
    /// MF_SIMPLE tires, RIDE_HEIGHT aero.
    MfSimpleRideHeight(Box<Ocd<MfSimpleTire, RideHeightAero>>),
    /// MF_SIMPLE_EXTENDED tires, DEFAULT aero.
    MfSimpleExtendedDefault(Box<Ocd<MfSimpleExtendedTire, DefaultAero>>),
    /// MF_SIMPLE_EXTENDED tires, RIDE_HEIGHT aero.
    MfSimpleExtendedRideHeight(Box<Ocd<MfSimpleExtendedTire, RideHeightAero>>),
    /// MF52 tires, DEFAULT aero.
    Mf52Default(Box<Ocd<Mf52Tire, DefaultAero>>),
    /// MF52 tires, RIDE_HEIGHT aero.
    Mf52RideHeight(Box<Ocd<Mf52Tire, RideHeightAero>>),
}

/// Runs `$body` with `$m` bound to the inner `Ocd<T, A>` of every variant.
macro_rules! dispatch {
    ($self:expr, $m:ident => $body:expr) => {
        match $self {
            OcdModel::LinearDefault($m) => $body,
            OcdModel::LinearRideHeight($m) => $body,
            OcdModel::MfSimpleDefault($m) => $body,
            OcdModel::MfSimpleRideHeight($m) => $body,
            OcdModel::MfSimpleExtendedDefault($m) => $body,
            OcdModel::MfSimpleExtendedRideHeight($m) => $body,
            OcdModel::Mf52Default($m) => $body,
            OcdModel::Mf52RideHeight($m) => $body,
        }
    };
}

impl OcdModel {
    /// Validates `params` and builds the model. Its state is the file's `initial_state.*`
    /// until [`VehicleModel::reset`] is called.
    pub fn new(params: &OcdParams) -> Result<Self> {
        params.validate()?;
        let p = params;
        let c = &p.aero.common;
        Ok(match (&p.tires, &p.aero.model) {
            (TireParams::Linear(t), AeroModelParams::Default(a)) => {
                Self::LinearDefault(Box::new(Ocd::build(p, t, DefaultAero::new(c, a))))
            }
            (TireParams::Linear(t), AeroModelParams::RideHeight(a)) => {
                Self::LinearRideHeight(Box::new(Ocd::build(p, t, RideHeightAero::new(c, a))))
            }
            (TireParams::MfSimple(t), AeroModelParams::Default(a)) => {
                Self::MfSimpleDefault(Box::new(Ocd::build(p, t, DefaultAero::new(c, a))))
            }
            (TireParams::MfSimple(t), AeroModelParams::RideHeight(a)) => {
                Self::MfSimpleRideHeight(Box::new(Ocd::build(p, t, RideHeightAero::new(c, a))))
            }
            (TireParams::MfSimpleExtended(t), AeroModelParams::Default(a)) => {
                Self::MfSimpleExtendedDefault(Box::new(Ocd::build(p, t, DefaultAero::new(c, a))))
            }
            (TireParams::MfSimpleExtended(t), AeroModelParams::RideHeight(a)) => {
                Self::MfSimpleExtendedRideHeight(Box::new(Ocd::build(
                    p,
                    t,
                    RideHeightAero::new(c, a),
                )))
            }
            (TireParams::Mf52(t), AeroModelParams::Default(a)) => {
                Self::Mf52Default(Box::new(Ocd::build(p, t, DefaultAero::new(c, a))))
            }
            (TireParams::Mf52(t), AeroModelParams::RideHeight(a)) => {
                Self::Mf52RideHeight(Box::new(Ocd::build(p, t, RideHeightAero::new(c, a))))
            }
        })
    }

    /// The model of a built-in parameter set (see [`BUILTIN_NAMES`]).
    pub fn builtin(name: &str) -> Result<Self> {
        let params = OcdParams::builtin(name).ok_or_else(|| {
            Error::invalid(
                "model",
                name,
                format!("allowed: {}", BUILTIN_NAMES.join(", ")),
            )
        })?;
        Self::new(&params)
    }

    /// The parameters the model was built from.
    pub fn params(&self) -> &OcdParams {
        dispatch!(self, m => m.params())
    }

    /// The state x (spec §1.2) after the last step.
    pub fn state(&self) -> &State {
        dispatch!(self, m => m.state())
    }

    /// What the last (6th) stage evaluation reported (spec §1.5, §4.11).
    pub fn report(&self) -> &Report {
        dispatch!(self, m => m.report())
    }

    /// The external influences in use.
    pub fn external(&self) -> &ExternalInfluences {
        dispatch!(self, m => m.external())
    }

    /// The tires a friction scale μ applies to.
    pub fn friction_axles(&self) -> FrictionAxles {
        dispatch!(self, m => m.friction_axles())
    }

    /// Chooses the tires a friction scale μ applies to (the others keep λ = 1).
    pub fn set_friction_axles(&mut self, axles: FrictionAxles) {
        dispatch!(self, m => m.set_friction_axles(axles))
    }

    /// Sets every external influence (force, torque, wind, λ); `set_inputs` later
    /// overwrites only the force's x and z.
    pub fn set_external(&mut self, ext: &ExternalInfluences) {
        dispatch!(self, m => m.set_external(ext))
    }

    /// Puts the model into the state `x`, with Ω^lag = 0 as upstream.
    pub fn reset_to_state(&mut self, x: &State) {
        dispatch!(self, m => m.reset_to_state(x))
    }

    /// Puts the model into the file's `initial_state.*`.
    pub fn reset_to_params(&mut self) {
        dispatch!(self, m => m.reset_to_params())
    }
}

/// Names of the inspection signals of [`OcdModel`] (stage-6 values unless noted).
pub const SIGNAL_NAMES: [&str; 33] = [
    "fz_FL_N",
    "fz_FR_N",
    "fz_RL_N",
    "fz_RR_N",
    "fx_tire_FL_N",
    "fx_tire_FR_N",
    "fx_tire_RL_N",
    "fx_tire_RR_N",
    "fy_tire_FL_N",
    "fy_tire_FR_N",
    "fy_tire_RL_N",
    "fy_tire_RR_N",
    "kappa_FL",
    "kappa_FR",
    "kappa_RL",
    "kappa_RR",
    "alpha_FL_rad",
    "alpha_FR_rad",
    "alpha_RL_rad",
    "alpha_RR_rad",
    "omega_FL_radps",
    "omega_FR_radps",
    "omega_RL_radps",
    "omega_RR_radps",
    "load_torque_FL_Nm",
    "load_torque_FR_Nm",
    "load_torque_RL_Nm",
    "load_torque_RR_Nm",
    "steering_state_rad",
    "steering_wheel_angle_rad",
    "heave_m (state)",
    "roll_rad (state)",
    "pitch_rad (state)",
];

impl VehicleModel for OcdModel {
    fn mass_kg(&self) -> f64 {
        self.params().vehicle.mass_vehicle_kg
    }

    fn rolling_radii_m(&self) -> (f64, f64) {
        let v = &self.params().vehicle;
        (v.rolling_radius_front_m, v.rolling_radius_rear_m)
    }

    fn reset(&mut self, initial: &InitialState) {
        dispatch!(self, m => m.reset(initial))
    }

    /// μ becomes λ (`lambda_mue`) on the tires of [`OcdModel::friction_axles`] (all four by
    /// default), 1 on the others; the other external influences stay.
    fn set_friction_scale(&mut self, mu: f64) {
        let mut ext = *self.external();
        ext.lambda_mue = self.friction_axles().wheel_scales(mu);
        self.set_external(&ext);
    }

    fn set_inputs(&mut self, inputs: &Inputs) {
        dispatch!(self, m => m.set_inputs(inputs))
    }

    fn step(&mut self, dt_s: f64) {
        dispatch!(self, m => m.step(dt_s))
    }

    fn outputs(&self) -> Outputs {
        dispatch!(self, m => m.outputs())
    }

    fn signal_names(&self) -> &'static [&'static str] {
        &SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [f64]) {
        let r = self.report();
        let d = &r.dynamics;
        let x = self.state();
        let groups = [
            d.fz_n,
            d.fx_tire_n,
            d.fy_tire_n,
            d.kappa,
            d.alpha_rad,
            r.wheel_speed_radps,
            d.load_torque_nm,
        ];
        for (g, values) in groups.iter().enumerate() {
            out[4 * g..4 * g + 4].copy_from_slice(values);
        }
        out[28] = r.steering_state_rad;
        out[29] = r.steering_wheel_angle_rad;
        out[30] = x[state::Z];
        out[31] = x[state::PHI];
        out[32] = x[state::THETA];
    }
}
