//! Adaptive a_x refinement (`--ax-adaptive TOL`): against the validation model's analytic
//! circle a_y,max = √(20² − (a_x + 2)²) compared with the paper's uniform 80-point grid, on
//! the MF52 double-track model against a dense grid, and as a result (order, flags,
//! determinism, exports).

use gggv::export::{self, Format};
use gggv::maneuver::RunResult;
use gggv::setup::{Range, Setup};
use gggv::sweep::{self, Hooks, SweepResult};
use gggv_tests::circle_errors;

/// The validation circle: centre (a_y, a_x) = (0, −d), radius a_max.
const CENTRE_AX: f64 = -2.0;
const RADIUS: f64 = 20.0;

fn slice_setup(mut s: Setup, ax: Range, tol: f64) -> Setup {
    s.grid.v = Range::single(40.0);
    s.grid.gz = Range::single(9.81);
    s.grid.ax = ax;
    s.grid.ax_adaptive_tol_mps2 = tol;
    s
}

fn run(setup: &Setup) -> SweepResult {
    sweep::run_setup(setup, &Hooks::default()).unwrap()
}

/// The envelope of a slice as a polyline in the (a_y, a_x) plane: the feasible points in
/// a_x order, closed down to a_y = 0 at both ends.
fn envelope(runs: &[RunResult]) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = runs
        .iter()
        .filter(|r| r.status.is_feasible())
        .map(|r| (r.ay_corr_mps2.unwrap().abs(), r.target.ax_mps2))
        .collect();
    pts.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    pts.insert(0, (0.0, first.1));
    pts.push((0.0, last.1));
    pts
}

fn segment_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (qx, qy) = (a.0 + t * dx - p.0, a.1 + t * dy - p.1);
    (qx * qx + qy * qy).sqrt()
}

/// The largest distance between the envelope and the half circle a_y ≥ 0 (both ways: every
/// envelope point from the circle, every circle point from the envelope), sampled densely.
fn envelope_circle_distance(poly: &[(f64, f64)]) -> f64 {
    let from_circle = |p: (f64, f64)| {
        let (y, x) = (p.0, p.1 - CENTRE_AX);
        ((y * y + x * x).sqrt() - RADIUS).abs()
    };
    let mut worst: f64 = 0.0;
    for w in poly.windows(2) {
        for k in 0..=200 {
            let t = f64::from(k) / 200.0;
            let p = (
                w[0].0 + t * (w[1].0 - w[0].0),
                w[0].1 + t * (w[1].1 - w[0].1),
            );
            worst = worst.max(from_circle(p));
        }
    }
    for k in 0..=4000 {
        let phi = std::f64::consts::PI * f64::from(k) / 4000.0;
        let c = (RADIUS * libm::sin(phi), CENTRE_AX + RADIUS * libm::cos(phi));
        let d = poly
            .windows(2)
            .map(|w| segment_distance(c, w[0], w[1]))
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(d);
    }
    worst
}

/// |error| of the feasible a_x range's low and high end against the true −22 and 18.
fn end_errors(runs: &[RunResult]) -> (f64, f64) {
    let feasible: Vec<f64> = runs
        .iter()
        .filter(|r| r.status.is_feasible())
        .map(|r| r.target.ax_mps2)
        .collect();
    let lo = feasible.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = feasible.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (
        (lo - (CENTRE_AX - RADIUS)).abs(),
        (hi - (CENTRE_AX + RADIUS)).abs(),
    )
}

/// `--ax -30:20:9 --ax-adaptive 0.5` resolves the circle at least as well as the paper's
/// uniform 80-point grid, in both measures, with at most 32 runs.
#[test]
fn adaptive_validation_slice_beats_the_uniform_80_point_grid() {
    let uniform = run(&slice_setup(
        Setup::default(),
        Range::new(-30.0, 20.0, 80),
        0.0,
    ));
    let adaptive = run(&slice_setup(
        Setup::default(),
        Range::new(-30.0, 20.0, 9),
        0.5,
    ));
    let d_u = envelope_circle_distance(&envelope(&uniform.runs));
    let d_a = envelope_circle_distance(&envelope(&adaptive.runs));
    let (lo_u, hi_u) = end_errors(&uniform.runs);
    let (lo_a, hi_a) = end_errors(&adaptive.runs);
    eprintln!(
        "uniform-80: {} runs, envelope-circle distance {d_u}, end errors {lo_u} / {hi_u}",
        uniform.runs.len()
    );
    eprintln!(
        "adaptive 0.5: {} runs, envelope-circle distance {d_a}, end errors {lo_a} / {hi_a}",
        adaptive.runs.len()
    );
    assert!(adaptive.runs.len() <= 32, "{} runs", adaptive.runs.len());
    assert!(d_a <= d_u, "adaptive {d_a} vs uniform {d_u}");
    assert!(lo_a <= lo_u, "low end: adaptive {lo_a} vs uniform {lo_u}");
    assert!(hi_a <= hi_u, "high end: adaptive {hi_a} vs uniform {hi_u}");
    // Every run, probes included, is on the circle and classified exactly.
    let e = circle_errors(&adaptive.runs, &adaptive.setup.validation);
    assert!(e.misclassified.is_empty(), "{:?}", e.misclassified);
    assert!(e.mean_abs <= 1e-6 && e.max_abs.0 <= 1e-4, "{e:?}");
}

#[test]
fn adaptive_runs_are_sorted_flagged_and_the_coarse_grid_is_kept() {
    let result = run(&slice_setup(
        Setup::default(),
        Range::new(-30.0, 20.0, 9),
        0.5,
    ));
    let coarse = &result.grid.ax;
    assert_eq!(coarse.len(), 10, "9 values and the inserted 0");
    assert!(result
        .runs
        .windows(2)
        .all(|w| w[0].target.ax_mps2 < w[1].target.ax_mps2));
    for r in &result.runs {
        assert_eq!(r.adaptive, !coarse.contains(&r.target.ax_mps2), "{r:?}");
    }
    assert_eq!(
        result.runs.iter().filter(|r| !r.adaptive).count(),
        coarse.len()
    );
    assert_eq!(result.slice_ranges().unwrap(), vec![0..result.runs.len()]);
    let json = export::to_json(&result);
    let flagged = json.matches("\"adaptive\": true").count();
    assert_eq!(flagged, result.runs.len() - coarse.len());
    assert!(json.contains("\"ax_adaptive_tol_mps2\": 0.5"));
    let csv = export::to_csv(&result);
    assert_eq!(csv.lines().count(), result.runs.len() + 1);
    assert_eq!(csv.lines().next(), Some(export::csv_header(false).as_str()));
}

fn multi_slice() -> Setup {
    let mut s = Setup::default();
    s.grid.v = Range::new(30.0, 50.0, 4);
    s.grid.gz = Range::new(9.81, 12.0, 2);
    s.grid.ax = Range::new(-30.0, 20.0, 9);
    s.grid.ax_adaptive_tol_mps2 = 0.5;
    s
}

#[test]
fn adaptive_sweep_is_identical_for_any_thread_count_and_reproducible_from_its_json() {
    let mut setup = multi_slice();
    setup.grid.mu = Range::new(0.7, 1.0, 2);
    let csv = |threads| {
        let hooks = Hooks {
            threads: Some(threads),
            ..Hooks::default()
        };
        export::to_csv(&sweep::run_setup(&setup, &hooks).unwrap())
    };
    let one = csv(1);
    assert_eq!(one, csv(2));
    assert_eq!(one, csv(3));
    let result = run(&setup);
    let ranges = result.slice_ranges().unwrap();
    assert_eq!(ranges.len(), 2 * 2 * 4);
    for (s, range) in ranges.iter().enumerate() {
        for r in &result.runs[range.clone()] {
            let t = result.grid.slice_target(s, r.target.ax_mps2);
            assert_eq!(r.target, t);
        }
    }
    let again = Setup::from_text(&export::to_json(&result), "gggv.json", None, None).unwrap();
    assert_eq!(again, setup);
    assert_eq!(export::to_csv(&run(&again)), one);
}

/// tumrt, ggv-csv and mlts read per-slice point lists and take an adaptive sweep; the
/// reference layout is an array over a fixed a_x axis and refuses it.
#[test]
fn exports_of_an_adaptive_sweep() {
    let result = run(&multi_slice());
    for f in [Format::Tumrt, Format::GgvCsv, Format::Mlts] {
        f.build(&result)
            .unwrap_or_else(|e| panic!("{f} refused an adaptive sweep: {e}"));
    }
    let e = Format::Reference.build(&result).unwrap_err().to_string();
    assert!(
        e.contains("grid.ax_adaptive_tol_mps2") && e.contains("--ax-adaptive"),
        "{e}"
    );
}

/// MF52 (4 ms, v = 40, g̃ = 9.81): the adaptive sweep at TOL = 0.05 finds both ends of the
/// feasible a_x range to within 0.05 m/s² of a dense grid (0.01 m/s² steps) around them.
#[test]
fn mf52_adaptive_ends_match_a_dense_grid() {
    let mut mf52 = Setup::from_text("{}", "test", Some("ocd-mf52"), None).unwrap();
    mf52.maneuver.dt_s = 0.004;
    mf52.grid.insert_zero_ax = false;
    let adaptive = run(&slice_setup(mf52.clone(), Range::new(-30.0, 20.0, 9), 0.05));
    let feasible: Vec<f64> = adaptive
        .runs
        .iter()
        .filter(|r| r.status.is_feasible())
        .map(|r| r.target.ax_mps2)
        .collect();
    let (lo_a, hi_a) = (feasible[0], feasible[feasible.len() - 1]);
    // The dense windows around the ends (each edge of a window is infeasible).
    let dense_end = |ax: Range, low: bool| {
        let r = run(&slice_setup(mf52.clone(), ax, 0.0));
        let edge = if low {
            &r.runs[0]
        } else {
            &r.runs[r.runs.len() - 1]
        };
        assert!(!edge.status.is_feasible(), "window edge {edge:?}");
        let f = r.runs.iter().filter(|r| r.status.is_feasible());
        let ax = f.map(|r| r.target.ax_mps2);
        if low {
            ax.fold(f64::INFINITY, f64::min)
        } else {
            ax.fold(f64::NEG_INFINITY, f64::max)
        }
    };
    // The braking end is where no held δ is steady any more (a_y cosβ ≈ 1 m/s² at −16.0,
    // `no_steady_state` from −16.1, `straight_unstable` from −16.5); before the wheels were
    // watched a locked front-left wheel gave a false "understeer peak" at a_y cosβ 2.8 m/s²
    // down to −16.4 m/s², and before the gain test retried smaller steps the car spiralled
    // out under its 0.001 rad step from −15.94 on.
    let lo_d = dense_end(Range::new(-16.5, -15.5, 101), true);
    let hi_d = dense_end(Range::new(8.0, 9.5, 151), false);
    eprintln!(
        "MF52 ends: adaptive {lo_a} .. {hi_a} ({} runs), dense {lo_d} .. {hi_d}",
        adaptive.runs.len()
    );
    assert!((lo_a - lo_d).abs() <= 0.05, "low end {lo_a} vs {lo_d}");
    assert!((hi_a - hi_d).abs() <= 0.05, "high end {hi_a} vs {hi_d}");
}
