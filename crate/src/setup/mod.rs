//! Everything a sweep needs, as one serialisable [`Setup`]: model and its parameters, the grid,
//! the manoeuvre settings and the drive split.
//!
//! A setup is read from TOML or from an earlier `gggv.json` by merging the file over the
//! defaults of its model and procedure, so a file names only what it changes; unknown keys are
//! errors. [`Setup::validate`] checks everything once, before any run starts.

mod diff;
pub mod fields;
pub mod grid;
mod load;
mod options;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::maneuver::{DriveSettings, ManeuverSettings, Procedure};
use crate::model::{OcdParams, ValidationParams};
use crate::registry::{self, Entry, Params, Schema};

pub use diff::{differences, Difference};
pub use grid::{Grid, GridValues, Range, MAX_RUNS};
pub use options::{is_model_file, Options};

pub use crate::registry::OCD_FILE;

/// Parameters of the OCD double-track model, as OCD keys over the named base set.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OcdSetup {
    /// OCD parameters by their upstream keys, applied over the built-in set the model names
    /// (for `ocd-file`: every key of the file).
    pub set: std::collections::BTreeMap<String, serde_json::Value>,
}

/// Everything needed to reproduce a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Setup {
    /// The model's `--model` name.
    pub model: String,
    /// Parameters of the validation model.
    pub validation: ValidationParams,
    /// Parameters of the double-track model (used when `model` is an OCD model).
    #[serde(default)]
    pub ocd: OcdSetup,
    /// The grid.
    pub grid: Grid,
    /// The manoeuvre's constants, including the step `dt_s`.
    pub maneuver: ManeuverSettings,
    /// Torque split of the speed controller.
    pub drive: DriveSettings,
}

impl Default for Setup {
    fn default() -> Self {
        Self::defaults(&registry::VALIDATION, Procedure::Gggv)
    }
}

impl Setup {
    /// The defaults for a model and procedure (dt and manoeuvre settings from its entry).
    pub fn defaults(model: &Entry, procedure: Procedure) -> Self {
        Self {
            model: model.name.to_string(),
            validation: ValidationParams::default(),
            ocd: OcdSetup::default(),
            grid: Grid::default(),
            maneuver: model.maneuver_defaults(procedure),
            drive: DriveSettings::default(),
        }
    }

    /// The defaults for the model called `name` (see [`registry::MODELS`]).
    pub fn for_model(name: &str, procedure: Procedure) -> Result<Self> {
        Ok(Self::defaults(registry::find(name)?, procedure))
    }

    /// The registry entry of the model this setup names.
    pub fn model_entry(&self) -> Result<&'static Entry> {
        registry::find(&self.model)
    }

    /// The parameters of the setup's model, of the kind its entry names.
    pub fn model_params(&self) -> Result<Params> {
        Ok(match self.model_entry()?.schema {
            Schema::Validation => Params::Validation(self.validation),
            Schema::Ocd { .. } => Params::Ocd(Box::new(self.ocd_params()?)),
        })
    }

    /// The OCD parameters this setup describes: the named built-in set with `ocd.set`
    /// applied, or (for `ocd-file`) `ocd.set` alone. Errors name the OCD key.
    pub fn ocd_params(&self) -> Result<OcdParams> {
        let not_ocd = || {
            Error::invalid(
                "model",
                &self.model,
                format!(
                    "an OCD model: {}",
                    registry::listed()
                        .filter(|e| e.is_ocd())
                        .map(|e| e.name)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        };
        let base = match self.model_entry()?.schema {
            Schema::Ocd { base } => base,
            Schema::Validation => return Err(not_ocd()),
        };
        let Some(base) = base else {
            let map = self
                .ocd
                .set
                .iter()
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect();
            return OcdParams::from_map(map);
        };
        let mut p = OcdParams::builtin(base).ok_or_else(not_ocd)?;
        for (key, value) in &self.ocd.set {
            p.set(key, &value.to_string())?;
        }
        Ok(p)
    }

    /// Checks everything; the error names the first bad field.
    pub fn validate(&self) -> Result<()> {
        let params = self.model_params()?;
        params.validate(self.grid.mu_axles)?;
        self.grid.validate()?;
        let ax_zero = self.grid.ax.min == 0.0 && self.grid.ax.max == 0.0;
        params.check_loaded_speed("grid.v", self.grid.v, self.grid.v.min, ax_zero)?;
        self.maneuver.validate()?;
        self.drive.validate()
    }
}
