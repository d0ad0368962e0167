//! The page's sentences about runs and setups, written from the core's numbers and names: a
//! run of the sweep on hover, the single-run inspector's title, its held-steering tests, and
//! the comparison's differences in words. The page formats no value itself.
//!
//! The sentences about a run are the core's (`gggv::maneuver::words`, which `gggv run`
//! prints too); this module reads the page's records and JSON into them.

use gggv::maneuver::words::{self, limit_values, target_words, HOLD_COLUMNS};
pub use gggv::maneuver::words::{fixed, number};
use gggv::maneuver::{RunResult, Target};
use gggv::setup::{fields, Difference};
use serde_json::Value;
use wasm_bindgen::prelude::*;

use crate::records::{sentence_of, status_of, Field};

/// Whether a text names the μ of a run ([`words::shows_mu`], the core's one rule).
#[wasm_bindgen(js_name = showsMu)]
pub fn shows_mu(grid_mus: &[f64], mu: f64) -> bool {
    words::shows_mu(grid_mus, mu)
}

/// The g-g and κ charts' hover text of a run from its record (`RECORD_STRIDE` numbers; see
/// `recordLayout()`): where it ran (a_x to 3 decimals, as adaptive probes lie between grid
/// values), how it ended, its limit values and steps, and for an infeasible or failed run
/// why it stopped in the core's sentence. `probe`: the run is an adaptive a_x probe.
#[wasm_bindgen(js_name = describeRecord)]
pub fn describe_record(record: &[f64], grid_mus: &[f64], probe: bool) -> Result<String, JsError> {
    let field = |f: Field| record.get(f as usize).copied().unwrap_or(f64::NAN);
    let status = status_of(field(Field::Status))
        .ok_or_else(|| JsError::new("the record is of an unfinished run"))?;
    let target = Target {
        gz_mps2: field(Field::GzMps2),
        mu: field(Field::Mu),
        v_mps: field(Field::VMps),
        ax_mps2: field(Field::AxMps2),
    };
    let mut s = target_words(&target, grid_mus, &fixed(target.ax_mps2, 3));
    if probe {
        s += " (adaptive probe)";
    }
    s += &format!(
        ": {}{}, {} steps",
        status.as_str(),
        limit_values(
            Some(field(Field::AyCorrMps2)),
            Some(field(Field::KappaMps2PerRad))
        ),
        field(Field::Steps) as u64
    );
    if !status.is_feasible() {
        let why = sentence_of(
            field(Field::StopReason),
            field(Field::StopTS),
            field(Field::StopWheels),
        )
        .ok_or_else(|| JsError::new("the record has no stop-reason code"))?;
        s += &format!(". Why: {why}.");
    }
    Ok(s)
}

fn parse_result(json: &str) -> Result<RunResult, JsError> {
    serde_json::from_str(json).map_err(|e| JsError::new(&format!("not a run result: {e}")))
}

/// The single-run inspector's title of a run result (JSON): "v = 30 m/s, g̃ = 9.81 m/s²,
/// a_x = 0 m/s² → understeer, a_y,max = 19.8997 m/s², κ = 151.37 m/s²/rad".
#[wasm_bindgen(js_name = describeResult)]
pub fn describe_result(result_json: &str, grid_mus: &[f64]) -> Result<String, JsError> {
    let r = parse_result(result_json)?;
    Ok(r.title(grid_mus))
}

/// What the stability search of a run result (JSON) found against the ramp alone: "the ramp
/// alone gave a_y,corr = 7.5512 m/s² at δ = 0.017000 rad; the held-steering tests give 7.0712
/// m/s² at δ = 0.016760 rad (the fitted fold)"; `null` for a run without a search.
#[wasm_bindgen(js_name = holdSummary)]
pub fn hold_summary(result_json: &str) -> Result<Option<String>, JsError> {
    Ok(parse_result(result_json)?.hold_summary())
}

/// The detached stable branch of a run result (JSON) in words
/// ([`gggv::maneuver::detached::words`]); `null` for a run without one.
#[wasm_bindgen(js_name = detachedWords)]
pub fn detached_words(result_json: &str) -> Result<Option<String>, JsError> {
    Ok(parse_result(result_json)?
        .limit
        .and_then(|l| l.detached)
        .map(|d| gggv::maneuver::detached::words(&d)))
}

/// The held-steering tests of a run result (JSON) as a table, `{columns, rows}` as JSON
/// ([`RunResult::hold_cells`]); no rows for a run without a search.
#[wasm_bindgen(js_name = holdRows)]
pub fn hold_rows(result_json: &str) -> Result<String, JsError> {
    let rows = parse_result(result_json)?.hold_cells();
    Ok(serde_json::json!({ "columns": HOLD_COLUMNS, "rows": rows }).to_string())
}

/// A setting's value in words: a range as `min:max:count` (what `--v` takes), one value as
/// itself, a list as `[a, b]`, nothing as "–".
pub fn value_text(v: &Value) -> String {
    let num = |v: &Value| match v {
        Value::Number(n) if n.is_f64() => n.as_f64().map_or_else(|| n.to_string(), number),
        other => other.to_string(),
    };
    match v {
        Value::Null => "–".to_string(),
        Value::String(s) => s.clone(),
        Value::Number(_) => num(v),
        Value::Array(items) => {
            let items: Vec<String> = items.iter().map(value_text).collect();
            format!("[{}]", items.join(", "))
        }
        Value::Object(m) if m.contains_key("count") => {
            let part = |k: &str| m.get(k).map_or_else(String::new, num);
            if m.get("count").and_then(Value::as_u64) == Some(1) {
                part("min")
            } else {
                format!("{}:{}:{}", part("min"), part("max"), part("count"))
            }
        }
        other => other.to_string(),
    }
}

/// "mass vehicle: 782 → 850 kg": a difference between setups A and B by the setting's label
/// and unit (the editor's, `fields`) or the OCD parameter's words (`ocd_words`, with its
/// wheel).
pub fn difference_text(d: &Difference) -> String {
    let (label, unit) = if d.key == "model" {
        ("model".to_string(), "")
    } else if let Some(f) = fields::field_info(&d.key) {
        (f.label.to_string(), f.unit)
    } else {
        let w = fields::ocd_words(&d.key);
        let label = match &w.wheel {
            Some(wheel) => format!("{} ({})", w.label, wheel.replace('_', " ")),
            None => w.label,
        };
        (label, w.unit)
    };
    let unit = match unit {
        "" | "–" => String::new(),
        u => format!(" {u}"),
    };
    format!("{label}: {} → {}{unit}", value_text(&d.a), value_text(&d.b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::records::push;
    use gggv::maneuver::Status;
    use serde_json::json;

    fn run(json: &str) -> RunResult {
        let setup = gggv::setup::Setup::from_text(json, "test", None, None).unwrap();
        gggv::sweep::Prepared::new(&setup)
            .unwrap()
            .run_one(0, None, None)
    }

    #[test]
    fn a_run_reads_the_same_from_its_record_and_its_result() {
        let r = run(r#"{"grid": {"gz": "9.81", "v": "30", "ax": "0"}}"#);
        let mut record = Vec::new();
        push(&mut record, &r);
        let hover = describe_record(&record, &[1.0], false).unwrap();
        assert!(
            hover.starts_with("v = 30 m/s, g̃ = 9.81 m/s², a_x = 0.000 m/s²: understeer, a_y,max = 19.8997 m/s², κ = "),
            "{hover}"
        );
        assert!(hover.ends_with(&format!(", {} steps", r.steps)), "{hover}");
        let title = r.title(&[1.0]);
        assert!(
            title.starts_with(
                "v = 30 m/s, g̃ = 9.81 m/s², a_x = 0 m/s² → understeer, a_y,max = 19.8997 m/s²"
            ),
            "{title}"
        );
        // μ is named in a sweep of several μ, or of one μ other than 1.
        assert!(r.title(&[0.8, 1.0]).contains(", μ = 1, a_x"));
        let probe = describe_record(&record, &[1.0], true).unwrap();
        assert!(probe.contains("a_x = 0.000 m/s² (adaptive probe): understeer"));
    }

    #[test]
    fn an_infeasible_record_says_why_in_the_cores_sentence() {
        let r = run(r#"{"model": "ocd-mf52", "grid": {"gz": "9.81", "v": "30", "ax": "-25"}}"#);
        assert_eq!(r.status, Status::Infeasible);
        let mut record = Vec::new();
        push(&mut record, &r);
        let hover = describe_record(&record, &[1.0], false).unwrap();
        assert!(
            hover.contains("a_x = -25.000 m/s²: infeasible, "),
            "{hover}"
        );
        assert!(
            hover.ends_with(&format!(". Why: {}.", r.stop_sentence())),
            "{hover}"
        );
        assert!(r.title(&[1.0]).ends_with("a_x = -25 m/s² → infeasible"));
        assert_eq!(
            hold_summary(&serde_json::to_string(&r).unwrap()).unwrap(),
            None
        );
    }

    #[test]
    fn differences_read_in_words() {
        let d = |key: &str, a: Value, b: Value| {
            difference_text(&Difference {
                key: key.into(),
                a,
                b,
            })
        };
        assert_eq!(
            d(
                "vehicle_dynamics_double_track.mass_vehicle_kg",
                json!(782.0),
                json!(850.0)
            ),
            "mass vehicle: 782 → 850 kg"
        );
        assert_eq!(
            d(
                "grid.v",
                json!({"min": 30.0, "max": 50.0, "count": 3}),
                json!({"min": 30.0, "max": 30.0, "count": 1})
            ),
            "Speed v: 30:50:3 → 30 m/s"
        );
        assert_eq!(
            d("model", json!("validation"), json!("ocd-mf52")),
            "model: validation → ocd-mf52"
        );
        assert_eq!(
            d(
                "grid.mu",
                json!(null),
                json!({"min": 0.8, "max": 0.8, "count": 1})
            ),
            "Friction scale μ (several are overlaid): – → 0.8"
        );
        let tire = d(
            "vehicle_dynamics_double_track.z.tire_model.front_left.PCX1",
            json!(1.5),
            json!(1.6),
        );
        assert_eq!(tire, "tire: PCX1 (front left): 1.5 → 1.6");
        assert_eq!(value_text(&json!([0.0, 0.5])), "[0, 0.5]");
    }
}
