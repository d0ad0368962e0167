//! The planner export formats, read back from a real validation-model sweep.
//!
//! The validation model has the analytic envelope a_y,max = √(20² − (a_x + 2)²), a circle of
//! radius R = 20 m/s² about a_x = −2, for every v and g̃, so every exported number has a
//! known answer. The grid: v = 30, 40, 50, 60 m/s (four speeds, the fewest the MLTS reader's
//! B-splines accept), g̃ = 9.81 and 12 m/s², and a_x the half-integers −22.5 … 18.5 (step
//! h = 1 m/s²) plus the inserted 0; the circle's ends −22 and 18 fall between grid values, so the feasible runs
//! are a_x = −21.5 … 17.5 (and 0).
//!
//! # How close ρ(α) can be to the circle
//!
//! The export's polygon joins the feasible points (x_i, y_i) by chords and closes to a_y = 0
//! at x_1 = −21.5 and x_n = 17.5. With exact points it is convex and inscribed in the disc,
//! and every point of the circle lies within
//!
//! δ = max(largest chord sagitta R(1 − cos(Δφ/2)), end gaps x_1 + 22 and 18 − x_n)
//!
//! of it (Δφ: the angle a chord subtends at the circle's centre; the arc beyond x_n is within
//! 18 − x_n of the closing edge). If a convex polygon contains the disc of radius r about the
//! origin, a point at distance d outside it lies at most d·|p|/r beyond the boundary point p
//! on its ray (the supporting line at p is at least r from the origin, so it meets the ray
//! at an angle whose cosine is ≥ r/|p|). The sweep's own a_y error ε (measured by the test;
//! about 1e-14 on this grid, at most 1e-4 on the validation tests' grids) moves the polygon by
//! at most ε. Hence, with ρ_max = 22 + ε and r_min the smallest ρ:
//!
//! ρ_circle(α) − (δ + ε)·ρ_max/r_min ≤ ρ(α) ≤ ρ_circle(α) + ε·ρ_max/r_min.
//!
//! With h = 1 the end gaps (0.5) dominate δ: the bound is 0.5·22/17.5 ≈ 0.63 m/s², reached
//! near α = ±π/2, where ρ is the last feasible a_x (17.5 or 21.5) instead of 18 or 22.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::PathBuf;
use std::sync::OnceLock;

use gggv::export::{self, Format};
use gggv::maneuver::{RunResult, Status};
use gggv::setup::{Range, Setup};
use gggv::sweep::{self, Hooks, SweepResult};

/// Grid step of a_x [m/s²].
const H: f64 = 1.0;

fn setup() -> Setup {
    let mut s = Setup::default();
    s.grid.v = Range::new(30.0, 60.0, 4);
    s.grid.gz = Range::new(9.81, 12.0, 2);
    s.grid.ax = Range::new(-22.5, 18.5, 42);
    s
}

/// The sweep, run once for all tests of this file.
fn result() -> &'static SweepResult {
    static RESULT: OnceLock<SweepResult> = OnceLock::new();
    RESULT.get_or_init(|| sweep::run_setup(&setup(), &Hooks::default()).unwrap())
}

fn analytic_ay(ax: f64) -> Option<f64> {
    let f = ax + 2.0;
    (f.abs() <= 20.0).then(|| libm::sqrt(400.0 - f * f))
}

/// ρ of the circle along α: the positive root of t² + 4t·sin α − 396 = 0.
fn circle_rho(alpha: f64) -> f64 {
    let s = libm::sin(alpha);
    -2.0 * s + libm::sqrt(4.0 * s * s + 396.0)
}

/// `numpy.interp`, written out here independently of the crate.
fn np_interp(x: f64, xp: &[f64], fp: &[f64]) -> f64 {
    if x <= xp[0] {
        return fp[0];
    }
    let n = xp.len();
    if x >= xp[n - 1] {
        return fp[n - 1];
    }
    let mut j = 0;
    while xp[j + 1] <= x {
        j += 1;
    }
    (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]) * (x - xp[j]) + fp[j]
}

/// The diamond radius exactly as `gen_diamond_representation.py` writes it.
fn planner_rho_diamond(alpha: f64, p: f64, ax_min: f64, ax_max: f64, ay_max: f64) -> f64 {
    let t = libm::tan(alpha.abs());
    let ay = libm::pow(
        libm::pow(ax_min.abs(), p) / (libm::pow(t, p) + libm::pow(ax_min.abs() / ay_max, p)),
        1.0 / p,
    );
    let ax = ay * t;
    let mut rho = libm::sqrt(ax * ax + ay * ay);
    if alpha > 0.0 {
        let cap = ax_max / libm::sin(alpha);
        if cap < rho {
            rho = cap;
        }
    }
    rho
}

/// Reads an `.npy`, checking `<f8` and C order; returns (shape, data).
fn read_npy(name: &str, bytes: &[u8]) -> (Vec<u64>, Vec<f64>) {
    let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
    assert!(header.contains("'descr': '<f8'"), "{name}: {header}");
    assert!(
        header.contains("'fortran_order': False"),
        "{name}: {header}"
    );
    let npy = npyz::NpyFile::new(bytes).unwrap();
    assert_eq!(npy.dtype().descr(), "'<f8'", "{name}");
    assert_eq!(npy.order(), npyz::Order::C, "{name}");
    let shape = npy.shape().to_vec();
    (shape, npy.into_vec::<f64>().unwrap())
}

fn files(formats: &[Format]) -> Vec<(String, Vec<u8>)> {
    export::export_files(result(), formats).unwrap()
}

fn file<'a>(all: &'a [(String, Vec<u8>)], path: &str) -> &'a [u8] {
    &all.iter()
        .find(|(p, _)| p == path)
        .unwrap_or_else(|| panic!("{path} missing"))
        .1
}

/// The largest |a_y − analytic| of the feasible runs in a frame [m/s²].
fn sweep_error(ay: fn(&RunResult) -> Option<f64>) -> f64 {
    let mut e: f64 = 0.0;
    for r in &result().runs {
        match (analytic_ay(r.target.ax_mps2), r.status.is_feasible()) {
            (Some(want), true) => e = e.max((ay(r).unwrap() - want).abs()),
            (None, false) => {}
            _ => panic!("misclassified run {:?}", r.target),
        }
    }
    e
}

/// `numpy.loadtxt(comments='#', delimiter=',')`: drop everything from `#`, skip blank lines,
/// split on commas; every row must have `cols` numbers.
fn loadtxt(text: &str, cols: usize) -> Vec<Vec<f64>> {
    text.lines()
        .map(|l| l.split('#').next().unwrap().trim())
        .filter(|l| !l.is_empty())
        .map(|l| {
            let row: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            assert_eq!(row.len(), cols, "{l}");
            row
        })
        .collect()
}

#[test]
fn the_sweep_is_the_circle() {
    let r = result();
    assert_eq!(r.grid.ax.len(), 43);
    assert!(r.grid.ax.contains(&0.0));
    let e = sweep_error(|r| r.ay_corr_mps2);
    eprintln!("sweep a_y error: velocity frame {e}");
    assert!(e < 1e-3);
}

#[test]
fn write_exports_writes_exactly_the_documented_layout() {
    let dir = std::env::temp_dir().join(format!("gggv-export-layout-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let written = export::write_exports(result(), Format::ALL, &dir).unwrap();
    let mut want: Vec<PathBuf> = Vec::new();
    for frame in ["velocity_frame", "vehicle_frame"] {
        for f in [
            "v_list.npy",
            "g_list.npy",
            "alpha_list.npy",
            "rho.npy",
            "gg_exponent.npy",
            "ax_min.npy",
            "ax_max.npy",
            "ay_max.npy",
        ] {
            want.push(dir.join("tumrt").join(frame).join(f));
        }
    }
    want.push(dir.join("ggv.csv"));
    want.push(dir.join("ax_max_machines.csv"));
    want.push(dir.join("mlts.csv"));
    for f in [
        "gg_array.npy",
        "v_list.npy",
        "g_list.npy",
        "gggv_results.csv",
    ] {
        want.push(dir.join("reference").join(f));
    }
    assert_eq!(written, want);
    // The files on disk are the in-memory ones, byte for byte.
    let mem = files(Format::ALL);
    assert_eq!(mem.len(), written.len());
    for ((rel, bytes), path) in mem.iter().zip(&written) {
        assert_eq!(&std::fs::read(path).unwrap(), bytes, "{rel}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn exports_are_deterministic_and_formats_are_built_once() {
    let a = files(Format::ALL);
    let b = files(Format::ALL);
    assert_eq!(a, b);
    // Across thread counts as well (the sweep is bit-identical, and so are the files).
    let one = sweep::run_setup(
        &{
            let mut s = setup();
            s.grid.gz = Range::single(9.81);
            s.grid.v = Range::single(30.0);
            s
        },
        &Hooks {
            threads: Some(1),
            ..Hooks::default()
        },
    )
    .unwrap();
    let one = export::export_files(&one, &[Format::Reference]).unwrap();
    let all = files(&[Format::Reference]);
    let csv = |f: &[(String, Vec<u8>)]| {
        String::from_utf8(file(f, "reference/gggv_results.csv").to_vec()).unwrap()
    };
    let (csv_one, csv_all) = (csv(&one), csv(&all));
    let slice: Vec<&str> = csv_all
        .lines()
        .filter(|l| l.starts_with("9.81,30,") || l.starts_with("gt_mps2,"))
        .collect();
    assert_eq!(slice, csv_one.lines().collect::<Vec<_>>());
    let twice = files(&[Format::Mlts, Format::Mlts, Format::GgvCsv]);
    assert_eq!(
        twice.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(),
        ["mlts.csv", "ggv.csv", "ax_max_machines.csv"]
    );
}

/// Reads one frame's set and checks everything the planners' loader relies on.
fn check_tumrt_frame(frame: &str, ay: fn(&RunResult) -> Option<f64>) {
    let all = files(&[Format::Tumrt]);
    let read = |f: &str| read_npy(f, file(&all, &format!("tumrt/{frame}/{f}")));
    let r = result();
    let (nv, ng) = (r.grid.v.len(), r.grid.gz.len());

    let (s, v_list) = read("v_list.npy");
    assert_eq!(s, [nv as u64]);
    assert_eq!(v_list, r.grid.v);
    let (s, g_list) = read("g_list.npy");
    assert_eq!(s, [ng as u64]);
    assert_eq!(g_list, r.grid.gz);
    let (s, alpha) = read("alpha_list.npy");
    assert_eq!(s, [250]);
    assert_eq!((alpha[0], alpha[249]), (-PI, PI));
    let (s, rho) = read("rho.npy");
    assert_eq!(s, [nv as u64, ng as u64, 250]);
    let scalars: Vec<Vec<f64>> = ["gg_exponent.npy", "ax_min.npy", "ax_max.npy", "ay_max.npy"]
        .iter()
        .map(|f| {
            let (s, d) = read(f);
            assert_eq!(s, [nv as u64, ng as u64], "{f}");
            d
        })
        .collect();

    // The loader prepends V = 0 and g̃ = 0 and needs strictly increasing axes (casadi).
    for (name, list) in [("v", &v_list), ("g", &g_list), ("alpha", &alpha)] {
        assert!(list.iter().all(|x| x.is_finite()), "{name}");
        assert!(list.windows(2).all(|w| w[0] < w[1]), "{name}");
    }
    assert!(v_list[0] > 0.0 && g_list[0] > 0.0);
    let mut v0 = vec![0.0];
    v0.extend(&v_list);
    let mut g0 = vec![0.0];
    g0.extend(&g_list);
    assert!(v0.windows(2).all(|w| w[0] < w[1]) && g0.windows(2).all(|w| w[0] < w[1]));
    // It indexes rho_list[0, 1] (the second g̃) to build the g̃ = 0 row.
    assert!(ng >= 2);

    // ρ against the circle, with the bound derived in the module docs.
    let eps = sweep_error(ay);
    let ax_feasible: Vec<f64> = r
        .grid
        .ax
        .iter()
        .copied()
        .filter(|&a| analytic_ay(a).is_some())
        .collect();
    let phi: Vec<f64> = ax_feasible
        .iter()
        .map(|&x| libm::atan2(analytic_ay(x).unwrap(), x + 2.0))
        .collect();
    let mut delta: f64 = (ax_feasible[0] + 22.0).max(18.0 - ax_feasible[ax_feasible.len() - 1]);
    for w in phi.windows(2) {
        delta = delta.max(20.0 * (1.0 - libm::cos((w[0] - w[1]).abs() / 2.0)));
    }
    assert!(delta <= H / 2.0 + 1e-12, "δ {delta}");
    let r_min = rho.iter().fold(f64::INFINITY, |m, &x| m.min(x)) - 0.01;
    let factor = (22.0 + eps) / r_min;
    let (lower, upper) = ((delta + eps) * factor, eps * factor);
    let mut worst: f64 = 0.0;
    let mut worst_mid: f64 = 0.0;
    for (k, &x) in rho.iter().enumerate() {
        let a = alpha[k % 250];
        let want = circle_rho(a);
        assert!(
            x <= want + upper && x >= want - lower,
            "{frame} α {a}: ρ {x} vs {want}"
        );
        worst = worst.max((x - want).abs());
        if a.abs() < 1.0 || a.abs() > PI - 1.0 {
            worst_mid = worst_mid.max((x - want).abs());
        }
    }
    eprintln!(
        "{frame}: max |ρ − ρ_circle| = {worst} (bound {lower}), for |α| < 1 or > π − 1: \
         {worst_mid}; sweep ε = {eps}"
    );

    // The loader's trilinear interpolation (after its prepends) inside the grid.
    let at = |i_v: usize, i_g: usize, i_a: usize| -> f64 {
        // Prepended rows: V = 0 copies the first speed, g̃ = 0 is 1e-3.
        if i_g == 0 {
            return 1e-3;
        }
        let iv = if i_v == 0 { 0 } else { i_v - 1 };
        rho[(iv * ng + (i_g - 1)) * 250 + i_a]
    };
    let (qv, qg, qa) = (40.0, 10.9, 0.3);
    let bracket = |list: &[f64], x: f64| {
        let j = list
            .windows(2)
            .position(|w| w[0] <= x && x <= w[1])
            .unwrap();
        (j, (x - list[j]) / (list[j + 1] - list[j]))
    };
    let ((jv, tv), (jg, tg), (ja, ta)) = (bracket(&v0, qv), bracket(&g0, qg), bracket(&alpha, qa));
    let mut tri = 0.0;
    for (dv, wv) in [(0, 1.0 - tv), (1, tv)] {
        for (dg, wg) in [(0, 1.0 - tg), (1, tg)] {
            for (da, wa) in [(0, 1.0 - ta), (1, ta)] {
                tri += wv * wg * wa * at(jv + dv, jg + dg, ja + da);
            }
        }
    }
    assert!((tri - circle_rho(qa)).abs() < lower + 0.01, "{tri}");

    // The diamond: bounds, ρ_d ≤ ρ at the fit's 200 angles, and tight.
    let fit_angles: Vec<f64> = (0..200)
        .map(|i| -FRAC_PI_2 + i as f64 * (PI / 199.0))
        .collect();
    for s in 0..nv * ng {
        let row = &rho[s * 250..(s + 1) * 250];
        let (p, ax_min, ax_max, ay_max) =
            (scalars[0][s], scalars[1][s], scalars[2][s], scalars[3][s]);
        assert!((1.0..=2.0).contains(&p), "p {p}");
        assert!(ax_min < 0.0 && -ax_min <= np_interp(-FRAC_PI_2, &alpha, row));
        assert!(ax_max >= 0.0 && ax_max <= np_interp(FRAC_PI_2, &alpha, row));
        assert!(ay_max > 0.0 && ay_max <= np_interp(0.0, &alpha, row));
        let mut tight: f64 = 0.0;
        let mut sum = 0.0;
        for &a in &fit_angles {
            let limit = np_interp(a, &alpha, row);
            let d = planner_rho_diamond(a, p, ax_min, ax_max, ay_max);
            assert!(d <= limit, "{frame} slice {s} α {a}: ρ_d {d} > ρ {limit}");
            tight = tight.max(d / limit);
            sum += d * d;
        }
        assert!(tight > 1.0 - 1e-9, "{frame} slice {s}: max ρ_d/ρ = {tight}");
        eprintln!(
            "{frame} slice {s}: p {p}, a_x,min {ax_min}, a_x,max {ax_max}, a_y,max {ay_max}, \
             Σρ_d² {sum}, max ρ_d/ρ = {tight}"
        );
    }
}

#[test]
fn tumrt_velocity_frame_reads_back_as_the_planners_need() {
    check_tumrt_frame("velocity_frame", |r| r.ay_corr_mps2);
}

#[test]
fn tumrt_vehicle_frame_reads_back_as_the_planners_need() {
    check_tumrt_frame("vehicle_frame", |r| r.ay_body_mps2);
}

#[test]
fn ggv_csv_reads_like_loadtxt_with_the_circle_limits() {
    let all = files(&[Format::GgvCsv]);
    let ggv = std::str::from_utf8(file(&all, "ggv.csv")).unwrap();
    let mut lines = ggv.lines();
    assert_eq!(lines.next(), Some("# v_mps,ax_max_mps2,ay_max_mps2"));
    assert!(lines.next().unwrap().contains("gt_mps2 = 9.81"), "{ggv}");
    let rows = loadtxt(ggv, 3);
    assert_eq!(rows.len(), 4);
    let eps = sweep_error(|r| r.ay_corr_mps2);
    for (row, v) in rows.iter().zip([30.0, 40.0, 50.0, 60.0]) {
        assert_eq!(row[0], v);
        assert!(row[1..].iter().all(|&a| (0.0..=50.0).contains(&a)));
        // Braking limit |−22|, to grid accuracy: the most negative feasible a_x is −21.5.
        assert_eq!(row[1], 21.5);
        assert!((row[1] - 22.0).abs() <= H);
        // Largest a_y: at a_x = −1.5 or −2.5, √(20² − 0.5²).
        assert!(
            (row[2] - 20.0).abs() <= 20.0 - libm::sqrt(400.0 - 0.25) + eps,
            "{row:?}"
        );
    }
    let machines = std::str::from_utf8(file(&all, "ax_max_machines.csv")).unwrap();
    assert_eq!(
        machines.lines().next(),
        Some("# v_mps,ax_max_machines_mps2")
    );
    let rows = loadtxt(machines, 2);
    assert_eq!(rows.len(), 4);
    for row in &rows {
        assert!(row[0] >= 0.0 && (0.0..=20.0).contains(&row[1]));
        assert_eq!(row[1], 17.5);
        assert!((row[1] - 18.0).abs() <= H);
    }
}

#[test]
fn mlts_csv_has_ordered_envelopes_per_speed() {
    let all = files(&[Format::Mlts]);
    let csv = std::str::from_utf8(file(&all, "mlts.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("V,ax,ay"));
    let rows: Vec<[f64; 3]> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    for v in [30.0, 40.0, 50.0, 60.0] {
        let pts: Vec<&[f64; 3]> = rows.iter().filter(|r| r[0] == v).collect();
        // 41 feasible runs and the two a_y = 0 ends.
        assert_eq!(pts.len(), 43);
        assert!(pts.iter().all(|r| r[2] >= 0.0));
        let angles: Vec<f64> = pts.iter().map(|r| libm::atan2(r[1], r[2])).collect();
        assert!(angles.windows(2).all(|w| w[0] <= w[1]));
        assert_eq!((pts[0][1], pts[0][2]), (-21.5, 0.0));
        assert_eq!((pts[42][1], pts[42][2]), (17.5, 0.0));
        for r in &pts[1..42] {
            assert!((r[2] - analytic_ay(r[1]).unwrap()).abs() < 1e-3, "{r:?}");
        }
    }
    assert_eq!(rows.len(), 4 * 43);
}

#[test]
fn reference_output_matches_the_runs() {
    let r = result();
    let (ng, nv, nax) = (r.grid.gz.len(), r.grid.v.len(), r.grid.ax.len());
    let all = files(&[Format::Reference]);
    let (shape, gg) = read_npy("gg_array", file(&all, "reference/gg_array.npy"));
    assert_eq!(shape, [ng as u64, nv as u64, nax as u64, 5]);
    let (_, v_list) = read_npy("v_list", file(&all, "reference/v_list.npy"));
    let (_, g_list) = read_npy("g_list", file(&all, "reference/g_list.npy"));
    assert_eq!((v_list, g_list), (r.grid.v.clone(), r.grid.gz.clone()));
    let csv = std::str::from_utf8(file(&all, "reference/gggv_results.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("gt_mps2,v_mps,ax_mps2,ay_max_mps2,ax_unfeasible,ol_unstable,ay_gradient")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), r.runs.len());
    for (i, run) in r.runs.iter().enumerate() {
        let (ig, iv, ia) = (i / (nv * nax), (i / nax) % nv, i % nax);
        let f = &gg[((ig * nv + iv) * nax + ia) * 5..][..5];
        let t = &run.target;
        assert_eq!(f[1], t.ax_mps2);
        assert_eq!(rows[i][..3], [t.gz_mps2, t.v_mps, t.ax_mps2]);
        let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
        for (col, field) in [(3, 0), (4, 2), (5, 3), (6, 4)] {
            assert!(same(rows[i][col], f[field]), "run {i} column {col}");
        }
        match run.status {
            Status::Infeasible => assert_eq!([f[0], f[2], f[3]], [0.0, 1.0, 0.0]),
            Status::Understeer | Status::Oversteer => {
                assert_eq!(f[0], run.ay_vf_mps2.unwrap());
                assert_eq!(f[2], 0.0);
                assert_eq!(f[3], (run.status == Status::Oversteer) as u8 as f64);
                assert_eq!(f[4], run.kappa_mps2_per_rad.unwrap());
            }
            Status::Failed => panic!("no run of the validation sweep fails"),
        }
    }
    // A failed run is NaN, never a valid-looking 0.
    let mut failed = r.clone();
    failed.runs[5].status = Status::Failed;
    failed.runs[5].ay_vf_mps2 = None;
    failed.runs[5].kappa_mps2_per_rad = None;
    let out = export::export_files(&failed, &[Format::Reference]).unwrap();
    let (_, gg) = read_npy("gg_array", file(&out, "reference/gg_array.npy"));
    assert!(gg[25].is_nan() && gg[29].is_nan());
    assert_eq!([gg[27], gg[28]], [0.0, 0.0]);
    let csv = std::str::from_utf8(file(&out, "reference/gggv_results.csv")).unwrap();
    assert!(
        csv.lines().nth(6).unwrap().ends_with(",NaN,0,0,NaN"),
        "{csv}"
    );
}

/// A copy of the sweep with a different grid of the same size, the runs' targets following it.
fn regrid(f: impl FnOnce(&mut SweepResult)) -> SweepResult {
    let mut r = result().clone();
    f(&mut r);
    assert_eq!(r.grid.len(), r.runs.len());
    for i in 0..r.runs.len() {
        r.runs[i].target = r.grid.target(i);
    }
    r
}

fn refusal(r: &SweepResult, format: Format) -> String {
    let dir = std::env::temp_dir().join(format!(
        "gggv-export-refusal-{}-{format}",
        std::process::id()
    ));
    let e = export::write_exports(r, &[format], &dir)
        .unwrap_err()
        .to_string();
    assert!(!dir.exists(), "a refused export wrote {}", dir.display());
    e
}

#[test]
fn grids_that_cannot_make_a_polar_set_are_refused() {
    // One speed: a real sweep.
    let mut s = setup();
    s.grid.v = Range::single(30.0);
    s.grid.ax = Range::new(-10.0, 10.0, 3);
    let one_speed = sweep::run_setup(&s, &Hooks::default()).unwrap();
    let e = refusal(&one_speed, Format::Tumrt);
    assert!(
        e.contains("grid.v") && e.contains("at least 2 speeds"),
        "{e}"
    );

    // One g̃: the loader would index the second one.
    let one_g = {
        let mut r = result().clone();
        r.grid.gz.truncate(1);
        r.runs.truncate(r.grid.len());
        r
    };
    let e = refusal(&one_g, Format::Tumrt);
    assert!(e.contains("grid.gz") && e.contains("at least 2"), "{e}");

    // A slice with no feasible point.
    let mut hole = result().clone();
    let nax = hole.grid.ax.len();
    let nv = hole.grid.v.len();
    for run in &mut hole.runs[nv * nax..(nv + 1) * nax] {
        run.status = Status::Infeasible;
        run.ay_corr_mps2 = None;
        run.ay_body_mps2 = None;
    }
    let e = refusal(&hole, Format::Tumrt);
    assert!(
        e.contains("v = 30 m/s, g̃ = 12 m/s²") && e.contains("no feasible run"),
        "{e}"
    );

    // No braking point: only a_x ≥ 0 feasible.
    let mut no_brake = result().clone();
    for run in &mut no_brake.runs {
        if run.target.ax_mps2 < 0.0 {
            run.status = Status::Infeasible;
        }
    }
    let e = refusal(&no_brake, Format::Tumrt);
    assert!(e.contains("braking"), "{e}");

    // Lists that do not increase, or start at 0.
    let e = refusal(
        &regrid(|r| r.grid.v = vec![60.0, 50.0, 40.0, 30.0]),
        Format::Tumrt,
    );
    assert!(
        e.contains("grid.v") && e.contains("strictly increasing"),
        "{e}"
    );
    let e = refusal(&regrid(|r| r.grid.gz = vec![0.0, 9.81]), Format::Tumrt);
    assert!(e.contains("grid.gz") && e.contains("> 0"), "{e}");
}

#[test]
fn flat_road_formats_refuse_an_empty_slice() {
    let mut hole = result().clone();
    let nax = hole.grid.ax.len();
    for run in &mut hole.runs[..nax] {
        run.status = Status::Infeasible;
    }
    let e = refusal(&hole, Format::GgvCsv);
    assert!(e.contains("v = 30 m/s, g̃ = 9.81 m/s²") && e.contains("no feasible run"));
    let e = refusal(&hole, Format::Mlts);
    assert!(e.contains("v = 30 m/s") && e.contains("at least 3"), "{e}");
    // The other slices do not matter to them: g̃ = 12 is not the flat road.
    let mut far = result().clone();
    let nv = far.grid.v.len();
    for run in &mut far.runs[nv * nax..] {
        run.status = Status::Infeasible;
    }
    assert!(export::export_files(&far, &[Format::GgvCsv, Format::Mlts]).is_ok());
}
