//! The validation model against its analytic circle a_y,max = √(20² − (a_x + 2)²)
//! (paper §IV-B), on the reference default grid and on the paper's 80-point grid.

use gggv::maneuver::{Procedure, Status, Target};
use gggv::setup::{Range, Setup};
use gggv::sweep::{self, Hooks};
use gggv_tests::circle_errors;

fn check_grid(setup: &Setup, expected_runs: usize, expected_feasible: usize) {
    let result = sweep::run_setup(setup, &Hooks::default()).unwrap();
    assert_eq!(result.runs.len(), expected_runs);
    let e = circle_errors(&result.runs, &setup.validation);
    eprintln!("{e:?}");
    assert!(
        e.misclassified.is_empty(),
        "misclassified (v, a_x): {:?}",
        e.misclassified
    );
    assert_eq!(e.feasible, expected_feasible);
    assert!(e.mean_abs <= 1e-6, "mean |error| {} m/s²", e.mean_abs);
    assert!(
        e.max_abs.0 <= 1e-4,
        "max |error| {} m/s² at a_x = {}",
        e.max_abs.0,
        e.max_abs.1
    );
    assert!(result.runs.iter().all(|r| r.status != Status::Failed));
}

#[test]
fn default_grid_matches_the_circle() {
    // 51 a_x values (0 inserted) × 3 speeds × 2 g̃; feasible for −22 ≤ a_x ≤ 18: 41 values.
    check_grid(&Setup::default(), 306, 41 * 6);
}

#[test]
fn paper_grid_matches_the_circle() {
    let mut setup = Setup::default();
    setup.grid.ax = Range::new(-30.0, 20.0, 80);
    setup.grid.v = Range::new(30.0, 50.0, 3);
    setup.grid.gz = Range::single(9.81);
    let ax = setup.grid.values().unwrap().ax;
    let feasible = ax.iter().filter(|&&a| (-22.0..=18.0).contains(&a)).count();
    check_grid(&setup, ax.len() * 3, feasible * 3);
}

#[test]
fn single_run_at_40_mps_gives_sqrt_396() {
    let setup = Setup::default();
    let target = Target {
        gz_mps2: 9.81,
        mu: 1.0,
        v_mps: 40.0,
        ax_mps2: 0.0,
    };
    let (r, ts) = sweep::run_single(&setup, &target).unwrap();
    assert_eq!(r.status, Status::Understeer);
    assert!(
        (r.ay_corr_mps2.unwrap() - 396f64.sqrt()).abs() < 1e-9,
        "{r:?}"
    );
    // κ of the kinematic model: v² / (l_f + l_r) per radian for a small step.
    assert!(
        (r.kappa_mps2_per_rad.unwrap() - 1600.0 / 3.0).abs() < 1e-3,
        "{r:?}"
    );
    assert_eq!(ts.samples.len() as u64, r.steps);
}

#[test]
fn reference_procedure_is_also_accurate_away_from_the_edges() {
    let mut setup = Setup::defaults(&gggv::registry::VALIDATION, Procedure::Reference);
    setup.grid.v = Range::single(40.0);
    setup.grid.gz = Range::single(9.81);
    setup.grid.ax = Range::new(-20.0, 10.0, 4);
    let result = sweep::run_setup(&setup, &Hooks::default()).unwrap();
    let e = circle_errors(&result.runs, &setup.validation);
    assert!(e.misclassified.is_empty());
    assert!(e.max_abs.0 < 1e-4, "{e:?}");
}
