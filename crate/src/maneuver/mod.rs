//! One QSS ramp-steer run (paper §II, Algorithm 1; `qss-procedure.md` §2–3).
//!
//! For a target (g̃, v, a_x) the model is driven only through its inputs:
//!
//! 1. **Settle.** The external forces F_x,ext = −m·a_x and F_z,ext = −m·(g̃ − 9.81) ramp in
//!    while a PID on the speed holds v (paper eq. 1).
//! 2. **Gain test.** On a settled car a small steering step Δδ measures κ = Δa_y / Δδ
//!    (paper eq. 2); the ramp rate is δ̇ = (target rate) / κ.
//! 3. **Ramp.** δ rises at δ̇ until the understeer peak (a_y stops rising) or open-loop
//!    instability (the yaw-rate form of |a_y − vψ̇| > ε_th).
//! 4. **Result.** a_y at the limit sample, corrected for side slip:
//!    a_y,corr = a_y cosβ − a_x sinβ (paper eq. 4).
//!
//! A run keeps no state outside this function, so runs never influence each other.

mod filters;
mod pid;
mod settings;

use std::sync::atomic::{AtomicBool, Ordering};

use serde::{Deserialize, Serialize};

pub use filters::MovingMean;
pub use pid::SpeedPid;
pub use settings::{DriveSettings, ManeuverSettings, Procedure, SettleSignal};

use crate::model::{InitialState, Inputs, VehicleModel};

/// Gravity of the model frame [m/s²]; F_z,ext emulates g̃ − G_MPS2.
pub const G_MPS2: f64 = 9.81;

/// One point of the grid: what the run emulates.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// Total vertical acceleration g̃ [m/s²] (9.81 on a flat road; the paper's a_z).
    pub gz_mps2: f64,
    /// Friction scale μ [–]: multiplies the model's grip (the validation model's a_max, the
    /// double-track model's λ on all four wheels); 1 is the model as parametrised. Older
    /// results without it read as 1.
    #[serde(default = "one")]
    pub mu: f64,
    /// Speed held during the run [m/s].
    pub v_mps: f64,
    /// Emulated longitudinal acceleration a_x [m/s²].
    pub ax_mps2: f64,
}

fn one() -> f64 {
    1.0
}

/// How a run ended, as written to the CSV.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The ramp ended at the a_y peak (front-axle saturation) or another limit of the car.
    Understeer,
    /// The ramp ended at open-loop instability (rear-axle saturation).
    Oversteer,
    /// The car never settled at the target v and a_x, or lost its speed: no ramp.
    Infeasible,
    /// Settled, but κ could not be measured, values became non-finite, or the ramp had not
    /// ended at the time limit.
    Failed,
}

impl Status {
    /// The CSV spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Understeer => "understeer",
            Status::Oversteer => "oversteer",
            Status::Infeasible => "infeasible",
            Status::Failed => "failed",
        }
    }

    /// Whether the run found a limit (understeer or oversteer).
    pub fn is_feasible(self) -> bool {
        matches!(self, Status::Understeer | Status::Oversteer)
    }
}

/// Why the run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// a_y had not risen for `no_increase_s`: the peak was found.
    PeakFound,
    /// The yaw error or its rate exceeded its threshold.
    Instability,
    /// The steering request exceeded `delta_max_rad`.
    SteeringLimit,
    /// |v − v_set| exceeded `speed_loss_mps`.
    SpeedLost,
    /// `t_max_s` was reached.
    TimeLimit,
    /// The gain test gave κ ≤ 0 (or not finite).
    KappaNotPositive,
    /// The lateral response to the gain-test step never became steady.
    KappaNotSteady,
    /// The model's outputs became non-finite (the simulation diverged).
    NonFinite,
    /// The model's accelerations passed `diverged_accel_mps2` (the simulation diverged).
    Diverged,
    /// Instability was detected but no ramp sample was stable before it.
    NoStableSample,
    /// The caller cancelled the run.
    Cancelled,
}

impl StopReason {
    /// The snake_case spelling used in JSON and in the time series.
    pub fn as_str(self) -> &'static str {
        match self {
            StopReason::PeakFound => "peak_found",
            StopReason::Instability => "instability",
            StopReason::SteeringLimit => "steering_limit",
            StopReason::SpeedLost => "speed_lost",
            StopReason::TimeLimit => "time_limit",
            StopReason::KappaNotPositive => "kappa_not_positive",
            StopReason::KappaNotSteady => "kappa_not_steady",
            StopReason::NonFinite => "non_finite",
            StopReason::Diverged => "diverged",
            StopReason::NoStableSample => "no_stable_sample",
            StopReason::Cancelled => "cancelled",
        }
    }
}

/// Phase of the manoeuvre a sample belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// External forces ramp in, the PID holds v, δ = 0.
    Settle,
    /// The small steering step Δδ is applied and held; κ is read at its end.
    StepTest,
    /// Reference procedure only: δ back at 0 until a_y has decayed.
    StepReturn,
    /// κ is known; waiting for a settled, calm car to start the ramp.
    WaitRamp,
    /// δ rises at δ̇.
    Ramp,
    /// The run has ended (last sample).
    Stopped,
}

impl Phase {
    /// The snake_case spelling used in the time-series CSV.
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::Settle => "settle",
            Phase::StepTest => "step_test",
            Phase::StepReturn => "step_return",
            Phase::WaitRamp => "wait_ramp",
            Phase::Ramp => "ramp",
            Phase::Stopped => "stopped",
        }
    }
}

/// The outcome of one run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// What was emulated.
    pub target: Target,
    /// How it ended.
    pub status: Status,
    /// Why it stopped.
    pub stop_reason: StopReason,
    /// a_y,corr = a_y cosβ − a_x sinβ at the limit sample [m/s²] (the paper's result).
    pub ay_corr_mps2: Option<f64>,
    /// Body-frame a_y at the limit sample [m/s²], positive in the left turn.
    pub ay_body_mps2: Option<f64>,
    /// a_y cosβ at the limit sample [m/s²] (what the reference reports).
    pub ay_vf_mps2: Option<f64>,
    /// Side-slip angle β = atan(v_y / v_x) at the limit sample [rad].
    pub beta_rad: Option<f64>,
    /// Lateral-acceleration gain κ = Δa_y / Δδ [m/s² per rad].
    pub kappa_mps2_per_rad: Option<f64>,
    /// Ramp steering rate δ̇ = rate / κ [rad/s].
    pub delta_rate_radps: Option<f64>,
    /// Model steps simulated.
    pub steps: u64,
    /// Simulated time [s].
    pub simulated_s: f64,
    /// Whether the run is a probe of the adaptive a_x refinement (`grid.ax_adaptive_tol_mps2`)
    /// rather than a point of the coarse grid. Older results without it read as `false`.
    #[serde(default)]
    pub adaptive: bool,
}

/// One recorded sample of a run's time series.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time of the sample [s].
    pub t_s: f64,
    /// Phase the sample belongs to.
    pub phase: Phase,
    /// Steering request δ sent after this sample [rad].
    pub delta_rad: f64,
    /// Speed √(v_x² + v_y²) [m/s].
    pub v_mps: f64,
    /// Body a_x [m/s²].
    pub ax_mps2: f64,
    /// Body a_y [m/s²].
    pub ay_mps2: f64,
    /// Yaw rate ψ̇ [rad/s].
    pub yaw_rate_radps: f64,
    /// Side-slip angle β [rad].
    pub beta_rad: f64,
    /// Total PID torque sent after this sample [N·m].
    pub torque_nm: f64,
    /// External force along x [N].
    pub ext_force_x_n: f64,
    /// External force along z [N].
    pub ext_force_z_n: f64,
    /// Yaw error e = |mean ψ̇ − mean ψ̇_ss| [rad/s].
    pub yaw_err_radps: f64,
    /// Yaw-error rate ė [rad/s²].
    pub yaw_err_rate_radps2: f64,
}

/// A run's full time series, with the model's extra signals.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    /// Names of the model's extra signals.
    pub signal_names: Vec<String>,
    /// The samples, one per step.
    pub samples: Vec<Sample>,
    /// Extra signals, `signal_names.len()` values per sample, row after row.
    pub signals: Vec<f64>,
}

/// What the run remembers about a candidate limit sample.
#[derive(Clone, Copy, Debug)]
struct LimitSample {
    ay_vf: f64,
    ay_body: f64,
    q: f64,
}

/// What the next step needs of the previous sample.
#[derive(Clone, Copy, Debug)]
struct Previous {
    v: f64,
    ay_vf: f64,
    ay: f64,
    ax: f64,
    yaw_err: f64,
}

impl TimeSeries {
    fn push<M: VehicleModel>(&mut self, model: &M, sample: Sample, buf: &mut [f64]) {
        self.samples.push(sample);
        model.signals(buf);
        self.signals.extend_from_slice(buf);
    }
}

/// Per-step signals derived from the model outputs.
#[derive(Clone, Copy, Debug)]
struct Derived {
    v: f64,
    /// v_y / v_x (tan β).
    q: f64,
    ay_vf: f64,
}

/// Runs the manoeuvre for `target` on `model`.
///
/// `record` receives the full time series when given. `cancel` is polled every few thousand
/// steps; a cancelled run ends with [`StopReason::Cancelled`].
pub fn run<M: VehicleModel>(
    model: &mut M,
    target: &Target,
    s: &ManeuverSettings,
    drive: &DriveSettings,
    mut record: Option<&mut TimeSeries>,
    cancel: Option<&AtomicBool>,
) -> RunResult {
    let dt = s.dt_s;
    let v_set = target.v_mps;
    let (r_front, r_rear) = model.rolling_radii_m();
    let (wf, wr) = (v_set / r_front, v_set / r_rear);
    model.reset(&InitialState {
        v_x_mps: v_set,
        wheel_speed_radps: [wf, wf, wr, wr],
    });
    model.set_friction_scale(target.mu);
    let mass = model.mass_kg();
    let fx_ext_full = -mass * target.ax_mps2;
    let fz_ext_full = -mass * (target.gz_mps2 - G_MPS2);

    let n_mean = s.steps(s.mean_window_s).max(1);
    let wait_pid = s.steps(s.wait_pid_s);
    let wait_ext = s.steps(s.wait_ext_force_s);
    let n_ext_ramp = s.ext_force_ramp_steps(target.ax_mps2, target.gz_mps2);
    let inv_ext_ramp = 1.0 / n_ext_ramp.max(1) as f64;
    let inv_window_dt = 1.0 / (n_mean as f64 * dt);
    let full_ext = wait_ext + n_ext_ramp;
    let n_rise = s.steps(s.step_rise_s).max(1);
    let n_read = s.steps(s.step_read_s);
    let n_return = s.steps(s.step_return_s);
    let n_no_increase = s.steps(s.no_increase_s);
    let max_steps = s.steps(s.t_max_s);

    let mut pid = SpeedPid::new(
        s.pid_kp,
        s.pid_ki,
        s.pid_kd,
        s.torque_min_nm,
        s.torque_max_nm,
    );
    let mut mean_ax = MovingMean::new(n_mean as usize);
    let mut mean_yaw_err = MovingMean::new(n_mean as usize);
    let mut window_v = MovingMean::new(n_mean as usize);
    let mut window_ay = MovingMean::new(n_mean as usize);
    let n_hold_max = s.steps(s.step_hold_max_s);

    if let Some(ts) = record.as_deref_mut() {
        ts.signal_names = model.signal_names().iter().map(|n| n.to_string()).collect();
        ts.samples.clear();
        ts.signals.clear();
    }
    let n_signals = model.signal_names().len();
    let mut signal_buf = vec![0.0; n_signals];

    let mut phase = Phase::Settle;
    let mut phase_start = 0u64;
    let mut ay_at_step_start = 0.0;
    let mut delta = 0.0;
    let mut kappa = None;
    let mut delta_rate = None;
    let mut running_max: Option<LimitSample> = None;
    let mut last_stable: Option<LimitSample> = None;
    let mut no_increase = 0u64;
    let mut prev: Option<Previous> = None;
    let mut steps = 0u64;
    // Feedforward force [N]: −m·a_x,0 + F_x,ext(start), fixed when the PID starts.
    let mut ff_base: Option<f64> = None;

    let outcome: (Status, StopReason, Option<LimitSample>) = loop {
        let i = steps;
        if i % 4096 == 0 && cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            break (Status::Failed, StopReason::Cancelled, None);
        }
        let out = model.outputs();
        let finite = out.v_x_mps.is_finite()
            && out.v_y_mps.is_finite()
            && out.a_x_mps2.is_finite()
            && out.a_y_mps2.is_finite()
            && out.yaw_rate_radps.is_finite();
        if !finite {
            break (Status::Failed, StopReason::NonFinite, None);
        }
        let limit = s.diverged_accel_mps2;
        if limit > 0.0 && (out.a_x_mps2.abs() > limit || out.a_y_mps2.abs() > limit) {
            break (Status::Failed, StopReason::Diverged, None);
        }
        let d = derive(&out);
        let yaw_err_sample = out.yaw_rate_radps - d.ay_vf / d.v;

        // Moving means over the samples [i − N, i): push the previous sample.
        let (mut yaw_err, mut yaw_err_rate, mut ax_mean_valid, mut ax_mean) =
            (0.0, 0.0, false, 0.0);
        let mut ay_rate = f64::INFINITY; // rate of a_y·cosβ over the window [m/s³]
        if let Some(p) = prev {
            let old_err = mean_yaw_err.push(p.yaw_err);
            let old_v = window_v.push(p.v);
            let old_ay = window_ay.push(p.ay_vf);
            mean_ax.push(p.ax);
            if i > n_mean {
                yaw_err = mean_yaw_err.mean().abs();
                yaw_err_rate = (p.yaw_err - old_err).abs() * inv_window_dt;
                ax_mean_valid = true;
                ay_rate = (p.ay_vf - old_ay) * inv_window_dt;
                ax_mean = match s.settle_signal {
                    SettleSignal::Speed => (p.v - old_v) * inv_window_dt,
                    SettleSignal::ModelAx => mean_ax.mean(),
                };
            }
        }

        // External forces, ramped in linearly.
        let ramp_in = if i > wait_ext {
            ((i - wait_ext) as f64 * inv_ext_ramp).min(1.0)
        } else {
            0.0
        };
        let fx_ext = ramp_in * fx_ext_full;
        let fz_ext = ramp_in * fz_ext_full;

        let speed_err = v_set - d.v;
        let within = |v_tol: f64, ax_tol: f64| {
            i > full_ext && speed_err.abs() < v_tol && ax_mean_valid && ax_mean.abs() < ax_tol
        };
        // Strict: gates the start of the gain test and of the ramp.
        let settled = within(s.settle_v_tol_mps, s.settle_ax_tol_mps2);
        // Calm: what the gain test needs to go on (the step itself disturbs a_x a little).
        let calm = within(s.step_test_v_tol_mps, s.step_test_ax_tol_mps2);

        let active = wait_pid == 0 || i > wait_pid;
        if active && speed_err.abs() > s.speed_loss_mps {
            break if phase == Phase::Ramp {
                (Status::Understeer, StopReason::SpeedLost, running_max)
            } else {
                (Status::Infeasible, StopReason::SpeedLost, None)
            };
        }
        if i >= max_steps {
            break match phase {
                Phase::Settle | Phase::StepTest => {
                    (Status::Infeasible, StopReason::TimeLimit, None)
                }
                _ => (Status::Failed, StopReason::TimeLimit, None),
            };
        }

        // Steering logic of the current phase.
        match phase {
            Phase::Settle => {
                delta = 0.0;
                if settled {
                    phase = Phase::StepTest;
                    phase_start = i;
                    ay_at_step_start = d.ay_vf;
                }
            }
            // Restart: κ is only ever read on a settled, calm car.
            Phase::StepTest if !calm => {
                phase = Phase::Settle;
                delta = 0.0;
            }
            _ => {}
        }
        if phase == Phase::StepTest {
            let k = i - phase_start;
            let steady =
                s.step_steady_ay_rate_mps3 <= 0.0 || ay_rate.abs() < s.step_steady_ay_rate_mps3;
            if !steady && k >= n_read + n_hold_max {
                break (Status::Failed, StopReason::KappaNotSteady, None);
            }
            if k >= n_read && steady {
                let measured = (d.ay_vf - ay_at_step_start) / s.step_delta_rad;
                kappa = Some(measured);
                if !(measured.is_finite() && measured > 0.0) {
                    break (Status::Failed, StopReason::KappaNotPositive, None);
                }
                delta_rate = Some(s.target_ay_rate_mps3 / measured);
                phase_start = i;
                (phase, delta) = if s.ramp_from_step {
                    (Phase::WaitRamp, s.step_delta_rad)
                } else {
                    (Phase::StepReturn, 0.0)
                };
            } else {
                delta = s.step_delta_rad * ((k + 1).min(n_rise) as f64 / n_rise as f64);
            }
        }
        if phase == Phase::StepReturn {
            delta = 0.0;
            if settled
                && i - phase_start > n_return.saturating_sub(n_read)
                && d.ay_vf < s.step_return_ay_mps2
            {
                phase = Phase::WaitRamp;
            }
        }
        if phase == Phase::WaitRamp && settled && yaw_err_rate < s.ramp_start_yaw_err_rate {
            phase = Phase::Ramp;
            no_increase = 0;
        }
        if phase == Phase::Ramp {
            let here = LimitSample {
                ay_vf: d.ay_vf,
                ay_body: out.a_y_mps2,
                q: d.q,
            };
            if running_max.is_none_or(|m| here.ay_vf > m.ay_vf) {
                running_max = Some(here);
            }
            if yaw_err_rate < s.yaw_err_rate_stable {
                last_stable = Some(here);
            }
            if yaw_err > s.yaw_err_max || yaw_err_rate > s.yaw_err_rate_detect {
                break match last_stable {
                    Some(ls) => (Status::Oversteer, StopReason::Instability, Some(ls)),
                    None => (Status::Failed, StopReason::NoStableSample, None),
                };
            }
            match prev {
                Some(p) if out.a_y_mps2 > p.ay => no_increase = 0,
                _ => no_increase += 1,
            }
            if no_increase > n_no_increase {
                break (Status::Understeer, StopReason::PeakFound, running_max);
            }
            if delta > s.delta_max_rad {
                break (Status::Understeer, StopReason::SteeringLimit, running_max);
            }
            delta += delta_rate.unwrap_or(0.0) * dt;
        }

        // Speed controller and inputs.
        let torque = if active {
            let bias = if s.pid_feedforward {
                let base = *ff_base.get_or_insert(-mass * out.a_x_mps2 + fx_ext);
                drive.torque_for_force(base - fx_ext, (r_front, r_rear))
            } else {
                0.0
            };
            pid.update(speed_err, dt, bias)
        } else {
            0.0
        };
        let steer = if active { delta } else { 0.0 };
        model.set_inputs(&Inputs {
            steering_rad: steer,
            wheel_torque_nm: drive.split(torque),
            ext_force_x_n: fx_ext,
            ext_force_z_n: fz_ext,
        });

        if let Some(ts) = record.as_deref_mut() {
            let sample = Sample {
                t_s: i as f64 * dt,
                phase,
                delta_rad: steer,
                v_mps: d.v,
                ax_mps2: out.a_x_mps2,
                ay_mps2: out.a_y_mps2,
                yaw_rate_radps: out.yaw_rate_radps,
                beta_rad: libm::atan(d.q),
                torque_nm: torque,
                ext_force_x_n: fx_ext,
                ext_force_z_n: fz_ext,
                yaw_err_radps: yaw_err,
                yaw_err_rate_radps2: yaw_err_rate,
            };
            ts.push(model, sample, &mut signal_buf);
        }

        prev = Some(Previous {
            v: d.v,
            ay_vf: d.ay_vf,
            ay: out.a_y_mps2,
            ax: out.a_x_mps2,
            yaw_err: yaw_err_sample,
        });
        model.step(dt);
        steps += 1;
    };

    let (status, stop_reason, limit) = outcome;
    if let Some(ts) = record {
        if let Some(last) = ts.samples.last_mut() {
            last.phase = Phase::Stopped;
        }
    }
    let limit = if status.is_feasible() { limit } else { None };
    let limit = limit.map(|l| LimitSample {
        ay_vf: crate::num::max0(l.ay_vf),
        ..l
    });
    let ay_corr = limit.map(|l| {
        // sin β = q / √(1 + q²) with q = tan β: no trigonometric call needed.
        let sin_beta = l.q / (1.0 + l.q * l.q).sqrt();
        l.ay_vf - target.ax_mps2 * sin_beta
    });
    RunResult {
        target: *target,
        status: if limit.is_none() && status.is_feasible() {
            Status::Failed
        } else {
            status
        },
        stop_reason,
        ay_corr_mps2: ay_corr,
        ay_body_mps2: limit.map(|l| l.ay_body),
        ay_vf_mps2: limit.map(|l| l.ay_vf),
        beta_rad: limit.map(|l| libm::atan(l.q)),
        kappa_mps2_per_rad: kappa,
        delta_rate_radps: delta_rate,
        steps,
        simulated_s: steps as f64 * dt,
        adaptive: false,
    }
}

/// β-related signals from the outputs: v = √(v_x² + v_y²), tan β and a_y cosβ with
/// cos(atan q) = 1/√(1 + q²).
#[inline]
fn derive(out: &crate::model::Outputs) -> Derived {
    let v = (out.v_x_mps * out.v_x_mps + out.v_y_mps * out.v_y_mps).sqrt();
    let q = if out.v_x_mps != 0.0 {
        out.v_y_mps / out.v_x_mps
    } else {
        0.0
    };
    let ay_vf = out.a_y_mps2 / (1.0 + q * q).sqrt();
    Derived { v, q, ay_vf }
}
