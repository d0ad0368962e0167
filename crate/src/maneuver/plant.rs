//! The plant of one run: the model with its speed controller, external forces and the
//! moving means of its signals. Every phase sees the model through one [`Observation`] per
//! control period and answers with a steering angle; the plant turns that into inputs and
//! integrates the model over the period (in substeps where the model's stable step asks for
//! them). A `Plant` is `Clone`, so the stability search can hold the steering from a state
//! saved during the ramp (`search.rs`).

use std::sync::atomic::{AtomicBool, Ordering};

use super::filters::Delay;
use super::{
    DriveSettings, ManeuverSettings, MovingMean, Phase, Sample, SettleSignal, SpeedPid, StopReason,
    Target, TimeSeries,
};
use crate::model::{InitialState, Inputs, Outputs, VehicleModel, G_MPS2};

/// The constants of a run, in steps and forces.
#[derive(Clone, Copy, Debug)]
pub(super) struct Consts {
    pub dt: f64,
    pub v_set: f64,
    pub radii: (f64, f64),
    pub mass: f64,
    fx_ext_full: f64,
    fz_ext_full: f64,
    pub n_mean: u64,
    pub wait_pid: u64,
    wait_ext: u64,
    inv_ext_ramp: f64,
    inv_window_dt: f64,
    /// The first sample with the external forces at full value.
    pub full_ext: u64,
    pub max_steps: u64,
    /// Share of the model's stable step a substep may take (0: no substeps).
    substep_margin: f64,
    /// Largest error the model's step check may report ([`VehicleModel::step_with_error`];
    /// 0: never checked).
    step_tol: f64,
}

/// What the previous sample leaves for the moving means.
#[derive(Clone, Copy, Debug)]
struct Previous {
    v: f64,
    ay_vf: f64,
    ay: f64,
    ax: f64,
    yaw_err: f64,
}

/// One sample as the phases see it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Observation {
    /// Index of the sample (sample 0 is the state after reset; one per control period).
    pub i: u64,
    /// The model's outputs.
    pub out: Outputs,
    /// Speed √(v_x² + v_y²) [m/s].
    pub v: f64,
    /// tan β = v_y / v_x.
    pub q: f64,
    /// a_y cosβ [m/s²].
    pub ay_vf: f64,
    /// Body a_y of the previous sample, if any (for the ramp's "no increase" count).
    pub prev_ay: Option<f64>,
    /// Yaw error e = |mean ψ̇ − mean ψ̇_ss| with ψ̇_ss = a_y cosβ / v [rad/s] (the
    /// reference's form; 0 until the means are full).
    pub yaw_err: f64,
    /// The yaw error against the kinematic steady yaw rate a_y / (v cosβ) [rad/s]: zero in
    /// any steady turn. The reference's ψ̇_ss is short of it by ψ̇ sin²β, 0.01 rad/s at
    /// v = 10 m/s and β = 0.11 rad, so a steadiness test on it can never pass there.
    pub yaw_err_kin: f64,
    /// Yaw-error rate ė [rad/s²].
    pub yaw_err_rate: f64,
    /// Rate of a_y cosβ over the moving-mean window [m/s³] (∞ until it is full).
    pub ay_rate: f64,
    /// v_set − v [m/s].
    pub speed_err: f64,
    /// Strictly settled (gates the gain test and the ramp).
    pub settled: bool,
    /// Calm enough for the gain test to go on.
    pub calm: bool,
    /// Torque and steering are sent (after `speed.wait_s`).
    pub active: bool,
    /// Longitudinal slip ω r / v_x − 1 of each wheel (FL, FR, RL, RR); NaN for a model that
    /// reports no wheel speeds.
    pub slip: [f64; 4],
    /// The total torque sent after the previous sample [N·m].
    pub torque: f64,
    fx_ext: f64,
    fz_ext: f64,
}

impl Observation {
    /// An observation with every signal NaN (a model whose outputs are no longer finite).
    pub fn nan(i: u64) -> Self {
        let n = f64::NAN;
        Self {
            i,
            out: Outputs {
                v_x_mps: n,
                v_y_mps: n,
                a_x_mps2: n,
                a_y_mps2: n,
                yaw_rate_radps: n,
            },
            v: n,
            q: n,
            ay_vf: n,
            prev_ay: None,
            yaw_err: n,
            yaw_err_kin: n,
            yaw_err_rate: n,
            ay_rate: n,
            speed_err: n,
            settled: false,
            calm: false,
            active: false,
            slip: [n; 4],
            torque: n,
            fx_ext: n,
            fz_ext: n,
        }
    }
}

/// The model, its controller and filters: everything that moves from step to step.
#[derive(Clone, Debug)]
pub(super) struct Plant<M> {
    pub model: M,
    pub c: Consts,
    pid: SpeedPid,
    mean_ax: MovingMean,
    mean_yaw_err: MovingMean,
    window_v: Delay,
    window_ay: Delay,
    prev: Option<Previous>,
    /// Control periods taken so far (the index of the next sample).
    pub steps: u64,
    /// Model steps taken so far (substeps included).
    pub model_steps: u64,
    /// Substeps every period takes at least: doubled for the rest of the run whenever the
    /// model's step check fails.
    min_substeps: u64,
    /// Feedforward force [N]: −m·a_x,0 + F_x,ext(start), fixed when the PID starts.
    ff_base: Option<f64>,
    /// The total torque last sent [N·m].
    torque: f64,
    /// While set, this total torque is sent instead of the controller's (the settle check
    /// holds the inputs fixed to tell the car's oscillation from the controller's).
    frozen_torque: Option<f64>,
}

impl<M: VehicleModel> Plant<M> {
    /// Resets `model` to straight running at the target's speed and friction.
    pub fn new(mut model: M, target: &Target, s: &ManeuverSettings) -> Self {
        let dt = s.dt_s;
        let v_set = target.v_mps;
        let radii = model.rolling_radii_m();
        let (wf, wr) = (v_set / radii.0, v_set / radii.1);
        model.reset(&InitialState {
            v_x_mps: v_set,
            wheel_speed_radps: [wf, wf, wr, wr],
        });
        model.set_friction_scale(target.mu);
        model.set_wheel_speed_lag(s.integration.lagged_wheel_speeds);
        let mass = model.mass_kg();
        let n_mean = s.steps(s.settle.mean_window_s).max(1);
        let wait_ext = s.steps(s.ext_force.wait_s);
        let n_ext_ramp = s.ext_force_ramp_steps(target.ax_mps2, target.gz_mps2);
        let c = Consts {
            dt,
            v_set,
            radii,
            mass,
            fx_ext_full: -mass * target.ax_mps2,
            fz_ext_full: -mass * (target.gz_mps2 - G_MPS2),
            n_mean,
            wait_pid: s.steps(s.speed.wait_s),
            wait_ext,
            inv_ext_ramp: 1.0 / n_ext_ramp.max(1) as f64,
            inv_window_dt: 1.0 / (n_mean as f64 * dt),
            full_ext: wait_ext + n_ext_ramp,
            max_steps: s.steps(s.stop.t_max_s),
            substep_margin: s.integration.substep_margin,
            step_tol: s.integration.step_tol,
        };
        let n = n_mean as usize;
        Self {
            model,
            c,
            pid: SpeedPid::new(
                s.speed.kp_nm_per_mps,
                s.speed.ki_nm_per_m,
                s.speed.kd_nm_per_mps2,
                s.speed.torque_min_nm,
                s.speed.torque_max_nm,
            )
            .with_anti_windup(s.speed.anti_windup),
            mean_ax: MovingMean::new(n),
            mean_yaw_err: MovingMean::new(n),
            window_v: Delay::new(n),
            window_ay: Delay::new(n),
            prev: None,
            steps: 0,
            model_steps: 0,
            min_substeps: 1,
            ff_base: None,
            torque: 0.0,
            frozen_torque: None,
        }
    }

    /// What a held-steering test needs to go on from here: everything but the moving means'
    /// buffers, so saving it costs a copy of the model and no allocation of the plant's own.
    #[inline(always)]
    pub fn save(&self) -> Saved<M> {
        Saved {
            model: self.model.clone(),
            pid: self.pid,
            prev: self.prev,
            steps: self.steps,
            model_steps: self.model_steps,
            min_substeps: self.min_substeps,
            ff_base: self.ff_base,
            torque: self.torque,
        }
    }

    /// A plant going on from `saved`, its moving means empty again: the yaw error reads 0
    /// until they are full (0.15 s), and ė and the a_y rate, which the holds do not use, are
    /// meaningless until then.
    pub fn resume(saved: &Saved<M>, c: Consts) -> Self {
        let n = c.n_mean as usize;
        Self {
            model: saved.model.clone(),
            c,
            pid: saved.pid,
            mean_ax: MovingMean::new(n),
            mean_yaw_err: MovingMean::new(n),
            window_v: Delay::new(n),
            window_ay: Delay::new(n),
            prev: saved.prev,
            steps: saved.steps,
            model_steps: saved.model_steps,
            min_substeps: saved.min_substeps,
            ff_base: saved.ff_base,
            torque: saved.torque,
            frozen_torque: None,
        }
    }

    /// Holds the total torque at `torque` (or gives it back to the controller with `None`).
    pub fn freeze_torque(&mut self, torque: Option<f64>) {
        self.frozen_torque = torque;
    }

    /// Scales the speed controller's gains by `factor` (the settle check's retry).
    pub fn scale_pid(&mut self, factor: f64) {
        self.pid = self.pid.scaled(factor);
    }

    /// Reads the model and updates the moving means; a non-finite or diverged model, or a
    /// cancel request, ends the run.
    #[inline(always)]
    pub fn observe(
        &mut self,
        s: &ManeuverSettings,
        cancel: Option<&AtomicBool>,
        o: &mut Observation,
    ) -> Result<(), StopReason> {
        let i = self.steps;
        if i % 4096 == 0 && cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(StopReason::Cancelled);
        }
        let out = self.model.outputs();
        let finite = out.v_x_mps.is_finite()
            && out.v_y_mps.is_finite()
            && out.a_x_mps2.is_finite()
            && out.a_y_mps2.is_finite()
            && out.yaw_rate_radps.is_finite();
        if !finite {
            return Err(StopReason::NonFinite);
        }
        let limit = s.stop.diverged_accel_mps2;
        if limit > 0.0 && (out.a_x_mps2.abs() > limit || out.a_y_mps2.abs() > limit) {
            return Err(StopReason::Diverged);
        }
        let c = &self.c;
        let v = (out.v_x_mps * out.v_x_mps + out.v_y_mps * out.v_y_mps).sqrt();
        let q = if out.v_x_mps != 0.0 {
            out.v_y_mps / out.v_x_mps
        } else {
            0.0
        };
        // cos(atan q) = 1/√(1 + q²).
        let ay_vf = out.a_y_mps2 / (1.0 + q * q).sqrt();

        // Moving means over the samples [i − N, i): push the previous sample.
        let (mut yaw_err, mut yaw_err_kin, mut yaw_err_rate, mut ax_mean_valid, mut ax_mean) =
            (0.0, 0.0, 0.0, false, 0.0);
        let mut ay_rate = f64::INFINITY;
        if let Some(p) = self.prev {
            let old_err = self.mean_yaw_err.push(p.yaw_err);
            let old_v = self.window_v.push(p.v);
            let old_ay = self.window_ay.push(p.ay_vf);
            if s.settle.signal == SettleSignal::ModelAx {
                self.mean_ax.push(p.ax);
            }
            if i > c.n_mean {
                let signed = self.mean_yaw_err.mean();
                yaw_err = signed.abs();
                // mean(ψ̇ − a_y cosβ / v) − (a_y cosβ / v)·tan²β ≈ mean(ψ̇ − a_y / (v cosβ)).
                yaw_err_kin = (signed - ay_vf / v * q * q).abs();
                yaw_err_rate = (p.yaw_err - old_err).abs() * c.inv_window_dt;
                ax_mean_valid = true;
                ay_rate = (p.ay_vf - old_ay) * c.inv_window_dt;
                ax_mean = match s.settle.signal {
                    SettleSignal::Speed => (p.v - old_v) * c.inv_window_dt,
                    SettleSignal::ModelAx => self.mean_ax.mean(),
                };
            }
        }

        // External forces, ramped in linearly.
        let ramp_in = if i > c.wait_ext {
            ((i - c.wait_ext) as f64 * c.inv_ext_ramp).min(1.0)
        } else {
            0.0
        };
        let speed_err = c.v_set - v;
        let within = |v_tol: f64, ax_tol: f64| {
            i > c.full_ext && speed_err.abs() < v_tol && ax_mean_valid && ax_mean.abs() < ax_tol
        };
        let slip = match self.model.wheel_speeds_radps() {
            Some(w) if out.v_x_mps > 1.0 => {
                let (rf, rr) = c.radii;
                let inv = 1.0 / out.v_x_mps;
                [
                    w[0] * rf * inv - 1.0,
                    w[1] * rf * inv - 1.0,
                    w[2] * rr * inv - 1.0,
                    w[3] * rr * inv - 1.0,
                ]
            }
            _ => [f64::NAN; 4],
        };
        *o = Observation {
            i,
            out,
            v,
            q,
            ay_vf,
            prev_ay: self.prev.map(|p| p.ay),
            yaw_err,
            yaw_err_kin,
            yaw_err_rate,
            ay_rate,
            speed_err,
            settled: within(s.settle.v_tol_mps, s.settle.ax_tol_mps2),
            calm: within(s.gain_test.v_tol_mps, s.gain_test.ax_tol_mps2),
            active: c.wait_pid == 0 || i > c.wait_pid,
            slip,
            torque: self.torque,
            fx_ext: ramp_in * c.fx_ext_full,
            fz_ext: ramp_in * c.fz_ext_full,
        };
        Ok(())
    }

    /// Sends steering `delta` with the speed controller's torque, records the sample and
    /// integrates the model over one control period.
    #[inline(always)]
    pub fn actuate(
        &mut self,
        o: &Observation,
        delta: f64,
        phase: Phase,
        s: &ManeuverSettings,
        drive: &DriveSettings,
        record: Option<&mut Recorder<'_>>,
    ) {
        let c = &self.c;
        let torque = if let Some(t) = self.frozen_torque {
            t
        } else if o.active {
            let bias = if s.speed.feedforward {
                let base = *self
                    .ff_base
                    .get_or_insert(-c.mass * o.out.a_x_mps2 + o.fx_ext);
                drive.torque_for_force(base - o.fx_ext, c.radii)
            } else {
                0.0
            };
            self.pid.update(o.speed_err, c.dt, bias)
        } else {
            0.0
        };
        self.torque = torque;
        let steer = if o.active { delta } else { 0.0 };
        let wheel_torque_nm = if s.speed.brake_torque_per_wheel && torque < 0.0 {
            // The reference's split: each front wheel gets the front share of the whole
            // torque, each rear wheel the rear share (qss-procedure §2).
            let f = drive.brake_front_share * torque;
            let r = (1.0 - drive.brake_front_share) * torque;
            [f, f, r, r]
        } else {
            drive.split(torque)
        };
        self.model.set_inputs(&Inputs {
            steering_rad: steer,
            wheel_torque_nm,
            ext_force_x_n: o.fx_ext,
            ext_force_z_n: o.fz_ext,
        });
        if let Some(rec) = record {
            let sample = Sample {
                t_s: rec.t0_s + (o.i - rec.i0) as f64 * c.dt,
                phase,
                delta_rad: steer,
                v_mps: o.v,
                ax_mps2: o.out.a_x_mps2,
                ay_mps2: o.out.a_y_mps2,
                yaw_rate_radps: o.out.yaw_rate_radps,
                beta_rad: libm::atan(o.q),
                torque_nm: torque,
                ext_force_x_n: o.fx_ext,
                ext_force_z_n: o.fz_ext,
                yaw_err_radps: o.yaw_err,
                yaw_err_rate_radps2: o.yaw_err_rate,
            };
            rec.series.samples.push(sample);
            let start = rec.series.signals.len();
            rec.series
                .signals
                .resize(start + rec.series.signal_names.len(), 0.0);
            self.model.signals(&mut rec.series.signals[start..]);
        }
        self.prev = Some(Previous {
            v: o.v,
            ay_vf: o.ay_vf,
            ay: o.out.a_y_mps2,
            ax: o.out.a_x_mps2,
            yaw_err: o.out.yaw_rate_radps - o.ay_vf / o.v,
        });
        self.advance();
    }

    /// Integrates one control period: one model step, or as many equal substeps as the
    /// model's stable step asks for (at most [`MAX_SUBSTEPS`]), and at least
    /// `min_substeps`. Every [`STEP_CHECK_EVERY`] periods the first substep checks its error;
    /// one past `step_tol` doubles `min_substeps` for the rest of the run.
    #[inline(always)]
    fn advance(&mut self) {
        let c = &self.c;
        let n = if c.substep_margin > 0.0 {
            let h = c.substep_margin * self.model.stable_step_s();
            if h >= c.dt {
                1
            } else {
                libm::ceil(c.dt / h).clamp(1.0, MAX_SUBSTEPS as f64) as u64
            }
        } else {
            1
        };
        let n = n.max(self.min_substeps).min(MAX_SUBSTEPS);
        let h = if n == 1 { c.dt } else { c.dt / n as f64 };
        let check =
            c.step_tol > 0.0 && self.steps > c.wait_pid && self.steps % STEP_CHECK_EVERY == 0;
        for k in 0..n {
            if check && k == 0 {
                let err = self.model.step_with_error(h);
                if err > c.step_tol && self.min_substeps < MAX_SUBSTEPS {
                    self.min_substeps = (2 * n).min(MAX_SUBSTEPS);
                }
            } else {
                self.model.step(h);
            }
        }
        self.steps += 1;
        self.model_steps += n;
    }
}

/// The work of a run: control periods and model steps (substeps included).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Work {
    pub periods: u64,
    pub model_steps: u64,
}

/// Most substeps of one control period.
pub(super) const MAX_SUBSTEPS: u64 = 64;

/// Periods between two checks of the model's step error.
pub(super) const STEP_CHECK_EVERY: u64 = 32;

/// A plant's state without its moving means (see [`Plant::save`]).
#[derive(Clone, Debug)]
pub(super) struct Saved<M> {
    model: M,
    pid: SpeedPid,
    prev: Option<Previous>,
    steps: u64,
    model_steps: u64,
    min_substeps: u64,
    ff_base: Option<f64>,
    torque: f64,
}

/// Where a series of samples is recorded, and how its time axis is laid.
pub(super) struct Recorder<'a> {
    pub series: &'a mut TimeSeries,
    /// Sample index of the series' time origin.
    pub i0: u64,
    /// Time of that sample [s].
    pub t0_s: f64,
}

impl<'a> Recorder<'a> {
    /// A recorder whose samples are timed from sample `i0` on, at `t0_s`, into a cleared
    /// `series` named with `model`'s signals.
    pub fn new<M: VehicleModel>(series: &'a mut TimeSeries, model: &M, i0: u64, t0_s: f64) -> Self {
        series.signal_names = model.signal_names().iter().map(|n| n.to_string()).collect();
        series.samples.clear();
        series.signals.clear();
        Self { series, i0, t0_s }
    }
}
