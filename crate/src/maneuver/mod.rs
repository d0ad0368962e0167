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
//! Each phase is a small type with its own stop rules; the loop in [`run_target`] only steps the
//! model ([`plant::Plant`]) and hands each sample to the current phase. A run keeps no state
//! outside this function, so runs never influence each other.

pub mod detached;
mod drive;
mod filters;
mod fold;
mod gain;
mod held;
mod hold;
mod phases;
mod pid;
mod plant;
mod ramp;
mod result;
mod search;
mod settings;
mod steady;
pub mod wheels;
pub mod words;

use std::sync::atomic::AtomicBool;

use serde::{Deserialize, Serialize};

pub use detached::DetachedBranch;
pub use filters::MovingMean;
pub use held::{held_steering, held_steering_recorded, Held, HeldSpec};
pub use hold::{HoldTest, Verdict};
pub use pid::SpeedPid;
pub use settings::{
    grouped_key, migrate_keys, DriveSettings, ExtForceSettings, Field, GainTestSettings, Group,
    IntegrationSettings, ManeuverSettings, Procedure, RampSettings, Scoring, SearchSettings,
    SettleSettings, SettleSignal, SpeedSettings, StopSettings,
};
pub use words::stop_sentence;

use crate::model::VehicleModel;
pub use crate::model::G_MPS2;
use drive::{drive, Ctx};
use phases::Sequence;
use plant::{Plant, Recorder, Work};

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
    /// The car cannot hold the target v and a_x at all (its `stop_reason` says why: wheels
    /// lock or spin, the speed is lost, straight running is unstable): no ramp.
    Infeasible,
    /// Our driver could not finish the run: κ ≤ 0, the simulation diverged, the speed
    /// controller oscillated, or the time limit was reached.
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
    /// The car settled in straight running, but the stability search found no steering angle
    /// it holds steadily (status `infeasible`: it cannot turn steadily here).
    NoSteadyState,
    /// Beyond the braking limit: braked wheels lock (slip below −0.5 for 0.2 s), or with the
    /// brake torque held fixed the car keeps oscillating instead of settling.
    BrakeLimit,
    /// Beyond the traction limit: driven wheels spin (slip above 0.5 for 0.2 s), or with the
    /// drive torque held fixed the car keeps oscillating (the driven wheels spin up and grip
    /// in turn) instead of settling.
    TractionLimit,
    /// Even a steering step ten times smaller than the gain test's spins the car (β or the
    /// yaw error move far): under this load it is not open-loop stable near straight running.
    StraightUnstable,
    /// The car did not settle, and with the torque held fixed its oscillation died out: the
    /// speed controller drove it, also at a quarter of its gains (our driver, not the car).
    DriverOscillation,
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
    /// The car did not settle: the torque is held fixed to tell the car's oscillation from
    /// the controller's.
    SettleCheck,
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, strum::IntoStaticStr)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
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

impl LimitMethod {
    /// The snake_case spelling used in JSON (serde's).
    pub fn as_str(self) -> &'static str {
        self.into()
    }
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
    /// Largest steady held δ and smallest held δ the car left [rad] (stability search only;
    /// an undecided hold between them counts as neither).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bracket_rad: Option<[Option<f64>; 2]>,
    /// The fold (δ_f [rad], a_y cosβ [m/s²]) fitted to the steady holds, when a fit
    /// described them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fold: Option<[f64; 2]>,
    /// The held-steering tests, in the order they were made.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub holds: Vec<HoldTest>,
    /// A stable branch with more grip than the limit, detached from the one that grows from
    /// straight running, where the run looked for one (`search.detached_scan`) and found it
    /// ([`detached`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub detached: Option<DetachedBranch>,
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
    /// When (and at which wheels) the reason of an infeasible or failed run was first seen.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop: Option<StopDetail>,
}

/// When the reason a run stopped was first seen, and where.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StopDetail {
    /// Simulated time [s].
    pub t_s: f64,
    /// The wheels that locked or spun (FL, FR, RL, RR), where wheels were the reason.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheels: Vec<String>,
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

/// Runs the manoeuvre for `target` on `model`.
///
/// `record` receives the full time series when given (the held-steering tests in
/// [`TimeSeries::holds`]). `cancel` is polled every few thousand steps; a cancelled run ends
/// with [`StopReason::Cancelled`]. `model` is left in the state of the main trajectory's last
/// step.
pub fn run_target<M: VehicleModel>(
    model: &mut M,
    target: &Target,
    s: &ManeuverSettings,
    drive_settings: &DriveSettings,
    mut record: Option<&mut TimeSeries>,
    cancel: Option<&AtomicBool>,
) -> RunResult {
    let cx = Ctx {
        s,
        drive: drive_settings,
        ax_target: target.ax_mps2,
        ramp_rate: 0.0,
        cancel,
    };
    let mut plant = Plant::new(model.clone(), target, s);
    let mut rec = record
        .as_deref_mut()
        .map(|ts| Recorder::new(ts, &plant.model, 0, 0.0));
    let mut phases = Sequence::new(s, plant.c.n_mean);
    let end = drive(&mut plant, &mut phases, &cx, rec.as_mut());
    if let Some(last) = rec.as_mut().and_then(|r| r.series.samples.last_mut()) {
        last.phase = Phase::Stopped;
    }
    let work = Work {
        periods: plant.steps,
        model_steps: plant.model_steps,
    };
    let consts = plant.c;
    *model = plant.model;
    result::finish(
        end,
        target,
        consts,
        &cx,
        work,
        phases.kappa,
        phases.delta_rate,
        record.map(|ts| &mut ts.holds),
    )
}
