//! The sweep: every (g̃, μ, v, a_x) of the grid, run in parallel, results in grid order.
//!
//! Runs are independent and deterministic, so the result is bit-identical for any thread
//! count. A run that fails is marked in its [`RunResult`]; the rest of the sweep goes on.
//!
//! # Adaptive a_x refinement
//!
//! With `grid.ax_adaptive_tol_mps2` = TOL > 0 the a_x values of the grid are a coarse start;
//! after they ran, every (g̃, μ, v) slice is refined in rounds ([`Refinement`]):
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

mod job;
mod merge;
mod part;
mod refine;

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

pub use job::{drive, Job, Progress, Task};
pub use merge::{merge, PartResult};
pub use part::{Part, Shard};
pub use refine::Refinement;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::maneuver::{self, Held, HeldSpec, RunResult, Target, TimeSeries};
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
/// virtual call into [`maneuver::run_target`] compiled for that type, with static calls for every
/// step.
#[derive(Clone)]
pub struct PreparedModel(Arc<dyn Runner>);

/// A built model of some type `M`, behind the one virtual call per run.
trait Runner: Send + Sync {
    fn run_target(
        &self,
        setup: &Setup,
        target: &Target,
        record: Option<&mut TimeSeries>,
        cancel: Option<&AtomicBool>,
    ) -> RunResult;
    fn step_plainly(&self, v_mps: f64, dt_s: f64, steps: usize) -> crate::model::Outputs;
    fn held(
        &self,
        setup: &Setup,
        target: &Target,
        spec: &HeldSpec,
        delta_rad: f64,
        record: Option<&mut TimeSeries>,
    ) -> Held;
    fn type_name(&self) -> &'static str;
}

/// The prototype every run clones.
struct Proto<M>(M);

impl<M: VehicleModel + Clone + Send + Sync> Runner for Proto<M> {
    fn run_target(
        &self,
        setup: &Setup,
        target: &Target,
        record: Option<&mut TimeSeries>,
        cancel: Option<&AtomicBool>,
    ) -> RunResult {
        let mut model = self.0.clone();
        maneuver::run_target::<M>(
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

    fn held(
        &self,
        setup: &Setup,
        target: &Target,
        spec: &HeldSpec,
        delta_rad: f64,
        record: Option<&mut TimeSeries>,
    ) -> Held {
        maneuver::held_steering_recorded(
            &self.0,
            target,
            &setup.maneuver,
            &setup.drive,
            spec,
            delta_rad,
            record,
        )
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

    /// Runs one target on a fresh copy of the model (static dispatch inside the run); with
    /// `search.detached_scan`, a limit of the stability search is then scanned for a detached
    /// stable branch ([`PreparedModel::detached_scan`]), whose holds count in the run's steps.
    pub fn run_target(
        &self,
        setup: &Setup,
        target: &Target,
        record: Option<&mut TimeSeries>,
        cancel: Option<&AtomicBool>,
    ) -> RunResult {
        let mut r = self.0.run_target(setup, target, record, cancel);
        let cancelled = cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed));
        if setup.maneuver.search.detached_scan && !cancelled {
            if let Some((found, steps)) = self.detached_scan(setup, &r) {
                r.steps += steps;
                if let Some(l) = r.limit.as_mut() {
                    l.detached = found;
                }
            }
        }
        r
    }

    /// For a single run shown alone (`gggv run`, the page's inspector): looks for a detached
    /// stable branch of `r` and records it in its limit, unless its setup's own scan
    /// (`search.detached_scan`) already looked. The scan's steps are not added: the run stays
    /// the one the sweep makes.
    pub fn look_for_detached(&self, setup: &Setup, r: &mut RunResult) {
        if setup.maneuver.search.detached_scan {
            return;
        }
        if let Some((found, _)) = self.detached_scan(setup, r) {
            if let Some(l) = r.limit.as_mut() {
                l.detached = found;
            }
        }
    }

    /// The held tests of [`maneuver::detached`] for run `r` of `setup`: the detached stable
    /// branch they found, if any, and their model steps; none for a run whose limit is not
    /// from the stability search.
    pub fn detached_scan(
        &self,
        setup: &Setup,
        r: &RunResult,
    ) -> Option<(Option<maneuver::DetachedBranch>, u64)> {
        let reported = r.ay_vf_mps2.filter(|_| r.status.is_feasible())?;
        let deltas = maneuver::detached::scan_deltas(r.limit.as_ref()?)?;
        let spec = maneuver::detached::spec();
        let holds: Vec<Held> = deltas
            .iter()
            .map(|&d| self.held(setup, &r.target, &spec, d))
            .collect();
        let steps = holds.iter().map(|h| h.steps).sum();
        Some((maneuver::detached::branch_of(reported, &holds), steps))
    }

    /// A held-steering test of δ = `delta_rad` from straight running at `target`
    /// ([`maneuver::held_steering`]).
    pub fn held(&self, setup: &Setup, target: &Target, spec: &HeldSpec, delta_rad: f64) -> Held {
        self.0.held(setup, target, spec, delta_rad, None)
    }

    /// [`PreparedModel::held`], with every sample of the test recorded into `record`
    /// ([`maneuver::held_steering_recorded`]).
    pub fn held_recorded(
        &self,
        setup: &Setup,
        target: &Target,
        spec: &HeldSpec,
        delta_rad: f64,
        record: &mut TimeSeries,
    ) -> Held {
        self.0.held(setup, target, spec, delta_rad, Some(record))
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
    use crate::setup::grid::{AX_MAX_MPS2, GZ_MAX_MPS2, MU_MAX, V_MAX_MPS};
    if target.v_mps <= 1.0 || target.v_mps > V_MAX_MPS {
        return Err(Error::invalid(
            "v",
            target.v_mps,
            format!("speeds must be > 1 m/s and at most {V_MAX_MPS} m/s"),
        ));
    }
    setup.model_params()?.check_loaded_speed(
        "v",
        target.v_mps,
        target.v_mps,
        target.ax_mps2 == 0.0,
    )?;
    if target.gz_mps2 <= 0.0 || target.gz_mps2 > GZ_MAX_MPS2 {
        return Err(Error::invalid(
            "gz",
            target.gz_mps2,
            format!("g̃ must be > 0 m/s² and at most {GZ_MAX_MPS2} m/s² (10 g)"),
        ));
    }
    if target.ax_mps2.abs() > AX_MAX_MPS2 {
        return Err(Error::invalid(
            "ax",
            target.ax_mps2,
            format!("a_x must be within ±{AX_MAX_MPS2} m/s² (10 g)"),
        ));
    }
    if !(target.mu.is_finite() && target.mu > 0.0 && target.mu <= MU_MAX) {
        return Err(Error::invalid(
            "mu",
            target.mu,
            format!("the friction scale μ must be a finite number > 0 and at most {MU_MAX}"),
        ));
    }
    let model = PreparedModel::new(setup)?;
    let mut ts = TimeSeries::default();
    let mut result = model.run_target(setup, target, Some(&mut ts), None);
    model.look_for_detached(setup, &mut result);
    Ok((result, ts))
}

/// A sweep ready to run: setup checked, grid expanded, model built. A [`Job`] hands out its
/// runs; [`run_setup`] runs it whole.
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
            .run_target(&self.setup, &self.grid.target(index), record, cancel)
    }
}

/// Runs the whole grid of `setup` (and its adaptive refinement when the setup asks for it)
/// as one [`Job`] ([`run_job`]).
pub fn run_setup(setup: &Setup, hooks: &Hooks) -> Result<SweepResult> {
    run_job(Job::new(setup, Part::Whole)?, hooks)?.into_sweep_result()
}

/// Runs one [`Part`] of the grid of `setup` (see [`run_setup`]), for [`merge`].
pub fn run_part(setup: &Setup, part: Part, hooks: &Hooks) -> Result<PartResult> {
    run_job(Job::new(setup, part)?, hooks)?.into_part_result()
}

/// Runs a job to the end, [`drive`]n on rayon's pool (a pool of `hooks.threads` when given),
/// and gives it back done.
pub fn run_job(job: Job, hooks: &Hooks) -> Result<Job> {
    let job = Mutex::new(job);
    drive_in_pool(&job, hooks)?;
    Ok(job.into_inner().unwrap_or_else(|e| e.into_inner()))
}

/// [`drive`]s the job behind `job` to the end on a rayon pool of `hooks.threads` threads (or
/// the current pool), as [`run_job`] does, but leaves the job with the caller, so that
/// another thread can follow it while it runs: lock the mutex for its [`Job::progress`], set
/// its [`Job::cancel_flag`] to stop it (without `hooks.cancel`, the flag `drive` polls). The
/// Python extension runs its sweeps so, following them from the thread that holds the GIL.
pub fn drive_in_pool(job: &Mutex<Job>, hooks: &Hooks) -> Result<()> {
    in_pool(hooks.threads, || drive(job, hooks))
}

/// Runs `f` on a rayon pool of `threads` threads, or on the current pool.
fn in_pool<T: Send>(threads: Option<usize>, f: impl FnOnce() -> Result<T> + Send) -> Result<T> {
    match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| {
                Error::invalid("threads", n, format!("cannot start the thread pool: {e}"))
            })?
            .install(f),
        None => f(),
    }
}
