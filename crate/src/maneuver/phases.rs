//! The phases of one run, each with its own stop rules: [`GainTest`] measures κ, [`Ramp`]
//! raises δ and saves states for the stability search. Settling, the reference's return to
//! straight running and the wait for a calm car are one condition each, kept in
//! [`Stage`]'s match in `run`.

use super::plant::{Observation, Saved};
use super::search::Snapshot;
use super::steady::Trend;
use super::{ManeuverSettings, Scoring, StopReason};
use crate::model::VehicleModel;

/// A candidate limit sample of the ramp.
#[derive(Clone, Copy, Debug)]
pub(super) struct LimitSample {
    pub ay_vf: f64,
    pub ay_body: f64,
    /// tan β.
    pub q: f64,
    pub yaw_err: f64,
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
    pub yaw_err_rate: f64,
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
            yaw_err_rate: o.yaw_err_rate,
        }
    }
}

/// The gain test: a small steering step Δδ, held until the response is steady; κ = Δa_y/Δδ.
#[derive(Clone, Debug)]
pub(super) struct GainTest {
    start: u64,
    ay_at_start: f64,
    ay: Trend,
    beta: Trend,
}

/// What the gain test asks of the step.
pub(super) enum GainStep {
    /// Steer this δ and go on.
    Steer(f64),
    /// The car is no longer calm: back to settling.
    Restart,
    /// κ [m/s² per rad] was read on a steady response.
    Measured(f64),
    /// The run ends.
    Fail(StopReason),
}

impl GainTest {
    pub fn new(o: Signals, n_mean: u64) -> Self {
        Self {
            start: o.i,
            ay_at_start: o.ay_vf,
            ay: Trend::new(n_mean),
            beta: Trend::new(n_mean),
        }
    }

    pub fn sample(&mut self, o: Signals, s: &ManeuverSettings, n: &Counts) -> GainStep {
        if !o.calm {
            return GainStep::Restart;
        }
        let k = o.i - self.start;
        self.ay.push(o.ay_vf);
        self.beta.push(libm::atan(o.q));
        let steady = s.step_steady_ay_rate_mps3 <= 0.0 || self.steady(&o, s, n.window_s);
        if !steady && k >= n.read + n.hold_max {
            return GainStep::Fail(StopReason::KappaNotSteady);
        }
        if k >= n.read && steady {
            // gggv: the change of a_y over the step; the reference: a_y itself.
            let base = match s.scoring {
                Scoring::LastStable => self.ay_at_start,
                Scoring::Reference => 0.0,
            };
            return GainStep::Measured((o.ay_vf - base) / s.step_delta_rad);
        }
        GainStep::Steer(s.step_delta_rad * ((k + 1).min(n.rise) as f64 / n.rise as f64))
    }

    /// The response is steady: a_y cosβ's rate over the moving-mean window below
    /// `step_steady_ay_rate_mps3`, and over each of the last two whole windows too, β's
    /// below `step_steady_beta_rate_radps` over both, and the yaw error below
    /// `clean_peak_yaw_err_radps`.
    fn steady(&self, o: &Signals, s: &ManeuverSettings, window_s: f64) -> bool {
        let ay_tol = s.step_steady_ay_rate_mps3 * window_s;
        let beta_tol = s.step_steady_beta_rate_radps * window_s;
        let (a1, a2) = self.ay.changes();
        let (b1, b2) = self.beta.changes();
        o.ay_rate.abs() < s.step_steady_ay_rate_mps3
            && self.ay.ready()
            && a1.abs() < ay_tol
            && a2.abs() < ay_tol
            && b1.abs() < beta_tol
            && b2.abs() < beta_tol
            && o.yaw_err < s.clean_peak_yaw_err_radps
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
}

impl Counts {
    pub fn new(s: &ManeuverSettings, n_mean: u64) -> Self {
        Self {
            rise: s.steps(s.step_rise_s).max(1),
            read: s.steps(s.step_read_s),
            ret: s.steps(s.step_return_s),
            no_increase: s.steps(s.no_increase_s),
            hold_max: s.steps(s.step_hold_max_s),
            window_s: n_mean as f64 * s.dt_s,
            snap_every: s.steps(SNAPSHOT_EVERY_S).max(1),
        }
    }
}

/// Time between two ramp states saved for the stability search [s].
const SNAPSHOT_EVERY_S: f64 = 0.1;
/// Most saved ramp states; beyond it every other one is dropped and the spacing doubled.
const MAX_SNAPSHOTS: usize = 512;

/// How the ramp ended.
#[derive(Clone, Copy, Debug)]
pub(super) struct RampEnd {
    pub reason: StopReason,
    /// The limit sample by the ramp's scoring, and whether it flags open-loop instability.
    pub limit: Option<LimitSample>,
    pub unstable: bool,
}

/// The ramp: δ rises at δ̇ until a stop rule fires.
pub(super) struct Ramp<M> {
    pub delta: f64,
    rate: f64,
    running_max: Option<LimitSample>,
    last_stable: Option<LimitSample>,
    /// Reference scoring: the last stable sample at the first sample with e > `yaw_err_max`.
    flagged: Option<Option<LimitSample>>,
    no_increase: u64,
    /// States saved for the stability search.
    pub snaps: Vec<Snapshot<M>>,
    snap_every: u64,
    next_snap: u64,
}

impl<M: VehicleModel> Ramp<M> {
    pub fn new(delta: f64, rate: f64, i: u64, n: &Counts) -> Self {
        Self {
            delta,
            rate,
            running_max: None,
            last_stable: None,
            flagged: None,
            no_increase: 0,
            snaps: Vec::new(),
            snap_every: n.snap_every,
            next_snap: i + 1,
        }
    }

    /// The largest a_y cosβ of the ramp so far.
    pub fn running_max_vf(&self) -> f64 {
        self.running_max.map_or(0.0, |m| m.ay_vf)
    }

    /// Whether a saved state is due at step `steps`.
    #[inline]
    pub fn due(&self, steps: u64) -> bool {
        steps >= self.next_snap
    }

    /// Keeps `saved` (the plant before its next step, at step `steps`).
    pub fn keep(&mut self, saved: Saved<M>, steps: u64, delta_sent: f64, ay_vf: f64) {
        if self.snaps.len() >= MAX_SNAPSHOTS {
            let mut keep = false;
            self.snaps.retain(|_| {
                keep = !keep;
                keep
            });
            self.snap_every *= 2;
        }
        self.snaps.push(Snapshot {
            saved,
            delta: delta_sent,
            ay_vf,
        });
        self.next_snap = steps + self.snap_every;
    }

    /// One ramp sample: the stop rules, then δ += δ̇·t_s.
    #[inline(always)]
    pub fn sample(&mut self, o: Signals, s: &ManeuverSettings, n: &Counts) -> Result<f64, RampEnd> {
        let here = LimitSample {
            ay_vf: o.ay_vf,
            ay_body: o.ay_body,
            q: o.q,
            yaw_err: o.yaw_err,
            delta: self.delta,
        };
        if self.running_max.is_none_or(|m| here.ay_vf > m.ay_vf) {
            self.running_max = Some(here);
        }
        if o.yaw_err_rate < s.yaw_err_rate_stable {
            self.last_stable = Some(here);
        }
        match s.scoring {
            Scoring::LastStable => {
                if o.yaw_err > s.yaw_err_max || o.yaw_err_rate > s.yaw_err_rate_detect {
                    return Err(RampEnd {
                        reason: StopReason::Instability,
                        limit: self.last_stable,
                        unstable: true,
                    });
                }
            }
            Scoring::Reference => {
                if o.yaw_err > s.yaw_err_max && self.flagged.is_none() {
                    self.flagged = Some(self.last_stable);
                }
                if o.yaw_err_rate > s.yaw_err_rate_detect {
                    return Err(self.end(StopReason::Instability, s));
                }
            }
        }
        match o.prev_ay {
            Some(p) if o.ay_body > p => self.no_increase = 0,
            _ => self.no_increase += 1,
        }
        if self.no_increase > n.no_increase {
            return Err(self.end(StopReason::PeakFound, s));
        }
        if self.delta > s.delta_max_rad {
            return Err(self.end(StopReason::SteeringLimit, s));
        }
        self.delta += self.rate * s.dt_s;
        Ok(self.delta)
    }

    /// The ramp ends for a reason other than its instability rule (a peak, the steering or
    /// speed limit): gggv takes the running maximum, the reference its flag.
    pub fn end(&self, reason: StopReason, s: &ManeuverSettings) -> RampEnd {
        match (s.scoring, self.flagged) {
            (Scoring::Reference, Some(limit)) => RampEnd {
                reason,
                limit,
                unstable: true,
            },
            _ => RampEnd {
                reason,
                limit: self.running_max,
                unstable: false,
            },
        }
    }
}
