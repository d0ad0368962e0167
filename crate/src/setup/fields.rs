//! What each setting is called, what it is measured in and, for a choice, its options: the
//! labels of the page's editor and of the comparison's list of differences (through the wasm
//! API's `editorFields()`), kept beside the settings instead of in the page's code. OCD
//! parameters, whose keys are upstream's, get theirs from the key ([`ocd_words`]).

use std::sync::LazyLock;

use serde::Serialize;

use crate::maneuver::{DriveSettings, Field, ManeuverSettings};

/// One setting of a [`Setup`](super::Setup) by its key in `gggv.json`'s `"setup"`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct FieldInfo {
    /// The dotted key (`validation.mass_kg`, `grid.v`, `maneuver.settle.max_s`).
    pub key: String,
    /// What the editor calls it.
    pub label: &'static str,
    /// Its unit ("" for none, "–" for a plain ratio).
    pub unit: &'static str,
    /// What it does, in a paragraph (the field's doc comment; "" where there is none yet).
    pub help: String,
    /// For a choice: each allowed value with what the editor shows for it.
    pub options: &'static [(&'static str, &'static str)],
}

/// The editor's groups: a setup table and its title, in display order.
pub const GROUPS: &[(&str, &str)] = &[
    ("validation", "Vehicle: force-constrained validation model"),
    ("grid", "Grid"),
    ("drive", "Torque split"),
    ("maneuver", "Advanced: manoeuvre"),
];

/// Key, label, unit and options of a setting whose struct has no table of its own yet.
type Hand = (
    &'static str,
    &'static str,
    &'static str,
    &'static [(&'static str, &'static str)],
);

/// The validation model's parameters and the grid (their structs live in `model` and
/// `grid.rs`).
const HAND: &[Hand] = &[
    ("validation.mass_kg", "Mass m", "kg", &[]),
    ("validation.lf_m", "CoG to front axle l_f", "m", &[]),
    ("validation.lr_m", "CoG to rear axle l_r", "m", &[]),
    ("validation.wheel_radius_m", "Rolling radius r", "m", &[]),
    (
        "validation.a_max_mps2",
        "Force-circle radius a_max",
        "m/s²",
        &[],
    ),
    (
        "validation.drag_mps2",
        "Drag as deceleration d",
        "m/s²",
        &[],
    ),
    (
        "grid.gz",
        "Vertical acceleration g̃ (9.81 = flat)",
        "m/s²",
        &[],
    ),
    ("grid.v", "Speed v", "m/s", &[]),
    ("grid.ax", "Longitudinal acceleration a_x", "m/s²", &[]),
    (
        "grid.insert_zero_ax",
        "Insert a_x = 0 when missing",
        "",
        &[],
    ),
    (
        "grid.mu",
        "Friction scale μ (several are overlaid)",
        "–",
        &[],
    ),
    (
        "grid.mu_axles",
        "μ applies to",
        "",
        &[
            ("both", "all four tires"),
            ("front", "the front tires"),
            ("rear", "the rear tires"),
        ],
    ),
    (
        "grid.ax_adaptive_tol_mps2",
        "Adaptive a_x refinement, tolerance",
        "m/s²",
        &[],
    ),
];

/// Every setting of a setup but the OCD parameters, in the editor's order: the validation
/// model and the grid from [`HAND`], the drive split and the manoeuvre from their groups'
/// tables ([`DriveSettings::FIELDS`], [`ManeuverSettings::GROUPS`]).
pub static FIELDS: LazyLock<Vec<FieldInfo>> = LazyLock::new(|| {
    let mut out: Vec<FieldInfo> = HAND
        .iter()
        .map(|&(key, label, unit, options)| FieldInfo {
            key: key.to_string(),
            label,
            unit,
            help: String::new(),
            options,
        })
        .collect();
    let from = |prefix: String, f: &Field| FieldInfo {
        key: format!("{prefix}{}", f.name),
        label: f.label,
        unit: f.unit,
        help: f.help_text(),
        options: f.options,
    };
    out.extend(
        DriveSettings::FIELDS
            .iter()
            .map(|f| from("drive.".into(), f)),
    );
    for g in ManeuverSettings::GROUPS {
        let prefix = match g.key {
            "" => "maneuver.".to_string(),
            k => format!("maneuver.{k}."),
        };
        out.extend(g.fields.iter().map(|f| from(prefix.clone(), f)));
    }
    out
});

/// The [`FieldInfo`] of a setup key.
pub fn field_info(key: &str) -> Option<&'static FieldInfo> {
    FIELDS.iter().find(|f| f.key == key)
}

/// How an OCD parameter reads: its key without the common prefix and the unit suffix, the
/// unit the suffix names, and for one wheel's tire key that wheel.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct OcdWords {
    /// E.g. "mass vehicle", "tire: PCX1".
    pub label: String,
    /// E.g. "kg" ("" when the key names none).
    pub unit: &'static str,
    /// E.g. "front_left" for a tire key of that wheel.
    pub wheel: Option<String>,
}

/// Unit suffixes of upstream's keys (first match wins: longer suffixes first).
const UNITS: &[(&str, &str)] = &[
    ("_kgpm2", "kg·m²"),
    ("_kgm2", "kg·m²"),
    ("_kgpm3", "kg/m³"),
    ("_kg", "kg"),
    ("_Nspm", "N·s/m"),
    ("_Npm", "N/m"),
    ("_radps", "rad/s"),
    ("_rad", "rad"),
    ("_mps", "m/s"),
    ("_m2", "m²"),
    ("_m", "m"),
    ("_s", "s"),
];

/// How the OCD parameter `key` reads (see [`OcdWords`]).
pub fn ocd_words(key: &str) -> OcdWords {
    let short = key
        .strip_prefix("vehicle_dynamics_double_track.")
        .unwrap_or(key);
    let (short, wheel) = match short.split_once("z.tire_model.") {
        Some((head, rest)) => match rest.split_once('.') {
            Some((wheel, name)) => (format!("{head}tire: {name}"), Some(wheel.to_string())),
            None => (short.to_string(), None),
        },
        None => (short.to_string(), None),
    };
    // A unit suffix ends a dotted part of the key (`_kg`, `cog.height_m`, `…_m.front`).
    let mut unit = "";
    let mut label = short.clone();
    'parts: for (start, part) in part_spans(&short) {
        for &(suffix, u) in UNITS {
            if part.ends_with(suffix) && part.len() > suffix.len() {
                unit = u;
                let end = start + part.len();
                label = format!("{}{}", &short[..end - suffix.len()], &short[end..]);
                break 'parts;
            }
        }
    }
    if unit.is_empty() && short.contains("T_PT1") {
        unit = "s";
    }
    OcdWords {
        label: label.replace('_', " "),
        unit,
        wheel,
    }
}

/// The dotted parts of `key` with their byte offsets.
fn part_spans(key: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut start = 0;
    key.split('.').map(move |p| {
        let s = start;
        start += p.len() + 1;
        (s, p)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maneuver::Procedure;
    use crate::model::FrictionAxles;
    use crate::setup::Setup;

    /// The dotted keys of a setup's leaves (ranges are leaves), without the OCD parameters.
    fn keys(s: &Setup) -> Vec<String> {
        fn walk(prefix: &str, v: &serde_json::Value, out: &mut Vec<String>) {
            match v {
                serde_json::Value::Object(m) if !m.contains_key("count") => {
                    for (k, x) in m {
                        let key = if prefix.is_empty() {
                            k.clone()
                        } else {
                            format!("{prefix}.{k}")
                        };
                        walk(&key, x, out);
                    }
                }
                _ => out.push(prefix.to_string()),
            }
        }
        let mut v = serde_json::to_value(s).unwrap();
        let o = v.as_object_mut().unwrap();
        o.remove("ocd");
        o.remove("model");
        let mut out = Vec::new();
        walk("", &v, &mut out);
        out
    }

    /// Every setting of every model's and procedure's defaults has exactly one entry, and
    /// every entry is a setting: a new setting without a label fails here.
    #[test]
    fn every_setting_has_one_label_and_every_label_a_setting() {
        let mut all: Vec<String> = Vec::new();
        for e in crate::registry::MODELS {
            for p in [Procedure::Gggv, Procedure::Reference] {
                all.extend(keys(&Setup::defaults(e, p)));
            }
        }
        all.sort();
        all.dedup();
        let missing: Vec<&String> = all
            .iter()
            .filter(|k| FIELDS.iter().filter(|f| f.key == **k).count() != 1)
            .collect();
        assert!(missing.is_empty(), "no single label: {missing:?}");
        for f in FIELDS.iter() {
            assert!(all.contains(&f.key), "{} is not a setting", f.key);
            assert!(!f.label.is_empty(), "{}", f.key);
        }
        for (g, _) in GROUPS {
            assert!(
                FIELDS.iter().any(|f| f.key.split('.').next() == Some(g)),
                "{g}"
            );
        }
    }

    /// Each choice lists exactly the values the setting takes.
    fn base_setup() -> Setup {
        Setup::default()
    }

    #[test]
    fn the_options_are_the_enums_values() {
        let values = |key: &str| -> Vec<&str> {
            field_info(key)
                .unwrap()
                .options
                .iter()
                .map(|o| o.0)
                .collect()
        };
        assert_eq!(values("grid.mu_axles"), FrictionAxles::NAMES);
        for p in [Procedure::Gggv, Procedure::Reference] {
            // A new variant must be added here (and to the options): the match is exhaustive.
            let name = match p {
                Procedure::Gggv | Procedure::Reference => serde_json::to_value(p)
                    .unwrap()
                    .as_str()
                    .unwrap()
                    .to_string(),
            };
            assert!(
                values("maneuver.procedure").contains(&name.as_str()),
                "{name}"
            );
        }
        assert_eq!(values("maneuver.procedure").len(), 2);
        for v in values("maneuver.ramp.scoring") {
            let s = base_setup()
                .with_overrides(&[format!("maneuver.ramp.scoring={v}")])
                .unwrap();
            assert_eq!(serde_json::to_value(s.maneuver.ramp.scoring).unwrap(), v);
        }
        let base = Setup::default();
        for v in values("maneuver.settle.signal") {
            let s = base
                .with_overrides(&[format!("maneuver.settle.signal={v}")])
                .unwrap();
            assert_eq!(serde_json::to_value(s.maneuver.settle.signal).unwrap(), v);
        }
        for v in values("maneuver.procedure") {
            assert!(v.parse::<Procedure>().is_ok(), "{v}");
        }
    }

    #[test]
    fn ocd_keys_read_as_words_with_their_units() {
        let w = ocd_words("vehicle_dynamics_double_track.mass_vehicle_kg");
        assert_eq!(
            (w.label.as_str(), w.unit, w.wheel),
            ("mass vehicle", "kg", None)
        );
        let w = ocd_words("vehicle_dynamics_double_track.z.tire_model.rear_right.PCX1");
        assert_eq!(w.label, "tire: PCX1");
        assert_eq!(w.wheel.as_deref(), Some("rear_right"));
        let w = ocd_words("vehicle_dynamics_double_track.cog.height_m");
        assert_eq!((w.label.as_str(), w.unit), ("cog.height", "m"));
        let w = ocd_words("steering_actuator.T_PT1");
        assert_eq!(w.unit, "s");
        // Every built-in key gets a label.
        for k in crate::model::OcdParams::builtin("ocd-mf52").unwrap().keys() {
            assert!(!ocd_words(&k).label.is_empty(), "{k}");
        }
    }
}
