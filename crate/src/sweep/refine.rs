//! The adaptive a_x refinement of the sweep (see the [module docs](super)) as a sequence of
//! rounds over any set of (g̃, μ, v) slices: the slices are independent, so refining a subset
//! gives exactly the runs the whole grid's refinement gives those slices.

use crate::maneuver::{RunResult, Target};
use crate::setup::GridValues;

use super::{ADAPTIVE_MAX_BISECTIONS, ADAPTIVE_MAX_DEPTH};

/// The adaptive refinement as a sequence of rounds ([`super::Job`] drives it): ask for a
/// round's targets with [`Refinement::round`], run them in any order, hand the results back
/// in the order of the targets with [`Refinement::accept`], repeat until a round is empty,
/// then take every run with [`Refinement::into_runs`].
#[derive(Clone, Debug)]
pub struct Refinement {
    tol: f64,
    grid: GridValues,
    /// The grid's slice index of each slice refined here (increasing).
    ids: Vec<usize>,
    /// Every slice's runs so far, sorted by a_x.
    slices: Vec<Vec<RunResult>>,
    stage: Stage,
    /// The intervals whose midpoints are the targets of the round asked for.
    asked: Vec<Interval>,
}

/// An a_x interval of one slice to probe at its midpoint.
#[derive(Clone, Copy, Debug)]
struct Interval {
    /// Position of the slice in [`Refinement::slices`].
    slice: usize,
    lo: f64,
    hi: f64,
    /// Chord refinement depth (0 for an end's bracket).
    depth: usize,
}

impl Interval {
    fn mid(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }
}

#[derive(Clone, Debug)]
enum Stage {
    /// Bisecting both ends; the number of rounds so far.
    Ends(usize),
    /// Chords: the intervals to split next.
    Chords(Vec<Interval>),
}

impl Refinement {
    /// Starts refining `slices`: each the grid's slice index (increasing) and that slice's
    /// coarse runs, sorted by a_x; `tol` [m/s²] > 0.
    pub fn new(grid: &GridValues, tol: f64, slices: Vec<(usize, Vec<RunResult>)>) -> Self {
        debug_assert!(slices.windows(2).all(|w| w[0].0 < w[1].0));
        let (ids, slices) = slices.into_iter().unzip();
        Self {
            tol,
            grid: grid.clone(),
            ids,
            slices,
            stage: Stage::Ends(0),
            asked: Vec::new(),
        }
    }

    /// The targets of the next round; empty when the refinement is complete.
    pub fn round(&mut self) -> Vec<Target> {
        debug_assert!(self.asked.is_empty(), "accept the last round first");
        if let Stage::Ends(done) = self.stage {
            let ends = if done < ADAPTIVE_MAX_BISECTIONS {
                self.end_probes()
            } else {
                Vec::new()
            };
            if !ends.is_empty() {
                self.asked = ends;
                return self.asked_targets();
            }
            self.stage = Stage::Chords(self.first_chords());
        }
        if let Stage::Chords(intervals) = &mut self.stage {
            self.asked = std::mem::take(intervals);
        }
        self.asked_targets()
    }

    /// Takes the results of the last round, in the order of its targets.
    pub fn accept(&mut self, results: Vec<RunResult>) {
        assert_eq!(results.len(), self.asked.len(), "one result per target");
        let asked = std::mem::take(&mut self.asked);
        match &mut self.stage {
            Stage::Ends(done) => {
                *done += 1;
                for (i, r) in asked.iter().zip(results) {
                    insert_sorted(&mut self.slices[i.slice], r);
                }
            }
            Stage::Chords(next) => {
                for (
                    &Interval {
                        slice,
                        lo,
                        hi,
                        depth,
                    },
                    r,
                ) in asked.iter().zip(results)
                {
                    let mid = r.target.ax_mps2;
                    let runs = &self.slices[slice];
                    let at = |ax: f64| {
                        runs.binary_search_by(|x| x.target.ax_mps2.total_cmp(&ax))
                            .ok()
                            .and_then(|i| envelope_point(&runs[i]))
                    };
                    let deviation = match (at(lo), envelope_point(&r), at(hi)) {
                        (Some(a), Some(p), Some(b)) => Some(chord_distance(a, p, b)),
                        _ => None,
                    };
                    insert_sorted(&mut self.slices[slice], r);
                    if deviation.is_some_and(|d| d > self.tol) && depth < ADAPTIVE_MAX_DEPTH {
                        let depth = depth + 1;
                        next.push(Interval {
                            slice,
                            lo,
                            hi: mid,
                            depth,
                        });
                        next.push(Interval {
                            slice,
                            lo: mid,
                            hi,
                            depth,
                        });
                    }
                }
            }
        }
    }

    /// Every run, probes included, slice after slice, sorted by a_x within a slice.
    pub fn into_runs(self) -> Vec<RunResult> {
        self.slices.concat()
    }

    /// Every slice's runs, probes included, with the grid's slice index.
    pub fn into_slices(self) -> Vec<(usize, Vec<RunResult>)> {
        self.ids.into_iter().zip(self.slices).collect()
    }

    /// 1. The brackets around both ends of every slice's feasible range that are still at
    ///    least TOL wide.
    fn end_probes(&self) -> Vec<Interval> {
        let mut requests = Vec::new();
        for (s, runs) in self.slices.iter().enumerate() {
            let feasible = |r: &RunResult| r.status.is_feasible();
            let (Some(first), Some(last)) = (
                runs.iter().position(feasible),
                runs.iter().rposition(feasible),
            ) else {
                continue;
            };
            let bracket = |below: usize| Interval {
                slice: s,
                lo: runs[below].target.ax_mps2,
                hi: runs[below + 1].target.ax_mps2,
                depth: 0,
            };
            if first > 0 {
                requests.push(bracket(first - 1));
            }
            if last + 1 < runs.len() {
                requests.push(bracket(last));
            }
        }
        requests.retain(|i| i.hi - i.lo >= self.tol);
        requests
    }

    /// 2. Every interval between two neighbouring envelope points, at depth 1.
    fn first_chords(&self) -> Vec<Interval> {
        let mut intervals = Vec::new();
        for (s, runs) in self.slices.iter().enumerate() {
            for w in runs.windows(2) {
                if envelope_point(&w[0]).is_some() && envelope_point(&w[1]).is_some() {
                    intervals.push(Interval {
                        slice: s,
                        lo: w[0].target.ax_mps2,
                        hi: w[1].target.ax_mps2,
                        depth: 1,
                    });
                }
            }
        }
        intervals
    }

    /// The targets of `asked`: the a_x midpoint of each interval in its slice.
    fn asked_targets(&self) -> Vec<Target> {
        self.asked
            .iter()
            .map(|i| self.grid.slice_target(self.ids[i.slice], i.mid()))
            .collect()
    }
}

/// The envelope point (|a_y,corr|, a_x) [m/s²] of a feasible run with a finite a_y.
fn envelope_point(r: &RunResult) -> Option<(f64, f64)> {
    r.ay_corr_mps2
        .filter(|ay| r.status.is_feasible() && ay.is_finite())
        .map(|ay| (ay.abs(), r.target.ax_mps2))
}

/// Distance of `p` from the straight line through `a` and `b` (points in the (a_y, a_x)
/// plane) [m/s²].
fn chord_distance(a: (f64, f64), p: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let length = (dx * dx + dy * dy).sqrt();
    ((dx * (p.1 - a.1) - dy * (p.0 - a.0)) / length).abs()
}

/// Inserts `r` into `runs` (sorted by a_x) at its a_x.
fn insert_sorted(runs: &mut Vec<RunResult>, r: RunResult) {
    let at = runs.partition_point(|x| x.target.ax_mps2 < r.target.ax_mps2);
    runs.insert(at, r);
}
