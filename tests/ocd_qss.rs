//! The OCD double-track model through the QSS driver and the sweep (issue: high-fidelity
//! double-track model in the QSS sweep).

use gggv::export;
use gggv::maneuver::{Status, Target};
use gggv::setup::{Range, Setup};
use gggv::sweep::{self, Hooks};

fn mf52(dt: f64) -> Setup {
    let mut s = Setup::from_text("{}", "test", Some("ocd-mf52"), None).unwrap();
    s.maneuver.dt_s = dt;
    s
}

fn ay_at(setup: &Setup, gz: f64) -> f64 {
    let target = Target {
        gz_mps2: gz,
        mu: 1.0,
        v_mps: 40.0,
        ax_mps2: 0.0,
    };
    let (r, _) = sweep::run_single(setup, &target).unwrap();
    assert!(r.status.is_feasible(), "g̃ = {gz}: {r:?}");
    r.ay_vf_mps2.unwrap()
}

/// The reference implementation reports a_y·cosβ = 12.668517 for MF52 / DEFAULT at v = 40,
/// g̃ = 9.81, a_x = 0, 4 ms, RWD, brake balance 0.6 (12.668533 at 1 ms). Its 4 ms is a plain
/// step with the wheel-speed lag: with the step check off and the lag on gggv gives its
/// number; with the default check (`integration.step_tol` = 0.0125) and without the lag
/// (gggv's), the 4 ms run gives the 1 ms one.
#[test]
fn mf52_single_run_matches_the_reference() {
    let mut setup = mf52(0.004);
    assert!(setup.model_entry().unwrap().is_ocd());
    assert_eq!(
        (setup.drive.rear_drive_share, setup.drive.brake_front_share),
        (1.0, 0.6)
    );
    let ay = ay_at(&setup, 9.81);
    assert!(
        (ay / 12.668533 - 1.0).abs() < 1e-6,
        "{ay} (the reference at 1 ms)"
    );
    setup.maneuver.integration.step_tol = 0.0;
    setup.maneuver.integration.lagged_wheel_speeds = true;
    let plain = ay_at(&setup, 9.81);
    assert!(
        (plain / 12.668517 - 1.0).abs() < 1e-6,
        "{plain} (the reference at 4 ms)"
    );
}

/// More apparent gravity means more tire load: a_y,max rises with g̃ (default step, 2 ms).
#[test]
fn vertical_acceleration_scales_the_lateral_limit() {
    let setup = mf52(0.002);
    let (low, flat, high) = (ay_at(&setup, 7.0), ay_at(&setup, 9.81), ay_at(&setup, 14.0));
    assert!(high > flat + 2.0, "g̃ 14: {high} vs 9.81: {flat}");
    assert!(low < flat - 1.5, "g̃ 7: {low} vs 9.81: {flat}");
}

/// The 24-run sweep of the issue: deterministic for any thread count, and a closed,
/// physically sensible envelope whose feasible a_x range widens with speed (downforce).
#[test]
fn mf52_sweep_is_deterministic_and_closed() {
    let mut setup = mf52(0.004);
    setup.grid.v = Range::new(30.0, 50.0, 2);
    setup.grid.gz = Range::single(9.81);
    setup.grid.ax = Range::new(-25.0, 15.0, 11);
    let run = |threads| {
        let hooks = Hooks {
            threads: Some(threads),
            ..Hooks::default()
        };
        sweep::run_setup(&setup, &hooks).unwrap()
    };
    let one = run(1);
    assert_eq!(one.runs.len(), 24);
    assert_eq!(export::to_csv(&one), export::to_csv(&run(2)));

    let mut ranges = Vec::new();
    for v in [30.0, 50.0] {
        let row: Vec<_> = one.runs.iter().filter(|r| r.target.v_mps == v).collect();
        let feasible: Vec<usize> = (0..row.len())
            .filter(|&i| row[i].status.is_feasible())
            .collect();
        let (first, last) = (feasible[0], *feasible.last().unwrap());
        // Closed: infeasible at both ends, every point in between feasible.
        assert_eq!(row[0].status, Status::Infeasible, "v = {v}");
        assert_eq!(row[row.len() - 1].status, Status::Infeasible, "v = {v}");
        assert_eq!(
            feasible.len(),
            last - first + 1,
            "v = {v}: a hole in the envelope"
        );
        for r in &row[first..=last] {
            let ay = r.ay_vf_mps2.unwrap();
            assert!(ay > 2.0 && ay < 20.0, "{r:?}");
        }
        // a_y is largest near a_x = 0 and falls towards both ends.
        let peak = row[first..=last]
            .iter()
            .map(|r| r.ay_vf_mps2.unwrap())
            .fold(0.0, f64::max);
        assert!(
            row[first].ay_vf_mps2.unwrap() < 0.7 * peak
                && row[last].ay_vf_mps2.unwrap() < 0.7 * peak
        );
        ranges.push(row[last].target.ax_mps2 - row[first].target.ax_mps2);
    }
    // Downforce widens the range with speed; on this 4 m/s² grid both speeds now end at
    // −13 .. 7 (at 50 m/s, a_x = −17 straight running itself is unstable, +0.21 1/s:
    // `straight_unstable`, see `tests/planner_grid.rs`; the "understeer peak" once reported
    // there was the car spiralling out, and later its locking inner front wheel was named).
    assert!(
        ranges[1] >= ranges[0],
        "feasible a_x range at 30 m/s {} vs 50 m/s {}",
        ranges[0],
        ranges[1]
    );
}

/// `ocd-linear` integrated as upstream does (the wheel-speed lag, spec §1.4) diverges with its
/// default parameters: its runs are `failed`, never a limit.
#[test]
fn a_diverging_model_is_reported_failed() {
    let mut setup = Setup::from_text("{}", "test", Some("ocd-linear"), None).unwrap();
    setup.maneuver.integration.lagged_wheel_speeds = true;
    setup.grid.v = Range::single(40.0);
    setup.grid.gz = Range::single(9.81);
    setup.grid.ax = Range::new(-5.0, 5.0, 3);
    let r = sweep::run_setup(&setup, &Hooks::default()).unwrap();
    assert!(
        r.runs
            .iter()
            .all(|x| x.status == Status::Failed && x.ay_corr_mps2.is_none()),
        "{:?}",
        r.runs
    );
}
