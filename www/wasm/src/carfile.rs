//! A car of the user's own: an OCD DOUBLE_TRACK parameter file read by the core's loader (the
//! one `gggv sweep --model FILE.json` uses), and edits of such a car by OCD key.

use gggv::model::OcdParams;
use gggv::setup::{Setup, OCD_FILE};
use serde::Serialize;
use serde_json::{Map, Value};
use wasm_bindgen::prelude::*;

fn parse_setup(json: &str) -> Result<Setup, gggv::Error> {
    Setup::from_text(json, "the page's settings", None, None)
}

/// The setup of the car in `text` (an OCD DOUBLE_TRACK parameter file called `file_name`):
/// model `ocd-file` with every parameter of the file in `ocd.set`, as `--model FILE.json`
/// keeps it. The grid, drive split and (from an OCD model) the manoeuvre settings of the
/// current setup `setup_json` are kept; from the validation model the manoeuvre takes the
/// double-track defaults. Throws the loader's error, naming the key, for a bad file.
pub fn car_setup(text: &str, file_name: &str, setup_json: &str) -> Result<Setup, gggv::Error> {
    let params = OcdParams::from_json_str(text, file_name)?;
    let current = parse_setup(setup_json)?;
    let mut setup = Setup::for_model(OCD_FILE, current.maneuver.procedure)?;
    setup.grid = current.grid;
    setup.drive = current.drive;
    if current.model_entry()?.is_ocd() {
        setup.maneuver = current.maneuver;
    }
    setup.ocd.set = params.to_json_map().into_iter().collect();
    setup.validate()?;
    Ok(setup)
}

/// [`car_setup`] for the page: the new setup as JSON, or an error saying what is wrong with
/// the file (a SINGLE_TRACK file is refused with the reason).
#[wasm_bindgen(js_name = loadCarFile)]
pub fn load_car_file(text: &str, file_name: &str, setup_json: &str) -> Result<String, JsError> {
    let setup = car_setup(text, file_name, setup_json).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(serde_json::to_string(&setup).expect("serialises"))
}

#[derive(Serialize)]
struct Applied {
    ok: bool,
    /// The whole parameter set with the edits applied, by OCD key.
    set: Option<Map<String, Value>>,
    /// The key the error is about.
    field: Option<String>,
    message: Option<String>,
}

/// Edits of a car from a file: `overrides_json` (OCD key → value, a tire key's wheel may be
/// `*` for all four) applied to the whole set `base_json` by the core's `OcdParams::set`.
/// Returns `{ok, set, field, message}` as JSON; never throws.
#[wasm_bindgen(js_name = applyCarEdits)]
pub fn apply_car_edits(base_json: &str, overrides_json: &str) -> String {
    let applied = (|| {
        let base: Map<String, Value> = serde_json::from_str(base_json).map_err(|e| {
            (
                None,
                format!("the car's parameters are not a JSON object: {e}"),
            )
        })?;
        let overrides: Map<String, Value> = serde_json::from_str(overrides_json)
            .map_err(|e| (None, format!("the edits are not a JSON object: {e}")))?;
        let mut params = OcdParams::from_map(base).map_err(|e| (None, e.to_string()))?;
        for (key, value) in &overrides {
            params
                .set(key, &value.to_string())
                .map_err(|e| (Some(key.clone()), e.to_string()))?;
        }
        Ok(params.to_json_map())
    })();
    let out = match applied {
        Ok(set) => Applied {
            ok: true,
            set: Some(set),
            field: None,
            message: None,
        },
        Err((field, message)) => Applied {
            ok: false,
            set: None,
            field,
            message: Some(message),
        },
    };
    serde_json::to_string(&out).expect("serialises")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mf52_text(mass: f64) -> String {
        let mut p = OcdParams::builtin("ocd-mf52").unwrap();
        p.set(
            "vehicle_dynamics_double_track.mass_vehicle_kg",
            &mass.to_string(),
        )
        .unwrap();
        Value::Object(p.to_json_map()).to_string()
    }

    #[test]
    fn a_car_file_becomes_an_ocd_file_setup_that_keeps_the_grid() {
        let current = r#"{"model": "ocd-mf52", "grid": {"v": "30:50:2", "ax": "-9:7:3"}}"#;
        let s = car_setup(&mf52_text(850.0), "car.json", current).unwrap();
        assert_eq!(s.model, OCD_FILE);
        assert_eq!(s.grid.v, gggv::setup::Range::new(30.0, 50.0, 2));
        assert_eq!(
            s.ocd_params()
                .unwrap()
                .get("vehicle_dynamics_double_track.mass_vehicle_kg"),
            Some(850.0)
        );
        // From the validation model: the double-track step.
        let s = car_setup(&mf52_text(850.0), "car.json", "{}").unwrap();
        assert_eq!(s.maneuver.dt_s, 0.002);
    }

    #[test]
    fn bad_files_are_refused_with_the_loaders_words() {
        let e = car_setup("{\"a\": ", "bad.json", "{}")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bad.json") && e.contains("not a JSON object"),
            "{e}"
        );
        let single = r#"{"vehicle_dynamics_single_track.mass_kg": 800}"#;
        let e = car_setup(single, "st.json", "{}").unwrap_err().to_string();
        assert!(e.contains("SINGLE_TRACK models are not supported"), "{e}");
        let e = car_setup(
            &mf52_text(850.0).replace("mass_vehicle_kg", "mass_vehicle"),
            "m.json",
            "{}",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("mass_vehicle"), "{e}");
    }

    #[test]
    fn edits_of_a_car_apply_to_all_four_wheels_and_name_a_bad_key() {
        let base = mf52_text(850.0);
        let out: Value = serde_json::from_str(&apply_car_edits(
            &base,
            r#"{"vehicle_dynamics_double_track.z.tire_model.*.LMUY": 0.9}"#,
        ))
        .unwrap();
        assert_eq!(out["ok"], true);
        assert_eq!(
            out["set"]["vehicle_dynamics_double_track.z.tire_model.rear_right.LMUY"],
            0.9
        );
        let out: Value = serde_json::from_str(&apply_car_edits(
            &base,
            r#"{"vehicle_dynamics_double_track.mass_vehicle_kg": -1}"#,
        ))
        .unwrap();
        assert_eq!(out["ok"], false);
        assert_eq!(
            out["field"],
            "vehicle_dynamics_double_track.mass_vehicle_kg"
        );
    }
}
