//! The parameters of the composed OCD model (spec §7): loading from the upstream JSON files,
//! validation, overrides by key, and the built-in sets.
//!
//! A file is a flat JSON object of `"dotted.key": value` pairs. The tire and aero model are
//! recognised from the keys; every key of that combination must be present with the right
//! type, and no other key may appear. Every error names the key.

mod builtin;
mod initial;
mod json;
pub(crate) mod schema;

use serde_json::{Map, Value};

pub use builtin::BUILTIN_NAMES;
pub use initial::InitialStateParams;
pub use schema::Rule;

use super::aero::{AeroKind, AeroModelParams, AeroParams, AERO_PREFIX};
use super::double_track::{DoubleTrackParams, VD_PREFIX};
use super::drivetrain::DrivetrainParams;
use super::steering::SteeringParams;
use super::tire::{TireKind, TireParams, TIRE_WHEEL_NAMES};
use crate::error::{Error, Result};
use schema::{check_number, Checker, KeyLister, Setter, Visitor};

/// Every parameter of WHEEL_TORQUE + PT1 + DOUBLE_TRACK with one tire and one aero model.
#[derive(Clone, Debug, PartialEq)]
pub struct OcdParams {
    /// Upstream's DoPri step h [s] (`integration_step_size_s`, §1.5). The trait's
    /// `step(dt)` uses its own `dt`; this is the value a caller should pass by default.
    pub integration_step_size_s: f64,
    /// `initial_state.*` (§1.2).
    pub initial_state: InitialStateParams,
    /// `drivetrain.*` (§3).
    pub drivetrain: DrivetrainParams,
    /// `steering_actuator.*` (§2).
    pub steering: SteeringParams,
    /// `vehicle_dynamics_double_track.*` without aero and tires (§4, §7.2).
    pub vehicle: DoubleTrackParams,
    /// `vehicle_dynamics_double_track.aerodynamics.*` (§6, §7.3).
    pub aero: AeroParams,
    /// `vehicle_dynamics_double_track.z.tire_model.<wheel>.*` (§5, §7.4).
    pub tires: TireParams,
}

impl OcdParams {
    /// Empty parameters of one model combination, to be filled by a visitor.
    fn blank(tire: TireKind, aero: AeroKind) -> Self {
        Self {
            integration_step_size_s: 0.0,
            initial_state: InitialStateParams::default(),
            drivetrain: DrivetrainParams::default(),
            steering: SteeringParams::default(),
            vehicle: DoubleTrackParams::default(),
            aero: AeroParams::blank(aero),
            tires: TireParams::blank(tire),
        }
    }

    /// Hands every field, with its full key, to `v`.
    pub(crate) fn visit(&mut self, v: &mut dyn Visitor) {
        v.number(
            "integration_step_size_s",
            &mut self.integration_step_size_s,
            Rule::Positive,
        );
        self.initial_state.visit(v);
        self.drivetrain.visit("drivetrain.", v);
        self.steering.visit("steering_actuator.", v);
        self.vehicle.visit(VD_PREFIX, v);
        self.aero.visit(v);
        self.tires.visit(v);
    }

    /// The tire model.
    pub fn tire_kind(&self) -> TireKind {
        self.tires.kind()
    }

    /// The aero model.
    pub fn aero_kind(&self) -> AeroKind {
        self.aero.kind()
    }

    /// `TIRE/AERO`, e.g. `MF52/DEFAULT`.
    pub fn model_name(&self) -> String {
        format!("{}/{}", self.tire_kind().name(), self.aero_kind().name())
    }

    /// Every key of these parameters, in a fixed order.
    pub fn keys(&self) -> Vec<String> {
        let mut lister = KeyLister::default();
        self.clone().visit(&mut lister);
        lister.keys
    }

    /// Checks every value (finite, positive where physics needs it, tables increasing and of
    /// equal length, sprung mass > 0, l_f < l). The error names the key.
    pub fn validate(&self) -> Result<()> {
        let mut checker = Checker::default();
        self.clone().visit(&mut checker);
        if let Some(e) = checker.error {
            return Err(e);
        }
        let v = &self.vehicle;
        let wheels = 2.0 * v.mass_wheel_front_kg + 2.0 * v.mass_wheel_rear_kg;
        if v.mass_vehicle_kg <= wheels {
            return Err(Error::invalid(
                format!("{VD_PREFIX}mass_vehicle_kg"),
                v.mass_vehicle_kg,
                format!(
                    "must exceed the four wheel masses (2·mass_wheel_kg.front + \
                     2·mass_wheel_kg.rear = {wheels}) so the sprung mass is > 0"
                ),
            ));
        }
        if v.cog_to_front_axle_m >= v.wheelbase_m {
            return Err(Error::invalid(
                format!("{VD_PREFIX}cog.distance_from_front_axle_m"),
                v.cog_to_front_axle_m,
                format!("must be < wheelbase_m = {}", v.wheelbase_m),
            ));
        }
        same_length(
            &format!("{VD_PREFIX}tire.rolling_radius_m.velocity_scaling."),
            ("velocity_points_mps", &v.radius_scale_velocity_mps),
            ("factors", &v.radius_scale_factors),
        )?;
        if let AeroModelParams::Default(a) = &self.aero.model {
            same_length(
                &format!("{AERO_PREFIX}c_l_velocity_scaling."),
                ("vel_mps", &a.c_l_velocity_scaling_vel_mps),
                ("delta_c_l", &a.c_l_velocity_scaling_delta_c_l),
            )?;
            same_length(
                &format!("{AERO_PREFIX}pitch_aero_center_translation."),
                ("pitch_rad", &a.pitch_aero_center_translation_pitch_rad),
                (
                    "aero_center_translation_m",
                    &a.pitch_aero_center_translation_m,
                ),
            )?;
        }
        check_number(
            "integration_step_size_s",
            self.integration_step_size_s,
            Rule::Positive,
        )
    }

    /// Reads an upstream OCD parameter file (a flat JSON object). `source_name` (the file
    /// name) goes into error messages.
    pub fn from_json_str(text: &str, source_name: &str) -> Result<Self> {
        let config = |message: String| Error::Config {
            source_name: source_name.to_string(),
            message,
        };
        let map: Map<String, Value> = serde_json::from_str(text).map_err(|e| {
            config(format!(
                "not a JSON object of OCD parameters ({e}); expected \"key\": value pairs"
            ))
        })?;
        Self::from_map(map).map_err(|e| match e {
            Error::Config { message, .. } => config(message),
            other => config(other.to_string()),
        })
    }

    /// Reads parameters from a parsed flat JSON object (see [`OcdParams::from_json_str`]).
    pub fn from_map(mut map: Map<String, Value>) -> Result<Self> {
        let config = |message: String| Error::Config {
            source_name: "OCD parameters".to_string(),
            message,
        };
        if let Some(key) = map
            .keys()
            .find(|k| k.starts_with("vehicle_dynamics_single_track."))
        {
            return Err(config(format!(
                "SINGLE_TRACK models are not supported; use a DOUBLE_TRACK file (found key `{key}`)"
            )));
        }
        let tire = detect(&map, TireKind::ALL.map(|k| (k, tire_keys(k)))).ok_or_else(|| {
            config(format!(
                "no tire parameters found: expected keys such as \
                 `{VD_PREFIX}z.tire_model.front_left.PCX1` (MF52), `…front_left.longitudinal.B` \
                 (MF_SIMPLE, MF_SIMPLE_EXTENDED) or `…front_left.C_sx` (LINEAR)"
            ))
        })?;
        let aero = detect(&map, AeroKind::ALL.map(|k| (k, aero_keys(k)))).ok_or_else(|| {
            config(format!(
                "no aerodynamics parameters found: expected `{AERO_PREFIX}c_l` (DEFAULT) or \
                 `{AERO_PREFIX}c0` (RIDE_HEIGHT) and their companions"
            ))
        })?;
        let mut params = Self::blank(tire, aero);
        let mut reader = json::FromMap {
            map: &mut map,
            error: None,
        };
        params.visit(&mut reader);
        if let Some(message) = reader.error {
            return Err(config(match map.keys().next() {
                Some(extra) => format!("{message} (the file also has the unknown key `{extra}`)"),
                None => message,
            }));
        }
        if let Some(extra) = map.keys().next() {
            return Err(config(format!(
                "unknown key `{extra}`: not a parameter of the {} double-track model{}",
                params.model_name(),
                if map.len() > 1 {
                    format!(" ({} unknown keys in all)", map.len())
                } else {
                    String::new()
                }
            )));
        }
        params.validate()?;
        Ok(params)
    }

    /// The parameters as a flat JSON object, as upstream writes them.
    pub fn to_json_map(&self) -> Map<String, Value> {
        let mut map = Map::new();
        self.clone().visit(&mut json::ToMap { map: &mut map });
        map
    }

    /// Overrides one parameter by its OCD key from text: a number for scalars, a list
    /// (`[0, 100]` or `0, 100`) for table columns. In a tire key the wheel may be `*` to set
    /// all four wheels (`vehicle_dynamics_double_track.z.tire_model.*.LMUY`). The whole set
    /// is validated afterwards; on any error nothing changes.
    pub fn set(&mut self, key: &str, value_text: &str) -> Result<()> {
        let wheel_keys: Vec<String> = if key.contains(".tire_model.*.") {
            TIRE_WHEEL_NAMES
                .iter()
                .map(|w| key.replacen(".tire_model.*.", &format!(".tire_model.{w}."), 1))
                .collect()
        } else {
            Vec::new()
        };
        let matches = |k: &str| k == key || wheel_keys.iter().any(|w| w == k);
        let mut updated = self.clone();
        let mut setter = Setter {
            matches: &matches,
            key,
            text: value_text,
            count: 0,
            error: None,
        };
        updated.visit(&mut setter);
        if let Some(e) = setter.error {
            return Err(e);
        }
        if setter.count == 0 {
            return Err(Error::invalid(
                key,
                value_text,
                format!(
                    "unknown key for the {} double-track model; keys are as in the upstream \
                     files, e.g. `{VD_PREFIX}mass_vehicle_kg` or \
                     `{VD_PREFIX}z.tire_model.front_left.<NAME>` (`*` for all four wheels)",
                    self.model_name()
                ),
            ));
        }
        updated.validate()?;
        *self = updated;
        Ok(())
    }

    /// The current value of a scalar parameter by its OCD key.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.to_json_map().get(key).and_then(Value::as_f64)
    }

    /// A built-in parameter set by name (see [`BUILTIN_NAMES`]).
    pub fn builtin(name: &str) -> Option<Self> {
        builtin::BUILTINS
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|(_, file, text)| {
                Self::from_json_str(text, file).expect("the built-in parameter files are valid")
            })
    }
}

impl serde::Serialize for OcdParams {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.to_json_map().serialize(s)
    }
}

impl<'de> serde::Deserialize<'de> for OcdParams {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let map = Map::<String, Value>::deserialize(d)?;
        Self::from_map(map).map_err(serde::de::Error::custom)
    }
}

/// Both table columns under `prefix` must have the same length.
fn same_length(prefix: &str, x: (&str, &[f64]), y: (&str, &[f64])) -> Result<()> {
    if x.1.len() == y.1.len() {
        Ok(())
    } else {
        Err(Error::invalid(
            format!("{prefix}{}", y.0),
            format!("{:?}", y.1),
            format!(
                "must have as many entries as {prefix}{} ({}), has {}",
                x.0,
                x.1.len(),
                y.1.len()
            ),
        ))
    }
}

/// The tire keys of `kind`.
fn tire_keys(kind: TireKind) -> Vec<String> {
    let mut lister = KeyLister::default();
    TireParams::blank(kind).visit(&mut lister);
    lister.keys
}

/// The keys specific to aero model `kind` (without ρ, A, c_d).
fn aero_keys(kind: AeroKind) -> Vec<String> {
    let mut lister = KeyLister::default();
    match AeroParams::blank(kind).model {
        AeroModelParams::Default(mut p) => p.visit(AERO_PREFIX, &mut lister),
        AeroModelParams::RideHeight(mut p) => p.visit(AERO_PREFIX, &mut lister),
    }
    lister.keys
}

/// The kind whose key set fits the file best (present minus missing keys), or `None` when
/// the file has none of any kind's keys.
fn detect<K: Copy, const M: usize>(
    map: &Map<String, Value>,
    candidates: [(K, Vec<String>); M],
) -> Option<K> {
    candidates
        .into_iter()
        .filter_map(|(kind, keys)| {
            let present = keys.iter().filter(|k| map.contains_key(k.as_str())).count();
            (present > 0).then(|| (kind, 2 * present as i64 - keys.len() as i64))
        })
        .fold(None, |best: Option<(K, i64)>, c| match best {
            Some(b) if b.1 >= c.1 => Some(b),
            _ => Some(c),
        })
        .map(|(kind, _)| kind)
}

#[cfg(test)]
mod tests;
