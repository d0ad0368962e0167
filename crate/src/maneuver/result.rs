//! The result of a run, built in one place from how its phases ended.

use super::drive::Ctx;
use super::fold::FoldFit;
use super::phases::{End, LimitSample};
use super::plant::{Consts, Work};
use super::ramp::{Ramp, RampEnd};
use super::search::{self, ay_corr, Found};
use super::{
    LimitDetail, LimitMethod, RunResult, Scoring, Status, StopDetail, StopReason, Target,
    TimeSeries,
};
use crate::model::VehicleModel;
use crate::num::max0;

/// What the run found: status, reason, the limit sample and its detail.
struct Outcome {
    status: Status,
    reason: StopReason,
    limit: Option<LimitSample>,
    detail: Option<LimitDetail>,
    stop: Option<StopDetail>,
}

/// The result of the run whose phases ended with `end`: the ramp's value, or the stability
/// search's over the ramp's saved states. `work` is the main trajectory's; the holds add
/// theirs.
#[allow(clippy::too_many_arguments)]
pub(super) fn finish<M: VehicleModel>(
    end: End<M>,
    target: &Target,
    consts: Consts,
    cx: &Ctx<'_>,
    mut work: Work,
    kappa: Option<f64>,
    delta_rate: Option<f64>,
    holds_record: Option<&mut Vec<TimeSeries>>,
) -> RunResult {
    let o = match end {
        End::Plain(status, reason, stop) => Outcome {
            status,
            reason,
            limit: None,
            detail: None,
            stop,
        },
        End::Ramp(e, ramp) => after_ramp(e, ramp, target, consts, cx, &mut work, holds_record),
    };
    let s = cx.s;
    let limit = if o.status.is_feasible() {
        o.limit
    } else {
        None
    };
    let limit = limit.map(|l| LimitSample {
        ay_vf: max0(l.ay_vf),
        ..l
    });
    RunResult {
        target: *target,
        status: o.status,
        stop_reason: o.reason,
        ay_corr_mps2: limit.map(|l| ay_corr(l.ay_vf, l.q, target.ax_mps2)),
        ay_body_mps2: limit.map(|l| l.ay_body),
        ay_vf_mps2: limit.map(|l| l.ay_vf),
        beta_rad: limit.map(|l| libm::atan(l.q)),
        kappa_mps2_per_rad: kappa,
        delta_rate_radps: delta_rate,
        steps: work.model_steps,
        simulated_s: work.periods as f64 * s.dt_s,
        adaptive: false,
        limit: if o.status.is_feasible() {
            o.detail
        } else {
            o.detail.filter(|d| !d.holds.is_empty())
        },
        stop: o.stop,
    }
}

/// The ramp's limit, checked by the stability search unless the ramp ended at a clean
/// understeer peak.
fn after_ramp<M: VehicleModel>(
    e: RampEnd,
    ramp: Ramp<M>,
    target: &Target,
    consts: Consts,
    cx: &Ctx<'_>,
    work: &mut Work,
    holds_record: Option<&mut Vec<TimeSeries>>,
) -> Outcome {
    let s = cx.s;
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
        && !ramp.slid
        && matches!(e.reason, StopReason::PeakFound | StopReason::SteeringLimit)
        && e.limit
            .is_some_and(|l| l.yaw_err_kin < s.search.clean_peak_yaw_err_radps);
    let method = match s.ramp.scoring {
        Scoring::Reference => LimitMethod::RampReference,
        Scoring::LastStable if e.unstable => LimitMethod::RampLastStable,
        Scoring::LastStable => LimitMethod::RampPeak,
    };
    let ramp_detail = |l: Option<&LimitSample>| LimitDetail {
        method,
        delta_rad: l.map_or(f64::NAN, |l| l.delta),
        ramp_ay_corr_mps2: l.map_or(f64::NAN, |l| ay_corr(max0(l.ay_vf), l.q, target.ax_mps2)),
        ramp_delta_rad: l.map_or(f64::NAN, |l| l.delta),
        bracket_rad: None,
        fold: None,
        holds: Vec::new(),
        detached: None,
    };
    if !s.search.enabled || clean || ramp.snaps.is_empty() {
        let status = if e.limit.is_some() {
            status
        } else {
            Status::Failed
        };
        return Outcome {
            status,
            reason,
            limit: e.limit,
            detail: e.limit.as_ref().map(|l| ramp_detail(Some(l))),
            stop: None,
        };
    }
    let ramp_vf = e.limit.map_or(ramp.running_max_vf(), |l| l.ay_vf);
    let cx = &Ctx {
        ramp_rate: ramp.rate(),
        ..*cx
    };
    let found = search::search(
        &ramp.snaps,
        consts,
        ramp.delta,
        ramp_vf,
        cx,
        work,
        holds_record,
    );
    let mut detail = ramp_detail(e.limit.as_ref());
    detail.method = LimitMethod::StabilitySearch;
    detail.bracket_rad = Some([found.bracket.0, found.bracket.1]);
    let fold = accepted_fold(&found, s.search.fold_max_share);
    detail.holds = found.holds;
    // More steering held the same state: the steering reached its limit (at low speed the
    // ramp's steering runs into its actuator's, and the sudden stop of the side-slip rate
    // trips the yaw-error rule), whatever stop rule ended the ramp; no fold is fitted to
    // holds of one state.
    let (status, reason, fold) = if found.same_state {
        (Status::Understeer, StopReason::SteeringLimit, None)
    } else {
        (status, reason, fold)
    };
    let (status, reason, limit) = match (found.cancelled, found.best) {
        (true, _) => (Status::Failed, StopReason::Cancelled, None),
        // No held δ was steady: the car holds straight running (it settled) but no turn,
        // not even at the smallest angles of the ramp.
        (false, None) => (Status::Infeasible, StopReason::NoSteadyState, None),
        (false, Some((best, q))) => {
            let l = match fold {
                Some(f) => {
                    detail.fold = Some([f.delta, f.ay_vf]);
                    let q = libm::tan(f.beta);
                    LimitSample {
                        ay_vf: f.ay_vf,
                        ay_body: f.ay_vf * (1.0 + q * q).sqrt(),
                        q,
                        yaw_err_kin: 0.0,
                        delta: f.delta,
                    }
                }
                None => LimitSample {
                    ay_vf: best.ay_vf_mps2,
                    ay_body: best.ay_body_mps2,
                    q,
                    yaw_err_kin: 0.0,
                    delta: best.delta_rad,
                },
            };
            detail.delta_rad = l.delta;
            (status, reason, Some(l))
        }
    };
    Outcome {
        status,
        reason,
        limit,
        detail: Some(detail),
        stop: None,
    }
}

/// The fold itself, where a fit through the steady holds below the bracket's top places it
/// at most `share` above the best steady hold; otherwise none, and the best steady hold is
/// the limit.
fn accepted_fold(found: &Found, share: f64) -> Option<FoldFit> {
    let (best, _) = found.best.as_ref()?;
    let a = best.ay_vf_mps2;
    found
        .fold_fit
        .filter(|f| f.ay_vf >= a && f.ay_vf <= a * (1.0 + share))
}
