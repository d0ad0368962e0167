//! The phases of one run and the order they come in ([`Sequence`], the run's [`Driver`]):
//! settle (with its check of a car that does not settle), the gain test, the reference's
//! return to straight running, the wait for a calm car, and the ramp. Each phase is a small
//! type with its own stop rules; a phase that ends hands the same sample to the next one.

use super::drive::{Control, Driver};
use super::gain::{GainStep, GainTest};
use super::plant::{Observation, Plant, Saved};
use super::ramp::{Ramp, RampEnd, SNAPSHOT_EVERY_S};
use super::wheels::{sliding, WheelWatch, WHEEL_HOLD_S};
use super::{ManeuverSettings, Phase, Scoring, Status, StopDetail, StopReason};
use crate::model::{VehicleModel, WHEELS};

/// A candidate limit sample of the ramp.
#[derive(Clone, Copy, Debug)]
pub(super) struct LimitSample {
    pub ay_vf: f64,
    pub ay_body: f64,
    /// tan β.
    pub q: f64,
    /// The yaw error against the kinematic steady yaw rate (`Observation::yaw_err_kin`).
    pub yaw_err_kin: f64,
    /// The steering angle the sample was taken under [rad].
    pub delta: f64,
}

/// The signals of one sample the gain test and the ramp read, by value (so the sample itself
/// can stay in registers).
#[derive(Clone, Copy, Debug)]
pub(super) struct Signals {
    pub i: u64,
    pub calm: bool,
    pub ay_vf: f64,
    pub ay_body: f64,
    pub prev_ay: Option<f64>,
    pub q: f64,
    pub ay_rate: f64,
    pub yaw_err: f64,
    pub yaw_err_kin: f64,
    pub yaw_err_rate: f64,
    /// A wheel locked or spinning ([`sliding`]).
    pub wheel_slid: bool,
}

impl Signals {
    #[inline(always)]
    pub fn of(o: &Observation) -> Self {
        Self {
            i: o.i,
            calm: o.calm,
            ay_vf: o.ay_vf,
            ay_body: o.out.a_y_mps2,
            prev_ay: o.prev_ay,
            q: o.q,
            ay_rate: o.ay_rate,
            yaw_err: o.yaw_err,
            yaw_err_kin: o.yaw_err_kin,
            yaw_err_rate: o.yaw_err_rate,
            wheel_slid: sliding(o).contains(&true),
        }
    }
}

/// Step counts of the phases.
#[derive(Clone, Copy, Debug)]
pub(super) struct Counts {
    pub rise: u64,
    pub read: u64,
    pub ret: u64,
    pub no_increase: u64,
    pub hold_max: u64,
    /// Length of the moving-mean window [s] (a whole number of steps).
    pub window_s: f64,
    /// Steps between two saved ramp states.
    pub snap_every: u64,
    /// Samples a wheel must stay locked or spinning before the run ends.
    pub wheel_hold: u64,
    /// Samples the car may take to settle once the forces are full before it is checked.
    pub settle_max: u64,
    /// Samples of the check with the torque held fixed.
    pub check: u64,
    /// Ramp samples before its yaw-error-rate rule is armed.
    pub ramp_arm: u64,
}

impl Counts {
    pub fn new(s: &ManeuverSettings, n_mean: u64) -> Self {
        let window_s = n_mean as f64 * s.dt_s;
        Self {
            rise: s.steps(s.gain_test.rise_s).max(1),
            read: s.steps(s.gain_test.read_s),
            ret: s.steps(s.gain_test.return_s),
            no_increase: s.steps(s.stop.no_increase_s),
            hold_max: s.steps(s.gain_test.hold_max_s),
            window_s,
            snap_every: s.steps(SNAPSHOT_EVERY_S).max(1),
            wheel_hold: s.steps(WHEEL_HOLD_S).max(1),
            settle_max: s.steps(s.settle.max_s),
            check: s.steps(CHECK_S).max(4),
            ramp_arm: s.steps(RAMP_ARM_S),
        }
    }
}

/// Time from the ramp's start before gggv's ramp stops on the yaw-error rate [s]. The step
/// from a held δ to δ̇ = (1 m/s³)/κ starts a transient of the steering and the side slip
/// (a_y = v (ψ̇ + β̇), so the yaw error is the side-slip rate, and at low speed the kinematic
/// side slip β ≈ l_r a_y / v² makes it (l_r / v²)·(1 m/s³)): MF52 at v = 5 m/s, g̃ = 9.81,
/// a_x = 0 (δ̇ = 0.128 rad/s): ė peaks at 0.33 rad/s² 0.15 s into the ramp and is below
/// 0.04 rad/s² after 0.3 s, while the yaw error itself levels off at 0.056 rad/s; the rule
/// fired 40 ms into the ramp, at a_y 0.09 m/s², while the car holds 2.30 m/s² at the steering
/// limit. The yaw-error rule itself stays armed, and the stability search judges the limit.
const RAMP_ARM_S: f64 = 0.5;
/// Length of the settle check with the torque held fixed [s].
const CHECK_S: f64 = 2.0;
/// An a_x oscillation smaller than this [m/s², peak to peak] at the end of the check has
/// died out.
const CHECK_AX_MPS2: f64 = 0.05;
/// The settle check's retry runs the speed controller at this share of its gains.
const RETRY_GAIN: f64 = 0.25;
/// Time constant of the torque mean the settle check holds [s].
const TORQUE_MEAN_S: f64 = 0.5;
/// The gain test is retried with a step this share of the one the car did not hold, from
/// the settled straight-running state it started from, up to `RETRY_STEPS` times: where the
/// car spun off under the step, where its response still grew at the longest wait, and where
/// it left calm under the step (the tire drag of the step's turn took v or a_x out of the
/// gain test's tolerances: the step is not small for this car). Near its critical speed a
/// car's straight-running gain is large (ocd-mf-simple at v = 90, g̃ = 9.8, a_x = −16: κ ≈
/// 19,000 m/s²/rad, so 0.001 rad takes a_y from 0 to 14.5 m/s² in 3 s); settling again from
/// the turn and restarting the same step repeated itself to the digit until the time limit.
/// A car that does not hold even the smallest step straight running does not hold: at
/// v = 90, g̃ = 4.9, a_x = −14 a_y grows as e^(1.0 t) after 10⁻⁴ and 10⁻⁵ rad alike.
const STEP_RETRY_SHARE: f64 = 0.1;
const RETRY_STEPS: u32 = 2;
/// A car that leaves calm under the step while a_y cosβ has moved less than this from the
/// test's start [m/s²] was not disturbed by the step's turn (e.g. driven wheels that spin up
/// and grip in turn): it settles again, and the settle check names its limit. The settle's
/// longest wait counts from the first such restart, and once it has passed the check runs
/// even where the car looks settled for a moment: MF52 at v = 10, g̃ = 24.5, a_x = 16 passes
/// the settle test for a sample every 50 ms while its rear slip swings between 0.014 and 0.055
/// (a_x between −9.3 and 3.1 m/s²), and settle and step test took turns until the time limit.
const STEP_TURN_MPS2: f64 = 0.5;

/// How the run's phases ended (built once per run, so its size does not matter).
#[allow(clippy::large_enum_variant)]
pub(super) enum End<M> {
    /// Before or without a ramp result.
    Plain(Status, StopReason, Option<StopDetail>),
    /// The ramp ended.
    Ramp(RampEnd, Ramp<M>),
}

/// Where the run is.
enum Stage<M> {
    /// External forces ramp in, the PID holds v, δ = 0; the gain test starts once settled.
    Settle { since: u64 },
    /// The car did not settle: the torque is held at its mean to see whether the car or the
    /// controller oscillates.
    Check(Check),
    /// The gain test.
    Gain(GainTest),
    /// Reference procedure: δ back at 0 until a_y has decayed (from step `start` on).
    Return { start: u64 },
    /// κ is known; the ramp starts from `delta` on a settled, calm car.
    WaitRamp { delta: f64, since: u64 },
    /// δ rises at δ̇.
    Ramp(Ramp<M>),
}

/// The settle check: a_x's spread early and late in a stretch with the torque held fixed.
#[derive(Clone, Copy, Debug)]
struct Check {
    start: u64,
    torque: f64,
    early: (f64, f64),
    late: (f64, f64),
}

/// The run's phases in order, as one [`Driver`].
pub(super) struct Sequence<'a, M> {
    s: &'a ManeuverSettings,
    n: Counts,
    stage: Stage<M>,
    /// The gain κ [m/s² per rad], once measured.
    pub kappa: Option<f64>,
    /// The ramp rate δ̇ [rad/s], once κ is known.
    pub delta_rate: Option<f64>,
    /// (δ sent, a_y cosβ) of the last sample.
    sent: (f64, f64),
    wheels: WheelWatch,
    torque_mean: f64,
    /// The settle check found a decaying oscillation once and slowed the controller.
    retried: bool,
    /// The gain test's step [rad] and how often it was made smaller.
    step: f64,
    step_retries: u32,
    /// The sample of the first restart of the gain test from a car that left calm.
    restart_since: Option<u64>,
    /// The settled plant the gain test started from.
    gain_start: Option<Saved<M>>,
    n_mean: u64,
}

impl<'a, M: VehicleModel> Sequence<'a, M> {
    pub fn new(s: &'a ManeuverSettings, n_mean: u64) -> Self {
        Self {
            s,
            n: Counts::new(s, n_mean),
            stage: Stage::Settle { since: 0 },
            kappa: None,
            delta_rate: None,
            sent: (0.0, 0.0),
            wheels: WheelWatch::default(),
            torque_mean: 0.0,
            retried: false,
            step: s.gain_test.delta_rad,
            step_retries: 0,
            restart_since: None,
            gain_start: None,
            n_mean,
        }
    }

    fn plain(status: Status, reason: StopReason, detail: Option<StopDetail>) -> Control<End<M>> {
        Control::Done(End::Plain(status, reason, detail))
    }

    /// Ends the ramp: the stage becomes settling again (it is not used any more).
    fn end_ramp(&mut self, e: RampEnd) -> Control<End<M>> {
        let Stage::Ramp(r) = std::mem::replace(&mut self.stage, Stage::Settle { since: 0 }) else {
            unreachable!("the stage is the ramp")
        };
        Control::Done(End::Ramp(e, r))
    }

    /// The stages before the ramp: δ for this sample, or the end of the run.
    fn before_ramp(&mut self, o: &Observation, plant: &mut Plant<M>) -> Control<End<M>> {
        let s = self.s;
        let n = self.n;
        loop {
            // `None`: the stage changed, and the new one takes this sample.
            let answer = match self.stage {
                Stage::Settle { since } => self.settle(since, o, plant),
                Stage::Check(_) => self.check(o, plant),
                Stage::Gain(_) => self.gain(o, plant),
                Stage::Return { start } => {
                    if o.settled
                        && o.i - start > n.ret.saturating_sub(n.read)
                        && o.ay_vf < s.gain_test.return_ay_mps2
                    {
                        self.stage = Stage::WaitRamp {
                            delta: 0.0,
                            since: o.i,
                        };
                        None
                    } else {
                        Some(Control::Steer(0.0))
                    }
                }
                Stage::WaitRamp { delta, since } => {
                    // A car that takes longer than a settle to calm down at the step starts
                    // the ramp anyway: the ramp only needs κ, and the search checks the limit.
                    let waited = s.settle.max_s > 0.0 && o.i >= since + n.settle_max;
                    if (o.settled && o.yaw_err_rate < s.ramp.start_yaw_err_rate_radps2) || waited {
                        let rate = self.delta_rate.unwrap_or(0.0);
                        self.stage = Stage::Ramp(Ramp::new(delta, rate, o.i, &n));
                        None
                    } else {
                        Some(Control::Steer(delta))
                    }
                }
                // The ramp begins on this sample.
                Stage::Ramp(ref mut r) => Some(match r.sample(Signals::of(o), s, &n) {
                    Ok(d) => Control::Steer(d),
                    Err(e) => self.end_ramp(e),
                }),
            };
            if let Some(answer) = answer {
                return answer;
            }
        }
    }

    /// Settling straight since sample `since`: on to the gain test once settled; after the
    /// longest settle, on to the fixed-torque check.
    fn settle(
        &mut self,
        since: u64,
        o: &Observation,
        plant: &mut Plant<M>,
    ) -> Option<Control<End<M>>> {
        let waited =
            self.s.settle.max_s > 0.0 && o.i >= since.max(plant.c.full_ext) + self.n.settle_max;
        if o.settled && !(waited && self.restart_since.is_some()) {
            self.gain_start = Some(plant.save());
            self.stage = Stage::Gain(GainTest::new(Signals::of(o), self.n_mean, self.step));
            return None;
        }
        if waited {
            self.restart_since = None;
            plant.freeze_torque(Some(self.torque_mean));
            self.stage = Stage::Check(Check {
                start: o.i,
                torque: self.torque_mean,
                early: (f64::INFINITY, f64::NEG_INFINITY),
                late: (f64::INFINITY, f64::NEG_INFINITY),
            });
            return None;
        }
        Some(Control::Steer(0.0))
    }

    /// The fixed-torque check of a car that did not settle: the car's limit, our driver's
    /// oscillation (retried once with softer gains), or a slow settle that goes on.
    fn check(&mut self, o: &Observation, plant: &mut Plant<M>) -> Option<Control<End<M>>> {
        let (s, n) = (self.s, self.n);
        let Stage::Check(c) = &mut self.stage else {
            unreachable!("the stage is the check")
        };
        let k = o.i - c.start;
        let ax = o.out.a_x_mps2;
        let quarter = n.check / 4;
        let spread = |r: &mut (f64, f64)| *r = (r.0.min(ax), r.1.max(ax));
        if k < quarter {
            spread(&mut c.early);
        } else if k >= n.check - quarter {
            spread(&mut c.late);
        }
        if k + 1 < n.check {
            return Some(Control::Steer(0.0));
        }
        let (early, late) = (c.early.1 - c.early.0, c.late.1 - c.late.0);
        let (start, torque) = (c.start, c.torque);
        plant.freeze_torque(None);
        if late > CHECK_AX_MPS2 && late >= 0.5 * early {
            // With the inputs fixed the car keeps oscillating: the car, not the controller,
            // cannot hold this (v, a_x).
            let reason = if torque >= 0.0 {
                StopReason::TractionLimit
            } else {
                StopReason::BrakeLimit
            };
            let detail = StopDetail::at(start, s.dt_s, None);
            return Some(Self::plain(Status::Infeasible, reason, Some(detail)));
        }
        if early <= CHECK_AX_MPS2 && late <= CHECK_AX_MPS2 {
            // No oscillation at all: the car drifts off its speed (a force limit the
            // speed-loss check ends) or converges slowly; settle on.
            self.stage = Stage::Settle { since: o.i };
            return Some(Control::Steer(0.0));
        }
        if self.retried {
            let detail = StopDetail::at(start, s.dt_s, None);
            return Some(Self::plain(
                Status::Failed,
                StopReason::DriverOscillation,
                Some(detail),
            ));
        }
        // The oscillation died with the torque fixed: the controller drove it.
        self.retried = true;
        plant.scale_pid(RETRY_GAIN);
        self.stage = Stage::Settle { since: o.i };
        Some(Control::Steer(0.0))
    }

    /// The steering-step gain test: its δ, a restart, a smaller step from the settled state
    /// where the car diverged, or κ and on to the return or the ramp.
    fn gain(&mut self, o: &Observation, plant: &mut Plant<M>) -> Option<Control<End<M>>> {
        let (s, n) = (self.s, self.n);
        let Stage::Gain(g) = &mut self.stage else {
            unreachable!("the stage is the gain test")
        };
        match g.sample(Signals::of(o), s, &n) {
            GainStep::Steer(d) => Some(Control::Steer(d)),
            GainStep::Restart if g.response(&Signals::of(o)) < STEP_TURN_MPS2 => {
                let since = *self.restart_since.get_or_insert(o.i);
                self.stage = Stage::Settle { since };
                Some(Control::Steer(0.0))
            }
            GainStep::Restart | GainStep::Diverges => match self.gain_start.take() {
                Some(saved) if self.step_retries < RETRY_STEPS => {
                    // A smaller step from the settled straight-running state: a car whose
                    // fold lies below the first step, or whose gain is large, holds it.
                    self.step_retries += 1;
                    self.step *= STEP_RETRY_SHARE;
                    *plant = Plant::resume(&saved, plant.c);
                    self.stage = Stage::Settle { since: plant.steps };
                    Some(Control::Again)
                }
                _ => {
                    let detail = StopDetail::at(o.i, s.dt_s, None);
                    Some(Self::plain(
                        Status::Infeasible,
                        StopReason::StraightUnstable,
                        Some(detail),
                    ))
                }
            },
            GainStep::Measured(k) => {
                let step = g.step();
                self.kappa = Some(k);
                // The reference ramps at whatever rate its κ gives, even a negative one.
                let usable = match s.ramp.scoring {
                    Scoring::LastStable => k > 0.0,
                    Scoring::Reference => k != 0.0,
                };
                if !(k.is_finite() && usable) {
                    return Some(Self::plain(
                        Status::Failed,
                        StopReason::KappaNotPositive,
                        None,
                    ));
                }
                self.delta_rate = Some(s.ramp.target_ay_rate_mps3 / k);
                self.stage = if s.ramp.from_step {
                    Stage::WaitRamp {
                        delta: step,
                        since: o.i,
                    }
                } else {
                    Stage::Return { start: o.i }
                };
                None
            }
        }
    }
}

impl<M: VehicleModel> Driver<M> for Sequence<'_, M> {
    type Output = End<M>;

    fn phase(&self) -> Phase {
        match self.stage {
            Stage::Settle { .. } => Phase::Settle,
            Stage::Check(_) => Phase::SettleCheck,
            Stage::Gain(_) => Phase::StepTest,
            Stage::Return { .. } => Phase::StepReturn,
            Stage::WaitRamp { .. } => Phase::WaitRamp,
            Stage::Ramp(_) => Phase::Ramp,
        }
    }

    #[inline(always)]
    fn sample(&mut self, o: &Observation, plant: &mut Plant<M>) -> Control<End<M>> {
        let s = self.s;
        if let Stage::Ramp(r) = &mut self.stage {
            if s.search.enabled && r.due(plant.steps) {
                r.keep(plant.save(), plant.steps, self.sent.0, self.sent.1);
            }
        }
        if o.active && o.speed_err.abs() > s.stop.speed_loss_mps {
            return match &self.stage {
                Stage::Ramp(r) => {
                    let e = r.end(StopReason::SpeedLost, s);
                    self.end_ramp(e)
                }
                _ => {
                    let detail = StopDetail::at(o.i, s.dt_s, None);
                    Self::plain(Status::Infeasible, StopReason::SpeedLost, Some(detail))
                }
            };
        }
        if o.i >= plant.c.max_steps {
            return Self::plain(Status::Failed, StopReason::TimeLimit, None);
        }
        let delta = match &mut self.stage {
            // The ramp, where most samples fall, goes first.
            Stage::Ramp(r) => match r.sample(Signals::of(o), s, &self.n) {
                Ok(d) => d,
                Err(e) => return self.end_ramp(e),
            },
            _ => {
                if s.stop.wheel_limits {
                    if let Some((reason, since, wheels)) = self.wheels.watch(o, self.n.wheel_hold) {
                        let detail = StopDetail::at(since, s.dt_s, Some(wheels));
                        return Self::plain(Status::Infeasible, reason, Some(detail));
                    }
                }
                self.torque_mean +=
                    (o.torque - self.torque_mean) * (s.dt_s / TORQUE_MEAN_S).min(1.0);
                match self.before_ramp(o, plant) {
                    Control::Steer(d) => d,
                    other => return other,
                }
            }
        };
        self.sent = (if o.active { delta } else { 0.0 }, o.ay_vf);
        Control::Steer(delta)
    }

    fn interrupted(&mut self, reason: StopReason, _last: &Observation) -> End<M> {
        End::Plain(Status::Failed, reason, None)
    }
}

impl StopDetail {
    /// The detail of a stop first seen at sample `i`, naming `wheels` where given.
    pub(super) fn at(i: u64, dt_s: f64, wheels: Option<[bool; 4]>) -> Self {
        Self {
            t_s: i as f64 * dt_s,
            wheels: wheels
                .map(|w| {
                    (0..4)
                        .filter(|&k| w[k])
                        .map(|k| WHEELS[k].to_string())
                        .collect()
                })
                .unwrap_or_default(),
        }
    }
}
