//! Open Car Dynamics (OCD) double-track vehicle model: WHEEL_TORQUE drivetrain + PT1
//! steering + DOUBLE_TRACK dynamics with one of four tire and two aero models, written from
//! `ocd-double-track-spec.md` (section numbers in the docs refer to it).
//!
//! [`build`] picks the tire/aero combination once, at construction, and hands the static
//! `Ocd<T, A>` (generic over both) to a visitor, so a whole run has no dispatch at all; a
//! sweep runs that type. [`OcdModel`] is the same model behind one virtual call, for tests and
//! tools that choose a parameter set by name.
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
pub mod lanes;
mod math;
mod model;
pub mod params;
pub mod scenario;
pub mod state;
pub mod steering;
pub mod table;
pub mod tire;

/// The slowest speed [m/s] at which a grid point with a_x ≠ 0 is run on the double-track
/// model: its external planar forces fade in between v_x = 2 and 7 m/s (spec §4.9, k_ls =
/// clamp(0.2 (v_x − 2), 0, 1)), so below 7 m/s the virtual force F_x,ext = −m·a_x that
/// emulates a_x acts only in part (60 % at v_x = 5: a run at a_x = −10 would be one at −6,
/// and MF52 at v = 5, g̃ = 4.9 holds a_y cosβ 1.45 m/s² there while at 7 and 9 m/s its wheels
/// lock). 7.5 m/s keeps v_x = v cosβ above 7 for |β| up to 0.36 rad.
pub const MIN_LOADED_SPEED_MPS: f64 = 7.5;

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

/// Receives the model [`build`] made, with its tire and aero types as type parameters, so
/// everything after the one `match` on the parameter kinds is static.
pub trait OcdVisitor {
    /// What the visitor makes of the model.
    type Output;
    /// Takes the built model.
    fn visit<T: TireModel, A: AeroModel>(self, model: Ocd<T, A>) -> Self::Output;
}

/// Validates `params`, builds `Ocd<T, A>` for the file's tire model `T` and aero model `A`,
/// and hands it to `visitor`. Its state is the file's `initial_state.*` until
/// [`VehicleModel::reset`] is called. This is the one place that turns parameter kinds into
/// types: a new tire or aero model adds one arm here.
pub fn build<V: OcdVisitor>(params: &OcdParams, visitor: V) -> Result<V::Output> {
    params.validate()?;
    Ok(match &params.tires {
        TireParams::Linear(t) => with_aero::<LinearTire, V>(params, t, visitor),
        TireParams::MfSimple(t) => with_aero::<MfSimpleTire, V>(params, t, visitor),
        TireParams::MfSimpleExtended(t) => with_aero::<MfSimpleExtendedTire, V>(params, t, visitor),
        TireParams::Mf52(t) => with_aero::<Mf52Tire, V>(params, t, visitor),
    })
}

/// The aero half of [`build`], for tires `T`.
fn with_aero<T: TireModel, V: OcdVisitor>(
    p: &OcdParams,
    tires: &[T::Params; 4],
    visitor: V,
) -> V::Output {
    let c = &p.aero.common;
    match &p.aero.model {
        AeroModelParams::Default(a) => {
            visitor.visit(Ocd::<T, _>::build(p, tires, DefaultAero::new(c, a)))
        }
        AeroModelParams::RideHeight(a) => {
            visitor.visit(Ocd::<T, _>::build(p, tires, RideHeightAero::new(c, a)))
        }
    }
}

/// An OCD model whose tire/aero combination is known only at run time: [`Ocd<T, A>`] behind
/// one virtual call per method, for tests and inspection that pick a parameter set by name.
/// A sweep does not use it: it builds the static `Ocd<T, A>` through [`build`] and runs the
/// whole manoeuvre on that type.
#[derive(Debug)]
pub struct OcdModel(Box<dyn DynOcd>);

impl Clone for OcdModel {
    fn clone(&self) -> Self {
        Self(self.0.clone_box())
    }
}

/// The object-safe face of `Ocd<T, A>` behind [`OcdModel`] (`VehicleModel` itself is not
/// object-safe once it requires `Clone`).
trait DynOcd: std::fmt::Debug + Send + Sync {
    fn clone_box(&self) -> Box<dyn DynOcd>;
    fn params(&self) -> &OcdParams;
    fn state(&self) -> &State;
    fn report(&self) -> &Report;
    fn external(&self) -> &ExternalInfluences;
    fn friction_axles(&self) -> FrictionAxles;
    fn set_friction_axles(&mut self, axles: FrictionAxles);
    fn set_external(&mut self, ext: &ExternalInfluences);
    fn reset_to_state(&mut self, x: &State);
    fn reset_to_params(&mut self);
    fn derivative(&self, x: &State) -> State;
    fn mass_kg(&self) -> f64;
    fn rolling_radii_m(&self) -> (f64, f64);
    fn reset(&mut self, initial: &InitialState);
    fn set_friction_scale(&mut self, mu: f64);
    fn set_wheel_speed_lag(&mut self, lagged: bool);
    fn set_inputs(&mut self, inputs: &Inputs);
    fn step(&mut self, dt_s: f64);
    fn stable_step_s(&mut self) -> f64;
    fn step_with_error(&mut self, dt_s: f64) -> f64;
    fn wheel_speeds_radps(&self) -> Option<[f64; 4]>;
    fn outputs(&self) -> Outputs;
    fn signals(&self, out: &mut [f64]);
}

impl<T: TireModel, A: AeroModel> DynOcd for Ocd<T, A> {
    fn clone_box(&self) -> Box<dyn DynOcd> {
        Box::new(self.clone())
    }
    fn params(&self) -> &OcdParams {
        Ocd::params(self)
    }
    fn state(&self) -> &State {
        Ocd::state(self)
    }
    fn report(&self) -> &Report {
        Ocd::report(self)
    }
    fn external(&self) -> &ExternalInfluences {
        Ocd::external(self)
    }
    fn friction_axles(&self) -> FrictionAxles {
        Ocd::friction_axles(self)
    }
    fn set_friction_axles(&mut self, axles: FrictionAxles) {
        Ocd::set_friction_axles(self, axles)
    }
    fn set_external(&mut self, ext: &ExternalInfluences) {
        Ocd::set_external(self, ext)
    }
    fn reset_to_state(&mut self, x: &State) {
        Ocd::reset_to_state(self, x)
    }
    fn reset_to_params(&mut self) {
        Ocd::reset_to_params(self)
    }
    fn derivative(&self, x: &State) -> State {
        Ocd::derivative(self, x)
    }
    fn mass_kg(&self) -> f64 {
        VehicleModel::mass_kg(self)
    }
    fn rolling_radii_m(&self) -> (f64, f64) {
        VehicleModel::rolling_radii_m(self)
    }
    fn reset(&mut self, initial: &InitialState) {
        VehicleModel::reset(self, initial)
    }
    fn set_friction_scale(&mut self, mu: f64) {
        VehicleModel::set_friction_scale(self, mu)
    }
    fn set_wheel_speed_lag(&mut self, lagged: bool) {
        VehicleModel::set_wheel_speed_lag(self, lagged)
    }
    fn set_inputs(&mut self, inputs: &Inputs) {
        VehicleModel::set_inputs(self, inputs)
    }
    fn step(&mut self, dt_s: f64) {
        VehicleModel::step(self, dt_s)
    }
    fn stable_step_s(&mut self) -> f64 {
        VehicleModel::stable_step_s(self)
    }
    fn step_with_error(&mut self, dt_s: f64) -> f64 {
        VehicleModel::step_with_error(self, dt_s)
    }
    fn wheel_speeds_radps(&self) -> Option<[f64; 4]> {
        VehicleModel::wheel_speeds_radps(self)
    }
    fn outputs(&self) -> Outputs {
        VehicleModel::outputs(self)
    }
    fn signals(&self, out: &mut [f64]) {
        VehicleModel::signals(self, out)
    }
}

/// [`build`]'s visitor that puts the static model behind [`OcdModel`].
struct Boxed;

impl OcdVisitor for Boxed {
    type Output = OcdModel;
    fn visit<T: TireModel, A: AeroModel>(self, model: Ocd<T, A>) -> OcdModel {
        OcdModel(Box::new(model))
    }
}

impl OcdModel {
    /// Validates `params` and builds the model. Its state is the file's `initial_state.*`
    /// until [`VehicleModel::reset`] is called.
    pub fn new(params: &OcdParams) -> Result<Self> {
        build(params, Boxed)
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
        self.0.params()
    }

    /// The state x (spec §1.2) after the last step.
    pub fn state(&self) -> &State {
        self.0.state()
    }

    /// What the last (6th) stage evaluation reported (spec §1.5, §4.11).
    pub fn report(&self) -> &Report {
        self.0.report()
    }

    /// The external influences in use.
    pub fn external(&self) -> &ExternalInfluences {
        self.0.external()
    }

    /// The tires a friction scale μ applies to.
    pub fn friction_axles(&self) -> FrictionAxles {
        self.0.friction_axles()
    }

    /// Chooses the tires a friction scale μ applies to (the others keep λ = 1).
    pub fn set_friction_axles(&mut self, axles: FrictionAxles) {
        self.0.set_friction_axles(axles)
    }

    /// Sets every external influence (force, torque, wind, λ); `set_inputs` later
    /// overwrites only the force's x and z.
    pub fn set_external(&mut self, ext: &ExternalInfluences) {
        self.0.set_external(ext)
    }

    /// Puts the model into the state `x`, with Ω^lag = 0 as upstream.
    pub fn reset_to_state(&mut self, x: &State) {
        self.0.reset_to_state(x)
    }

    /// Puts the model into the file's `initial_state.*`.
    pub fn reset_to_params(&mut self) {
        self.0.reset_to_params()
    }

    /// The continuous right-hand side f(x) under the current inputs, without the wheel-speed
    /// lag ([`Ocd::derivative`]).
    pub fn derivative(&self, x: &State) -> State {
        self.0.derivative(x)
    }
}

/// Names of the inspection signals of [`Ocd`] (stage-6 values unless noted).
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
        self.0.mass_kg()
    }

    fn rolling_radii_m(&self) -> (f64, f64) {
        self.0.rolling_radii_m()
    }

    fn reset(&mut self, initial: &InitialState) {
        self.0.reset(initial)
    }

    /// As [`Ocd`]'s: μ becomes λ on the tires of [`OcdModel::friction_axles`].
    fn set_friction_scale(&mut self, mu: f64) {
        self.0.set_friction_scale(mu)
    }

    fn set_wheel_speed_lag(&mut self, lagged: bool) {
        self.0.set_wheel_speed_lag(lagged)
    }

    fn set_inputs(&mut self, inputs: &Inputs) {
        self.0.set_inputs(inputs)
    }

    fn step(&mut self, dt_s: f64) {
        self.0.step(dt_s)
    }

    fn stable_step_s(&mut self) -> f64 {
        self.0.stable_step_s()
    }

    fn step_with_error(&mut self, dt_s: f64) -> f64 {
        self.0.step_with_error(dt_s)
    }

    fn wheel_speeds_radps(&self) -> Option<[f64; 4]> {
        self.0.wheel_speeds_radps()
    }

    fn outputs(&self) -> Outputs {
        self.0.outputs()
    }

    fn signal_names(&self) -> &'static [&'static str] {
        &SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [f64]) {
        self.0.signals(out)
    }
}
