//! The sweep as an ask/tell job: the one scheduler of the CLI, the page and the Python
//! package.
//!
//! A [`Job`] hands out [`Task`]s ([`Job::next_batch`]), takes their results back in any order
//! ([`Job::tell`]) and moves on by itself: the cube first, then, for an adaptive setup, one
//! refinement round after another. Who runs the tasks is the caller's affair: [`drive`] runs
//! them on rayon's pool (the CLI, Python, the page's threaded build), the page's
//! single-threaded build runs a few at a time between messages. A job can run a [`Part`] of
//! the grid, a [`Shard`] or a set of (g̃, μ, v) slices; the parts' results ([`PartResult`])
//! [`merge`] into the bytes of the whole sweep, since every run (and every slice's
//! refinement) is independent of the others.
//!
//! The job knows nothing of files: writing results is `export`'s.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Hooks, Prepared, Refinement, SweepResult};
use crate::error::{Error, Result};
use crate::maneuver::{RunResult, Target, TimeSeries};
use crate::setup::{GridValues, Setup};

/// The I-th of N deterministic parts of a grid (1-based, `I/N` on the command line).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Shard {
    /// Which part, 1 ≤ index ≤ count.
    pub index: usize,
    /// Number of parts, ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole grid as one part.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Checks 1 ≤ `index` ≤ `count`.
    pub fn new(index: usize, count: usize) -> Result<Self> {
        if count == 0 || index == 0 || index > count {
            return Err(Error::invalid(
                "shard",
                format!("{index}/{count}"),
                "I/N with 1 ≤ I ≤ N (the I-th of N parts, counted from 1)",
            ));
        }
        Ok(Shard { index, count })
    }
}

impl std::str::FromStr for Shard {
    type Err = Error;

    /// Reads `I/N`.
    fn from_str(text: &str) -> Result<Self> {
        let bad = || {
            Error::invalid(
                "shard",
                format!("{text:?}"),
                "I/N with whole numbers 1 ≤ I ≤ N, e.g. 2/8",
            )
        };
        let (i, n) = text.trim().split_once('/').ok_or_else(bad)?;
        let i = i.trim().parse().map_err(|_| bad())?;
        let n = n.trim().parse().map_err(|_| bad())?;
        Shard::new(i, n)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Which part of the grid a job runs.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// Every run.
    Whole,
    /// A [`Shard`]: of the grid's points for a cube, of its (g̃, μ, v) slices for an
    /// adaptive sweep (whose refinement needs whole slices); balanced by expected cost.
    Shard(Shard),
    /// These (g̃, μ, v) slices (indices in grid order, see [`GridValues::slice_target`]).
    Slices(Vec<usize>),
}

/// What a part runs: grid points of a cube, or whole slices of an adaptive sweep.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Members {
    /// Grid indices, increasing.
    Points(Vec<usize>),
    /// Slice indices, increasing.
    Slices(Vec<usize>),
}

/// The expected cost order of a cube's points: longest first. Small |a_x| at high speed has
/// the largest a_y and so the longest ramp; ties keep grid order.
fn by_expected_cost(grid: &GridValues, indices: &mut [usize]) {
    indices.sort_by(|&a, &b| {
        let (ta, tb) = (grid.target(a), grid.target(b));
        ta.ax_mps2
            .abs()
            .total_cmp(&tb.ax_mps2.abs())
            .then(tb.v_mps.total_cmp(&ta.v_mps))
            .then(a.cmp(&b))
    });
}

/// Deals `items` (in the order given, most expensive first) to `count` parts like cards,
/// back and forth (1, 2, …, N, N, …, 2, 1, 1, 2, …), so every part gets its share of the
/// long and the short ones; returns part `index` (0-based), increasing.
fn deal(items: &[usize], index: usize, count: usize) -> Vec<usize> {
    let mut mine: Vec<usize> = items
        .iter()
        .enumerate()
        .filter(|(k, _)| {
            let (round, seat) = (k / count, k % count);
            let part = if round % 2 == 0 {
                seat
            } else {
                count - 1 - seat
            };
            part == index
        })
        .map(|(_, &i)| i)
        .collect();
    mine.sort_unstable();
    mine
}

impl Members {
    fn of(setup: &Setup, grid: &GridValues, part: &Part) -> Result<Self> {
        let adaptive = setup.grid.ax_adaptive_tol_mps2 > 0.0;
        let n_slices = grid.slices();
        match part {
            Part::Whole if adaptive => Ok(Members::Slices((0..n_slices).collect())),
            Part::Whole => Ok(Members::Points((0..grid.len()).collect())),
            &Part::Shard(Shard { index, count }) => {
                Shard::new(index, count)?;
                if adaptive {
                    if count > n_slices {
                        return Err(Error::invalid(
                            "shard",
                            format!("{index}/{count}"),
                            format!(
                                "an adaptive sweep is sharded by whole (g̃, μ, v) slices, and \
                                 this grid has {n_slices}: at most {n_slices} shards"
                            ),
                        ));
                    }
                    // Faster slices first (longer ramps), then grid order.
                    let mut slices: Vec<usize> = (0..n_slices).collect();
                    slices.sort_by(|&a, &b| {
                        let (ta, tb) = (grid.slice_target(a, 0.0), grid.slice_target(b, 0.0));
                        tb.v_mps.total_cmp(&ta.v_mps).then(a.cmp(&b))
                    });
                    Ok(Members::Slices(deal(&slices, index - 1, count)))
                } else {
                    if count > grid.len() {
                        return Err(Error::invalid(
                            "shard",
                            format!("{index}/{count}"),
                            format!("at most one shard per run: this grid has {}", grid.len()),
                        ));
                    }
                    let mut points: Vec<usize> = (0..grid.len()).collect();
                    by_expected_cost(grid, &mut points);
                    Ok(Members::Points(deal(&points, index - 1, count)))
                }
            }
            Part::Slices(slices) => {
                let mut sorted = slices.clone();
                sorted.sort_unstable();
                sorted.dedup();
                if sorted.is_empty() || sorted.len() != slices.len() {
                    return Err(Error::invalid(
                        "slices",
                        format!("{slices:?}"),
                        "a non-empty list of distinct slice indices",
                    ));
                }
                if let Some(&bad) = sorted.iter().find(|&&s| s >= n_slices) {
                    return Err(Error::invalid(
                        "slices",
                        bad,
                        format!("slice indices of this grid are 0 to {}", n_slices - 1),
                    ));
                }
                if adaptive {
                    Ok(Members::Slices(sorted))
                } else {
                    let n_ax = grid.ax.len();
                    Ok(Members::Points(
                        sorted
                            .iter()
                            .flat_map(|s| s * n_ax..(s + 1) * n_ax)
                            .collect(),
                    ))
                }
            }
        }
    }

    /// The cube's grid indices of this part, increasing.
    fn points(&self, grid: &GridValues) -> Vec<usize> {
        match self {
            Members::Points(p) => p.clone(),
            Members::Slices(s) => {
                let n_ax = grid.ax.len();
                s.iter().flat_map(|s| s * n_ax..(s + 1) * n_ax).collect()
            }
        }
    }
}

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
    pub fn run(
        &self,
        prepared: &Prepared,
        record: Option<&mut TimeSeries>,
        cancel: Option<&AtomicBool>,
    ) -> RunResult {
        let mut result = prepared
            .model()
            .run(prepared.setup(), &self.target, record, cancel);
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

    /// The finished part as a [`PartResult`], for [`merge`].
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
            let result = task.run(&prepared, None, Some(cancel));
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

fn generator() -> String {
    format!("gggv {}", env!("CARGO_PKG_VERSION"))
}

/// The finished runs of one shard of a sweep, as [`merge`] joins them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartResult {
    /// The program that ran it (`gggv 0.1.0`): parts of different versions are not merged.
    pub generator: String,
    /// The whole sweep's setup.
    pub setup: Setup,
    /// Which part.
    pub shard: Shard,
    /// The part's runs in result order (grid order for a cube; for an adaptive sweep slice
    /// after slice, sorted by a_x).
    pub runs: Vec<RunResult>,
}

/// Joins the results of every shard of one sweep into the whole sweep's result: the same
/// runs, in the same order, as the unsharded sweep. Refuses parts of different setups or
/// versions, and missing or doubled shards, naming them.
pub fn merge(parts: Vec<PartResult>) -> Result<SweepResult> {
    let refuse = |message: String| Error::Merge { message };
    let first = parts
        .first()
        .ok_or_else(|| refuse("no parts were given".into()))?;
    let count = first.shard.count;
    for p in &parts {
        if p.generator != first.generator {
            return Err(refuse(format!(
                "shard {} was made by {} and shard {} by {}: merge parts of one version",
                p.shard, p.generator, first.shard, first.generator
            )));
        }
        if p.setup != first.setup {
            return Err(refuse(format!(
                "shard {} has a different setup than shard {} ({}): merge the parts of one sweep",
                p.shard,
                first.shard,
                setup_difference(&first.setup, &p.setup)
            )));
        }
        if p.shard.count != count {
            return Err(refuse(format!(
                "shard {} and shard {} split the grid differently: merge the N parts of one \
                 --shard I/N sweep",
                first.shard, p.shard
            )));
        }
        Shard::new(p.shard.index, p.shard.count)?;
    }
    let mut seen = vec![0usize; count];
    for p in &parts {
        seen[p.shard.index - 1] += 1;
    }
    let doubled: Vec<String> = (0..count)
        .filter(|&i| seen[i] > 1)
        .map(|i| format!("{}/{count}", i + 1))
        .collect();
    if !doubled.is_empty() {
        return Err(refuse(format!(
            "shard {} given more than once",
            doubled.join(", ")
        )));
    }
    let missing: Vec<String> = (0..count)
        .filter(|&i| seen[i] == 0)
        .map(|i| format!("{}/{count}", i + 1))
        .collect();
    if !missing.is_empty() {
        return Err(refuse(format!(
            "shard {} missing ({} of {count} given)",
            missing.join(", "),
            parts.len()
        )));
    }
    let setup = first.setup.clone();
    setup.validate()?;
    let grid = setup.grid.values()?;
    let mut parts = parts;
    parts.sort_by_key(|p| p.shard.index);
    let runs = match Members::of(&setup, &grid, &Part::Whole)? {
        Members::Points(_) => {
            let mut runs: Vec<Option<RunResult>> = vec![None; grid.len()];
            for p in parts {
                let Members::Points(points) = Members::of(&setup, &grid, &Part::Shard(p.shard))?
                else {
                    unreachable!("a cube's shards are points")
                };
                if points.len() != p.runs.len() {
                    return Err(refuse(format!(
                        "shard {} has {} runs where it should have {}",
                        p.shard,
                        p.runs.len(),
                        points.len()
                    )));
                }
                for (i, r) in points.into_iter().zip(p.runs) {
                    if r.target != grid.target(i) {
                        return Err(refuse(format!(
                            "shard {} has a run at {:?} where the grid has {:?}",
                            p.shard,
                            r.target,
                            grid.target(i)
                        )));
                    }
                    runs[i] = Some(r);
                }
            }
            runs.into_iter()
                .map(|r| r.expect("every point is in one shard"))
                .collect()
        }
        Members::Slices(_) => {
            let mut slices: Vec<Option<Vec<RunResult>>> = vec![None; grid.slices()];
            for p in parts {
                let Members::Slices(mine) = Members::of(&setup, &grid, &Part::Shard(p.shard))?
                else {
                    unreachable!("an adaptive sweep's shards are slices")
                };
                let mut runs = p.runs.into_iter().peekable();
                for s in mine {
                    let key = grid.slice_target(s, 0.0);
                    let mut slice = Vec::new();
                    while let Some(r) = runs.next_if(|r| {
                        let t = &r.target;
                        (t.gz_mps2, t.mu, t.v_mps) == (key.gz_mps2, key.mu, key.v_mps)
                    }) {
                        slice.push(r);
                    }
                    slices[s] = Some(slice);
                }
                if let Some(r) = runs.next() {
                    return Err(refuse(format!(
                        "shard {} has a run at {:?} outside its slices, or out of order",
                        p.shard, r.target
                    )));
                }
            }
            slices
                .into_iter()
                .flat_map(|s| s.expect("every slice is in one shard"))
                .collect()
        }
    };
    let result = SweepResult { setup, grid, runs };
    // The same check an export makes: one run per point, or sorted, complete slices.
    result.slice_ranges()?;
    Ok(result)
}

/// The first setting in which two setups differ, by its key ([`crate::setup::differences`]).
fn setup_difference(a: &Setup, b: &Setup) -> String {
    match crate::setup::differences(a, b) {
        Ok(d) => d.first().map_or_else(
            || "a difference below JSON's precision".into(),
            |d| format!("{}: {} vs {}", d.key, d.a, d.b),
        ),
        Err(e) => e.to_string(),
    }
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
            let whole = super::super::run(&s, &Hooks::default()).unwrap();
            for batch in [1, 5, usize::MAX] {
                let mut job = Job::new(&s, Part::Whole).unwrap();
                let prepared = job.prepared_sweep().clone();
                let mut rounds = 0;
                while !job.is_done() {
                    let mut tasks = job.next_batch(batch);
                    assert!(!tasks.is_empty(), "an unfinished job with nothing out asks");
                    tasks.reverse();
                    for t in tasks {
                        job.tell(t.id, t.run(&prepared, None, None));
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
        let whole = super::super::run(&s, &Hooks::default()).unwrap();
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

    /// A cancelled job hands out nothing more and has no result.
    #[test]
    fn a_cancelled_job_stops() {
        let mut job = Job::new(&setup("{}"), Part::Whole).unwrap();
        let t = job.next_batch(1)[0];
        job.cancel();
        assert!(job.next_batch(10).is_empty());
        let prepared = job.prepared_sweep().clone();
        job.tell(t.id, t.run(&prepared, None, Some(job.cancel_flag())));
        assert_eq!(job.runs().unwrap_err(), Error::Cancelled);
        let cancel = AtomicBool::new(true);
        let hooks = Hooks {
            cancel: Some(&cancel),
            ..Hooks::default()
        };
        assert_eq!(
            super::super::run(&setup("{}"), &hooks).unwrap_err(),
            Error::Cancelled
        );
    }

    #[test]
    fn shards_parse_and_refuse() {
        assert_eq!("2/8".parse::<Shard>().unwrap(), Shard::new(2, 8).unwrap());
        assert_eq!(" 1 / 1 ".parse::<Shard>().unwrap(), Shard::WHOLE);
        for bad in ["0/2", "3/2", "1/0", "a/2", "2", "-1/2", ""] {
            let e = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(e.starts_with("invalid shard") && e.contains("I/N"), "{e}");
        }
        assert_eq!(Shard::new(3, 7).unwrap().to_string(), "3/7");
    }

    /// Dealing back and forth gives every part the same number of items, ±1, and each item
    /// to one part.
    #[test]
    fn dealing_covers_every_item_once() {
        let items: Vec<usize> = (0..23).collect();
        let mut all: Vec<usize> = (0..5).flat_map(|p| deal(&items, p, 5)).collect();
        all.sort_unstable();
        assert_eq!(all, items);
        assert!((0..5).all(|p| (4..=5).contains(&deal(&items, p, 5).len())));
        assert_eq!(deal(&[9, 8, 7, 6], 0, 2), vec![6, 9]);
    }
}
