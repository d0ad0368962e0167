//! The sweep: every (g̃, μ, v, a_x) of the grid, run in parallel, results in grid order.
//!
//! Runs are independent and deterministic, so the result is bit-identical for any thread
//! count. A run that fails is marked in its [`RunResult`]; the rest of the sweep goes on.
//!
//! # Adaptive a_x refinement
//!
//! With `grid.ax_adaptive_tol_mps2` = TOL > 0 the a_x values of the grid are a coarse start;
//! after they ran, every (g̃, μ, v) slice is refined in rounds ([`Prepared::refine`]):
//!
//! 1. **Ends.** Between the last infeasible and the first feasible a_x, and between the last
//!    feasible and the next a_x above it, the midpoint is run, and the bracket halved again,
//!    until it is narrower than TOL (at most [`ADAPTIVE_MAX_BISECTIONS`] times per end).
//! 2. **Chords.** Between every two neighbouring feasible runs the a_x midpoint is run; its
//!    envelope point (|a_y,corr|, a_x) is measured against the straight chord of its two
//!    neighbours, and where its distance exceeds TOL both halves are split the same way (to
//!    a depth of [`ADAPTIVE_MAX_DEPTH`]).
//!
//! The new a_x values of one round, over all slices, run in parallel; the results are merged
//! in a fixed order, so the refinement is as deterministic as the grid. The result keeps
//! every run, probes included ([`RunResult::adaptive`]), slice after slice in grid order and
//! sorted by a_x within a slice ([`SweepResult::slice_ranges`]).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::maneuver::{self, RunResult, Target, TimeSeries};
use crate::model::VehicleModel;
use crate::registry::ModelVisitor;
use crate::setup::{GridValues, Setup};

/// Progress callback: (runs done, total).
pub type ProgressFn<'a> = &'a (dyn Fn(usize, usize) + Sync);
/// Result callback: (grid index, result).
pub type ResultFn<'a> = &'a (dyn Fn(usize, &RunResult) + Sync);

/// Callbacks and limits of a sweep. All optional.
#[derive(Default)]
pub struct Hooks<'a> {
    /// Called after each run with (runs done, total), from whichever thread ran it.
    pub progress: Option<ProgressFn<'a>>,
    /// Called after each run with its grid index and result (for streaming to a page); the
    /// probes of an adaptive refinement follow with indices from the cube's size on.
    pub on_result: Option<ResultFn<'a>>,
    /// Set to `true` to stop the sweep; it then returns [`Error::Cancelled`].
    pub cancel: Option<&'a AtomicBool>,
    /// Number of worker threads (native only); `None` uses rayon's current pool.
    pub threads: Option<usize>,
}

/// Most bisections of one end of a slice's feasible a_x range (module docs).
pub const ADAPTIVE_MAX_BISECTIONS: usize = 16;
/// Deepest chord refinement between two neighbouring feasible runs (module docs).
pub const ADAPTIVE_MAX_DEPTH: usize = 6;

/// A finished sweep: the setup, the grid's values and the runs in grid order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepResult {
    /// What was run.
    pub setup: Setup,
    /// The grid's axis values (for an adaptive sweep, `ax` is the coarse set).
    pub grid: GridValues,
    /// The runs. For a cube one per grid point, index = ((i_gz · n_μ + i_μ) · n_v + i_v) ·
    /// n_ax + i_ax; for an adaptive sweep every run, slices in that order, each sorted by a_x.
    pub runs: Vec<RunResult>,
}

impl SweepResult {
    /// Whether the a_x values were refined adaptively.
    pub fn is_adaptive(&self) -> bool {
        self.setup.grid.ax_adaptive_tol_mps2 > 0.0
    }

    /// The runs of one friction scale `mu` of the grid, as the result of a sweep of that μ
    /// alone would hold them (the runs are independent, so they are the same runs).
    pub fn at_mu(&self, mu: f64) -> Result<SweepResult> {
        if !self.grid.mu.contains(&mu) {
            return Err(Error::invalid(
                "mu",
                mu,
                format!("one of the sweep's friction scales {:?}", self.grid.mu),
            ));
        }
        let mut setup = self.setup.clone();
        setup.grid.mu = crate::setup::Range::single(mu);
        let mut grid = self.grid.clone();
        grid.mu = vec![mu];
        Ok(SweepResult {
            setup,
            grid,
            runs: self
                .runs
                .iter()
                .filter(|r| r.target.mu == mu)
                .cloned()
                .collect(),
        })
    }

    /// The runs of every (g̃, μ, v) slice as index ranges into `runs`, in slice order
    /// (i_gz · n_μ · n_v + i_μ · n_v + i_v; see [`GridValues::slice_target`]). Checks that the
    /// runs are in grid order: for a cube one run per grid point, for an adaptive sweep each
    /// slice's runs together and strictly increasing in a_x.
    pub fn slice_ranges(&self) -> Result<Vec<std::ops::Range<usize>>> {
        let g = &self.grid;
        let n_slices = g.slices();
        let bad = |value: String, allowed: String| Error::invalid("sweep result", value, allowed);
        if g.is_empty() {
            return Err(bad(
                "an empty grid".into(),
                "a sweep result needs at least one grid point".into(),
            ));
        }
        if !self.is_adaptive() {
            if self.runs.len() != g.len() {
                return Err(bad(
                    format!("{} runs for a grid of {} points", self.runs.len(), g.len()),
                    "an export needs one run per grid point (a finished sweep)".into(),
                ));
            }
            if let Some((i, r)) = self
                .runs
                .iter()
                .enumerate()
                .find(|(i, r)| r.target != g.target(*i))
            {
                return Err(bad(
                    format!("run {i} at {:?}", r.target),
                    format!(
                        "runs must be in grid order (g̃ slowest, then μ, v, a_x fastest); run \
                         {i} is {:?} in the grid",
                        g.target(i)
                    ),
                ));
            }
            let n_ax = g.ax.len();
            return Ok((0..n_slices).map(|s| s * n_ax..(s + 1) * n_ax).collect());
        }
        let in_slice = |s: usize, t: &Target| {
            let k = g.slice_target(s, t.ax_mps2);
            k.gz_mps2 == t.gz_mps2 && k.mu == t.mu && k.v_mps == t.v_mps
        };
        let mut ranges = Vec::with_capacity(n_slices);
        let mut start = 0;
        for (i, r) in self.runs.iter().enumerate() {
            let t = &r.target;
            let s = ranges.len();
            if i > start && in_slice(s, t) {
                if t.ax_mps2.total_cmp(&self.runs[i - 1].target.ax_mps2)
                    != std::cmp::Ordering::Greater
                {
                    return Err(bad(
                        format!("run {i} at {t:?}"),
                        "the runs of an adaptive slice must be sorted by a_x, each a_x once".into(),
                    ));
                }
                continue;
            }
            if i > start {
                ranges.push(start..i);
                start = i;
            }
            if ranges.len() >= n_slices || !in_slice(ranges.len(), t) {
                return Err(bad(
                    format!("run {i} at {t:?}"),
                    format!(
                        "runs must come slice after slice in grid order (g̃ slowest, then μ, \
                         v); the next slice is {:?}",
                        (ranges.len() < n_slices).then(|| g.slice_target(ranges.len(), f64::NAN))
                    ),
                ));
            }
        }
        if !self.runs.is_empty() {
            ranges.push(start..self.runs.len());
        }
        if ranges.len() != n_slices {
            return Err(bad(
                format!("{} slices with runs", ranges.len()),
                format!("every one of the grid's {n_slices} (g̃, μ, v) slices needs its runs"),
            ));
        }
        Ok(ranges)
    }
}

/// A model ready to run: built and checked once, cloned fresh for every run. Its type is
/// chosen once, when it is built ([`crate::registry::Params::build`]); each run is then one
/// virtual call into [`maneuver::run`] compiled for that type, with static calls for every
/// step.
#[derive(Clone)]
pub struct PreparedModel(Arc<dyn Runner>);

/// A built model of some type `M`, behind the one virtual call per run.
trait Runner: Send + Sync {
    fn run(
        &self,
        setup: &Setup,
        target: &Target,
        record: Option<&mut TimeSeries>,
        cancel: Option<&AtomicBool>,
    ) -> RunResult;
    fn step_plainly(&self, v_mps: f64, dt_s: f64, steps: usize) -> crate::model::Outputs;
    fn type_name(&self) -> &'static str;
}

/// The prototype every run clones.
struct Proto<M>(M);

impl<M: VehicleModel + Clone + Send + Sync> Runner for Proto<M> {
    fn run(
        &self,
        setup: &Setup,
        target: &Target,
        record: Option<&mut TimeSeries>,
        cancel: Option<&AtomicBool>,
    ) -> RunResult {
        let mut model = self.0.clone();
        maneuver::run::<M>(
            &mut model,
            target,
            &setup.maneuver,
            &setup.drive,
            record,
            cancel,
        )
    }

    fn step_plainly(&self, v: f64, dt: f64, steps: usize) -> crate::model::Outputs {
        let mut m = self.0.clone();
        let (rf, rr) = m.rolling_radii_m();
        m.reset(&crate::model::InitialState {
            v_x_mps: v,
            wheel_speed_radps: [v / rf, v / rf, v / rr, v / rr],
        });
        for _ in 0..steps {
            m.step(dt);
        }
        std::hint::black_box(m.outputs())
    }

    fn type_name(&self) -> &'static str {
        std::any::type_name::<M>()
    }
}

/// [`crate::registry::Params::build`]'s visitor that keeps the model as a [`PreparedModel`].
struct Prepare;

impl ModelVisitor for Prepare {
    type Output = PreparedModel;
    fn visit<M: VehicleModel + Clone + Send + Sync + 'static>(self, model: M) -> PreparedModel {
        PreparedModel(Arc::new(Proto(model)))
    }
}

impl std::fmt::Debug for PreparedModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("PreparedModel")
            .field(&self.0.type_name())
            .finish()
    }
}

impl PreparedModel {
    /// Builds the model the setup names, checking its parameters.
    pub fn new(setup: &Setup) -> Result<Self> {
        setup.model_params()?.build(setup.grid.mu_axles, Prepare)
    }

    /// Runs one target on a fresh copy of the model (static dispatch inside the run).
    pub fn run(
        &self,
        setup: &Setup,
        target: &Target,
        record: Option<&mut TimeSeries>,
        cancel: Option<&AtomicBool>,
    ) -> RunResult {
        self.0.run(setup, target, record, cancel)
    }

    /// Steps a fresh copy `steps` times by `dt_s` from straight driving at the target's speed
    /// with no inputs: a plain cost measurement for `gggv bench` and the page, independent of
    /// the manoeuvre. Returns the outputs after the last step (non-finite if it diverged).
    pub fn step_plainly(&self, target: &Target, dt_s: f64, steps: usize) -> crate::model::Outputs {
        self.0.step_plainly(target.v_mps, dt_s, steps)
    }
}

/// Runs a single target of `setup` and records its time series.
pub fn run_single(setup: &Setup, target: &Target) -> Result<(RunResult, TimeSeries)> {
    setup.validate()?;
    for (name, value) in [
        ("v", target.v_mps),
        ("gz", target.gz_mps2),
        ("ax", target.ax_mps2),
    ] {
        if !value.is_finite() {
            return Err(Error::invalid(name, value, "must be a finite number"));
        }
    }
    if target.v_mps <= 1.0 {
        return Err(Error::invalid("v", target.v_mps, "speeds must be > 1 m/s"));
    }
    if target.gz_mps2 <= 0.0 {
        return Err(Error::invalid("gz", target.gz_mps2, "g̃ must be > 0 m/s²"));
    }
    if !(target.mu.is_finite() && target.mu > 0.0) {
        return Err(Error::invalid(
            "mu",
            target.mu,
            "the friction scale μ must be a finite number > 0",
        ));
    }
    let model = PreparedModel::new(setup)?;
    let mut ts = TimeSeries::default();
    let result = model.run(setup, target, Some(&mut ts), None);
    Ok((result, ts))
}

/// A sweep ready to run: setup checked, grid expanded, model built. The browser runs it in
/// batches (to post results and honour cancel between them); [`run`] runs it whole.
#[derive(Clone, Debug)]
pub struct Prepared {
    setup: Setup,
    grid: GridValues,
    model: PreparedModel,
}

impl Prepared {
    /// Checks `setup` and prepares its sweep.
    pub fn new(setup: &Setup) -> Result<Self> {
        setup.validate()?;
        Ok(Self {
            setup: setup.clone(),
            grid: setup.grid.values()?,
            model: PreparedModel::new(setup)?,
        })
    }

    /// The setup.
    pub fn setup(&self) -> &Setup {
        &self.setup
    }

    /// The grid's values.
    pub fn grid(&self) -> &GridValues {
        &self.grid
    }

    /// The prepared model.
    pub fn model(&self) -> &PreparedModel {
        &self.model
    }

    /// Number of runs.
    pub fn len(&self) -> usize {
        self.grid.len()
    }

    /// Whether there is nothing to run (never, for a validated grid).
    pub fn is_empty(&self) -> bool {
        self.grid.is_empty()
    }

    /// Runs grid index `index`, recording its time series when `record` is given.
    pub fn run_one(
        &self,
        index: usize,
        record: Option<&mut TimeSeries>,
        cancel: Option<&AtomicBool>,
    ) -> RunResult {
        self.model
            .run(&self.setup, &self.grid.target(index), record, cancel)
    }

    /// Runs the grid indices in `range` in parallel on rayon's current pool; results in
    /// index order.
    pub fn run_range(&self, range: std::ops::Range<usize>, hooks: &Hooks) -> Vec<RunResult> {
        let done = AtomicUsize::new(range.start);
        let total = self.len();
        let start = range.start;
        let mut out: Vec<(usize, RunResult)> = self
            .schedule(range)
            .into_par_iter()
            .with_max_len(1)
            .map(|index| {
                let result = self.run_one(index, None, hooks.cancel);
                if let Some(f) = hooks.on_result {
                    f(index, &result);
                }
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(f) = hooks.progress {
                    f(n, total);
                }
                (index, result)
            })
            .collect();
        // Back into grid order: every run is independent, so the order they ran in does not
        // change a bit of the result.
        out.sort_unstable_by_key(|&(i, _)| i);
        debug_assert!(out.iter().enumerate().all(|(k, &(i, _))| i == start + k));
        out.into_iter().map(|(_, r)| r).collect()
    }

    /// The indices of `range` in the order to start them: the runs expected to take longest
    /// first (small |a_x| at high speed has the largest a_y and so the longest ramp), so the
    /// last runs a thread picks up are short ones and the threads finish together. One run
    /// per task (`with_max_len(1)`) lets rayon's work stealing balance the rest.
    pub fn schedule(&self, range: std::ops::Range<usize>) -> Vec<usize> {
        let mut order: Vec<usize> = range.collect();
        order.sort_by(|&a, &b| {
            let (ta, tb) = (self.grid.target(a), self.grid.target(b));
            ta.ax_mps2
                .abs()
                .total_cmp(&tb.ax_mps2.abs())
                .then(tb.v_mps.total_cmp(&ta.v_mps))
                .then(a.cmp(&b))
        });
        order
    }

    /// The adaptive refinement of the module docs over the cube's results `runs` (in grid
    /// order, as [`Prepared::run_range`] gives them), on rayon's current pool: every run,
    /// probes included, slice after slice, sorted by a_x within a slice. Returns `runs` as they
    /// are when the setup asks for no refinement. `hooks.on_result` gets the probes with
    /// indices from the cube's size on, in the order they were started; `hooks.progress` a
    /// total that grows with every round.
    pub fn refine(&self, runs: Vec<RunResult>, hooks: &Hooks) -> Vec<RunResult> {
        let mut refinement = match Refinement::new(self, runs) {
            Ok(r) => r,
            Err(runs) => return runs,
        };
        let mut next_index = self.len();
        let cancelled = || hooks.cancel.is_some_and(|c| c.load(Ordering::Relaxed));
        loop {
            let targets = refinement.round();
            if targets.is_empty() || cancelled() {
                break;
            }
            let results = self.run_probes(&targets, &mut next_index, hooks);
            refinement.accept(results);
        }
        refinement.into_runs()
    }

    /// Runs one adaptive probe (a target off the cube), marked as such.
    pub fn run_probe(
        &self,
        target: &Target,
        record: Option<&mut TimeSeries>,
        cancel: Option<&AtomicBool>,
    ) -> RunResult {
        let mut result = self.model.run(&self.setup, target, record, cancel);
        result.adaptive = true;
        result
    }

    /// Runs the probes in parallel; results in the order of `targets`.
    fn run_probes(
        &self,
        targets: &[Target],
        next_index: &mut usize,
        hooks: &Hooks,
    ) -> Vec<RunResult> {
        let first = *next_index;
        *next_index += targets.len();
        let total = *next_index;
        let done = AtomicUsize::new(first);
        targets
            .par_iter()
            .enumerate()
            .map(|(k, target)| {
                let result = self.run_probe(target, None, hooks.cancel);
                if let Some(f) = hooks.on_result {
                    f(first + k, &result);
                }
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(f) = hooks.progress {
                    f(n, total);
                }
                result
            })
            .collect()
    }

    /// Wraps all results (in grid order) into a [`SweepResult`].
    pub fn finish(self, runs: Vec<RunResult>) -> SweepResult {
        SweepResult {
            setup: self.setup,
            grid: self.grid,
            runs,
        }
    }
}

/// The adaptive refinement of the module docs as a sequence of rounds, for a caller that
/// runs the probes itself ([`Prepared::refine`] on rayon's pool, the page in batches): ask
/// for a round's targets with [`Refinement::round`], run them in any order, hand the results
/// back in the order of the targets with [`Refinement::accept`], repeat until a round is
/// empty, then take every run with [`Refinement::into_runs`].
#[derive(Clone, Debug)]
pub struct Refinement {
    tol: f64,
    grid: GridValues,
    /// Every slice's runs so far, sorted by a_x.
    slices: Vec<Vec<RunResult>>,
    stage: Stage,
    /// The intervals whose midpoints are the targets of the round asked for.
    asked: Vec<Interval>,
}

/// An a_x interval of one slice to probe at its midpoint.
#[derive(Clone, Copy, Debug)]
struct Interval {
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
    /// Starts refining the cube's results `runs` (grid order); gives `runs` back when the
    /// setup asks for no refinement or `runs` is not the whole cube.
    pub fn new(
        prepared: &Prepared,
        runs: Vec<RunResult>,
    ) -> std::result::Result<Self, Vec<RunResult>> {
        let tol = prepared.setup.grid.ax_adaptive_tol_mps2;
        if tol <= 0.0 || runs.len() != prepared.len() {
            return Err(runs);
        }
        let n_ax = prepared.grid.ax.len();
        Ok(Self {
            tol,
            grid: prepared.grid.clone(),
            slices: runs.chunks(n_ax).map(|c| c.to_vec()).collect(),
            stage: Stage::Ends(0),
            asked: Vec::new(),
        })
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
            .map(|i| self.grid.slice_target(i.slice, i.mid()))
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

/// Runs the whole grid of `setup` (and its adaptive refinement when the setup asks for it).
pub fn run(setup: &Setup, hooks: &Hooks) -> Result<SweepResult> {
    let prepared = Prepared::new(setup)?;
    let all = || {
        let runs = prepared.run_range(0..prepared.len(), hooks);
        prepared.refine(runs, hooks)
    };
    let runs = match hooks.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| {
                Error::invalid("threads", n, format!("cannot start the thread pool: {e}"))
            })?
            .install(all),
        None => all(),
    };
    if hooks.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
        return Err(Error::Cancelled);
    }
    Ok(prepared.finish(runs))
}
