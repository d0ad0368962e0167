//! The page's sentences about runs and setups, written from the core's numbers and names: a
//! run of the sweep on hover, the single-run inspector's title, its held-steering tests, and
//! the comparison's differences in words. The page formats no value itself.
//!
//! `gggv run` (the CLI's `print_run`) prints the same quantities line by line with the same
//! precisions; these one-line forms belong in the core (`maneuver/words.rs`) once the CLI
//! prints them too.

use gggv::maneuver::{LimitMethod, RunResult, Target};
use gggv::setup::{fields, Difference};
use serde_json::Value;
use wasm_bindgen::prelude::*;

use crate::records::{sentence_of, status_of, Field};

/// Whether a text names the μ of a run: in a sweep of several μ (`grid_mus`), or of one μ
/// other than 1. The one rule of the hover, the inspector's title, the κ and 3-D charts' μ
/// and the download names.
#[wasm_bindgen(js_name = showsMu)]
pub fn shows_mu(grid_mus: &[f64], mu: f64) -> bool {
    grid_mus.len() > 1 || mu != 1.0
}

/// A number as Rust (and the CLI) writes it: the shortest text that reads back as the same
/// number, never "-0".
pub fn number(x: f64) -> String {
    format!("{}", x + 0.0)
}

/// A number with `digits` decimals (never "-0.000").
pub fn fixed(x: f64, digits: usize) -> String {
    format!("{:.*}", digits, x + 0.0)
}

/// "v = 30 m/s, g̃ = 9.81 m/s², μ = 0.8, a_x = `ax` m/s²" (μ only where [`shows_mu`]).
fn point(t: &Target, grid_mus: &[f64], ax: &str) -> String {
    let mu = if shows_mu(grid_mus, t.mu) {
        format!(", μ = {}", number(t.mu))
    } else {
        String::new()
    };
    format!(
        "v = {} m/s, g̃ = {} m/s²{mu}, a_x = {ax} m/s²",
        number(t.v_mps),
        number(t.gz_mps2)
    )
}

/// ", a_y,max = 19.8997 m/s², κ = 151.37 m/s²/rad" for the values a run has.
fn limit_values(ay_corr: Option<f64>, kappa: Option<f64>) -> String {
    let mut s = String::new();
    if let Some(ay) = ay_corr.filter(|x| x.is_finite()) {
        s += &format!(", a_y,max = {} m/s²", fixed(ay, 4));
    }
    if let Some(k) = kappa.filter(|x| x.is_finite()) {
        s += &format!(", κ = {} m/s²/rad", fixed(k, 2));
    }
    s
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
    let mut s = point(&target, grid_mus, &fixed(target.ax_mps2, 3));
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
    Ok(result_title(&r, grid_mus))
}

fn result_title(r: &RunResult, grid_mus: &[f64]) -> String {
    format!(
        "{} → {}{}",
        point(&r.target, grid_mus, &number(r.target.ax_mps2)),
        r.status.as_str(),
        limit_values(r.ay_corr_mps2, r.kappa_mps2_per_rad)
    )
}

/// What the stability search of a run result (JSON) found against the ramp alone: "the ramp
/// alone gave a_y,corr = 7.5512 m/s² at δ = 0.017000 rad; the held-steering tests give 7.0712
/// m/s² at δ = 0.016760 rad (the fitted fold)"; `null` for a run without a search.
#[wasm_bindgen(js_name = holdSummary)]
pub fn hold_summary(result_json: &str) -> Result<Option<String>, JsError> {
    let r = parse_result(result_json)?;
    let Some(l) = r
        .limit
        .as_ref()
        .filter(|l| l.method == LimitMethod::StabilitySearch)
    else {
        return Ok(None);
    };
    let found = match r.ay_corr_mps2 {
        Some(ay) => format!("{} m/s² at δ = {} rad", fixed(ay, 4), fixed(l.delta_rad, 6)),
        None => "no steady state".to_string(),
    };
    Ok(Some(format!(
        "the ramp alone gave a_y,corr = {} m/s² at δ = {} rad; the held-steering tests give {found}{}",
        fixed(l.ramp_ay_corr_mps2, 4),
        fixed(l.ramp_delta_rad, 6),
        if l.fold.is_some() {
            " (the fitted fold)"
        } else {
            ""
        }
    )))
}

/// The columns of [`hold_rows`].
pub const HOLD_COLUMNS: [&str; 6] = [
    "#",
    "held δ [rad]",
    "verdict",
    "a_y,corr [m/s²]",
    "β [rad]",
    "held [s]",
];

/// The held-steering tests of a run result (JSON) as a table, `{columns, rows}` as JSON, each
/// row's cells as text with the precisions `gggv run` prints them with; no rows for a run
/// without a search.
#[wasm_bindgen(js_name = holdRows)]
pub fn hold_rows(result_json: &str) -> Result<String, JsError> {
    let r = parse_result(result_json)?;
    let holds = r.limit.as_ref().map_or(&[][..], |l| &l.holds[..]);
    let rows: Vec<[String; 6]> = holds
        .iter()
        .enumerate()
        .map(|(k, h)| {
            [
                (k + 1).to_string(),
                fixed(h.delta_rad, 7),
                verdict_name(h.verdict),
                fixed(h.ay_corr_mps2, 4),
                fixed(h.beta_rad, 5),
                fixed(h.held_s, 1),
            ]
        })
        .collect();
    Ok(serde_json::json!({ "columns": HOLD_COLUMNS, "rows": rows }).to_string())
}

/// serde's name of a verdict (steady, leaving, undecided).
fn verdict_name(v: gggv::maneuver::Verdict) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|j| j.as_str().map(String::from))
        .expect("a verdict serialises as its name")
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
        let title = result_title(&r, &[1.0]);
        assert!(
            title.starts_with(
                "v = 30 m/s, g̃ = 9.81 m/s², a_x = 0 m/s² → understeer, a_y,max = 19.8997 m/s²"
            ),
            "{title}"
        );
        // μ is named in a sweep of several μ, or of one μ other than 1.
        assert!(result_title(&r, &[0.8, 1.0]).contains(", μ = 1, a_x"));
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
        assert!(result_title(&r, &[1.0]).ends_with("a_x = -25 m/s² → infeasible"));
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

    #[test]
    fn numbers_never_read_minus_zero() {
        assert_eq!(number(-0.0), "0");
        assert_eq!(fixed(-0.0, 3), "0.000");
        assert_eq!(number(9.81), "9.81");
    }
}
