//! Plain numbers the worker posts to the page: one fixed-stride record per run ([`Field`]:
//! its layout, given to the page by `recordLayout()`), the status, stop-reason and phase codes
//! (their names by `statusNames()`, `stopReasonNames()` and `phaseNames()`, from the core's
//! enums), why a record's run stopped in the core's words (`stopSentence`), and the columns
//! of a single run's time series and of its held-steering tests.

use gggv::export::columns::{wheels_of_mask, RunColumn};
use gggv::maneuver::{Phase, RunResult, Status, StopDetail, StopReason, TimeSeries, Verdict};
use serde::Serialize;
use strum::{EnumCount, VariantArray, VariantNames};
use wasm_bindgen::prelude::*;

/// A field of a run's record: the page's record of a run holds every column of the core's
/// run table ([`RunColumn`], in its order, each as a number: missing values NaN, a status or
/// stop reason its code, a flag 1 or 0, `stop_wheels` the bit mask of
/// [`gggv::export::columns::wheel_mask`]). Rust
/// reads it as `Field::X.in_record(record)`, the page through `recordLayout()` (each field's
/// name is its `RunResult`/`Target` JSON name, `stop_t_s` and `stop_wheels` are `stop.t_s`
/// and `stop.wheels`; its offset its position in the table).
pub use gggv::export::RunColumn as Field;

/// Values per run.
pub const RECORD_STRIDE: usize = Field::COUNT;

/// The status of a record's status code, its position in [`Status`] and `statusNames()`
/// (`None` for NaN, an unfinished run).
pub fn status_of(code: f64) -> Option<Status> {
    let i = code as usize;
    (code.is_finite() && code >= 0.0 && i as f64 == code)
        .then(|| <Status as VariantArray>::VARIANTS.get(i).copied())
        .flatten()
}

/// Why a record's run stopped, in the core's sentence ([`gggv::maneuver::stop_sentence`]):
/// from its `stop_reason` code, `stop_t_s` (NaN: no stop detail) and `stop_wheels` mask, so
/// the g-g slice's hover says what the single-run inspector and `gggv run` say.
#[wasm_bindgen(js_name = stopSentence)]
pub fn stop_sentence(reason: f64, t_s: f64, wheels: f64) -> Result<String, JsError> {
    sentence_of(reason, t_s, wheels)
        .ok_or_else(|| JsError::new(&format!("{reason} is no stop-reason code")))
}

/// [`stop_sentence`] (`None` for a code that is no stop reason).
pub fn sentence_of(reason: f64, t_s: f64, wheels: f64) -> Option<String> {
    let i = reason as usize;
    let reason = (reason.is_finite() && reason >= 0.0 && i as f64 == reason)
        .then(|| <StopReason as VariantArray>::VARIANTS.get(i).copied())
        .flatten()?;
    let mask = if wheels.is_finite() { wheels as u32 } else { 0 };
    let detail = t_s.is_finite().then(|| StopDetail {
        t_s,
        wheels: wheels_of_mask(mask),
    });
    Some(gggv::maneuver::stop_sentence(reason, detail.as_ref()))
}

/// Appends the record of `r`.
pub fn push(out: &mut Vec<f64>, r: &RunResult) {
    out.extend(RunColumn::numbers(r));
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
    let fields: Vec<&'static str> = Field::ALL.iter().map(|f| f.spec().name).collect();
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

/// Each phase explained for teaching (the core's [`Phase::explanation`]): `{name: [title,
/// text], …}` as JSON, by the names of [`phase_names`].
#[wasm_bindgen(js_name = phaseWords)]
pub fn phase_words() -> String {
    let words: serde_json::Map<String, serde_json::Value> = <Phase as VariantArray>::VARIANTS
        .iter()
        .map(|p| {
            let (title, text) = p.explanation();
            (p.as_str().to_string(), serde_json::json!([title, text]))
        })
        .collect();
    serde_json::Value::Object(words).to_string()
}

/// The stop-reason names (a run result's `stop_reason` is one of them).
#[wasm_bindgen(js_name = stopReasonNames)]
pub fn stop_reason_names() -> Vec<String> {
    names(<StopReason as VariantNames>::VARIANTS)
}

fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// One run's time series, column by column, and its held-steering tests, for the inspector.
#[wasm_bindgen]
pub struct SingleRun {
    result: String,
    stop_sentence: String,
    columns: Vec<Vec<f64>>,
    phase: Vec<u8>,
    holds: Vec<f64>,
}

/// The verdict code of a hold in [`SingleRun::holds`]: its index in `verdictNames()`.
pub fn verdict_code(v: Verdict) -> u8 {
    match v {
        Verdict::Steady => 0,
        Verdict::Leaving => 1,
        Verdict::Undecided => 2,
    }
}

/// The verdicts by verdict code (serde's names: steady, leaving, undecided).
pub const VERDICTS: [Verdict; 3] = [Verdict::Steady, Verdict::Leaving, Verdict::Undecided];

/// The verdict names by verdict code (a hold's `verdict` in the run's JSON is one of them).
#[wasm_bindgen(js_name = verdictNames)]
pub fn verdict_names() -> Vec<String> {
    VERDICTS
        .iter()
        .map(|v| {
            serde_json::to_value(v)
                .ok()
                .and_then(|j| j.as_str().map(String::from))
                .expect("a verdict serialises as its name")
        })
        .collect()
}

/// Values before each hold's samples in [`SingleRun::holds`]: n, δ, verdict code.
pub const HOLD_HEADER: usize = 3;

/// The held-steering tests of `r` with their series (`ts.holds`, in the same order), flat:
/// for each hold `n`, its held δ [rad], its verdict code, then its `n` sample times [s]
/// (from 0 at the hold's start), then its `n` values of a_y·cosβ [m/s²].
pub fn holds_flat(r: &RunResult, ts: &TimeSeries) -> Vec<f64> {
    let tests = r.limit.as_ref().map_or(&[][..], |l| &l.holds[..]);
    let mut out = Vec::new();
    for (test, series) in tests.iter().zip(&ts.holds) {
        let s = &series.samples;
        let t0 = s.first().map_or(0.0, |s| s.t_s);
        out.extend([
            s.len() as f64,
            test.delta_rad,
            f64::from(verdict_code(test.verdict)),
        ]);
        out.extend(s.iter().map(|s| s.t_s - t0));
        out.extend(s.iter().map(|s| s.ay_mps2 * s.beta_rad.cos()));
    }
    out
}

/// A column of a [`SingleRun`]: the page's time series holds every column of the core's
/// sample table ([`SampleColumn`], in its order, each as a number: the phase its code), named
/// by its `Sample` JSON name (`columnNames()`).
pub use gggv::export::SampleColumn as Column;

/// Collects the columns of `ts`.
pub fn series(r: &RunResult, ts: &TimeSeries) -> SingleRun {
    let columns = Column::ALL
        .iter()
        .map(|c| {
            let get = c.spec().get;
            ts.samples.iter().map(|s| get.number(s)).collect()
        })
        .collect();
    SingleRun {
        result: serde_json::to_string(r).expect("serialises"),
        stop_sentence: r.stop_sentence(),
        columns,
        phase: ts.samples.iter().map(|s| phase_code(s.phase)).collect(),
        holds: holds_flat(r, ts),
    }
}

#[wasm_bindgen]
impl SingleRun {
    /// The run's result as JSON (status, stop reason, limit values, κ, …).
    #[wasm_bindgen(getter)]
    pub fn result(&self) -> String {
        self.result.clone()
    }

    /// Why the run stopped, in the core's sentence ([`RunResult::stop_sentence`]).
    #[wasm_bindgen(getter, js_name = stopSentence)]
    pub fn stop_sentence(&self) -> String {
        self.stop_sentence.clone()
    }

    /// The held-steering tests with their series, flat (what `drawHolds` takes; see
    /// [`holds_flat`]); empty for a run without a stability search.
    pub fn holds(&self) -> Vec<f64> {
        self.holds.clone()
    }

    /// Column names, in the order of [`SingleRun::column`].
    #[wasm_bindgen(js_name = columnNames)]
    pub fn column_names() -> Vec<String> {
        Column::ALL
            .iter()
            .map(|c| c.spec().name.to_string())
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
    use gggv::export::columns::wheel_mask;
    use gggv::model::{FrictionAxles, WHEELS};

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
        assert_eq!(phase_names().last().map(String::as_str), Some("hold"));
        assert!(stop_reason_names().contains(&"no_steady_state".to_string()));
        assert_eq!(FrictionAxles::NAMES, ["both", "front", "rear"]);
        for (i, &s) in <Status as VariantArray>::VARIANTS.iter().enumerate() {
            assert_eq!(f64::from(s as u8), i as f64);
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
            // `stop_t_s` and `stop_wheels` are `stop.t_s` and `stop.wheels`.
            let value = match name.strip_prefix("stop_") {
                Some(key @ ("t_s" | "wheels")) => json["stop"].get(key),
                _ => json.get(name).or(json["target"].get(name)),
            };
            let (null, none) = (serde_json::Value::Null, serde_json::json!([]));
            let value = value.or(match name {
                // A run without a stop detail.
                "stop_t_s" => Some(&null),
                "stop_wheels" => Some(&none),
                _ => None,
            });
            let value = value.unwrap_or_else(|| panic!("{name} is no field of a run's JSON"));
            let names = if name == "status" {
                status_names()
            } else {
                stop_reason_names()
            };
            let expected = match value {
                serde_json::Value::String(s) => names.iter().position(|n| n == s).unwrap() as f64,
                serde_json::Value::Bool(b) => f64::from(u8::from(*b)),
                serde_json::Value::Array(wheels) => wheels
                    .iter()
                    .map(|w| 1 << WHEELS.iter().position(|n| w == n).unwrap())
                    .sum::<u32>()
                    .into(),
                v => v.as_f64().unwrap_or(f64::NAN),
            };
            assert_eq!(record[i].to_bits(), expected.to_bits(), "{name}");
        }
        assert_eq!(Field::Mu.in_record(&record), 0.8);
        assert_eq!(Field::Status.in_record(&record), 0.0, "understeer");
    }

    /// The time-series columns are named by the `Sample` JSON fields they hold (the phase as
    /// its code, its index in `phaseNames()`).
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
                let v = match &json[name.as_str()] {
                    serde_json::Value::String(p) => {
                        phase_names().iter().position(|n| n == p).map(|i| i as f64)
                    }
                    v => v.as_f64(),
                };
                assert_eq!(v, Some(column[k]), "{name} of sample {k}");
            }
        }
    }

    /// The page's texts are the core's: every phase explained by [`phase_words`] (under the
    /// names of [`phase_names`]), no stop reason or phase text of its own, and the page reads
    /// no record by a number.
    #[test]
    fn the_pages_texts_are_the_cores_and_keyed_by_the_rust_names() {
        let charts = include_str!("../../charts.js");
        assert!(!charts.contains("STOP_REASONS"));
        assert!(!charts.contains("PHASES") && !charts.contains("HOLD_NOTE"));
        let words: serde_json::Value = serde_json::from_str(&phase_words()).unwrap();
        let mut keys: Vec<String> = words.as_object().unwrap().keys().cloned().collect();
        keys.sort();
        let mut names = phase_names();
        names.sort();
        assert_eq!(keys, names);
        assert_eq!(words["step_test"][0], "Gain test");
        assert!(words["hold"][1].as_str().unwrap().contains("fold"));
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

    /// Every record field the page reads by name (`F.name`, `core.F.name`,
    /// `layout.offsets.name` in any of www/*.js) is one `recordLayout()` names.
    #[test]
    fn the_page_reads_fields_of_the_layout() {
        let layout: serde_json::Value = serde_json::from_str(&record_layout()).unwrap();
        let www = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut read = Vec::new();
        for entry in std::fs::read_dir(&www).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "js") {
                continue;
            }
            let js = std::fs::read_to_string(&path).unwrap();
            for prefix in ["F.", "offsets."] {
                for (at, _) in js.match_indices(prefix) {
                    if js[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_') {
                        continue; // The end of a longer name.
                    }
                    let rest = &js[at + prefix.len()..];
                    let end = rest
                        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                        .unwrap_or(rest.len());
                    let name = &rest[..end];
                    let file = path.file_name().unwrap().to_string_lossy();
                    assert!(
                        layout["offsets"].get(name).is_some(),
                        "{file} reads {prefix}{name}, which no record has"
                    );
                    read.push(name.to_string());
                }
            }
        }
        assert!(read.iter().any(|n| n == "status"), "{read:?}");
    }

    /// Runs one point of MF52 (with its time series).
    fn mf52(v: f64, ax: f64) -> (RunResult, TimeSeries) {
        let json = format!(
            r#"{{"model": "ocd-mf52", "grid": {{"gz": "9.81", "v": "{v}", "ax": "{ax}"}}}}"#
        );
        let setup = gggv::setup::Setup::from_text(&json, "test", None, None).unwrap();
        let prepared = gggv::sweep::Prepared::new(&setup).unwrap();
        let mut ts = TimeSeries::default();
        let r = prepared.run_one(0, Some(&mut ts), None);
        (r, ts)
    }

    /// The sentence the hover builds from a record is the core's for the run: reason, time
    /// and wheels go through the record intact (MF52 at a_x = −25 locks its wheels).
    #[test]
    fn a_records_stop_sentence_is_the_runs() {
        let (r, _) = mf52(30.0, -25.0);
        assert_eq!(r.stop_reason, StopReason::BrakeLimit);
        let d = r.stop.as_ref().expect("a brake-limit run says when");
        assert!(!d.wheels.is_empty());
        let mut record = Vec::new();
        push(&mut record, &r);
        let sentence = sentence_of(
            Field::StopReason.in_record(&record),
            Field::StopTS.in_record(&record),
            Field::StopWheels.in_record(&record),
        );
        assert_eq!(sentence.as_deref(), Some(r.stop_sentence().as_str()));
        assert!(r.stop_sentence().starts_with("beyond the braking limit"));
        // Every wheel set, with and without a time, and a run without a stop detail.
        for mask in 0..16u8 {
            let detail = StopDetail {
                t_s: 1.25,
                wheels: WHEELS
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| mask & (1 << i) != 0)
                    .map(|(_, w)| w.to_string())
                    .collect(),
            };
            assert_eq!(wheel_mask(&detail), mask);
            for reason in <StopReason as VariantArray>::VARIANTS {
                let code = f64::from(*reason as u8);
                assert_eq!(
                    sentence_of(code, 1.25, f64::from(mask)).unwrap(),
                    gggv::maneuver::stop_sentence(*reason, Some(&detail))
                );
                assert_eq!(
                    sentence_of(code, f64::NAN, 0.0).unwrap(),
                    gggv::maneuver::stop_sentence(*reason, None)
                );
            }
        }
        assert_eq!(sentence_of(f64::NAN, 0.0, 0.0), None);
        assert_eq!(sentence_of(99.0, 0.0, 0.0), None);
    }

    /// The holds of an oversteer run reach the page in order, each with its δ, verdict and
    /// series from t = 0, a_y·cosβ of its samples (MF52 at v = 30, a_x = −9).
    #[test]
    fn the_holds_reach_the_page_with_their_series() {
        let (r, ts) = mf52(30.0, -9.0);
        let tests = &r.limit.as_ref().expect("a limit").holds;
        assert!(tests.len() >= 3, "{} holds", tests.len());
        assert_eq!(ts.holds.len(), tests.len());
        let flat = series(&r, &ts).holds();
        let mut at = 0;
        for (test, series) in tests.iter().zip(&ts.holds) {
            let n = flat[at] as usize;
            assert_eq!(n, series.samples.len());
            assert!(n > 10);
            assert_eq!(flat[at + 1], test.delta_rad);
            let verdict = VERDICTS[flat[at + 2] as usize];
            assert_eq!(verdict, test.verdict);
            let t = &flat[at + HOLD_HEADER..at + HOLD_HEADER + n];
            let ay = &flat[at + HOLD_HEADER + n..at + HOLD_HEADER + 2 * n];
            assert_eq!(t[0], 0.0);
            assert!(t.windows(2).all(|w| w[1] > w[0]));
            assert!(
                (t[n - 1] - test.held_s).abs() < 0.05,
                "{} vs {}",
                t[n - 1],
                test.held_s
            );
            let last = series.samples[n - 1];
            assert_eq!(ay[n - 1], last.ay_mps2 * last.beta_rad.cos());
            assert!((ay[n - 1] - test.ay_vf_mps2).abs() < 0.05 * test.ay_vf_mps2.abs().max(1.0));
            at += HOLD_HEADER + 2 * n;
        }
        assert_eq!(at, flat.len());
        assert_eq!(verdict_names(), ["steady", "leaving", "undecided"]);
        // A run without a search has none.
        let (r, ts) = mf52(30.0, -25.0);
        assert!(series(&r, &ts).holds().is_empty());
    }
}
