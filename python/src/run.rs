//! Running sweeps: each one a [`Job`] of the core, driven on the core's pool by a thread of
//! its own while the calling thread, which holds the GIL, follows the job ([`follow`]): it
//! reports the job's progress and forwards Ctrl-C to the job's cancel flag. Shards and their
//! merge as `gggv sweep --shard I/N` and `gggv merge` do them, with the shards' sizes as the
//! core deals them; a single run with its time series.

use std::sync::atomic::Ordering;
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use gggv::export;
use gggv::maneuver::Target;
use gggv::setup::Setup;
use gggv::sweep::{self, Hooks, Job, Part, Progress, Shard};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::py_err;
use crate::result::{series_dict, PySweepResult};
use crate::setup::PySetup;

/// How often the calling thread looks for Ctrl-C and reports progress while a sweep runs.
const POLL: Duration = Duration::from_millis(100);

/// Refuses `threads=0` in the CLI's words for `--threads`.
fn check_threads(threads: Option<usize>) -> PyResult<()> {
    if threads == Some(0) {
        return Err(py_err(gggv::Error::invalid(
            "threads",
            0,
            "must be a whole number >= 1",
        )));
    }
    Ok(())
}

/// A job of `part` of `setup`'s sweep (model prepared by the core), with the GIL released.
fn start(py: Python<'_>, setup: &Setup, part: Part) -> PyResult<Job> {
    py.detach(|| Job::new(setup, part)).map_err(py_err)
}

/// What one wait of [`follow`] gives back: the receiver of the worker's outcome (it cannot be
/// shared with the thread that waits without the GIL, so it goes there and back), what came
/// on it, and the job's progress after the wait.
type Waited = (
    Receiver<gggv::Result<()>>,
    Result<gggv::Result<()>, RecvTimeoutError>,
    Progress,
);

/// Runs `job` to the end on the core's pool of `threads` workers (default all cores,
/// [`sweep::drive_in_pool`]) from a thread of its own, with the GIL released, and gives it back
/// done. The calling thread follows the job: every [`POLL`] it reads the job's
/// [`Job::progress`] and calls `progress(done, total)` when that moved (the total grows with
/// an adaptive refinement's rounds), and checks for signals. A `KeyboardInterrupt` (Ctrl-C),
/// or an error of the callback, sets the job's cancel flag (the runs in flight stop at their
/// next poll) and is raised once the workers stopped.
fn follow(
    py: Python<'_>,
    job: Job,
    threads: Option<usize>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<Job> {
    let cancel = job.cancel_flag().clone();
    let job = Mutex::new(job);
    let hooks = Hooks {
        threads,
        ..Hooks::default()
    };
    let (job_ref, hooks_ref) = (&job, &hooks);
    let mut shown: Option<(usize, usize)> = None;
    let mut failure: Option<PyErr> = None;
    let outcome = std::thread::scope(|s| {
        let (tx, rx) = mpsc::sync_channel(1);
        let worker = s.spawn(move || {
            // A panic drops the sender unsent: the receiver sees it disconnected.
            let _ = tx.send(sweep::drive_in_pool(job_ref, hooks_ref));
        });
        let mut rx = rx;
        let outcome = loop {
            let (back, waited, now): Waited = py.detach(move || {
                let waited = rx.recv_timeout(POLL);
                let now = job_ref.lock().unwrap_or_else(|e| e.into_inner()).progress();
                (rx, waited, now)
            });
            rx = back;
            if failure.is_none() {
                let now = (now.done, now.total);
                if let Some(f) = progress.filter(|_| shown != Some(now)) {
                    shown = Some(now);
                    failure = f.call1(now).err();
                }
                if failure.is_none() {
                    failure = py.check_signals().err();
                }
                if failure.is_some() {
                    cancel.store(true, Ordering::Relaxed);
                }
            }
            match waited {
                Ok(result) => break Some(result),
                Err(RecvTimeoutError::Timeout) => continue,
                Err(RecvTimeoutError::Disconnected) => break None,
            }
        };
        let joined = py.detach(|| worker.join());
        outcome.filter(|_| joined.is_ok())
    });
    if let Some(e) = failure {
        return Err(e);
    }
    match outcome {
        Some(Ok(())) => Ok(job.into_inner().unwrap_or_else(|e| e.into_inner())),
        Some(Err(e)) => Err(py_err(e)),
        None => Err(PyRuntimeError::new_err("the sweep's thread panicked")),
    }
}

/// Runs `setup`'s sweep (the whole grid as one [`Job`], as [`sweep::run_setup`] does) as
/// [`follow`] describes.
#[pyfunction]
#[pyo3(signature = (setup, threads=None, progress=None))]
pub(crate) fn run_sweep(
    py: Python<'_>,
    setup: &Bound<'_, PySetup>,
    threads: Option<usize>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<PySweepResult> {
    check_threads(threads)?;
    let job = start(py, &setup.get().inner, Part::Whole)?;
    let job = follow(py, job, threads, progress.as_ref())?;
    let result = job.into_sweep_result().map_err(py_err)?;
    Ok(PySweepResult {
        inner: Arc::new(result),
    })
}

/// Runs shard `index` of `count` of `setup`'s sweep (as `gggv sweep --shard I/N`, the job of
/// [`sweep::run_part`]) as [`follow`] describes, and returns its part result as the core's
/// JSON ([`export::part_to_json`]).
#[pyfunction]
#[pyo3(signature = (setup, index, count, threads=None, progress=None))]
pub(crate) fn run_shard(
    py: Python<'_>,
    setup: &Bound<'_, PySetup>,
    index: usize,
    count: usize,
    threads: Option<usize>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<String> {
    check_threads(threads)?;
    let shard = Shard::new(index, count).map_err(py_err)?;
    let job = start(py, &setup.get().inner, Part::Shard(shard))?;
    let job = follow(py, job, threads, progress.as_ref())?;
    let part = job.into_part_result().map_err(py_err)?;
    Ok(py.detach(|| export::part_to_json(&part)))
}

/// The shard counts `setup`'s grid allows, (least, most): one per run of a cube at most, one
/// per (g̃, μ, v) slice of an adaptive sweep ([`Shard::counts`]).
#[pyfunction]
pub(crate) fn shard_counts(setup: &Bound<'_, PySetup>) -> PyResult<(usize, usize)> {
    let setup = &setup.get().inner;
    let grid = setup.grid.values().map_err(py_err)?;
    let counts = Shard::counts(setup, &grid);
    Ok((*counts.start(), *counts.end()))
}

/// The number of runs each of `count` shards of `setup`'s sweep starts with, shard 1 first
/// ([`Shard::sizes`]: the grid points the core deals to it, for an adaptive sweep the coarse
/// runs of its slices); refuses a count the grid does not allow, as `--shard` does.
#[pyfunction]
pub(crate) fn shard_sizes(setup: &Bound<'_, PySetup>, count: usize) -> PyResult<Vec<usize>> {
    let setup = &setup.get().inner;
    let grid = setup.grid.values().map_err(py_err)?;
    Shard::sizes(setup, &grid, count).map_err(py_err)
}

/// Joins the part results (the core's JSON of each shard) into the whole sweep's result
/// ([`sweep::merge`]: the unsharded result exactly; refuses missing, doubled or foreign
/// parts).
#[pyfunction]
pub(crate) fn merge_shards(parts: Vec<String>) -> PyResult<PySweepResult> {
    let parts = parts
        .iter()
        .enumerate()
        .map(|(i, text)| export::part_from_json(text, &format!("shard part {}", i + 1)))
        .collect::<gggv::Result<Vec<_>>>()
        .map_err(py_err)?;
    let result = sweep::merge(parts).map_err(py_err)?;
    Ok(PySweepResult {
        inner: Arc::new(result),
    })
}

/// One run of `setup` at (gz, mu, v, ax) with its time series: (the run's record as the
/// core's JSON, the series as columns, the held-steering tests' series).
#[pyfunction]
pub(crate) fn run_single<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PySetup>,
    gz: f64,
    mu: f64,
    v: f64,
    ax: f64,
) -> PyResult<(String, Bound<'py, PyDict>, Vec<Bound<'py, PyDict>>)> {
    let setup = setup.get().inner.clone();
    let target = Target {
        gz_mps2: gz,
        mu,
        v_mps: v,
        ax_mps2: ax,
    };
    let (result, ts) = py
        .detach(|| sweep::run_single(&setup, &target))
        .map_err(py_err)?;
    let record = serde_json::to_string(&result).expect("a run serialises");
    let holds = ts
        .holds
        .iter()
        .map(|h| series_dict(py, h))
        .collect::<PyResult<_>>()?;
    Ok((record, series_dict(py, &ts)?, holds))
}
