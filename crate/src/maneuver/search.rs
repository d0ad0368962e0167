//! The stability search: the largest a_y the car holds with the steering held fixed.
//!
//! Where a car's limit is oversteer, its steady states end in a fold: just above the largest
//! stable δ the car drifts for tens of seconds before it spins, with small yaw-error signals,
//! so a ramp at any rate runs past the fold and counts a passing state (`qss-procedure.md`
//! §6). Where the ramp cannot be trusted, the search holds the steering at chosen angles,
//! each from a state saved during the ramp (or from the end of an earlier steady hold), and
//! judges each hold steady or leaving (`hold.rs`). It brackets the largest steady δ: the
//! first hold where the ramp's a_y cosβ first reached 90 % of its limit value, then
//! bisection; once three steady holds lie below the smallest δ the car left, the √-law fold
//! through them places the next hold (`fold.rs`). It stops when two fits in a row agree, a
//! fit agrees with the bottleneck of a car that left, the bracket is narrow enough, or after
//! `search.max_holds` holds. The result is the fold of the final holds (`fold::fold_fit`).

use std::borrow::Cow;

use super::drive::Ctx;
use super::fold::{fold_fit, propose, sqrt_fold, FoldFit};
use super::hold::{Hold, HoldTest, Verdict};
use super::plant::{Consts, Plant, Recorder, Saved, Work};
use super::TimeSeries;
use crate::model::VehicleModel;

/// What the search found.
pub(super) struct Found {
    /// The holds in the order they were made.
    pub holds: Vec<HoldTest>,
    /// The steady hold with the largest a_y,corr, and its tan β.
    pub best: Option<(HoldTest, f64)>,
    /// (largest steady δ, smallest δ the car left).
    pub bracket: (Option<f64>, Option<f64>),
    /// The fold at the top of the final bracket, fitted to the steady holds nearest below
    /// it ([`fold_fit`]).
    pub fold_fit: Option<FoldFit>,
    /// Two steady holds more than [`SAME_STATE_DELTA_SHARE`] apart in δ held the same
    /// state: the steering no longer reaches the wheels (its actuator's limit).
    pub same_state: bool,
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

/// a_y,corr of a sample: a_y cosβ − a_x sinβ, sin β = q / √(1 + q²).
pub(super) fn ay_corr(ay_vf: f64, q: f64, ax: f64) -> f64 {
    ay_vf - ax * (q / (1.0 + q * q).sqrt())
}

/// Holds δ = `delta` from `start` (whose model is under `delta_start`, at a steady state
/// when `from_steady`), the steering moving there over `move_s`, and returns the test and the
/// plant at its end; `None` when the run was cancelled.
pub(super) fn hold<M: VehicleModel>(
    start: &Plant<M>,
    delta_start: f64,
    delta: f64,
    move_s: f64,
    from_steady: bool,
    cx: &Ctx<'_>,
    record: Option<&mut TimeSeries>,
) -> Option<(HoldTest, Plant<M>, f64)> {
    let mut plant = start.clone();
    let i0 = plant.steps;
    let mut rec = record.map(|series| Recorder::new(series, &plant.model, i0, 0.0));
    let (test, q) = Hold::new(cx, delta_start, delta, move_s, from_steady)
        .run_on(&mut plant, rec.as_mut())
        .ok()?;
    Some((test, plant, q))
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

/// The steady holds: (δ, a_y cosβ) and (δ, a_y cosβ, β) sorted by δ, and the tests with
/// their tan β.
#[derive(Default)]
struct Branch {
    steady: Vec<(f64, f64)>,
    steady_beta: Vec<(f64, f64, f64)>,
    tests: Vec<(HoldTest, f64)>,
}

impl Branch {
    fn add(&mut self, test: HoldTest, q: f64) {
        let (d, a) = (test.delta_rad, test.ay_vf_mps2);
        self.steady.push((d, a));
        self.steady.sort_by(by_delta);
        self.steady_beta.push((d, a, test.beta_rad));
        self.steady_beta.sort_by(by_delta3);
        self.tests.push((test, q));
    }

    /// The steady hold of the largest a_y,corr (the first of equals), with its tan β.
    fn best(&self) -> Option<(HoldTest, f64)> {
        let mut best: Option<(HoldTest, f64)> = None;
        for &(t, q) in &self.tests {
            if best.is_none_or(|(b, _)| t.ay_corr_mps2 > b.ay_corr_mps2) {
                best = Some((t, q));
            }
        }
        best
    }
}

/// Holds after which a search that found no steady one gives up. Each halves the distance
/// to the ramp's first state, so eight reach 1/256 of it: near the traction limit the fold
/// lies close to the gain test's step (MF52, 4 ms, v = 40, a_x = 9.0: between 1.0e-4 and
/// 1.33e-4 rad, with the first hold at 6e-4), where five holds (1/32) stopped short of it
/// and called a car `no_steady_state` that holds a_y cosβ ≈ 0.5 m/s² beside two that do.
const NONE_STEADY_HOLDS: usize = 8;

/// Steady holds this far apart in δ (a share of the larger) that hold the same state show
/// that the steering no longer reaches the wheels, and the search stops. The same state: a_y cosβ
/// moves less than [`SAME_STATE_SENSITIVITY`] times in proportion to δ, and β less than that
/// times Δδ. MF52 at v = 5 m/s, g̃ = 9.81, a_x = 0: the steering actuator stops at 0.300 rad,
/// and holds of 0.3036 and 0.3070 rad (1.1 % apart) give a_y cosβ 2.295197 and 2.295211 m/s²
/// (6e-6 apart), β 0.13220633 and 0.13220628 rad. Where the steering reaches the wheels, a_y
/// or β follows δ at first order: near MF52's folds, e.g. v = 30, g̃ = 12, a_x = −18.8, two
/// holds 8 % apart in δ give a_y cosβ within 0.07 % (a_y peaks between them) but β 6.7e-6 rad
/// apart, 0.04 Δδ.
const SAME_STATE_DELTA_SHARE: f64 = 0.01;
/// How little the state of [`SAME_STATE_DELTA_SHARE`] follows δ.
const SAME_STATE_SENSITIVITY: f64 = 0.01;

/// The steady holds' end states, for the next hold to start from.
struct Start<M> {
    delta: f64,
    plant: Plant<M>,
}

/// Where a search is: the steady holds, the bracket and the fits so far.
struct Search<M> {
    /// The steady holds.
    branch: Branch,
    /// The smallest not-steady δ (the ramp's end until a hold was not steady).
    hi: f64,
    /// Whether `hi` is a hold's.
    hi_held: bool,
    /// The smallest δ the car was seen to leave (an undecided hold is not steady, but may
    /// still lie below the fold).
    left: f64,
    /// The bottleneck a_y of the leaving hold at `left`.
    ghost: Option<f64>,
    /// The last credible fold fit.
    last_fit: Option<FoldFit>,
    /// The steady holds' end states.
    starts: Vec<Start<M>>,
    /// The ramp's first saved δ and the δ it ended at.
    d0: f64,
    delta_end: f64,
    /// Two steady holds held the same state ([`SAME_STATE_DELTA_SHARE`]).
    same_state: bool,
}

impl<M: VehicleModel> Search<M> {
    /// The state a hold of δ starts from, the δ its model is under, the time the steering
    /// takes to move, and whether the start is steady: the end of the steady hold nearest
    /// below δ, steering on at the ramp's rate (so the car moves along its branch as slowly
    /// as the ramp did, from a state on it); before any hold was steady, the latest ramp
    /// state at or below δ.
    fn start<'a>(
        &'a self,
        delta: f64,
        snaps: &[Snapshot<M>],
        consts: Consts,
        cx: &Ctx<'_>,
    ) -> (Cow<'a, Plant<M>>, f64, f64, bool) {
        let move_s = cx.s.search.move_s;
        let from_hold = self
            .starts
            .iter()
            .filter(|st| st.delta <= delta)
            .max_by(|a, b| a.delta.total_cmp(&b.delta));
        match from_hold {
            Some(st) => {
                let slow = if cx.ramp_rate > 0.0 {
                    (delta - st.delta) / cx.ramp_rate
                } else {
                    0.0
                };
                (Cow::Borrowed(&st.plant), st.delta, move_s.max(slow), true)
            }
            None => {
                let snap = snaps
                    .iter()
                    .rev()
                    .find(|sn| sn.delta <= delta)
                    .unwrap_or(&snaps[0]);
                let resumed = Plant::resume(&snap.saved, consts);
                (Cow::Owned(resumed), snap.delta, move_s, false)
            }
        }
    }

    /// Takes a hold of δ in.
    fn tell(&mut self, delta: f64, test: HoldTest, end: Plant<M>, q: f64) {
        if test.verdict == Verdict::Steady {
            let (ay, beta) = (test.ay_vf_mps2, test.beta_rad);
            self.same_state |= self.branch.steady_beta.iter().any(|&(d, a, b)| {
                let dd = (delta - d).abs();
                let share = dd / delta.abs().max(d.abs());
                share > SAME_STATE_DELTA_SHARE
                    && (ay - a).abs() <= SAME_STATE_SENSITIVITY * share * ay.abs().max(a.abs())
                    && (beta - b).abs() <= SAME_STATE_SENSITIVITY * dd
            });
            self.branch.add(test, q);
            self.starts.push(Start { delta, plant: end });
        } else {
            if delta < self.hi || !self.hi_held {
                self.hi = delta.min(self.hi);
                self.hi_held = true;
            }
            if test.verdict == Verdict::Leaving && delta < self.left {
                self.left = delta;
                self.ghost = test.bottleneck_ay_vf_mps2;
            }
        }
    }

    /// The bracket a check can confirm: the largest steady δ and the smallest δ the car was
    /// seen to leave (an undecided hold between them is neither).
    fn bracket(&self) -> (Option<f64>, Option<f64>) {
        let lo = self.branch.steady.last().map(|p| p.0);
        (lo, self.left.is_finite().then_some(self.left))
    }

    /// The next δ to hold after one at `delta`, or `None` when the search is done.
    fn next(&mut self, delta: f64, cx: &Ctx<'_>) -> Option<f64> {
        // More steering holds the same state: nothing above it to look for.
        if self.same_state {
            return None;
        }
        let h = &cx.s.search;
        let (hi, d0, ghost) = (self.hi, self.d0, self.ghost);
        let steady = &self.branch.steady;
        let lo = steady.last().map(|p| p.0);
        // The fold through the three steady holds nearest below the smallest δ the car left:
        // the √-law places the next hold and tells when to stop; the result is the final
        // holds' [`fold_fit`].
        let fit = if self.hi_held {
            sqrt_fold(
                &self.branch.steady_beta,
                self.left.min(self.delta_end.max(hi)),
            )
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
        let last_fit = self.last_fit;
        let next = match lo {
            // Nothing steady yet: halve the distance to the ramp's first saved state.
            None => {
                let d = 0.5 * (d0 + hi.min(delta));
                (d > d0 * (1.0 + h.delta_rel_tol)).then_some(d)
            }
            Some(lo) if hi - lo <= h.delta_rel_tol * hi => None,
            // The fold is known (two fits in a row agree, or a fit agrees with the bottleneck
            // of the car that left), and a steady hold lies within `verified_share` below it.
            Some(_)
                if credible.is_some_and(|f| {
                    (last_fit.is_some_and(|l: FoldFit| {
                        (f.ay_vf - l.ay_vf).abs() <= h.fit_rel_tol * f.ay_vf
                    }) || ghost.is_some_and(|g| (f.ay_vf - g).abs() <= h.fit_rel_tol * g))
                        && best_vf >= (1.0 - h.verified_share) * f.ay_vf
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
                let (proposal, fold) = propose(steady, lo, hi, h.ay_rel_tol);
                match (proposal, fold) {
                    (_, Some((_, af)))
                        if best_vf >= (1.0 - h.ay_rel_tol.min(h.verified_share)) * af =>
                    {
                        None
                    }
                    (p, _) => p,
                }
            }
        };
        if credible.is_some() {
            self.last_fit = credible;
        }
        next
    }

    /// The fold fit of the final holds, never above the bottleneck of the car that left
    /// (when it is within `fit_rel_tol` below the fit; further below, the fit is not taken).
    fn fold(&self, cx: &Ctx<'_>) -> Option<FoldFit> {
        if !self.hi_held {
            return None;
        }
        let tol = cx.s.search.fit_rel_tol;
        let top = self.left.min(self.delta_end.max(self.hi));
        let steady = &self.branch.steady_beta;
        // A fit pinned to its bound (the ramp's end, or the smallest δ the car left) says
        // only that the last holds do not bend like a fold below it; where an undecided hold
        // lies below that bound, the fold is placed below the undecided hold (MF52 v = 50,
        // g̃ = 19.6, a_x = −30: pinned to the ramp's end, 50 % beyond the largest steady δ,
        // the fit put the limit 5 % above what the car holds from straight running; v = 40,
        // g̃ = 19.6, a_x = −26: pinned to the δ it left, 1.6 % above; where the fold lies
        // between the undecided hold and the bound, e.g. v = 70, g̃ = 24.5, a_x = −28, 300 s
        // holds from straight running confirm the undecided δ, and the fit there is the
        // better limit).
        let fit = fold_fit(steady, top).and_then(|f| {
            if f.delta >= top && self.hi < top {
                fold_fit(steady, self.hi)
            } else {
                Some(f)
            }
        });
        fit.and_then(|f| match self.ghost {
            Some(g) if f.ay_vf > g * (1.0 + tol) => None,
            Some(g) if f.ay_vf > g => Some(FoldFit { ay_vf: g, ..f }),
            _ => Some(f),
        })
    }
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
    work: &mut Work,
    mut holds_record: Option<&mut Vec<TimeSeries>>,
) -> Found {
    let mut found = Found {
        holds: Vec::new(),
        best: None,
        bracket: (None, None),
        fold_fit: None,
        same_state: false,
        cancelled: false,
    };
    if snaps.is_empty() {
        return found;
    }
    let d0 = snaps[0].delta;
    let mut search = Search {
        branch: Branch::default(),
        hi: delta_end.max(snaps[snaps.len() - 1].delta),
        hi_held: false,
        left: f64::INFINITY,
        ghost: None,
        last_fit: None,
        starts: Vec::new(),
        d0,
        delta_end,
        same_state: false,
    };
    // The first hold: where the ramp's a_y cosβ first reached 90 % of its limit value.
    let first = snaps
        .iter()
        .find(|sn| sn.ay_vf >= 0.9 * ramp_ay_vf)
        .map_or(0.5 * (d0 + search.hi), |sn| sn.delta);
    let mut next = Some(first);
    while let Some(delta) = next.take() {
        // Enough holds, or none of the first few was steady: the car holds no turn here.
        let none_steady = search.branch.tests.is_empty() && found.holds.len() >= NONE_STEADY_HOLDS;
        if found.holds.len() >= cx.s.search.max_holds || none_steady {
            break;
        }
        let (plant, d_start, move_s, from_steady) = search.start(delta, snaps, consts, cx);
        let mut series = holds_record.as_ref().map(|_| TimeSeries::default());
        let Some((test, end, q)) = hold(
            &plant,
            d_start,
            delta,
            move_s,
            from_steady,
            cx,
            series.as_mut(),
        ) else {
            found.cancelled = true;
            break;
        };
        work.model_steps += test.steps;
        work.periods += end.steps - plant.steps;
        drop(plant);
        if let (Some(all), Some(series)) = (holds_record.as_deref_mut(), series) {
            all.push(series);
        }
        found.holds.push(test);
        search.tell(delta, test, end, q);
        found.best = search.branch.best();
        found.bracket = search.bracket();
        next = search.next(delta, cx);
    }
    if !found.cancelled {
        found.fold_fit = search.fold(cx);
    }
    found.same_state = search.same_state;
    found
}
