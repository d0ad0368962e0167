//! The sweep as an ask/tell job: the one scheduler of the CLI, the page and the Python
//! package.
//!
//! A [`Job`] hands out [`Task`]s ([`Job::next_batch`]), takes their results back in any order
//! ([`Job::tell`]) and moves on by itself: the cube first, then, for an adaptive setup, one
//! refinement round after another. Who runs the tasks is the caller's affair: [`drive`] runs
//! them on rayon's pool (the CLI, Python, the page's threaded build), the page's
//! single-threaded build runs a few at a time between messages. A job can run a [`Part`] of
//! the grid, a [`Shard`] or a set of (g̃, μ, v) slices; the parts' results ([`PartResult`])
//! [`merge`](super::merge()) into the bytes of the whole sweep, since every run (and every slice's
//! refinement) is independent of the others.
//!
//! The job knows nothing of files: writing results is `export`'s.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use rayon::prelude::*;
use serde::Serialize;

use super::merge::{generator, PartResult};
use super::part::{by_expected_cost, Members, Part, Shard};
use super::{Hooks, Prepared, Refinement, SweepResult};
use crate::error::{Error, Result};
use crate::maneuver::{RunResult, Target, TimeSeries};
use crate::setup::Setup;

/// One run to do: its number in the job, its target, and whether it is an adaptive probe.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Task {
    /// The task's number in its job: the cube's runs first (for [`Part::Whole`] the number is
    /// the grid index), then the probes of each refinement round, in the order they were
    /// asked for.
    pub id: usize,
    /// What to run.
    pub target: Target,
    /// Whether it is an adaptive probe (a target off the cube).
    pub probe: bool,
}

impl Task {
    /// Runs the task on a fresh copy of the prepared model.
    pub fn run_on(
        &self,
        prepared: &Prepared,
        record: Option<&mut TimeSeries>,
        cancel: Option<&AtomicBool>,
    ) -> RunResult {
        let mut result =
            prepared
                .model()
                .run_target(prepared.setup(), &self.target, record, cancel);
        result.adaptive = self.probe;
        result
    }
}

/// How far a job is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Progress {
    /// Tasks whose results are in.
    pub done: usize,
    /// Tasks so far (it grows with every refinement round).
    pub total: usize,
    /// Refinement rounds started.
    pub rounds: usize,
}

/// A sweep, or a part of one, as an ask/tell job (module docs).
#[derive(Clone, Debug)]
pub struct Job {
    prepared: Arc<Prepared>,
    part: Part,
    members: Members,
    tasks: Vec<Task>,
    results: Vec<Option<RunResult>>,
    /// The task ids of the current round.
    round: Range<usize>,
    /// The current round's task ids not yet handed out, last to hand out first.
    pending: Vec<usize>,
    done: usize,
    refinement: Option<Refinement>,
    rounds: usize,
    /// Every run of the part in result order, once the part is complete.
    complete: Option<Vec<RunResult>>,
    cancel: Arc<AtomicBool>,
}

impl Job {
    /// Checks `setup`, prepares its model and lays out the `part` to run.
    pub fn new(setup: &Setup, part: Part) -> Result<Self> {
        Self::prepared(Arc::new(Prepared::new(setup)?), part)
    }

    /// A job over an already prepared sweep.
    pub fn prepared(prepared: Arc<Prepared>, part: Part) -> Result<Self> {
        let members = Members::of(prepared.setup(), prepared.grid(), &part)?;
        let grid = prepared.grid();
        let tasks: Vec<Task> = members
            .points(grid)
            .into_iter()
            .enumerate()
            .map(|(id, index)| Task {
                id,
                target: grid.target(index),
                probe: false,
            })
            .collect();
        // The cube longest first, so the last runs a thread picks up are short ones.
        let points = members.points(grid);
        let mut order = points.clone();
        by_expected_cost(grid, &mut order);
        let pending = order
            .iter()
            .rev()
            .map(|i| points.binary_search(i).expect("a point of the part"))
            .collect();
        let n = tasks.len();
        Ok(Job {
            prepared,
            part,
            members,
            results: vec![None; n],
            tasks,
            round: 0..n,
            pending,
            done: 0,
            refinement: None,
            rounds: 0,
            complete: None,
            cancel: Arc::new(AtomicBool::new(false)),
        })
    }

    /// The prepared sweep (setup, grid, model) the tasks run on.
    pub fn prepared_sweep(&self) -> &Arc<Prepared> {
        &self.prepared
    }

    /// The part of the grid this job runs.
    pub fn part(&self) -> &Part {
        &self.part
    }

    /// Every task so far, by id.
    pub fn tasks(&self) -> &[Task] {
        &self.tasks
    }

    /// The result of task `id`, once told.
    pub fn result(&self, id: usize) -> Option<&RunResult> {
        self.results.get(id).and_then(Option::as_ref)
    }

    /// Up to `max` tasks of the current round not yet handed out, longest expected first.
    /// Empty when every task of the round is out (tell their results to move on), when the
    /// job is complete, and once it is cancelled.
    pub fn next_batch(&mut self, max: usize) -> Vec<Task> {
        if self.is_cancelled() {
            return Vec::new();
        }
        let take = max.min(self.pending.len());
        let rest = self.pending.len() - take;
        self.pending
            .drain(rest..)
            .rev()
            .map(|id| self.tasks[id])
            .collect()
    }

    /// Takes the result of task `id`; once every result of the round is in, starts the next
    /// refinement round or completes the part. A result told twice replaces the first (the
    /// runs are deterministic, so it is the same).
    pub fn tell(&mut self, id: usize, result: RunResult) {
        assert!(
            self.round.contains(&id),
            "task {id} is not in the current round {:?}",
            self.round
        );
        if self.results[id].replace(result).is_none() {
            self.done += 1;
        }
        if self.done == self.round.end {
            self.advance();
        }
    }

    /// Stops handing out tasks; runs given [`Job::cancel_flag`] stop within a few thousand
    /// steps.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether the job was cancelled.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// The job's cancel flag, to hand to the runs and to whoever may cancel.
    pub fn cancel_flag(&self) -> &Arc<AtomicBool> {
        &self.cancel
    }

    /// Whether every run of the part is in (refinement included).
    pub fn is_done(&self) -> bool {
        self.complete.is_some()
    }

    /// How far the job is.
    pub fn progress(&self) -> Progress {
        Progress {
            done: self.done,
            total: self.tasks.len(),
            rounds: self.rounds,
        }
    }

    /// The finished part's runs, in result order: grid order for a cube, slice after slice
    /// and sorted by a_x for an adaptive sweep.
    pub fn runs(&self) -> Result<&[RunResult]> {
        if self.is_cancelled() {
            return Err(Error::Cancelled);
        }
        self.complete.as_deref().ok_or_else(|| {
            Error::invalid(
                "sweep",
                "unfinished",
                "a result needs every run of the sweep (the job is not done)",
            )
        })
    }

    /// The finished part as a [`PartResult`], for [`merge`](super::merge()).
    pub fn part_result(&self) -> Result<PartResult> {
        self.part_result_of(self.runs()?.to_vec())
    }

    fn part_result_of(&self, runs: Vec<RunResult>) -> Result<PartResult> {
        let shard = match self.part {
            Part::Whole => Shard::WHOLE,
            Part::Shard(s) => s,
            Part::Slices(_) => {
                return Err(Error::invalid(
                    "part",
                    "a set of slices",
                    "only the whole grid or a shard (I/N) gives a part result to merge",
                ))
            }
        };
        Ok(PartResult {
            generator: generator(),
            setup: self.prepared.setup().clone(),
            shard,
            runs,
        })
    }

    /// The finished whole sweep.
    pub fn sweep_result(&self) -> Result<SweepResult> {
        self.sweep_result_of(self.runs()?.to_vec())
    }

    fn sweep_result_of(&self, runs: Vec<RunResult>) -> Result<SweepResult> {
        if self.part != Part::Whole {
            return Err(Error::invalid(
                "part",
                format!("{:?}", self.part),
                "the whole sweep's result needs the whole grid: merge the parts' results",
            ));
        }
        Ok(SweepResult {
            setup: self.prepared.setup().clone(),
            grid: self.prepared.grid().clone(),
            runs,
        })
    }

    /// The finished part as a [`PartResult`], without copying its runs.
    pub fn into_part_result(mut self) -> Result<PartResult> {
        let runs = self.take_runs()?;
        Ok(PartResult {
            runs,
            ..self.part_result_of(Vec::new())?
        })
    }

    /// The finished whole sweep, without copying its runs.
    pub fn into_sweep_result(mut self) -> Result<SweepResult> {
        let runs = self.take_runs()?;
        Ok(SweepResult {
            runs,
            ..self.sweep_result_of(Vec::new())?
        })
    }

    /// Moves the finished runs out (checked as [`Job::runs`] checks them).
    fn take_runs(&mut self) -> Result<Vec<RunResult>> {
        self.runs()?;
        Ok(self.complete.take().unwrap_or_default())
    }

    /// Once every result of the round is in: the next refinement round, or complete.
    fn advance(&mut self) {
        let results: Vec<RunResult> = self.results[self.round.clone()]
            .iter()
            .map(|r| r.clone().expect("every result of the round is in"))
            .collect();
        let tol = self.prepared.setup().grid.ax_adaptive_tol_mps2;
        let refinement = match (&mut self.refinement, &self.members) {
            (Some(r), _) => {
                r.accept(results);
                r
            }
            (None, Members::Points(_)) => {
                self.complete = Some(results);
                return;
            }
            (None, Members::Slices(slices)) => {
                let n_ax = self.prepared.grid().ax.len();
                let by_slice = slices
                    .iter()
                    .zip(results.chunks(n_ax))
                    .map(|(&s, runs)| (s, runs.to_vec()))
                    .collect();
                self.refinement
                    .insert(Refinement::new(self.prepared.grid(), tol, by_slice))
            }
        };
        let targets = refinement.round();
        if targets.is_empty() {
            self.complete = self.refinement.take().map(Refinement::into_runs);
            return;
        }
        let start = self.tasks.len();
        self.tasks
            .extend(targets.into_iter().enumerate().map(|(k, target)| Task {
                id: start + k,
                target,
                probe: true,
            }));
        self.results.resize(self.tasks.len(), None);
        self.round = start..self.tasks.len();
        self.pending = self.round.clone().rev().collect();
        self.rounds += 1;
    }
}

/// Runs a job to the end on rayon's current pool: each round's tasks in parallel, one run
/// per rayon task so work stealing balances long and short runs. `hooks.progress` gets
/// (done, total) with a total that grows with every refinement round, `hooks.on_result`
/// each task's id and result (called with the job locked, just before the result is told); `hooks.cancel` (or the job's own flag) stops it, and then it
/// returns [`Error::Cancelled`]. The job sits behind a mutex so that another thread can
/// read its results while it runs (the page's threaded build polls it).
pub fn drive(job: &Mutex<Job>, hooks: &Hooks) -> Result<()> {
    let lock = || job.lock().unwrap_or_else(|e| e.into_inner());
    let (prepared, own_cancel) = {
        let j = lock();
        (j.prepared.clone(), j.cancel.clone())
    };
    let cancel: &AtomicBool = hooks.cancel.unwrap_or(&own_cancel);
    let cancelled = || cancel.load(Ordering::Relaxed);
    loop {
        let (tasks, done) = {
            let mut j = lock();
            if j.is_done() || cancelled() {
                break;
            }
            (j.next_batch(usize::MAX), j.done)
        };
        if tasks.is_empty() {
            // Nothing pending and not done: another caller holds tasks of this round.
            return Err(Error::invalid(
                "job",
                "tasks handed out elsewhere",
                "drive runs a job that no one else is running",
            ));
        }
        let finished = AtomicUsize::new(done);
        tasks.into_par_iter().with_max_len(1).for_each(|task| {
            if cancelled() {
                return;
            }
            let result = task.run_on(&prepared, None, Some(cancel));
            let total = {
                let mut j = lock();
                if let Some(f) = hooks.on_result {
                    f(task.id, &result);
                }
                j.tell(task.id, result);
                j.tasks.len()
            };
            let n = finished.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(f) = hooks.progress {
                f(n, total);
            }
        });
    }
    if cancelled() {
        lock().cancel();
        return Err(Error::Cancelled);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup(json: &str) -> Setup {
        Setup::from_text(json, "test", None, None).unwrap()
    }

    const ADAPTIVE: &str = r#"{"grid": {"gz": "9.81", "mu": "0.6:1:2", "v": "30:50:3",
        "ax": "-30:20:5", "ax_adaptive_tol_mps2": 1.0}}"#;

    /// Tasks run in any order, told in any order, in batches of any size: the same result as
    /// the sweep run on rayon's pool.
    #[test]
    fn any_order_of_asking_and_telling_gives_the_sweep() {
        for json in [r#"{"grid": {"gz": "9.81", "v": "30:50:3"}}"#, ADAPTIVE] {
            let s = setup(json);
            let whole = super::super::run_setup(&s, &Hooks::default()).unwrap();
            for batch in [1, 5, usize::MAX] {
                let mut job = Job::new(&s, Part::Whole).unwrap();
                let prepared = job.prepared_sweep().clone();
                let mut rounds = 0;
                while !job.is_done() {
                    let mut tasks = job.next_batch(batch);
                    assert!(!tasks.is_empty(), "an unfinished job with nothing out asks");
                    tasks.reverse();
                    for t in tasks {
                        job.tell(t.id, t.run_on(&prepared, None, None));
                    }
                    rounds = job.progress().rounds;
                }
                assert_eq!(job.sweep_result().unwrap(), whole, "batch {batch}");
                assert_eq!(job.clone().into_sweep_result().unwrap(), whole);
                assert_eq!(
                    job.clone().into_part_result().unwrap(),
                    job.part_result().unwrap()
                );
                assert_eq!(job.progress().done, job.progress().total);
                assert_eq!(rounds > 0, s.grid.ax_adaptive_tol_mps2 > 0.0);
            }
        }
    }

    /// The cube goes out longest first: small |a_x| at the highest speed.
    #[test]
    fn the_cube_goes_out_longest_first() {
        let mut job = Job::new(&setup(r#"{"grid": {"gz": "9.81"}}"#), Part::Whole).unwrap();
        let first = job.next_batch(1)[0].target;
        assert_eq!((first.ax_mps2, first.v_mps), (0.0, 50.0));
        let all = job.next_batch(usize::MAX);
        let last = all.last().unwrap().target;
        assert_eq!((last.ax_mps2, last.v_mps), (-30.0, 30.0));
    }

    /// A set of slices runs exactly those slices' runs, probes included, as the whole sweep
    /// has them.
    #[test]
    fn a_set_of_slices_runs_those_slices_as_the_sweep_does() {
        let s = setup(ADAPTIVE);
        let whole = super::super::run_setup(&s, &Hooks::default()).unwrap();
        let ranges = whole.slice_ranges().unwrap();
        let job = super::super::run_job(
            Job::new(&s, Part::Slices(vec![4, 1])).unwrap(),
            &Hooks::default(),
        )
        .unwrap();
        let expected = [
            &whole.runs[ranges[1].clone()],
            &whole.runs[ranges[4].clone()],
        ]
        .concat();
        assert_eq!(job.runs().unwrap(), &expected[..]);
        for bad in [vec![], vec![1, 1], vec![6]] {
            assert!(Job::new(&s, Part::Slices(bad)).is_err());
        }
    }

    /// A job driven on a pool of its own is followed from another thread through its mutex
    /// and stopped by its own cancel flag, as the Python extension does it.
    #[test]
    fn a_job_in_a_pool_is_followed_and_cancelled_from_another_thread() {
        let hooks = Hooks {
            threads: Some(2),
            ..Hooks::default()
        };
        let s = setup(ADAPTIVE);
        let job = Mutex::new(Job::new(&s, Part::Whole).unwrap());
        super::super::drive_in_pool(&job, &hooks).unwrap();
        let job = job.into_inner().unwrap();
        assert_eq!(job.progress().done, job.progress().total);
        let whole = super::super::run_setup(&s, &Hooks::default()).unwrap();
        assert_eq!(job.into_sweep_result().unwrap(), whole);

        let long = setup(r#"{"grid": {"gz": "9.81", "v": "30:50:10", "ax": "-30:20:300"}}"#);
        let job = Mutex::new(Job::new(&long, Part::Whole).unwrap());
        let cancel = job.lock().unwrap().cancel_flag().clone();
        std::thread::scope(|scope| {
            let worker = scope.spawn(|| super::super::drive_in_pool(&job, &hooks));
            while job.lock().unwrap().progress().done == 0 {
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            cancel.store(true, Ordering::Relaxed);
            assert_eq!(worker.join().unwrap(), Err(Error::Cancelled));
        });
        let job = job.into_inner().unwrap();
        assert!(job.is_cancelled());
        assert!(job.progress().done < job.progress().total);
    }

    /// A cancelled job hands out nothing more and has no result.
    #[test]
    fn a_cancelled_job_stops() {
        let mut job = Job::new(&setup("{}"), Part::Whole).unwrap();
        let t = job.next_batch(1)[0];
        job.cancel();
        assert!(job.next_batch(10).is_empty());
        let prepared = job.prepared_sweep().clone();
        job.tell(t.id, t.run_on(&prepared, None, Some(job.cancel_flag())));
        assert_eq!(job.runs().unwrap_err(), Error::Cancelled);
        let cancel = AtomicBool::new(true);
        let hooks = Hooks {
            cancel: Some(&cancel),
            ..Hooks::default()
        };
        assert_eq!(
            super::super::run_setup(&setup("{}"), &hooks).unwrap_err(),
            Error::Cancelled
        );
    }
}
