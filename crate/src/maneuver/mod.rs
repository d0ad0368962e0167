//! One QSS ramp-steer run (paper §II, Algorithm 1; `qss-procedure.md` §2–3).
//!
//! For a target (g̃, v, a_x) the model is driven only through its inputs:
//!
//! 1. **Settle.** The external forces F_x,ext = −m·a_x and F_z,ext = −m·(g̃ − 9.81) ramp in
//!    while a PID on the speed holds v (paper eq. 1).
//! 2. **Gain test.** On a settled car a small steering step Δδ measures κ = Δa_y / Δδ
//!    (paper eq. 2); the ramp rate is δ̇ = (target rate) / κ.
//! 3. **Ramp.** δ rises at δ̇ until the understeer peak (a_y stops rising) or open-loop
//!    instability (the yaw-rate form of |a_y − vψ̇| > ε_th). States are saved on the way.
//! 4. **Stability search** (gggv). Unless the ramp ended at a clean understeer peak, held
//!    steering tests from the saved states find the largest a_y the car holds with the
//!    steering fixed: the ramp overshoots a fold of the steady states (`search.rs`).
//! 5. **Result.** a_y at the limit, corrected for side slip:
//!    a_y,corr = a_y cosβ − a_x sinβ (paper eq. 4).
//!
//! Each phase is a small type with its own stop rules; the loop in [`run`] only steps the
//! model ([`plant::Plant`]) and hands each sample to the current phase. A run keeps no state
//! outside this function, so runs never influence each other.

mod filters;
mod phases;
mod pid;
mod plant;
mod search;
mod settings;
mod steady;

use std::sync::atomic::AtomicBool;

use serde::{Deserialize, Serialize};

pub use filters::MovingMean;
pub use pid::SpeedPid;
pub use search::{HoldTest, Verdict};
pub use settings::{
    DriveSettings, HoldSettings, ManeuverSettings, Procedure, Scoring, SettleSignal,
};

use crate::model::VehicleModel;
pub use crate::model::G_MPS2;
use crate::num::max0;
use phases::{Counts, GainStep, GainTest, LimitSample, Ramp, RampEnd, Signals};
use plant::{Plant, Recorder};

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
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    Serialize,
    Deserialize,
    strum::IntoStaticStr,
    strum::VariantNames,
    strum::VariantArray,
    strum::EnumCount,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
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
    /// The CSV spelling (serde's, from the one name table of the derives).
    pub fn as_str(self) -> &'static str {
        self.into()
    }

    /// Whether the run found a limit (understeer or oversteer).
    pub fn is_feasible(self) -> bool {
        matches!(self, Status::Understeer | Status::Oversteer)
    }
}

/// Why the run stopped.
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Serialize,
    Deserialize,
    strum::IntoStaticStr,
    strum::VariantNames,
    strum::VariantArray,
    strum::EnumCount,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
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
    /// The stability search found no steering angle the car holds steadily.
    NoSteadyState,
}

impl StopReason {
    /// The snake_case spelling used in JSON and in the time series (serde's).
    pub fn as_str(self) -> &'static str {
        self.into()
    }
}

/// Phase of the manoeuvre a sample belongs to.
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Serialize,
    Deserialize,
    strum::IntoStaticStr,
    strum::VariantNames,
    strum::VariantArray,
    strum::EnumCount,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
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
    /// A held-steering test of the stability search (in [`TimeSeries::holds`]).
    Hold,
}

impl Phase {
    /// The snake_case spelling used in the time-series CSV (serde's).
    pub fn as_str(self) -> &'static str {
        self.into()
    }
}

/// How the limit of a run was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitMethod {
    /// The ramp's a_y peak, with a steady car there (a clean understeer peak): its value.
    RampPeak,
    /// The ramp's last stable sample before the instability (no stability search).
    RampLastStable,
    /// The reference's scoring of the ramp (`Scoring::Reference`).
    RampReference,
    /// The largest a_y of a steady held-steering test (`search.rs`).
    StabilitySearch,
}

/// How the limit was found: written to `gggv.json` (not to the CSV).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LimitDetail {
    /// Ramp peak, ramp scoring or stability search.
    pub method: LimitMethod,
    /// Steering angle of the limit [rad].
    pub delta_rad: f64,
    /// What the ramp alone gave: a_y,corr at its limit sample [m/s²].
    pub ramp_ay_corr_mps2: f64,
    /// The ramp's steering angle at that sample [rad].
    pub ramp_delta_rad: f64,
    /// Largest steady and smallest not-steady held δ [rad] (stability search only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bracket_rad: Option<[Option<f64>; 2]>,
    /// The fold (δ_f [rad], a_y cosβ [m/s²]) fitted to the steady holds, when a fit
    /// described them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fold: Option<[f64; 2]>,
    /// The held-steering tests, in the order they were made.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub holds: Vec<HoldTest>,
}

/// The outcome of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
    /// Model steps simulated, the held-steering tests included.
    pub steps: u64,
    /// Simulated time [s].
    pub simulated_s: f64,
    /// Whether the run is a probe of the adaptive a_x refinement (`grid.ax_adaptive_tol_mps2`)
    /// rather than a point of the coarse grid. Older results without it read as `false`.
    #[serde(default)]
    pub adaptive: bool,
    /// How the limit was found (feasible runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit: Option<LimitDetail>,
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
    /// The held-steering tests of the stability search, one series each (in the order of
    /// [`LimitDetail::holds`]); their time runs on from the saved ramp state they start at.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub holds: Vec<TimeSeries>,
}

/// Where the run is.
enum Stage<M> {
    /// External forces ramp in, the PID holds v, δ = 0; the gain test starts once settled.
    Settle,
    /// The gain test.
    Gain(GainTest),
    /// Reference procedure: δ back at 0 until a_y has decayed (from step `start` on).
    Return { start: u64 },
    /// κ is known; the ramp starts from `delta` on a settled, calm car.
    WaitRamp { delta: f64 },
    /// δ rises at δ̇.
    Ramp(Ramp<M>),
}

impl<M> Stage<M> {
    fn phase(&self) -> Phase {
        match self {
            Stage::Settle => Phase::Settle,
            Stage::Gain(_) => Phase::StepTest,
            Stage::Return { .. } => Phase::StepReturn,
            Stage::WaitRamp { .. } => Phase::WaitRamp,
            Stage::Ramp(_) => Phase::Ramp,
        }
    }
}

/// How the stepping loop ended (built once per run, so its size does not matter).
#[allow(clippy::large_enum_variant)]
enum End<M> {
    /// Before or without a ramp result.
    Plain(Status, StopReason),
    /// The ramp ended.
    Ramp(RampEnd, Ramp<M>),
}

/// Runs the manoeuvre for `target` on `model`.
///
/// `record` receives the full time series when given (the held-steering tests in
/// [`TimeSeries::holds`]). `cancel` is polled every few thousand steps; a cancelled run ends
/// with [`StopReason::Cancelled`]. `model` is left in the state of the main trajectory's last
/// step.
pub fn run<M: VehicleModel>(
    model: &mut M,
    target: &Target,
    s: &ManeuverSettings,
    drive: &DriveSettings,
    mut record: Option<&mut TimeSeries>,
    cancel: Option<&AtomicBool>,
) -> RunResult {
    let mut plant = Plant::new(model.clone(), target, s);
    let n = Counts::new(s, plant.c.n_mean);
    let mut rec = record
        .as_deref_mut()
        .map(|ts| Recorder::new(ts, &plant.model));
    let mut stage: Stage<M> = Stage::Settle;
    let mut kappa = None;
    let mut delta_rate = None;
    let mut sent = (0.0, 0.0); // (δ sent, a_y cosβ) of the last step
    let mut o = plant::Observation::nan(0);

    let end: End<M> = 'run: loop {
        // Only the copied fields leave the plant here, so the plant itself stays in registers.
        if let Stage::Ramp(r) = &mut stage {
            if s.stability_search && r.due(plant.steps) {
                r.keep(plant.save(), plant.steps, sent.0, sent.1);
            }
        }
        if let Err(reason) = plant.observe(s, cancel, &mut o) {
            break End::Plain(Status::Failed, reason);
        }
        if o.active && o.speed_err.abs() > s.speed_loss_mps {
            break match stage {
                Stage::Ramp(r) => End::Ramp(r.end(StopReason::SpeedLost, s), r),
                _ => End::Plain(Status::Infeasible, StopReason::SpeedLost),
            };
        }
        if o.i >= plant.c.max_steps {
            break match stage {
                Stage::Settle | Stage::Gain(_) => {
                    End::Plain(Status::Infeasible, StopReason::TimeLimit)
                }
                _ => End::Plain(Status::Failed, StopReason::TimeLimit),
            };
        }

        // The current phase decides δ; a phase that ends hands the same sample on. The ramp,
        // where most samples fall, goes first.
        let ramp_step = match &mut stage {
            Stage::Ramp(r) => Some(r.sample(Signals::of(&o), s, &n)),
            _ => None,
        };
        let delta = match ramp_step {
            Some(Ok(d)) => d,
            Some(Err(e)) => {
                let Stage::Ramp(r) = std::mem::replace(&mut stage, Stage::Settle) else {
                    unreachable!("the stage is the ramp")
                };
                break 'run End::Ramp(e, r);
            }
            None => loop {
                match &mut stage {
                    Stage::Settle => {
                        if o.settled {
                            stage = Stage::Gain(GainTest::new(Signals::of(&o), plant.c.n_mean));
                            continue;
                        }
                        break 0.0;
                    }
                    Stage::Gain(g) => match g.sample(Signals::of(&o), s, &n) {
                        GainStep::Steer(d) => break d,
                        GainStep::Restart => {
                            stage = Stage::Settle;
                            break 0.0;
                        }
                        GainStep::Fail(reason) => break 'run End::Plain(Status::Failed, reason),
                        GainStep::Measured(k) => {
                            kappa = Some(k);
                            // The reference ramps at whatever rate its κ gives, even a negative one.
                            let usable = match s.scoring {
                                Scoring::LastStable => k > 0.0,
                                Scoring::Reference => k != 0.0,
                            };
                            if !(k.is_finite() && usable) {
                                break 'run End::Plain(
                                    Status::Failed,
                                    StopReason::KappaNotPositive,
                                );
                            }
                            delta_rate = Some(s.target_ay_rate_mps3 / k);
                            stage = if s.ramp_from_step {
                                Stage::WaitRamp {
                                    delta: s.step_delta_rad,
                                }
                            } else {
                                Stage::Return { start: o.i }
                            };
                            continue;
                        }
                    },
                    Stage::Return { start } => {
                        if o.settled
                            && o.i - *start > n.ret.saturating_sub(n.read)
                            && o.ay_vf < s.step_return_ay_mps2
                        {
                            stage = Stage::WaitRamp { delta: 0.0 };
                            continue;
                        }
                        break 0.0;
                    }
                    Stage::WaitRamp { delta } => {
                        if o.settled && o.yaw_err_rate < s.ramp_start_yaw_err_rate {
                            let rate = delta_rate.unwrap_or(0.0);
                            stage = Stage::Ramp(Ramp::new(*delta, rate, o.i, &n));
                            continue;
                        }
                        break *delta;
                    }
                    Stage::Ramp(r) => match r.sample(Signals::of(&o), s, &n) {
                        Ok(d) => break d,
                        Err(e) => {
                            let Stage::Ramp(r) = std::mem::replace(&mut stage, Stage::Settle)
                            else {
                                unreachable!("the stage is the ramp")
                            };
                            break 'run End::Ramp(e, r);
                        }
                    },
                }
            },
        };
        plant.actuate(&o, delta, stage.phase(), s, drive, rec.as_mut());
        sent = (if o.active { delta } else { 0.0 }, o.ay_vf);
    };
    if let Some(last) = rec.as_mut().and_then(|r| r.series.samples.last_mut()) {
        last.phase = Phase::Stopped;
    }

    let mut steps = plant.steps;
    let (status, stop_reason, limit, detail) = match end {
        End::Plain(status, reason) => (status, reason, None, None),
        End::Ramp(e, ramp) => {
            let status = if e.unstable {
                Status::Oversteer
            } else {
                Status::Understeer
            };
            let reason = match (e.limit, e.unstable) {
                (None, true) => StopReason::NoStableSample,
                _ => e.reason,
            };
            let clean = !e.unstable
                && matches!(e.reason, StopReason::PeakFound | StopReason::SteeringLimit)
                && e.limit
                    .is_some_and(|l| l.yaw_err < s.clean_peak_yaw_err_radps);
            let method = match s.scoring {
                Scoring::Reference => LimitMethod::RampReference,
                Scoring::LastStable if e.unstable => LimitMethod::RampLastStable,
                Scoring::LastStable => LimitMethod::RampPeak,
            };
            let ramp_detail = |l: &LimitSample| LimitDetail {
                method,
                delta_rad: l.delta,
                ramp_ay_corr_mps2: search::ay_corr(max0(l.ay_vf), l.q, target.ax_mps2),
                ramp_delta_rad: l.delta,
                bracket_rad: None,
                fold: None,
                holds: Vec::new(),
            };
            if !s.stability_search || clean || ramp.snaps.is_empty() {
                let status = if e.limit.is_some() {
                    status
                } else {
                    Status::Failed
                };
                (status, reason, e.limit, e.limit.as_ref().map(ramp_detail))
            } else {
                let cx = search::Ctx {
                    s,
                    drive,
                    ax_target: target.ax_mps2,
                    cancel,
                };
                let ramp_vf = e.limit.map_or(ramp.running_max_vf(), |l| l.ay_vf);
                let holds = record.map(|ts| &mut ts.holds);
                let found = search::search(
                    &ramp.snaps,
                    plant.c,
                    ramp.delta,
                    ramp_vf,
                    &cx,
                    &mut steps,
                    holds,
                );
                let mut detail = e.limit.as_ref().map(ramp_detail).unwrap_or(LimitDetail {
                    method,
                    delta_rad: f64::NAN,
                    ramp_ay_corr_mps2: f64::NAN,
                    ramp_delta_rad: f64::NAN,
                    bracket_rad: None,
                    fold: None,
                    holds: Vec::new(),
                });
                detail.method = LimitMethod::StabilitySearch;
                detail.bracket_rad = Some([found.bracket.0, found.bracket.1]);
                detail.holds = found.holds;
                match (found.cancelled, found.best) {
                    (true, _) => (Status::Failed, StopReason::Cancelled, None, Some(detail)),
                    (false, None) => (
                        Status::Failed,
                        StopReason::NoSteadyState,
                        None,
                        Some(detail),
                    ),
                    (false, Some((best, q))) => {
                        // The fold itself, where a fit through the steady holds below the
                        // bracket's top places it within `hold.fold_max_share` above the
                        // best hold; otherwise the best steady hold.
                        let fold = found.fold_fit.filter(|f| {
                            f.ay_vf >= best.ay_vf_mps2
                                && f.ay_vf <= best.ay_vf_mps2 * (1.0 + s.hold.fold_max_share)
                        });
                        let l = match fold {
                            Some(f) => {
                                detail.fold = Some([f.delta, f.ay_vf]);
                                let q = libm::tan(f.beta);
                                LimitSample {
                                    ay_vf: f.ay_vf,
                                    ay_body: f.ay_vf * (1.0 + q * q).sqrt(),
                                    q,
                                    yaw_err: 0.0,
                                    delta: f.delta,
                                }
                            }
                            None => LimitSample {
                                ay_vf: best.ay_vf_mps2,
                                ay_body: best.ay_body_mps2,
                                q,
                                yaw_err: 0.0,
                                delta: best.delta_rad,
                            },
                        };
                        detail.delta_rad = l.delta;
                        (status, reason, Some(l), Some(detail))
                    }
                }
            }
        }
    };
    *model = plant.model;

    let limit = if status.is_feasible() { limit } else { None };
    let limit = limit.map(|l| LimitSample {
        ay_vf: max0(l.ay_vf),
        ..l
    });
    RunResult {
        target: *target,
        status,
        stop_reason,
        ay_corr_mps2: limit.map(|l| search::ay_corr(l.ay_vf, l.q, target.ax_mps2)),
        ay_body_mps2: limit.map(|l| l.ay_body),
        ay_vf_mps2: limit.map(|l| l.ay_vf),
        beta_rad: limit.map(|l| libm::atan(l.q)),
        kappa_mps2_per_rad: kappa,
        delta_rate_radps: delta_rate,
        steps,
        simulated_s: steps as f64 * s.dt_s,
        adaptive: false,
        limit: if status.is_feasible() {
            detail
        } else {
            detail.filter(|d| !d.holds.is_empty())
        },
    }
}
