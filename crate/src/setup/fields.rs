//! The words of every setting: its label, unit and, for a choice, the allowed values with
//! theirs. One table for the page's editor (through the wasm API's `settingFields()`), the
//! comparison's "mass 800 → 850 kg" and any other caller; a test checks that it names every
//! key of every model's setup, and only those, and that a choice's values are the enum's.

use serde::Serialize;

/// A group of settings: a table of the setup (`validation`, `grid`, …) with its title.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Group {
    /// The setup table's key.
    pub key: &'static str,
    /// The title the editor shows.
    pub title: &'static str,
}

/// One allowed value of a choice and its words.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Choice {
    /// The value, as the setup spells it.
    pub value: &'static str,
    /// What it means, in words.
    pub label: &'static str,
}

/// One setting by its key in gggv.json's "setup" (nested tables joined by dots).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Field {
    /// `validation.mass_kg`, `grid.v`, `maneuver.hold.max_s`, …
    pub key: &'static str,
    /// The label, with the symbol where there is one.
    pub label: &'static str,
    /// The unit (empty for switches and choices, `–` for ratios).
    pub unit: &'static str,
    /// The allowed values of a choice (empty otherwise).
    pub options: &'static [Choice],
}

/// The editor's groups, in order; `maneuver.hold` is shown inside `maneuver`.
pub const GROUPS: &[Group] = &[
    Group {
        key: "validation",
        title: "Vehicle: force-constrained validation model",
    },
    Group {
        key: "grid",
        title: "Grid",
    },
    Group {
        key: "drive",
        title: "Torque split",
    },
    Group {
        key: "maneuver",
        title: "Advanced: manoeuvre",
    },
    Group {
        key: "maneuver.hold",
        title: "Stability search: held-steering tests",
    },
];

const fn f(key: &'static str, label: &'static str, unit: &'static str) -> Field {
    Field {
        key,
        label,
        unit,
        options: &[],
    }
}

const fn choice(key: &'static str, label: &'static str, options: &'static [Choice]) -> Field {
    Field {
        key,
        label,
        unit: "",
        options,
    }
}

const fn c(value: &'static str, label: &'static str) -> Choice {
    Choice { value, label }
}

/// Every setting, in the editor's order.
pub const FIELDS: &[Field] = &[
    f("validation.mass_kg", "Mass m", "kg"),
    f("validation.lf_m", "CoG to front axle l_f", "m"),
    f("validation.lr_m", "CoG to rear axle l_r", "m"),
    f("validation.wheel_radius_m", "Rolling radius r", "m"),
    f("validation.a_max_mps2", "Force-circle radius a_max", "m/s²"),
    f("validation.drag_mps2", "Drag as deceleration d", "m/s²"),
    f("grid.gz", "Vertical acceleration g̃ (9.81 = flat)", "m/s²"),
    f("grid.v", "Speed v", "m/s"),
    f("grid.ax", "Longitudinal acceleration a_x", "m/s²"),
    f("grid.insert_zero_ax", "Insert a_x = 0 when missing", ""),
    f("grid.mu", "Friction scale μ (several are overlaid)", "–"),
    choice(
        "grid.mu_axles",
        "μ applies to",
        &[
            c("both", "all four tires"),
            c("front", "the front tires"),
            c("rear", "the rear tires"),
        ],
    ),
    f(
        "grid.ax_adaptive_tol_mps2",
        "Adaptive a_x refinement, tolerance",
        "m/s²",
    ),
    f(
        "drive.rear_drive_share",
        "Rear share of drive torque (cDiff)",
        "0–1",
    ),
    f(
        "drive.brake_front_share",
        "Front share of brake torque (brake balance)",
        "0–1",
    ),
    choice(
        "maneuver.procedure",
        "Preset",
        &[
            c("gggv", "gggv (accurate, fast)"),
            c("reference", "reference (paper\u{2019}s constants)"),
        ],
    ),
    f("maneuver.dt_s", "Integration step t_s", "s"),
    f("maneuver.wait_pid_s", "PID starts after", "s"),
    f(
        "maneuver.wait_ext_force_s",
        "External force starts after",
        "s",
    ),
    f(
        "maneuver.ext_force_ramp_s",
        "External force ramp, longest",
        "s",
    ),
    f(
        "maneuver.ext_force_ramp_rate_mps3",
        "External force ramp rate (0 = fixed time)",
        "m/s³",
    ),
    f("maneuver.pid_kp", "Speed PID k_p", "N·m per m/s"),
    f("maneuver.pid_ki", "Speed PID k_i", "N·m per m"),
    f("maneuver.pid_kd", "Speed PID k_d", "N·m per m/s²"),
    f("maneuver.torque_min_nm", "Torque limit, braking", "N·m"),
    f("maneuver.torque_max_nm", "Torque limit, drive", "N·m"),
    f(
        "maneuver.pid_feedforward",
        "Feedforward of drag and external force",
        "",
    ),
    f(
        "maneuver.pid_anti_windup",
        "Speed PID anti-windup (integrator held at the torque limit)",
        "",
    ),
    f(
        "maneuver.brake_torque_per_wheel",
        "Reference: brake balance applied per wheel (doubles the braking torque)",
        "",
    ),
    f(
        "maneuver.settle_v_tol_mps",
        "Settled: |v − v_set| below",
        "m/s",
    ),
    f(
        "maneuver.settle_ax_tol_mps2",
        "Settled: |mean a_x| below",
        "m/s²",
    ),
    choice(
        "maneuver.settle_signal",
        "Settle test measures a_x from",
        &[
            c("speed", "the speed (Δv/Δt)"),
            c("model-ax", "the model\u{2019}s a_x output"),
        ],
    ),
    f(
        "maneuver.step_test_v_tol_mps",
        "Gain test goes on while |v − v_set| below",
        "m/s",
    ),
    f(
        "maneuver.step_test_ax_tol_mps2",
        "Gain test goes on while |mean a_x| below",
        "m/s²",
    ),
    f("maneuver.mean_window_s", "Moving-mean window", "s"),
    f(
        "maneuver.step_delta_rad",
        "Gain-test steering step Δδ",
        "rad",
    ),
    f("maneuver.step_rise_s", "Gain-test rise time", "s"),
    f("maneuver.step_read_s", "κ read after", "s"),
    f(
        "maneuver.step_steady_ay_rate_mps3",
        "κ read once a_y changes slower than",
        "m/s³",
    ),
    f(
        "maneuver.step_steady_beta_rate_radps",
        "… and β changes slower than",
        "rad/s",
    ),
    f(
        "maneuver.step_hold_max_s",
        "Longest wait for a steady a_y",
        "s",
    ),
    f(
        "maneuver.ramp_from_step",
        "Ramp continues from the step angle",
        "",
    ),
    f(
        "maneuver.step_return_s",
        "Reference: step test lasts at least",
        "s",
    ),
    f(
        "maneuver.step_return_ay_mps2",
        "Reference: straight again below",
        "m/s²",
    ),
    f(
        "maneuver.target_ay_rate_mps3",
        "Target a_y ramp rate",
        "m/s³",
    ),
    f(
        "maneuver.ramp_start_yaw_err_rate",
        "Ramp starts when ė below",
        "rad/s²",
    ),
    f(
        "maneuver.yaw_err_rate_detect",
        "Instability: ė above",
        "rad/s²",
    ),
    f("maneuver.yaw_err_max", "Instability: e above", "rad/s"),
    f(
        "maneuver.yaw_err_rate_stable",
        "Stable sample: ė below",
        "rad/s²",
    ),
    f(
        "maneuver.no_increase_s",
        "Understeer peak: no rise for",
        "s",
    ),
    f("maneuver.delta_max_rad", "Steering limit", "rad"),
    f(
        "maneuver.speed_loss_mps",
        "Speed lost: |v − v_set| above",
        "m/s",
    ),
    f("maneuver.t_max_s", "Time limit per run", "s"),
    f(
        "maneuver.diverged_accel_mps2",
        "Diverged: |a_x| or |a_y| above",
        "m/s²",
    ),
    choice(
        "maneuver.scoring",
        "Ramp result",
        &[
            c("last-stable", "the last stable sample (gggv)"),
            c(
                "reference",
                "the reference\u{2019}s: running maximum unless flagged oversteer",
            ),
        ],
    ),
    f(
        "maneuver.clean_peak_yaw_err_radps",
        "A ramp peak stands when its yaw error is below",
        "rad/s",
    ),
    f(
        "maneuver.stability_search",
        "Stability search: held-steering tests where the ramp overshoots",
        "",
    ),
    f(
        "maneuver.hold.move_s",
        "Steering moves to the held δ over",
        "s",
    ),
    f("maneuver.hold.block_s", "Block of the block means", "s"),
    f(
        "maneuver.hold.ay_tol_mps2",
        "Steady: a_y·cosβ changes below",
        "m/s²",
    ),
    f(
        "maneuver.hold.beta_tol_rad",
        "Steady: β changes below",
        "rad",
    ),
    f(
        "maneuver.hold.leave_beta_rad",
        "Leaving: β moved more than",
        "rad",
    ),
    f(
        "maneuver.hold.leave_ay_share",
        "Leaving: a_y·cosβ fell below its peak by",
        "–",
    ),
    f("maneuver.hold.max_s", "Longest hold (then undecided)", "s"),
    f(
        "maneuver.hold.ay_rel_tol",
        "Search stops: best steady hold within this share of the fold",
        "–",
    ),
    f(
        "maneuver.hold.delta_rel_tol",
        "Search stops: bracket of δ narrower than this share",
        "–",
    ),
    f("maneuver.hold.max_holds", "Most holds per run", ""),
    f(
        "maneuver.hold.fold_max_share",
        "Fold taken when at most this share above the best steady hold",
        "–",
    ),
    f(
        "maneuver.hold.fit_rel_tol",
        "Search stops: two fold fits agree within",
        "–",
    ),
];

/// The words of setting `key`, if it is one.
pub fn field(key: &str) -> Option<&'static Field> {
    FIELDS.iter().find(|f| f.key == key)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maneuver::{Procedure, Scoring, SettleSignal};
    use crate::model::FrictionAxles;
    use crate::setup::Setup;

    /// The setup's keys below the editor's groups, nested tables joined by dots; ranges are
    /// one setting.
    fn keys(prefix: &str, value: &serde_json::Value, out: &mut Vec<String>) {
        match value {
            serde_json::Value::Object(m) if !m.contains_key("count") => {
                for (k, v) in m {
                    keys(&format!("{prefix}.{k}"), v, out);
                }
            }
            _ => out.push(prefix.to_string()),
        }
    }

    /// Every setting of every model's setup (both procedures) has its words, and every word
    /// names a setting: a new setting without a label fails here, not on the page.
    #[test]
    fn the_table_names_every_setting_and_only_those() {
        let mut all = std::collections::BTreeSet::new();
        for entry in crate::registry::MODELS {
            for procedure in [Procedure::Gggv, Procedure::Reference] {
                let setup = Setup::defaults(entry, procedure);
                let json = serde_json::to_value(&setup).unwrap();
                for g in GROUPS.iter().filter(|g| !g.key.contains('.')) {
                    if let Some(v) = json.get(g.key) {
                        let mut k = Vec::new();
                        keys(g.key, v, &mut k);
                        all.extend(k);
                    }
                }
            }
        }
        let named: std::collections::BTreeSet<String> =
            FIELDS.iter().map(|f| f.key.to_string()).collect();
        assert_eq!(named.len(), FIELDS.len(), "a key named twice");
        let missing: Vec<_> = all.difference(&named).collect();
        let extra: Vec<_> = named.difference(&all).collect();
        assert!(missing.is_empty(), "settings without words: {missing:?}");
        assert!(extra.is_empty(), "words of no setting: {extra:?}");
        for fl in FIELDS {
            let group = fl.key.rsplit_once('.').unwrap().0;
            assert!(
                GROUPS.iter().any(|g| g.key == group),
                "{} is in no group",
                fl.key
            );
            assert!(!fl.label.is_empty());
        }
    }

    /// A choice offers exactly the values its enum reads, in the enum's order.
    #[test]
    fn choices_are_the_enums_values() {
        fn values(key: &str) -> Vec<&'static str> {
            field(key)
                .unwrap()
                .options
                .iter()
                .map(|c| c.value)
                .collect()
        }
        fn serde_names<T: serde::de::DeserializeOwned + serde::Serialize>(
            all: &[T],
            key: &str,
        ) -> Vec<String> {
            for v in values(key) {
                serde_json::from_value::<T>(serde_json::json!(v))
                    .unwrap_or_else(|e| panic!("{key}: {v}: {e}"));
            }
            all.iter()
                .map(|x| {
                    serde_json::to_value(x)
                        .unwrap()
                        .as_str()
                        .unwrap()
                        .to_string()
                })
                .collect()
        }
        assert_eq!(values("grid.mu_axles"), FrictionAxles::NAMES);
        assert_eq!(values("maneuver.procedure"), Procedure::NAMES);
        assert_eq!(
            values("maneuver.settle_signal"),
            serde_names(
                <SettleSignal as strum::VariantArray>::VARIANTS,
                "maneuver.settle_signal"
            )
        );
        assert_eq!(
            values("maneuver.scoring"),
            serde_names(
                <Scoring as strum::VariantArray>::VARIANTS,
                "maneuver.scoring"
            )
        );
        let choices = FIELDS.iter().filter(|f| !f.options.is_empty()).count();
        assert_eq!(choices, 4, "a new choice needs its check here");
    }
}
