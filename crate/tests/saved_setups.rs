//! Setups and share links saved by gggv before the manoeuvre's settings were grouped by phase
//! (`tests/fixtures/*-2026-12.*`, written by the release CLI and `share::encode` at 632c90e,
//! with flat keys such as `maneuver.settle_max_s`): each still loads, every value in its group.

use gggv::maneuver::{ManeuverSettings, Procedure, Scoring, SettleSignal};
use gggv::setup::{Range, Setup};
use gggv::share;

fn fixture(name: &str) -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The manoeuvre of `setup-2026-12.json`: the validation defaults with the 18 settings that
/// sweep was given by `--set maneuver.<flat key>=…`.
fn saved_validation() -> ManeuverSettings {
    let mut m = Setup::default().maneuver;
    m.settle.max_s = 12.5;
    m.stop.yaw_err_max_radps = 0.12;
    m.stop.yaw_err_rate_detect_radps2 = 0.15;
    m.ramp.yaw_err_rate_stable_radps2 = 0.025;
    m.ramp.start_yaw_err_rate_radps2 = 0.08;
    m.speed.kp_nm_per_mps = 1200.0;
    m.gain_test.read_s = 2.5;
    m.ramp.target_ay_rate_mps3 = 0.75;
    m.stop.wheel_limits = false;
    m.settle.signal = SettleSignal::ModelAx;
    m.integration.substep_margin = 0.25;
    m.search.max_holds = 12;
    m.search.block_s = 0.3;
    m.integration.step_tol = 0.04;
    m.speed.torque_max_nm = 9000.0;
    m.settle.mean_window_s = 0.2;
    m.gain_test.return_ay_mps2 = 0.02;
    m.stop.diverged_accel_mps2 = 90.0;
    m.search.fold_max_share = 0.04;
    m
}

#[test]
fn a_gggv_json_of_before_the_groups_loads_into_them() {
    let text = fixture("setup-2026-12.json");
    let s = Setup::from_text(&text, "setup-2026-12.json", None, None).unwrap();
    s.validate().unwrap();
    assert_eq!(s.maneuver, saved_validation());
    assert_eq!(s.maneuver.speed.wait_s, 0.0); // the validation model's tuning
                                              // Read whole (as `gggv export` and `gggv verify` read it), the same setup.
    let r = gggv::export::from_json(&text, "setup-2026-12.json").unwrap();
    assert_eq!(r.setup, s);
    // The same settings by their flat keys through `--set`.
    let sets = [
        "maneuver.settle_max_s=12.5",
        "maneuver.yaw_err_max=0.12",
        "maneuver.yaw_err_rate_detect=0.15",
        "maneuver.yaw_err_rate_stable=0.025",
        "maneuver.ramp_start_yaw_err_rate=0.08",
        "maneuver.pid_kp=1200",
        "maneuver.step_read_s=2.5",
        "maneuver.target_ay_rate_mps3=0.75",
        "maneuver.wheel_limits=false",
        "maneuver.settle_signal=model-ax",
        "maneuver.substep_margin=0.25",
        "maneuver.hold.max_holds=12",
        "maneuver.hold.block_s=0.3",
        "maneuver.step_tol=0.04",
        "maneuver.torque_max_nm=9000",
        "maneuver.mean_window_s=0.2",
        "maneuver.step_return_ay_mps2=0.02",
        "maneuver.diverged_accel_mps2=90",
        "maneuver.hold.fold_max_share=0.04",
    ];
    let mut by_set = Setup::default().with_overrides(&sets).unwrap();
    by_set.grid = s.grid;
    assert_eq!(by_set, s);
}

#[test]
fn a_toml_file_of_before_the_groups_loads_into_them() {
    let s = Setup::from_text(
        &fixture("setup-2026-12.toml"),
        "setup-2026-12.toml",
        None,
        None,
    )
    .unwrap();
    s.validate().unwrap();
    let m = &s.maneuver;
    assert_eq!(
        (s.model.as_str(), m.procedure, m.dt_s),
        ("ocd-mf52", Procedure::Gggv, 0.001)
    );
    assert_eq!(s.grid.v, Range::new(30.0, 40.0, 2));
    assert_eq!(m.settle.max_s, 12.5);
    assert_eq!(m.settle.signal, SettleSignal::ModelAx);
    assert_eq!(m.settle.ax_tol_mps2, 1e-3); // the OCD tuning, untouched
    assert_eq!(m.stop.yaw_err_max_radps, 0.12);
    assert_eq!(m.stop.yaw_err_rate_detect_radps2, 0.15);
    assert_eq!(m.ramp.yaw_err_rate_stable_radps2, 0.025);
    assert_eq!(m.ramp.start_yaw_err_rate_radps2, 0.08);
    assert_eq!(m.ramp.scoring, Scoring::Reference);
    assert_eq!(m.ramp.target_ay_rate_mps3, 0.75);
    assert_eq!(m.search.clean_peak_yaw_err_radps, 0.02);
    assert_eq!((m.search.max_holds, m.search.block_s), (12, 0.3));
    assert_eq!(m.search.fit_rel_tol, 0.004);
    assert!(m.search.enabled);
    assert_eq!(m.speed.kp_nm_per_mps, 1200.0);
    assert!(!m.speed.anti_windup);
    assert_eq!(m.gain_test.read_s, 2.5);
    assert_eq!(m.gain_test.steady_beta_rate_radps, 0.002);
    assert!(!m.stop.wheel_limits);
    assert_eq!((m.stop.no_increase_s, m.stop.t_max_s), (1.5, 200.0));
    assert_eq!(m.integration.substep_margin, 0.25);
    assert_eq!(m.integration.step_tol, 0.04);
    assert_eq!(m.ext_force.ramp_s, 7.0);
    assert_eq!(s.drive.brake_front_share, 0.55);
    // The whole setup as gggv read that file then (its sweep's gggv.json) is this setup.
    let as_read = fixture("setup-2026-12-toml-as-read.json");
    let mut then = Setup::from_text(&as_read, "as-read.json", None, None).unwrap();
    // That sweep ran one point of the file's grid. The file does not give
    // search.fold_max_share: it reads with today's default (0.08), that sweep ran with the
    // default of then (0.04).
    then.grid = s.grid;
    assert_eq!(then.maneuver.search.fold_max_share, 0.04);
    assert_eq!(s.maneuver.search.fold_max_share, 0.08);
    then.maneuver.search.fold_max_share = 0.08;
    assert_eq!(then, s);
}

#[test]
fn share_links_of_before_the_groups_open_into_them() {
    let links = fixture("links-2026-12.txt");
    let mut lines = links.lines();
    let (v1, v2) = (lines.next().unwrap(), lines.next().unwrap());
    assert!(v1.starts_with("v1=") && v2.starts_with("v2="));
    let (s, view) = share::decode(v1).unwrap();
    let mut expected = saved_validation();
    expected.speed.torque_max_nm = 10000.0;
    expected.settle.mean_window_s = 0.15;
    expected.gain_test.return_ay_mps2 = 0.01;
    expected.stop.diverged_accel_mps2 = 100.0;
    expected.ramp.scoring = Scoring::Reference;
    expected.ext_force.ramp_s = 7.0;
    // Written before the wheel-speed lag went off in the gggv procedure: it opens with it.
    expected.integration.lagged_wheel_speeds = true;
    assert_eq!(s.maneuver, expected);
    assert_eq!(s.grid.v, Range::new(30.0, 40.0, 2));
    assert!(view.overlay_speeds && view.v_index == 1);
    let link = share::decode_link(v2).unwrap();
    let b = &link.setup.maneuver;
    assert_eq!(link.setup.model, "ocd-mf52");
    assert_eq!(b.settle.v_tol_mps, 0.02);
    assert_eq!(b.search.clean_peak_yaw_err_radps, 0.02);
    assert!(!b.speed.anti_windup);
    assert_eq!(b.gain_test.steady_beta_rate_radps, 2e-3);
    let a = link.compare.unwrap().maneuver;
    assert_eq!(a.procedure, Procedure::Reference);
    assert_eq!(a.stop.yaw_err_max_radps, 0.09);
    assert_eq!(a.stop.no_increase_s, 1.5);
    assert_eq!(a.search.fit_rel_tol, 0.004);
    // Written before the default went to 0.08, both links open with 0.04.
    assert_eq!(b.search.fold_max_share, 0.04);
    assert_eq!(a.search.fold_max_share, 0.04);
    // Written before the step check's default went to 0.0125: B (gggv) opens with 0.05, A
    // (the reference procedure, no step check) with its 0.
    assert_eq!(b.integration.step_tol, 0.05);
    assert_eq!(a.integration.step_tol, 0.0);
    // Both with the wheel-speed lag: B's default of then, A's (the reference's) now too.
    assert!(b.integration.lagged_wheel_speeds && a.integration.lagged_wheel_speeds);
    // Written again, a link is version 7 and opens to the same.
    let again = share::encode_link(&share::decode_link(v2).unwrap()).unwrap();
    assert!(again.starts_with("v7="));
    assert_eq!(
        share::decode_link(&again).unwrap(),
        share::decode_link(v2).unwrap()
    );
}
