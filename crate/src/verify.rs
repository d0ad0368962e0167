//! `gggv verify`: an independent check of every feasible run of a saved sweep.
//!
//! Each run is checked by held-steering tests from the settled straight-running state
//! ([`maneuver::held_steering`]: δ raised to the held value in 4 s, or at the run's own ramp
//! rate δ̇ where that is slower, held 60 s, steady when over the last 15 s a_y cosβ moves
//! less than 0.005 m/s² and β less than 5e-4 rad), a code path that shares the plant with the
//! runs but none of the stability search's rules. The slower raise is the planner's "steering
//! slowly": near a fold the basin of a steady state is small, and a 4 s raise can throw the
//! car out of a state it holds when steered there at the ramp's rate (MF52, v = 50 m/s,
//! a_x = 3 m/s², δ = 0.04726 rad: a 4 s raise spins, a 12 s raise holds a_y cosβ = 12.93
//! m/s² for 120 s).
//!
//! A wheel that locks or spins ends a held test (as it ends a run's settle): the car has left
//! the turn it held, however still the state it slides into (ocd-mf-simple, v = 50 m/s,
//! g̃ = 19.6 m/s², a_x = −26 m/s²: at the run's largest steady δ the car holds the run's
//! a_y cosβ = 22.84 m/s² for 17 s while the braked inner front wheel's slip creeps towards
//! its peak, then that wheel locks and the car settles at 2.38 m/s² with it sliding). Such a
//! hold is not steady, and the check names the wheel, when it went, and the largest a_y cosβ
//! the car reached before; it never compares the sliding state's a_y with the limit.
//!
//! The checks:
//!
//! - a limit from the stability search: the largest steady δ of its bracket must be steady,
//!   the smallest not-steady δ must not hold the branch (steady with at least the grip of
//!   the largest steady δ, less [`AY_SHARE`]; a steady state of much less grip there is
//!   another state the car jumped to), and the steady a_y cosβ must be within [`AY_SHARE`]
//!   of the reported one;
//!   where the held test at the largest steady δ cannot confirm the state itself (a wheel
//!   locks or spins, or it does not settle within the hold), a margin hold at the δ where
//!   the search's steady holds put a_y cosβ [`MARGIN_SHARE`] below the reported must be
//!   steady, with no wheel gone, within [`AY_SHARE`]: the check then agrees and says why the
//!   limit's own state was not confirmed. At a force limit the largest steady state sits on
//!   a wheel's force peak (traction with the inner driven wheel carrying the drive torque the
//!   differential splits evenly; braking with the inner front): a steady equilibrium whose
//!   basin shrinks to nothing at the peak, so the speed loop's lag after a rise from straight
//!   running tips the wheel over (ocd-mf-simple, v = 50 m/s, g̃ = 19.6 m/s², a_x = 20 m/s²:
//!   reported 5.7424 m/s² at δ = 0.0111597 rad, where the search's hold stays at rest with
//!   the inner rear wheel's slip at 0.062; raised at the ramp's rate from straight running,
//!   that δ spins the wheel, δ = 0.01113 rad holds 5.7225 m/s², 0.35 % below). At a flat
//!   fold the slow mode's time constant grows as 1/√(δ_f − δ), beyond the hold;
//!   where the limit lies below the largest steady δ (the steady holds' a_y peaked first: an
//!   understeer peak found by the search), it is also held at its own δ, and the larger
//!   steady a_y cosβ of the two is compared;
//! - a limit from the ramp (an understeer peak): a held scan at 0.9, 1 and 1.1 times the
//!   limit's δ; the largest steady a_y cosβ of the scan must be within [`AY_SHARE`] of the
//!   reported one.
//!
//! Where the held test at the largest steady δ does not settle within its hold and no wheel
//! went, the same δ is held again for [`LONG_HOLD_S`]: near a fold the slow mode converges
//! that slowly. Steady then (by the same tolerances over the same window), it confirms the
//! state, and the check says so. The largest δ the search left undecided between the
//! largest steady δ and a fold fitted above it is held [`LONG_HOLD_S`] too; where steady, its
//! a_y cosβ is compared like the others' (the larger steady a_y cosβ counts).
//!
//! Where the search held no δ the car left (its bracket has no top: every hold was steady,
//! e.g. up to the steering's limit), a hold at [`ABOVE_FACTOR`] times the largest steady δ
//! (at most the steering's limit) must not be steady with more than [`AY_SHARE`] above the
//! reported a_y cosβ.
//!
//! With `detached` (`gggv verify --detached`) a limit from the stability search is also held
//! at [`DETACHED_SCAN`] times its largest steady δ, raised in 4 s from straight running (not
//! at the ramp's rate: steering slowly there leaves the branch at its fold). A steady state
//! there with more than [`AY_SHARE`] above the reported a_y cosβ lies on a stable branch
//! detached from the one that grows from straight running (e.g. under heavy braking the
//! front tires beyond their peak, an understeering state): the car holds it, but only when
//! steered into it quickly. It is reported beside the check and does not make it disagree:
//! the limit is that of the branch connected to straight running.

use rayon::prelude::*;
use serde::Serialize;

use crate::error::Result;
use crate::maneuver::{Held, HeldSpec, LimitMethod, RunResult};
use crate::sweep::{PreparedModel, SweepResult};

/// The largest relative difference of the held a_y cosβ from the reported one.
pub const AY_SHARE: f64 = 0.01;

/// The scan around a ramp's peak, in multiples of its δ.
const PEAK_SCAN: [f64; 3] = [0.9, 1.0, 1.1];

/// The holds that look for a detached stable branch, in multiples of the largest steady δ.
pub use crate::maneuver::detached::SCAN as DETACHED_SCAN;

/// One held test a run's check needs: which run, which δ, in which role.
#[derive(Clone, Copy, Debug)]
struct Task {
    run: usize,
    role: Role,
    delta_rad: f64,
}

/// What a held test checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// The largest steady δ of the search's bracket: must be steady.
    Steady,
    /// The smallest not-steady δ: must not be steady.
    NotSteady,
    /// A point of the scan around a ramp's peak.
    Scan,
    /// A hold far above the fold, raised in 4 s: a detached stable branch?
    Detached,
    /// Where the search held no δ the car left, a hold at [`ABOVE_FACTOR`] times the largest
    /// steady δ (at most the steering's limit): must not hold more than [`AY_SHARE`] above
    /// the reported a_y cosβ.
    Above,
    /// Where the held test at the largest steady δ did not settle within its hold (no wheel
    /// went), the same δ held [`LONG_HOLD_S`]: a state on a flat fold converges that slowly.
    Long,
    /// The largest δ the search left undecided between the largest steady δ and the limit's
    /// δ (a fold fitted above it), held [`LONG_HOLD_S`]: where steady, a steady state nearer
    /// the fold, compared like the others.
    Undecided,
    /// Where the held test at the largest steady δ could not confirm the state (a wheel
    /// locked or spun, or it did not settle within the hold), a hold just below it: at the δ
    /// where the search's steady holds put a_y cosβ at [`MARGIN_SHARE`] below the reported.
    Margin,
}

/// Where the search's bracket has no top, the check holds this multiple of its largest
/// steady δ: a search that never held a δ the car left has not shown where the branch ends
/// (MF52 below 9 m/s before the ramp's start was mended: every hold below the ramp's end
/// was steady, the limit 0.052 m/s² at v = 5, while twice that δ holds twice the a_y and the
/// car holds 2.30 at the steering's limit).
const ABOVE_FACTOR: f64 = 2.0;

/// How long the second hold at a largest steady δ that did not settle within the first is
/// held [s]. Near a fold the slow mode's time constant grows as 1/√(δ_f − δ): MF52 at v = 70,
/// g̃ = 24.5, a_x = −28 the search's δ = 0.0049651 rad, 60 s from straight running, still
/// moves; held 300 s it is steady at a_y cosβ 16.064 m/s², while 0.0049662 leaves.
pub const LONG_HOLD_S: f64 = 300.0;

/// How far below the reported a_y cosβ the margin hold is placed (half of [`AY_SHARE`]).
pub const MARGIN_SHARE: f64 = 0.005;

/// A stable branch above the limit that the car reaches only when steered quickly.
pub use crate::maneuver::DetachedBranch as Detached;

/// The check of one run.
#[derive(Clone, Debug, Serialize)]
pub struct RunCheck {
    /// Index of the run in the result.
    pub run: usize,
    /// Whether the check agrees with the run.
    pub agrees: bool,
    /// The check in words: "agrees", or what disagreed.
    pub verdict: String,
    /// The reported a_y cosβ [m/s²].
    pub reported_ay_vf_mps2: f64,
    /// The held steady a_y cosβ the check compares with [m/s²], if any hold was steady.
    pub held_ay_vf_mps2: Option<f64>,
    /// (held − reported) / reported.
    pub difference: Option<f64>,
    /// The held tests, in the order of the check.
    pub holds: Vec<Held>,
    /// A detached stable branch with more grip than the limit, if `detached` looked for one
    /// and found it.
    pub detached: Option<Detached>,
    /// Where the check agrees by its margin hold: why the limit's own state was not
    /// confirmed.
    pub confirmed_below: Option<Below>,
    /// The largest steady δ settled only when held [`LONG_HOLD_S`].
    pub settled_late: bool,
}

/// Why a held test at the largest steady δ cannot confirm the limit's own state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Below {
    /// A wheel locked or spun after the rise: the state sits on the wheel's force peak.
    ForceLimit,
    /// It did not settle within the hold: the fold's slow mode.
    FlatFold,
}

/// The held tests of run `run`, or none for a run that is not feasible; with `detached`,
/// the scan for a detached branch too.
fn tasks(run: usize, r: &RunResult, detached: bool, delta_max: f64) -> Vec<Task> {
    let Some(limit) = r.limit.as_ref().filter(|_| r.status.is_feasible()) else {
        return Vec::new();
    };
    match (limit.method, limit.bracket_rad) {
        (LimitMethod::StabilitySearch, Some([lo, hi])) => [
            lo.map(|d| (Role::Steady, d)),
            hi.map(|d| (Role::NotSteady, d)),
            // Where the steady holds' a_y peaked below the largest steady δ (an understeer
            // peak the ramp could not give: a wheel locked on it), the value is held where
            // it was found.
            lo.filter(|&lo| limit.delta_rad < lo)
                .map(|_| (Role::Scan, limit.delta_rad)),
            lo.filter(|&lo| hi.is_none() && lo < delta_max)
                .map(|lo| (Role::Above, (ABOVE_FACTOR * lo).min(delta_max))),
            lo.and_then(|lo| {
                limit
                    .holds
                    .iter()
                    .filter(|h| {
                        h.verdict == crate::maneuver::Verdict::Undecided
                            && h.delta_rad > lo
                            && h.delta_rad <= limit.delta_rad
                    })
                    .map(|h| h.delta_rad)
                    .max_by(f64::total_cmp)
            })
            .map(|d| (Role::Undecided, d)),
        ]
        .into_iter()
        .flatten()
        .chain(
            crate::maneuver::detached::scan_deltas(limit)
                .filter(|_| detached)
                .into_iter()
                .flatten()
                .map(|d| (Role::Detached, d)),
        )
        .map(|(role, delta_rad)| Task {
            run,
            role,
            delta_rad,
        })
        .collect(),
        _ => PEAK_SCAN
            .iter()
            .map(|k| Task {
                run,
                role: Role::Scan,
                delta_rad: k * limit.delta_rad,
            })
            .collect(),
    }
}

/// What happened in a held test a wheel ended, e.g. "the car reached a_y cosβ = 22.83 m/s²
/// (reported 22.84), then beyond the braking limit: the front-left wheel locks at 17.6 s
/// after the steering reached δ". The car leaves the turn it held: near a fold under braking
/// the slip of the braked inner front wheel can creep towards its force peak for many
/// seconds while a_y cosβ and β are still, then the wheel locks; a hold shorter than that
/// creep takes the passing state for a steady one.
/// How a held test that was not steady still moved over its window.
fn motion_words(h: &Held) -> String {
    let mut words = format!(
        "a_y cosβ moved {:.2e} m/s², β {:.2e} rad",
        h.ay_range_mps2, h.beta_range_rad
    );
    if h.wheel_growth > HeldSpec::default().wheel_growth_max {
        words.push_str(&format!(
            ", a wheel's slip oscillation grew ×{:.2}",
            h.wheel_growth
        ));
    }
    words
}

fn wheel_stop_words(reason: crate::maneuver::StopReason, h: &Held, reported: f64) -> String {
    let wheels = crate::model::WHEELS
        .iter()
        .zip(h.stop_wheels)
        .filter(|(_, w)| *w)
        .map(|(n, _)| n.to_string())
        .collect();
    let after = h.stop_after_raise_s.unwrap_or(f64::NAN);
    // The sentence's time ("… locks at 17.7 s"), counted from the end of the rise, or within
    // it where the wheel went before the steering reached δ.
    let (t_s, when) = if after >= 0.0 {
        (after, " after the steering reached δ".to_string())
    } else {
        (
            h.raise_s + after,
            format!(" into the steering's {:.1} s rise", h.raise_s),
        )
    };
    let detail = crate::maneuver::StopDetail { t_s, wheels };
    let sentence = crate::maneuver::stop_sentence(reason, Some(&detail));
    format!(
        "the car reached a_y cosβ = {:.4} m/s² (reported {reported:.4}), then {sentence}{when}",
        h.peak_ay_vf_mps2.unwrap_or(f64::NAN)
    )
}

/// Judges run `r` from its held tests.
fn judge(run: usize, r: &RunResult, done: &[(Task, Held)]) -> RunCheck {
    let reported = r.ay_vf_mps2.unwrap_or(f64::NAN);
    let mut problems = Vec::new();
    let mut steady_ay = None;
    let mut hi = None;
    let mut scan = Vec::new();
    let margin = done
        .iter()
        .find(|(t, _)| t.role == Role::Margin)
        .map(|(t, h)| (t.delta_rad, *h));
    // Where the margin hold confirms the value, the largest steady δ's problem is the
    // limit's nature (a wheel on its force peak, a fold too flat to settle within the hold),
    // said in the verdict, not a disagreement.
    let confirmed = margin.filter(|(_, h)| {
        h.steady && h.stop.is_none() && ((h.ay_vf_mps2 - reported) / reported).abs() <= AY_SHARE
    });
    // The hold of `role`, where it settled with every wheel rolling.
    let held_long = |role| {
        done.iter()
            .find(|(t, _)| t.role == role)
            .map(|(t, h)| (t.delta_rad, *h))
            .filter(|(_, h)| h.steady && h.stop.is_none())
    };
    // The largest steady δ held longer, where the first hold did not settle, and the largest
    // undecided δ below the fold, held as long: the steadier of the two with more grip.
    let long = [held_long(Role::Long), held_long(Role::Undecided)]
        .into_iter()
        .flatten()
        .max_by(|a, b| a.1.ay_vf_mps2.total_cmp(&b.1.ay_vf_mps2));
    let mut notes = Vec::new();
    let mut below = None;
    let mut late = false;
    for (t, h) in done {
        match t.role {
            Role::Steady if !h.steady && h.stop.is_none() && long.is_some() => {
                let (d, l) = long.expect("checked");
                let which = if d == t.delta_rad {
                    "it".to_string()
                } else {
                    format!("δ = {d:.6} rad (undecided in the search)")
                };
                late = true;
                notes.push(format!(
                    "at a flat fold: δ = {:.6} rad (largest steady) does not settle within the hold; held {LONG_HOLD_S:.0} s {which} is steady at a_y cosβ = {:.4} m/s²",
                    t.delta_rad, l.ay_vf_mps2
                ));
            }
            Role::Steady if !h.steady && confirmed.is_some() => {
                let (d, m) = confirmed.expect("checked");
                below = Some(if h.stop.is_some() {
                    Below::ForceLimit
                } else {
                    Below::FlatFold
                });
                let why = match h.stop {
                    Some(reason) => format!(
                        "at a force limit: at δ = {:.6} rad (largest steady) {}",
                        t.delta_rad,
                        wheel_stop_words(reason, h, reported)
                    ),
                    None => format!(
                        "at a flat fold: δ = {:.6} rad (largest steady) does not settle within the hold ({} over its window)",
                        t.delta_rad,
                        motion_words(h)
                    ),
                };
                notes.push(format!(
                    "{why}; δ = {d:.6} rad, where the search's holds are {} % below the limit, holds a_y cosβ = {:.4} m/s²",
                    100.0 * MARGIN_SHARE,
                    m.ay_vf_mps2
                ));
                steady_ay = Some(m.ay_vf_mps2);
            }
            Role::Steady if !h.steady => problems.push(match h.stop {
                Some(reason) if h.wheel_stopped() => format!(
                    "δ = {:.6} rad (largest steady) is not held: from straight running {}",
                    t.delta_rad,
                    wheel_stop_words(reason, h, reported)
                ),
                Some(reason) => format!(
                    "δ = {:.6} rad (largest steady) is not held: the held test from straight running ended early: {}",
                    t.delta_rad,
                    crate::maneuver::stop_sentence(reason, None)
                ),
                None => format!(
                    "δ = {:.6} rad (largest steady) is not steady held: {}",
                    t.delta_rad,
                    motion_words(h)
                ),
            }),
            Role::Steady => {
                steady_ay = Some(steady_ay.map_or(h.ay_vf_mps2, |a: f64| a.max(h.ay_vf_mps2)));
            }
            Role::NotSteady => hi = Some((t.delta_rad, *h)),
            Role::Scan if h.steady => {
                steady_ay = Some(steady_ay.map_or(h.ay_vf_mps2, |a: f64| a.max(h.ay_vf_mps2)));
            }
            Role::Scan => {}
            Role::Detached => scan.push(*h),
            Role::Margin if confirmed.is_none() && long.is_none() => problems.push(format!(
                "the margin hold at δ = {:.6} rad ({} % below the limit on the search's holds) {}",
                t.delta_rad,
                100.0 * MARGIN_SHARE,
                if h.steady {
                    format!("holds a_y cosβ = {:.4} m/s²", h.ay_vf_mps2)
                } else if h.stop.is_some() && h.wheel_stopped() {
                    "ends at a wheel too".to_string()
                } else {
                    "is not steady either".to_string()
                }
            )),
            Role::Margin => {}
            Role::Above if h.steady && h.ay_vf_mps2 > (1.0 + AY_SHARE) * reported => {
                problems.push(format!(
                    "δ = {:.6} rad ({ABOVE_FACTOR} × the largest steady; the search held no δ the car left) is steady held at a_y cosβ = {:.4} m/s²: the branch goes on above the limit",
                    t.delta_rad, h.ay_vf_mps2
                ))
            }
            Role::Above => {}
            Role::Long | Role::Undecided if h.steady && h.stop.is_none() => {
                steady_ay = Some(steady_ay.map_or(h.ay_vf_mps2, |a: f64| a.max(h.ay_vf_mps2)));
            }
            Role::Long | Role::Undecided => {}
        }
    }
    // Above the largest steady δ the branch has ended: a steady hold there is another state
    // (the car jumped, e.g. to front slip beyond the peak) unless it holds at least the grip
    // of the branch's top.
    if let Some((d, h)) = hi {
        let top = steady_ay.unwrap_or(reported);
        if h.steady && h.ay_vf_mps2 >= (1.0 - AY_SHARE) * top {
            problems.push(format!(
                "δ = {d:.6} rad (smallest not steady) is steady held at a_y cosβ = {:.4} m/s²: the branch goes on",
                h.ay_vf_mps2
            ));
        }
    }
    let difference = steady_ay.map(|a| (a - reported) / reported);
    match difference {
        Some(d) if d.abs() > AY_SHARE => problems.push(format!(
            "held a_y cosβ {:.4} m/s² differs by {:+.2} % (allowed ±{} %)",
            steady_ay.unwrap_or(f64::NAN),
            100.0 * d,
            100.0 * AY_SHARE
        )),
        None if problems.is_empty() => problems.push("no held δ was steady".to_string()),
        _ => {}
    }
    RunCheck {
        run,
        agrees: problems.is_empty(),
        verdict: if problems.is_empty() {
            std::iter::once("agrees".to_string())
                .chain(notes)
                .collect::<Vec<_>>()
                .join(" ")
        } else {
            problems.join("; ")
        },
        reported_ay_vf_mps2: reported,
        held_ay_vf_mps2: steady_ay,
        difference,
        holds: done.iter().map(|(_, h)| *h).collect(),
        detached: crate::maneuver::detached::branch_of(reported, &scan),
        confirmed_below: below.filter(|_| problems.is_empty()),
        settled_late: late && problems.is_empty(),
    }
}

/// Checks every feasible run of `result` on rayon's pool, with `detached` also looking for
/// a detached stable branch above each fold; `progress(done, total)` is called after each
/// held test. Returns one check per feasible run, in run order.
pub fn verify(
    result: &SweepResult,
    spec: &HeldSpec,
    detached: bool,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<RunCheck>> {
    let model = PreparedModel::new(&result.setup)?;
    let all: Vec<Task> = result
        .runs
        .iter()
        .enumerate()
        .flat_map(|(i, r)| tasks(i, r, detached, result.setup.maneuver.stop.delta_max_rad))
        .collect();
    let total = std::sync::atomic::AtomicUsize::new(all.len());
    let counter = std::sync::atomic::AtomicUsize::new(0);
    // One held test, counted for the progress bar.
    let run_task = |t: &Task| {
        let r = &result.runs[t.run];
        // The detached scan steers quickly (4 s), the others at most at the ramp's rate.
        let spec = match t.role {
            Role::Detached => crate::maneuver::detached::spec(),
            Role::Long | Role::Undecided => HeldSpec {
                hold_s: LONG_HOLD_S,
                ..spec.at_rate(t.delta_rad, r.delta_rate_radps)
            },
            _ => spec.at_rate(t.delta_rad, r.delta_rate_radps),
        };
        let h = model.held(&result.setup, &r.target, &spec, t.delta_rad);
        let done = counter.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        progress(done, total.load(std::sync::atomic::Ordering::Relaxed));
        h
    };
    let held: Vec<Held> = all.par_iter().map(run_task).collect();
    let mut groups: Vec<Vec<(Task, Held)>> = Vec::new();
    for (t, h) in all.iter().zip(held) {
        match groups.last_mut() {
            Some(g) if g[0].0.run == t.run => g.push((*t, h)),
            _ => groups.push(vec![(*t, h)]),
        }
    }
    // The second pass: a margin hold where the largest steady δ could not be confirmed, and
    // a longer hold where it did not settle.
    let margin: Vec<(usize, Task)> = groups
        .iter()
        .enumerate()
        .flat_map(|(g, done)| {
            [
                margin_task(&result.runs[done[0].0.run], done),
                long_task(done),
            ]
            .into_iter()
            .flatten()
            .map(move |t| (g, t))
        })
        .collect();
    total.fetch_add(margin.len(), std::sync::atomic::Ordering::Relaxed);
    let margin_held: Vec<Held> = margin.par_iter().map(|(_, t)| run_task(t)).collect();
    for ((g, t), h) in margin.into_iter().zip(margin_held) {
        groups[g].push((t, h));
    }
    Ok(groups
        .iter()
        .map(|done| judge(done[0].0.run, &result.runs[done[0].0.run], done))
        .collect())
}

/// The longer hold of a run whose held test at the largest steady δ did not settle (no
/// wheel went): the same δ, held [`LONG_HOLD_S`].
fn long_task(done: &[(Task, Held)]) -> Option<Task> {
    let (t, h) = done.iter().find(|(t, _)| t.role == Role::Steady)?;
    (!h.steady && h.stop.is_none()).then_some(Task {
        role: Role::Long,
        ..*t
    })
}

/// The margin hold of a run whose held test at the largest steady δ ended at a wheel or
/// did not settle: at the δ where the search's steady holds, interpolated linearly in δ,
/// reach (1 − [`MARGIN_SHARE`]) of the reported a_y cosβ (scaled from the one steady hold
/// in proportion to δ where it is the only one above that). None for any other run.
fn margin_task(r: &RunResult, done: &[(Task, Held)]) -> Option<Task> {
    let (t, h) = done.iter().find(|(t, _)| t.role == Role::Steady)?;
    let wheel = h.wheel_stopped();
    if h.steady || !(wheel || h.stop.is_none()) {
        return None;
    }
    let reported = r.ay_vf_mps2?;
    let target = (1.0 - MARGIN_SHARE) * reported;
    let mut steady: Vec<(f64, f64)> = r
        .limit
        .as_ref()?
        .holds
        .iter()
        .filter(|h| h.verdict == crate::maneuver::Verdict::Steady && h.delta_rad <= t.delta_rad)
        .map(|h| (h.delta_rad, h.ay_vf_mps2))
        .collect();
    steady.sort_by(|a, b| a.0.total_cmp(&b.0));
    let below = steady.iter().rposition(|&(_, a)| a <= target);
    let delta = match below {
        Some(i) if i + 1 < steady.len() => {
            let ((d0, a0), (d1, a1)) = (steady[i], steady[i + 1]);
            d0 + (target - a0) / (a1 - a0) * (d1 - d0)
        }
        Some(_) => return None,
        None => {
            let &(d, a) = steady.first()?;
            d * target / a
        }
    };
    (delta.is_finite() && delta > 0.0 && delta < t.delta_rad).then_some(Task {
        run: t.run,
        role: Role::Margin,
        delta_rad: delta,
    })
}

/// The checks as CSV: one line per checked run.
pub fn to_csv(result: &SweepResult, checks: &[RunCheck]) -> String {
    use std::fmt::Write as _;
    let mut s = String::from(
        "gz_mps2,mu,v_mps,ax_mps2,status,method,reported_ay_vf_mps2,held_ay_vf_mps2,difference,agrees,verdict,\
         detached_delta_min_rad,detached_delta_max_rad,detached_ay_vf_mps2,detached_alpha_front_rad,detached_alpha_rear_rad\n",
    );
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
    for c in checks {
        let r = &result.runs[c.run];
        let method = r.limit.as_ref().map_or("", |l| l.method.as_str());
        let d = c.detached.as_ref();
        let alpha = d.and_then(|d| d.alpha_rad);
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},\"{}\",{},{},{},{},{}",
            r.target.gz_mps2,
            r.target.mu,
            r.target.v_mps,
            r.target.ax_mps2,
            r.status.as_str(),
            method,
            c.reported_ay_vf_mps2,
            opt(c.held_ay_vf_mps2),
            opt(c.difference),
            c.agrees,
            c.verdict.replace('"', "'"),
            opt(d.map(|d| d.delta_rad[0])),
            opt(d.map(|d| d.delta_rad[1])),
            opt(d.map(|d| d.ay_vf_mps2)),
            opt(alpha.map(|a| a[0])),
            opt(alpha.map(|a| a[1])),
        );
    }
    s
}
