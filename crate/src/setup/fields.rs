//! What each setting is called, what it is measured in and, for a choice, its options: the
//! labels of the page's editor and of the comparison's list of differences (through the wasm
//! API's `editorFields()`), kept beside the settings instead of in the page's code. OCD
//! parameters, whose keys are upstream's, get theirs from the key ([`ocd_words`]).

use serde::Serialize;

/// One setting of a [`Setup`](super::Setup) by its key in `gggv.json`'s `"setup"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct FieldInfo {
    /// The dotted key (`validation.mass_kg`, `grid.v`).
    pub key: &'static str,
    /// What the editor calls it.
    pub label: &'static str,
    /// Its unit ("" for none, "–" for a plain ratio).
    pub unit: &'static str,
    /// For a choice: each allowed value with what the editor shows for it.
    pub options: &'static [(&'static str, &'static str)],
}

const fn field(
    key: &'static str,
    label: &'static str,
    unit: &'static str,
    options: &'static [(&'static str, &'static str)],
) -> FieldInfo {
    FieldInfo {
        key,
        label,
        unit,
        options,
    }
}

/// The editor's groups: a setup table and its title, in display order.
pub const GROUPS: &[(&str, &str)] = &[
    ("validation", "Vehicle: force-constrained validation model"),
    ("grid", "Grid"),
    ("drive", "Torque split"),
    ("maneuver", "Advanced: manoeuvre"),
];

/// Every setting of a setup but the OCD parameters, in the editor's order.
pub const FIELDS: &[FieldInfo] = &[
    field("validation.mass_kg", "Mass m", "kg", &[]),
    field("validation.lf_m", "CoG to front axle l_f", "m", &[]),
    field("validation.lr_m", "CoG to rear axle l_r", "m", &[]),
    field("validation.wheel_radius_m", "Rolling radius r", "m", &[]),
    field(
        "validation.a_max_mps2",
        "Force-circle radius a_max",
        "m/s²",
        &[],
    ),
    field(
        "validation.drag_mps2",
        "Drag as deceleration d",
        "m/s²",
        &[],
    ),
    field(
        "grid.gz",
        "Vertical acceleration g̃ (9.81 = flat)",
        "m/s²",
        &[],
    ),
    field("grid.v", "Speed v", "m/s", &[]),
    field("grid.ax", "Longitudinal acceleration a_x", "m/s²", &[]),
    field(
        "grid.insert_zero_ax",
        "Insert a_x = 0 when missing",
        "",
        &[],
    ),
    field(
        "grid.mu",
        "Friction scale μ (several are overlaid)",
        "–",
        &[],
    ),
    field(
        "grid.mu_axles",
        "μ applies to",
        "",
        &[
            ("both", "all four tires"),
            ("front", "the front tires"),
            ("rear", "the rear tires"),
        ],
    ),
    field(
        "grid.ax_adaptive_tol_mps2",
        "Adaptive a_x refinement, tolerance",
        "m/s²",
        &[],
    ),
    field(
        "drive.rear_drive_share",
        "Rear share of drive torque (cDiff)",
        "0–1",
        &[],
    ),
    field(
        "drive.brake_front_share",
        "Front share of brake torque (brake balance)",
        "0–1",
        &[],
    ),
    field(
        "maneuver.procedure",
        "Preset",
        "",
        &[
            ("gggv", "gggv (accurate, fast)"),
            ("reference", "reference (paper’s constants)"),
        ],
    ),
    field("maneuver.dt_s", "Integration step t_s", "s", &[]),
    field("maneuver.wait_pid_s", "PID starts after", "s", &[]),
    field(
        "maneuver.wait_ext_force_s",
        "External force starts after",
        "s",
        &[],
    ),
    field(
        "maneuver.ext_force_ramp_s",
        "External force ramp, longest",
        "s",
        &[],
    ),
    field(
        "maneuver.ext_force_ramp_rate_mps3",
        "External force ramp rate (0 = fixed time)",
        "m/s³",
        &[],
    ),
    field("maneuver.pid_kp", "Speed PID k_p", "N·m per m/s", &[]),
    field("maneuver.pid_ki", "Speed PID k_i", "N·m per m", &[]),
    field("maneuver.pid_kd", "Speed PID k_d", "N·m per m/s²", &[]),
    field(
        "maneuver.torque_min_nm",
        "Torque limit, braking",
        "N·m",
        &[],
    ),
    field("maneuver.torque_max_nm", "Torque limit, drive", "N·m", &[]),
    field(
        "maneuver.pid_feedforward",
        "Feedforward of drag and external force",
        "",
        &[],
    ),
    field(
        "maneuver.settle_v_tol_mps",
        "Settled: |v − v_set| below",
        "m/s",
        &[],
    ),
    field(
        "maneuver.settle_ax_tol_mps2",
        "Settled: |mean a_x| below",
        "m/s²",
        &[],
    ),
    field(
        "maneuver.settle_signal",
        "Settle test measures a_x from",
        "",
        &[
            ("speed", "the speed (Δv/Δt)"),
            ("model-ax", "the model’s a_x output"),
        ],
    ),
    field(
        "maneuver.step_test_v_tol_mps",
        "Gain test goes on while |v − v_set| below",
        "m/s",
        &[],
    ),
    field(
        "maneuver.step_test_ax_tol_mps2",
        "Gain test goes on while |mean a_x| below",
        "m/s²",
        &[],
    ),
    field("maneuver.mean_window_s", "Moving-mean window", "s", &[]),
    field(
        "maneuver.step_delta_rad",
        "Gain-test steering step Δδ",
        "rad",
        &[],
    ),
    field("maneuver.step_rise_s", "Gain-test rise time", "s", &[]),
    field("maneuver.step_read_s", "κ read after", "s", &[]),
    field(
        "maneuver.step_steady_ay_rate_mps3",
        "κ read once a_y changes slower than",
        "m/s³",
        &[],
    ),
    field(
        "maneuver.step_hold_max_s",
        "Longest wait for a steady a_y",
        "s",
        &[],
    ),
    field(
        "maneuver.ramp_from_step",
        "Ramp continues from the step angle",
        "",
        &[],
    ),
    field(
        "maneuver.step_return_s",
        "Reference: step test lasts at least",
        "s",
        &[],
    ),
    field(
        "maneuver.step_return_ay_mps2",
        "Reference: straight again below",
        "m/s²",
        &[],
    ),
    field(
        "maneuver.target_ay_rate_mps3",
        "Target a_y ramp rate",
        "m/s³",
        &[],
    ),
    field(
        "maneuver.ramp_start_yaw_err_rate",
        "Ramp starts when ė below",
        "rad/s²",
        &[],
    ),
    field(
        "maneuver.yaw_err_rate_detect",
        "Instability: ė above",
        "rad/s²",
        &[],
    ),
    field("maneuver.yaw_err_max", "Instability: e above", "rad/s", &[]),
    field(
        "maneuver.yaw_err_rate_stable",
        "Stable sample: ė below",
        "rad/s²",
        &[],
    ),
    field(
        "maneuver.no_increase_s",
        "Understeer peak: no rise for",
        "s",
        &[],
    ),
    field("maneuver.delta_max_rad", "Steering limit", "rad", &[]),
    field(
        "maneuver.speed_loss_mps",
        "Speed lost: |v − v_set| above",
        "m/s",
        &[],
    ),
    field("maneuver.t_max_s", "Time limit per run", "s", &[]),
    field(
        "maneuver.diverged_accel_mps2",
        "Diverged: |a_x| or |a_y| above",
        "m/s²",
        &[],
    ),
    field(
        "maneuver.step_steady_beta_rate_radps",
        "κ read once β changes slower than",
        "rad/s",
        &[],
    ),
    field(
        "maneuver.pid_anti_windup",
        "Speed PID stops integrating while clamped (anti-windup)",
        "",
        &[],
    ),
    field(
        "maneuver.brake_torque_per_wheel",
        "Reference: brake share applied per wheel (doubles the torque)",
        "",
        &[],
    ),
    field(
        "maneuver.scoring",
        "Ramp scored by",
        "",
        &[
            ("last-stable", "the last stable sample (gggv)"),
            ("reference", "the running maximum (reference)"),
        ],
    ),
    field(
        "maneuver.clean_peak_yaw_err_radps",
        "Clean understeer peak: e below",
        "rad/s",
        &[],
    ),
    field(
        "maneuver.stability_search",
        "Stability search with held steering",
        "",
        &[],
    ),
    field(
        "maneuver.hold.move_s",
        "Hold: steering moves to δ in",
        "s",
        &[],
    ),
    field("maneuver.hold.block_s", "Hold: block length", "s", &[]),
    field(
        "maneuver.hold.ay_tol_mps2",
        "Hold steady: a_y change below",
        "m/s²",
        &[],
    ),
    field(
        "maneuver.hold.beta_tol_rad",
        "Hold steady: β change below",
        "rad",
        &[],
    ),
    field(
        "maneuver.hold.leave_beta_rad",
        "Hold leaving: β moved by",
        "rad",
        &[],
    ),
    field(
        "maneuver.hold.leave_ay_share",
        "Hold leaving: a_y fell by the share",
        "–",
        &[],
    ),
    field("maneuver.hold.max_s", "Hold: longest", "s", &[]),
    field(
        "maneuver.hold.ay_rel_tol",
        "Search stops: best a_y within the share of the fold",
        "–",
        &[],
    ),
    field(
        "maneuver.hold.delta_rel_tol",
        "Search stops: δ bracket narrower than the share",
        "–",
        &[],
    ),
    field(
        "maneuver.hold.max_holds",
        "Search: most holds per run",
        "",
        &[],
    ),
    field(
        "maneuver.hold.fold_max_share",
        "Fold taken when at most the share above the best hold",
        "–",
        &[],
    ),
    field(
        "maneuver.hold.fit_rel_tol",
        "Search stops: fold fits agree within the share",
        "–",
        &[],
    ),
    field(
        "maneuver.hold.verified_share",
        "Fold taken only with a steady hold within the share below it",
        "–",
        &[],
    ),
    field(
        "maneuver.substep_margin",
        "Substeps: share of the model's stable step",
        "–",
        &[],
    ),
    field(
        "maneuver.settle_max_s",
        "Not settled after (then checked with the torque fixed)",
        "s",
        &[],
    ),
    field(
        "maneuver.step_tol",
        "Step check: more substeps above the error",
        "–",
        &[],
    ),
    field(
        "maneuver.wheel_limits",
        "Stop when a wheel locks or spins",
        "",
        &[],
    ),
];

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
            .filter(|k| FIELDS.iter().filter(|f| f.key == k.as_str()).count() != 1)
            .collect();
        assert!(missing.is_empty(), "no single label: {missing:?}");
        for f in FIELDS {
            assert!(all.iter().any(|k| k == f.key), "{} is not a setting", f.key);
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
        for v in values("maneuver.scoring") {
            let s = base_setup()
                .with_overrides(&[format!("maneuver.scoring={v}")])
                .unwrap();
            assert_eq!(serde_json::to_value(s.maneuver.scoring).unwrap(), v);
        }
        let base = Setup::default();
        for v in values("maneuver.settle_signal") {
            let s = base
                .with_overrides(&[format!("maneuver.settle_signal={v}")])
                .unwrap();
            assert_eq!(serde_json::to_value(s.maneuver.settle_signal).unwrap(), v);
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
