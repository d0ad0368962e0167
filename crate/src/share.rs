//! Share links: a whole setup (and the selected slice) in a compact, versioned URL fragment.
//!
//! The fragment is `v1=` followed by URL-safe base64 (no padding) of a JSON object holding the
//! model, the procedure and only the settings that differ from that model's defaults, plus the
//! view. Opening it merges those values over the same defaults, so the setup is restored
//! exactly (f64 values round-trip through JSON).
//!
//! A link that carries a car read from a file (model `ocd-file`) or a pinned comparison setup
//! is `v2=`: the same JSON, raw-deflate compressed, then base64url. A car from a file is written
//! as its differences from the built-in parameter set of the same tire and aero model
//! (`"ocd": {"base": "ocd-mf52", "set": {…}}`), or whole when no built-in set has its
//! combination; the pinned setup "A" of a comparison is under `"compare"`, written the same way.
//!
//! Since the manoeuvre's settings are grouped by phase (`maneuver.settle.max_s`), every link
//! is `v3=`: the same JSON with the grouped keys, always compressed. `v1=` and `v2=` links
//! hold the flat keys of before (`maneuver.settle_max_s`); they read as ever, their keys moved
//! to the groups ([`crate::maneuver::migrate_keys`]).
//!
//! A link holds only what differs from the defaults of the build that wrote it, so when a
//! default changes, the link version goes up and older links open with the old value where
//! they do not give one ([`OLD_DEFAULTS`]): `v4=` links are `v3=` links written after
//! `maneuver.search.fold_max_share` went from 0.04 to 0.08, `v5=` links `v4=` links written
//! after `maneuver.integration.step_tol` went from 0.05 to 0.0125 (the gggv procedure's),
//! `v6=` links `v5=` links written after `maneuver.integration.lagged_wheel_speeds` went
//! from on to off (the gggv procedure's), `v7=` links `v6=` links written after
//! `maneuver.integration.substep_margin` went from 1/3 to 1 (the gggv procedure's).

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine as _;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::error::{Error, Result};
use crate::maneuver::Procedure;
use crate::model::ocd::BUILTIN_NAMES;
use crate::model::OcdParams;
use crate::setup::{Setup, OCD_FILE};

/// The share-link format version this build writes (grouped manoeuvre keys, compressed),
/// and the newest it reads.
pub const VERSION: u32 = 7;

/// Manoeuvre defaults that changed since an older link version: (the newest link version
/// written with the old default, the procedure whose default it was or `None` for both,
/// the settings group, the key, the old default). A link of that version or older that does
/// not give the key opens with the old default, as the build that wrote it meant.
pub const OLD_DEFAULTS: &[(u32, Option<Procedure>, &str, &str, OldDefault)] = &[
    (
        3,
        None,
        "search",
        "fold_max_share",
        OldDefault::Number(0.04),
    ),
    (
        4,
        Some(Procedure::Gggv),
        "integration",
        "step_tol",
        OldDefault::Number(0.05),
    ),
    (
        5,
        Some(Procedure::Gggv),
        "integration",
        "lagged_wheel_speeds",
        OldDefault::Switch(true),
    ),
    (
        6,
        Some(Procedure::Gggv),
        "integration",
        "substep_margin",
        OldDefault::Number(1.0 / 3.0),
    ),
];

/// A default of before ([`OLD_DEFAULTS`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OldDefault {
    Number(f64),
    Switch(bool),
}

impl From<OldDefault> for Value {
    fn from(d: OldDefault) -> Self {
        match d {
            OldDefault::Number(x) => Value::from(x),
            OldDefault::Switch(b) => Value::from(b),
        }
    }
}

/// The most bytes a compressed link may inflate to (a bomb is refused, not expanded).
const MAX_INFLATED: usize = 8 << 20;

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

/// Everything a link holds: the setup, the view and, for an A/B comparison, the pinned
/// setup A (the link's `setup` is B).
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// The current setup (B of a comparison).
    pub setup: Setup,
    /// The selected slice and overlays.
    pub view: View,
    /// The pinned setup A of a comparison, if any.
    pub compare: Option<Setup>,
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

/// The built-in parameter set with the same tire and aero model as `params`, if any.
fn builtin_like(params: &OcdParams) -> Option<(&'static str, OcdParams)> {
    BUILTIN_NAMES.iter().find_map(|&name| {
        let b = OcdParams::builtin(name)?;
        (b.tire_kind() == params.tire_kind() && b.aero_kind() == params.aero_kind())
            .then_some((name, b))
    })
}

/// One setup as the link writes it: the model, the procedure and what differs from that
/// model's defaults; a car from a file as its differences from the like built-in set.
fn payload(setup: &Setup) -> Result<Map<String, Value>> {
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
    if setup.model == OCD_FILE {
        let params = setup.ocd_params()?;
        if let Some((name, builtin)) = builtin_like(&params) {
            let base = builtin.to_json_map();
            let changed: Map<String, Value> = params
                .to_json_map()
                .into_iter()
                .filter(|(k, v)| base.get(k) != Some(v))
                .collect();
            out.insert(
                "ocd".into(),
                serde_json::json!({ "base": name, "set": changed }),
            );
        }
    }
    Ok(out)
}

/// Undoes [`payload`]'s compaction of a car file: `ocd.base` + the changed keys become the
/// whole parameter set again. Errors name the key.
fn expand_car(value: &mut Value) -> Result<()> {
    let Some(ocd) = value.get_mut("ocd").and_then(Value::as_object_mut) else {
        return Ok(());
    };
    let Some(base) = ocd.remove("base") else {
        return Ok(());
    };
    let name = base.as_str().unwrap_or_default();
    let builtin = BUILTIN_NAMES
        .contains(&name)
        .then(|| OcdParams::builtin(name))
        .flatten()
        .ok_or_else(|| {
            share_error(format!(
                "ocd.base: {base} is not a built-in parameter set (allowed: {})",
                BUILTIN_NAMES.join(", ")
            ))
        })?;
    let mut full = builtin.to_json_map();
    let set = match ocd.remove("set") {
        None => Map::new(),
        Some(Value::Object(m)) => m,
        Some(other) => {
            return Err(share_error(format!(
                "ocd.set: expected a table of OCD parameters, found {other}"
            )))
        }
    };
    for (k, v) in set {
        if !full.contains_key(&k) {
            return Err(share_error(format!(
                "ocd.set: unknown key `{k}`: not a parameter of the {} double-track model",
                builtin.model_name()
            )));
        }
        full.insert(k, v);
    }
    ocd.insert("set".into(), Value::Object(full));
    Ok(())
}

/// The fragment (without `#`) for `setup` and `view`.
pub fn encode(setup: &Setup, view: &View) -> Result<String> {
    encode_link(&Link {
        setup: setup.clone(),
        view: view.clone(),
        compare: None,
    })
}

/// The fragment (without `#`) of a whole [`Link`]: `v7=` and the compressed JSON.
pub fn encode_link(link: &Link) -> Result<String> {
    let mut out = payload(&link.setup)?;
    if link.view != View::default() {
        out.insert(
            "view".into(),
            serde_json::to_value(&link.view).expect("serialises"),
        );
    }
    if let Some(a) = &link.compare {
        out.insert("compare".into(), Value::Object(payload(a)?));
    }
    let json = serde_json::to_string(&Value::Object(out)).expect("serialises");
    let packed = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 9);
    Ok(format!("v{VERSION}={}", URL_SAFE_NO_PAD.encode(packed)))
}

/// Reads a fragment (with or without the leading `#`). Every error says what was wrong.
/// A comparison's pinned setup is checked and dropped (see [`decode_link`]).
pub fn decode(fragment: &str) -> Result<(Setup, View)> {
    let link = decode_link(fragment)?;
    Ok((link.setup, link.view))
}

/// Reads a fragment (with or without the leading `#`) with everything it holds.
pub fn decode_link(fragment: &str) -> Result<Link> {
    let fragment = fragment.strip_prefix('#').unwrap_or(fragment);
    let (version, payload) = fragment
        .split_once('=')
        .and_then(|(v, p)| Some((v.strip_prefix('v')?, p)))
        .ok_or_else(|| {
            share_error(format!(
                "expected '#v1=…' or '#v{VERSION}=…', found '{}'",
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
    let mut bytes = URL_SAFE_NO_PAD
        .decode(payload.trim_end_matches('='))
        .map_err(|e| {
            share_error(format!(
                "the data after 'v{version}=' is not valid base64 ({e})"
            ))
        })?;
    if version >= 2 {
        bytes = miniz_oxide::inflate::decompress_to_vec_with_limit(&bytes, MAX_INFLATED).map_err(
            |e| {
                share_error(format!(
                    "the data after 'v{version}=' is not compressed as gggv compresses it ({})",
                    match e.status {
                        miniz_oxide::inflate::TINFLStatus::HasMoreOutput =>
                            "it inflates to more than 8 MB",
                        _ => "damaged or truncated",
                    }
                ))
            },
        )?;
    }
    let text = String::from_utf8(bytes).map_err(|_| share_error("the data is not text"))?;
    let mut value: Value = serde_json::from_str(&text)
        .map_err(|e| share_error(format!("the data is not valid JSON ({e})")))?;
    let (view, compare) = match value.as_object_mut() {
        Some(o) => (o.remove("view"), o.remove("compare")),
        None => (None, None),
    };
    let view = match view {
        Some(v) => serde_json::from_value(v).map_err(|e| share_error(format!("view: {e}")))?,
        None => View::default(),
    };
    let setup = setup_of(value, version)?;
    let compare = match compare {
        Some(a) => Some(setup_of(a, version).map_err(|e| match e {
            Error::Config { message, .. } => share_error(format!("compare: {message}")),
            other => share_error(format!("compare: {other}")),
        })?),
        None => None,
    };
    Ok(Link {
        setup,
        view,
        compare,
    })
}

/// Gives a link of `version` the defaults of the build that wrote it ([`OLD_DEFAULTS`])
/// where it does not give the value itself; its flat keys of before the groups are moved
/// to them first.
fn old_defaults(value: &mut Value, version: u32) -> Result<()> {
    let Some(top) = value.as_object_mut() else {
        return Ok(());
    };
    // A link names its procedure (`maneuver.procedure`); one without is gggv's.
    let procedure = top
        .get("maneuver")
        .and_then(|m| m.get("procedure"))
        .and_then(|p| serde_json::from_value::<Procedure>(p.clone()).ok())
        .unwrap_or(Procedure::Gggv);
    for &(_, _, group, key, old) in OLD_DEFAULTS
        .iter()
        .filter(|d| version <= d.0 && d.1.is_none_or(|p| p == procedure))
    {
        let maneuver = top
            .entry("maneuver")
            .or_insert_with(|| Value::Object(Map::new()));
        let Value::Object(m) = maneuver else {
            return Ok(()); // not a table: the setup's reader names it
        };
        crate::maneuver::migrate_keys(m).map_err(|e| share_error(format!("maneuver: {e}")))?;
        let table = m.entry(group).or_insert_with(|| Value::Object(Map::new()));
        if let Value::Object(t) = table {
            t.entry(key).or_insert_with(|| Value::from(old));
        }
    }
    Ok(())
}

/// One setup of a link's payload of `version`, merged over its model's defaults and checked.
fn setup_of(mut value: Value, version: u32) -> Result<Setup> {
    let model = value
        .get("model")
        .and_then(Value::as_str)
        .unwrap_or("validation")
        .to_string();
    crate::registry::find(&model)?;
    expand_car(&mut value)?;
    old_defaults(&mut value, version)?;
    let mut setup = Setup::from_text(&value.to_string(), "the share link", None, None)?;
    setup.validate()?;
    if setup.model == OCD_FILE {
        // The car's values as the loader writes them (`800` and `800.0` are one mass), so a
        // link read and written again is the same link.
        setup.ocd.set = setup.ocd_params()?.to_json_map().into_iter().collect();
    }
    Ok(setup)
}

fn truncate(s: &str) -> String {
    s.chars().take(40).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maneuver::ManeuverSettings;
    use crate::setup::Range;

    #[test]
    fn default_setup_gives_a_short_link_that_round_trips() {
        let s = Setup::default();
        let link = encode(&s, &View::default()).unwrap();
        assert!(link.starts_with("v7=") && link.len() < 90, "{link}");
        assert_eq!(decode(&link).unwrap(), (s, View::default()));
    }

    #[test]
    fn a_link_of_before_a_default_changed_opens_with_the_old_default() {
        let s = Setup::default();
        assert_eq!(s.maneuver.search.fold_max_share, 0.08);
        let link = encode(&s, &View::default()).unwrap();
        // The same payload as a version-3 link: written when the default was 0.04.
        let old = link.replacen("v7=", "v3=", 1);
        let (opened, _) = decode(&old).unwrap();
        assert_eq!(opened.maneuver.search.fold_max_share, 0.04);
        assert_eq!(opened.maneuver.integration.step_tol, 0.05);
        // A value the old link gives stands; written again, the link says 0.04 itself.
        let mut given = s.clone();
        given.maneuver.search.fold_max_share = 0.06;
        given.maneuver.integration.step_tol = 0.02;
        given.maneuver.integration.lagged_wheel_speeds = true;
        given.maneuver.integration.substep_margin = 0.5;
        let old = encode(&given, &View::default())
            .unwrap()
            .replacen("v7=", "v3=", 1);
        assert_eq!(decode(&old).unwrap().0, given);
        let again = encode(&opened, &View::default()).unwrap();
        assert_eq!(decode(&again).unwrap().0, opened);
    }

    #[test]
    fn an_old_default_of_one_procedure_is_not_given_to_the_other() {
        let s = Setup::default();
        assert_eq!(s.maneuver.integration.step_tol, 0.0125);
        let v4 = encode(&s, &View::default())
            .unwrap()
            .replacen("v7=", "v4=", 1);
        let (opened, _) = decode(&v4).unwrap();
        assert_eq!(opened.maneuver.integration.step_tol, 0.05);
        assert!(opened.maneuver.integration.lagged_wheel_speeds);
        assert_eq!(opened.maneuver.search.fold_max_share, 0.08);
        // A version-5 link of the gggv procedure was written when the dynamics saw the
        // lagged wheel speeds; only that default is its old one.
        assert!(!s.maneuver.integration.lagged_wheel_speeds);
        let v5 = encode(&s, &View::default())
            .unwrap()
            .replacen("v7=", "v5=", 1);
        let (opened, _) = decode(&v5).unwrap();
        assert!(opened.maneuver.integration.lagged_wheel_speeds);
        assert_eq!(opened.maneuver.integration.step_tol, 0.0125);
        // A version-6 link: without the lag, with the substeps of then (1/3).
        assert_eq!(s.maneuver.integration.substep_margin, 1.0);
        let v6 = encode(&s, &View::default())
            .unwrap()
            .replacen("v7=", "v6=", 1);
        let (opened, _) = decode(&v6).unwrap();
        assert!(!opened.maneuver.integration.lagged_wheel_speeds);
        assert_eq!(opened.maneuver.integration.substep_margin, 1.0 / 3.0);
        // The reference procedure's step check was off before and is off now.
        let mut r = Setup::default();
        r.maneuver = ManeuverSettings::preset(Procedure::Reference, r.maneuver.dt_s);
        assert_eq!(r.maneuver.integration.step_tol, 0.0);
        let v4 = encode(&r, &View::default())
            .unwrap()
            .replacen("v7=", "v4=", 1);
        assert_eq!(decode(&v4).unwrap().0, r);
    }

    #[test]
    fn changed_values_round_trip_exactly() {
        let mut s = Setup::default();
        s.validation.mass_kg = 0.1 + 0.2; // not a short decimal
        s.grid.ax = Range::new(-25.0, 15.0, 11);
        s.maneuver.ramp.target_ay_rate_mps3 = 0.5;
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

    /// A car from a file (MF52 with another mass): a short compressed link of its
    /// differences from the MF52 set, which opens the whole car again.
    #[test]
    fn a_car_file_travels_as_its_differences_from_the_builtin_set() {
        let mut car = OcdParams::builtin("ocd-mf52").unwrap();
        car.set("vehicle_dynamics_double_track.mass_vehicle_kg", "850")
            .unwrap();
        let mut s = Setup::for_model(OCD_FILE, crate::maneuver::Procedure::Gggv).unwrap();
        s.ocd.set = car.to_json_map().into_iter().collect();
        s.grid.v = Range::new(30.0, 50.0, 2);
        let link = encode(&s, &View::default()).unwrap();
        assert!(link.starts_with("v7=") && link.len() < 300, "{link}");
        let (back, _) = decode(&link).unwrap();
        assert_eq!(back, s);
        assert_eq!(back.ocd_params().unwrap(), car);
        // Inside: the base and the one changed key.
        let json =
            miniz_oxide::inflate::decompress_to_vec(&URL_SAFE_NO_PAD.decode(&link[3..]).unwrap())
                .unwrap();
        let v: Value = serde_json::from_slice(&json).unwrap();
        assert_eq!(v["ocd"]["base"], "ocd-mf52");
        assert_eq!(v["ocd"]["set"].as_object().unwrap().len(), 1);
    }

    /// A car written with integers (as a hand-made file may be) reads back as the loader
    /// writes it, and a link read and written again reads the same.
    #[test]
    fn a_car_link_round_trips_through_decode_and_encode() {
        let mut set = OcdParams::builtin("ocd-mf52").unwrap().to_json_map();
        set.insert(
            "vehicle_dynamics_double_track.mass_vehicle_kg".into(),
            serde_json::json!(850),
        );
        let json = serde_json::json!({"model": "ocd-file", "ocd": {"set": set}}).to_string();
        let link = format!("v1={}", URL_SAFE_NO_PAD.encode(json));
        let (s, v) = decode(&link).unwrap();
        assert_eq!(
            s.ocd.set["vehicle_dynamics_double_track.mass_vehicle_kg"],
            serde_json::json!(850.0)
        );
        let again = encode(&s, &v).unwrap();
        assert_eq!(decode(&again).unwrap(), (s, v));
    }

    #[test]
    fn a_comparison_link_carries_both_setups() {
        let a = Setup::default();
        let mut b = a.clone();
        b.validation.mass_kg = 850.0;
        let link = Link {
            setup: b.clone(),
            view: View::default(),
            compare: Some(a.clone()),
        };
        let text = encode_link(&link).unwrap();
        assert!(text.starts_with("v7="), "{text}");
        assert_eq!(decode_link(&text).unwrap(), link);
        // A bad pinned setup is named as such.
        let json = r#"{"model":"validation","compare":{"validation":{"mass_kg":-1}}}"#;
        let packed = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 9);
        let e = decode_link(&format!("v2={}", URL_SAFE_NO_PAD.encode(packed)))
            .unwrap_err()
            .to_string();
        assert!(e.contains("compare") && e.contains("mass_kg"), "{e}");
    }

    #[test]
    fn damaged_compressed_links_and_bad_car_bases_say_what_is_wrong() {
        let e = decode("v2=AAAA").unwrap_err().to_string();
        assert!(e.contains("not compressed as gggv compresses it"), "{e}");
        for (json, words) in [
            (
                r#"{"model":"ocd-file","ocd":{"base":"ocd-nope","set":{}}}"#,
                "not a built-in parameter set",
            ),
            (
                r#"{"model":"ocd-file","ocd":{"base":"ocd-mf52","set":{"x.y":1}}}"#,
                "unknown key `x.y`",
            ),
            (
                r#"{"model":"ocd-file","ocd":{"base":"ocd-mf52","set":{"vehicle_dynamics_double_track.mass_vehicle_kg":-3}}}"#,
                "mass_vehicle_kg",
            ),
        ] {
            let packed = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), 9);
            let e = decode(&format!("v2={}", URL_SAFE_NO_PAD.encode(packed)))
                .unwrap_err()
                .to_string();
            assert!(e.contains(words), "{json}: {e}");
        }
    }
}
