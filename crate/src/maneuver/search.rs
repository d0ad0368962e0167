//! The stability search: the largest a_y the car holds with the steering held fixed.
//!
//! Where a car's limit is oversteer, its steady states end in a fold: just above the largest
//! stable δ the car drifts for tens of seconds before it spins, with small yaw-error signals,
//! so a ramp at any rate runs past the fold and counts a passing state (`qss-procedure.md`
//! §6). Where the ramp cannot be trusted, the search holds the steering at chosen angles,
//! each from a state saved during the ramp (or from the end of an earlier steady hold), and
//! judges each hold steady or leaving ([`hold`]). The result is the largest a_y cosβ of a
//! steady hold on the branch that grows from straight running.
//!
//! Near the fold δ_f the steady a_y rises as a_f − c·√(δ_f − δ) and holds there take long to
//! decide, so plain bisection is costly. Once three steady holds are known, δ is fitted as a
//! quadratic in a_y (the same law, solved for δ), whose vertex is the fold (δ_f, a_f); the
//! next hold is placed where the fit puts a_y at (1 − tol/2)·a_f, and the search stops when a
//! steady hold is within `hold.ay_rel_tol` of the fitted a_f, the bracket of δ is narrower
//! than `hold.delta_rel_tol`, or `hold.max_holds` holds were made. Where the fit does not
//! describe the holds (no fold in reach, or an a_y that falls before the car leaves), the
//! next hold bisects the bracket or, past an interior maximum, is placed at the vertex of a
//! parabola of a_y over δ.

use std::sync::atomic::AtomicBool;

use serde::{Deserialize, Serialize};

use super::plant::{Consts, Observation, Plant, Recorder, Saved};
use super::steady::Trend;
use super::{DriveSettings, ManeuverSettings, Phase, StopReason, TimeSeries};
use crate::model::VehicleModel;

/// How a held-steering test ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// a_y cosβ and β stopped moving: the car holds this δ.
    Steady,
    /// The car left the state it started in: it spun, drifted away or jumped to another
    /// state (β or a_y moved far, the yaw error passed its limit, the changes grew, the speed
    /// was lost or the simulation diverged).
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
}

/// What the search found.
pub(super) struct Found {
    /// The holds in the order they were made.
    pub holds: Vec<HoldTest>,
    /// The steady hold with the largest a_y,corr, and its tan β.
    pub best: Option<(HoldTest, f64)>,
    /// (largest steady δ, smallest not-steady δ).
    pub bracket: (Option<f64>, Option<f64>),
    /// The fold at the top of the final bracket, fitted to the three steady holds nearest
    /// below it ([`fold_fit`]).
    pub fold_fit: Option<FoldFit>,
    /// Set when the run was cancelled.
    pub cancelled: bool,
}

/// A state saved during the ramp: the plant before the step that follows δ.
#[derive(Clone, Debug)]
pub(super) struct Snapshot<M> {
    pub saved: Saved<M>,
    /// The steering angle the model was under [rad].
    pub delta: f64,
    /// a_y cosβ of the last sample before it [m/s²].
    pub ay_vf: f64,
}

/// The context every hold needs.
pub(super) struct Ctx<'a> {
    pub s: &'a ManeuverSettings,
    pub drive: &'a DriveSettings,
    pub ax_target: f64,
    pub cancel: Option<&'a AtomicBool>,
}

/// a_y,corr of a sample: a_y cosβ − a_x sinβ, sin β = q / √(1 + q²).
pub(super) fn ay_corr(ay_vf: f64, q: f64, ax: f64) -> f64 {
    ay_vf - ax * (q / (1.0 + q * q).sqrt())
}

/// Holds δ = `delta` from `start` (whose model is under `delta_start`): the steering moves
/// linearly to δ over `hold.move_s`, then stays. Returns the test and the plant at its end.
pub(super) fn hold<M: VehicleModel>(
    start: &Plant<M>,
    delta_start: f64,
    delta: f64,
    cx: &Ctx<'_>,
    record: Option<&mut TimeSeries>,
) -> Result<(HoldTest, Plant<M>, f64), StopReason> {
    let s = cx.s;
    let h = &s.hold;
    let mut plant = start.clone();
    let n_move = s.steps(h.move_s);
    let n_max = s.steps(h.max_s).max(n_move + 1);
    let block = s.steps(h.block_s).max(1);
    let mut t_ay = Trend::new(block);
    let mut t_beta = Trend::new(block);
    let mut streak = 0u32;
    let i0 = plant.steps;
    let mut rec = record.map(|series| {
        series.signal_names = plant
            .model
            .signal_names()
            .iter()
            .map(|n| n.to_string())
            .collect();
        series.samples.clear();
        series.signals.clear();
        Recorder {
            series,
            i0,
            t0_s: 0.0,
        }
    });
    let mut origin: Option<(f64, f64)> = None; // (a_y cosβ, β) at the start
    let mut a_peak = f64::MIN;
    // (|change|, block mean, block) of the slowest block after the move.
    let mut slowest: Option<(f64, f64, u64)> = None;
    let mut k = 0u64;
    let mut o = Observation::nan(0);
    let (verdict, last): (Verdict, Observation) = loop {
        match plant.observe(s, cx.cancel, &mut o) {
            Ok(()) => {}
            Err(StopReason::Cancelled) => return Err(StopReason::Cancelled),
            // A model that diverges under the held steering has left its state.
            Err(_) => break (Verdict::Leaving, last_or_start(&plant)),
        }
        let beta = libm::atan(o.q);
        let (a0, b0) = *origin.get_or_insert((o.ay_vf, beta));
        a_peak = a_peak.max(o.ay_vf);
        // A saved ramp state lags the steady state, so a_y may rise a good deal on its way
        // there; a fall from the hold's own peak, or a doubling, is a jump or a spin.
        let far = o.yaw_err > s.yaw_err_max
            || (beta - b0).abs() > h.leave_beta_rad
            || a_peak - o.ay_vf > h.leave_ay_share * a_peak.abs().max(1.0)
            || o.ay_vf - a0 > a0.abs().max(1.0)
            || (o.active && o.speed_err.abs() > s.speed_loss_mps);
        if far {
            break (Verdict::Leaving, o);
        }
        if k >= n_move && t_ay.push(o.ay_vf) {
            t_beta.push(beta);
            if t_ay.ready() {
                let d = t_ay.changes().1.abs();
                if slowest.is_none_or(|(m, _, _)| d < m) {
                    slowest = Some((d, t_ay.last(), t_ay.blocks()));
                }
            }
            if t_ay.steady(h.ay_tol_mps2)
                && t_beta.steady(h.beta_tol_rad)
                && o.yaw_err < s.clean_peak_yaw_err_radps
            {
                break (Verdict::Steady, o);
            }
            // Growing changes a fifth of the steady tolerance are already a drift away.
            if t_ay.accelerating(0.2 * h.ay_tol_mps2) || t_beta.accelerating(0.2 * h.beta_tol_rad) {
                streak += 1;
                if streak >= 2 {
                    break (Verdict::Leaving, o);
                }
            } else {
                streak = 0;
            }
        } else if k >= n_move {
            t_beta.push(beta);
        }
        if k >= n_max {
            break (Verdict::Undecided, o);
        }
        let d = if k + 1 >= n_move || n_move == 0 {
            delta
        } else {
            delta_start + (delta - delta_start) * ((k + 1) as f64 / n_move as f64)
        };
        plant.actuate(&o, d, Phase::Hold, s, cx.drive, rec.as_mut());
        k += 1;
    };
    // A bottleneck: the slowest block neither the first nor the last, slow on the scale of
    // the steady tolerance, and the hold left afterwards.
    let bottleneck = slowest.filter(|&(d, _, b)| {
        verdict == Verdict::Leaving && b > 3 && b + 1 < t_ay.blocks() && d < 5.0 * h.ay_tol_mps2
    });
    let test = HoldTest {
        delta_rad: delta,
        verdict,
        bottleneck_ay_vf_mps2: bottleneck.map(|(_, a, _)| a),
        ay_corr_mps2: ay_corr(last.ay_vf, last.q, cx.ax_target),
        ay_vf_mps2: last.ay_vf,
        ay_body_mps2: last.out.a_y_mps2,
        beta_rad: libm::atan(last.q),
        held_s: (plant.steps - i0) as f64 * s.dt_s,
        steps: plant.steps - i0,
    };
    Ok((test, plant, last.q))
}

// Sorted through named functions, not closures: a closure inside this code, generic over the
// model, would compile one copy of the sort per model (the wasm's size).

/// Orders (δ, a_y) pairs by δ.
fn by_delta(a: &(f64, f64), b: &(f64, f64)) -> std::cmp::Ordering {
    a.0.total_cmp(&b.0)
}

/// Orders (δ, a_y, β) triples by δ.
fn by_delta3(a: &(f64, f64, f64), b: &(f64, f64, f64)) -> std::cmp::Ordering {
    a.0.total_cmp(&b.0)
}

/// An observation of a plant whose model no longer gives finite outputs: NaN values, so the
/// hold's numbers show it.
fn last_or_start<M: VehicleModel>(plant: &Plant<M>) -> Observation {
    let mut o = Observation::nan(plant.steps);
    o.out = plant.model.outputs();
    o
}

/// The steady holds' end states, for the next hold to start from.
struct Start<M> {
    delta: f64,
    plant: Plant<M>,
}

/// Runs the search over the ramp's saved states. `delta_end` is the steering angle the ramp
/// ended at (taken as not steady until a hold says otherwise); `holds_record` receives each
/// hold's time series.
pub(super) fn search<M: VehicleModel>(
    snaps: &[Snapshot<M>],
    consts: Consts,
    delta_end: f64,
    ramp_ay_vf: f64,
    cx: &Ctx<'_>,
    steps: &mut u64,
    mut holds_record: Option<&mut Vec<TimeSeries>>,
) -> Found {
    let h = &cx.s.hold;
    let mut found = Found {
        holds: Vec::new(),
        best: None,
        bracket: (None, None),
        fold_fit: None,
        cancelled: false,
    };
    if snaps.is_empty() {
        return found;
    }
    // (δ, a_y cosβ) of the steady holds (and β), and the smallest not-steady δ.
    let mut steady: Vec<(f64, f64)> = Vec::new();
    let mut steady_beta: Vec<(f64, f64, f64)> = Vec::new();
    let mut hi = delta_end.max(snaps[snaps.len() - 1].delta);
    let mut hi_held = false;
    // The smallest δ the car was seen to leave (an undecided hold is not steady, but may
    // still lie below the fold).
    let mut left = f64::INFINITY;
    let mut last_fit: Option<FoldFit> = None;
    // The bottleneck a_y of the leaving hold at `left`.
    let mut ghost: Option<f64> = None;
    let mut starts: Vec<Start<M>> = Vec::new();
    let d0 = snaps[0].delta;

    // The first hold: where the ramp's a_y cosβ first reached 90 % of its limit value.
    let first = snaps
        .iter()
        .find(|sn| sn.ay_vf >= 0.9 * ramp_ay_vf)
        .map_or(0.5 * (d0 + hi), |sn| sn.delta);
    let mut next = Some(first);

    while let Some(delta) = next.take() {
        if found.holds.len() >= h.max_holds {
            break;
        }
        // Start from the latest saved state at or below δ: a steady hold's end or a ramp
        // snapshot, whichever is nearer.
        let snap = snaps
            .iter()
            .rev()
            .find(|sn| sn.delta <= delta)
            .unwrap_or(&snaps[0]);
        let from_hold = starts
            .iter()
            .filter(|st| st.delta <= delta && st.delta > snap.delta)
            .max_by(|a, b| a.delta.total_cmp(&b.delta));
        let resumed;
        let (plant, d_start) = match from_hold {
            Some(st) => (&st.plant, st.delta),
            None => {
                resumed = Plant::resume(&snap.saved, consts);
                (&resumed, snap.delta)
            }
        };
        let mut series = holds_record.as_ref().map(|_| TimeSeries::default());
        let (test, end, q) = match hold(plant, d_start, delta, cx, series.as_mut()) {
            Ok(r) => r,
            Err(_) => {
                found.cancelled = true;
                break;
            }
        };
        *steps += test.steps;
        if let (Some(all), Some(series)) = (holds_record.as_deref_mut(), series) {
            all.push(series);
        }
        found.holds.push(test);
        if test.verdict == Verdict::Steady {
            steady.push((delta, test.ay_vf_mps2));
            steady.sort_by(by_delta);
            steady_beta.push((delta, test.ay_vf_mps2, test.beta_rad));
            steady_beta.sort_by(by_delta3);
            if found
                .best
                .is_none_or(|(b, _)| test.ay_corr_mps2 > b.ay_corr_mps2)
            {
                found.best = Some((test, q));
            }
            starts.push(Start { delta, plant: end });
        } else {
            if delta < hi || !hi_held {
                hi = delta.min(hi);
                hi_held = true;
            }
            if test.verdict == Verdict::Leaving && delta < left {
                left = delta;
                ghost = test.bottleneck_ay_vf_mps2;
            }
        }
        let lo = steady.last().map(|p| p.0);
        found.bracket = (lo, hi_held.then_some(hi));
        // The fold through the three steady holds nearest below the smallest δ the car left:
        // the √-law places the next hold and tells when to stop; the result is the final
        // holds' [`fold_fit`].
        let fit = if hi_held {
            sqrt_fold(&steady_beta, left.min(delta_end.max(hi)))
        } else {
            None
        };
        let best_vf = steady.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        // A fit is credible within `fold_max_share` of the best hold, and, where the car was
        // seen lingering at the fold before it left, no more than `fit_rel_tol` above that.
        let credible = fit.filter(|f| {
            f.ay_vf <= best_vf * (1.0 + h.fold_max_share)
                && ghost.is_none_or(|g| f.ay_vf <= g * (1.0 + h.fit_rel_tol))
        });
        next = match lo {
            // Nothing steady yet: halve the distance to the ramp's first saved state.
            None => {
                let d = 0.5 * (d0 + hi.min(delta));
                (d > d0 * (1.0 + h.delta_rel_tol)).then_some(d)
            }
            Some(lo) if hi - lo <= h.delta_rel_tol * hi => None,
            // Two fits in a row that agree, or a fit that agrees with the bottleneck of the car
            // that left: the fold is known.
            Some(_)
                if credible.is_some_and(|f| {
                    last_fit.is_some_and(|l: FoldFit| {
                        (f.ay_vf - l.ay_vf).abs() <= h.fit_rel_tol * f.ay_vf
                    }) || ghost.is_some_and(|g| (f.ay_vf - g).abs() <= h.fit_rel_tol * g)
                }) =>
            {
                None
            }
            // A fit: the next hold three quarters of the way from the best hold to its fold,
            // where a steady hold sharpens the fit most.
            Some(lo) if credible.is_some() => {
                let f = credible.unwrap_or(FoldFit {
                    delta: hi,
                    ay_vf: f64::NAN,
                    beta: f64::NAN,
                });
                let d = lo + 0.75 * (f.delta - lo);
                if d > lo && d < hi {
                    Some(d)
                } else {
                    Some(0.5 * (lo + hi))
                }
            }
            Some(lo) => {
                let (proposal, fold) = propose(&steady, lo, hi, h.ay_rel_tol);
                match (proposal, fold) {
                    (_, Some((_, af))) if best_vf >= (1.0 - h.ay_rel_tol) * af => None,
                    (p, _) => p,
                }
            }
        };
        if credible.is_some() {
            last_fit = credible;
        }
    }
    if hi_held && !found.cancelled {
        // The fold fit, never above the bottleneck of the car that left (when it is within
        // `fit_rel_tol` below the fit; further below, the fit is not taken).
        found.fold_fit =
            fold_fit(&steady_beta, left.min(delta_end.max(hi))).and_then(|f| match ghost {
                Some(g) if f.ay_vf > g * (1.0 + h.fit_rel_tol) => None,
                Some(g) if f.ay_vf > g => Some(FoldFit { ay_vf: g, ..f }),
                _ => Some(f),
            });
    }
    found
}

/// A fold fitted to steady holds ([`fold_fit`]): its δ, a_y cosβ and β.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct FoldFit {
    pub delta: f64,
    pub ay_vf: f64,
    pub beta: f64,
}

/// The fold of the steady holds (δ, a_y cosβ, β) below the smallest not-steady δ `hi`.
///
/// Along the branch of steady states δ is a smooth function of a, with its maximum at the
/// fold; so with four holds rising in a the fold is the maximum of the cubic δ(a) through
/// them ([`cubic_fold`]). That cubic carries the branch's curvature; the √-law of three holds
/// ([`sqrt_fold`]), which is only the fold's asymptote, overshoots by up to 0.5 % on the
/// oracle's oversteering car where the cubic is within 0.1 % below. The √-law is the
/// fallback for three holds, or where the cubic has no maximum between the last hold and `hi`.
pub(super) fn fold_fit(steady: &[(f64, f64, f64)], hi: f64) -> Option<FoldFit> {
    cubic_fold(steady, hi).or_else(|| sqrt_fold(steady, hi))
}

/// The maximum of the cubic δ(a) through the four steady holds nearest below `hi`, with β
/// from the cubic β(a) through them; `None` unless the four rise in δ and a, and the
/// maximum lies beyond the last hold, below `hi`, within one span of the holds in a.
fn cubic_fold(steady: &[(f64, f64, f64)], hi: f64) -> Option<FoldFit> {
    let below: Vec<_> = steady.iter().copied().filter(|p| p.0 < hi).collect();
    let pts = below.get(below.len().checked_sub(4)?..)?;
    if !pts.windows(2).all(|w| w[0].0 < w[1].0 && w[0].1 < w[1].1) {
        return None;
    }
    // a in units of the holds' span from the last hold: x = (a − a₄)/(a₄ − a₁).
    let (a_last, span) = (pts[3].1, pts[3].1 - pts[0].1);
    let xs: Vec<f64> = pts.iter().map(|p| (p.1 - a_last) / span).collect();
    let delta = cubic_through(&xs, &pts.iter().map(|p| p.0).collect::<Vec<_>>())?;
    let beta = cubic_through(&xs, &pts.iter().map(|p| p.2).collect::<Vec<_>>())?;
    // δ'(x) = c₁ + 2c₂x + 3c₃x² = 0 at the first maximum beyond x = 0.
    let [_, c1, c2, c3] = delta;
    let x = if c3.abs() < 1e-300 {
        (c2 < 0.0).then(|| -c1 / (2.0 * c2))?
    } else {
        let disc = c2 * c2 - 3.0 * c1 * c3;
        if disc < 0.0 {
            return None;
        }
        // The root where δ'' = 2c₂ + 6c₃x < 0: x = (−c₂ − √disc)/(3c₃) for either sign of c₃.
        (-c2 - disc.sqrt()) / (3.0 * c3)
    };
    let eval = |c: [f64; 4], x: f64| c[0] + x * (c[1] + x * (c[2] + x * c[3]));
    let curvature = 2.0 * c2 + 6.0 * c3 * x;
    let d_f = eval(delta, x);
    if !(x > 0.0 && x <= 1.0 && curvature < 0.0 && d_f < hi && d_f > pts[3].0) {
        return None;
    }
    let fit = FoldFit {
        delta: d_f,
        ay_vf: a_last + x * span,
        beta: eval(beta, x),
    };
    (fit.ay_vf.is_finite() && fit.beta.is_finite()).then_some(fit)
}

/// The coefficients [c₀, c₁, c₂, c₃] of the cubic through four points (distinct x).
fn cubic_through(x: &[f64], y: &[f64]) -> Option<[f64; 4]> {
    // Newton's divided differences, then expanded into powers of x.
    let mut d = [y[0], y[1], y[2], y[3]];
    for k in 1..4 {
        for i in (k..4).rev() {
            let h = x[i] - x[i - k];
            if h == 0.0 {
                return None;
            }
            d[i] = (d[i] - d[i - 1]) / h;
        }
    }
    // p(t) = d₀ + (t − x₀)(d₁ + (t − x₁)(d₂ + (t − x₂) d₃)), by Horner in the basis.
    let mut c = [d[3], 0.0, 0.0, 0.0];
    for k in (0..3).rev() {
        // c ← c·(t − x_k) + d_k
        let mut next = [0.0; 4];
        for j in 0..4 {
            if j + 1 < 4 {
                next[j + 1] += c[j];
            }
            next[j] -= x[k] * c[j];
        }
        next[0] += d[k];
        c = next;
    }
    c.iter().all(|v| v.is_finite()).then_some(c)
}

/// The fold through the three steady holds (δ, a_y cosβ, β) nearest below the smallest
/// not-steady δ `hi` by the √-law a = a_f − c·√(δ_f − δ): δ_f in [δ₃, hi] solves the ratio
/// of the two changes of a, then a_f and β_f follow. `None` unless the three rise in a, as
/// they do below a fold.
fn sqrt_fold(steady: &[(f64, f64, f64)], hi: f64) -> Option<FoldFit> {
    let below: Vec<_> = steady.iter().copied().filter(|p| p.0 < hi).collect();
    let [p1, p2, p3] = below.get(below.len().checked_sub(3)?..)? else {
        return None;
    };
    if !(p1.1 < p2.1 && p2.1 < p3.1 && p1.0 < p2.0 && p2.0 < p3.0) {
        return None;
    }
    let ratio = (p3.1 - p2.1) / (p2.1 - p1.1);
    // g(δ_f) = √-law ratio − measured ratio; the law's ratio falls as δ_f rises.
    let law = |df: f64| {
        let (s1, s2, s3) = ((df - p1.0).sqrt(), (df - p2.0).sqrt(), (df - p3.0).sqrt());
        (s2 - s3) / (s1 - s2)
    };
    let (mut a, mut b) = (p3.0, hi);
    let df = if law(b) >= ratio {
        b
    } else if law(a) <= ratio {
        a
    } else {
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if law(m) > ratio {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    };
    let (s2, s3) = ((df - p2.0).sqrt(), (df - p3.0).sqrt());
    if s2 <= s3 {
        return None;
    }
    let c = (p3.1 - p2.1) / (s2 - s3);
    let c_beta = (p3.2 - p2.2) / (s2 - s3);
    let fit = FoldFit {
        delta: df,
        ay_vf: p3.1 + c * s3,
        beta: p3.2 + c_beta * s3,
    };
    (fit.ay_vf.is_finite() && fit.beta.is_finite()).then_some(fit)
}

/// The next δ to hold within (lo, hi) given the steady holds (sorted by δ), and the fold
/// the fit puts there.
fn propose(
    steady: &[(f64, f64)],
    lo: f64,
    hi: f64,
    ay_rel_tol: f64,
) -> (Option<f64>, Option<(f64, f64)>) {
    let bisect = Some(0.5 * (lo + hi));
    let n = steady.len();
    if n < 3 {
        // Two points cannot place a fold: bisect, but closer to the top, where a fold's
        // gain is.
        return (Some(lo + 0.5 * (hi - lo)), None);
    }
    let top = &steady[n - 3..];
    let best = steady
        .iter()
        .copied()
        .fold((f64::NAN, f64::MIN), |m, p| if p.1 > m.1 { p } else { m });
    if best.0 < lo {
        // a_y fell before the car left: an interior maximum. Parabola of a_y over δ through
        // the three points around the best one.
        let i = steady.iter().position(|p| p.0 == best.0).unwrap_or(0);
        if i > 0 && i + 1 < n {
            if let Some(v) = vertex(steady[i - 1], steady[i], steady[i + 1]) {
                if v > steady[i - 1].0 && v < steady[i + 1].0 && (v - best.0).abs() > 1e-12 {
                    return (Some(v), None);
                }
            }
        }
        return (bisect, None);
    }
    // δ as a quadratic in a: δ = δ_f + p₂ (a − a_f)², p₂ < 0 at a fold.
    let swapped = [
        (top[0].1, top[0].0),
        (top[1].1, top[1].0),
        (top[2].1, top[2].0),
    ];
    if let Some((af, df, p2)) = parabola(swapped[0], swapped[1], swapped[2]) {
        let a_max = top.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        if p2 < 0.0 && af > a_max && df > lo && df <= hi {
            let target = df + p2 * (0.5 * ay_rel_tol * af).powi(2);
            let d = if target > lo && target < hi {
                target
            } else {
                0.5 * (lo + hi)
            };
            return (Some(d), Some((df, af)));
        }
    }
    (bisect, None)
}

/// The parabola y = c + p (x − x_v)² through three points: (x_v, c, p).
fn parabola(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> Option<(f64, f64, f64)> {
    let (x0, y0) = a;
    let (x1, y1) = b;
    let (x2, y2) = c;
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let p = (d12 - d01) / (x2 - x0);
    if !(p.is_finite() && p != 0.0) {
        return None;
    }
    // y = y0 + d01 (x − x0) + p (x − x0)(x − x1).
    let xv = 0.5 * (x0 + x1) - d01 / (2.0 * p);
    let yv = y0 + d01 * (xv - x0) + p * (xv - x0) * (xv - x1);
    (xv.is_finite() && yv.is_finite()).then_some((xv, yv, p))
}

/// The x of the vertex of the parabola through three points.
fn vertex(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> Option<f64> {
    parabola(a, b, c).map(|(x, _, _)| x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fit_finds_a_square_root_fold() {
        // a = 7.3 − 40·√(0.0168 − δ): δ = 0.0168 − (7.3 − a)²/1600.
        let a = |d: f64| 7.3 - 40.0 * (0.0168 - d).sqrt();
        let pts: Vec<(f64, f64)> = [0.0160, 0.0164, 0.0166]
            .iter()
            .map(|&d| (d, a(d)))
            .collect();
        let (next, fold) = propose(&pts, 0.0166, 0.0172, 0.005);
        let (df, af) = fold.unwrap();
        assert!(
            (df - 0.0168).abs() < 1e-12 && (af - 7.3).abs() < 1e-9,
            "{df} {af}"
        );
        // The next hold is where a = (1 − 0.0025)·a_f.
        let d = next.unwrap();
        assert!((a(d) - 0.9975 * 7.3).abs() < 1e-9, "{}", a(d));
    }

    #[test]
    fn the_fold_fit_recovers_a_square_root_law() {
        let law = |d: f64| {
            (
                7.3 - 40.0 * (0.0168 - d).sqrt(),
                -0.03 + 0.5 * (0.0168 - d).sqrt(),
            )
        };
        let pts: Vec<_> = [0.0166, 0.01675, 0.01679]
            .iter()
            .map(|&d| (d, law(d).0, law(d).1))
            .collect();
        let f = sqrt_fold(&pts, 0.01681).unwrap();
        assert!((f.delta - 0.0168).abs() < 1e-12, "{f:?}");
        assert!(
            (f.ay_vf - 7.3).abs() < 1e-9 && (f.beta + 0.03).abs() < 1e-10,
            "{f:?}"
        );
    }

    /// A branch δ(a) that is a cubic with its maximum at a = 7.3, δ = 0.0168: four holds
    /// below it give back that maximum and β there exactly; three holds fall back to the
    /// √-law.
    #[test]
    fn the_fold_fit_finds_the_maximum_of_a_cubic_branch() {
        let delta = |a: f64| 0.0168 - 2e-4 * (7.3 - a).powi(2) - 3e-5 * (7.3 - a).powi(3);
        let beta = |a: f64| -0.03 + 0.002 * (7.3 - a) + 1e-4 * (7.3 - a).powi(3);
        let pts: Vec<_> = [6.1, 6.6, 6.9, 7.1]
            .iter()
            .map(|&a| (delta(a), a, beta(a)))
            .collect();
        let f = fold_fit(&pts, 0.01681).unwrap();
        assert!(
            (f.ay_vf - 7.3).abs() < 1e-9 && (f.delta - 0.0168).abs() < 1e-13,
            "{f:?}"
        );
        assert!((f.beta + 0.03).abs() < 1e-12, "{f:?}");
        // The car left below the cubic's maximum: the cubic is not the branch.
        assert_eq!(cubic_fold(&pts, 0.01679), None);
        assert_eq!(fold_fit(&pts[1..], 0.01681), sqrt_fold(&pts[1..], 0.01681));
        let c = cubic_through(&[0.0, 1.0, 2.0, 3.0], &[1.0, 2.0, 9.0, 28.0]).unwrap();
        assert_eq!(c, [1.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn parabola_vertex() {
        let (x, y, p) = parabola((0.0, 1.0), (1.0, 0.0), (2.0, 1.0)).unwrap();
        assert_eq!((x, y, p), (1.0, 0.0, 1.0));
    }
}
