//! Loading, error messages, overrides and round trips of [`OcdParams`].

use serde_json::{json, Map, Value};

use super::*;

const MASS: &str = "vehicle_dynamics_double_track.mass_vehicle_kg";
const RADIUS_X: &str =
    "vehicle_dynamics_double_track.tire.rolling_radius_m.velocity_scaling.velocity_points_mps";
const RADIUS_Y: &str =
    "vehicle_dynamics_double_track.tire.rolling_radius_m.velocity_scaling.factors";

fn builtin_map(name: &str) -> Map<String, Value> {
    let (_, _, text) = builtin::BUILTINS.iter().find(|b| b.0 == name).unwrap();
    serde_json::from_str(text).unwrap()
}

/// Loads `map` as a file and returns the error message.
fn error_of(map: &Map<String, Value>) -> String {
    let text = serde_json::to_string(map).unwrap();
    OcdParams::from_json_str(&text, "test.json")
        .unwrap_err()
        .to_string()
}

fn data_file(name: &str) -> String {
    let path = format!("{}/data/ocd/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn every_double_track_file_loads_with_its_kinds_and_key_count() {
    for (tire, keys) in [
        ("LINEAR", 93),
        ("MF52", 485),
        ("MF_SIMPLE", 117),
        ("MF_SIMPLE_EXTENDED", 125),
    ] {
        for (aero, extra) in [("DEFAULT", 0), ("RIDE_HEIGHT", 18)] {
            let name = format!("OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__{tire}__{aero}.json");
            let p = OcdParams::from_json_str(&data_file(&name), &name).unwrap();
            assert_eq!(p.model_name(), format!("{tire}/{aero}"));
            assert_eq!(p.keys().len(), keys + extra, "{name}");
            // Writing the parameters back gives the file's map exactly.
            let original: Map<String, Value> = serde_json::from_str(&data_file(&name)).unwrap();
            assert_eq!(p.to_json_map(), original, "{name}");
        }
    }
    for name in BUILTIN_NAMES {
        let p = OcdParams::builtin(name).unwrap();
        crate::model::ocd::OcdModel::new(&p).unwrap();
    }
    assert!(OcdParams::builtin("ocd-unknown").is_none());
}

#[test]
fn serde_round_trip() {
    let p = OcdParams::builtin("ocd-mf-simple").unwrap();
    let text = serde_json::to_string(&p).unwrap();
    let back: OcdParams = serde_json::from_str(&text).unwrap();
    assert_eq!(back, p);
    let bad = serde_json::from_str::<OcdParams>("{\"x\": 1}").unwrap_err();
    assert!(bad.to_string().contains("no tire parameters"), "{bad}");
}

#[test]
fn unknown_key_is_named() {
    let mut map = builtin_map("ocd-mf52");
    map.insert(
        "vehicle_dynamics_double_track.mass_vehicel_kg".into(),
        json!(800.0),
    );
    map.remove(MASS);
    let e = error_of(&map);
    assert!(e.contains("test.json"), "{e}");
    assert!(e.contains(MASS) && e.contains("mass_vehicel_kg"), "{e}");

    let mut map = builtin_map("ocd-mf52");
    map.insert("vehicle_dynamics_double_track.extra".into(), json!(1.0));
    let e = error_of(&map);
    assert!(
        e.contains("unknown key `vehicle_dynamics_double_track.extra`"),
        "{e}"
    );
}

#[test]
fn missing_key_is_named() {
    let mut map = builtin_map("ocd-mf52");
    map.remove(MASS);
    let e = error_of(&map);
    assert!(e.contains(&format!("missing key `{MASS}`")), "{e}");

    let tire = "vehicle_dynamics_double_track.z.tire_model.rear_right.PCX1";
    let mut map = builtin_map("ocd-mf52");
    map.remove(tire);
    let e = error_of(&map);
    assert!(e.contains(&format!("missing key `{tire}`")), "{e}");

    // MF_SIMPLE_EXTENDED without one FNOMIN is still recognised as MF_SIMPLE_EXTENDED.
    let fnomin = "vehicle_dynamics_double_track.z.tire_model.front_left.FNOMIN";
    let mut map = builtin_map("ocd-mf-simple-extended");
    map.remove(fnomin);
    let e = error_of(&map);
    assert!(e.contains(&format!("missing key `{fnomin}`")), "{e}");
}

#[test]
fn wrong_type_is_named() {
    let mut map = builtin_map("ocd-mf-simple");
    map.insert(MASS.into(), json!("heavy"));
    let e = error_of(&map);
    assert!(e.contains(MASS) && e.contains("must be a number"), "{e}");

    let mut map = builtin_map("ocd-mf-simple");
    map.insert(RADIUS_Y.into(), json!([1.0, "one"]));
    let e = error_of(&map);
    assert!(e.contains(RADIUS_Y) && e.contains("list of numbers"), "{e}");

    let e = OcdParams::from_json_str("[1, 2]", "list.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("list.json") && e.contains("JSON object"), "{e}");
}

#[test]
fn impossible_mass_is_named() {
    for mass in [0.0, -800.0, 50.0] {
        let mut map = builtin_map("ocd-mf52");
        map.insert(MASS.into(), json!(mass));
        let e = error_of(&map);
        assert!(e.contains(MASS), "{e}");
    }
    let mut p = OcdParams::builtin("ocd-mf52").unwrap();
    let e = p.set(MASS, "NaN").unwrap_err().to_string();
    assert!(e.contains(MASS) && e.contains("NaN"), "{e}");
}

#[test]
fn non_increasing_breakpoints_are_named() {
    for x in [json!([0.0, 0.0]), json!([100.0, 0.0]), json!([5.0])] {
        let mut map = builtin_map("ocd-mf52");
        map.insert(RADIUS_X.into(), x);
        let e = error_of(&map);
        assert!(e.contains(RADIUS_X) && e.contains("increasing"), "{e}");
    }
    let pitch =
        "vehicle_dynamics_double_track.aerodynamics.pitch_aero_center_translation.pitch_rad";
    let mut map = builtin_map("ocd-mf52");
    map.insert(pitch.into(), json!([1.0, -1.0]));
    assert!(error_of(&map).contains(pitch));
}

#[test]
fn unequal_table_lengths_are_named() {
    let mut map = builtin_map("ocd-mf52");
    map.insert(RADIUS_Y.into(), json!([1.0, 1.0, 1.0]));
    let e = error_of(&map);
    assert!(e.contains(RADIUS_Y) && e.contains(RADIUS_X), "{e}");

    let dcl = "vehicle_dynamics_double_track.aerodynamics.c_l_velocity_scaling.delta_c_l";
    let mut map = builtin_map("ocd-linear");
    map.insert(dcl.into(), json!([0.0, 0.1, 0.2]));
    assert!(error_of(&map).contains(dcl));
}

#[test]
fn single_track_files_are_refused() {
    let text = r#"{
        "integration_step_size_s": 0.0008,
        "vehicle_dynamics_single_track.mass_vehicle_kg": 800.0,
        "vehicle_dynamics_single_track.wheelbase_m": 3.2
    }"#;
    let e = OcdParams::from_json_str(text, "single.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("SINGLE_TRACK models are not supported; use a DOUBLE_TRACK file"),
        "{e}"
    );
    assert!(e.contains("vehicle_dynamics_single_track."), "{e}");
}

#[test]
fn set_overrides_one_key_or_all_wheels() {
    let mut p = OcdParams::builtin("ocd-mf52").unwrap();
    p.set(MASS, "900").unwrap();
    assert_eq!(p.vehicle.mass_vehicle_kg, 900.0);
    assert_eq!(p.get(MASS), Some(900.0));

    p.set("vehicle_dynamics_double_track.z.tire_model.*.LMUY", "1.1")
        .unwrap();
    let TireParams::Mf52(t) = &p.tires else {
        panic!("not MF52")
    };
    assert!(t.iter().all(|w| w.lmuy == 1.1));

    p.set(RADIUS_X, "[0, 50, 100]").unwrap_err();
    p.set(RADIUS_Y, "1, 1.01, 1.02").unwrap_err();
    // Both columns changed one after the other: the first change alone is invalid and
    // leaves nothing changed.
    assert_eq!(p.vehicle.radius_scale_velocity_mps, vec![0.0, 100.0]);

    let e = p
        .set("vehicle_dynamics_double_track.masss", "1")
        .unwrap_err();
    let e = e.to_string();
    assert!(
        e.contains("vehicle_dynamics_double_track.masss") && e.contains("unknown key"),
        "{e}"
    );

    let e = p.set(MASS, "heavy").unwrap_err().to_string();
    assert!(e.contains(MASS) && e.contains("not a number"), "{e}");

    let e = p.set(MASS, "-1").unwrap_err().to_string();
    assert!(e.contains(MASS) && e.contains("> 0"), "{e}");
    assert_eq!(p.vehicle.mass_vehicle_kg, 900.0);

    // A tire key of another tire model is unknown here.
    let e = p
        .set(
            "vehicle_dynamics_double_track.z.tire_model.front_left.C_sx",
            "1",
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("MF52/DEFAULT"), "{e}");
}
