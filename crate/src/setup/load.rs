//! Reading a [`Setup`] from TOML or JSON merged over the defaults, and `--set` overrides.

use super::{Range, Setup};
use crate::error::{Error, Result};
use crate::maneuver::{grouped_key, migrate_keys, Procedure};
use crate::registry;

impl Setup {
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
            toml_value(text).map_err(config_err)?
        };
        if let Some(inner) = value.get("setup") {
            value = inner.clone();
        }
        // Flat manoeuvre keys of before the groups (`maneuver.settle_max_s`) move to their
        // groups before the file is merged over the (grouped) defaults.
        if let Some(serde_json::Value::Object(m)) = value.get_mut("maneuver") {
            migrate_keys(m).map_err(|e| config_err(format!("maneuver: {e}")))?;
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
    /// `maneuver.ramp.target_ay_rate_mps3=0.5`, or a flat manoeuvre key of before the groups,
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
            let grouped = grouped_key(key);
            let path = grouped.as_deref().unwrap_or(key);
            let mut slot = &mut value;
            let mut table = String::new();
            for part in path.split('.') {
                let here: Vec<String> = match &*slot {
                    serde_json::Value::Object(m) => m.keys().cloned().collect(),
                    _ => Vec::new(),
                };
                slot = match slot.get_mut(part) {
                    Some(next) => next,
                    _ => {
                        let within = if table.is_empty() {
                            "the setup".to_string()
                        } else {
                            table.trim_end_matches('.').to_string()
                        };
                        return Err(bad(format!(
                            "there is no setting '{key}' ({within} holds: {}; setup keys as in \
                             gggv.json's \"setup\"; OCD parameters by their upstream keys for \
                             an OCD model)",
                            here.join(", ")
                        )));
                    }
                };
                table.push_str(part);
                table.push('.');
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

/// TOML settings as JSON.
#[cfg(feature = "toml")]
fn toml_value(text: &str) -> std::result::Result<serde_json::Value, String> {
    let t: toml::Table = toml::from_str(text).map_err(|e| format!("invalid TOML: {e}"))?;
    toml_to_json(toml::Value::Table(t), "")
}

/// Without the `toml` feature (the web page's build) settings are JSON only.
#[cfg(not(feature = "toml"))]
fn toml_value(_text: &str) -> std::result::Result<serde_json::Value, String> {
    Err(
        "invalid JSON: expected a JSON object of settings ('{' first); \
         TOML settings are read by the command line"
            .into(),
    )
}

/// TOML to JSON, refusing non-finite numbers (JSON cannot hold them) with the key's name.
#[cfg(feature = "toml")]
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
    use crate::maneuver::ManeuverSettings;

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

    /// `--set` takes the grouped keys and the flat ones of before the groups; an unknown key
    /// lists what its table holds.
    #[test]
    fn overrides_take_grouped_and_flat_manoeuvre_keys() {
        let s = Setup::default()
            .with_overrides(&[
                "maneuver.stop.yaw_err_max_radps=0.2",
                "maneuver.settle_max_s=12",
                "maneuver.hold.max_holds=9",
            ])
            .unwrap();
        assert_eq!(s.maneuver.stop.yaw_err_max_radps, 0.2);
        assert_eq!(s.maneuver.settle.max_s, 12.0);
        assert_eq!(s.maneuver.search.max_holds, 9);
        let e = Setup::default()
            .with_overrides(&["maneuver.settle.nope=1"])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(
                "maneuver.settle holds: ax_tol_mps2, max_s, mean_window_s, signal, v_tol_mps;"
            ),
            "{e}"
        );
        let e = Setup::default()
            .with_overrides(&["maneuver.nope=1"])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("maneuver holds: dt_s, ext_force, gain_test, integration, procedure,"),
            "{e}"
        );
    }

    #[test]
    fn a_setup_round_trips_through_json() {
        let s = Setup::default();
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(Setup::from_text(&text, "x.json", None, None).unwrap(), s);
    }
}
