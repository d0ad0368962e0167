//! Plain numbers the worker posts to the page: one fixed-stride record per run ([`Field`]:
//! its layout, given to the page by `recordLayout()`), the status and phase codes (their
//! names by `statusNames()` and `phaseNames()`, from the core's enums), and the columns of a
//! single run's time series.

use gggv::maneuver::{Phase, RunResult, Sample, Status, StopReason, TimeSeries};
use serde::Serialize;
use strum::{EnumCount, VariantArray, VariantNames};
use wasm_bindgen::prelude::*;

/// The values of a run's record, in record order: the one place the page's record layout is
/// written. Rust reads it as `record[Field::X as usize]`, the page through `recordLayout()`
/// (each field's name is its `RunResult`/`Target` JSON name, its offset its position here).
#[derive(Clone, Copy, Debug, PartialEq, Eq, strum::IntoStaticStr, VariantArray, EnumCount)]
#[strum(serialize_all = "snake_case")]
pub enum Field {
    /// g̃ [m/s²].
    GzMps2,
    /// v [m/s].
    VMps,
    /// a_x [m/s²].
    AxMps2,
    /// The status code: the index of the status in `statusNames()` ([`Status`] order).
    Status,
    /// a_y,corr at the limit [m/s²] (NaN when none).
    AyCorrMps2,
    /// a_y in the body frame at the limit [m/s²] (NaN when none).
    AyBodyMps2,
    /// β at the limit [rad] (NaN when none).
    BetaRad,
    /// κ [m/s²/rad] (NaN when not measured).
    KappaMps2PerRad,
    /// Steps simulated.
    Steps,
    /// Time simulated [s].
    SimulatedS,
    /// μ.
    Mu,
}

/// Values per run.
pub const RECORD_STRIDE: usize = Field::COUNT;

impl Field {
    /// The field's value in the record of `r` (missing values as NaN).
    pub fn of(self, r: &RunResult) -> f64 {
        let t = &r.target;
        let nan = f64::NAN;
        match self {
            Field::GzMps2 => t.gz_mps2,
            Field::VMps => t.v_mps,
            Field::AxMps2 => t.ax_mps2,
            Field::Status => status_code(r.status),
            Field::AyCorrMps2 => r.ay_corr_mps2.unwrap_or(nan),
            Field::AyBodyMps2 => r.ay_body_mps2.unwrap_or(nan),
            Field::BetaRad => r.beta_rad.unwrap_or(nan),
            Field::KappaMps2PerRad => r.kappa_mps2_per_rad.unwrap_or(nan),
            Field::Steps => r.steps as f64,
            Field::SimulatedS => r.simulated_s,
            Field::Mu => t.mu,
        }
    }

    /// The field's value in `record` (one run's `RECORD_STRIDE` numbers).
    pub fn in_record(self, record: &[f64]) -> f64 {
        record[self as usize]
    }
}

/// The status code of a record: the status's position in [`Status`] (and `statusNames()`).
pub fn status_code(s: Status) -> f64 {
    f64::from(s as u8)
}

/// The status of a status code (`None` for NaN, an unfinished run).
pub fn status_of(code: f64) -> Option<Status> {
    let i = code as usize;
    (code.is_finite() && code >= 0.0 && i as f64 == code)
        .then(|| <Status as VariantArray>::VARIANTS.get(i).copied())
        .flatten()
}

/// Appends the record of `r`.
pub fn push(out: &mut Vec<f64>, r: &RunResult) {
    out.extend(Field::VARIANTS.iter().map(|f| f.of(r)));
}

/// The phase code of [`SingleRun::phase`]: the phase's position in [`Phase`] (and
/// `phaseNames()`).
pub fn phase_code(p: Phase) -> u8 {
    p as u8
}

/// What `recordLayout()` gives the page.
#[derive(Serialize)]
struct Layout {
    /// Values per run.
    stride: usize,
    /// Field names in record order.
    fields: Vec<&'static str>,
    /// Each field's offset by name.
    offsets: std::collections::BTreeMap<&'static str, usize>,
}

/// The record layout as JSON: `{stride, fields: [name, …], offsets: {name: offset}}`, the
/// names being the fields' `RunResult`/`Target` JSON names (`gz_mps2`, `status`, `mu`, …).
#[wasm_bindgen(js_name = recordLayout)]
pub fn record_layout() -> String {
    let fields: Vec<&'static str> = Field::VARIANTS.iter().map(|&f| f.into()).collect();
    let layout = Layout {
        stride: RECORD_STRIDE,
        offsets: fields.iter().enumerate().map(|(i, &n)| (n, i)).collect(),
        fields,
    };
    serde_json::to_string(&layout).expect("serialises")
}

/// The status names by status code (a record's `status` value indexes this list).
#[wasm_bindgen(js_name = statusNames)]
pub fn status_names() -> Vec<String> {
    names(<Status as VariantNames>::VARIANTS)
}

/// The phase names by phase code ([`SingleRun::phase`] indexes this list).
#[wasm_bindgen(js_name = phaseNames)]
pub fn phase_names() -> Vec<String> {
    names(<Phase as VariantNames>::VARIANTS)
}

/// The stop-reason names (a run result's `stop_reason` is one of them).
#[wasm_bindgen(js_name = stopReasonNames)]
pub fn stop_reason_names() -> Vec<String> {
    names(<StopReason as VariantNames>::VARIANTS)
}

fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// One run's time series, column by column, for the inspector.
#[wasm_bindgen]
pub struct SingleRun {
    result: String,
    columns: Vec<Vec<f64>>,
    phase: Vec<u8>,
}

/// The columns of a [`SingleRun`], in column order: each named by its `Sample` JSON name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, strum::IntoStaticStr, VariantArray, EnumCount)]
#[strum(serialize_all = "snake_case")]
pub enum Column {
    /// Time [s].
    #[strum(serialize = "t_s")]
    TS,
    /// Steering request δ [rad].
    DeltaRad,
    /// Body a_y [m/s²].
    AyMps2,
    /// Yaw error e [rad/s].
    YawErrRadps,
    /// Speed [m/s].
    VMps,
    /// PID torque [N·m].
    TorqueNm,
    /// External force along x [N].
    #[strum(serialize = "ext_force_x_n")]
    ExtForceXN,
    /// Body a_x [m/s²].
    AxMps2,
    /// Yaw-error rate ė [rad/s²].
    YawErrRateRadps2,
}

impl Column {
    /// The column's value in sample `s`.
    pub fn of(self, s: &Sample) -> f64 {
        match self {
            Column::TS => s.t_s,
            Column::DeltaRad => s.delta_rad,
            Column::AyMps2 => s.ay_mps2,
            Column::YawErrRadps => s.yaw_err_radps,
            Column::VMps => s.v_mps,
            Column::TorqueNm => s.torque_nm,
            Column::ExtForceXN => s.ext_force_x_n,
            Column::AxMps2 => s.ax_mps2,
            Column::YawErrRateRadps2 => s.yaw_err_rate_radps2,
        }
    }
}

/// Collects the columns of `ts`.
pub fn series(r: &RunResult, ts: &TimeSeries) -> SingleRun {
    let columns = Column::VARIANTS
        .iter()
        .map(|c| ts.samples.iter().map(|s| c.of(s)).collect())
        .collect();
    SingleRun {
        result: serde_json::to_string(r).expect("serialises"),
        columns,
        phase: ts.samples.iter().map(|s| phase_code(s.phase)).collect(),
    }
}

#[wasm_bindgen]
impl SingleRun {
    /// The run's result as JSON (status, stop reason, limit values, κ, …).
    #[wasm_bindgen(getter)]
    pub fn result(&self) -> String {
        self.result.clone()
    }

    /// Column names, in the order of [`SingleRun::column`].
    #[wasm_bindgen(js_name = columnNames)]
    pub fn column_names() -> Vec<String> {
        Column::VARIANTS
            .iter()
            .map(|&c| <&str>::from(c).to_string())
            .collect()
    }

    /// Column `i` (see `columnNames`).
    pub fn column(&self, i: usize) -> Vec<f64> {
        self.columns.get(i).cloned().unwrap_or_default()
    }

    /// Every column, one after the other (what `drawTimeSeries` takes).
    pub fn flat(&self) -> Vec<f64> {
        self.columns.concat()
    }

    /// Phase code of each sample: its index in `phaseNames()`.
    #[wasm_bindgen(getter)]
    pub fn phase(&self) -> Vec<u8> {
        self.phase.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gggv::model::FrictionAxles;

    /// serde's JSON spelling of a unit variant.
    fn serde_name<T: Serialize>(v: &T) -> String {
        serde_json::to_value(v)
            .unwrap()
            .as_str()
            .unwrap()
            .to_string()
    }

    /// The names the page and the CSV get (strum's table) are serde's, variant by variant,
    /// in code order: the JSON bytes and the page's labels read one spelling.
    #[test]
    fn every_name_table_is_serdes() {
        fn check<T: Serialize + VariantArray + VariantNames + Copy + Into<&'static str>>() {
            let by_serde: Vec<String> = <T as VariantArray>::VARIANTS
                .iter()
                .map(serde_name)
                .collect();
            let by_strum: Vec<&str> = <T as VariantArray>::VARIANTS
                .iter()
                .map(|&v| v.into())
                .collect();
            assert_eq!(by_serde, by_strum);
            assert_eq!(by_serde, <T as VariantNames>::VARIANTS);
        }
        check::<Status>();
        check::<Phase>();
        check::<StopReason>();
        check::<FrictionAxles>();
        assert_eq!(
            status_names(),
            ["understeer", "oversteer", "infeasible", "failed"]
        );
        assert_eq!(phase_names()[6], "hold");
        assert!(stop_reason_names().contains(&"no_steady_state".to_string()));
        assert_eq!(FrictionAxles::NAMES, ["both", "front", "rear"]);
        for (i, &s) in <Status as VariantArray>::VARIANTS.iter().enumerate() {
            assert_eq!(status_code(s), i as f64);
            assert_eq!(status_of(i as f64), Some(s));
        }
        assert_eq!(status_of(f64::NAN), None);
        assert_eq!(status_of(4.0), None);
        for (i, &p) in <Phase as VariantArray>::VARIANTS.iter().enumerate() {
            assert_eq!(usize::from(phase_code(p)), i);
        }
    }

    /// A record holds the run's JSON values at the offsets `recordLayout()` names, under
    /// their JSON names.
    #[test]
    fn the_layout_names_the_run_results_json_fields() {
        let setup = gggv::setup::Setup::from_text(
            r#"{"grid": {"gz": "9.81", "mu": "0.8", "v": "40", "ax": "0"}}"#,
            "test",
            None,
            None,
        )
        .unwrap();
        let prepared = gggv::sweep::Prepared::new(&setup).unwrap();
        let r = prepared.run_one(0, None, None);
        let mut record = Vec::new();
        push(&mut record, &r);
        let layout: serde_json::Value = serde_json::from_str(&record_layout()).unwrap();
        assert_eq!(layout["stride"], RECORD_STRIDE);
        assert_eq!(record.len(), RECORD_STRIDE);
        let json = serde_json::to_value(&r).unwrap();
        let fields = layout["fields"].as_array().unwrap();
        assert_eq!(fields.len(), RECORD_STRIDE);
        for (i, name) in fields.iter().enumerate() {
            let name = name.as_str().unwrap();
            assert_eq!(layout["offsets"][name], i, "{name}");
            let value = json.get(name).or(json["target"].get(name));
            let value = value.unwrap_or_else(|| panic!("{name} is no field of a run's JSON"));
            let expected = match value {
                serde_json::Value::String(s) => {
                    status_names().iter().position(|n| n == s).unwrap() as f64
                }
                v => v.as_f64().unwrap_or(f64::NAN),
            };
            assert_eq!(record[i].to_bits(), expected.to_bits(), "{name}");
        }
        assert_eq!(Field::Mu.in_record(&record), 0.8);
        assert_eq!(Field::Status.in_record(&record), 0.0, "understeer");
    }

    /// The time-series columns are named by the `Sample` JSON fields they hold.
    #[test]
    fn the_columns_name_the_samples_json_fields() {
        let setup = gggv::setup::Setup::from_text(
            r#"{"grid": {"gz": "9.81", "v": "40", "ax": "0"}}"#,
            "test",
            None,
            None,
        )
        .unwrap();
        let prepared = gggv::sweep::Prepared::new(&setup).unwrap();
        let mut ts = TimeSeries::default();
        let r = prepared.run_one(0, Some(&mut ts), None);
        let run = series(&r, &ts);
        let names = SingleRun::column_names();
        assert_eq!(names.len(), Column::COUNT);
        let n = ts.samples.len();
        assert!(n > 10);
        for (i, name) in names.iter().enumerate() {
            let column = run.column(i);
            assert_eq!(column.len(), n, "{name}");
            for (k, s) in ts.samples.iter().enumerate().step_by(n / 7) {
                let json = serde_json::to_value(s).unwrap();
                let v = json[name.as_str()].as_f64();
                assert_eq!(v, Some(column[k]), "{name} of sample {k}");
            }
        }
    }

    /// The keys of a `{ key: …, }` object literal `name` in a JS file (one key a line).
    fn js_keys(js: &str, name: &str) -> Vec<String> {
        let start = js
            .find(&format!("export const {name} = {{"))
            .unwrap_or_else(|| panic!("no {name} in charts.js"));
        let body = &js[start..];
        let body = &body[..body.find("\n};").unwrap()];
        body.lines()
            .skip(1)
            .filter_map(|l| l.strip_prefix("  ")?.split_once(':'))
            .map(|(k, _)| k.trim().to_string())
            .collect()
    }

    /// The page's texts are keyed by the Rust names: a stop reason each, a phase each (the
    /// held-steering tests have their own note), and the page reads no record by a number.
    #[test]
    fn the_pages_texts_are_keyed_by_the_rust_names() {
        let charts = include_str!("../../charts.js");
        assert_eq!(js_keys(charts, "STOP_REASONS"), stop_reason_names());
        let explained: Vec<String> = phase_names().into_iter().filter(|p| p != "hold").collect();
        assert_eq!(js_keys(charts, "PHASES"), explained);
        for js in [
            include_str!("../../main.js"),
            include_str!("../../sweep-worker.js"),
        ] {
            for d in 0..10 {
                assert!(
                    !js.contains(&format!("rec(i, {d}")),
                    "a record read by offset {d}"
                );
                assert!(
                    !js.contains(&format!("rec[{d}]")),
                    "a record read by offset {d}"
                );
            }
            assert!(!js.contains("recordStride"));
        }
    }
}
