//! Every constant of the QSS manoeuvre, named, documented and (de)serialisable.
//!
//! Two presets: [`ManeuverSettings::default`] (gggv's procedure) and
//! [`ManeuverSettings::reference`] (the constants of the paper's reference implementation,
//! `qss-procedure.md` §2–3). gggv differs from the reference only where the reference is not
//! accurate enough or wastes simulated time; each such field says so.

mod groups;
mod migrate;
mod table;

use serde::{Deserialize, Serialize};

use crate::error::{self, Error, Result};
pub use groups::{
    ExtForceSettings, GainTestSettings, IntegrationSettings, RampSettings, SearchSettings,
    SettleSettings, SpeedSettings, StopSettings,
};
pub use migrate::{grouped_key, migrate_keys};
use table::settings_group;
pub use table::{Field, Group};

/// Which preset the settings started from (informational; every field is explicit). Its
/// names are serde's and strum's from one rule ([`Procedure::NAMES`]).
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    Serialize,
    Deserialize,
    strum::IntoStaticStr,
    strum::VariantNames,
    strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum Procedure {
    /// gggv's defaults: tighter settle test, ramp continues from the step-test angle.
    #[default]
    Gggv,
    /// The paper's reference implementation's constants.
    Reference,
}

impl Procedure {
    /// The accepted names (`gggv`, `reference`).
    pub const NAMES: &'static [&'static str] = <Self as strum::VariantNames>::VARIANTS;

    /// The name of `self` (one of [`Procedure::NAMES`]).
    pub fn as_str(self) -> &'static str {
        self.into()
    }
}

impl std::str::FromStr for Procedure {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        <Self as strum::VariantArray>::VARIANTS
            .iter()
            .copied()
            .find(|p| p.as_str() == s)
            .ok_or_else(|| {
                Error::invalid(
                    "procedure",
                    s,
                    format!("allowed: {}", Procedure::NAMES.join(", ")),
                )
            })
    }
}

/// Which acceleration the settle test looks at.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
pub enum SettleSignal {
    /// The change of the speed over the moving-mean window, Δv / Δt (gggv): the car's true
    /// net acceleration, whatever the model reports.
    #[default]
    Speed,
    /// The moving mean of the a_x the model reports (the reference). The double-track model
    /// reports a_x from its 6th Runge-Kutta stage, which keeps a steady offset on a car at
    /// constant speed (3e-4 m/s² at 40 m/s, 3e-3 at 50 m/s braking, 4 ms), so a tight
    /// tolerance on it can never pass.
    ModelAx,
}

/// Constants of one QSS ramp-steer run, grouped by phase ([`ManeuverSettings::GROUPS`]).
/// Times are in seconds of simulated time and are converted to whole steps of `dt_s`
/// (rounded up). Files, links and `--set` from before the groups name the settings by their
/// flat keys (`maneuver.settle_max_s`); [`migrate_keys`] moves them to their groups.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct ManeuverSettings {
    /// The preset these settings started from.
    pub procedure: Procedure,
    /// Integration step t_s [s]. Default per model (4 ms for the validation model).
    pub dt_s: f64,
    /// The speed controller.
    #[serde(default)]
    pub speed: SpeedSettings,
    /// The external forces that emulate a_x and g̃.
    #[serde(default)]
    pub ext_force: ExtForceSettings,
    /// The settle test before the gain test and the ramp.
    #[serde(default)]
    pub settle: SettleSettings,
    /// The gain test (steering step).
    #[serde(default)]
    pub gain_test: GainTestSettings,
    /// The steering ramp and its scoring.
    #[serde(default)]
    pub ramp: RampSettings,
    /// When the ramp and the run end.
    #[serde(default)]
    pub stop: StopSettings,
    /// The stability search with held steering.
    #[serde(default)]
    pub search: SearchSettings,
    /// Substeps and the step-error check.
    #[serde(default)]
    pub integration: IntegrationSettings,
}

/// The words of the settings directly under `maneuver`.
const TOP: &[Field] = &[
    Field {
        name: "procedure",
        label: "Preset",
        unit: "",
        help: &[" The preset these settings started from."],
        options: &[
            ("gggv", "gggv (accurate, fast)"),
            ("reference", "reference (paper’s constants)"),
        ],
        old: "",
    },
    Field {
        name: "dt_s",
        label: "Integration step t_s",
        unit: "s",
        help: &[" Integration step t_s [s]. Default per model (4 ms for the validation model)."],
        options: &[],
        old: "",
    },
];

impl ManeuverSettings {
    /// Every setting's words by group, in the order of the fields (and of `gggv.json`).
    pub const GROUPS: &'static [Group] = &[
        Group {
            key: "",
            title: "Manoeuvre",
            fields: TOP,
        },
        Group {
            key: "speed",
            title: "Speed controller",
            fields: SpeedSettings::FIELDS,
        },
        Group {
            key: "ext_force",
            title: "External force",
            fields: ExtForceSettings::FIELDS,
        },
        Group {
            key: "settle",
            title: "Settle test",
            fields: SettleSettings::FIELDS,
        },
        Group {
            key: "gain_test",
            title: "Gain test",
            fields: GainTestSettings::FIELDS,
        },
        Group {
            key: "ramp",
            title: "Ramp",
            fields: RampSettings::FIELDS,
        },
        Group {
            key: "stop",
            title: "Stop criteria",
            fields: StopSettings::FIELDS,
        },
        Group {
            key: "search",
            title: "Stability search",
            fields: SearchSettings::FIELDS,
        },
        Group {
            key: "integration",
            title: "Integration",
            fields: IntegrationSettings::FIELDS,
        },
    ];
}

/// How the ramp's samples make the result.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
pub enum Scoring {
    /// gggv: the ramp stops when e > `stop.yaw_err_max_radps` or ė >
    /// `stop.yaw_err_rate_detect_radps2`, and the limit is the last sample with ė <
    /// `ramp.yaw_err_rate_stable_radps2` (oversteer); at an understeer
    /// peak the running maximum of a_y cosβ.
    #[default]
    LastStable,
    /// The reference (`qss-procedure.md` §3, step 5): the ramp stops on ė alone; the run is
    /// flagged oversteer if e > `stop.yaw_err_max_radps` at some ramp sample, and its limit
    /// is then the last sample at or before the first such one with ė <
    /// `ramp.yaw_err_rate_stable_radps2`; otherwise
    /// the limit is the running maximum of a_y cosβ over the ramp. κ is read as a_y cosβ / Δδ
    /// (not its change over the step), and a negative κ sets a negative ramp rate, as in the
    /// reference.
    Reference,
}

impl Default for ManeuverSettings {
    fn default() -> Self {
        let r = Self::reference();
        Self {
            procedure: Procedure::Gggv,
            speed: SpeedSettings {
                feedforward: true,
                anti_windup: true,
                brake_torque_per_wheel: false,
                ..r.speed
            },
            ext_force: ExtForceSettings {
                ramp_rate_mps3: 10.0,
                ..r.ext_force
            },
            settle: SettleSettings {
                v_tol_mps: 0.01,
                ax_tol_mps2: 1e-5,
                signal: SettleSignal::Speed,
                max_s: 10.0,
                ..r.settle
            },
            gain_test: GainTestSettings {
                rise_s: 1.0,
                read_s: 2.0,
                steady_ay_rate_mps3: 0.05,
                ..r.gain_test
            },
            ramp: RampSettings {
                from_step: true,
                scoring: Scoring::LastStable,
                ..r.ramp
            },
            stop: StopSettings {
                diverged_accel_mps2: 100.0,
                wheel_limits: true,
                ..r.stop
            },
            search: SearchSettings {
                enabled: true,
                ..r.search
            },
            integration: IntegrationSettings {
                substep_margin: 1.0,
                step_tol: 0.0125,
                lagged_wheel_speeds: false,
            },
            ..r
        }
    }
}

impl ManeuverSettings {
    /// The paper's reference implementation's constants.
    pub fn reference() -> Self {
        Self {
            procedure: Procedure::Reference,
            dt_s: 0.004,
            speed: SpeedSettings {
                wait_s: 0.1,
                kp_nm_per_mps: 1000.0,
                ki_nm_per_m: 800.0,
                kd_nm_per_mps2: 0.0,
                torque_min_nm: -15000.0,
                torque_max_nm: 10000.0,
                feedforward: false,
                anti_windup: false,
                brake_torque_per_wheel: true,
            },
            ext_force: ExtForceSettings {
                wait_s: 0.5,
                ramp_s: 8.0,
                ramp_rate_mps3: 0.0,
            },
            settle: SettleSettings {
                v_tol_mps: 0.05,
                signal: SettleSignal::ModelAx,
                ax_tol_mps2: 0.1,
                mean_window_s: 0.15,
                max_s: 0.0,
            },
            gain_test: GainTestSettings {
                v_tol_mps: 0.05,
                ax_tol_mps2: 0.1,
                delta_rad: 0.001,
                rise_s: 1.5,
                read_s: 3.0,
                steady_ay_rate_mps3: 0.0,
                steady_beta_rate_radps: 1e-3,
                hold_max_s: 3.0,
                return_s: 6.0,
                return_ay_mps2: 0.01,
            },
            ramp: RampSettings {
                target_ay_rate_mps3: 1.0,
                start_yaw_err_rate_radps2: 0.1,
                from_step: false,
                scoring: Scoring::Reference,
                yaw_err_rate_stable_radps2: 0.02,
            },
            stop: StopSettings {
                yaw_err_rate_detect_radps2: 0.1,
                yaw_err_max_radps: 0.1,
                no_increase_s: 2.0,
                delta_max_rad: 1.0,
                speed_loss_mps: 5.0,
                t_max_s: 300.0,
                diverged_accel_mps2: 0.0,
                wheel_limits: false,
            },
            // The held-steering tests' constants are gggv's in both presets (the reference
            // has no search; `enabled` turns it off there).
            search: SearchSettings {
                enabled: false,
                clean_peak_yaw_err_radps: 0.01,
                move_s: 0.5,
                block_s: 0.25,
                ay_tol_mps2: 0.002,
                beta_tol_rad: 2e-4,
                leave_beta_rad: 0.05,
                leave_ay_share: 0.25,
                max_s: 30.0,
                ay_rel_tol: 0.01,
                delta_rel_tol: 5e-4,
                max_holds: 16,
                fold_max_share: 0.08,
                fit_rel_tol: 0.003,
                verified_share: 0.005,
                detached_scan: false,
            },
            integration: IntegrationSettings {
                substep_margin: 0.0,
                step_tol: 0.0,
                lagged_wheel_speeds: true,
            },
        }
    }

    /// The preset of `procedure` with the step `dt_s`.
    pub fn preset(procedure: Procedure, dt_s: f64) -> Self {
        let base = match procedure {
            Procedure::Gggv => Self::default(),
            Procedure::Reference => Self::reference(),
        };
        Self { dt_s, ..base }
    }

    /// Checks every field; the error names it (`maneuver.<group>.<field>`).
    pub fn validate(&self) -> Result<()> {
        let p = |n: &str, v| error::positive(&format!("maneuver.{n}"), v);
        let nn = |n: &str, v| error::non_negative(&format!("maneuver.{n}"), v);
        let within = |n: &str, v, lo, hi| error::within(&format!("maneuver.{n}"), v, lo, hi);
        within("dt_s", self.dt_s, 1e-5, 0.05)?;
        let s = &self.speed;
        nn("speed.wait_s", s.wait_s)?;
        nn("speed.kp_nm_per_mps", s.kp_nm_per_mps)?;
        nn("speed.ki_nm_per_m", s.ki_nm_per_m)?;
        nn("speed.kd_nm_per_mps2", s.kd_nm_per_mps2)?;
        if !(s.torque_min_nm.is_finite() && s.torque_min_nm < 0.0) {
            return Err(Error::invalid(
                "maneuver.speed.torque_min_nm",
                s.torque_min_nm,
                "must be a finite number < 0",
            ));
        }
        p("speed.torque_max_nm", s.torque_max_nm)?;
        let f = &self.ext_force;
        nn("ext_force.wait_s", f.wait_s)?;
        nn("ext_force.ramp_s", f.ramp_s)?;
        nn("ext_force.ramp_rate_mps3", f.ramp_rate_mps3)?;
        let st = &self.settle;
        p("settle.v_tol_mps", st.v_tol_mps)?;
        p("settle.ax_tol_mps2", st.ax_tol_mps2)?;
        p("settle.mean_window_s", st.mean_window_s)?;
        nn("settle.max_s", st.max_s)?;
        let g = &self.gain_test;
        p("gain_test.v_tol_mps", g.v_tol_mps)?;
        p("gain_test.ax_tol_mps2", g.ax_tol_mps2)?;
        within("gain_test.delta_rad", g.delta_rad, 1e-7, 0.1)?;
        nn("gain_test.rise_s", g.rise_s)?;
        if !(g.read_s.is_finite() && g.read_s > g.rise_s) {
            return Err(Error::invalid(
                "maneuver.gain_test.read_s",
                g.read_s,
                format!(
                    "must be finite and > maneuver.gain_test.rise_s = {}",
                    g.rise_s
                ),
            ));
        }
        nn("gain_test.steady_ay_rate_mps3", g.steady_ay_rate_mps3)?;
        nn("gain_test.hold_max_s", g.hold_max_s)?;
        p("gain_test.steady_beta_rate_radps", g.steady_beta_rate_radps)?;
        nn("gain_test.return_s", g.return_s)?;
        p("gain_test.return_ay_mps2", g.return_ay_mps2)?;
        let r = &self.ramp;
        p("ramp.target_ay_rate_mps3", r.target_ay_rate_mps3)?;
        p(
            "ramp.start_yaw_err_rate_radps2",
            r.start_yaw_err_rate_radps2,
        )?;
        p(
            "ramp.yaw_err_rate_stable_radps2",
            r.yaw_err_rate_stable_radps2,
        )?;
        let e = &self.stop;
        p(
            "stop.yaw_err_rate_detect_radps2",
            e.yaw_err_rate_detect_radps2,
        )?;
        p("stop.yaw_err_max_radps", e.yaw_err_max_radps)?;
        p("stop.no_increase_s", e.no_increase_s)?;
        p("stop.delta_max_rad", e.delta_max_rad)?;
        p("stop.speed_loss_mps", e.speed_loss_mps)?;
        within("stop.t_max_s", e.t_max_s, 1.0, 3600.0)?;
        nn("stop.diverged_accel_mps2", e.diverged_accel_mps2)?;
        let i = &self.integration;
        within("integration.substep_margin", i.substep_margin, 0.0, 1.0)?;
        nn("integration.step_tol", i.step_tol)?;
        self.search.validate()
    }

    /// Steps over which the external forces of `target` ramp in.
    pub(crate) fn ext_force_ramp_steps(&self, ax_mps2: f64, gz_mps2: f64) -> u64 {
        let f = &self.ext_force;
        let full = self.steps(f.ramp_s);
        if f.ramp_rate_mps3 > 0.0 {
            let emulated = ax_mps2.abs().max((gz_mps2 - crate::model::G_MPS2).abs());
            self.steps(emulated / f.ramp_rate_mps3).min(full)
        } else {
            full
        }
    }

    /// A duration as a whole number of steps, rounded up (0.15 s at 4 ms is 38 samples, as
    /// in the reference); the small tolerance keeps exact multiples such as 0.1 / 0.004 at 25.
    pub(crate) fn steps(&self, seconds: f64) -> u64 {
        libm::ceil(seconds / self.dt_s - 1e-9) as u64
    }
}

impl SearchSettings {
    /// Checks every field; the error names it (`maneuver.search.<field>`).
    pub fn validate(&self) -> Result<()> {
        let p = |n: &str, v| error::positive(&format!("maneuver.search.{n}"), v);
        let within = |n: &str, v, lo, hi| error::within(&format!("maneuver.search.{n}"), v, lo, hi);
        error::non_negative(
            "maneuver.search.clean_peak_yaw_err_radps",
            self.clean_peak_yaw_err_radps,
        )?;
        error::non_negative("maneuver.search.move_s", self.move_s)?;
        p("block_s", self.block_s)?;
        p("ay_tol_mps2", self.ay_tol_mps2)?;
        p("beta_tol_rad", self.beta_tol_rad)?;
        p("leave_beta_rad", self.leave_beta_rad)?;
        p("leave_ay_share", self.leave_ay_share)?;
        p("max_s", self.max_s)?;
        p("ay_rel_tol", self.ay_rel_tol)?;
        p("delta_rel_tol", self.delta_rel_tol)?;
        within("verified_share", self.verified_share, 0.0, 0.1)?;
        within("fold_max_share", self.fold_max_share, 0.0, 0.1)?;
        if !(1..=64).contains(&self.max_holds) {
            return Err(Error::invalid(
                "maneuver.search.max_holds",
                self.max_holds,
                "must be an integer in 1..=64",
            ));
        }
        Ok(())
    }
}

settings_group! {
    /// How the PID's total torque reaches the wheels (the vehicle's side of the manoeuvre).
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct DriveSettings {
        /// Share of drive torque on the rear axle (`cDiff`; 1 = rear-wheel drive, 0 = front).
        #[field("Rear share of drive torque (cDiff)", "0–1")]
        pub rear_drive_share: f64,
        /// Share of brake torque on the front axle (brake balance, 0.6).
        #[field("Front share of brake torque (brake balance)", "0–1")]
        pub brake_front_share: f64,
    }
}

impl Default for DriveSettings {
    fn default() -> Self {
        Self {
            rear_drive_share: 1.0,
            brake_front_share: 0.6,
        }
    }
}

impl DriveSettings {
    /// Checks both shares are in [0, 1].
    pub fn validate(&self) -> Result<()> {
        error::within("drive.rear_drive_share", self.rear_drive_share, 0.0, 1.0)?;
        error::within("drive.brake_front_share", self.brake_front_share, 0.0, 1.0)
    }

    /// The total torque that makes a longitudinal wheel force `force_n` [N] with rolling
    /// radii (front, rear) under this split.
    #[inline]
    pub fn torque_for_force(&self, force_n: f64, radii_m: (f64, f64)) -> f64 {
        let front = if force_n >= 0.0 {
            1.0 - self.rear_drive_share
        } else {
            self.brake_front_share
        };
        force_n / (front / radii_m.0 + (1.0 - front) / radii_m.1)
    }

    /// Splits a total torque T [N·m] per wheel (FL, FR, RL, RR): T ≥ 0 to the driven axles,
    /// T < 0 by brake balance, half of each axle's share per wheel.
    #[inline]
    pub fn split(&self, total_nm: f64) -> [f64; 4] {
        let front = if total_nm >= 0.0 {
            1.0 - self.rear_drive_share
        } else {
            self.brake_front_share
        };
        let f = 0.5 * front * total_nm;
        let r = 0.5 * (1.0 - front) * total_nm;
        [f, f, r, r]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_split_sums_to_the_total() {
        let d = DriveSettings::default();
        assert_eq!(d.split(1000.0), [0.0, 0.0, 500.0, 500.0]);
        let b = d.split(-1000.0);
        assert_eq!(b, [-300.0, -300.0, -200.0, -200.0]);
        assert_eq!(b.iter().sum::<f64>(), -1000.0);
    }

    #[test]
    fn presets_validate_and_differ_where_documented() {
        ManeuverSettings::default().validate().unwrap();
        ManeuverSettings::reference().validate().unwrap();
        let r = ManeuverSettings::reference();
        assert_eq!(r.settle.ax_tol_mps2, 0.1);
        assert_eq!(r.steps(r.settle.mean_window_s), 38);
        assert_eq!(r.steps(r.ext_force.ramp_s), 2000);
    }

    /// Each group's table names every field serde writes, in the same order, and every
    /// group of `ManeuverSettings` has one.
    #[test]
    fn the_tables_cover_every_field_in_order() {
        // The keys of a struct's JSON in the order serde writes them.
        fn keys<T: Serialize>(t: &T) -> Vec<String> {
            let text = serde_json::to_string(t).unwrap();
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
            k.sort_by_key(|k| text.find(&format!("\"{k}\":")).unwrap());
            k
        }
        let d = ManeuverSettings::default();
        let top: Vec<&str> = ManeuverSettings::GROUPS
            .iter()
            .flat_map(|g| match g.key {
                "" => g.fields.iter().map(|f| f.name).collect::<Vec<_>>(),
                k => vec![k],
            })
            .collect();
        assert_eq!(keys(&d), top);
        let groups = [
            ("speed", keys(&d.speed)),
            ("ext_force", keys(&d.ext_force)),
            ("settle", keys(&d.settle)),
            ("gain_test", keys(&d.gain_test)),
            ("ramp", keys(&d.ramp)),
            ("stop", keys(&d.stop)),
            ("search", keys(&d.search)),
            ("integration", keys(&d.integration)),
        ];
        assert_eq!(groups.len() + 1, ManeuverSettings::GROUPS.len());
        for (key, written) in groups {
            let g = ManeuverSettings::GROUPS
                .iter()
                .find(|g| g.key == key)
                .unwrap();
            let names: Vec<&str> = g.fields.iter().map(|f| f.name).collect();
            assert_eq!(written, names, "{key}");
            for f in g.fields {
                assert!(
                    !f.label.is_empty() && !f.help_text().is_empty(),
                    "{}",
                    f.name
                );
            }
        }
        let names: Vec<&str> = DriveSettings::FIELDS.iter().map(|f| f.name).collect();
        assert_eq!(keys(&DriveSettings::default()), names);
    }

    /// Every flat key of before the groups names one grouped setting, and no two the same.
    #[test]
    fn every_old_key_moves_to_one_place() {
        let mut flat = serde_json::Map::new();
        let mut count = 0;
        for g in ManeuverSettings::GROUPS
            .iter()
            .filter(|g| !g.key.is_empty())
        {
            for f in g.fields.iter().filter(|f| !f.old.is_empty()) {
                count += 1;
                let new = grouped_key(&format!("maneuver.{}", f.old)).unwrap();
                assert_eq!(new, format!("maneuver.{}.{}", g.key, f.name));
                let slot = match f.old.split_once('.') {
                    Some((t, k)) => flat
                        .entry(t)
                        .or_insert_with(|| serde_json::json!({}))
                        .as_object_mut()
                        .unwrap()
                        .insert(k.to_string(), serde_json::json!(count)),
                    None => flat.insert(f.old.to_string(), serde_json::json!(count)),
                };
                assert!(slot.is_none(), "{} twice", f.old);
            }
        }
        // The 44 flat settings (all of before but `procedure`, `dt_s` and `hold`) and the 13
        // of the old `hold` table.
        assert_eq!(count, 44 + 13);
        migrate_keys(&mut flat).unwrap();
        assert!(flat
            .keys()
            .all(|k| ManeuverSettings::GROUPS.iter().any(|g| g.key == k)));
        let n: usize = flat.values().map(|t| t.as_object().unwrap().len()).sum();
        assert_eq!(n, count);
    }

    #[test]
    fn bad_settings_name_the_field() {
        let s = ManeuverSettings {
            dt_s: -0.004,
            ..ManeuverSettings::default()
        };
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("maneuver.dt_s") && e.contains("-0.004"), "{e}");
        let mut s = ManeuverSettings::default();
        s.stop.yaw_err_max_radps = 0.0;
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("maneuver.stop.yaw_err_max_radps"), "{e}");
    }

    /// Flat settings (a `gggv.json` of before the groups) read into their groups; one given
    /// both ways, or an unknown key of the old `hold` table, is refused by name.
    #[test]
    fn flat_settings_read_into_their_groups() {
        let mut v = serde_json::to_value(ManeuverSettings::default()).unwrap();
        let o = v.as_object_mut().unwrap();
        o.get_mut("stop")
            .unwrap()
            .as_object_mut()
            .unwrap()
            .remove("yaw_err_max_radps");
        o.insert("yaw_err_max".into(), serde_json::json!(0.125));
        o.insert("hold".into(), serde_json::json!({"max_holds": 9}));
        o.get_mut("search")
            .unwrap()
            .as_object_mut()
            .unwrap()
            .remove("max_holds");
        let s: ManeuverSettings = serde_json::from_value(v.clone()).unwrap();
        assert_eq!(s.stop.yaw_err_max_radps, 0.125);
        assert_eq!(s.search.max_holds, 9);
        let mut twice = v.clone();
        twice["stop"]["yaw_err_max_radps"] = serde_json::json!(0.1);
        let e = serde_json::from_value::<ManeuverSettings>(twice)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("maneuver.yaw_err_max and maneuver.stop.yaw_err_max_radps"),
            "{e}"
        );
        let mut unknown = v;
        unknown["hold"]["nope"] = serde_json::json!(1);
        let e = serde_json::from_value::<ManeuverSettings>(unknown)
            .unwrap_err()
            .to_string();
        assert!(e.contains("search") && e.contains("nope"), "{e}");
    }
}
