//! The manoeuvre's settings by phase, each field with its unit in its name and its words
//! (label, unit, help) beside it. Each group's [`Default`] is gggv's preset
//! ([`ManeuverSettings::default`]), which also fills what an older file leaves out.

use serde::{Deserialize, Serialize};

use super::table::settings_group;
use super::{ManeuverSettings, Scoring, SettleSignal};

settings_group! {
    /// The speed controller: a PID on v − v_set whose total torque the drive split sends to
    /// the wheels.
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct SpeedSettings {
        /// No torque or steering is sent before this time [s] (`wait_PID`, 0.1 s: the PID runs
        /// from step 26 at 4 ms). With 0 the PID runs from the first step.
        #[field("PID starts after", "s", old = "wait_pid_s")]
        pub wait_s: f64,
        /// Speed PID proportional gain [N·m per m/s].
        #[field("Speed PID k_p", "N·m per m/s", old = "pid_kp")]
        pub kp_nm_per_mps: f64,
        /// Speed PID integral gain [N·m per m].
        #[field("Speed PID k_i", "N·m per m", old = "pid_ki")]
        pub ki_nm_per_m: f64,
        /// Speed PID derivative gain [N·m per m/s²].
        #[field("Speed PID k_d", "N·m per m/s²", old = "pid_kd")]
        pub kd_nm_per_mps2: f64,
        /// Lower limit of the total PID torque [N·m] (braking).
        #[field("Torque limit, braking", "N·m", old = "torque_min_nm")]
        pub torque_min_nm: f64,
        /// Upper limit of the total PID torque [N·m] (drive).
        #[field("Torque limit, drive", "N·m", old = "torque_max_nm")]
        pub torque_max_nm: f64,
        /// Feedforward in the speed controller (gggv; the reference has none). When the PID
        /// starts, the net a_x it measures (drag, rolling resistance) is cancelled by a
        /// constant force −m·a_x,0, and every later change of the external force F_x,ext is
        /// cancelled as it is applied; both are turned into torque with the rolling radii and
        /// the torque split. The PID only corrects what is left, so the car settles in a
        /// fraction of a second instead of 10–30 s, which the converged settle test would
        /// otherwise need. Uses only the black-box interface (outputs, mass, radii).
        #[field("Feedforward of drag and external force", "", old = "pid_feedforward")]
        pub feedforward: bool,
        /// The speed PID stops integrating while its output is clamped (gggv). The reference's
        /// controller has no anti-windup (`qss-procedure.md` §2, a defect kept only in its
        /// preset).
        #[field("Speed PID stops integrating while clamped (anti-windup)", "", old = "pid_anti_windup")]
        pub anti_windup: bool,
        /// The reference's brake split: each front wheel gets `brake_front_share`·T and each
        /// rear wheel (1 − `brake_front_share`)·T of a braking torque T, so the braking torque
        /// is doubled (`qss-procedure.md` §2, a defect kept only in the reference preset). gggv
        /// (`false`) splits each axle's share half per wheel.
        #[field("Reference: brake share applied per wheel (doubles the torque)", "", old = "brake_torque_per_wheel")]
        pub brake_torque_per_wheel: bool,
    }
}

settings_group! {
    /// The virtual external forces that emulate a_x and g̃.
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct ExtForceSettings {
        /// The external force starts after this time [s] (`wait_f_ext`, 0.5 s).
        #[field("External force starts after", "s", old = "wait_ext_force_s")]
        pub wait_s: f64,
        /// The external force ramps linearly to full over this time [s] (reference: 2000
        /// steps, 8 s at 4 ms), or less with `ramp_rate_mps3`.
        #[field("External force ramp, longest", "s", old = "ext_force_ramp_s")]
        pub ramp_s: f64,
        /// When > 0, the external forces ramp in at this rate of emulated acceleration
        /// max(|a_x|, |g̃ − 9.81|) [m/s³], but never longer than `ramp_s`. gggv: 10; the
        /// feedforward cancels the force as it is applied, so the PID sees no lag and runs
        /// with small a_x do not wait 8 s. 0: the reference's fixed duration.
        #[field("External force ramp rate (0 = fixed time)", "m/s³", old = "ext_force_ramp_rate_mps3")]
        pub ramp_rate_mps3: f64,
    }
}

settings_group! {
    /// When the car counts as settled at v_set and a_x before the gain test and the ramp.
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct SettleSettings {
        /// Settled when |v − v_set| is below this [m/s]. Reference 0.05; gggv 0.01, because the
        /// ramp must not start before F_x has converged near the force limit (§5).
        #[field("Settled: |v − v_set| below", "m/s", old = "settle_v_tol_mps")]
        pub v_tol_mps: f64,
        /// The acceleration the settle tests use (gggv: the speed's change; reference: the
        /// model's a_x output).
        #[field("Settle test measures a_x from", "", options = &[
            ("speed", "the speed (Δv/Δt)"),
            ("model-ax", "the model’s a_x output"),
        ], old = "settle_signal")]
        pub signal: SettleSignal,
        /// Settled when |mean a_x| is below this [m/s²]. Reference 0.1; gggv 1e-5. Near the
        /// ends of the envelope a_y,max = √(a_max² − F_x²/m²) magnifies an F_x error by
        /// F_x/(m a_y) (16× at a_x = 17.96), and the PID converges from one side, so the ramp
        /// must start on a converged F_x; 1e-5 costs 4 % more steps than 1e-3 and cuts the
        /// largest error on the default grid from 3.7e-4 to 3.7e-6 m/s².
        #[field("Settled: |mean a_x| below", "m/s²", old = "settle_ax_tol_mps2")]
        pub ax_tol_mps2: f64,
        /// Length of the moving means of a_x, ψ̇ and ψ̇_ss [s] (`mean_s`, 0.15 s), in every
        /// phase.
        #[field("Moving-mean window", "s", old = "mean_window_s")]
        pub mean_window_s: f64,
        /// A car that has not settled this long after its external forces are full [s] is
        /// checked with its torque held fixed: if it keeps oscillating the point is infeasible
        /// (the car cannot hold it), if the oscillation dies the controller is retried at a
        /// quarter of its gains. A car still not calm this long after the gain test starts the
        /// ramp anyway. gggv 10; 0 turns both off (the reference waits until `stop.t_max_s`).
        #[field("Not settled after (then checked with the torque fixed)", "s", old = "settle_max_s")]
        pub max_s: f64,
    }
}

settings_group! {
    /// The gain test: a small steering step Δδ whose steady response gives κ = Δ(a_y cosβ)/Δδ,
    /// which sets the ramp's steering rate.
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct GainTestSettings {
        /// During the gain test the car stays "settled" while |v − v_set| is below this [m/s];
        /// otherwise the test restarts. 0.05 (the reference's settle tolerance) in both
        /// presets: the steering step itself adds tire drag, which the strict `settle`
        /// tolerances of the ramp start would count as a disturbance and restart the test
        /// forever; κ only sets the ramp rate, so it needs a calm car, not a converged one.
        #[field("Gain test goes on while |v − v_set| below", "m/s", old = "step_test_v_tol_mps")]
        pub v_tol_mps: f64,
        /// During the gain test the car stays "settled" while |mean a_x| is below this [m/s²]
        /// (0.1, the reference's settle tolerance).
        #[field("Gain test goes on while |mean a_x| below", "m/s²", old = "step_test_ax_tol_mps2")]
        pub ax_tol_mps2: f64,
        /// Steering step of the gain test Δδ [rad] (0.001).
        #[field("Gain-test steering step Δδ", "rad", old = "step_delta_rad")]
        pub delta_rad: f64,
        /// The step rises linearly to Δδ over this time [s] (reference 1.5 s; gggv 1.0 s).
        #[field("Gain-test rise time", "s", old = "step_rise_s")]
        pub rise_s: f64,
        /// κ is read this long after the gain test began [s] (reference 3.0 s; gggv 2.0 s, with
        /// the steadiness check below guarding against reading a response that still moves;
        /// κ only sets the ramp rate).
        #[field("κ read after", "s", old = "step_read_s")]
        pub read_s: f64,
        /// κ is read only once a_y·cosβ has changed by less than this rate over the
        /// moving-mean window [m/s³] (gggv 0.05, 5 % of the target ramp rate): a gain read on
        /// a lateral response that is still moving is no gain. The hold is extended by up to
        /// `hold_max_s`; a response that never settles (a car that is not open-loop stable
        /// near straight running, e.g. under hard braking) leaves κ unmeasured and the run
        /// `failed`. 0 turns the check off (reference).
        #[field("κ read once a_y changes slower than", "m/s³", old = "step_steady_ay_rate_mps3")]
        pub steady_ay_rate_mps3: f64,
        /// κ is read only once β has changed by less than this rate [rad/s] over each of the
        /// last two moving-mean windows (gggv 1e-3; the response to Δδ is 1e-4 to 7e-3 rad),
        /// and a_y cosβ by less than `steady_ay_rate_mps3` over each of them: a rate over one
        /// window is zero at the turning point of a diverging response.
        #[field("κ read once β changes slower than", "rad/s", old = "step_steady_beta_rate_radps")]
        pub steady_beta_rate_radps: f64,
        /// Longest extension of the gain-test hold while waiting for a steady response [s] (3).
        #[field("Longest wait for a steady a_y", "s", old = "step_hold_max_s")]
        pub hold_max_s: f64,
        /// Reference path only (`ramp.from_step` off): the test is complete after this time
        /// [s] once a_y·cosβ is below `return_ay_mps2` (1500 steps, 6 s).
        #[field("Reference: step test lasts at least", "s", old = "step_return_s")]
        pub return_s: f64,
        /// Reference path only: a_y·cosβ below which the car counts as straight again [m/s²].
        #[field("Reference: straight again below", "m/s²", old = "step_return_ay_mps2")]
        pub return_ay_mps2: f64,
    }
}

settings_group! {
    /// The steering ramp and how its samples are scored.
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct RampSettings {
        /// Target rate of the lateral-acceleration ramp [m/s³]: δ̇ = rate / κ (paper: 1).
        #[field("Target a_y ramp rate", "m/s³", old = "target_ay_rate_mps3")]
        pub target_ay_rate_mps3: f64,
        /// The ramp starts only while the yaw-error rate ė is below this [rad/s²] (0.1).
        #[field("Ramp starts when ė below", "rad/s²", old = "ramp_start_yaw_err_rate")]
        pub start_yaw_err_rate_radps2: f64,
        /// After the gain test, the ramp continues from Δδ (gggv) instead of returning to 0
        /// and waiting for a_y to decay (reference). The car is settled at Δδ, so nothing is
        /// lost but about 4 s of simulated time per run.
        #[field("Ramp continues from the step angle", "", old = "ramp_from_step")]
        pub from_step: bool,
        /// How the ramp is scored (gggv: the last stable sample before the instability; the
        /// reference: the running maximum unless the yaw error passed its limit).
        #[field("Ramp scored by", "", options = &[
            ("last-stable", "the last stable sample (gggv)"),
            ("reference", "the running maximum (reference)"),
        ], old = "scoring")]
        pub scoring: Scoring,
        /// A sample is stable when ė is below this [rad/s²] (`ddpsi_err_max`, 0.02); the
        /// oversteer limit is the last stable sample before the instability.
        #[field("Stable sample: ė below", "rad/s²", old = "yaw_err_rate_stable")]
        pub yaw_err_rate_stable_radps2: f64,
    }
}

settings_group! {
    /// When a run (its ramp, or the whole run) ends.
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct StopSettings {
        /// Open-loop instability when ė = |Δ mean ψ̇ − Δ mean ψ̇_ss| / t_s exceeds this
        /// [rad/s²] (`ddpsi_err_detect`, 0.1).
        #[field("Instability: ė above", "rad/s²", old = "yaw_err_rate_detect")]
        pub yaw_err_rate_detect_radps2: f64,
        /// Open-loop instability when e = |mean ψ̇ − mean ψ̇_ss| exceeds this [rad/s] (the
        /// paper's |a_y − vψ̇| > ε_th divided by v; 0.1).
        #[field("Instability: e above", "rad/s", old = "yaw_err_max")]
        pub yaw_err_max_radps: f64,
        /// Understeer peak found when the body a_y has not risen for this long [s] (2 s).
        #[field("Understeer peak: no rise for", "s", old = "no_increase_s")]
        pub no_increase_s: f64,
        /// The ramp ends when the steering request exceeds this [rad] (1).
        #[field("Steering limit", "rad", old = "delta_max_rad")]
        pub delta_max_rad: f64,
        /// The car has lost its speed when |v − v_set| exceeds this [m/s] (5).
        #[field("Speed lost: |v − v_set| above", "m/s", old = "speed_loss_mps")]
        pub speed_loss_mps: f64,
        /// Time limit of one run [s] (300).
        #[field("Time limit per run", "s", old = "t_max_s")]
        pub t_max_s: f64,
        /// A body acceleration beyond this [m/s²] means the simulation diverged (no car holds
        /// 10 g): the run is `failed`, not `infeasible` (gggv; the reference has no such check
        /// and reports a diverging model as having lost its speed). 0 turns the check off.
        #[field("Diverged: |a_x| or |a_y| above", "m/s²", old = "diverged_accel_mps2")]
        pub diverged_accel_mps2: f64,
        /// End a run as soon as a wheel locks or spins (slip ω r / v_x − 1 beyond ±0.5 for
        /// 0.2 s) before the ramp: the car is beyond its braking or traction limit (gggv; a
        /// model that reports no wheel speeds is never stopped so). The reference has no such
        /// check.
        #[field("Stop when a wheel locks or spins", "", old = "wheel_limits")]
        pub wheel_limits: bool,
    }
}

settings_group! {
    /// The stability search (`search.rs`): where the ramp alone cannot be trusted, held
    /// steering angles find the largest steady a_y. Each held-steering test moves the steering
    /// from a saved ramp state to δ and holds it; block means of a_y cosβ and β decide whether
    /// the car is steady there.
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct SearchSettings {
        /// Find the largest steady a_y of held steering angles where the ramp alone cannot be
        /// trusted (gggv). The reference has no such search.
        #[field("Stability search with held steering", "", old = "stability_search")]
        pub enabled: bool,
        /// A limit sample whose yaw error e is below this [rad/s] is a clean, steady
        /// understeer peak of the ramp (gggv 0.01; at a clean peak of the double-track model e
        /// is below 0.001, at a passing state 0.04): the ramp's value stands. Any other end of
        /// the ramp is checked by the stability search.
        #[field("Clean understeer peak: e below", "rad/s", old = "clean_peak_yaw_err_radps")]
        pub clean_peak_yaw_err_radps: f64,
        /// Time over which the steering moves from the saved state's δ to the held δ [s].
        #[field("Hold: steering moves to δ in", "s", old = "hold.move_s")]
        pub move_s: f64,
        /// Length of the blocks whose means are compared [s].
        #[field("Hold: block length", "s", old = "hold.block_s")]
        pub block_s: f64,
        /// Steady when the change of a_y cosβ from block to block, and what is left of it
        /// when the changes shrink geometrically (Aitken's Δ²), are both below this [m/s²].
        #[field("Hold steady: a_y change below", "m/s²", old = "hold.ay_tol_mps2")]
        pub ay_tol_mps2: f64,
        /// The same for β [rad].
        #[field("Hold steady: β change below", "rad", old = "hold.beta_tol_rad")]
        pub beta_tol_rad: f64,
        /// Leaving when β has moved this far from where the hold started [rad].
        #[field("Hold leaving: β moved by", "rad", old = "hold.leave_beta_rad")]
        pub leave_beta_rad: f64,
        /// Leaving when a_y cosβ has fallen this share below the hold's largest value (a jump
        /// to another steady state), or risen to twice its start value (a spin).
        #[field("Hold leaving: a_y fell by the share", "–", old = "hold.leave_ay_share")]
        pub leave_ay_share: f64,
        /// Longest hold [s]; a hold still undecided then counts as not steady.
        #[field("Hold: longest", "s", old = "hold.max_s")]
        pub max_s: f64,
        /// The search stops when the best steady a_y cosβ is within this share of the fold
        /// value fitted to the steady holds (a_y ≈ a_f − c·√(δ_f − δ)).
        #[field("Search stops: best a_y within the share of the fold", "–", old = "hold.ay_rel_tol")]
        pub ay_rel_tol: f64,
        /// The search stops when the bracket of δ is narrower than this share of δ.
        #[field("Search stops: δ bracket narrower than the share", "–", old = "hold.delta_rel_tol")]
        pub delta_rel_tol: f64,
        /// Most held-steering tests per run.
        #[field("Search: most holds per run", "", old = "hold.max_holds")]
        pub max_holds: usize,
        /// The limit is the fold fitted through the steady holds below the bracket's top
        /// (a cosβ = a_f − c·√(δ_f − δ), δ_f within the bracket) when that fold lies at most
        /// this share above the best steady hold; otherwise the best steady hold itself.
        #[field("Fold taken when at most the share above the best hold", "–", old = "hold.fold_max_share")]
        pub fold_max_share: f64,
        /// The search stops when two fold fits in a row, each after a new hold, agree within
        /// this share of a_f, or a fit agrees this well with the a_y at which a car that left
        /// lingered (its bottleneck); a fit more than this share above that bottleneck is not
        /// taken.
        #[field("Search stops: fold fits agree within the share", "–", old = "hold.fit_rel_tol")]
        pub fit_rel_tol: f64,
        /// The search goes on placing holds towards the fitted fold until the best steady hold
        /// lies at most this share of the fold below it (so that a held-steering check of the
        /// bracket, `gggv verify`, finds a steady state within 1 % of the reported fold), or
        /// until its other stop rules end it.
        #[field("Fold taken only with a steady hold within the share below it", "–", old = "hold.verified_share")]
        pub verified_share: f64,
        /// After a limit from the search, also hold 2, 5 and 10 times its largest steady δ,
        /// raised in 4 s from straight running, and record a steady state more than 1 % above
        /// the limit: a stable branch detached from the one that grows from straight running
        /// (three more 64 s holds per searched run; the limit does not change).
        #[field("Also look for a detached stable branch above the fold", "")]
        pub detached_scan: bool,
    }
}

settings_group! {
    /// How each control period `dt_s` is integrated.
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct IntegrationSettings {
        /// Each control period `dt_s` is integrated in equal substeps no longer than this share
        /// of the step the model reports as the longest stable one in its current state
        /// (`VehicleModel::stable_step_s`; the double-track model's wheel-spin/slip loop under
        /// high load at low speed). gggv 1 (1/3 while the dynamics saw the lagged wheel speeds); 0
        /// turns substeps off (the reference's fixed
        /// step).
        #[field("Substeps: share of the model's stable step", "–", old = "substep_margin")]
        pub substep_margin: f64,
        /// Every 32 control periods (from the PID's start on) the model's step reports its
        /// local error (`VehicleModel::step_with_error`, in units of each state's scale); above
        /// this the run takes twice the substeps from then on. gggv 0.05: on the double-track
        /// model ordinary transients stay below 0.008, while a step too long for the state
        /// (MF52 at 90 m/s, g̃ = 34.3, 2 ms) settles on a spurious fixed point of the step with
        /// an error of 0.3–0.6 that never goes away (a_y cosβ 21.60 there against 19.92 at 1
        /// and 0.5 ms). 0 turns the check off (the reference's fixed step).
        #[field("Step check: more substeps above the error", "–", old = "step_tol")]
        pub step_tol: f64,
        /// Each evaluation of the model sees the wheel speeds of the evaluation before it, as
        /// upstream's double-track model does (spec §1.4: the reference procedure's). gggv
        /// off: each stage sees its own, so the step converges to the model's continuous
        /// motion. The lag is an O(h) error that feeds energy into a wheel's slip mode; where
        /// a wheel sits near its force peak (low speed, high load) it makes the wheel
        /// oscillate at steering angles the car holds, and the limit depend on the step (MF52
        /// v = 10, g̃ = 34.3, a_x = −30: with it 7.19 m/s² at 2 ms, without it 9.41 at 2 ms
        /// and 9.30 at 0.5 ms before the holds saw the wheel's own oscillation).
        #[field("Dynamics sees the previous stage's wheel speeds (upstream)", "")]
        pub lagged_wheel_speeds: bool,
    }
}

macro_rules! default_from_gggv {
    ($($ty:ident => $field:ident),* $(,)?) => {
        $(
            impl Default for $ty {
                fn default() -> Self {
                    ManeuverSettings::default().$field
                }
            }
        )*
    };
}

default_from_gggv!(
    SpeedSettings => speed,
    ExtForceSettings => ext_force,
    SettleSettings => settle,
    GainTestSettings => gain_test,
    RampSettings => ramp,
    StopSettings => stop,
    SearchSettings => search,
    IntegrationSettings => integration,
);
