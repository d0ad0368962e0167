//! One entry per model: its name, title, default step, manoeuvre defaults and the kind of
//! parameters it takes ([`Schema`]), and one constructor from those parameters
//! ([`Params::build`]). The CLI (`--model`, `gggv bench`), the page (through the wasm API's
//! `models()`) and the setup read their model list from here, so adding a model is one new
//! file plus one entry of [`MODELS`] (see the README's design notes).
//!
//! The registry sits between [`crate::maneuver`] and [`crate::setup`]: an entry names its
//! manoeuvre defaults, and a setup names its model through it. It never sees a `Setup`: the
//! setup turns itself into [`Params`], and the sweep builds the model from them.
//!
//! ```
//! use gggv::registry::{self, ModelVisitor, Params};
//! use gggv::model::{FrictionAxles, ValidationParams, VehicleModel};
//!
//! struct Mass;
//! impl ModelVisitor for Mass {
//!     type Output = f64;
//!     fn visit<M: VehicleModel + Clone + Send + Sync + 'static>(self, model: M) -> f64 {
//!         model.mass_kg() // `M` is the model's own type: no dispatch from here on
//!     }
//! }
//!
//! let entry = registry::find("validation").unwrap();
//! assert_eq!(entry.default_dt_s, 0.004);
//! let params = Params::Validation(ValidationParams::default());
//! assert_eq!(params.build(FrictionAxles::Both, Mass).unwrap(), 782.0);
//! ```

use serde::Serialize;

use crate::error::{Error, Result};
use crate::maneuver::{ManeuverSettings, Procedure};
use crate::model::ocd::{self, AeroModel, Ocd, OcdVisitor, TireModel};
use crate::model::{FrictionAxles, OcdParams, PointMassValidation, ValidationParams, VehicleModel};

/// The kind of parameters a model takes, and where a setup keeps them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "params", rename_all = "lowercase")]
pub enum Schema {
    /// [`ValidationParams`], the setup's `validation` table.
    Validation,
    /// [`OcdParams`] by their upstream keys: the setup's `ocd.set` over the built-in
    /// parameter set `base` ([`OcdParams::builtin`]), or, without a base, `ocd.set` alone (a
    /// set read from a file).
    Ocd {
        /// The built-in parameter set the overrides apply to.
        base: Option<&'static str>,
    },
}

/// One model gggv can sweep.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Entry {
    /// The `--model` name, also the setup's `model`.
    pub name: &'static str,
    /// What the page's model list shows.
    pub title: &'static str,
    /// The default integration step [s].
    pub default_dt_s: f64,
    /// The parameters it takes.
    #[serde(flatten)]
    pub schema: Schema,
    /// Whether `--model` and the page list it (`ocd-file` is reached by giving a file).
    pub listed: bool,
    /// Where a step longer than the default loses accuracy, if anywhere: what the CLI's and
    /// the page's dt warning read ([`Entry::coarse_step`]).
    pub step_limit: Option<StepLimit>,
    /// The model's changes to the gggv procedure's preset (see
    /// [`Entry::maneuver_defaults`]).
    #[serde(skip)]
    gggv_tuning: fn(&mut ManeuverSettings),
}

/// Where a model needs a step of at most `dt_max_s`: above `v_mps` or above `gz_mps2`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepLimit {
    /// The longest accurate step there [s].
    pub dt_max_s: f64,
    /// The speed above which the limit applies [m/s].
    pub v_mps: f64,
    /// The vertical acceleration g̃ above which the limit applies [m/s²].
    pub gz_mps2: f64,
}

/// The double-track model loses accuracy above 40 m/s, and under high vertical load, with
/// steps over 2 ms (spec §8.10; at g̃ = 14, 40 m/s, 4 ms it reports a false oversteer; about
/// 7 % yaw-rate error at 80 m/s with 4 ms: the README's step-size check).
pub const OCD_STEP_LIMIT: StepLimit = StepLimit {
    dt_max_s: 0.002,
    v_mps: 40.0,
    gz_mps2: 12.0,
};

/// gggv starts the PID at once on the validation model, which has no start-up transient (the
/// 0.1 s coast of the reference only costs a speed error the PID must recover).
fn validation_tuning(m: &mut ManeuverSettings) {
    m.speed.wait_s = 0.0;
}

/// The double-track model keeps the 0.1 s coast, which its lagged wheel speeds need to
/// settle. F_x errors matter less at its rounded envelope ends, and its tire and wheel modes
/// settle slowly to the last digits: 1e-3 changes a_y,max by < 1e-6 relative against 1e-5 at
/// a_x = 0, for 20 % fewer steps.
fn ocd_tuning(m: &mut ManeuverSettings) {
    m.settle.ax_tol_mps2 = 1e-3;
}

/// An OCD entry over a built-in parameter set (2 ms step: accurate to 80 m/s, see the
/// README's step-size check).
const fn ocd_builtin(name: &'static str, title: &'static str) -> Entry {
    Entry {
        name,
        title,
        default_dt_s: 0.002,
        schema: Schema::Ocd { base: Some(name) },
        listed: true,
        step_limit: Some(OCD_STEP_LIMIT),
        gggv_tuning: ocd_tuning,
    }
}

/// The validation model's entry (the default model).
pub const VALIDATION: Entry = Entry {
    name: "validation",
    title: "validation model (analytic circle)",
    default_dt_s: 0.004,
    schema: Schema::Validation,
    listed: true,
    step_limit: None,
    gggv_tuning: validation_tuning,
};

/// The model name of an OCD parameter set read from a file.
pub const OCD_FILE: &str = "ocd-file";

/// Every model, in the order `--model` and the page list them.
pub const MODELS: &[Entry] = &[
    VALIDATION,
    ocd_builtin("ocd-mf52", "double-track race car, MF 5.2 tires"),
    ocd_builtin(
        "ocd-mf-simple",
        "double-track race car, simple Magic Formula",
    ),
    ocd_builtin(
        "ocd-mf-simple-extended",
        "double-track race car, extended simple MF",
    ),
    ocd_builtin(
        "ocd-linear",
        "double-track race car, linear tires (diverges)",
    ),
    Entry {
        name: OCD_FILE,
        title: "double-track race car, parameters from a file",
        default_dt_s: 0.002,
        schema: Schema::Ocd { base: None },
        listed: false,
        step_limit: Some(OCD_STEP_LIMIT),
        gggv_tuning: ocd_tuning,
    },
];

/// The listed models (what `--model` accepts besides a file, and the page offers).
pub fn listed() -> impl Iterator<Item = &'static Entry> {
    MODELS.iter().filter(|e| e.listed)
}

/// The names of the listed models.
pub fn names() -> Vec<&'static str> {
    listed().map(|e| e.name).collect()
}

/// The model called `name`.
pub fn find(name: &str) -> Result<&'static Entry> {
    MODELS.iter().find(|e| e.name == name).ok_or_else(|| {
        Error::invalid(
            "model",
            name,
            format!(
                "allowed: {}, or the path of an OCD DOUBLE_TRACK .json file",
                names().join(", ")
            ),
        )
    })
}

impl Entry {
    /// The manoeuvre defaults for this model: the procedure's preset with the model's step,
    /// tuned by the model for the gggv procedure (the reference procedure stays as published).
    pub fn maneuver_defaults(&self, procedure: Procedure) -> ManeuverSettings {
        let mut m = ManeuverSettings::preset(procedure, self.default_dt_s);
        if procedure == Procedure::Gggv {
            (self.gggv_tuning)(&mut m);
        }
        m
    }

    /// The step limit that a run with step `dt_s` up to speed `v_max_mps` and vertical
    /// acceleration `gz_max_mps2` exceeds, if any: the one test behind the CLI's and the
    /// page's dt warning.
    pub fn coarse_step(&self, dt_s: f64, v_max_mps: f64, gz_max_mps2: f64) -> Option<StepLimit> {
        self.step_limit.filter(|l| {
            dt_s > l.dt_max_s + 1e-12 && (v_max_mps > l.v_mps || gz_max_mps2 > l.gz_mps2)
        })
    }

    /// Whether this is an OCD double-track model.
    pub fn is_ocd(&self) -> bool {
        matches!(self.schema, Schema::Ocd { .. })
    }
}

/// A model's parameters, of the kind its entry's [`Schema`] names.
#[derive(Clone, Debug, PartialEq)]
pub enum Params {
    /// For [`Schema::Validation`].
    Validation(ValidationParams),
    /// For [`Schema::Ocd`] (boxed: the MF52 tires alone are 400 numbers).
    Ocd(Box<OcdParams>),
}

/// Receives a model built by [`Params::build`] as its own type `M`, so what it does with it
/// (a whole QSS run, say) is compiled for that type, with no dispatch per step.
pub trait ModelVisitor {
    /// What the visitor makes of the model.
    type Output;
    /// Takes the built model.
    fn visit<M: VehicleModel + Clone + Send + Sync + 'static>(self, model: M) -> Self::Output;
}

/// Passes a built `Ocd<T, A>` on to a [`ModelVisitor`], with its friction axles set.
struct OcdWith<V> {
    axles: FrictionAxles,
    visitor: V,
}

impl<V: ModelVisitor> OcdVisitor for OcdWith<V> {
    type Output = V::Output;
    fn visit<T: TireModel, A: AeroModel>(self, mut model: Ocd<T, A>) -> V::Output {
        model.set_friction_axles(self.axles);
        self.visitor.visit(model)
    }
}

impl Params {
    /// Checks the parameters, and that the model can scale the friction of `axles` alone.
    pub fn validate(&self, axles: FrictionAxles) -> Result<()> {
        match self {
            Params::Validation(p) => {
                p.validate()?;
                if axles != FrictionAxles::Both {
                    return Err(Error::invalid(
                        "grid.mu_axles",
                        axles.as_str(),
                        "the validation model has one force circle, so μ scales it whole: use \
                         \"both\" (per-axle μ needs a double-track model)",
                    ));
                }
                Ok(())
            }
            Params::Ocd(p) => p.validate(),
        }
    }

    /// Refuses a speed below the slowest at which the model takes the virtual force that
    /// emulates a_x in full, where it has one ([`ocd::MIN_LOADED_SPEED_MPS`]), unless a_x is
    /// 0 (no virtual force): `v` is the setting `name`'s value, `v_min_run` its slowest run.
    pub fn check_loaded_speed(
        &self,
        name: &str,
        v: impl std::fmt::Display,
        v_min_run: f64,
        ax_zero: bool,
    ) -> Result<()> {
        let v_min = match self {
            Params::Validation(_) => None,
            Params::Ocd(_) => Some(ocd::MIN_LOADED_SPEED_MPS),
        };
        match v_min {
            Some(v_min) if v_min_run < v_min && !ax_zero => Err(Error::invalid(
                name,
                v,
                format!(
                    "the double-track model fades its external forces below v_x = 7 m/s (OCD \
                     spec §4.9), so the virtual force F_x,ext = −m·a_x that emulates a_x does not \
                     act in full there: speeds must be at least {v_min} m/s on this model where \
                     a_x ≠ 0"
                ),
            )),
            _ => Ok(()),
        }
    }

    /// Validates the parameters, builds the model (its friction scale μ applied to `axles`)
    /// and hands it to `visitor` as its own type: the one dispatch of a sweep.
    pub fn build<V: ModelVisitor>(&self, axles: FrictionAxles, visitor: V) -> Result<V::Output> {
        match self {
            Params::Validation(p) => Ok(visitor.visit(PointMassValidation::new(*p)?)),
            Params::Ocd(p) => ocd::build(p, OcdWith { axles, visitor }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_every_ocd_base_is_a_builtin_set() {
        for (i, e) in MODELS.iter().enumerate() {
            assert!(MODELS[..i].iter().all(|o| o.name != e.name), "{}", e.name);
            if let Schema::Ocd { base: Some(b) } = e.schema {
                assert!(OcdParams::builtin(b).is_some(), "{b}");
            }
        }
        for b in ocd::BUILTIN_NAMES {
            assert!(
                listed().any(|e| e.schema == Schema::Ocd { base: Some(b) }),
                "built-in set {b} has no registry entry"
            );
        }
        assert_eq!(names()[0], "validation");
        assert!(find("nope").unwrap_err().to_string().contains("ocd-mf52"));
    }

    #[test]
    fn entries_serialise_for_the_page() {
        let json = serde_json::to_value(find("ocd-mf52").unwrap()).unwrap();
        assert_eq!(
            json,
            serde_json::json!({
                "name": "ocd-mf52",
                "title": "double-track race car, MF 5.2 tires",
                "default_dt_s": 0.002,
                "params": "ocd",
                "base": "ocd-mf52",
                "listed": true,
                "step_limit": {"dt_max_s": 0.002, "v_mps": 40.0, "gz_mps2": 12.0},
            })
        );
        let json = serde_json::to_value(VALIDATION).unwrap();
        assert_eq!(json["params"], "validation");
        assert_eq!(json["step_limit"], serde_json::Value::Null);
    }

    /// The dt warning: only a double-track model, only a step over 2 ms, only above 40 m/s
    /// or g̃ = 12 m/s².
    #[test]
    fn coarse_steps_are_found_where_the_limit_applies() {
        let ocd = find("ocd-mf52").unwrap();
        assert_eq!(ocd.coarse_step(0.004, 50.0, 9.81), Some(OCD_STEP_LIMIT));
        assert_eq!(ocd.coarse_step(0.004, 40.0, 12.5), Some(OCD_STEP_LIMIT));
        assert_eq!(ocd.coarse_step(0.004, 40.0, 12.0), None);
        assert_eq!(ocd.coarse_step(0.002, 80.0, 20.0), None);
        assert_eq!(
            find("ocd-file").unwrap().coarse_step(0.003, 41.0, 9.81),
            Some(OCD_STEP_LIMIT)
        );
        assert_eq!(VALIDATION.coarse_step(0.01, 80.0, 20.0), None);
    }
}
