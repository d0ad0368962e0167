//! Every constant of the QSS manoeuvre, named, documented and (de)serialisable.
//!
//! Two presets: [`ManeuverSettings::default`] (gggv's procedure) and
//! [`ManeuverSettings::reference`] (the constants of the paper's reference implementation,
//! `qss-procedure.md` §2–3). gggv differs from the reference only where the reference is not
//! accurate enough or wastes simulated time; each such field says so.

use serde::{Deserialize, Serialize};

use crate::error::{self, Error, Result};

/// Which preset the settings started from (informational; every field is explicit). Its
/// names are serde's and strum's from one rule ([`Procedure::NAMES`]).
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    Serialize,
    Deserialize,
    strum::IntoStaticStr,
    strum::VariantNames,
    strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum Procedure {
    /// gggv's defaults: tighter settle test, ramp continues from the step-test angle.
    #[default]
    Gggv,
    /// The paper's reference implementation's constants.
    Reference,
}

impl Procedure {
    /// The accepted names (`gggv`, `reference`).
    pub const NAMES: &'static [&'static str] = <Self as strum::VariantNames>::VARIANTS;

    /// The name of `self` (one of [`Procedure::NAMES`]).
    pub fn as_str(self) -> &'static str {
        self.into()
    }
}

impl std::str::FromStr for Procedure {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        <Self as strum::VariantArray>::VARIANTS
            .iter()
            .copied()
            .find(|p| p.as_str() == s)
            .ok_or_else(|| {
                Error::invalid(
                    "procedure",
                    s,
                    format!("allowed: {}", Procedure::NAMES.join(", ")),
                )
            })
    }
}

/// Which acceleration the settle test looks at.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
pub enum SettleSignal {
    /// The change of the speed over the moving-mean window, Δv / Δt (gggv): the car's true
    /// net acceleration, whatever the model reports.
    #[default]
    Speed,
    /// The moving mean of the a_x the model reports (the reference). The double-track model
    /// reports a_x from its 6th Runge-Kutta stage, which keeps a steady offset on a car at
    /// constant speed (3e-4 m/s² at 40 m/s, 3e-3 at 50 m/s braking, 4 ms), so a tight
    /// tolerance on it can never pass.
    ModelAx,
}

/// Constants of one QSS ramp-steer run. Times are in seconds of simulated time and are
/// converted to whole steps of `dt_s` (rounded up).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManeuverSettings {
    /// The preset these settings started from.
    pub procedure: Procedure,
    /// Integration step t_s [s]. Default per model (4 ms for the validation model).
    pub dt_s: f64,
    /// No torque or steering is sent before this time [s] (`wait_PID`, 0.1 s: the PID runs
    /// from step 26 at 4 ms). With 0 the PID runs from the first step.
    pub wait_pid_s: f64,
    /// The external force starts after this time [s] (`wait_f_ext`, 0.5 s).
    pub wait_ext_force_s: f64,
    /// The external force ramps linearly to full over this time [s] (reference: 2000 steps,
    /// 8 s at 4 ms), or less with `ext_force_ramp_rate_mps3`.
    pub ext_force_ramp_s: f64,
    /// When > 0, the external forces ramp in at this rate of emulated acceleration
    /// max(|a_x|, |g̃ − 9.81|) [m/s³], but never longer than `ext_force_ramp_s`. gggv: 10;
    /// the feedforward cancels the force as it is applied, so the PID sees no lag and runs
    /// with small a_x do not wait 8 s. 0: the reference's fixed duration.
    pub ext_force_ramp_rate_mps3: f64,
    /// Speed PID proportional gain [N·m per m/s].
    pub pid_kp: f64,
    /// Speed PID integral gain [N·m per m].
    pub pid_ki: f64,
    /// Speed PID derivative gain [N·m per m/s²].
    pub pid_kd: f64,
    /// Lower limit of the total PID torque [N·m] (braking).
    pub torque_min_nm: f64,
    /// Upper limit of the total PID torque [N·m] (drive).
    pub torque_max_nm: f64,
    /// Feedforward in the speed controller (gggv; the reference has none). When the PID
    /// starts, the net a_x it measures (drag, rolling resistance) is cancelled by a constant
    /// force −m·a_x,0, and every later change of the external force F_x,ext is cancelled as
    /// it is applied; both are turned into torque with the rolling radii and the torque
    /// split. The PID only corrects what is left, so the car settles in a fraction of a
    /// second instead of 10–30 s, which the converged settle test would otherwise need. Uses
    /// only the black-box interface (outputs, mass, radii).
    pub pid_feedforward: bool,
    /// Settled when |v − v_set| is below this [m/s]. Reference 0.05; gggv 0.01, because the
    /// ramp must not start before F_x has converged near the force limit (§5).
    pub settle_v_tol_mps: f64,
    /// The acceleration the settle tests use (gggv: the speed's change; reference: the
    /// model's a_x output).
    pub settle_signal: SettleSignal,
    /// Settled when |mean a_x| is below this [m/s²]. Reference 0.1; gggv 1e-5. Near the ends
    /// of the envelope a_y,max = √(a_max² − F_x²/m²) magnifies an F_x error by F_x/(m a_y)
    /// (16× at a_x = 17.96), and the PID converges from one side, so the ramp must start on a
    /// converged F_x; 1e-5 costs 4 % more steps than 1e-3 and cuts the largest error on the
    /// default grid from 3.7e-4 to 3.7e-6 m/s².
    pub settle_ax_tol_mps2: f64,
    /// During the gain test the car stays "settled" while |v − v_set| is below this [m/s];
    /// otherwise the test restarts. 0.05 (the reference's settle tolerance) in both presets:
    /// the steering step itself adds tire drag, which the strict `settle_*` tolerances of the
    /// ramp start would count as a disturbance and restart the test forever; κ only sets the
    /// ramp rate, so it needs a calm car, not a converged one.
    pub step_test_v_tol_mps: f64,
    /// During the gain test the car stays "settled" while |mean a_x| is below this [m/s²]
    /// (0.1, the reference's settle tolerance).
    pub step_test_ax_tol_mps2: f64,
    /// Length of the moving means of a_x, ψ̇ and ψ̇_ss [s] (`mean_s`, 0.15 s).
    pub mean_window_s: f64,
    /// Steering step of the gain test Δδ [rad] (0.001).
    pub step_delta_rad: f64,
    /// The step rises linearly to Δδ over this time [s] (reference 1.5 s; gggv 1.0 s).
    pub step_rise_s: f64,
    /// κ is read this long after the gain test began [s] (reference 3.0 s; gggv 2.0 s, with
    /// the steadiness check below guarding against reading a response that still moves; κ
    /// only sets the ramp rate).
    pub step_read_s: f64,
    /// κ is read only once a_y·cosβ has changed by less than this rate over the moving-mean
    /// window [m/s³] (gggv 0.05, 5 % of the target ramp rate): a gain read on a lateral
    /// response that is still moving is no gain. The hold is extended by up to
    /// `step_hold_max_s`; a response that never settles (a car that is not open-loop stable
    /// near straight running, e.g. under hard braking) leaves κ unmeasured and the run
    /// `failed`. 0 turns the check off (reference).
    pub step_steady_ay_rate_mps3: f64,
    /// κ is read only once β has changed by less than this rate [rad/s] over each of the last
    /// two moving-mean windows (gggv 1e-3; the response to Δδ is 1e-4 to 7e-3 rad), and
    /// a_y cosβ by less than `step_steady_ay_rate_mps3` over each of them: a rate over one
    /// window is zero at the turning point of a diverging response.
    #[serde(default = "beta_rate")]
    pub step_steady_beta_rate_radps: f64,
    /// Longest extension of the gain-test hold while waiting for a steady response [s] (3).
    pub step_hold_max_s: f64,
    /// After the gain test, the ramp continues from Δδ (gggv) instead of returning to 0 and
    /// waiting for a_y to decay (reference). The car is settled at Δδ, so nothing is lost
    /// but about 4 s of simulated time per run.
    pub ramp_from_step: bool,
    /// Reference path only: the test is complete after this time [s] once a_y·cosβ is below
    /// `step_return_ay_mps2` (1500 steps, 6 s).
    pub step_return_s: f64,
    /// Reference path only: a_y·cosβ below which the car counts as straight again [m/s²].
    pub step_return_ay_mps2: f64,
    /// Target rate of the lateral-acceleration ramp [m/s³]: δ̇ = rate / κ (paper: 1).
    pub target_ay_rate_mps3: f64,
    /// The ramp starts only while the yaw-error rate ė is below this [rad/s²] (0.1).
    pub ramp_start_yaw_err_rate: f64,
    /// Open-loop instability when ė = |Δ mean ψ̇ − Δ mean ψ̇_ss| / t_s exceeds this [rad/s²]
    /// (`ddpsi_err_detect`, 0.1).
    pub yaw_err_rate_detect: f64,
    /// Open-loop instability when e = |mean ψ̇ − mean ψ̇_ss| exceeds this [rad/s] (the
    /// paper's |a_y − vψ̇| > ε_th divided by v; 0.1).
    pub yaw_err_max: f64,
    /// A sample is stable when ė is below this [rad/s²] (`ddpsi_err_max`, 0.02); the oversteer
    /// limit is the last stable sample before the instability.
    pub yaw_err_rate_stable: f64,
    /// Understeer peak found when the body a_y has not risen for this long [s] (2 s).
    pub no_increase_s: f64,
    /// The ramp ends when the steering request exceeds this [rad] (1).
    pub delta_max_rad: f64,
    /// The car has lost its speed when |v − v_set| exceeds this [m/s] (5).
    pub speed_loss_mps: f64,
    /// Time limit of one run [s] (300).
    pub t_max_s: f64,
    /// A body acceleration beyond this [m/s²] means the simulation diverged (no car holds
    /// 10 g): the run is `failed`, not `infeasible` (gggv; the reference has no such check
    /// and reports a diverging model as having lost its speed). 0 turns the check off.
    pub diverged_accel_mps2: f64,
    /// The speed PID stops integrating while its output is clamped (gggv). The reference's
    /// controller has no anti-windup (`qss-procedure.md` §2, a defect kept only in its preset).
    #[serde(default = "yes")]
    pub pid_anti_windup: bool,
    /// The reference's brake split: each front wheel gets `brake_front_share`·T and each rear
    /// wheel (1 − `brake_front_share`)·T of a braking torque T, so the braking torque is
    /// doubled (`qss-procedure.md` §2, a defect kept only in the reference preset). gggv
    /// (`false`) splits each axle's share half per wheel.
    #[serde(default)]
    pub brake_torque_per_wheel: bool,
    /// How the ramp is scored (gggv: the last stable sample before the instability; the
    /// reference: the running maximum unless the yaw error passed its limit).
    #[serde(default)]
    pub scoring: Scoring,
    /// A limit sample whose yaw error e is below this [rad/s] is a clean, steady understeer
    /// peak of the ramp (gggv 0.01; at a clean peak of the double-track model e is below
    /// 0.001, at a passing state 0.04): the ramp's value stands. Any other end of the ramp is
    /// checked by the stability search.
    #[serde(default = "clean_peak")]
    pub clean_peak_yaw_err_radps: f64,
    /// Find the largest steady a_y of held steering angles where the ramp alone cannot be
    /// trusted (gggv; `search.rs`). The reference has no such search.
    #[serde(default = "yes")]
    pub stability_search: bool,
    /// Settings of the held-steering tests of the stability search.
    #[serde(default)]
    pub hold: HoldSettings,
    /// Each control period `dt_s` is integrated in equal substeps no longer than this share
    /// of the step the model reports as the longest stable one in its current state
    /// (`VehicleModel::stable_step_s`; the double-track model's wheel-spin/slip loop under
    /// high load at low speed). gggv 1/3; 0 turns substeps off (the reference's fixed step).
    #[serde(default = "substep_margin")]
    pub substep_margin: f64,
    /// A car that has not settled this long after its external forces are full [s] is
    /// checked with its torque held fixed: if it keeps oscillating the point is infeasible
    /// (the car cannot hold it), if the oscillation dies the controller is retried at a
    /// quarter of its gains. A car still not calm this long after the gain test starts the
    /// ramp anyway. gggv 10; 0 turns both off (the reference waits until `t_max_s`).
    #[serde(default = "settle_max")]
    pub settle_max_s: f64,
    /// Every 32 control periods (from the PID's start on) the model's step reports its local
    /// error (`VehicleModel::step_with_error`, in units of each state's scale); above this
    /// the run takes twice the substeps from then on. gggv 0.05: on the double-track model
    /// ordinary transients stay below 0.008, while a step too long for the state (MF52 at
    /// 90 m/s, g̃ = 34.3, 2 ms) settles on a spurious fixed point of the step with an error
    /// of 0.3–0.6 that never goes away (a_y cosβ 21.60 there against 19.92 at 1 and 0.5 ms).
    /// 0 turns the check off (the reference's fixed step).
    #[serde(default = "step_tol")]
    pub step_tol: f64,
    /// End a run as soon as a wheel locks or spins (slip ω r / v_x − 1 beyond ±0.5 for
    /// 0.2 s) before the ramp: the car is beyond its braking or traction limit (gggv; a
    /// model that reports no wheel speeds is never stopped so). The reference has no such
    /// check.
    #[serde(default = "yes")]
    pub wheel_limits: bool,
}

fn settle_max() -> f64 {
    10.0
}

fn step_tol() -> f64 {
    0.05
}

fn substep_margin() -> f64 {
    1.0 / 3.0
}

/// How the ramp's samples make the result.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
pub enum Scoring {
    /// gggv: the ramp stops when e > `yaw_err_max` or ė > `yaw_err_rate_detect`, and the
    /// limit is the last sample with ė < `yaw_err_rate_stable` (oversteer); at an understeer
    /// peak the running maximum of a_y cosβ.
    #[default]
    LastStable,
    /// The reference (`qss-procedure.md` §3, step 5): the ramp stops on ė alone; the run is
    /// flagged oversteer if e > `yaw_err_max` at some ramp sample, and its limit is then the
    /// last sample at or before the first such one with ė < `yaw_err_rate_stable`; otherwise
    /// the limit is the running maximum of a_y cosβ over the ramp. κ is read as a_y cosβ / Δδ
    /// (not its change over the step), and a negative κ sets a negative ramp rate, as in the
    /// reference.
    Reference,
}

/// The held-steering test (`search.rs`): the steering moves from a saved ramp state to δ and
/// is held; block means of a_y cosβ and β decide whether the car is steady there.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HoldSettings {
    /// Time over which the steering moves from the saved state's δ to the held δ [s].
    pub move_s: f64,
    /// Length of the blocks whose means are compared [s].
    pub block_s: f64,
    /// Steady when the change of a_y cosβ from block to block, and what is left of it
    /// when the changes shrink geometrically (Aitken's Δ²), are both below this [m/s²].
    pub ay_tol_mps2: f64,
    /// The same for β [rad].
    pub beta_tol_rad: f64,
    /// Leaving when β has moved this far from where the hold started [rad].
    pub leave_beta_rad: f64,
    /// Leaving when a_y cosβ has fallen this share below the hold's largest value (a jump
    /// to another steady state), or risen to twice its start value (a spin).
    pub leave_ay_share: f64,
    /// Longest hold [s]; a hold still undecided then counts as not steady.
    pub max_s: f64,
    /// The search stops when the best steady a_y cosβ is within this share of the fold
    /// value fitted to the steady holds (a_y ≈ a_f − c·√(δ_f − δ)).
    pub ay_rel_tol: f64,
    /// The search stops when the bracket of δ is narrower than this share of δ.
    pub delta_rel_tol: f64,
    /// Most held-steering tests per run.
    pub max_holds: usize,
    /// The limit is the fold fitted through the three steady holds below the bracket's top
    /// (a cosβ = a_f − c·√(δ_f − δ), δ_f within the bracket) when that fold lies at most this
    /// share above the best steady hold; otherwise the best steady hold itself.
    pub fold_max_share: f64,
    /// The search stops when two fold fits in a row, each after a new hold, agree within this
    /// share of a_f, or a fit agrees this well with the a_y at which a car that left lingered
    /// (its bottleneck); a fit more than this share above that bottleneck is not taken.
    #[serde(default = "fit_rel_tol")]
    pub fit_rel_tol: f64,
    /// The search goes on placing holds towards the fitted fold until the best steady hold
    /// lies at most this share of the fold below it (so that a held-steering check of the
    /// bracket, `gggv verify`, finds a steady state within 1 % of the reported fold), or until
    /// its other stop rules end it.
    #[serde(default = "verified_share")]
    pub verified_share: f64,
}

fn verified_share() -> f64 {
    0.005
}

fn fit_rel_tol() -> f64 {
    0.003
}

impl Default for HoldSettings {
    fn default() -> Self {
        Self {
            move_s: 0.5,
            block_s: 0.25,
            ay_tol_mps2: 0.002,
            beta_tol_rad: 2e-4,
            leave_beta_rad: 0.05,
            leave_ay_share: 0.25,
            max_s: 30.0,
            ay_rel_tol: 0.01,
            delta_rel_tol: 5e-4,
            max_holds: 16,
            fold_max_share: 0.04,
            fit_rel_tol: fit_rel_tol(),
            verified_share: verified_share(),
        }
    }
}

fn yes() -> bool {
    true
}

fn beta_rate() -> f64 {
    1e-3
}

fn clean_peak() -> f64 {
    0.01
}

impl Default for ManeuverSettings {
    fn default() -> Self {
        Self {
            procedure: Procedure::Gggv,
            ext_force_ramp_rate_mps3: 10.0,
            pid_feedforward: true,
            step_rise_s: 1.0,
            step_read_s: 2.0,
            settle_v_tol_mps: 0.01,
            settle_ax_tol_mps2: 1e-5,
            settle_signal: SettleSignal::Speed,
            step_steady_ay_rate_mps3: 0.05,
            diverged_accel_mps2: 100.0,
            ramp_from_step: true,
            pid_anti_windup: true,
            brake_torque_per_wheel: false,
            scoring: Scoring::LastStable,
            stability_search: true,
            substep_margin: substep_margin(),
            settle_max_s: settle_max(),
            step_tol: step_tol(),
            wheel_limits: true,
            ..Self::reference()
        }
    }
}

impl ManeuverSettings {
    /// The paper's reference implementation's constants.
    pub fn reference() -> Self {
        Self {
            procedure: Procedure::Reference,
            dt_s: 0.004,
            wait_pid_s: 0.1,
            wait_ext_force_s: 0.5,
            ext_force_ramp_s: 8.0,
            ext_force_ramp_rate_mps3: 0.0,
            pid_kp: 1000.0,
            pid_ki: 800.0,
            pid_kd: 0.0,
            torque_min_nm: -15000.0,
            torque_max_nm: 10000.0,
            pid_feedforward: false,
            settle_v_tol_mps: 0.05,
            settle_ax_tol_mps2: 0.1,
            settle_signal: SettleSignal::ModelAx,
            step_test_v_tol_mps: 0.05,
            step_test_ax_tol_mps2: 0.1,
            mean_window_s: 0.15,
            step_delta_rad: 0.001,
            step_rise_s: 1.5,
            step_read_s: 3.0,
            step_steady_ay_rate_mps3: 0.0,
            step_steady_beta_rate_radps: beta_rate(),
            step_hold_max_s: 3.0,
            ramp_from_step: false,
            step_return_s: 6.0,
            step_return_ay_mps2: 0.01,
            target_ay_rate_mps3: 1.0,
            ramp_start_yaw_err_rate: 0.1,
            yaw_err_rate_detect: 0.1,
            yaw_err_max: 0.1,
            yaw_err_rate_stable: 0.02,
            no_increase_s: 2.0,
            delta_max_rad: 1.0,
            speed_loss_mps: 5.0,
            t_max_s: 300.0,
            diverged_accel_mps2: 0.0,
            pid_anti_windup: false,
            brake_torque_per_wheel: true,
            scoring: Scoring::Reference,
            clean_peak_yaw_err_radps: clean_peak(),
            stability_search: false,
            hold: HoldSettings::default(),
            substep_margin: 0.0,
            settle_max_s: 0.0,
            step_tol: 0.0,
            wheel_limits: false,
        }
    }

    /// The preset of `procedure` with the step `dt_s`.
    pub fn preset(procedure: Procedure, dt_s: f64) -> Self {
        let base = match procedure {
            Procedure::Gggv => Self::default(),
            Procedure::Reference => Self::reference(),
        };
        Self { dt_s, ..base }
    }

    /// Checks every field; the error names it (`maneuver.<field>`).
    pub fn validate(&self) -> Result<()> {
        let p = |n: &str, v| error::positive(&format!("maneuver.{n}"), v);
        let nn = |n: &str, v| error::non_negative(&format!("maneuver.{n}"), v);
        error::within("maneuver.dt_s", self.dt_s, 1e-5, 0.05)?;
        nn("wait_pid_s", self.wait_pid_s)?;
        nn("wait_ext_force_s", self.wait_ext_force_s)?;
        nn("ext_force_ramp_s", self.ext_force_ramp_s)?;
        nn("ext_force_ramp_rate_mps3", self.ext_force_ramp_rate_mps3)?;
        nn("pid_kp", self.pid_kp)?;
        nn("pid_ki", self.pid_ki)?;
        nn("pid_kd", self.pid_kd)?;
        if !(self.torque_min_nm.is_finite() && self.torque_min_nm < 0.0) {
            return Err(Error::invalid(
                "maneuver.torque_min_nm",
                self.torque_min_nm,
                "must be a finite number < 0",
            ));
        }
        p("torque_max_nm", self.torque_max_nm)?;
        p("settle_v_tol_mps", self.settle_v_tol_mps)?;
        p("settle_ax_tol_mps2", self.settle_ax_tol_mps2)?;
        p("step_test_v_tol_mps", self.step_test_v_tol_mps)?;
        p("step_test_ax_tol_mps2", self.step_test_ax_tol_mps2)?;
        p("mean_window_s", self.mean_window_s)?;
        error::within("maneuver.step_delta_rad", self.step_delta_rad, 1e-7, 0.1)?;
        nn("step_rise_s", self.step_rise_s)?;
        if !(self.step_read_s.is_finite() && self.step_read_s > self.step_rise_s) {
            return Err(Error::invalid(
                "maneuver.step_read_s",
                self.step_read_s,
                format!(
                    "must be finite and > maneuver.step_rise_s = {}",
                    self.step_rise_s
                ),
            ));
        }
        nn("step_steady_ay_rate_mps3", self.step_steady_ay_rate_mps3)?;
        nn("step_hold_max_s", self.step_hold_max_s)?;
        p(
            "step_steady_beta_rate_radps",
            self.step_steady_beta_rate_radps,
        )?;
        nn("step_return_s", self.step_return_s)?;
        p("step_return_ay_mps2", self.step_return_ay_mps2)?;
        p("target_ay_rate_mps3", self.target_ay_rate_mps3)?;
        p("ramp_start_yaw_err_rate", self.ramp_start_yaw_err_rate)?;
        p("yaw_err_rate_detect", self.yaw_err_rate_detect)?;
        p("yaw_err_max", self.yaw_err_max)?;
        p("yaw_err_rate_stable", self.yaw_err_rate_stable)?;
        p("no_increase_s", self.no_increase_s)?;
        p("delta_max_rad", self.delta_max_rad)?;
        p("speed_loss_mps", self.speed_loss_mps)?;
        error::within("maneuver.t_max_s", self.t_max_s, 1.0, 3600.0)?;
        nn("diverged_accel_mps2", self.diverged_accel_mps2)?;
        nn("clean_peak_yaw_err_radps", self.clean_peak_yaw_err_radps)?;
        error::within("maneuver.substep_margin", self.substep_margin, 0.0, 1.0)?;
        nn("settle_max_s", self.settle_max_s)?;
        nn("step_tol", self.step_tol)?;
        self.hold.validate()
    }

    /// Steps over which the external forces of `target` ramp in.
    pub(crate) fn ext_force_ramp_steps(&self, ax_mps2: f64, gz_mps2: f64) -> u64 {
        let full = self.steps(self.ext_force_ramp_s);
        if self.ext_force_ramp_rate_mps3 > 0.0 {
            let emulated = ax_mps2.abs().max((gz_mps2 - crate::model::G_MPS2).abs());
            self.steps(emulated / self.ext_force_ramp_rate_mps3)
                .min(full)
        } else {
            full
        }
    }

    /// A duration as a whole number of steps, rounded up (0.15 s at 4 ms is 38 samples, as
    /// in the reference); the small tolerance keeps exact multiples such as 0.1 / 0.004 at 25.
    pub(crate) fn steps(&self, seconds: f64) -> u64 {
        libm::ceil(seconds / self.dt_s - 1e-9) as u64
    }
}

impl HoldSettings {
    /// Checks every field; the error names it (`maneuver.hold.<field>`).
    pub fn validate(&self) -> Result<()> {
        let p = |n: &str, v| error::positive(&format!("maneuver.hold.{n}"), v);
        error::non_negative("maneuver.hold.move_s", self.move_s)?;
        p("block_s", self.block_s)?;
        p("ay_tol_mps2", self.ay_tol_mps2)?;
        p("beta_tol_rad", self.beta_tol_rad)?;
        p("leave_beta_rad", self.leave_beta_rad)?;
        p("leave_ay_share", self.leave_ay_share)?;
        p("max_s", self.max_s)?;
        p("ay_rel_tol", self.ay_rel_tol)?;
        p("delta_rel_tol", self.delta_rel_tol)?;
        error::within(
            "maneuver.hold.verified_share",
            self.verified_share,
            0.0,
            0.1,
        )?;
        error::within(
            "maneuver.hold.fold_max_share",
            self.fold_max_share,
            0.0,
            0.1,
        )?;
        if !(1..=64).contains(&self.max_holds) {
            return Err(Error::invalid(
                "maneuver.hold.max_holds",
                self.max_holds,
                "must be an integer in 1..=64",
            ));
        }
        Ok(())
    }
}

/// How the PID's total torque reaches the wheels (the vehicle's side of the manoeuvre).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DriveSettings {
    /// Share of drive torque on the rear axle (`cDiff`; 1 = rear-wheel drive, 0 = front).
    pub rear_drive_share: f64,
    /// Share of brake torque on the front axle (brake balance, 0.6).
    pub brake_front_share: f64,
}

impl Default for DriveSettings {
    fn default() -> Self {
        Self {
            rear_drive_share: 1.0,
            brake_front_share: 0.6,
        }
    }
}

impl DriveSettings {
    /// Checks both shares are in [0, 1].
    pub fn validate(&self) -> Result<()> {
        error::within("drive.rear_drive_share", self.rear_drive_share, 0.0, 1.0)?;
        error::within("drive.brake_front_share", self.brake_front_share, 0.0, 1.0)
    }

    /// The total torque that makes a longitudinal wheel force `force_n` [N] with rolling
    /// radii (front, rear) under this split.
    #[inline]
    pub fn torque_for_force(&self, force_n: f64, radii_m: (f64, f64)) -> f64 {
        let front = if force_n >= 0.0 {
            1.0 - self.rear_drive_share
        } else {
            self.brake_front_share
        };
        force_n / (front / radii_m.0 + (1.0 - front) / radii_m.1)
    }

    /// Splits a total torque T [N·m] per wheel (FL, FR, RL, RR): T ≥ 0 to the driven axles,
    /// T < 0 by brake balance, half of each axle's share per wheel.
    #[inline]
    pub fn split(&self, total_nm: f64) -> [f64; 4] {
        let front = if total_nm >= 0.0 {
            1.0 - self.rear_drive_share
        } else {
            self.brake_front_share
        };
        let f = 0.5 * front * total_nm;
        let r = 0.5 * (1.0 - front) * total_nm;
        [f, f, r, r]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_split_sums_to_the_total() {
        let d = DriveSettings::default();
        assert_eq!(d.split(1000.0), [0.0, 0.0, 500.0, 500.0]);
        let b = d.split(-1000.0);
        assert_eq!(b, [-300.0, -300.0, -200.0, -200.0]);
        assert_eq!(b.iter().sum::<f64>(), -1000.0);
    }

    #[test]
    fn presets_validate_and_differ_where_documented() {
        ManeuverSettings::default().validate().unwrap();
        ManeuverSettings::reference().validate().unwrap();
        let r = ManeuverSettings::reference();
        assert_eq!(r.settle_ax_tol_mps2, 0.1);
        assert_eq!(r.steps(r.mean_window_s), 38);
        assert_eq!(r.steps(r.ext_force_ramp_s), 2000);
    }

    #[test]
    fn bad_settings_name_the_field() {
        let s = ManeuverSettings {
            dt_s: -0.004,
            ..ManeuverSettings::default()
        };
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("maneuver.dt_s") && e.contains("-0.004"), "{e}");
    }
}
