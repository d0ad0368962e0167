//! The editor's labels, units and options from the core's table (`gggv::setup::fields`), so
//! the page repeats none of them.

use gggv::setup::fields::{self, FieldInfo, GROUPS};
use wasm_bindgen::prelude::*;

/// `{"groups": [[table, title], …], "fields": {key: {label, unit, help, options: [[value,
/// text], …]}}}` as JSON: every setting of a setup but the OCD parameters (`help`: what the
/// setting does, its doc comment; "" where there is none).
#[wasm_bindgen(js_name = editorFields)]
pub fn editor_fields() -> String {
    let fields: serde_json::Map<String, serde_json::Value> = fields::FIELDS
        .iter()
        .map(|f: &FieldInfo| {
            (
                f.key.to_string(),
                serde_json::json!({
                    "label": f.label,
                    "unit": f.unit,
                    "help": f.help,
                    "options": f.options,
                }),
            )
        })
        .collect();
    serde_json::json!({ "groups": GROUPS, "fields": fields }).to_string()
}

/// How an OCD parameter reads: `{label, unit, wheel}` as JSON (see `fields::ocd_words`).
#[wasm_bindgen(js_name = ocdWords)]
pub fn ocd_words(key: &str) -> String {
    serde_json::to_string(&fields::ocd_words(key)).expect("serialises")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_gets_every_label_with_its_unit_and_options() {
        let v: serde_json::Value = serde_json::from_str(&editor_fields()).unwrap();
        assert_eq!(v["fields"]["validation.mass_kg"]["unit"], "kg");
        assert_eq!(
            v["fields"]["grid.mu_axles"]["options"][1],
            serde_json::json!(["front", "the front tires"])
        );
        assert_eq!(v["groups"][0][0], "validation");
        // A manoeuvre setting carries its doc comment as help.
        let help = v["fields"]["maneuver.ramp.target_ay_rate_mps3"]["help"]
            .as_str()
            .unwrap();
        assert!(help.contains("m/s³"), "{help}");
        let w: serde_json::Value =
            serde_json::from_str(&ocd_words("vehicle_dynamics_double_track.mass_vehicle_kg"))
                .unwrap();
        assert_eq!(
            w,
            serde_json::json!({"label": "mass vehicle", "unit": "kg", "wheel": null})
        );
    }
}
