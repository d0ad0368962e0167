//! Everything a sweep needs, as one serialisable [`Setup`]: model and its parameters, the grid,
//! the manoeuvre settings and the drive split.
//!
//! A setup is read from TOML or from an earlier `gggv.json` by merging the file over the
//! defaults of its model and procedure, so a file names only what it changes; unknown keys are
//! errors. [`Setup::validate`] checks everything once, before any run starts.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::maneuver::{DriveSettings, ManeuverSettings, Procedure};
use crate::model::{FrictionAxles, OcdParams, ValidationParams};
use crate::num::{linspace, linspace_value};
use crate::registry::{self, Entry, Params, Schema};

/// Largest grid a sweep accepts (runs).
pub const MAX_RUNS: usize = 1_000_000;

pub use crate::registry::OCD_FILE;

/// A `linspace(min, max, count)` range.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values (≥ 1).
    pub count: usize,
}

impl Range {
    /// `min:max:count`.
    pub const fn new(min: f64, max: f64, count: usize) -> Self {
        Self { min, max, count }
    }

    /// The one value `x` (`x:x:1`).
    pub const fn single(x: f64) -> Self {
        Self::new(x, x, 1)
    }

    /// Parses `min:max:count` or a single value `x`; `name` goes into the error message.
    pub fn parse(name: &str, text: &str) -> Result<Self> {
        let parts: Vec<&str> = text.split(':').collect();
        let number = |t: &str| {
            t.trim().parse::<f64>().map_err(|_| {
                Error::invalid(
                    name,
                    text,
                    format!("'{t}' is not a number; expected min:max:count or a single value"),
                )
            })
        };
        let range = match parts.as_slice() {
            [x] => Self::single(number(x)?),
            [a, b, n] => {
                let count = n.trim().parse::<usize>().map_err(|_| {
                    Error::invalid(
                        name,
                        text,
                        format!("count '{n}' is not a whole number >= 1"),
                    )
                })?;
                Self::new(number(a)?, number(b)?, count)
            }
            _ => {
                return Err(Error::invalid(
                    name,
                    text,
                    "expected min:max:count (e.g. 30:50:3) or a single value",
                ))
            }
        };
        // Quote the user's own text (e.g. `nan:1:3`), not the parsed numbers.
        range.validate(name).map_err(|e| match e {
            Error::InvalidParameter { name, allowed, .. } => Error::InvalidParameter {
                name,
                value: text.to_string(),
                allowed,
            },
            other => other,
        })?;
        Ok(range)
    }

    /// Checks the range is finite, ordered and non-empty.
    pub fn validate(&self, name: &str) -> Result<()> {
        let text = format!("{}:{}:{}", self.min, self.max, self.count);
        if !(self.min.is_finite() && self.max.is_finite()) {
            return Err(Error::invalid(
                name,
                text,
                "min and max must be finite numbers",
            ));
        }
        if self.count == 0 {
            return Err(Error::invalid(name, text, "count must be >= 1"));
        }
        if self.min > self.max {
            return Err(Error::invalid(
                name,
                text,
                "min must not be greater than max",
            ));
        }
        if self.count == 1 && self.min != self.max {
            return Err(Error::invalid(
                name,
                text,
                "a count of 1 needs min == max (or give a single value)",
            ));
        }
        if self.count > 1 && self.min == self.max {
            return Err(Error::invalid(name, text, "min == max needs a count of 1"));
        }
        Ok(())
    }

    /// The values, as `numpy.linspace`.
    pub fn values(&self) -> Vec<f64> {
        linspace(self.min, self.max, self.count)
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.min, self.max, self.count)
    }
}

/// The (g̃, μ, v, a_x) grid. Run order: g̃ slowest, then μ, then v, a_x fastest.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Grid {
    /// Total vertical acceleration g̃ [m/s²] (9.81 on a flat road).
    pub gz: Range,
    /// Friction scale μ [–] (> 0): the model's grip times μ (the validation model's a_max,
    /// the double-track model's λ on all four wheels). Default the single value 1.
    pub mu: Range,
    /// The tires μ applies to on the double-track model: `both` axles (the default),
    /// `front` or `rear` (the other axle keeps λ = 1). The validation model has one force
    /// limit, so it takes `both` only.
    pub mu_axles: FrictionAxles,
    /// Speed [m/s].
    pub v: Range,
    /// Longitudinal acceleration a_x [m/s²]; with `ax_adaptive_tol_mps2` > 0 the coarse
    /// starting set of the refinement.
    pub ax: Range,
    /// Insert a_x = 0 before the first positive value when it is missing (as the reference).
    pub insert_zero_ax: bool,
    /// Adaptive a_x refinement [m/s²]: 0 (the default) runs the a_x values as given; a
    /// tolerance > 0 refines every (g̃, μ, v) slice until both ends of its feasible a_x range
    /// are bracketed to within it and no point of the envelope deviates more than it from
    /// the chord of its neighbours (see [`crate::sweep`]).
    pub ax_adaptive_tol_mps2: f64,
}

impl Default for Grid {
    /// The reference default grid: v 30..50 in 3, g̃ 10..12 in 2, a_x −30..20 in 50 (+ 0),
    /// μ = 1, no refinement.
    fn default() -> Self {
        Self {
            gz: Range::new(10.0, 12.0, 2),
            mu: Range::single(1.0),
            mu_axles: FrictionAxles::Both,
            v: Range::new(30.0, 50.0, 3),
            ax: Range::new(-30.0, 20.0, 50),
            insert_zero_ax: true,
            ax_adaptive_tol_mps2: 0.0,
        }
    }
}

fn default_mu_values() -> Vec<f64> {
    vec![1.0]
}

/// The grid's values along each axis (for an adaptive grid, `ax` is the coarse set).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridValues {
    /// g̃ values [m/s²].
    pub gz: Vec<f64>,
    /// Friction scales μ [–] (older results without it read as `[1]`).
    #[serde(default = "default_mu_values")]
    pub mu: Vec<f64>,
    /// Speeds [m/s].
    pub v: Vec<f64>,
    /// a_x values [m/s²], with 0 inserted when asked.
    pub ax: Vec<f64>,
}

impl GridValues {
    /// Number of runs of the cube (without adaptive probes).
    pub fn len(&self) -> usize {
        self.slices() * self.ax.len()
    }

    /// Number of (g̃, μ, v) slices.
    pub fn slices(&self) -> usize {
        self.gz.len() * self.mu.len() * self.v.len()
    }

    /// Whether the grid is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// (g̃, μ, v) of slice `slice` (index = i_gz · n_μ · n_v + i_μ · n_v + i_v), with a_x.
    pub fn slice_target(&self, slice: usize, ax_mps2: f64) -> crate::maneuver::Target {
        let nv = self.v.len();
        let nmu = self.mu.len();
        crate::maneuver::Target {
            gz_mps2: self.gz[slice / (nv * nmu)],
            mu: self.mu[(slice / nv) % nmu],
            v_mps: self.v[slice % nv],
            ax_mps2,
        }
    }

    /// (g̃, μ, v, a_x) of run `index` in grid order.
    pub fn target(&self, index: usize) -> crate::maneuver::Target {
        let nax = self.ax.len();
        self.slice_target(index / nax, self.ax[index % nax])
    }
}

impl Grid {
    /// Checks the ranges, the refinement tolerance and the total size.
    pub fn validate(&self) -> Result<()> {
        self.gz.validate("grid.gz")?;
        self.mu.validate("grid.mu")?;
        self.v.validate("grid.v")?;
        self.ax.validate("grid.ax")?;
        if self.v.min <= 1.0 {
            return Err(Error::invalid("grid.v", self.v, "speeds must be > 1 m/s"));
        }
        if self.gz.min <= 0.0 {
            return Err(Error::invalid(
                "grid.gz",
                self.gz,
                "g̃ must be > 0 m/s² (9.81 is a flat road)",
            ));
        }
        if self.mu.min <= 0.0 {
            return Err(Error::invalid(
                "grid.mu",
                self.mu,
                "friction scales μ must be > 0 (1 = the model as parametrised)",
            ));
        }
        let tol = self.ax_adaptive_tol_mps2;
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(Error::invalid(
                "grid.ax_adaptive_tol_mps2",
                tol,
                "must be a finite number >= 0 m/s² (0 = no adaptive refinement)",
            ));
        }
        let too_big = || {
            Error::invalid(
                "grid",
                format!(
                    "{} x {} x {} x {} runs",
                    self.gz.count, self.mu.count, self.v.count, self.ax.count
                ),
                format!("at most {MAX_RUNS} runs per sweep"),
            )
        };
        // Counted in u64 with checked products, without building the values: four counts of
        // 65,536 make 2⁶⁴ runs (and two make 2³² on wasm32), which must not wrap to 0.
        if [self.gz, self.mu, self.v, self.ax]
            .iter()
            .any(|r| r.count > MAX_RUNS)
            || self.run_count().is_none_or(|n| n > MAX_RUNS as u64)
        {
            return Err(too_big());
        }
        Ok(())
    }

    /// Number of runs of the cube (without adaptive probes), a_x = 0 included when it is
    /// inserted; `None` if it does not fit in a u64. Counted from the ranges alone, so it is
    /// cheap for any counts; meaningful for ranges that pass [`Range::validate`].
    pub fn run_count(&self) -> Option<u64> {
        [self.gz.count, self.mu.count, self.v.count, self.ax_count()]
            .iter()
            .try_fold(1u64, |n, &c| n.checked_mul(c as u64))
    }

    /// Number of a_x values: the range's count, plus one when a_x = 0 is inserted (exactly
    /// when [`Grid::values`] inserts it, found by bisection over the monotone values).
    fn ax_count(&self) -> usize {
        let Range { min, max, count } = self.ax;
        let inserts = self.insert_zero_ax
            && match count {
                0 => false,
                1 => min > 0.0,
                n => {
                    // Values 0..n-1 are i·step + min (non-decreasing in i), the last is max.
                    let at = |i: usize| linspace_value(min, max, n, i);
                    let first_non_negative = {
                        let (mut lo, mut hi) = (0, n - 1);
                        while lo < hi {
                            let mid = lo + (hi - lo) / 2;
                            if at(mid) < 0.0 {
                                lo = mid + 1;
                            } else {
                                hi = mid;
                            }
                        }
                        lo
                    };
                    let has_zero =
                        max == 0.0 || (first_non_negative < n - 1 && at(first_non_negative) == 0.0);
                    let has_positive = max > 0.0 || at(n - 2) > 0.0;
                    has_positive && !has_zero
                }
            };
        count + usize::from(inserts)
    }

    /// The grid's values, after [`Grid::validate`].
    pub fn values(&self) -> Result<GridValues> {
        self.validate()?;
        Ok(self.values_unchecked())
    }

    fn values_unchecked(&self) -> GridValues {
        let mut ax = self.ax.values();
        if self.insert_zero_ax && !ax.contains(&0.0) {
            if let Some(first_positive) = ax.iter().position(|&a| a > 0.0) {
                ax.insert(first_positive, 0.0);
            }
        }
        GridValues {
            gz: self.gz.values(),
            mu: self.mu.values(),
            v: self.v.values(),
            ax,
        }
    }
}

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
        self.model_params()?.validate(self.grid.mu_axles)?;
        self.grid.validate()?;
        self.maneuver.validate()?;
        self.drive.validate()
    }

    /// Reads a setup from TOML or JSON text (a setup, or a whole `gggv.json` result whose
    /// `setup` is used), merged over the defaults. `model` and `procedure` given here win over
    /// the file's. `source_name` is used in error messages.
    pub fn from_text(
        text: &str,
        source_name: &str,
        model: Option<&str>,
        procedure: Option<Procedure>,
    ) -> Result<Self> {
        let config_err = |message: String| Error::Config {
            source_name: source_name.to_string(),
            message,
        };
        let trimmed = text.trim_start();
        let mut value: serde_json::Value = if trimmed.starts_with('{') {
            serde_json::from_str(text).map_err(|e| config_err(format!("invalid JSON: {e}")))?
        } else {
            let t: toml::Table =
                toml::from_str(text).map_err(|e| config_err(format!("invalid TOML: {e}")))?;
            toml_to_json(toml::Value::Table(t), "").map_err(config_err)?
        };
        if let Some(inner) = value.get("setup") {
            value = inner.clone();
        }
        let object = value
            .as_object()
            .ok_or_else(|| config_err("expected a table of settings at the top level".into()))?;
        let file_model = object.get("model").and_then(|m| m.as_str());
        let file_procedure = object
            .get("maneuver")
            .and_then(|m| m.get("procedure"))
            .and_then(|p| p.as_str())
            .map(|p| p.parse::<Procedure>())
            .transpose()?;
        let entry = registry::find(model.or(file_model).unwrap_or(registry::VALIDATION.name))?;
        let procedure = procedure.or(file_procedure).unwrap_or_default();
        let mut merged =
            serde_json::to_value(Self::defaults(entry, procedure)).expect("a setup serialises");
        merge(&mut merged, value);
        if let Some(m) = model {
            merged["model"] = serde_json::Value::String(m.to_string());
        }
        // The file may replace the `maneuver` table with any value (`maneuver = 1`).
        let serde_json::Value::Object(maneuver) = &mut merged["maneuver"] else {
            return Err(config_err(format!(
                "maneuver: expected a table of manoeuvre settings, found {}",
                json_kind(&merged["maneuver"])
            )));
        };
        maneuver.insert(
            "procedure".into(),
            serde_json::to_value(procedure).expect("serialises"),
        );
        from_json_value(merged).map_err(config_err)
    }

    /// Overrides settings by dotted key (`validation.mass_kg=900`,
    /// `maneuver.target_ay_rate_mps3=0.5`); the value is parsed as the key's type.
    pub fn with_overrides<S: AsRef<str>>(&self, sets: &[S]) -> Result<Setup> {
        let mut value = serde_json::to_value(self).expect("a setup serialises");
        for set in sets {
            let set = set.as_ref();
            let bad = |allowed: String| Error::invalid("--set", set, allowed);
            let (key, raw) = set
                .split_once('=')
                .ok_or_else(|| bad("expected KEY=VALUE, e.g. validation.mass_kg=900".into()))?;
            let key = key.trim();
            if self.model_entry()?.is_ocd() && is_ocd_key(key) {
                // An OCD parameter by its upstream key: checked now, kept in ocd.set.
                let mut params = self.ocd_params()?;
                params.set(key, raw.trim())?;
                let stored = params
                    .to_json_map()
                    .into_iter()
                    .filter(|(k, _)| k == key || key.contains(".*.") && matches_wheel(key, k));
                for (k, v) in stored {
                    value["ocd"]["set"][k.as_str()] = v;
                }
                continue;
            }
            let mut slot = &mut value;
            for part in key.split('.') {
                slot = slot.get_mut(part).ok_or_else(|| {
                    bad(format!(
                        "there is no setting '{key}' (setup keys as in gggv.json's \"setup\"; \
                         OCD parameters by their upstream keys for an OCD model)"
                    ))
                })?;
            }
            let raw = raw.trim();
            *slot = match slot {
                serde_json::Value::Number(_) => match raw.parse::<f64>() {
                    Ok(x) if x.is_finite() => {
                        serde_json::from_str(raw).unwrap_or_else(|_| serde_json::Value::from(x))
                    }
                    _ => return Err(bad(format!("'{key}' takes a finite number"))),
                },
                serde_json::Value::Bool(_) => match raw {
                    "true" => serde_json::Value::Bool(true),
                    "false" => serde_json::Value::Bool(false),
                    _ => return Err(bad(format!("'{key}' takes true or false"))),
                },
                serde_json::Value::String(_) => serde_json::Value::String(raw.to_string()),
                _ => {
                    return Err(bad(format!(
                        "'{key}' is a group of settings; name one of its keys"
                    )))
                }
            };
        }
        from_json_value(value).map_err(|message| Error::Config {
            source_name: "--set".into(),
            message,
        })
    }
}

/// Whether `key` names an OCD parameter (by the upstream key prefixes).
fn is_ocd_key(key: &str) -> bool {
    [
        "vehicle_dynamics_double_track.",
        "drivetrain.",
        "steering_actuator.",
        "initial_state.",
        "integration_step_size_s",
    ]
    .iter()
    .any(|p| key.starts_with(p))
}

/// Whether the concrete key `k` is one wheel's instance of the `*` key `pattern`.
fn matches_wheel(pattern: &str, k: &str) -> bool {
    let (head, tail) = pattern.split_once(".*.").unwrap_or((pattern, ""));
    k.starts_with(head) && k.ends_with(tail) && k.len() > head.len() + tail.len()
}

/// What kind of JSON value `v` is, for messages.
fn json_kind(v: &serde_json::Value) -> &'static str {
    use serde_json::Value;
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "a table",
    }
}

/// Deserialises a setup, naming the key path of the first bad value.
fn from_json_value(value: serde_json::Value) -> std::result::Result<Setup, String> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        format!("{path}: {}", e.into_inner())
    })
}

/// TOML to JSON, refusing non-finite numbers (JSON cannot hold them) with the key's name.
fn toml_to_json(v: toml::Value, path: &str) -> std::result::Result<serde_json::Value, String> {
    use serde_json::Value as J;
    Ok(match v {
        toml::Value::String(s) => J::String(s),
        toml::Value::Integer(i) => J::from(i),
        toml::Value::Float(f) if f.is_finite() => J::from(f),
        toml::Value::Float(f) => {
            return Err(format!("invalid {path} = {f}: must be a finite number"))
        }
        toml::Value::Boolean(b) => J::Bool(b),
        toml::Value::Datetime(d) => J::String(d.to_string()),
        toml::Value::Array(a) => J::Array(
            a.into_iter()
                .enumerate()
                .map(|(i, x)| toml_to_json(x, &format!("{path}[{i}]")))
                .collect::<std::result::Result<_, _>>()?,
        ),
        toml::Value::Table(t) => {
            let mut m = serde_json::Map::new();
            for (k, x) in t {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                m.insert(k, toml_to_json(x, &p)?);
            }
            J::Object(m)
        }
    })
}

/// Deep-merges `patch` into `base`: objects key by key, everything else replaced. Ranges may
/// be written as "min:max:count" strings; they become objects here.
fn merge(base: &mut serde_json::Value, patch: serde_json::Value) {
    use serde_json::Value;
    match (base, patch) {
        (Value::Object(b), Value::Object(p)) => {
            for (k, v) in p {
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (slot @ Value::Object(_), Value::String(s))
            if s.contains(':') || s.parse::<f64>().is_ok() =>
        {
            // A range written as text; an unparsable one is kept as text and fails to
            // deserialise with a message naming the key.
            match Range::parse("range", &s) {
                Ok(r) => *slot = serde_json::to_value(r).expect("serialises"),
                Err(_) => *slot = Value::String(s),
            }
        }
        (slot, p) => *slot = p,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_grid_has_306_runs() {
        assert_eq!(Grid::default().values().unwrap().len(), 306);
    }

    #[test]
    fn zero_is_inserted_before_the_first_positive() {
        let g = Grid {
            ax: Range::new(-3.0, 3.0, 4),
            ..Grid::default()
        };
        assert_eq!(g.values().unwrap().ax, vec![-3.0, -1.0, 0.0, 1.0, 3.0]);
        let g = Grid {
            ax: Range::new(-3.0, -1.0, 3),
            ..Grid::default()
        };
        assert_eq!(g.values().unwrap().ax.len(), 3);
    }

    #[test]
    fn ranges_parse_and_refuse() {
        assert_eq!(
            Range::parse("--ax", "-30:20:50").unwrap(),
            Range::new(-30.0, 20.0, 50)
        );
        assert_eq!(Range::parse("--v", "40").unwrap(), Range::single(40.0));
        for bad in [
            "50:30:3", "nan:1:3", "1:2:0", "1:2", "a", "1:2:x", "inf:1:2",
        ] {
            let e = Range::parse("--v", bad).unwrap_err().to_string();
            assert!(
                e.contains("--v") && e.contains(bad.split(':').next().unwrap()),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn huge_grids_are_refused() {
        let g = Grid {
            ax: Range::new(-30.0, 20.0, 1000),
            v: Range::new(10.0, 90.0, 1000),
            ..Grid::default()
        };
        assert!(g.validate().unwrap_err().to_string().contains("1000000"));
    }

    #[test]
    fn run_counts_do_not_wrap_and_match_the_built_values() {
        // 65,536⁴ = 2⁶⁴ runs wrapped to 0 (and panicked with overflow checks); 65,536² = 2³²
        // wraps a 32-bit usize (wasm32). Both must be refused, naming the counts.
        let n = 65_536;
        let four = Grid {
            gz: Range::new(9.0, 10.0, n),
            mu: Range::new(0.5, 1.0, n),
            v: Range::new(2.0, 3.0, n),
            ax: Range::new(-1.0, 0.0, n),
            ..Grid::default()
        };
        assert_eq!(four.run_count(), None);
        let e = four.validate().unwrap_err().to_string();
        assert!(
            e.contains("65536 x 65536 x 65536 x 65536") && e.contains("at most 1000000 runs"),
            "{e}"
        );
        let two = Grid {
            gz: Range::single(9.81),
            mu: Range::single(1.0),
            v: Range::new(2.0, 3.0, n),
            ax: Range::new(-1.0, 0.0, n),
            ..Grid::default()
        };
        assert_eq!(two.run_count(), Some(1 << 32));
        let e = two.validate().unwrap_err().to_string();
        assert!(e.contains("1 x 1 x 65536 x 65536"), "{e}");
        // The count with the inserted a_x = 0 is the length of the built values.
        for (min, max, count) in [
            (-30.0, 20.0, 50),
            (-3.0, 3.0, 7),
            (-3.0, 3.0, 4),
            (-3.0, -1.0, 3),
            (0.0, 5.0, 6),
            (-5.0, 0.0, 6),
            (1.0, 5.0, 3),
            (2.0, 2.0, 1),
            (0.0, 0.0, 1),
            (-2.0, -2.0, 1),
            (-0.3, 0.6, 10),
            (-0.1, 0.2, 4),
            (-25.0, 15.0, 11),
            (-1.0, 1.0, 65_536),
            (-1.0, 1.0, 65_537),
        ] {
            for insert_zero_ax in [true, false] {
                let g = Grid {
                    ax: Range::new(min, max, count),
                    insert_zero_ax,
                    ..Grid::default()
                };
                let built = g.values_unchecked().len() as u64;
                assert_eq!(g.run_count(), Some(built), "{min}:{max}:{count}");
            }
        }
    }

    #[test]
    fn toml_overrides_merge_over_defaults() {
        let text = "[validation]\nmass_kg = 900.0\n[grid]\nv = \"20:40:2\"\n[maneuver]\nprocedure = \"reference\"\n";
        let s = Setup::from_text(text, "t.toml", None, None).unwrap();
        assert_eq!(s.validation.mass_kg, 900.0);
        assert_eq!(s.grid.v, Range::new(20.0, 40.0, 2));
        assert_eq!(s.maneuver, ManeuverSettings::reference());
        let e = Setup::from_text("[grid]\nspeed = 3\n", "t.toml", None, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("t.toml") && e.contains("speed"), "{e}");
    }

    #[test]
    fn overrides_by_dotted_key() {
        let s = Setup::default()
            .with_overrides(&["validation.mass_kg=900", "grid.insert_zero_ax=false"])
            .unwrap();
        assert_eq!(s.validation.mass_kg, 900.0);
        assert!(!s.grid.insert_zero_ax);
        for bad in [
            "validation.mass=1",
            "validation.mass_kg=NaN",
            "validation=3",
            "grid.insert_zero_ax=1",
            "x",
        ] {
            let e = Setup::default()
                .with_overrides(&[bad])
                .unwrap_err()
                .to_string();
            assert!(e.contains(bad), "{bad}: {e}");
        }
    }

    #[test]
    fn mu_and_the_adaptive_tolerance_read_from_toml_and_round_trip() {
        let text = "[grid]\nmu = \"0.6:1:3\"\nax_adaptive_tol_mps2 = 0.25\n";
        let s = Setup::from_text(text, "t.toml", None, None).unwrap();
        assert_eq!(s.grid.mu, Range::new(0.6, 1.0, 3));
        assert_eq!(s.grid.ax_adaptive_tol_mps2, 0.25);
        let g = s.grid.values().unwrap();
        assert_eq!(g.len(), 2 * 3 * 3 * 51);
        // Grid order g̃, μ, v, a_x.
        let t = g.target(51 * 3);
        assert_eq!(
            (t.gz_mps2, t.mu, t.v_mps, t.ax_mps2),
            (10.0, 0.8, 30.0, -30.0)
        );
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(Setup::from_text(&text, "x.json", None, None).unwrap(), s);
        // An older setup without them: μ = 1, no refinement.
        let old = Setup::from_text("[grid]\nv = \"40\"\n", "t.toml", None, None).unwrap();
        assert_eq!(old.grid.mu, Range::single(1.0));
        assert_eq!(old.grid.ax_adaptive_tol_mps2, 0.0);
        for (bad, field) in [
            ("[grid]\nmu = \"0:1:3\"\n", "grid.mu"),
            ("[grid]\nmu = -1.0\n", "grid.mu"),
            (
                "[grid]\nax_adaptive_tol_mps2 = -0.5\n",
                "grid.ax_adaptive_tol_mps2",
            ),
        ] {
            let e = Setup::from_text(bad, "t.toml", None, None)
                .and_then(|s| s.validate())
                .unwrap_err()
                .to_string();
            assert!(e.contains(field), "{bad}: {e}");
        }
    }

    #[test]
    fn a_setup_round_trips_through_json() {
        let s = Setup::default();
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(Setup::from_text(&text, "x.json", None, None).unwrap(), s);
    }
}
