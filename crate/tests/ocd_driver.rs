//! The OCD model under the QSS driver (`gggv::maneuver::run_target`): the MF52/DEFAULT run at
//! v = 40 m/s, g̃ = 9.81, a_x = 0 against the paper's reference implementation
//! (a_y·cosβ = 12.668517 at 4 ms, 12.668533 at 1 ms), and a diverging model that must fail
//! cleanly.

use gggv::maneuver::{self, DriveSettings, ManeuverSettings, RunResult, Status, Target};
use gggv::model::ocd::OcdModel;

const TARGET: Target = Target {
    gz_mps2: 9.81,
    mu: 1.0,
    v_mps: 40.0,
    ax_mps2: 0.0,
};

fn run(name: &str, settings: &ManeuverSettings) -> RunResult {
    let mut model = OcdModel::builtin(name).unwrap();
    let r = maneuver::run_target(
        &mut model,
        &TARGET,
        settings,
        &DriveSettings::default(),
        None,
        None,
    );
    eprintln!("{r:?}");
    r
}

fn assert_close_to(r: &RunResult, reference: f64, tolerance: f64) {
    assert!(r.status.is_feasible(), "{r:?}");
    let ay = r.ay_vf_mps2.unwrap();
    let rel = (ay - reference) / reference;
    eprintln!("a_y cosβ = {ay} ({:+.2e} relative to {reference})", rel);
    assert!(
        rel.abs() < tolerance,
        "a_y cosβ = {ay}, reference {reference}"
    );
}

/// The reference procedure's constants at 4 ms reproduce the reference result.
#[test]
fn mf52_reference_procedure_4ms() {
    let s = ManeuverSettings {
        dt_s: 0.004,
        ..ManeuverSettings::reference()
    };
    assert_close_to(&run("ocd-mf52", &s), 12.668517, 1e-6);
}

/// … and at 1 ms.
#[test]
fn mf52_reference_procedure_1ms() {
    let s = ManeuverSettings {
        dt_s: 0.001,
        ..ManeuverSettings::reference()
    };
    assert_close_to(&run("ocd-mf52", &s), 12.668533, 1e-6);
}

/// gggv's default procedure (settle test on the speed's change, steadiness check in the
/// gain test) at 4 ms lands on the same value.
#[test]
fn mf52_gggv_default_procedure() {
    let mut s = ManeuverSettings {
        dt_s: 0.004,
        ..ManeuverSettings::default()
    };
    s.speed.wait_s = 0.1;
    assert_close_to(&run("ocd-mf52", &s), 12.668517, 2e-3);
}

/// LINEAR with its default parameters, integrated as upstream does (the wheel-speed lag,
/// spec §1.4), diverges; the run must end `Failed`, not panic.
#[test]
fn diverging_linear_model_fails_the_run() {
    let mut s = ManeuverSettings {
        dt_s: 0.004,
        ..ManeuverSettings::default()
    };
    s.integration.lagged_wheel_speeds = true;
    s.speed.wait_s = 0.1;
    let r = run("ocd-linear", &s);
    assert_eq!(r.status, Status::Failed, "{r:?}");
    assert!(
        matches!(
            r.stop_reason,
            maneuver::StopReason::NonFinite | maneuver::StopReason::Diverged
        ),
        "{r:?}"
    );
}
