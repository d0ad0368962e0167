//! Share links: a whole setup (and the selected slice) in a compact, versioned URL fragment.
//!
//! The fragment is `v1=` followed by URL-safe base64 (no padding) of a JSON object holding the
//! model, the procedure and only the settings that differ from that model's defaults, plus the
//! view. Opening it merges those values over the same defaults, so the setup is restored
//! exactly (f64 values round-trip through JSON).

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine as _;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::error::{Error, Result};
use crate::setup::Setup;

/// The share-link format version this build writes and reads.
pub const VERSION: u32 = 1;

/// What the page shows: the selected g-g slice and overlays.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct View {
    /// Index of the selected g̃ in the grid.
    pub gz_index: usize,
    /// Index of the selected speed in the grid.
    pub v_index: usize,
    /// Overlay every speed of the selected g̃.
    pub overlay_speeds: bool,
    /// Index of the selected friction scale μ in the grid.
    pub mu_index: usize,
    /// Overlay every μ of the selected g̃ (and speed, or speeds).
    pub overlay_mu: bool,
}

fn share_error(message: impl Into<String>) -> Error {
    Error::Config {
        source_name: "the share link".into(),
        message: message.into(),
    }
}

/// The leaves of `value` that differ from `base` (objects compared key by key).
fn diff(value: &Value, base: &Value) -> Option<Value> {
    match (value, base) {
        (Value::Object(v), Value::Object(b)) => {
            let mut out = Map::new();
            for (k, x) in v {
                let changed = match b.get(k) {
                    Some(bx) => diff(x, bx),
                    None => Some(x.clone()),
                };
                if let Some(c) = changed {
                    out.insert(k.clone(), c);
                }
            }
            (!out.is_empty()).then_some(Value::Object(out))
        }
        _ => (value != base).then(|| value.clone()),
    }
}

/// The fragment (without `#`) for `setup` and `view`.
pub fn encode(setup: &Setup, view: &View) -> Result<String> {
    let defaults = Setup::defaults(setup.model_entry()?, setup.maneuver.procedure);
    let full = serde_json::to_value(setup).expect("a setup serialises");
    let base = serde_json::to_value(&defaults).expect("a setup serialises");
    let mut out = match diff(&full, &base) {
        Some(Value::Object(m)) => m,
        _ => Map::new(),
    };
    out.insert("model".into(), Value::String(setup.model.clone()));
    let maneuver = out
        .entry("maneuver")
        .or_insert_with(|| Value::Object(Map::new()));
    maneuver["procedure"] = serde_json::to_value(setup.maneuver.procedure).expect("serialises");
    if *view != View::default() {
        out.insert(
            "view".into(),
            serde_json::to_value(view).expect("serialises"),
        );
    }
    let json = serde_json::to_string(&Value::Object(out)).expect("serialises");
    Ok(format!("v{VERSION}={}", URL_SAFE_NO_PAD.encode(json)))
}

/// Reads a fragment (with or without the leading `#`). Every error says what was wrong.
pub fn decode(fragment: &str) -> Result<(Setup, View)> {
    let fragment = fragment.strip_prefix('#').unwrap_or(fragment);
    let (version, payload) = fragment
        .split_once('=')
        .and_then(|(v, p)| Some((v.strip_prefix('v')?, p)))
        .ok_or_else(|| {
            share_error(format!(
                "expected '#v{VERSION}=…', found '{}'",
                truncate(fragment)
            ))
        })?;
    let version: u32 = version
        .parse()
        .map_err(|_| share_error(format!("'v{version}' is not a version number")))?;
    if version > VERSION {
        return Err(share_error(format!(
            "it was made by a newer gggv (link version {version}; this page reads up to version {VERSION})"
        )));
    }
    if version == 0 {
        return Err(share_error("link version 0 does not exist"));
    }
    let bytes = URL_SAFE_NO_PAD
        .decode(payload.trim_end_matches('='))
        .map_err(|e| {
            share_error(format!(
                "the data after 'v{version}=' is not valid base64 ({e})"
            ))
        })?;
    let text = String::from_utf8(bytes).map_err(|_| share_error("the data is not text"))?;
    let mut value: Value = serde_json::from_str(&text)
        .map_err(|e| share_error(format!("the data is not valid JSON ({e})")))?;
    let view = match value.as_object_mut().and_then(|o| o.remove("view")) {
        Some(v) => serde_json::from_value(v).map_err(|e| share_error(format!("view: {e}")))?,
        None => View::default(),
    };
    let model = value
        .get("model")
        .and_then(Value::as_str)
        .unwrap_or("validation")
        .to_string();
    crate::registry::find(&model)?;
    let setup = Setup::from_text(&value.to_string(), "the share link", None, None)?;
    setup.validate()?;
    Ok((setup, view))
}

fn truncate(s: &str) -> String {
    s.chars().take(40).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::Range;

    #[test]
    fn default_setup_gives_a_short_link_that_round_trips() {
        let s = Setup::default();
        let link = encode(&s, &View::default()).unwrap();
        assert!(link.starts_with("v1=") && link.len() < 90, "{link}");
        assert_eq!(decode(&link).unwrap(), (s, View::default()));
    }

    #[test]
    fn changed_values_round_trip_exactly() {
        let mut s = Setup::default();
        s.validation.mass_kg = 0.1 + 0.2; // not a short decimal
        s.grid.ax = Range::new(-25.0, 15.0, 11);
        s.maneuver.target_ay_rate_mps3 = 0.5;
        let view = View {
            gz_index: 1,
            v_index: 2,
            overlay_speeds: true,
            mu_index: 1,
            overlay_mu: true,
        };
        let link = encode(&s, &view).unwrap();
        assert_eq!(decode(&format!("#{link}")).unwrap(), (s, view));
    }

    #[test]
    fn malformed_links_say_what_is_wrong() {
        let cases = [
            ("#hello", "expected '#v1=…'"),
            ("#v9=e30", "newer gggv"),
            ("#v1=@@@", "not valid base64"),
            ("#v1=bm90IGpzb24", "not valid JSON"),
            ("#vx=e30", "not a version number"),
        ];
        for (link, words) in cases {
            let e = decode(link).unwrap_err().to_string();
            assert!(e.contains("share link") && e.contains(words), "{link}: {e}");
        }
        // A valid link with an impossible value names the field.
        let json = r#"{"model":"validation","validation":{"mass_kg":-1}}"#;
        let e = decode(&format!("v1={}", URL_SAFE_NO_PAD.encode(json)))
            .unwrap_err()
            .to_string();
        assert!(e.contains("validation.mass_kg"), "{e}");
    }
}
