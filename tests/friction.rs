//! The friction scale μ as a sweep dimension: the validation model's circle of radius μ·a_max,
//! the double-track model's λ on all four wheels, the CSV's `mu` column and determinism.

use gggv::export;
use gggv::maneuver::Status;
use gggv::setup::{Range, Setup};
use gggv::sweep::{self, Hooks};
use gggv_tests::circle_errors;

fn validation_mu_setup() -> Setup {
    let mut s = Setup::default();
    s.grid.v = Range::single(40.0);
    s.grid.gz = Range::single(9.81);
    s.grid.mu = Range::new(0.6, 1.0, 3);
    // 24 values: none falls exactly on an end of a feasible range (−20μ − 2, 20μ − 2).
    s.grid.ax = Range::new(-30.0, 20.0, 24);
    s
}

/// a_y,max(μ) = √((20 μ)² − (a_x + 2)²) for μ in {0.6, 0.8, 1.0}, exact classification.
#[test]
fn validation_circle_scales_with_mu() {
    let setup = validation_mu_setup();
    let result = sweep::run_setup(&setup, &Hooks::default()).unwrap();
    let g = &result.grid;
    assert_eq!(g.mu, vec![0.6, 0.8, 1.0]);
    assert_eq!(result.runs.len(), 3 * g.ax.len());
    for (i, r) in result.runs.iter().enumerate() {
        assert_eq!(r.target, g.target(i));
    }
    // Grid order g̃, μ, v, a_x: the μ of a run changes every n_ax runs.
    assert_eq!(result.runs[g.ax.len()].target.mu, 0.8);
    let e = circle_errors(&result.runs, &setup.validation);
    eprintln!("{e:?}");
    assert!(e.misclassified.is_empty(), "{:?}", e.misclassified);
    let feasible: usize =
        g.mu.iter()
            .map(|mu| {
                g.ax.iter()
                    .filter(|&&a| (a + 2.0).abs() <= 20.0 * mu)
                    .count()
            })
            .sum();
    assert_eq!(e.feasible, feasible);
    assert!(e.mean_abs <= 1e-6, "mean |error| {} m/s²", e.mean_abs);
    assert!(e.max_abs.0 <= 1e-4, "max |error| {:?}", e.max_abs);
    assert!(result.runs.iter().all(|r| r.status != Status::Failed));
}

#[test]
fn csv_has_a_mu_column_only_for_a_mu_grid() {
    let setup = validation_mu_setup();
    let csv = export::to_csv(&sweep::run_setup(&setup, &Hooks::default()).unwrap());
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(export::csv_header(true).as_str()));
    assert!(lines.next().unwrap().starts_with("9.81,0.6,40,-30,"));
    let mut plain = setup.clone();
    plain.grid.mu = Range::single(1.0);
    let csv = export::to_csv(&sweep::run_setup(&plain, &Hooks::default()).unwrap());
    assert_eq!(csv.lines().next(), Some(export::csv_header(false).as_str()));
}

#[test]
fn mu_sweep_is_identical_for_any_thread_count_and_round_trips() {
    let mut setup = validation_mu_setup();
    setup.grid.v = Range::new(30.0, 50.0, 2);
    let run = |threads| {
        let hooks = Hooks {
            threads: Some(threads),
            ..Hooks::default()
        };
        sweep::run_setup(&setup, &hooks).unwrap()
    };
    let one = run(1);
    assert_eq!(export::to_csv(&one), export::to_csv(&run(2)));
    assert_eq!(export::to_csv(&one), export::to_csv(&run(3)));
    let json = export::to_json(&one);
    let back = export::from_json(&json, "gggv.json").unwrap();
    assert_eq!(back.grid.mu, one.grid.mu);
    assert!(back
        .runs
        .iter()
        .zip(&one.runs)
        .all(|(a, b)| a.target.mu == b.target.mu));
    // gggv sweep --config gggv.json: the same setup, the same CSV.
    let again = Setup::from_text(&json, "gggv.json", None, None).unwrap();
    assert_eq!(again, setup);
    assert_eq!(
        export::to_csv(&sweep::run_setup(&again, &Hooks::default()).unwrap()),
        export::to_csv(&one)
    );
}

/// A planner export holds one μ: a format alone refuses a μ sweep naming grid.mu, and
/// `export_files` writes one set per μ below `mu_<μ>/`, each the bytes of a sweep of that μ
/// alone.
#[test]
fn a_mu_sweep_exports_one_set_per_mu() {
    let mut setup = validation_mu_setup();
    setup.grid.v = Range::new(30.0, 60.0, 4); // MLTS needs 4 speeds
    setup.grid.gz = Range::new(9.81, 12.0, 2); // TUMRT 2 g̃ values
    let result = sweep::run_setup(&setup, &Hooks::default()).unwrap();
    for f in export::Format::ALL {
        let e = f.build(&result).unwrap_err().to_string();
        assert!(e.contains("grid.mu") && e.contains("mu_<μ>/"), "{f}: {e}");
    }
    let files = export::export_files(&result, export::Format::ALL).unwrap();
    for mu in [0.6, 0.8, 1.0] {
        let mut alone = setup.clone();
        alone.grid.mu = Range::single(mu);
        let single = sweep::run_setup(&alone, &Hooks::default()).unwrap();
        assert_eq!(result.at_mu(mu).unwrap(), single);
        let expected = export::export_files(&single, export::Format::ALL).unwrap();
        let prefix = format!("mu_{mu}/");
        let got: Vec<(String, Vec<u8>)> = files
            .iter()
            .filter_map(|(p, b)| Some((p.strip_prefix(&prefix)?.to_string(), b.clone())))
            .collect();
        assert_eq!(got, expected, "μ = {mu}");
    }
    assert_eq!(
        files.len(),
        3 * export::export_files(&result.at_mu(1.0).unwrap(), export::Format::ALL)
            .unwrap()
            .len()
    );
    let e = result.at_mu(0.7).unwrap_err().to_string();
    assert!(e.contains("0.7") && e.contains("0.6"), "{e}");
}

/// MF52 at v = 40, g̃ = 9.81, a_x = 0, 4 ms: the peak a_y rises with μ = λ on all wheels.
#[test]
fn mf52_lateral_limit_rises_with_mu() {
    let mut setup = Setup::from_text("{}", "test", Some("ocd-mf52"), None).unwrap();
    setup.maneuver.dt_s = 0.004;
    setup.grid.v = Range::single(40.0);
    setup.grid.gz = Range::single(9.81);
    setup.grid.ax = Range::single(0.0);
    setup.grid.mu = Range::new(0.6, 1.0, 3);
    let result = sweep::run_setup(&setup, &Hooks::default()).unwrap();
    let ay: Vec<f64> = result
        .runs
        .iter()
        .map(|r| {
            assert!(r.status.is_feasible(), "{r:?}");
            r.ay_corr_mps2.unwrap()
        })
        .collect();
    eprintln!("MF52 a_y,max at μ 0.6, 0.8, 1.0: {ay:?}");
    assert!(ay[0] < ay[1] && ay[1] < ay[2], "{ay:?}");
    // μ = 1 is the model as parametrised: the reference's a_y cosβ, 12.668533 at 1 ms (at
    // 4 ms the step check takes the substeps that bring it there; the reference's plain 4 ms
    // step gives 12.668517, see tests/ocd_qss.rs).
    assert!((result.runs[2].ay_vf_mps2.unwrap() / 12.668533 - 1.0).abs() < 1e-6);
    assert!(ay[0] < 0.8 * ay[2], "{ay:?}");
}

/// μ on one axle (`grid.mu_axles`), MF52 at v = 40, g̃ = 9.81, a_x = 0, 4 ms, μ = 0.8: this
/// car is front-limited, so less front grip keeps it understeering at about the limit of
/// μ on both axles, while less rear grip makes it oversteer.
#[test]
fn mu_on_one_axle_changes_the_balance() {
    use gggv::model::FrictionAxles;
    let limit = |axles: FrictionAxles| {
        let mut setup = Setup::from_text("{}", "test", Some("ocd-mf52"), None).unwrap();
        setup.maneuver.dt_s = 0.004;
        setup.grid.v = Range::single(40.0);
        setup.grid.gz = Range::single(9.81);
        setup.grid.ax = Range::single(0.0);
        setup.grid.mu = Range::single(0.8);
        setup.grid.mu_axles = axles;
        let r = sweep::run_setup(&setup, &Hooks::default()).unwrap().runs[0].clone();
        (r.status, r.ay_corr_mps2.unwrap())
    };
    let (both_status, both) = limit(FrictionAxles::Both);
    let (front_status, front) = limit(FrictionAxles::Front);
    let (rear_status, rear) = limit(FrictionAxles::Rear);
    eprintln!("μ 0.8 on both {both} ({both_status:?}), front {front} ({front_status:?}), rear {rear} ({rear_status:?})");
    assert_eq!(both_status, Status::Understeer);
    assert_eq!(front_status, Status::Understeer);
    assert_eq!(rear_status, Status::Oversteer);
    // The front axle sets the limit: scaling it alone gives μ-on-both's limit within 0.1 %.
    assert!((front / both - 1.0).abs() < 1e-3, "{front} vs {both}");
    // With the rear saturating first the open-loop-stable limit is lower still than the
    // front-limited one of μ on both axles.
    assert!(rear < both, "{rear} vs {both}");
}

/// The validation model has one force circle: μ on one axle is refused at its field.
#[test]
fn validation_refuses_mu_on_one_axle() {
    let mut setup = validation_mu_setup();
    setup.grid.mu_axles = gggv::model::FrictionAxles::Rear;
    let e = sweep::run_setup(&setup, &Hooks::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("grid.mu_axles") && e.contains("both"), "{e}");
}
