//! The sweep: every (g̃, v, a_x) of the grid, run in parallel, results in grid order.
//!
//! Runs are independent and deterministic, so the result is bit-identical for any thread
//! count. A run that fails is marked in its [`RunResult`]; the rest of the sweep goes on.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::maneuver::{self, RunResult, Target, TimeSeries};
use crate::model::{OcdModel, PointMassValidation, VehicleModel};
use crate::setup::{GridValues, ModelKind, Setup};

/// Progress callback: (runs done, total).
pub type ProgressFn<'a> = &'a (dyn Fn(usize, usize) + Sync);
/// Result callback: (grid index, result).
pub type ResultFn<'a> = &'a (dyn Fn(usize, &RunResult) + Sync);

/// Callbacks and limits of a sweep. All optional.
#[derive(Default)]
pub struct Hooks<'a> {
    /// Called after each run with (runs done, total), from whichever thread ran it.
    pub progress: Option<ProgressFn<'a>>,
    /// Called after each run with its grid index and result (for streaming to a page).
    pub on_result: Option<ResultFn<'a>>,
    /// Set to `true` to stop the sweep; it then returns [`Error::Cancelled`].
    pub cancel: Option<&'a AtomicBool>,
    /// Number of worker threads (native only); `None` uses rayon's current pool.
    pub threads: Option<usize>,
}

/// A finished sweep: the setup, the grid's values and one result per run in grid order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepResult {
    /// What was run.
    pub setup: Setup,
    /// The grid's axis values.
    pub grid: GridValues,
    /// One result per run, index = (i_gz · n_v + i_v) · n_ax + i_ax.
    pub runs: Vec<RunResult>,
}

/// A model ready to run: built and checked once, cloned fresh for every run.
#[derive(Clone, Debug)]
pub enum PreparedModel {
    /// The validation model.
    Validation(PointMassValidation),
    /// The OCD double-track model.
    Ocd(OcdModel),
}

impl PreparedModel {
    /// Builds the model the setup names, checking its parameters.
    pub fn new(setup: &Setup) -> Result<Self> {
        Ok(match setup.model_kind()? {
            ModelKind::Validation => {
                PreparedModel::Validation(PointMassValidation::new(setup.validation)?)
            }
            ModelKind::Ocd => PreparedModel::Ocd(OcdModel::new(&setup.ocd_params()?)?),
        })
    }

    /// Runs one target on a fresh copy of the model (static dispatch inside the run).
    pub fn run(
        &self,
        setup: &Setup,
        target: &Target,
        record: Option<&mut TimeSeries>,
        cancel: Option<&AtomicBool>,
    ) -> RunResult {
        fn go<M: VehicleModel + Clone>(
            proto: &M,
            setup: &Setup,
            target: &Target,
            record: Option<&mut TimeSeries>,
            cancel: Option<&AtomicBool>,
        ) -> RunResult {
            let mut model = proto.clone();
            maneuver::run(
                &mut model,
                target,
                &setup.maneuver,
                &setup.drive,
                record,
                cancel,
            )
        }
        match self {
            PreparedModel::Validation(m) => go(m, setup, target, record, cancel),
            PreparedModel::Ocd(m) => go(m, setup, target, record, cancel),
        }
    }
}

impl PreparedModel {
    /// Steps a fresh copy `steps` times from straight driving at the target's speed with no
    /// inputs: a plain cost measurement for `gggv bench`, independent of the manoeuvre.
    pub fn step_plainly(&self, target: &Target, dt_s: f64, steps: usize) {
        fn go<M: VehicleModel + Clone>(proto: &M, v: f64, dt: f64, steps: usize) {
            let mut m = proto.clone();
            let (rf, rr) = m.rolling_radii_m();
            m.reset(&crate::model::InitialState {
                v_x_mps: v,
                wheel_speed_radps: [v / rf, v / rf, v / rr, v / rr],
            });
            for _ in 0..steps {
                m.step(dt);
            }
            std::hint::black_box(m.outputs());
        }
        match self {
            PreparedModel::Validation(m) => go(m, target.v_mps, dt_s, steps),
            PreparedModel::Ocd(m) => go(m, target.v_mps, dt_s, steps),
        }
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
        range
            .into_par_iter()
            .map(|index| {
                let result = self.run_one(index, None, hooks.cancel);
                if let Some(f) = hooks.on_result {
                    f(index, &result);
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

/// Runs the whole grid of `setup`.
pub fn run(setup: &Setup, hooks: &Hooks) -> Result<SweepResult> {
    let prepared = Prepared::new(setup)?;
    let all = || prepared.run_range(0..prepared.len(), hooks);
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
