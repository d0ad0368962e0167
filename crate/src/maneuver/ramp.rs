//! The ramp: δ rises at δ̇ = (target rate) / κ until the understeer peak (a_y stops
//! rising), open-loop instability (the yaw-rate form of |a_y − vψ̇| > ε_th) or a limit of
//! the steering or the speed; on the way it saves the plant's state for the stability
//! search.

use super::phases::{Counts, LimitSample, Signals};
use super::plant::Saved;
use super::search::Snapshot;
use super::{ManeuverSettings, Scoring, StopReason};
use crate::model::VehicleModel;

/// Time between two ramp states saved for the stability search [s].
pub(super) const SNAPSHOT_EVERY_S: f64 = 0.1;
/// Most saved ramp states; beyond it every other one is dropped and the spacing doubled.
pub(super) const MAX_SNAPSHOTS: usize = 512;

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
    /// Reference scoring: the last stable sample at the first sample with e > `stop.yaw_err_max_radps`.
    flagged: Option<Option<LimitSample>>,
    no_increase: u64,
    /// Samples of the ramp so far.
    samples: u64,
    /// A wheel locked or spun at some sample of the ramp: its a_y peak is then no clean
    /// understeer peak (MF52 v = 20, g̃ = 24.5, a_x = −28: the braked inner front wheel passes
    /// its force peak as the turn unloads it, and locks just after the ramp's a_y peak).
    pub slid: bool,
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
            samples: 0,
            slid: false,
            snaps: Vec::new(),
            snap_every: n.snap_every,
            next_snap: i + 1,
        }
    }

    /// The ramp's rate δ̇ [rad/s].
    pub fn rate(&self) -> f64 {
        self.rate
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
            yaw_err_kin: o.yaw_err_kin,
            delta: self.delta,
        };
        self.slid |= o.wheel_slid;
        self.samples += 1;
        if self.running_max.is_none_or(|m| here.ay_vf > m.ay_vf) {
            self.running_max = Some(here);
        }
        if o.yaw_err_rate < s.ramp.yaw_err_rate_stable_radps2 {
            self.last_stable = Some(here);
        }
        match s.ramp.scoring {
            Scoring::LastStable => {
                let armed = self.samples > n.ramp_arm;
                if o.yaw_err > s.stop.yaw_err_max_radps
                    || (armed && o.yaw_err_rate > s.stop.yaw_err_rate_detect_radps2)
                {
                    return Err(RampEnd {
                        reason: StopReason::Instability,
                        limit: self.last_stable,
                        unstable: true,
                    });
                }
            }
            Scoring::Reference => {
                if o.yaw_err > s.stop.yaw_err_max_radps && self.flagged.is_none() {
                    self.flagged = Some(self.last_stable);
                }
                if o.yaw_err_rate > s.stop.yaw_err_rate_detect_radps2 {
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
        if self.delta > s.stop.delta_max_rad {
            return Err(self.end(StopReason::SteeringLimit, s));
        }
        self.delta += self.rate * s.dt_s;
        Ok(self.delta)
    }

    /// The ramp ends for a reason other than its instability rule (a peak, the steering or
    /// speed limit): gggv takes the running maximum, the reference its flag.
    pub fn end(&self, reason: StopReason, s: &ManeuverSettings) -> RampEnd {
        match (s.ramp.scoring, self.flagged) {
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
