//! An independent held-steering scan of `ocd-mf52` against the default procedure (issue 9,
//! "What it must show": at oversteer points the sweep gives the largest steady a_y·cosβ of a
//! held-steering scan of our own within 2 %).
//!
//! # The held-steering test
//!
//! It uses the driver only as the plain held-steering test, without the stability
//! search: the default procedure's settle (external forces ramped in, the speed PID holding v),
//! then the gain-test phase with its step Δδ = δ rising over 4 s and held until 54 s after the
//! gain test began (`gain_test.read_s`), with the steadiness check off
//! (`gain_test.steady_ay_rate_mps3 = 0`, `gain_test.hold_max_s = 0`) and tolerances so loose
//! (`gain_test.v_tol_mps = 5`, `gain_test.ax_tol_mps2 = 50`) that the test never restarts
//! (5 m/s is also the speed loss that ends a run). After the read the driver would ramp; a
//! `stop.delta_max_rad` of 1e-6 ends that ramp at its first sample (the ramp starts at Δδ), so each
//! run stops right after the hold (its last sample, which the driver marks `stopped`, is the
//! hold's last). Only the hold's samples are judged, here and not by the driver:
//!
//! - the hold lasted its full 54 s (the run did not end in it: speed lost, diverged) and ran
//!   in one piece (no restart of the gain test);
//! - over its last [`WINDOW_S`] a_y·cosβ moved (max − min) by less than [`AY_TOL_MPS2`] and β
//!   by less than [`BETA_TOL_RAD`];
//! - there the car neither spun (|β| < [`BETA_MAX_RAD`], yaw error below [`YAW_ERR_MAX`])
//!   nor lost speed (|v − v_set| < [`SPEED_TOL_MPS`]);
//! - a_y·cosβ at the end is at least [`JUMP_SHARE`] of the hold's largest value (no jump to
//!   another, lower branch of steady states).
//!
//! # The scan
//!
//! A bracket [δ_lo, δ_hi] around the default procedure's limit angle (±5 %) is verified (δ_lo
//! steady, δ_hi not; each end moved outwards by 5 % steps until it is), then bisected to a
//! relative width of [`DELTA_REL_TOL`]. The scan's value is the largest a_y·cosβ at the end of
//! a steady hold; the default procedure's value is a_y·cosβ = `ay_body_mps2`·cos(`beta_rad`) of
//! `sweep::run_single` with the default MF52 settings.
//!
//! Within about 1e-4·δ of the fold a 54 s hold does not decide every δ (a car there still
//! creeps, or drifts for longer before it spins): with 124 s holds the scan's value moves by
//! +0.12 % (v = 30, a_x = −9), +0.35 % (v = 50, a_x = −5) and −0.42 % (v = 30, a_x = 7), well
//! inside the 2 %.

use std::time::Instant;

use gggv::maneuver::{Phase, Status, Target, TimeSeries};
use gggv::setup::Setup;
use gggv::sweep;

/// Integration step [s] (the default sweep's for MF52).
const DT_S: f64 = 0.002;
/// The rise of the held δ [s].
const RISE_S: f64 = 4.0;
/// The whole hold, the rise included [s].
const HOLD_S: f64 = RISE_S + 50.0;
/// The judged window at the end of the hold [s].
const WINDOW_S: f64 = 15.0;
/// Steady: a_y·cosβ moves by less than this over the window [m/s²].
const AY_TOL_MPS2: f64 = 0.01;
/// Steady: β moves by less than this over the window [rad].
const BETA_TOL_RAD: f64 = 1e-3;
/// Spun: |β| beyond this in the window [rad].
const BETA_MAX_RAD: f64 = 0.15;
/// Spun or drifting: the driver's yaw error e beyond this in the window [rad/s].
const YAW_ERR_MAX: f64 = 0.01;
/// Lost speed: |v − v_set| beyond this in the window [m/s].
const SPEED_TOL_MPS: f64 = 0.1;
/// Jumped: a_y·cosβ at the end below this share of the hold's largest value.
const JUMP_SHARE: f64 = 0.9;
/// The bisection stops at this relative width of the bracket of δ.
const DELTA_REL_TOL: f64 = 1e-4;
/// The default procedure must be within this share of the scan.
const REL_TOL: f64 = 0.02;

fn mf52() -> Setup {
    let mut s = Setup::from_text("{}", "test", Some("ocd-mf52"), None).unwrap();
    s.maneuver.dt_s = DT_S;
    s
}

fn target(v: f64, ax: f64) -> Target {
    Target {
        gz_mps2: 9.81,
        mu: 1.0,
        v_mps: v,
        ax_mps2: ax,
    }
}

/// The verdict of one held δ.
#[derive(Clone, Copy, Debug)]
struct Hold {
    delta: f64,
    steady: bool,
    /// Why it is not steady ("steady" when it is).
    why: &'static str,
    /// a_y·cosβ and β at the hold's last sample.
    ay_vf: f64,
    beta: f64,
}

/// Holds δ as a plain gain test of the driver (no stability search) and judges the samples.
fn hold(setup: &Setup, t: &Target, delta: f64) -> Hold {
    let mut s = setup.clone();
    let m = &mut s.maneuver;
    m.search.enabled = false;
    m.gain_test.delta_rad = delta;
    m.gain_test.rise_s = RISE_S;
    m.gain_test.read_s = HOLD_S;
    m.gain_test.hold_max_s = 0.0;
    m.gain_test.steady_ay_rate_mps3 = 0.0;
    m.gain_test.v_tol_mps = 5.0;
    m.gain_test.ax_tol_mps2 = 50.0;
    // The ramp after the read starts at δ > 1e-6 and ends at its first sample.
    m.stop.delta_max_rad = 1e-6;
    // Settle, the hold, and a margin for the wait of a car that drifts after the read.
    m.stop.t_max_s = HOLD_S + 30.0;
    let (r, ts) = sweep::run_single(&s, t).unwrap();
    judge(&ts, t, delta, r.stop_reason.as_str())
}

/// Judges the hold in `ts`; `stop` is why the run ended (the reason of a hold that ended
/// early).
fn judge(ts: &TimeSeries, t: &Target, delta: f64, stop: &'static str) -> Hold {
    let samples = &ts.samples;
    let first = samples.iter().position(|x| x.phase == Phase::StepTest);
    let Some(first) = first else {
        return verdict(delta, false, "no hold", f64::NAN, f64::NAN);
    };
    let mut len = samples[first..]
        .iter()
        .take_while(|x| x.phase == Phase::StepTest)
        .count();
    // A run that ends right after the read marks the hold's last sample `stopped`.
    if samples
        .get(first + len)
        .is_some_and(|x| x.phase == Phase::Stopped)
    {
        len += 1;
    }
    let hold = &samples[first..first + len];
    let restarted = samples[first + len..]
        .iter()
        .any(|x| x.phase == Phase::StepTest);
    let vf = |x: &gggv::maneuver::Sample| x.ay_mps2 * libm::cos(x.beta_rad);
    let last = hold[len - 1];
    let (ay_end, beta_end) = (vf(&last), last.beta_rad);
    let v = |steady, why| verdict(delta, steady, why, ay_end, beta_end);
    if restarted {
        return v(false, "restarted");
    }
    let n_hold = libm::ceil(HOLD_S / DT_S - 1e-9) as usize;
    if len < n_hold {
        return v(false, stop);
    }
    let n_window = libm::ceil(WINDOW_S / DT_S) as usize;
    let window = &hold[len - n_window..];
    let extent = |f: &dyn Fn(&gggv::maneuver::Sample) -> f64| {
        let (lo, hi) = window
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
                (lo.min(y), hi.max(y))
            });
        hi - lo
    };
    let peak = hold.iter().map(vf).fold(f64::NEG_INFINITY, f64::max);
    if window.iter().any(|x| x.beta_rad.abs() > BETA_MAX_RAD) {
        v(false, "spun (beta)")
    } else if window.iter().any(|x| x.yaw_err_radps > YAW_ERR_MAX) {
        v(false, "yaw error")
    } else if window
        .iter()
        .any(|x| (x.v_mps - t.v_mps).abs() > SPEED_TOL_MPS)
    {
        v(false, "lost speed")
    } else if ay_end < JUMP_SHARE * peak {
        v(false, "jumped")
    } else if extent(&vf) >= AY_TOL_MPS2 {
        v(false, "a_y moving")
    } else if extent(&|x| x.beta_rad) >= BETA_TOL_RAD {
        v(false, "beta moving")
    } else {
        v(true, "steady")
    }
}

fn verdict(delta: f64, steady: bool, why: &'static str, ay_vf: f64, beta: f64) -> Hold {
    Hold {
        delta,
        steady,
        why,
        ay_vf,
        beta,
    }
}

/// What the scan found at one point.
#[derive(Debug)]
struct Scan {
    /// Largest a_y·cosβ of a steady hold [m/s²].
    best: f64,
    /// (largest steady δ, smallest not-steady δ) [rad].
    bracket: (f64, f64),
    holds: Vec<Hold>,
}

fn scan(setup: &Setup, t: &Target, delta_guess: f64) -> Scan {
    let mut holds = Vec::new();
    let mut test = |d: f64| {
        let h = hold(setup, t, d);
        holds.push(h);
        h.steady
    };
    let mut lo = 0.95 * delta_guess;
    let mut hi = 1.05 * delta_guess;
    for _ in 0..8 {
        if test(lo) {
            break;
        }
        hi = hi.min(lo);
        lo *= 0.95;
    }
    for _ in 0..8 {
        if !test(hi) {
            break;
        }
        lo = lo.max(hi);
        hi *= 1.05;
    }
    let by_delta = |holds: &[Hold], d: f64| holds.iter().rev().find(|h| h.delta == d).copied();
    assert!(
        by_delta(&holds, lo).is_some_and(|h| h.steady),
        "{t:?}: no steady δ found below {lo}: {holds:#?}"
    );
    assert!(
        by_delta(&holds, hi).is_some_and(|h| !h.steady),
        "{t:?}: no unsteady δ found above {hi}: {holds:#?}"
    );
    while (hi - lo) > DELTA_REL_TOL * lo {
        let mid = 0.5 * (lo + hi);
        let h = hold(setup, t, mid);
        holds.push(h);
        if h.steady {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let best = holds
        .iter()
        .filter(|h| h.steady)
        .map(|h| h.ay_vf)
        .fold(f64::NEG_INFINITY, f64::max);
    Scan {
        best,
        bracket: (lo, hi),
        holds,
    }
}

/// At three oversteer points of the default 2 ms sweep (v = 30, a_x = −9; v = 50, a_x = −5;
/// v = 30, a_x = 7) the default procedure's a_y·cosβ is within 2 % of the scan's largest
/// steady value.
#[test]
fn default_procedure_matches_a_held_steering_scan_at_oversteer_points() {
    let start = Instant::now();
    let setup = mf52();
    let points = [(30.0, -9.0), (30.0, -5.0), (50.0, -5.0), (30.0, 7.0)];
    let rows: Vec<_> = std::thread::scope(|sc| {
        let handles: Vec<_> = points
            .iter()
            .map(|&(v, ax)| {
                let setup = &setup;
                sc.spawn(move || {
                    let t = target(v, ax);
                    let (r, _) = sweep::run_single(setup, &t).unwrap();
                    assert_eq!(r.status, Status::Oversteer, "{t:?}: {r:?}");
                    let qss = r.ay_body_mps2.unwrap() * libm::cos(r.beta_rad.unwrap());
                    let delta = r.limit.as_ref().unwrap().delta_rad;
                    (t, qss, delta, scan(setup, &t, delta))
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let mut failures = Vec::new();
    for (t, qss, delta, sc) in &rows {
        let err = (qss - sc.best) / sc.best;
        eprintln!(
            "v = {}, a_x = {}: QSS a_y·cosβ = {qss:.5} (δ = {delta:.7}), scan {:.5} in \
             [{:.7}, {:.7}], QSS − scan = {:+.3} %",
            t.v_mps,
            t.ax_mps2,
            sc.best,
            sc.bracket.0,
            sc.bracket.1,
            100.0 * err
        );
        for h in &sc.holds {
            eprintln!(
                "    δ = {:.7}: {:<12} a_y·cosβ = {:.5}, β = {:.5}",
                h.delta, h.why, h.ay_vf, h.beta
            );
        }
        if err.abs() > REL_TOL {
            failures.push((t.v_mps, t.ax_mps2, *qss, sc.best));
        }
    }
    eprintln!("held scan: {:.2} s", start.elapsed().as_secs_f64());
    assert!(
        failures.is_empty(),
        "QSS off the scan by more than {} %: {failures:?}",
        100.0 * REL_TOL
    );
}
