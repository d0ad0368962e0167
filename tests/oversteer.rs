//! Oversteer detection on a model defined here, outside the crate: the driver needs nothing
//! but the black-box trait.
//!
//! The model is a point mass with a kinematic lateral acceleration a_y = v² tan δ / l (never
//! saturating, so there is no understeer peak) and an extra yaw mode w that is exactly zero
//! below a_crit and grows unstably above it: ψ̇ = a_y / v + w, ẇ = λ·w + k·max(0, a_y − a_crit).
//! The open-loop-stable limit is therefore a_crit.

use gggv::integrate::dormand_prince_step;
use gggv::maneuver::{self, DriveSettings, ManeuverSettings, Status, StopReason, Target};
use gggv::model::{InitialState, Inputs, Outputs, VehicleModel};
use gggv::num::max0;
use nalgebra::Vector2;

#[derive(Clone)]
struct SpinningPointMass {
    a_crit: f64,
    state: Vector2<f64>, // (v, w)
    inputs: Inputs,
    out: Outputs,
}

const MASS: f64 = 800.0;
const RADIUS: f64 = 0.3;
const WHEELBASE: f64 = 3.0;
const LAMBDA: f64 = 2.0;
const K: f64 = 1.0;
const DRAG: f64 = 1.0; // m/s²

impl SpinningPointMass {
    fn new(a_crit: f64) -> Self {
        Self {
            a_crit,
            state: Vector2::zeros(),
            inputs: Inputs::default(),
            out: Outputs::default(),
        }
    }
    fn lateral(&self, v: f64) -> f64 {
        v * v * libm::tan(self.inputs.steering_rad) / WHEELBASE
    }
    fn derivative(&self, s: &Vector2<f64>) -> Vector2<f64> {
        let t: f64 = self.inputs.wheel_torque_nm.iter().sum();
        let v_dot = (t / RADIUS + self.inputs.ext_force_x_n) / MASS - DRAG;
        let w_dot = LAMBDA * s[1] + K * max0(self.lateral(s[0]) - self.a_crit);
        Vector2::new(v_dot, w_dot)
    }
}

impl VehicleModel for SpinningPointMass {
    fn mass_kg(&self) -> f64 {
        MASS
    }
    fn rolling_radii_m(&self) -> (f64, f64) {
        (RADIUS, RADIUS)
    }
    fn reset(&mut self, initial: &InitialState) {
        self.state = Vector2::new(initial.v_x_mps, 0.0);
        self.inputs = Inputs::default();
        self.out = Outputs {
            v_x_mps: initial.v_x_mps,
            a_x_mps2: -DRAG,
            ..Outputs::default()
        };
    }
    fn set_inputs(&mut self, inputs: &Inputs) {
        self.inputs = *inputs;
    }
    fn step(&mut self, dt_s: f64) {
        let before = self.derivative(&self.state);
        let mut s = self.state;
        dormand_prince_step(&mut s, dt_s, |x| self.derivative(x));
        self.state = s;
        let a_y = self.lateral(s[0]);
        self.out = Outputs {
            v_x_mps: s[0],
            v_y_mps: 0.0,
            a_x_mps2: before[0],
            a_y_mps2: a_y,
            yaw_rate_radps: a_y / s[0] + s[1],
        };
    }
    fn outputs(&self) -> Outputs {
        self.out
    }
}

#[test]
fn the_limit_is_where_the_yaw_mode_starts_to_diverge() {
    for a_crit in [6.0, 11.0] {
        let mut model = SpinningPointMass::new(a_crit);
        let target = Target {
            gz_mps2: 9.81,
            mu: 1.0,
            v_mps: 30.0,
            ax_mps2: -3.0,
        };
        let r = maneuver::run_target(
            &mut model,
            &target,
            &ManeuverSettings::default(),
            &DriveSettings::default(),
            None,
            None,
        );
        assert_eq!(r.status, Status::Oversteer, "{r:?}");
        assert_eq!(r.stop_reason, StopReason::Instability);
        let ay = r.ay_corr_mps2.unwrap();
        // ė is a difference of 0.15 s moving means, so it lags the instability by half a
        // window (0.075 s, i.e. 0.075 m/s² of ramp at 1 m/s³); the stable threshold
        // ė < 0.02 rad/s² adds 0.02 s at k = 1: the limit lies within 0.1 m/s² above a_crit.
        assert!(
            ay >= a_crit && ay <= a_crit + 0.1,
            "a_crit {a_crit}: limit {ay}"
        );
        // The result never comes from after the instability: the ramp stopped close behind.
        assert!(r.simulated_s < 60.0);
    }
}

/// `--procedure reference` scores the ramp as the reference does (`qss-procedure.md` §3,
/// step 5): the ramp stops on ė > 0.1 rad/s² alone, and a run is flagged oversteer only if
/// e > 0.1 rad/s at some ramp sample. Here the yaw mode grows as e^{2t}, so ė = 2e passes 0.1
/// while e is still 0.05: the run is not flagged, and its result is the running maximum of
/// a_y·cosβ over the ramp, read here from the recorded samples, past a_crit.
#[test]
fn the_reference_scores_an_unflagged_ramp_by_its_running_maximum() {
    let a_crit = 6.0;
    let mut model = SpinningPointMass::new(a_crit);
    let target = Target {
        gz_mps2: 9.81,
        mu: 1.0,
        v_mps: 30.0,
        ax_mps2: 0.0,
    };
    let mut ts = maneuver::TimeSeries::default();
    let r = maneuver::run_target(
        &mut model,
        &target,
        &ManeuverSettings::reference(),
        &DriveSettings::default(),
        Some(&mut ts),
        None,
    );
    assert_eq!(r.status, Status::Understeer, "{r:?}");
    assert_eq!(r.stop_reason, StopReason::Instability);
    let ramp: Vec<_> = ts
        .samples
        .iter()
        .filter(|s| matches!(s.phase, maneuver::Phase::Ramp | maneuver::Phase::Stopped))
        .collect();
    let max_e = ramp.iter().map(|s| s.yaw_err_radps).fold(0.0, f64::max);
    assert!(max_e <= 0.1, "e reached {max_e}: the run would be flagged");
    // β = 0 for this model, so a_y·cosβ = a_y. The result is the running maximum over the
    // ramp, the stopping sample (which is not recorded) included: at least the recorded
    // samples' maximum, and at most one step of the 1 m/s³ ramp (4 ms) above it, past a_crit.
    let recorded_max = ramp.iter().map(|s| s.ay_mps2).fold(f64::MIN, f64::max);
    let ay = r.ay_vf_mps2.unwrap();
    assert!(
        ay >= recorded_max && ay - recorded_max < 0.01,
        "{ay} vs {recorded_max}"
    );
    assert!(ay > a_crit, "{ay}");
}
