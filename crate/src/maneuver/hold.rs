//! One held-steering test of the stability search: from a saved state the steering moves to
//! δ and stays; block means of a_y cosβ, β and the yaw rate decide whether the car holds δ
//! (steady) or moves away from the state it started in (leaving).
//!
//! A rate alone cannot decide: it is zero at the turning point of a diverging trajectory.
//! And a change that grows is not yet a departure: the transient of a stable state can grow
//! for a while (the speed loop recovering the drag the steering added, heave and pitch
//! settling) before it decays. A hold is leaving only when the car has moved far from where
//! it started (β, the yaw error, a jump or a doubling of a_y, the speed) or when it runs
//! away fast: one or two modes fitted to the last ten block means (Prony's method,
//! `Trend::dominant_mode`), the dominant one real and growing by at least [`GROWTH_RATIO`]
//! per block (a spin), for [`GROWTH_BLOCKS`] blocks in a row. A slow growth decides nothing:
//! a stable car may climb slowly to the steady state of its δ. And a hold is steady only when
//! its motion has stopped and decays: the last changes and their geometric remainder below
//! tolerance, and the fitted dominant mode below 1 (a pause in a slow S-shaped climb is not a
//! steady state).
//!
//! The wheels are part of the state: a hold is steady only when each wheel's slip has
//! stopped moving too (within [`SLIP_TOL`] per block, or decaying to an agreed endpoint), and
//! a wheel that locks or spins ([`super::wheels`]) makes it leaving. Near a fold under braking
//! the slip of the braked inner front wheel can creep towards its force peak for many seconds
//! while a_y cosβ and β are still to 1e-3, then the wheel locks and the car slides into a
//! state of a tenth of the grip (ocd-mf-simple, v = 50 m/s, g̃ = 19.6 m/s², a_x = −26 m/s²,
//! δ = 0.012468 rad: the slip creeps −0.056 → −0.061 over a 6.5 s hold, the wheel locks 17.6 s
//! after the steering reached δ).

use serde::{Deserialize, Serialize};

use super::drive::{Control, Ctx, Driver};
use super::plant::{Observation, Plant};
use super::search::ay_corr;
use super::steady::Trend;
use super::wheels::{WheelWatch, WHEEL_HOLD_S};
use super::{Phase, StopReason};
use crate::model::VehicleModel;

/// How a held-steering test ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// a_y cosβ, β and the yaw rate stopped moving: the car holds this δ.
    Steady,
    /// The car left the state it started in: it spun, drifted away or jumped to another
    /// state (β or a_y moved far, the yaw error passed its limit, it ran away fast, the
    /// speed was lost or the simulation diverged), or it keeps oscillating about it.
    Leaving,
    /// Neither within `hold.max_s`; counted as not steady.
    Undecided,
}

/// One held-steering test.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HoldTest {
    /// The held steering angle δ [rad].
    pub delta_rad: f64,
    /// How the hold ended.
    pub verdict: Verdict,
    /// a_y,corr = a_y cosβ − a_x sinβ at the hold's last sample [m/s²].
    pub ay_corr_mps2: f64,
    /// a_y cosβ at the last sample [m/s²].
    pub ay_vf_mps2: f64,
    /// Body a_y at the last sample [m/s²].
    pub ay_body_mps2: f64,
    /// β at the last sample [rad].
    pub beta_rad: f64,
    /// Time the steering was held, the move to δ included [s].
    pub held_s: f64,
    /// Model steps of the hold.
    pub steps: u64,
    /// A leaving hold that passed a bottleneck (its changes shrank to a minimum, then grew):
    /// a_y cosβ at the slowest block [m/s²]. Just above a fold the car lingers at the fold's
    /// a_y before it leaves, so this estimates the fold value from above the fold.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bottleneck_ay_vf_mps2: Option<f64>,
    /// A steady verdict taken before the motion stopped: the hold's slow mode decayed as one
    /// exponential whose endpoint the last blocks agreed on, and the a_y and β above are that
    /// endpoint, not the last sample.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub extrapolated: bool,
    /// The time constant of that hold's slow mode [s] (near a fold it grows as
    /// 1/√(δ_f − δ)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decay_s: Option<f64>,
}

/// Blocks in a row at which the fitted dominant mode grows before a hold counts as leaving.
pub(super) const GROWTH_BLOCKS: u32 = 3;
/// Ratio per block of a fast-growing mode (per 0.25 s block: 1.3 is a growth rate of
/// 1 /s, a spin).
pub(super) const GROWTH_RATIO: f64 = 1.3;
/// The change that counts as a run-away, in steady tolerances.
pub(super) const GROWTH_TOLS: f64 = 10.0;
/// Blocks in a row of steady means over an oscillation before a hold counts as leaving.
pub(super) const OSCILLATING_BLOCKS: u32 = 16;
/// Largest relative residual of the mode fit for its verdict to count.
pub(super) const GROWTH_RESIDUAL: f64 = 0.3;
/// Blocks in a row whose extrapolated endpoints must agree for an extrapolated verdict.
pub(super) const ENDPOINT_BLOCKS: usize = 4;
/// Largest spread of those endpoints, as a share of the signal's own change over the same
/// blocks: an exponential approach has one endpoint; a slowing that is not exponential (the
/// bottleneck above a fold, x ≈ −1/t) moves its extrapolated endpoint by about half the
/// signal's change.
pub(super) const ENDPOINT_STILLNESS: f64 = 0.25;
/// Blocks after the move before a stalled motion counts ([`Hold::stalls`]).
pub(super) const STALL_AFTER_BLOCKS: u64 = 8;
/// Blocks in a row of a stalled motion before a hold counts as leaving.
pub(super) const STALL_BLOCKS: u32 = 4;
/// A speed error below this counts as recovered [m/s] (for [`Hold::stalls`]' rule).
pub(super) const RECOVERED_MPS: f64 = 1e-4;
/// Smallest change per block of a stalled motion, in steady tolerances.
pub(super) const STALL_TOLS: f64 = 0.25;
/// Largest extrapolated rest of the motion of a_y cosβ, in steady tolerances: near a fold the
/// approach is slower than exponential at first, so an endpoint extrapolated from it lies low
/// by a share of that rest; bounding the rest bounds the error.
pub(super) const ENDPOINT_TOLS: f64 = 10.0;

/// A wheel's slip oscillation (the spread of its second differences, [`SlipWobble`]) below
/// this is noise [–].
pub(super) const OSC_FLOOR: f64 = 1e-14;
/// Blocks between the two values whose ratio tells whether the oscillation grows.
pub(super) const OSC_LAG_BLOCKS: usize = 4;
/// That ratio above this is growth: a rate of 0.02 /s at 0.25 s blocks. While some wheel's
/// oscillation grows, a hold is not steady.
pub(super) const OSC_GROWTH: f64 = 1.02;
/// A hold is leaving when a wheel's oscillation grew by [`OSC_GROWTH`] in each of the last
/// [`OSC_LEAVING_SPANS`] spans of [`OSC_LAG_BLOCKS`] blocks and by this over them (a rate of
/// 0.044 /s): a growth that lasts. A lightly damped wheel mode that the car's slow settling
/// sweeps through can swell for seconds and die out again (MF52 v = 30, g̃ = 10,
/// a_x = −15.7, δ = 0.00153 rad: ×5 over 3 s, then gone; the car holds that δ).
pub(super) const OSC_LEAVING_GROWTH: f64 = 1.3;
/// See [`OSC_LEAVING_GROWTH`].
pub(super) const OSC_LEAVING_SPANS: usize = 6;

/// Each wheel's fast slip oscillation within the hold's blocks, block by block: the standard
/// deviation of the slip's second differences x_k − 2 x_{k−1} + x_{k−2} within the block.
/// A slow motion (the car settling or leaving, the speed loop recovering) has nearly constant
/// second differences within a block, so it does not count; an oscillation of the wheel's
/// slip mode (tens of Hz) does. Near its force peak a wheel's slip mode can lose its damping
/// (a Hopf bifurcation of the wheel with the car): the car's block means stay steady for
/// seconds while the oscillation, far below the tolerances on a_y and β, grows; it ends on a
/// limit cycle (MF52 at v = 10 m/s, g̃ = 34.3 m/s², a_x = −30 m/s²: steady at δ = 0.205
/// rad, at 0.224 rad the braked inner front wheel's slip swings between −0.13 and 0.01 after
/// 30 s, a_y between 5.0 and 10.7 m/s², at 2 ms and at 0.25 ms).
#[derive(Clone, Copy, Debug)]
struct SlipWobble {
    /// Per wheel: the last two samples, and the block's sums of second differences and of
    /// their squares.
    last: [[f64; 2]; 4],
    seen: u8,
    sum: [f64; 4],
    sq: [f64; 4],
    n: u64,
    /// The last blocks' values per wheel, newest last.
    rms: [[f64; 4]; OSC_LEAVING_SPANS * OSC_LAG_BLOCKS + 1],
    blocks: usize,
}

impl SlipWobble {
    fn new() -> Self {
        Self {
            last: [[0.0; 2]; 4],
            seen: 0,
            sum: [0.0; 4],
            sq: [0.0; 4],
            n: 0,
            rms: [[0.0; 4]; OSC_LEAVING_SPANS * OSC_LAG_BLOCKS + 1],
            blocks: 0,
        }
    }

    fn push(&mut self, slip: &[f64; 4]) {
        for (i, &x) in slip.iter().enumerate() {
            if self.seen >= 2 {
                let d2 = x - 2.0 * self.last[i][0] + self.last[i][1];
                self.sum[i] += d2;
                self.sq[i] += d2 * d2;
            }
            self.last[i] = [x, self.last[i][0]];
        }
        if self.seen >= 2 {
            self.n += 1;
        } else {
            self.seen += 1;
        }
    }

    /// Ends a block.
    fn end_block(&mut self) {
        let n = self.n.max(1) as f64;
        let rms = std::array::from_fn(|i| {
            let mean = self.sum[i] / n;
            (self.sq[i] / n - mean * mean).max(0.0).sqrt()
        });
        self.rms.rotate_left(1);
        self.rms[OSC_LEAVING_SPANS * OSC_LAG_BLOCKS] = rms;
        self.blocks += 1;
        (self.sum, self.sq, self.n) = ([0.0; 4], [0.0; 4], 0);
    }

    /// The value of wheel `i`, `back` blocks before the last.
    fn at(&self, i: usize, back: usize) -> f64 {
        self.rms[OSC_LEAVING_SPANS * OSC_LAG_BLOCKS - back][i]
    }

    /// Some wheel's oscillation grows over the last [`OSC_LAG_BLOCKS`] blocks (unknown
    /// before as many blocks: growing).
    fn growing(&self) -> bool {
        self.blocks <= OSC_LAG_BLOCKS
            || (0..4).any(|i| {
                self.at(i, 0) > OSC_FLOOR && self.at(i, 0) > OSC_GROWTH * self.at(i, OSC_LAG_BLOCKS)
            })
    }

    /// Some wheel's oscillation grew in each of the last [`OSC_LEAVING_SPANS`] spans and by
    /// [`OSC_LEAVING_GROWTH`] over them.
    fn grown(&self) -> bool {
        let (l, n) = (OSC_LAG_BLOCKS, OSC_LEAVING_SPANS);
        self.blocks > n * l
            && (0..4).any(|i| {
                let r: [f64; OSC_LEAVING_SPANS + 1] = std::array::from_fn(|k| self.at(i, k * l));
                r[0] > OSC_FLOOR
                    && r.windows(2).all(|w| w[0] > OSC_GROWTH * w[1])
                    && r[0] >= OSC_LEAVING_GROWTH * r[n]
            })
    }
}

/// Steady tolerance of a wheel's slip ω r / v_x − 1 per block (its last change and the rest
/// of its motion): a slip that creeps steadily has no rest and is never steady.
pub(super) const SLIP_TOL: f64 = 1e-4;

/// The endpoints ([`Trend::endpoint`]) of a signal's last [`ENDPOINT_BLOCKS`] blocks.
#[derive(Clone, Copy, Debug, Default)]
struct Endpoints {
    last: [f64; ENDPOINT_BLOCKS],
    rho: f64,
    n: usize,
}

impl Endpoints {
    /// Adds the endpoint of the block just completed; a block without one starts again.
    fn push(&mut self, e: Option<(f64, f64)>) {
        match e {
            Some((e, rho)) => {
                self.last.rotate_left(1);
                self.last[ENDPOINT_BLOCKS - 1] = e;
                self.rho = rho;
                self.n = (self.n + 1).min(ENDPOINT_BLOCKS);
            }
            None => self.n = 0,
        }
    }

    /// The endpoint and the mode's ratio per block, when the last [`ENDPOINT_BLOCKS`] agree
    /// within `tol` and within [`ENDPOINT_STILLNESS`] of the signal's change over them.
    fn agreed(&self, t: &Trend, tol: f64) -> Option<(f64, f64)> {
        if self.n < ENDPOINT_BLOCKS {
            return None;
        }
        let lo = self.last.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = self.last.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let motion = t.change_over(ENDPOINT_BLOCKS)?.abs();
        let spread = hi - lo;
        (spread < tol && spread <= ENDPOINT_STILLNESS * motion)
            .then_some((self.last[ENDPOINT_BLOCKS - 1], self.rho))
    }
}

/// The held-steering test as a [`Driver`]: the steering moves linearly from `delta_start`
/// to `delta` over `move_s`, then stays.
pub(super) struct Hold<'a> {
    cx: &'a Ctx<'a>,
    delta_start: f64,
    delta: f64,
    n_move: u64,
    n_max: u64,
    k: u64,
    t_ay: Trend,
    t_beta: Trend,
    t_yaw: Trend,
    e_ay: Endpoints,
    e_beta: Endpoints,
    e_yaw: Endpoints,
    /// Each wheel's slip, for a model that reports wheel speeds.
    t_slip: [Trend; 4],
    e_slip: [Endpoints; 4],
    /// Each wheel's slip oscillation within the blocks.
    slip_wobble: SlipWobble,
    /// Locked or spinning wheels.
    wheels: WheelWatch,
    wheel_hold: u64,
    /// Whether the hold starts from a steady state (the end of a steady hold).
    from_steady: bool,
    /// Blocks in a row whose motion stopped slowing down ([`Hold::stalls`]).
    stalled: u32,
    /// |speed error| at the end of the last block [m/s].
    speed_err: Option<f64>,
    /// Blocks in a row whose change of a_y cosβ or β grew by [`GROWTH_RATIO`].
    growth: u32,
    /// Blocks in a row whose means were steady while a_y cosβ oscillated within them.
    oscillating: u32,
    /// (a_y cosβ, β) at the start.
    origin: Option<(f64, f64)>,
    a_peak: f64,
    /// (|change|, block mean, block) of the slowest block after the move.
    slowest: Option<(f64, f64, u64)>,
}

/// How a hold ended, with its last sample.
pub(super) struct HoldEnd {
    pub verdict: Verdict,
    pub last: Observation,
    /// A steady verdict from the extrapolated endpoints: (a_y cosβ, β) there.
    pub endpoint: Option<(f64, f64)>,
    /// The ratio per block of the slow mode of a_y cosβ at an extrapolated verdict.
    pub decay_ratio: Option<f64>,
}

impl<'a> Hold<'a> {
    pub fn new(
        cx: &'a Ctx<'a>,
        delta_start: f64,
        delta: f64,
        move_s: f64,
        from_steady: bool,
    ) -> Self {
        let s = cx.s;
        let h = &s.search;
        let n_move = s.steps(move_s);
        let block = s.steps(h.block_s).max(1);
        Self {
            cx,
            delta_start,
            delta,
            n_move,
            n_max: n_move + s.steps(h.max_s).max(1),
            k: 0,
            t_ay: Trend::new(block),
            t_beta: Trend::new(block),
            t_yaw: Trend::new(block),
            e_ay: Endpoints::default(),
            e_beta: Endpoints::default(),
            e_yaw: Endpoints::default(),
            t_slip: [Trend::new(block); 4],
            e_slip: [Endpoints::default(); 4],
            slip_wobble: SlipWobble::new(),
            wheels: WheelWatch::default(),
            wheel_hold: s.steps(WHEEL_HOLD_S).max(1),
            from_steady,
            stalled: 0,
            speed_err: None,
            growth: 0,
            oscillating: 0,
            origin: None,
            a_peak: f64::MIN,
            slowest: None,
        }
    }

    /// The bottleneck a_y cosβ of a leaving hold: the slowest block neither the first nor
    /// the last, slow on the scale of the steady tolerance.
    fn bottleneck(&self, verdict: Verdict) -> Option<f64> {
        let tol = self.cx.s.search.ay_tol_mps2;
        self.slowest
            .filter(|&(d, _, b)| {
                verdict == Verdict::Leaving && b > 3 && b + 1 < self.t_ay.blocks() && d < 5.0 * tol
            })
            .map(|(_, a, _)| a)
    }

    /// Runs the test on `plant` (which it advances) and returns it with tan β at its end.
    pub fn run_on<M: VehicleModel>(
        mut self,
        plant: &mut Plant<M>,
        record: Option<&mut super::plant::Recorder<'_>>,
    ) -> Result<(HoldTest, f64), StopReason> {
        let (i0, m0) = (plant.steps, plant.model_steps);
        let cx = self.cx;
        let end = super::drive::drive(plant, &mut self, cx, record)?;
        let last = end.last;
        // An extrapolated verdict reports the state the car settles at.
        let (ay_vf, q, ay_body) = match end.endpoint {
            Some((a, b)) => {
                let q = libm::tan(b);
                (a, q, a * (1.0 + q * q).sqrt())
            }
            None => (last.ay_vf, last.q, last.out.a_y_mps2),
        };
        let test = HoldTest {
            delta_rad: self.delta,
            verdict: end.verdict,
            bottleneck_ay_vf_mps2: self.bottleneck(end.verdict),
            ay_corr_mps2: ay_corr(ay_vf, q, cx.ax_target),
            ay_vf_mps2: ay_vf,
            ay_body_mps2: ay_body,
            beta_rad: libm::atan(q),
            held_s: (plant.steps - i0) as f64 * cx.s.dt_s,
            steps: plant.model_steps - m0,
            extrapolated: end.endpoint.is_some(),
            decay_s: end.decay_ratio.map(|r| -cx.s.search.block_s / libm::log(r)),
        };
        Ok((test, q))
    }

    /// Whether the signal runs away fast: its last change above [`GROWTH_TOLS`] times
    /// `tol`, and the mode fitted to its last block means real, growing by at least
    /// [`GROWTH_RATIO`] per block, and explaining the changes (residual below
    /// [`GROWTH_RESIDUAL`]). A slow growth is no verdict: near a fold, and on a branch whose
    /// a_y is very steep in δ, a stable car can climb slowly, then faster, to the steady state
    /// of its δ; only where it ends up tells.
    fn grows(t: &Trend, tol: f64) -> bool {
        let d2 = t.changes().1;
        d2.abs() > GROWTH_TOLS * tol
            && t.dominant_mode()
                .is_some_and(|m| m.real && m.ratio >= GROWTH_RATIO && m.residual <= GROWTH_RESIDUAL)
    }

    /// Whether the signal's motion has stopped slowing down: its last change at least
    /// [`STALL_TOLS`] times `tol`, in the direction the signal moved over the window, and the
    /// window's changes fitted by one real mode that does not shrink (ratio ≥ 1, residual at
    /// most [`GROWTH_RESIDUAL`]). From a steady state just below the fold the car's approach
    /// to the new steady state only slows down (in the fold's normal form ẋ = ε + x², ẋ
    /// falls as x nears its root); a motion that stops slowing has no steady state ahead: the
    /// bottleneck above the fold, which the car leaves.
    fn stalls(t: &Trend, tol: f64) -> bool {
        let d2 = t.changes().1;
        let Some(total) = t.change_over(9) else {
            return false;
        };
        d2.abs() >= STALL_TOLS * tol
            && d2 * total > 0.0
            && t.dominant_mode()
                .is_some_and(|m| m.real && m.ratio >= 1.0 && m.residual <= GROWTH_RESIDUAL)
    }

    /// Whether the signal's motion decays: at rest already (its last changes far below
    /// `tol`), or its fitted dominant mode below 1 per block.
    fn decays(t: &Trend, tol: f64) -> bool {
        let (d1, d2) = t.changes();
        if d1.abs() < 0.01 * tol && d2.abs() < 0.01 * tol {
            return true;
        }
        t.dominant_mode().is_some_and(|m| m.ratio < 1.0)
    }
}

impl<M: VehicleModel> Driver<M> for Hold<'_> {
    type Output = Result<HoldEnd, StopReason>;

    fn phase(&self) -> Phase {
        Phase::Hold
    }

    fn sample(&mut self, o: &Observation, _plant: &mut Plant<M>) -> Control<Self::Output> {
        let s = self.cx.s;
        let h = &s.search;
        let done = |verdict| {
            Control::Done(Ok(HoldEnd {
                verdict,
                last: *o,
                endpoint: None,
                decay_ratio: None,
            }))
        };
        let beta = libm::atan(o.q);
        let (a0, b0) = *self.origin.get_or_insert((o.ay_vf, beta));
        self.a_peak = self.a_peak.max(o.ay_vf);
        // A saved ramp state lags the steady state, so a_y may rise a good deal on its way
        // there; a fall from the hold's own peak, or a doubling, is a jump or a spin.
        let far = o.yaw_err_kin > s.stop.yaw_err_max_radps
            || (beta - b0).abs() > h.leave_beta_rad
            || self.a_peak - o.ay_vf > h.leave_ay_share * self.a_peak.abs().max(1.0)
            || o.ay_vf - a0 > a0.abs().max(1.0)
            || (o.active && o.speed_err.abs() > s.stop.speed_loss_mps);
        if far || self.wheels.watch(o, self.wheel_hold).is_some() {
            return done(Verdict::Leaving);
        }
        let k = self.k;
        let wheels_known = o.slip.iter().all(|x| x.is_finite());
        if k >= self.n_move {
            self.t_beta.push(beta);
            self.t_yaw.push(o.out.yaw_rate_radps);
            if wheels_known {
                for (t, x) in self.t_slip.iter_mut().zip(o.slip) {
                    t.push(x);
                }
                self.slip_wobble.push(&o.slip);
            }
            if self.t_ay.push(o.ay_vf) {
                if self.t_ay.ready() {
                    let d = self.t_ay.changes().1.abs();
                    if self.slowest.is_none_or(|(m, _, _)| d < m) {
                        self.slowest = Some((d, self.t_ay.last(), self.t_ay.blocks()));
                    }
                }
                self.e_ay.push(self.t_ay.endpoint());
                self.e_beta.push(self.t_beta.endpoint());
                self.e_yaw.push(self.t_yaw.endpoint());
                for (e, t) in self.e_slip.iter_mut().zip(&self.t_slip) {
                    e.push(t.endpoint());
                }
                // A wheel's slip oscillation that grows ([`SlipWobble`]).
                if wheels_known {
                    self.slip_wobble.end_block();
                    if self.slip_wobble.grown() {
                        return done(Verdict::Leaving);
                    }
                }
                let wheels_calm = !wheels_known || !self.slip_wobble.growing();
                // Each wheel's slip at rest, or decaying to an agreed endpoint.
                let slip_at_rest = !wheels_known || self.t_slip.iter().all(|t| t.steady(SLIP_TOL));
                let slip_settles = slip_at_rest
                    || self
                        .t_slip
                        .iter()
                        .zip(&self.e_slip)
                        .all(|(t, e)| t.steady(SLIP_TOL) || e.agreed(t, SLIP_TOL).is_some());
                // The yaw rate must stop moving as a_y does: ψ̇ = a_y / v at steady state.
                let yaw_tol = h.ay_tol_mps2 / o.v.max(1.0);
                let clean = self.t_ay.spread() < 2.0 * h.ay_tol_mps2
                    && o.yaw_err_kin < s.search.clean_peak_yaw_err_radps
                    && Self::decays(&self.t_ay, h.ay_tol_mps2);
                let (ay_at_rest, beta_at_rest) = (
                    self.t_ay.steady(h.ay_tol_mps2),
                    self.t_beta.steady(h.beta_tol_rad),
                );
                if clean
                    && wheels_calm
                    && ay_at_rest
                    && beta_at_rest
                    && slip_at_rest
                    && self.t_yaw.steady(yaw_tol)
                {
                    return done(Verdict::Steady);
                }
                // Still moving, but as one decaying mode whose endpoint the last blocks agree
                // on: the car settles there (a slow mode near the fold takes tens of seconds
                // to die out; its endpoint is known after a few).
                let ay_end = self
                    .e_ay
                    .agreed(&self.t_ay, h.ay_tol_mps2)
                    .filter(|(e, _)| (e - self.t_ay.last()).abs() <= ENDPOINT_TOLS * h.ay_tol_mps2);
                let beta_end = self.e_beta.agreed(&self.t_beta, h.beta_tol_rad);
                let yaw_ok =
                    self.t_yaw.steady(yaw_tol) || self.e_yaw.agreed(&self.t_yaw, yaw_tol).is_some();
                if clean
                    && wheels_calm
                    && yaw_ok
                    && slip_settles
                    && (ay_at_rest || ay_end.is_some())
                    && (beta_at_rest || beta_end.is_some())
                {
                    let a = ay_end.map_or(o.ay_vf, |e| e.0);
                    let b = beta_end.map_or(beta, |e| e.0);
                    return Control::Done(Ok(HoldEnd {
                        verdict: Verdict::Steady,
                        last: *o,
                        endpoint: Some((a, b)),
                        decay_ratio: ay_end.map(|e| e.1),
                    }));
                }
                // Steady means over an oscillation that does not die out: the car does not
                // settle at this δ (it keeps oscillating about its state).
                let wobbling =
                    self.t_ay.steady(h.ay_tol_mps2) && self.t_ay.spread() >= 2.0 * h.ay_tol_mps2;
                self.oscillating = if wobbling { self.oscillating + 1 } else { 0 };
                if self.oscillating >= OSCILLATING_BLOCKS {
                    return done(Verdict::Leaving);
                }
                let growing = Self::grows(&self.t_ay, h.ay_tol_mps2)
                    || Self::grows(&self.t_beta, h.beta_tol_rad);
                self.growth = if growing { self.growth + 1 } else { 0 };
                if self.growth >= GROWTH_BLOCKS {
                    return done(Verdict::Leaving);
                }
                // While the speed loop is still recovering the drag the steering added (its
                // error shrinking), a stable car's a_y creeps with it, and near the fold the
                // branch is so steep that the creep need not slow down for seconds: no stall.
                let err = if o.active { o.speed_err.abs() } else { 0.0 };
                let recovering = self
                    .speed_err
                    .is_some_and(|p| err < p && err > RECOVERED_MPS);
                self.speed_err = Some(err);
                let stalling = self.from_steady
                    && !recovering
                    && self.t_ay.blocks() >= STALL_AFTER_BLOCKS
                    && Self::stalls(&self.t_ay, h.ay_tol_mps2);
                self.stalled = if stalling { self.stalled + 1 } else { 0 };
                if self.stalled >= STALL_BLOCKS {
                    return done(Verdict::Leaving);
                }
            }
        }
        if k >= self.n_max {
            return done(Verdict::Undecided);
        }
        let d = if k + 1 >= self.n_move || self.n_move == 0 {
            self.delta
        } else {
            self.delta_start
                + (self.delta - self.delta_start) * ((k + 1) as f64 / self.n_move as f64)
        };
        self.k += 1;
        Control::Steer(d)
    }

    fn interrupted(&mut self, reason: StopReason, last: &Observation) -> Self::Output {
        match reason {
            StopReason::Cancelled => Err(StopReason::Cancelled),
            // A model that diverges under the held steering has left its state.
            _ => Ok(HoldEnd {
                verdict: Verdict::Leaving,
                last: *last,
                endpoint: None,
                decay_ratio: None,
            }),
        }
    }
}
