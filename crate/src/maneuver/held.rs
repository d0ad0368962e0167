//! A held-steering test from straight running, for checking a result from outside the
//! stability search (`gggv verify`): the car settles as in a run (external forces, speed
//! controller), then δ rises linearly to the held value and stays; the test reports how much
//! a_y cosβ and β still moved over its last stretch. It shares the plant and the stepping
//! loop with the runs, none of the search's rules.
//!
//! A wheel that locks or spins ends the test, as it ends a run's settle: slip ω r / v_x − 1
//! beyond ±0.5 for 0.2 s ([`super::wheels`]). The state the car slides into then can
//! be as still as a steady turn (ocd-mf-simple, v = 50 m/s, g̃ = 19.6 m/s², a_x = −26 m/s²,
//! δ = 0.012468 rad: the braked inner front wheel's slip creeps from −0.042 to −0.063 over
//! the 17 s the car holds a_y cosβ = 22.84 m/s², then it locks, and the car settles at
//! a_y cosβ = 2.38 m/s² with that wheel sliding, β and a_y still to 1e-14), but it is not the
//! turn the test holds: the test reports where and when the wheel went and the largest
//! a_y cosβ before.

use serde::{Deserialize, Serialize};

use super::drive::{drive, Control, Ctx, Driver};
use super::plant::{Observation, Plant, Recorder};
use super::search::ay_corr;
use super::wheels::{WheelWatch, WHEEL_HOLD_S};
use super::TimeSeries;
use super::{DriveSettings, ManeuverSettings, Phase, StopReason, Target};
use crate::model::VehicleModel;

/// How a held-steering test is run and judged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeldSpec {
    /// δ rises linearly from 0 to the held value over this time [s].
    pub raise_s: f64,
    /// Then it is held this long [s].
    pub hold_s: f64,
    /// Steadiness is judged over the last this long [s].
    pub window_s: f64,
    /// Steady when a_y cosβ moved less than this over the window [m/s²] …
    pub ay_tol_mps2: f64,
    /// … and β less than this [rad].
    pub beta_tol_rad: f64,
    /// Longest wait for the car to settle before the steering rises [s].
    pub settle_max_s: f64,
    /// … and the yaw rate within this of a_y / (v cosβ) [rad/s]: a car in a steady turn has
    /// a_y = v_x ψ̇, whatever model it is (a state that does not is no steady state, e.g. a
    /// spurious fixed point of a step too long for the model).
    pub yaw_err_radps: f64,
    /// … and no wheel's slip oscillation grew by more than this over the window
    /// ([`Held::wheel_growth`]).
    #[serde(default = "wheel_growth_max")]
    pub wheel_growth_max: f64,
}

fn one() -> f64 {
    1.0
}

/// A growth of 1.25 between the window's first and last thirds (10 s apart in a 15 s window):
/// a rate of 0.022 /s. MF52 at v = 10, g̃ = 34.3, a_x = −30, δ = 0.208432 rad (0.5 ms): the
/// braked inner front wheel's slip oscillates with a range of 3e-6 at 20 s, 1.6e-5 at 60 s,
/// 1e-3 at 160 s, growing by 0.042 /s, while a_y cosβ moves by 7e-4 over the last 15 s of
/// 60 s; a little more δ and it ends on a limit cycle, a_y swinging by 5.6 m/s².
fn wheel_growth_max() -> f64 {
    1.25
}

impl Default for HeldSpec {
    /// The planner-grid issue's check: 4 s rise, 60 s hold, judged over the last 15 s with
    /// 0.005 m/s² and 5e-4 rad.
    fn default() -> Self {
        Self {
            raise_s: 4.0,
            hold_s: 60.0,
            window_s: 15.0,
            ay_tol_mps2: 0.005,
            beta_tol_rad: 5e-4,
            settle_max_s: 60.0,
            yaw_err_radps: 0.01,
            wheel_growth_max: wheel_growth_max(),
        }
    }
}

impl HeldSpec {
    /// This spec with δ = `delta_rad` raised no faster than `rate_radps` (a run's ramp
    /// rate, where known): the rise takes the longer of `raise_s` and δ / rate.
    pub fn at_rate(&self, delta_rad: f64, rate_radps: Option<f64>) -> Self {
        let slow = rate_radps
            .filter(|r| r.is_finite() && *r > 0.0)
            .map_or(0.0, |r| delta_rad.abs() / r);
        Self {
            raise_s: self.raise_s.max(slow),
            ..*self
        }
    }
}

/// What a held-steering test found.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Held {
    /// The held steering angle [rad].
    pub delta_rad: f64,
    /// The car settled before the steering rose.
    pub settled: bool,
    /// a_y cosβ and β moved less than the tolerances over the window, and the car kept its
    /// speed.
    pub steady: bool,
    /// a_y cosβ at the last sample [m/s²].
    pub ay_vf_mps2: f64,
    /// a_y,corr at the last sample [m/s²].
    pub ay_corr_mps2: f64,
    /// β at the last sample [rad].
    pub beta_rad: f64,
    /// Range of a_y cosβ over the window [m/s²].
    pub ay_range_mps2: f64,
    /// Range of β over the window [rad].
    pub beta_range_rad: f64,
    /// Largest |ψ̇ − a_y / (v cosβ)| over the window [rad/s].
    pub yaw_err_radps: f64,
    /// How much a wheel's slip oscillation grew over the window: the largest, over the
    /// wheels, ratio of the slip's range in the last third of the window to its range in the
    /// first, where the middle third's lies between them and the last is above noise (1e-7);
    /// 1 where none grew. Near its force peak a wheel's slip mode can lose its damping: the
    /// oscillation starts far below the tolerances on a_y and β and grows for minutes, so a
    /// growth beyond [`HeldSpec::wheel_growth_max`] is not steady.
    #[serde(default = "one")]
    pub wheel_growth: f64,
    /// Model steps of the test.
    pub steps: u64,
    /// Why the test ended before its window (the wheels locked or spun, the speed was lost,
    /// the simulation diverged); `None` when it ran its full length.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop: Option<StopReason>,
    /// When the stop was first seen (a wheel first beyond the slip limit, the speed lost),
    /// from the moment the steering reached δ [s]; negative while it was still rising.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_after_raise_s: Option<f64>,
    /// The wheels that locked or spun (FL, FR, RL, RR), for a stop at the wheels.
    #[serde(default)]
    pub stop_wheels: [bool; 4],
    /// The largest a_y cosβ from the start of the rise to the end of the test [m/s²]: the
    /// turn the car held before it left, for a test that ended early; `None` when the
    /// steering never rose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_ay_vf_mps2: Option<f64>,
    /// The time the steering took to rise [s].
    #[serde(default)]
    pub raise_s: f64,
    /// The mean slip angle of the front and of the rear tires at the last sample [rad], for a
    /// model that reports them (`alpha_FL_rad` … `alpha_RR_rad` among its signals).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha_rad: Option<[f64; 2]>,
}

impl Held {
    /// The test ended at the wheels: one locked or spun.
    pub fn wheel_stopped(&self) -> bool {
        self.stop_wheels.iter().any(|&w| w)
    }
}

/// The mean front and rear slip angles [rad] a model reports among its signals, if it does.
fn axle_slip_angles<M: VehicleModel>(model: &M) -> Option<[f64; 2]> {
    let names = model.signal_names();
    let at = |n: &str| names.iter().position(|x| *x == n);
    let idx = [
        at("alpha_FL_rad")?,
        at("alpha_FR_rad")?,
        at("alpha_RL_rad")?,
        at("alpha_RR_rad")?,
    ];
    let mut out = vec![0.0; names.len()];
    model.signals(&mut out);
    Some([
        0.5 * (out[idx[0]] + out[idx[1]]),
        0.5 * (out[idx[2]] + out[idx[3]]),
    ])
}

/// The test as a [`Driver`].
struct HeldDriver<'a> {
    spec: &'a HeldSpec,
    s: &'a ManeuverSettings,
    delta: f64,
    /// The sample the steering started rising at, once settled.
    start: Option<u64>,
    ay: (f64, f64),
    beta: (f64, f64),
    /// The largest kinematic yaw error over the window [rad/s].
    yaw_err: f64,
    /// The largest a_y cosβ since the steering began to rise.
    peak_ay: f64,
    /// Locked or spinning wheels ([`super::wheels`]).
    wheels: WheelWatch,
    /// Each wheel's slip range (min, max) in each third of the window.
    slip_thirds: [[(f64, f64); 4]; 3],
}

impl HeldDriver<'_> {
    /// [`Held::wheel_growth`] of the window so far.
    fn wheel_growth(&self) -> f64 {
        let [a, b, c] = self.slip_thirds.map(|t| t.map(|(lo, hi)| hi - lo));
        (0..4)
            .filter(|&i| c[i] > 1e-7 && a[i] > 0.0 && a[i] <= b[i] && b[i] <= c[i])
            .map(|i| c[i] / a[i])
            .fold(1.0, f64::max)
    }
}

/// How the test ended: settled, kept its speed, last sample.
struct HeldEnd {
    settled: bool,
    kept: bool,
    last: Observation,
    stop: Option<StopReason>,
    /// The sample the stop was first seen at.
    stop_at: Option<u64>,
    wheels: [bool; 4],
}

impl<M: VehicleModel> Driver<M> for HeldDriver<'_> {
    type Output = HeldEnd;

    fn phase(&self) -> Phase {
        if self.start.is_some() {
            Phase::Hold
        } else {
            Phase::Settle
        }
    }

    fn sample(&mut self, o: &Observation, _plant: &mut Plant<M>) -> Control<HeldEnd> {
        let s = self.s;
        let end = |settled, kept: bool| {
            Control::Done(HeldEnd {
                settled,
                kept,
                last: *o,
                stop: (!kept).then_some(StopReason::SpeedLost),
                stop_at: (!kept).then_some(o.i),
                wheels: [false; 4],
            })
        };
        if let Some((reason, since, wheels)) = self.wheels.watch(o, s.steps(WHEEL_HOLD_S).max(1)) {
            return Control::Done(HeldEnd {
                settled: self.start.is_some(),
                kept: false,
                last: *o,
                stop: Some(reason),
                stop_at: Some(since),
                wheels,
            });
        }
        if o.active && o.speed_err.abs() > s.stop.speed_loss_mps {
            return end(self.start.is_some(), false);
        }
        let Some(start) = self.start else {
            if o.settled {
                self.start = Some(o.i);
                return self.sample(o, _plant);
            }
            if o.i as f64 * s.dt_s > self.spec.settle_max_s {
                return end(false, true);
            }
            return Control::Steer(0.0);
        };
        let t = (o.i - start) as f64 * s.dt_s;
        self.peak_ay = self.peak_ay.max(o.ay_vf);
        let total = self.spec.raise_s + self.spec.hold_s;
        if t >= total - self.spec.window_s {
            let beta = libm::atan(o.q);
            self.ay = (self.ay.0.min(o.ay_vf), self.ay.1.max(o.ay_vf));
            self.beta = (self.beta.0.min(beta), self.beta.1.max(beta));
            self.yaw_err = self.yaw_err.max(o.yaw_err_kin);
            let into = t - (total - self.spec.window_s);
            let third = ((3.0 * into / self.spec.window_s) as usize).min(2);
            for (r, k) in self.slip_thirds[third].iter_mut().zip(o.slip) {
                if k.is_finite() {
                    *r = (r.0.min(k), r.1.max(k));
                }
            }
        }
        if t >= total {
            return end(true, true);
        }
        let share = if self.spec.raise_s > 0.0 {
            ((t + s.dt_s) / self.spec.raise_s).min(1.0)
        } else {
            1.0
        };
        Control::Steer(self.delta * share)
    }

    fn interrupted(&mut self, reason: StopReason, last: &Observation) -> HeldEnd {
        HeldEnd {
            settled: self.start.is_some(),
            kept: false,
            last: *last,
            stop: Some(reason),
            stop_at: Some(last.i),
            wheels: [false; 4],
        }
    }
}

/// Holds δ = `delta_rad` on `model` at `target` from straight running (see the module).
pub fn held_steering<M: VehicleModel>(
    model: &M,
    target: &Target,
    s: &ManeuverSettings,
    drive_settings: &DriveSettings,
    spec: &HeldSpec,
    delta_rad: f64,
) -> Held {
    held_steering_recorded(model, target, s, drive_settings, spec, delta_rad, None)
}

/// [`held_steering`], with every sample of the test recorded into `record` (settle, rise
/// and hold, timed from the test's start).
pub fn held_steering_recorded<M: VehicleModel>(
    model: &M,
    target: &Target,
    s: &ManeuverSettings,
    drive_settings: &DriveSettings,
    spec: &HeldSpec,
    delta_rad: f64,
    record: Option<&mut TimeSeries>,
) -> Held {
    let cx = Ctx {
        s,
        drive: drive_settings,
        ax_target: target.ax_mps2,
        ramp_rate: 0.0,
        cancel: None,
    };
    let mut plant = Plant::new(model.clone(), target, s);
    let mut d = HeldDriver {
        spec,
        s,
        delta: delta_rad,
        start: None,
        ay: (f64::INFINITY, f64::NEG_INFINITY),
        beta: (f64::INFINITY, f64::NEG_INFINITY),
        yaw_err: 0.0,
        peak_ay: f64::NEG_INFINITY,
        wheels: WheelWatch::default(),
        slip_thirds: [[(f64::INFINITY, f64::NEG_INFINITY); 4]; 3],
    };
    let mut rec = record.map(|ts| Recorder::new(ts, &plant.model, 0, 0.0));
    let end = drive(&mut plant, &mut d, &cx, rec.as_mut());
    let (ay_range, beta_range) = (d.ay.1 - d.ay.0, d.beta.1 - d.beta.0);
    let last = end.last;
    Held {
        delta_rad,
        settled: end.settled,
        steady: end.settled
            && end.kept
            && ay_range < spec.ay_tol_mps2
            && beta_range < spec.beta_tol_rad
            && d.yaw_err < spec.yaw_err_radps
            && d.wheel_growth() <= spec.wheel_growth_max,
        ay_vf_mps2: last.ay_vf,
        ay_corr_mps2: ay_corr(last.ay_vf, last.q, target.ax_mps2),
        beta_rad: libm::atan(last.q),
        ay_range_mps2: ay_range,
        beta_range_rad: beta_range,
        yaw_err_radps: d.yaw_err,
        wheel_growth: d.wheel_growth(),
        steps: plant.model_steps,
        stop: end.stop,
        stop_after_raise_s: match (d.start, end.stop_at) {
            (Some(start), Some(at)) => Some((at as f64 - start as f64) * s.dt_s - spec.raise_s),
            _ => None,
        },
        stop_wheels: end.wheels,
        peak_ay_vf_mps2: d.peak_ay.is_finite().then_some(d.peak_ay),
        raise_s: spec.raise_s,
        alpha_rad: axle_slip_angles(&plant.model),
    }
}
