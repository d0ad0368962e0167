//! The A/B comparison's core side: share links that carry both setups, and the list of
//! settings and parameters that differ between them.

use gggv::setup::Setup;
use gggv::share::{self, Link};
use serde::Serialize;
use serde_json::{Map, Value};
use wasm_bindgen::prelude::*;

fn parse_setup(json: &str, what: &str) -> Result<Setup, JsError> {
    Setup::from_text(json, what, None, None).map_err(|e| JsError::new(&e.to_string()))
}

/// The share-link fragment (without `#`) of a setup, view and, when `compare_json` is not
/// empty, the pinned setup A of a comparison (all JSON).
#[wasm_bindgen(js_name = encodeShareLink)]
pub fn encode_share_link(
    setup_json: &str,
    view_json: &str,
    compare_json: &str,
) -> Result<String, JsError> {
    let link = Link {
        setup: parse_setup(setup_json, "the page's settings")?,
        view: serde_json::from_str(view_json).map_err(|e| JsError::new(&e.to_string()))?,
        compare: match compare_json {
            "" => None,
            a => Some(parse_setup(a, "the pinned setup A")?),
        },
    };
    share::encode_link(&link).map_err(|e| JsError::new(&e.to_string()))
}

/// Reads a share-link fragment; returns `{"setup": …, "view": …, "compare": … or null}` as
/// JSON, or throws an error saying what was wrong with the link.
#[wasm_bindgen(js_name = decodeShareLink)]
pub fn decode_share_link(fragment: &str) -> Result<String, JsError> {
    let Link {
        setup,
        view,
        compare,
    } = share::decode_link(fragment).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(serde_json::json!({ "setup": setup, "view": view, "compare": compare }).to_string())
}

/// One setting or parameter that differs between A and B.
#[derive(Debug, PartialEq, Serialize)]
pub struct Difference {
    /// The key: a setup key (`validation.mass_kg`, `grid.v`) or an OCD key.
    pub key: String,
    /// Its value in A (null when A has no such key).
    pub a: Value,
    /// Its value in B.
    pub b: Value,
}

/// Flattens a JSON object to dotted keys; lists and ranges (objects with min/max/count) are
/// leaves.
fn flatten(prefix: &str, value: &Value, out: &mut Map<String, Value>) {
    match value {
        Value::Object(m) if !m.contains_key("count") => {
            for (k, v) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, v, out);
            }
        }
        other => {
            out.insert(prefix.to_string(), other.clone());
        }
    }
}

/// Every key of either map whose value differs, in key order.
fn differing(a: &Map<String, Value>, b: &Map<String, Value>, out: &mut Vec<Difference>) {
    let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    for k in keys {
        let (x, y) = (a.get(k), b.get(k));
        if x != y {
            out.push(Difference {
                key: k.clone(),
                a: x.cloned().unwrap_or(Value::Null),
                b: y.cloned().unwrap_or(Value::Null),
            });
        }
    }
}

/// What differs between setups A and B: the model, every setup key, and for double-track
/// models every OCD parameter (resolved: a car file against a built-in set compares their
/// values, not their overrides).
pub fn differences(a: &Setup, b: &Setup) -> gggv::Result<Vec<Difference>> {
    let mut out = Vec::new();
    let validation = |s: &Setup| s.model_entry().is_ok_and(|e| !e.is_ocd());
    let keep_validation = validation(a) && validation(b);
    let strip = |s: &Setup| {
        let mut v = serde_json::to_value(s).expect("a setup serialises");
        if let Some(o) = v.as_object_mut() {
            o.remove("ocd");
            if !keep_validation {
                o.remove("validation");
            }
        }
        let mut flat = Map::new();
        flatten("", &v, &mut flat);
        flat
    };
    differing(&strip(a), &strip(b), &mut out);
    let ocd = |s: &Setup| -> gggv::Result<Map<String, Value>> {
        Ok(if s.model_entry()?.is_ocd() {
            s.ocd_params()?.to_json_map()
        } else {
            Map::new()
        })
    };
    let (oa, ob) = (ocd(a)?, ocd(b)?);
    if !oa.is_empty() && !ob.is_empty() {
        differing(&oa, &ob, &mut out);
    }
    Ok(out)
}

/// [`differences`] of two setups (JSON) as a JSON list of `{key, a, b}`.
#[wasm_bindgen(js_name = setupDifferences)]
pub fn setup_differences(a_json: &str, b_json: &str) -> Result<String, JsError> {
    let a = parse_setup(a_json, "the pinned setup A")?;
    let b = parse_setup(b_json, "the setup B")?;
    let d = differences(&a, &b).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(serde_json::to_string(&d).expect("serialises"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_name_each_changed_key_with_both_values() {
        let a = Setup::for_model("ocd-mf52", gggv::maneuver::Procedure::Gggv).unwrap();
        let b = a
            .with_overrides(&[
                "vehicle_dynamics_double_track.mass_vehicle_kg=850",
                "grid.v.count=4",
            ])
            .unwrap();
        let d = differences(&a, &b).unwrap();
        let keys: Vec<&str> = d.iter().map(|d| d.key.as_str()).collect();
        assert_eq!(
            keys,
            ["grid.v", "vehicle_dynamics_double_track.mass_vehicle_kg"]
        );
        assert_eq!(d[1].b, serde_json::json!(850.0));
        assert!(d[1].a.as_f64().unwrap() != 850.0);
        assert!(differences(&a, &a).unwrap().is_empty());
        // Validation against MF52: the model differs; the validation table is not listed.
        let v = Setup::default();
        let d = differences(&v, &a).unwrap();
        assert!(d.iter().any(|d| d.key == "model"));
        assert!(!d.iter().any(|d| d.key.starts_with("validation.")));
    }

    #[test]
    fn a_comparison_link_round_trips_through_the_page_api() {
        let a = r#"{"model": "validation"}"#;
        let b = r#"{"model": "validation", "validation": {"mass_kg": 850}}"#;
        let link = encode_share_link(b, "{}", a).unwrap();
        let back: Value = serde_json::from_str(&decode_share_link(&link).unwrap()).unwrap();
        assert_eq!(back["setup"]["validation"]["mass_kg"], 850.0);
        assert_eq!(back["compare"]["validation"]["mass_kg"], 782.0);
        let plain = encode_share_link(b, "{}", "").unwrap();
        let back: Value = serde_json::from_str(&decode_share_link(&plain).unwrap()).unwrap();
        assert!(back["compare"].is_null());
    }
}
