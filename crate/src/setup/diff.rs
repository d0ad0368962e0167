//! What differs between two setups, key by key: the comparison's list on the page and the
//! refusal of `gggv merge` for parts of different setups name the same keys.

use serde::Serialize;
use serde_json::{Map, Value};

use super::Setup;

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
pub fn differences(a: &Setup, b: &Setup) -> crate::Result<Vec<Difference>> {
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
    let ocd = |s: &Setup| -> crate::Result<Map<String, Value>> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_name_each_changed_key_with_both_values() {
        let a = Setup::for_model("ocd-mf52", crate::maneuver::Procedure::Gggv).unwrap();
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
}
