//! Behaviour of the composed OCD model beyond the spec's reference scenarios: reset outputs,
//! the RIDE_HEIGHT aero path, external influences.

use gggv::model::ocd::scenario::start_s1;
use gggv::model::ocd::state::*;
use gggv::model::ocd::{ExternalInfluences, OcdModel, OcdParams};
use gggv::model::{InitialState, Inputs, Outputs, VehicleModel};

const H: f64 = 0.0008;

fn s1(model: &mut OcdModel) {
    start_s1(model, 150.0, 0.05);
}

#[test]
fn outputs_right_after_reset() {
    let mut m = OcdModel::builtin("ocd-mf52").unwrap();
    m.step(H);
    m.reset(&InitialState {
        v_x_mps: 33.0,
        wheel_speed_radps: [110.0; 4],
    });
    assert_eq!(
        m.outputs(),
        Outputs {
            v_x_mps: 33.0,
            ..Outputs::default()
        }
    );
    assert_eq!(m.state()[VX], 33.0);
    assert_eq!(m.state()[OMEGA + 3], 110.0);
    assert_eq!(m.state().iter().filter(|x| **x != 0.0).count(), 5);
    assert_eq!(m.mass_kg(), 800.0);
    assert_eq!(m.rolling_radii_m(), (0.3, 0.3));
    let mut signals = vec![0.0; m.signal_names().len()];
    m.step(H);
    m.signals(&mut signals);
    assert!(signals.iter().all(|x| x.is_finite()));
    assert_eq!(signals[0], m.report().dynamics.fz_n[0]);
}

/// RIDE_HEIGHT with constant lift c_l,f = c_l,r = 0.75 and the aero centres half a wheelbase
/// either side of the CoG is the DEFAULT model with c_l = −1.5 and d_ac = 0.
#[test]
fn ride_height_with_constant_lift_equals_default() {
    let text = std::fs::read_to_string(format!(
        "{}/data/ocd/OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__MF52__RIDE_HEIGHT.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let mut p = OcdParams::from_json_str(&text, "MF52__RIDE_HEIGHT").unwrap();
    let aero = "vehicle_dynamics_double_track.aerodynamics.";
    p.set(&format!("{aero}c0"), "0.75").unwrap();
    p.set(&format!("{aero}a0"), "0.75").unwrap();
    p.set(&format!("{aero}l_f"), "1.5").unwrap();
    let mut ride = OcdModel::new(&p).unwrap();
    let mut default = OcdModel::builtin("ocd-mf52").unwrap();
    s1(&mut ride);
    s1(&mut default);
    for _ in 0..1250 {
        ride.step(H);
        default.step(H);
    }
    for i in 0..N {
        let (a, b) = (ride.state()[i], default.state()[i]);
        assert!(
            (a - b).abs() <= 1e-12 * b.abs().max(1e-3),
            "state {i}: {a} vs {b}"
        );
    }
    // Without any lift the car carries less load: smaller tire loads at speed.
    let mut no_lift =
        OcdModel::new(&OcdParams::from_json_str(&text, "MF52__RIDE_HEIGHT").unwrap()).unwrap();
    s1(&mut no_lift);
    for _ in 0..1250 {
        no_lift.step(H);
    }
    let load = |m: &OcdModel| m.report().dynamics.fz_n.iter().sum::<f64>();
    assert!(load(&no_lift) < load(&default) - 300.0);
}

#[test]
fn friction_scale_and_external_forces() {
    // λ = 0: no tire force at all, the car only coasts against drag.
    let mut m = OcdModel::builtin("ocd-mf-simple").unwrap();
    s1(&mut m);
    m.set_external(&ExternalInfluences {
        lambda_mue: [0.0; 4],
        ..ExternalInfluences::default()
    });
    m.step(H);
    let d = m.report().dynamics;
    assert!(d.fx_tire_n.iter().chain(&d.fy_tire_n).all(|f| *f == 0.0));
    let drag = -0.5 * 1.225 * d.v_x_mps * d.v_x_mps / 800.0;
    assert!((m.outputs().a_x_mps2 - drag).abs() < 1e-12);

    // The external x force is faded out below 2 m/s and acts fully above 7 m/s.
    let a_x_with = |v: f64, fx: f64| {
        let mut m = OcdModel::builtin("ocd-mf-simple").unwrap();
        m.reset(&InitialState {
            v_x_mps: v,
            wheel_speed_radps: [v / 0.3; 4],
        });
        m.set_external(&ExternalInfluences {
            lambda_mue: [0.0; 4],
            ..ExternalInfluences::default()
        });
        m.set_inputs(&Inputs {
            ext_force_x_n: fx,
            ..Inputs::default()
        });
        m.step(H);
        m.outputs().a_x_mps2
    };
    assert_eq!(a_x_with(1.0, -800.0), a_x_with(1.0, 0.0));
    // (The drag differs slightly: the stage-6 speeds differ by about 1 m/s² · h.)
    assert!((a_x_with(10.0, -800.0) - a_x_with(10.0, 0.0) + 1.0).abs() < 1e-4);

    // An upward external force lifts the body.
    let mut m = OcdModel::builtin("ocd-mf52").unwrap();
    m.reset(&InitialState {
        v_x_mps: 0.0,
        wheel_speed_radps: [0.0; 4],
    });
    m.set_inputs(&Inputs {
        ext_force_z_n: 2000.0,
        ..Inputs::default()
    });
    for _ in 0..500 {
        m.step(H);
    }
    assert!(m.state()[Z] > 0.005, "z = {}", m.state()[Z]);
}
