//! The planner grid's corners (planner-grid issue, "What it must show").
//!
//! - (v 10, g̃ 34.3, a_x 0) and (v 90, g̃ 34.3, a_x −10): feasible, and within 1 % of the
//!   largest steady a_y cosβ of a held-steering scan at 0.5 ms (at v = 10 the car holds every
//!   δ up to its steering actuator's 0.3 rad, so that is the scan's top; the `gggv verify` hold:
//!   settled straight running, δ raised, held 60 s, steady when over the last 15 s a_y cosβ
//!   moves less than 0.005 m/s², β less than 5e-4 rad and ψ̇ = a_y / (v cosβ) within
//!   0.01 rad/s), bisected to 2e-4 of δ;
//! - (v 10, g̃ 19.6, a_x 10): infeasible at the traction limit, explained by the model's own
//!   equations: along a slow continuation of straight running at v = 10 m/s, g̃ = 19.6 from
//!   a_x = 0 (a PI speed loop, 0.5 ms, no part of gggv's driver), the Jacobian of the
//!   continuous right-hand side gets an eigenvalue with a positive real part before a_x
//!   reaches 10 m/s²: straight running there is not stable at fixed torque (a wheel-hop mode
//!   of the driven axle at about 23 Hz);
//! - (v 50, g̃ 19.6, a_x −30): within 1 % of the held scan where the search's holds above its
//!   largest steady δ stay undecided;
//! - (v 20, g̃ 24.5, a_x −28): an a_y peak of the ramp just before a braked wheel locks is
//!   not taken as a clean understeer peak; the limit holds from straight running;
//! - the step-size independence on a corner subset: halving the control period and the
//!   integration tolerances moves no feasible limit by more than 0.3 %.
//! - heavy braking at ocd-mf-simple's planner grid: where the braked inner front wheel locks
//!   during a held test, `gggv verify` names it and compares no sliding state with the limit
//!   (v 50, g̃ 19.6, a_x −26: the reported limit is within 1 % of what the car holds with its
//!   wheels rolling; v 30, g̃ 19.6, a_x −18: the reported limit is a state with a locked wheel,
//!   16 % below the rolling one, an open defect of the search, and verify does not confirm it).

use gggv::maneuver::{held_steering, HeldSpec, Status, StopReason, Target};
use gggv::model::ocd::{state, OcdModel};
use gggv::model::{InitialState, Inputs, VehicleModel};
use gggv::setup::{Range, Setup};
use gggv::sweep;
use nalgebra::DMatrix;

fn mf52() -> Setup {
    Setup::from_text("{}", "test", Some("ocd-mf52"), None).unwrap()
}

fn target(v: f64, gz: f64, ax: f64) -> Target {
    Target {
        gz_mps2: gz,
        mu: 1.0,
        v_mps: v,
        ax_mps2: ax,
    }
}

/// The largest steady a_y cosβ of held-steering tests at 0.5 ms around `delta` (a bracket
/// from ±5 % steps, bisected to 2e-4 relative width).
fn held_scan(t: &Target, delta: f64, rate: Option<f64>) -> f64 {
    let mut setup = mf52();
    setup.maneuver.dt_s = 0.0005;
    let model = OcdModel::builtin("ocd-mf52").unwrap();
    let spec = HeldSpec::default();
    let held = |d: f64| {
        let start = std::time::Instant::now();
        let h = held_steering(
            &model,
            t,
            &setup.maneuver,
            &setup.drive,
            &spec.at_rate(d, rate),
            d,
        );
        eprintln!(
            "  held δ = {d:.7}: steady {} a_y cosβ {:.5} ({} steps, {:.1} s)",
            h.steady,
            h.ay_vf_mps2,
            h.steps,
            start.elapsed().as_secs_f64()
        );
        h
    };
    let (mut lo, mut hi) = (delta, delta);
    let mut best = loop {
        let h = held(lo);
        if h.steady {
            break h.ay_vf_mps2;
        }
        hi = lo;
        lo *= 0.95;
    };
    if hi == lo {
        loop {
            hi *= 1.05;
            let h = held(hi);
            if !h.steady || h.ay_vf_mps2 < 0.9 * best {
                break;
            }
            // The steering actuator is at its angle limit (0.3 rad for the built-in sets):
            // a larger request holds the same state.
            if h.ay_vf_mps2 <= best * (1.0 + 1e-9) {
                return best;
            }
            lo = hi;
            best = h.ay_vf_mps2;
        }
    }
    while hi - lo > 2e-4 * hi {
        let mid = 0.5 * (lo + hi);
        let h = held(mid);
        if h.steady && h.ay_vf_mps2 >= 0.9 * best {
            lo = mid;
            best = best.max(h.ay_vf_mps2);
        } else {
            hi = mid;
        }
    }
    best
}

fn corner(v: f64, gz: f64, ax: f64) {
    let t = target(v, gz, ax);
    let (r, _) = sweep::run_single(&mf52(), &t).unwrap();
    assert!(r.status.is_feasible(), "{r:?}");
    let reported = r.ay_vf_mps2.unwrap();
    let delta = r.limit.as_ref().unwrap().delta_rad;
    let scan = held_scan(&t, delta, r.delta_rate_radps);
    let diff = (reported - scan) / scan;
    eprintln!(
        "v {v}, g̃ {gz}, a_x {ax}: reported {reported:.4}, held scan {scan:.4} ({:+.2} %)",
        100.0 * diff
    );
    assert!(diff.abs() < 0.01, "reported {reported}, held scan {scan}");
}

#[test]
fn low_speed_high_load_straight_running_is_feasible_and_right() {
    corner(10.0, 34.3, 0.0);
}

#[test]
fn high_speed_high_load_braking_is_right() {
    corner(90.0, 34.3, -10.0);
}

/// Heavy braking where no hold of the search saw the car leave (the holds above the largest
/// steady δ stay undecided for 30 s): the fold fit through the last steady holds, pinned to
/// the ramp's end, put the limit 5 % above what the car holds (a_y cosβ 6.371 against 6.07).
#[test]
fn a_fold_is_not_extrapolated_past_holds_that_did_not_settle() {
    corner(50.0, 19.6, -30.0);
}

/// A fold between an undecided hold and the δ the car left: the fit through the steady holds,
/// pinned to the left δ, was not credible and the limit was the largest steady hold's,
/// 1.3 % below a state the car holds. Held 300 s from straight running, δ = 0.0049651 rad
/// (the search's undecided hold) is steady at a_y cosβ = 16.064 m/s² and 0.0049662 rad is
/// not; the limit is the fold between them (the √-law through three 300 s holds puts it at
/// 16.091).
#[test]
fn a_fold_beyond_an_undecided_hold_is_not_cut_short() {
    let t = target(70.0, 24.5, -28.0);
    let setup = mf52();
    let (r, _) = sweep::run_single(&setup, &t).unwrap();
    assert_eq!(r.status, Status::Oversteer, "{r:?}");
    let reported = r.ay_vf_mps2.unwrap();
    let model = OcdModel::builtin("ocd-mf52").unwrap();
    let held = |d: f64| {
        let mut spec = HeldSpec::default().at_rate(d, r.delta_rate_radps);
        spec.hold_s = 300.0;
        held_steering(&model, &t, &setup.maneuver, &setup.drive, &spec, d)
    };
    let (below, above) = (held(0.0049651), held(0.0049662));
    eprintln!(
        "reported {reported:.4}; held 300 s: {:.4} (steady {}), {:.4} (steady {})",
        below.ay_vf_mps2, below.steady, above.ay_vf_mps2, above.steady
    );
    assert!(below.steady && !above.steady, "{below:?} {above:?}");
    assert!(
        reported >= below.ay_vf_mps2 * (1.0 - 1e-3) && reported <= below.ay_vf_mps2 * 1.01,
        "reported {reported}, held {}",
        below.ay_vf_mps2
    );
}

/// Heavy braking at low speed: the braked inner front wheel passes its force peak as the turn
/// unloads it and locks just after the ramp's a_y peak (a_y cosβ 11.448 m/s² at δ = 0.09716
/// rad, with the yaw error of a clean peak): that δ, held from straight running, locks the
/// wheel. The limit is the peak of the steady branch: held from straight running at 0.5 ms
/// its δ is steady with every wheel rolling, at the reported a_y cosβ, and no δ within ±2 %
/// holds more.
#[test]
fn a_ramp_peak_where_a_wheel_then_locks_is_not_the_limit() {
    let t = target(20.0, 24.5, -28.0);
    let (r, _) = sweep::run_single(&mf52(), &t).unwrap();
    assert_eq!(r.status, Status::Understeer, "{r:?}");
    let reported = r.ay_vf_mps2.unwrap();
    let delta = r.limit.as_ref().unwrap().delta_rad;
    let mut setup = mf52();
    setup.maneuver.dt_s = 0.0005;
    let model = OcdModel::builtin("ocd-mf52").unwrap();
    let held = |d: f64| {
        let spec = HeldSpec::default().at_rate(d, r.delta_rate_radps);
        held_steering(&model, &t, &setup.maneuver, &setup.drive, &spec, d)
    };
    let h = held(delta);
    eprintln!(
        "reported {reported:.5} at δ = {delta:.6}; held {:.5} (steady {})",
        h.ay_vf_mps2, h.steady
    );
    assert!(h.steady && h.stop.is_none(), "{h:?}");
    assert!(
        ((reported - h.ay_vf_mps2) / h.ay_vf_mps2).abs() < 1e-3,
        "reported {reported}, held {}",
        h.ay_vf_mps2
    );
    for k in [0.98, 1.02] {
        let h = held(k * delta);
        eprintln!("  {k} δ: steady {} a_y cosβ {:.5}", h.steady, h.ay_vf_mps2);
        assert!(
            !h.steady || h.ay_vf_mps2 <= reported * (1.0 + 1e-3),
            "{k} δ holds {} > {reported}",
            h.ay_vf_mps2
        );
    }
}

/// Below 9 m/s the ramp's δ̇ = (1 m/s³)/κ is large (0.128 rad/s at 5 m/s), and its start
/// made the side-slip rate jump: the yaw-error-rate rule fired 40 ms into the ramp, and the
/// search held only below the ramp's end (a_y cosβ 0.052 m/s² at 5 m/s, 0.128 at 8). The car
/// holds every δ up to where its steering actuator stops, and more δ changes nothing: an
/// understeer limit. Held from straight running at 0.5 ms, δ = 1 rad raised in 4 s.
#[test]
fn at_low_speed_the_limit_is_the_steering_limit_the_car_holds() {
    let mut fine = mf52();
    fine.maneuver.dt_s = 0.0005;
    let model = OcdModel::builtin("ocd-mf52").unwrap();
    for v in [5.0, 7.0] {
        let t = target(v, 9.81, 0.0);
        let (r, _) = sweep::run_single(&mf52(), &t).unwrap();
        let reported = r.ay_vf_mps2.unwrap();
        let spec = HeldSpec::default();
        let h = held_steering(&model, &t, &fine.maneuver, &fine.drive, &spec, 1.0);
        eprintln!(
            "v {v}: {:?} {:?} {reported:.5}; held at 1 rad {:.5} (steady {})",
            r.status, r.stop_reason, h.ay_vf_mps2, h.steady
        );
        assert!(h.steady && h.stop.is_none(), "{h:?}");
        assert_eq!(r.status, Status::Understeer, "{r:?}");
        assert!(
            matches!(
                r.stop_reason,
                StopReason::PeakFound | StopReason::SteeringLimit
            ),
            "{r:?}"
        );
        assert!(
            ((reported - h.ay_vf_mps2) / h.ay_vf_mps2).abs() < 1e-3,
            "v {v}: reported {reported}, held {}",
            h.ay_vf_mps2
        );
    }
}

/// A wheel at its force peak at low speed and high load: MF52 at v = 10, g̃ = 34.3,
/// a_x = −30. As the turn tightens, the braked inner front wheel's slip mode loses its damping
/// (a Hopf bifurcation of the wheel with the car) and the car no longer holds its turn: the
/// slip ends on a limit cycle, a_y swinging by metres per second squared. Held from straight
/// running at 0.5 ms in substeps of a tenth of the stable step, the reported largest steady
/// δ is steady, with no growing wheel oscillation, within 1 % of the reported a_y cosβ; 5 %
/// more δ ends on the limit cycle. With upstream's wheel-speed lag (spec §1.4) at 2 ms, 2 %
/// less δ than the limit's already oscillates: that is the lag's, an O(h) error of the step.
#[test]
fn a_wheel_at_its_force_peak_ends_the_turn_by_its_own_oscillation() {
    let t = target(10.0, 34.3, -30.0);
    let (r, _) = sweep::run_single(&mf52(), &t).unwrap();
    assert_eq!(r.status, Status::Oversteer, "{r:?}");
    let limit = r.limit.as_ref().expect("a limit");
    let lo = limit
        .bracket_rad
        .and_then(|b| b[0])
        .expect("a largest steady δ");
    let reported = r.ay_vf_mps2.unwrap();
    let mut fine = mf52();
    fine.maneuver.dt_s = 0.0005;
    fine.maneuver.integration.substep_margin = 0.1;
    let model = OcdModel::builtin("ocd-mf52").unwrap();
    let spec = HeldSpec::default();
    let held = |s: &Setup, delta: f64| {
        let h = held_steering(&model, &t, &s.maneuver, &s.drive, &spec, delta);
        eprintln!(
            "δ {delta:.6}: steady {} a_y cosβ {:.4} moved {:.2e}, wheel growth {:.3}",
            h.steady, h.ay_vf_mps2, h.ay_range_mps2, h.wheel_growth
        );
        h
    };
    let below = held(&fine, lo);
    assert!(below.steady && below.stop.is_none(), "{below:?}");
    assert!(
        (below.ay_vf_mps2 / reported - 1.0).abs() < 0.01,
        "held {} reported {reported}",
        below.ay_vf_mps2
    );
    let above = held(&fine, 1.05 * limit.delta_rad);
    assert!(!above.steady && above.ay_range_mps2 > 1.0, "{above:?}");
    let mut lagged = mf52();
    lagged.maneuver.integration.lagged_wheel_speeds = true;
    let h = held(&lagged, 0.98 * lo);
    assert!(!h.steady && h.ay_range_mps2 > 1.0, "{h:?}");
}

/// Near a flat fold the largest steady δ converges more slowly than verify's 60 s hold:
/// MF52 v = 80, g̃ = 4.9, a_x = −12 (δ ≈ 2e-4 rad) moves more than the tolerances over the
/// last 15 s of 60 s, and held 300 s from straight running it is steady, within 1 % of the
/// reported fold.
#[test]
fn verify_holds_a_flat_fold_longer_before_it_judges() {
    let t = target(80.0, 4.9, -12.0);
    let (result, c) = verify_model("ocd-mf52", &t, |_| {});
    let reported = result.runs[0].ay_vf_mps2.unwrap();
    assert!(c.agrees && c.settled_late, "{}", c.verdict);
    let held = c.held_ay_vf_mps2.unwrap();
    assert!(
        ((held - reported) / reported).abs() < 0.01,
        "{held} {reported}"
    );
}

/// `gggv verify` agrees with the steering limit at 5 m/s, and rejects the limit the ramp's
/// start used to give there (0.0518 m/s² at δ = 0.00664 rad, every hold steady, no δ the car
/// left): twice that δ holds twice the a_y.
#[test]
fn verify_rejects_a_limit_whose_branch_goes_on() {
    let t = target(5.0, 9.81, 0.0);
    let (_, c) = verify_model("ocd-mf52", &t, |_| {});
    assert!(c.agrees, "{}", c.verdict);
    let (_, c) = verify_model("ocd-mf52", &t, |r| {
        let run = &mut r.runs[0];
        let limit = run.limit.as_mut().expect("a limit");
        assert_eq!(limit.method, gggv::maneuver::LimitMethod::StabilitySearch);
        limit.bracket_rad = Some([Some(0.00664), None]);
        limit.delta_rad = 0.00664;
        run.ay_vf_mps2 = Some(0.0518);
    });
    assert!(
        !c.agrees && c.verdict.contains("the branch goes on above the limit"),
        "{}",
        c.verdict
    );
}

/// The largest real part of the eigenvalues of the model's continuous equations at its
/// state, positions and yaw angle left out (they feed nothing back).
fn growth_rate(m: &OcdModel) -> (f64, f64) {
    let x = *m.state();
    let keep: Vec<usize> = (0..state::N)
        .filter(|&i| i != state::X && i != state::Y && i != state::PSI)
        .collect();
    let n = keep.len();
    let mut j = DMatrix::<f64>::zeros(n, n);
    for (c, &i) in keep.iter().enumerate() {
        let h = 1e-7 * x[i].abs().max(1e-3);
        let (mut xp, mut xm) = (x, x);
        xp[i] += h;
        xm[i] -= h;
        let (fp, fm) = (m.derivative(&xp), m.derivative(&xm));
        for (r, &k) in keep.iter().enumerate() {
            j[(r, c)] = (fp[k] - fm[k]) / (2.0 * h);
        }
    }
    j.complex_eigenvalues()
        .iter()
        .map(|e| (e.re, e.im.abs()))
        .fold(
            (f64::NEG_INFINITY, 0.0),
            |m, e| if e.0 > m.0 { e } else { m },
        )
}

#[test]
fn the_traction_limit_at_low_speed_and_high_load_is_the_cars() {
    let t = target(10.0, 19.6, 10.0);
    let (r, _) = sweep::run_single(&mf52(), &t).unwrap();
    assert_eq!(
        (r.status, r.stop_reason),
        (Status::Infeasible, StopReason::TractionLimit),
        "{r:?}"
    );
    // Within seconds of the settle, not at the 300 s time limit.
    assert!(r.simulated_s < 30.0, "ended early: {} s", r.simulated_s);

    // The continuation: straight running at 10 m/s, g̃ = 19.6, a_x rising 0 → 10 over 40 s.
    let mut m = OcdModel::builtin("ocd-mf52").unwrap();
    let (rf, rr) = m.rolling_radii_m();
    let v = 10.0;
    m.reset(&InitialState {
        v_x_mps: v,
        wheel_speed_radps: [v / rf, v / rf, v / rr, v / rr],
    });
    let mass = m.mass_kg();
    let dt = 0.0005;
    let (mut integral, mut time) = (0.0f64, 0.0f64);
    let mut onset = None;
    let mut next = 1.0;
    while time < 40.0 && onset.is_none() {
        let ax = 10.0 * time / 40.0;
        let gz = 9.81 + (19.6 - 9.81) * (time / 3.0).min(1.0);
        let o = m.outputs();
        let e = v - (o.v_x_mps * o.v_x_mps + o.v_y_mps * o.v_y_mps).sqrt();
        integral += e * dt;
        let torque = mass * ax * rr + 1000.0 * e + 800.0 * integral;
        m.set_inputs(&Inputs {
            steering_rad: 0.0,
            wheel_torque_nm: [0.0, 0.0, 0.5 * torque, 0.5 * torque],
            ext_force_x_n: -mass * ax,
            ext_force_z_n: -mass * (gz - 9.81),
        });
        m.step(dt);
        time += dt;
        if time >= next {
            next += 1.0;
            let (re, im) = growth_rate(&m);
            if re > 0.0 {
                onset = Some((ax, im));
            }
        }
    }
    let (ax, im) = onset.expect("straight running stays stable up to a_x = 10");
    eprintln!(
        "straight running unstable from a_x = {ax:.2} m/s² ({:.1} Hz)",
        im / std::f64::consts::TAU
    );
    assert!(ax < 10.0 && im > 0.0, "{ax} {im}");
}

/// Halving the control period and the tolerances of the integration (the substeps' share
/// of the stable step, the step check's error) moves no feasible limit of a corner subset
/// of the 54-run grid by more than 0.3 %.
#[test]
fn limits_do_not_depend_on_the_step() {
    let points = [
        (10.0, 34.3, 0.0),
        (90.0, 34.3, 0.0),
        (50.0, 4.9, 0.0),
        (90.0, 19.6, -10.0),
        // With the step check at 0.05 this limit was 18.44 m/s² at 2 ms and 32.03 at 1 ms.
        (90.0, 34.3, -20.0),
        // With the fold fit pinned to the ramp's end, 5.819 at 2 ms and 5.538 at 1 ms.
        (50.0, 19.6, -30.0),
    ];
    let base = mf52();
    let mut fine = mf52();
    fine.maneuver.dt_s = base.maneuver.dt_s / 2.0;
    fine.maneuver.integration.substep_margin = base.maneuver.integration.substep_margin / 2.0;
    fine.maneuver.integration.step_tol = base.maneuver.integration.step_tol / 2.0;
    for (v, gz, ax) in points {
        let t = target(v, gz, ax);
        let (a, _) = sweep::run_single(&base, &t).unwrap();
        let (b, _) = sweep::run_single(&fine, &t).unwrap();
        assert_eq!(
            a.status.is_feasible(),
            b.status.is_feasible(),
            "{a:?} {b:?}"
        );
        if let (Some(x), Some(y)) = (a.ay_corr_mps2, b.ay_corr_mps2) {
            let d = (x - y) / y;
            eprintln!(
                "v {v}, g̃ {gz}, a_x {ax}: {x:.5} at 2 ms, {y:.5} at 1 ms ({:+.3} %)",
                100.0 * d
            );
            assert!(d.abs() <= 0.003, "{x} {y}");
        }
    }
}

/// The model settled in straight running at `v`, g̃ `gz` and a_x `ax` [m/s², reached over
/// 20 s from 0] by a PI speed loop with the known force fed forward (0.5 ms; no part of
/// gggv's driver), torque split as `setup`'s drive splits it.
fn straight_running(setup: &Setup, name: &str, v: f64, gz: f64, ax: f64) -> OcdModel {
    let mut m = OcdModel::builtin(name).unwrap();
    let radii = m.rolling_radii_m();
    m.reset(&InitialState {
        v_x_mps: v,
        wheel_speed_radps: [v / radii.0, v / radii.0, v / radii.1, v / radii.1],
    });
    let mass = m.mass_kg();
    let dt = 0.0005;
    let (mut integral, mut time) = (0.0f64, 0.0f64);
    while time < 30.0 {
        let a = ax * (time / 20.0).min(1.0);
        let g = 9.81 + (gz - 9.81) * (time / 3.0).min(1.0);
        let o = m.outputs();
        let e = v - (o.v_x_mps * o.v_x_mps + o.v_y_mps * o.v_y_mps).sqrt();
        integral += e * dt;
        let force = mass * a + mass * (2.0 * e + 0.5 * integral);
        m.set_inputs(&Inputs {
            steering_rad: 0.0,
            wheel_torque_nm: setup
                .drive
                .split(setup.drive.torque_for_force(force, radii)),
            ext_force_x_n: -mass * a,
            ext_force_z_n: -mass * (g - 9.81),
        });
        m.step(dt);
        time += dt;
    }
    m
}

/// Braking past the critical speed: ocd-mf-simple at v = 90 m/s, g̃ = 4.9 m/s² (a crest),
/// a_x = −14, and ocd-mf52 at v = 50, g̃ = 9.81, a_x = −17 (on the default 24-run grid):
/// straight running itself is unstable (the forward load transfer makes the car oversteer
/// past its critical speed), so no turn grows from it. gggv says so within seconds (before:
/// the gain test's step left calm, the car settled again and the same step repeated to the
/// time limit, or the car spiralled out and its locking or spinning wheels were named).
/// Checked on the model's own equations: the Jacobian of its continuous right-hand side in
/// that straight running (fixed inputs, no gggv code) has a real eigenvalue with a positive
/// real part (+0.76 and +0.21 1/s), the divergence the gain test saw (at the first point
/// a_y grows as e^(1.0 t) after steps of 1e-4 and 1e-5 rad alike); at a_x = −10 and −13,
/// where gggv finds a limit, every eigenvalue has a negative real part.
#[test]
fn straight_running_past_the_critical_speed_is_unstable_and_said_so() {
    for (name, v, gz, ax, unstable) in [
        ("ocd-mf-simple", 90.0, 4.9, -14.0, true),
        ("ocd-mf-simple", 90.0, 4.9, -10.0, false),
        ("ocd-mf52", 50.0, 9.81, -17.0, true),
        ("ocd-mf52", 50.0, 9.81, -13.0, false),
    ] {
        let setup = Setup::from_text("{}", "test", Some(name), None).unwrap();
        let (r, _) = sweep::run_single(&setup, &target(v, gz, ax)).unwrap();
        let (re, im) = growth_rate(&straight_running(&setup, name, v, gz, ax));
        eprintln!(
            "{name} v {v}, g̃ {gz}, a_x {ax}: {:?} {:?} ({} steps); largest real part {re:.4} 1/s (imaginary {im:.4})",
            r.status, r.stop_reason, r.steps
        );
        if unstable {
            assert_eq!(
                (r.status, r.stop_reason),
                (Status::Infeasible, StopReason::StraightUnstable),
                "{r:?}"
            );
            assert!(r.steps < 20_000, "ended early: {} steps", r.steps);
            assert!(re > 0.1 && im == 0.0, "{re} {im}");
        } else {
            assert!(r.status.is_feasible(), "{r:?}");
            assert!(re < 0.0, "{re} {im}");
        }
    }
}

/// A stable branch detached from the one that grows from straight running: ocd-mf-simple at
/// v = 90 m/s, g̃ = 34.3 m/s², a_x = −18. The search follows the branch from straight
/// running to its fold at a_y cosβ ≈ 65.7 m/s², and `gggv verify` agrees (the largest steady
/// δ holds for 60 s, the smallest δ the car left does not). Held at 10 times that δ, raised in
/// 4 s, the car settles on a second, understeering branch (front slip angles 0.149 rad, beyond
/// the tires' peak; rear 0.079) with 6.5 % more grip, the same at 1 ms: the car holds it, but
/// only when steered into it quickly, across the δ where it leaves the first branch.
/// `gggv verify --detached` reports it and still agrees with the limit. (The example until
/// the step check's tolerance went to 0.0125, v = 80, g̃ = 24.5, a_x = −28, was the 2 ms
/// step's: its "first branch" folded at 4.5 m/s², at 1 ms the branch from straight running
/// goes on to 32.4.)
#[test]
fn a_detached_stable_branch_is_found_and_named() {
    let mut setup = Setup::from_text("{}", "test", Some("ocd-mf-simple"), None).unwrap();
    setup.grid.v = Range::single(90.0);
    setup.grid.gz = Range::single(34.3);
    setup.grid.ax = Range::single(-18.0);
    setup.grid.insert_zero_ax = false;
    let result = sweep::run_setup(&setup, &sweep::Hooks::default()).unwrap();
    let r = &result.runs[0];
    assert!(r.status.is_feasible(), "{r:?}");
    let limit = r.ay_vf_mps2.unwrap();
    let checks = gggv::verify::verify(&result, &HeldSpec::default(), true, &|_, _| {}).unwrap();
    let c = &checks[0];
    let d = c.detached.expect("a detached branch");
    eprintln!("limit {limit:.4}, verify: {}; detached {d:?}", c.verdict);
    assert!(c.agrees, "{}", c.verdict);
    assert!(limit > 60.0 && limit < 70.0, "{limit}");
    assert!(d.ay_vf_mps2 > 1.05 * limit, "{d:?}");
    // Understeering: the front tires far past their peak, the rear not.
    let [front, rear] = d.alpha_rad.expect("slip angles");
    assert!(
        front > 0.12 && rear > 0.0 && rear < 0.6 * front,
        "{front} {rear}"
    );
    // The run itself finds the same branch: a sweep with search.detached_scan records it in
    // gggv.json (the limit unchanged, the scan's holds in the steps), and a single run
    // (`gggv run`, the page's inspector) looks for it without the setting.
    let mut scanning = setup.clone();
    scanning.maneuver.search.detached_scan = true;
    let scanned = sweep::run_setup(&scanning, &sweep::Hooks::default()).unwrap();
    let s = &scanned.runs[0];
    assert_eq!(s.ay_vf_mps2, r.ay_vf_mps2);
    assert!(s.steps > r.steps);
    assert_eq!(s.limit.as_ref().unwrap().detached, Some(d));
    let json = gggv::export::to_json(&scanned);
    assert!(json.contains("\"detached\""));
    let back = gggv::export::from_json(&json, "gggv.json").unwrap();
    assert_eq!(back.runs[0].limit.as_ref().unwrap().detached, Some(d));
    let (single, _) = sweep::run_single(&setup, &r.target).unwrap();
    assert_eq!(single.steps, r.steps);
    assert_eq!(single.limit.as_ref().unwrap().detached, Some(d));
    // Without the setting a sweep's runs carry none.
    assert_eq!(r.limit.as_ref().unwrap().detached, None);
}

/// Held from straight running (δ raised at the run's ramp rate δ̇, held 60 s; the `gggv
/// verify` hold).
fn held_mf_simple(t: &Target, delta: f64, rate: f64) -> gggv::maneuver::Held {
    let setup = Setup::from_text("{}", "test", Some("ocd-mf-simple"), None).unwrap();
    let model = OcdModel::builtin("ocd-mf-simple").unwrap();
    let spec = HeldSpec::default().at_rate(delta, Some(rate));
    let h = held_steering(&model, t, &setup.maneuver, &setup.drive, &spec, delta);
    eprintln!("  held δ = {delta:.9}: {h:?}");
    h
}

/// `gggv verify` of the one run at `t` (ocd-mf-simple): the run and its check.
fn verify_one(t: &Target) -> (gggv::maneuver::RunResult, gggv::verify::RunCheck) {
    let (result, c) = verify_model("ocd-mf-simple", t, |_| {});
    (result.runs[0].clone(), c)
}

/// The sweep of the one point `t` on `model`, and `gggv verify`'s check of its run after
/// `edit` changed the result.
fn verify_model(
    model: &str,
    t: &Target,
    edit: impl FnOnce(&mut sweep::SweepResult),
) -> (sweep::SweepResult, gggv::verify::RunCheck) {
    let mut setup = Setup::from_text("{}", "test", Some(model), None).unwrap();
    setup.grid.v = Range::single(t.v_mps);
    setup.grid.gz = Range::single(t.gz_mps2);
    setup.grid.ax = Range::single(t.ax_mps2);
    setup.grid.insert_zero_ax = false;
    let mut result = sweep::run_setup(&setup, &sweep::Hooks::default()).unwrap();
    edit(&mut result);
    let checks = gggv::verify::verify(&result, &HeldSpec::default(), false, &|_, _| {}).unwrap();
    let c = checks.into_iter().next().expect("one feasible run");
    eprintln!("verify: {}", c.verdict);
    (result, c)
}

/// The front-left wheel: the inner front wheel of these left turns.
const FL_ONLY: [bool; 4] = [true, false, false, false];

/// Under heavy braking the braked inner front wheel sets the fold, and it locks slowly.
/// ocd-mf-simple at v = 50 m/s, g̃ = 19.6 m/s², a_x = −26 m/s²: the run reports a_y cosβ =
/// 22.836 m/s² with the bracket δ = 0.0124683 / 0.0124742 rad (its holds there last 6.5 and
/// 2.3 s). Held from straight running at the run's δ̇ (6.56e-4 rad/s, a 19 s rise), the car
/// follows the search's holds to within 0.01 % of a_y,corr at every δ up to 0.0124563 rad and
/// holds it there for 240 s; at 0.0124683 rad it reaches the run's state (a_y cosβ 22.83), but
/// the front-left wheel's slip creeps from −0.042 to −0.063 while a_y cosβ and β are still,
/// and 17.6 s after the steering reached δ the wheel locks (slip −1; at 1 ms as at 2 ms). The
/// car then settles with that wheel sliding at a_y cosβ = 2.38 m/s², as still as a steady
/// turn, which `gggv verify` used to compare with the limit ("−89.6 %"). The physical numbers:
/// the fold lies between 0.0124563 and 0.0124683 rad, the reported limit is within 1 % above
/// the largest a_y cosβ held with rolling wheels (22.71 at 0.0124558 rad, −0.55 %), and the
/// check never compares a state with a locked wheel with the limit.
#[test]
fn a_braked_front_wheel_that_locks_slowly_is_named_not_compared() {
    let t = target(50.0, 19.6, -26.0);
    let rate = 6.560782e-4;
    let (r, c) = verify_one(&t);
    let reported = r.ay_vf_mps2.unwrap();
    assert!((reported / 22.836 - 1.0).abs() < 0.01, "{reported}");
    // The run's largest steady δ: the wheel locks after the car held the run's state.
    let past = held_mf_simple(&t, 0.012468266, rate);
    assert!(!past.steady, "{past:?}");
    assert_eq!(past.stop, Some(StopReason::BrakeLimit), "{past:?}");
    assert_eq!(past.stop_wheels, FL_ONLY, "{past:?}");
    let after = past.stop_after_raise_s.unwrap();
    assert!(after > 10.0 && after < 25.0, "{after}");
    assert!(
        (past.peak_ay_vf_mps2.unwrap() / reported - 1.0).abs() < 0.01,
        "{past:?}"
    );
    // 0.1 % less δ: the car holds it with rolling wheels, within 1 % of the reported limit.
    let below = held_mf_simple(&t, 0.012455797, rate);
    assert!(below.steady && below.stop.is_none(), "{below:?}");
    let d = below.ay_vf_mps2 / reported - 1.0;
    assert!(d < 0.0 && d > -0.01, "{d}");
    // The check: a steady held a_y it compares is on the branch (within 1 %), never the
    // locked wheel's; where it disagrees, it says which wheel went.
    assert!(
        c.held_ay_vf_mps2
            .is_none_or(|a| (a / reported - 1.0).abs() < 0.01),
        "{c:?}"
    );
    if !c.agrees {
        assert!(
            c.verdict.contains("front-left wheel locks"),
            "{}",
            c.verdict
        );
    }
}

/// A limit that is a state with a locked wheel: ocd-mf-simple at v = 30 m/s, g̃ = 19.6 m/s²,
/// a_x = −18 m/s². Held from straight running at the run's δ̇ (3.11e-3 rad/s), δ = 0.07761 rad
/// holds a_y cosβ = 28.09 m/s² for 60 s with every wheel rolling (front-left slip −0.045); at
/// 0.07856 rad (the search's first hold) the front-left wheel locks 2.5 s after the steering
/// reached δ, and the car settles with it sliding at a_y cosβ = 22.61 m/s², the value the
/// search's hold there took as steady. The run reports 23.66 m/s² (its largest steady δ
/// 0.08170 rad, where the wheel locks 0.1 s after the rise): a state with a locked wheel, 16 %
/// below what the car holds rolling. `gggv verify` agreed with it (its hold slid into the same
/// state); it must not.
#[test]
fn a_limit_with_a_locked_wheel_is_not_confirmed() {
    let t = target(30.0, 19.6, -18.0);
    let rate = 3.114692e-3;
    let rolling = held_mf_simple(&t, 0.07761, rate);
    assert!(rolling.steady && rolling.stop.is_none(), "{rolling:?}");
    assert!(rolling.ay_vf_mps2 > 27.5, "{rolling:?}");
    let locks = held_mf_simple(&t, 0.07856, rate);
    assert_eq!(locks.stop, Some(StopReason::BrakeLimit), "{locks:?}");
    assert_eq!(locks.stop_wheels, FL_ONLY, "{locks:?}");
    assert!(
        locks.peak_ay_vf_mps2.unwrap() > rolling.ay_vf_mps2,
        "{locks:?}"
    );
    let (r, c) = verify_one(&t);
    let reported = r.ay_vf_mps2.unwrap();
    assert!(
        !c.agrees || reported >= (1.0 - 0.01) * rolling.ay_vf_mps2,
        "verify agrees with {reported:.4} m/s², below the rolling {:.4}: {}",
        rolling.ay_vf_mps2,
        c.verdict
    );
}

/// The stability search watches the wheels: a hold whose braked inner front wheel locks is
/// leaving, and one whose wheel slip still creeps is not steady. At v = 30 m/s, g̃ = 19.6
/// m/s², a_x = −18 m/s² the search took a hold whose front-left wheel had locked for steady
/// and reported a_y cosβ = 23.66 m/s², a state with that wheel sliding, where the car holds
/// 28.09 m/s² with every wheel rolling (see [`a_limit_with_a_locked_wheel_is_not_confirmed`]);
/// now the limit lies at or above the rolling state (28.35).
#[test]
fn the_limit_is_not_a_state_with_a_locked_wheel() {
    let t = target(30.0, 19.6, -18.0);
    let setup = Setup::from_text("{}", "test", Some("ocd-mf-simple"), None).unwrap();
    let (r, _) = sweep::run_single(&setup, &t).unwrap();
    let reported = r.ay_vf_mps2.unwrap();
    let rolling = held_mf_simple(&t, 0.07761, 3.114692e-3);
    assert!(rolling.steady, "{rolling:?}");
    assert!(
        reported >= (1.0 - 0.01) * rolling.ay_vf_mps2,
        "reported {reported:.4}, held rolling {:.4}",
        rolling.ay_vf_mps2
    );
}

/// A traction limit: ocd-mf-simple at v = 50 m/s, g̃ = 19.6 m/s², a_x = 20 m/s². The
/// differential splits the drive torque evenly, so the unloaded inner rear wheel sets the
/// limit: the run reports a_y cosβ = 5.742 m/s² at the largest steady δ = 0.0111597 rad,
/// where the search's hold stays at rest with that wheel's slip at 0.062, on its force peak.
/// Raised there from straight running at the run's δ̇ (1.94e-3 rad/s), the speed loop's lag
/// adds torque and the rear-left wheel spins 1.1 s after the steering reached δ; at δ =
/// 0.01113 rad the car holds 5.7225 m/s² (0.35 % below) for 60 s with every wheel rolling. So
/// `gggv verify` confirms the value by its margin hold (0.5 % below on the search's holds)
/// and says the limit is a force limit, naming the wheel.
#[test]
fn a_traction_limit_is_confirmed_just_below_and_named() {
    let t = target(50.0, 19.6, 20.0);
    let rate = 1.9401175e-3;
    let (r, c) = verify_one(&t);
    let reported = r.ay_vf_mps2.unwrap();
    assert!((reported / 5.7424 - 1.0).abs() < 0.01, "{reported}");
    let at = held_mf_simple(&t, 0.0111597, rate);
    assert_eq!(at.stop, Some(StopReason::TractionLimit), "{at:?}");
    assert_eq!(at.stop_wheels, [false, false, true, false], "{at:?}");
    let below = held_mf_simple(&t, 0.01113, rate);
    assert!(below.steady && below.stop.is_none(), "{below:?}");
    let d = below.ay_vf_mps2 / reported - 1.0;
    assert!(d < 0.0 && d > -0.005, "{d}");
    assert!(c.agrees, "{}", c.verdict);
    assert!(c.verdict.contains("at a force limit"), "{}", c.verdict);
    assert!(c.verdict.contains("rear-left wheel spins"), "{}", c.verdict);
    let held = c.held_ay_vf_mps2.unwrap();
    assert!(held < reported && held > (1.0 - 0.01) * reported, "{c:?}");
}

/// A slow creep while the speed loop recovers is not a departure: ocd-mf-simple at v = 90 m/s,
/// g̃ = 34.3 m/s², a_x = −20 m/s². Each hold that steers on from a steady state costs the car
/// a little speed (drag), and while the speed loop wins it back (the error shrinking from 0.04
/// to 0.01 m/s over 3 s) a_y cosβ creeps up by 0.03–0.04 m/s² per 0.25 s, on a branch this
/// steep without slowing down. The search took that for the bottleneck above the fold and
/// reported 61.15 m/s² (four holds "leaving" after 4.2 s each). Held from straight running
/// for 60 s at the run's δ̇, δ = 0.01743 rad is steady at a_y cosβ = 62.91 m/s², and 0.0175
/// rad is not (the car spins and loses its speed): the limit lies between.
#[test]
fn a_creep_while_the_speed_recovers_is_not_leaving() {
    let t = target(90.0, 34.3, -20.0);
    let setup = Setup::from_text("{}", "test", Some("ocd-mf-simple"), None).unwrap();
    let (r, _) = sweep::run_single(&setup, &t).unwrap();
    let reported = r.ay_vf_mps2.unwrap();
    let rate = r.delta_rate_radps.unwrap();
    let steady = held_mf_simple(&t, 0.01743, rate);
    assert!(steady.steady && steady.stop.is_none(), "{steady:?}");
    assert!(steady.ay_vf_mps2 > 62.5, "{steady:?}");
    let past = held_mf_simple(&t, 0.0175, rate);
    assert!(!past.steady, "{past:?}");
    assert!(
        (reported / steady.ay_vf_mps2 - 1.0).abs() < 0.01,
        "reported {reported:.4}, held {:.4}",
        steady.ay_vf_mps2
    );
}
