//! The columns of gggv's two record kinds, one table each: a run of a sweep ([`RunColumn`])
//! and a sample of a run's time series ([`SampleColumn`]). A column is written once, as its
//! row of the table (`spec`: names, unit, long name, getter), and every reader goes through
//! the table:
//!
//! - runs: `gggv.csv` ([`to_csv`](super::to_csv)), the page's fixed-stride run record (every
//!   column as a number, [`RunColumn::numbers`]), Python's arrays (`SweepResult.columns()`)
//!   and their xarray units and long names (the extension's `run_columns()`);
//! - samples: `timeseries.csv` and `holds.csv` ([`timeseries_csv`](super::timeseries_csv),
//!   [`holds_csv`](super::holds_csv)), the page's time-series columns (every column as a
//!   number) and Python's series (`gggv.run`, the extension's `sample_columns()`).
//!
//! A new column is a variant and its row; its `csv` and `python` names say whether
//! `gggv.csv` and Python carry a run column. Units are written as xarray's `units` attribute
//! takes them (`m/s^2`; empty for a name or a flag).

use std::fmt::Write as _;

use strum::{EnumCount, VariantArray};

use crate::maneuver::{RunResult, Sample, StopDetail};
use crate::model::WHEELS;

/// How a column reads its value from a record of type `T`, by the kind of value.
pub enum Get<T> {
    /// A number, `None` where the record has none (an empty CSV field, NaN as a number).
    Number(fn(&T) -> Option<f64>),
    /// A whole number: a count, or a bit mask.
    Whole(fn(&T) -> u64),
    /// Yes or no.
    Flag(fn(&T) -> bool),
    /// A variant of one of the core's enums: its code (its position in the enum, what the
    /// value is as a number) and its name (what it is as text).
    Code(fn(&T) -> (u8, &'static str)),
}

impl<T> Get<T> {
    /// The value in `x` as one number: NaN for none, a variant's code, 1 or 0 for a flag.
    pub fn number(&self, x: &T) -> f64 {
        match self {
            Get::Number(get) => get(x).unwrap_or(f64::NAN),
            Get::Whole(get) => get(x) as f64,
            Get::Flag(get) => f64::from(u8::from(get(x))),
            Get::Code(get) => f64::from(get(x).0),
        }
    }

    /// Appends the value in `x` as a CSV field: a number in Rust's shortest round-trip form
    /// (it reads back to the same f64), none as an empty field, a variant by its name.
    pub fn write_text(&self, x: &T, out: &mut String) {
        match self {
            Get::Number(get) => {
                if let Some(v) = get(x) {
                    let _ = write!(out, "{v}");
                }
            }
            Get::Whole(get) => {
                let _ = write!(out, "{}", get(x));
            }
            Get::Flag(get) => out.push_str(if get(x) { "true" } else { "false" }),
            Get::Code(get) => out.push_str(get(x).1),
        }
    }
}

/// One row of the run columns' table ([`RunColumn::spec`]).
pub struct RunSpec {
    /// The value's name in a run's JSON (a field of `RunResult` or of its `target`;
    /// `stop_t_s` and `stop_wheels` are `stop.t_s` and `stop.wheels`), which is its name in
    /// the page's run record too.
    pub name: &'static str,
    /// Its header in `gggv.csv`; `None`: not in `gggv.csv`.
    pub csv: Option<&'static str>,
    /// Its name in Python (a `gggv.Result` array, a key of `SweepResult.columns()`);
    /// `None`: not in Python.
    pub python: Option<&'static str>,
    /// Its unit (xarray's `units`; empty for a name or a flag).
    pub unit: &'static str,
    /// What it is, in words (xarray's `long_name`).
    pub long_name: &'static str,
    /// Whether it is a grid axis: a value of the run's target.
    pub axis: bool,
    /// Its value in a run.
    pub get: Get<RunResult>,
}

/// The columns of a run, in column order: `gggv.csv`'s (of the columns it has), the page's
/// record's and Python's. Each one's row of the table is [`RunColumn::spec`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, VariantArray, EnumCount)]
pub enum RunColumn {
    /// g̃ of the target [m/s²].
    GzMps2,
    /// μ of the target.
    Mu,
    /// v of the target [m/s].
    VMps,
    /// a_x of the target [m/s²].
    AxMps2,
    /// a_y,corr at the limit [m/s²] (`gggv.csv`'s `ay_max_mps2`).
    AyCorrMps2,
    /// Body-frame a_y at the limit [m/s²].
    AyBodyMps2,
    /// a_y cosβ at the limit [m/s²].
    AyVfMps2,
    /// β at the limit [rad].
    BetaRad,
    /// κ [m/s²/rad].
    KappaMps2PerRad,
    /// The ramp's steering rate δ̇ [rad/s].
    DeltaRateRadps,
    /// How the run ended ([`crate::maneuver::Status`]).
    Status,
    /// Why it stopped ([`crate::maneuver::StopReason`]).
    StopReason,
    /// When the stop reason was first seen [s] (`stop.t_s`).
    StopTS,
    /// The wheels of the stop (`stop.wheels`) as a bit mask ([`wheel_mask`]).
    StopWheels,
    /// Model steps.
    Steps,
    /// Simulated time [s].
    SimulatedS,
    /// Whether the run is a probe of the adaptive refinement.
    Adaptive,
}

impl RunColumn {
    /// Every column, in column order.
    pub const ALL: &'static [RunColumn] = <Self as VariantArray>::VARIANTS;

    /// The column's row of the table.
    pub fn spec(self) -> RunSpec {
        match self {
            RunColumn::GzMps2 => RunSpec {
                name: "gz_mps2",
                csv: Some("gz_mps2"),
                python: Some("gz"),
                unit: "m/s^2",
                long_name: "total vertical acceleration g~ (9.81 = flat road)",
                axis: true,
                get: Get::Number(|r| Some(r.target.gz_mps2)),
            },
            RunColumn::Mu => RunSpec {
                name: "mu",
                csv: Some("mu"),
                python: Some("mu"),
                unit: "1",
                long_name: "friction scale (1 = the model as parametrised)",
                axis: true,
                get: Get::Number(|r| Some(r.target.mu)),
            },
            RunColumn::VMps => RunSpec {
                name: "v_mps",
                csv: Some("v_mps"),
                python: Some("v"),
                unit: "m/s",
                long_name: "speed",
                axis: true,
                get: Get::Number(|r| Some(r.target.v_mps)),
            },
            RunColumn::AxMps2 => RunSpec {
                name: "ax_mps2",
                csv: Some("ax_mps2"),
                python: Some("ax"),
                unit: "m/s^2",
                long_name: "longitudinal acceleration a_x",
                axis: true,
                get: Get::Number(|r| Some(r.target.ax_mps2)),
            },
            RunColumn::AyCorrMps2 => RunSpec {
                name: "ay_corr_mps2",
                csv: Some("ay_max_mps2"),
                python: Some("ay_max"),
                unit: "m/s^2",
                long_name: "largest open-loop-stable lateral acceleration a_y,corr = a_y cos(beta) - a_x sin(beta)",
                axis: false,
                get: Get::Number(|r| r.ay_corr_mps2),
            },
            RunColumn::AyBodyMps2 => RunSpec {
                name: "ay_body_mps2",
                csv: Some("ay_body_mps2"),
                python: Some("ay_body"),
                unit: "m/s^2",
                long_name: "body-frame lateral acceleration at the limit",
                axis: false,
                get: Get::Number(|r| r.ay_body_mps2),
            },
            RunColumn::AyVfMps2 => RunSpec {
                name: "ay_vf_mps2",
                csv: None,
                python: Some("ay_vf"),
                unit: "m/s^2",
                long_name: "lateral acceleration a_y cos(beta) at the limit (what the reference reports)",
                axis: false,
                get: Get::Number(|r| r.ay_vf_mps2),
            },
            RunColumn::BetaRad => RunSpec {
                name: "beta_rad",
                csv: Some("beta_rad"),
                python: Some("beta"),
                unit: "rad",
                long_name: "side-slip angle at the limit",
                axis: false,
                get: Get::Number(|r| r.beta_rad),
            },
            RunColumn::KappaMps2PerRad => RunSpec {
                name: "kappa_mps2_per_rad",
                csv: Some("kappa_mps2_per_rad"),
                python: Some("kappa"),
                unit: "m/s^2/rad",
                long_name: "lateral-acceleration gain d a_y / d delta",
                axis: false,
                get: Get::Number(|r| r.kappa_mps2_per_rad),
            },
            RunColumn::DeltaRateRadps => RunSpec {
                name: "delta_rate_radps",
                csv: None,
                python: Some("delta_rate"),
                unit: "rad/s",
                long_name: "steering rate of the ramp (a_y rate / kappa)",
                axis: false,
                get: Get::Number(|r| r.delta_rate_radps),
            },
            RunColumn::Status => RunSpec {
                name: "status",
                csv: Some("status"),
                python: Some("status"),
                unit: "",
                long_name: "how the run ended: understeer, oversteer, infeasible or failed",
                axis: false,
                get: Get::Code(|r| (r.status as u8, r.status.as_str())),
            },
            RunColumn::StopReason => RunSpec {
                name: "stop_reason",
                csv: None,
                python: Some("stop_reason"),
                unit: "",
                long_name: "why the run stopped",
                axis: false,
                get: Get::Code(|r| (r.stop_reason as u8, r.stop_reason.as_str())),
            },
            RunColumn::StopTS => RunSpec {
                name: "stop_t_s",
                csv: None,
                python: None,
                unit: "s",
                long_name: "when the reason of an infeasible or failed run was first seen",
                axis: false,
                get: Get::Number(|r| r.stop.as_ref().map(|d| d.t_s)),
            },
            RunColumn::StopWheels => RunSpec {
                name: "stop_wheels",
                csv: None,
                python: None,
                unit: "",
                long_name: "the wheels that locked or spun: bit i for FL, FR, RL, RR",
                axis: false,
                get: Get::Whole(|r| r.stop.as_ref().map_or(0, |d| wheel_mask(d).into())),
            },
            RunColumn::Steps => RunSpec {
                name: "steps",
                csv: Some("steps"),
                python: Some("steps"),
                unit: "1",
                long_name: "model steps of the run (held-steering tests included)",
                axis: false,
                get: Get::Whole(|r| r.steps),
            },
            RunColumn::SimulatedS => RunSpec {
                name: "simulated_s",
                csv: Some("simulated_s"),
                python: Some("simulated_s"),
                unit: "s",
                long_name: "simulated time of the run",
                axis: false,
                get: Get::Number(|r| Some(r.simulated_s)),
            },
            RunColumn::Adaptive => RunSpec {
                name: "adaptive",
                csv: None,
                python: Some("adaptive"),
                unit: "",
                long_name: "probe of the adaptive a_x refinement (False: a coarse grid point)",
                axis: false,
                get: Get::Flag(|r| r.adaptive),
            },
        }
    }

    /// Every column of `r` as a number ([`Get::number`]), in column order: the page's record
    /// of a run (read back by [`RunColumn::in_record`]).
    pub fn numbers(r: &RunResult) -> impl Iterator<Item = f64> + '_ {
        Self::ALL.iter().map(move |c| c.spec().get.number(r))
    }

    /// The column's value in `record`, a run's [`RunColumn::numbers`].
    pub fn in_record(self, record: &[f64]) -> f64 {
        record[self as usize]
    }
}

/// The wheels of `d` as a bit mask: bit i for `WHEELS[i]` (FL, FR, RL, RR).
pub fn wheel_mask(d: &StopDetail) -> u8 {
    WHEELS
        .iter()
        .enumerate()
        .filter(|(_, w)| d.wheels.iter().any(|n| n == *w))
        .fold(0, |m, (i, _)| m | 1 << i)
}

/// The wheels of a bit mask of [`wheel_mask`], by name, in `WHEELS` order.
pub fn wheels_of_mask(mask: u32) -> Vec<String> {
    WHEELS
        .iter()
        .enumerate()
        .filter(|(i, _)| mask & (1 << i) != 0)
        .map(|(_, w)| w.to_string())
        .collect()
}

/// One row of the sample columns' table ([`SampleColumn::spec`]).
pub struct SampleSpec {
    /// The value's name: its `Sample` JSON name, its header in `timeseries.csv`, its key in
    /// Python's series and its name among the page's columns.
    pub name: &'static str,
    /// Its unit (as in [`RunSpec::unit`]).
    pub unit: &'static str,
    /// What it is, in words.
    pub long_name: &'static str,
    /// Its value in a sample.
    pub get: Get<Sample>,
}

/// The columns of a time-series sample, in column order (`timeseries.csv`'s, before the
/// model's signals). Each one's row of the table is [`SampleColumn::spec`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, VariantArray, EnumCount)]
pub enum SampleColumn {
    /// Time [s].
    TS,
    /// Phase of the manoeuvre ([`crate::maneuver::Phase`]).
    Phase,
    /// Steering request δ [rad].
    DeltaRad,
    /// Speed [m/s].
    VMps,
    /// Body a_x [m/s²].
    AxMps2,
    /// Body a_y [m/s²].
    AyMps2,
    /// Yaw rate ψ̇ [rad/s].
    YawRateRadps,
    /// Side-slip angle β [rad].
    BetaRad,
    /// PID torque [N·m].
    TorqueNm,
    /// External force along x [N].
    ExtForceXN,
    /// External force along z [N].
    ExtForceZN,
    /// Yaw error e [rad/s].
    YawErrRadps,
    /// Yaw-error rate ė [rad/s²].
    YawErrRateRadps2,
}

impl SampleColumn {
    /// Every column, in column order.
    pub const ALL: &'static [SampleColumn] = <Self as VariantArray>::VARIANTS;

    /// The column's row of the table.
    pub fn spec(self) -> SampleSpec {
        match self {
            SampleColumn::TS => SampleSpec {
                name: "t_s",
                unit: "s",
                long_name: "time",
                get: Get::Number(|s| Some(s.t_s)),
            },
            SampleColumn::Phase => SampleSpec {
                name: "phase",
                unit: "",
                long_name: "phase of the manoeuvre the sample belongs to",
                get: Get::Code(|s| (s.phase as u8, s.phase.as_str())),
            },
            SampleColumn::DeltaRad => SampleSpec {
                name: "delta_rad",
                unit: "rad",
                long_name: "steering request delta sent after this sample",
                get: Get::Number(|s| Some(s.delta_rad)),
            },
            SampleColumn::VMps => SampleSpec {
                name: "v_mps",
                unit: "m/s",
                long_name: "speed sqrt(v_x^2 + v_y^2)",
                get: Get::Number(|s| Some(s.v_mps)),
            },
            SampleColumn::AxMps2 => SampleSpec {
                name: "ax_mps2",
                unit: "m/s^2",
                long_name: "body-frame longitudinal acceleration a_x",
                get: Get::Number(|s| Some(s.ax_mps2)),
            },
            SampleColumn::AyMps2 => SampleSpec {
                name: "ay_mps2",
                unit: "m/s^2",
                long_name: "body-frame lateral acceleration a_y",
                get: Get::Number(|s| Some(s.ay_mps2)),
            },
            SampleColumn::YawRateRadps => SampleSpec {
                name: "yaw_rate_radps",
                unit: "rad/s",
                long_name: "yaw rate",
                get: Get::Number(|s| Some(s.yaw_rate_radps)),
            },
            SampleColumn::BetaRad => SampleSpec {
                name: "beta_rad",
                unit: "rad",
                long_name: "side-slip angle beta",
                get: Get::Number(|s| Some(s.beta_rad)),
            },
            SampleColumn::TorqueNm => SampleSpec {
                name: "torque_nm",
                unit: "N m",
                long_name: "total PID torque sent after this sample",
                get: Get::Number(|s| Some(s.torque_nm)),
            },
            SampleColumn::ExtForceXN => SampleSpec {
                name: "ext_force_x_n",
                unit: "N",
                long_name: "external force along x",
                get: Get::Number(|s| Some(s.ext_force_x_n)),
            },
            SampleColumn::ExtForceZN => SampleSpec {
                name: "ext_force_z_n",
                unit: "N",
                long_name: "external force along z",
                get: Get::Number(|s| Some(s.ext_force_z_n)),
            },
            SampleColumn::YawErrRadps => SampleSpec {
                name: "yaw_err_radps",
                unit: "rad/s",
                long_name: "yaw error e = |mean yaw rate - mean steady-state yaw rate|",
                get: Get::Number(|s| Some(s.yaw_err_radps)),
            },
            SampleColumn::YawErrRateRadps2 => SampleSpec {
                name: "yaw_err_rate_radps2",
                unit: "rad/s^2",
                long_name: "yaw-error rate de/dt",
                get: Get::Number(|s| Some(s.yaw_err_rate_radps2)),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    /// No two columns share a name, in any of the places that name them.
    #[test]
    fn every_name_is_one_columns() {
        fn unique<'a>(names: impl Iterator<Item = &'a str>) -> usize {
            let names: Vec<&str> = names.collect();
            let set: BTreeSet<&str> = names.iter().copied().collect();
            assert_eq!(set.len(), names.len(), "{names:?}");
            names.len()
        }
        let runs = || RunColumn::ALL.iter().map(|c| c.spec());
        assert_eq!(unique(runs().map(|s| s.name)), RunColumn::COUNT);
        assert_eq!(unique(runs().filter_map(|s| s.csv)), 11);
        assert_eq!(unique(runs().filter_map(|s| s.python)), 15);
        let axes: Vec<_> = runs().filter(|s| s.axis).map(|s| s.name).collect();
        assert_eq!(axes, ["gz_mps2", "mu", "v_mps", "ax_mps2"]);
        let samples = SampleColumn::ALL.iter().map(|c| c.spec().name);
        assert_eq!(unique(samples), SampleColumn::COUNT);
    }

    /// The sample columns are every field of a `Sample`, each under its JSON name.
    #[test]
    fn the_sample_columns_are_the_samples_fields() {
        let sample = Sample {
            t_s: 1.0,
            phase: crate::maneuver::Phase::Ramp,
            delta_rad: 2.0,
            v_mps: 3.0,
            ax_mps2: 4.0,
            ay_mps2: 5.0,
            yaw_rate_radps: 6.0,
            beta_rad: 7.0,
            torque_nm: 8.0,
            ext_force_x_n: 9.0,
            ext_force_z_n: 10.0,
            yaw_err_radps: 11.0,
            yaw_err_rate_radps2: 12.0,
        };
        let json = serde_json::to_value(sample).unwrap();
        let fields: BTreeSet<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        let names: BTreeSet<&str> = SampleColumn::ALL.iter().map(|c| c.spec().name).collect();
        assert_eq!(names, fields);
        for c in SampleColumn::ALL {
            let spec = c.spec();
            let mut text = String::new();
            spec.get.write_text(&sample, &mut text);
            let number = spec.get.number(&sample);
            match &json[spec.name] {
                serde_json::Value::String(s) => {
                    assert_eq!(&text, s);
                    assert_eq!(number, f64::from(sample.phase as u8));
                }
                v => {
                    assert_eq!(v.as_f64(), Some(number), "{}", spec.name);
                    assert_eq!(text, number.to_string());
                }
            }
        }
    }

    /// A stop's wheels go through the mask and back.
    #[test]
    fn wheel_masks_read_back() {
        for mask in 0..16u8 {
            let d = StopDetail {
                t_s: 0.0,
                wheels: wheels_of_mask(mask.into()),
            };
            assert_eq!(wheel_mask(&d), mask);
        }
        assert_eq!(wheels_of_mask(0b1001), ["FL", "RR"]);
    }
}
