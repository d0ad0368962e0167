//! Joining the parts of one sweep, run anywhere, into the whole sweep's result.

use serde::{Deserialize, Serialize};

use super::part::{Members, Part, Shard};
use super::SweepResult;
use crate::error::{Error, Result};
use crate::maneuver::RunResult;
use crate::setup::{GridValues, Setup};

/// The program that runs a part: parts of different versions are not merged.
pub(super) fn generator() -> String {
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
    check_parts(&parts)?;
    let setup = parts[0].setup.clone();
    setup.validate()?;
    let grid = setup.grid.values()?;
    let mut parts = parts;
    parts.sort_by_key(|p| p.shard.index);
    let runs = match Members::of(&setup, &grid, &Part::Whole)? {
        Members::Points(_) => cube_runs(&setup, &grid, parts)?,
        Members::Slices(_) => slice_runs(&setup, &grid, parts)?,
    };
    let result = SweepResult { setup, grid, runs };
    // The same check an export makes: one run per point, or sorted, complete slices.
    result.slice_ranges()?;
    Ok(result)
}

fn refuse(message: String) -> Error {
    Error::Merge { message }
}

/// The parts are of one version and one setup, split the same way, each shard once.
fn check_parts(parts: &[PartResult]) -> Result<()> {
    let first = parts
        .first()
        .ok_or_else(|| refuse("no parts were given".into()))?;
    let count = first.shard.count;
    for p in parts {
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
    for p in parts {
        seen[p.shard.index - 1] += 1;
    }
    let shards = |keep: fn(usize) -> bool| -> Vec<String> {
        (0..count)
            .filter(|&i| keep(seen[i]))
            .map(|i| format!("{}/{count}", i + 1))
            .collect()
    };
    let doubled = shards(|n| n > 1);
    if !doubled.is_empty() {
        return Err(refuse(format!(
            "shard {} given more than once",
            doubled.join(", ")
        )));
    }
    let missing = shards(|n| n == 0);
    if !missing.is_empty() {
        return Err(refuse(format!(
            "shard {} missing ({} of {count} given)",
            missing.join(", "),
            parts.len()
        )));
    }
    Ok(())
}

/// A cube's runs in grid order from its shards (sorted by index), each run checked against
/// its grid point.
fn cube_runs(setup: &Setup, grid: &GridValues, parts: Vec<PartResult>) -> Result<Vec<RunResult>> {
    let mut runs: Vec<Option<RunResult>> = vec![None; grid.len()];
    for p in parts {
        let Members::Points(points) = Members::of(setup, grid, &Part::Shard(p.shard))? else {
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
    Ok(runs
        .into_iter()
        .map(|r| r.expect("every point is in one shard"))
        .collect())
}

/// An adaptive sweep's runs, slice after slice in grid order, from its shards (sorted by
/// index); a run outside its shard's slices is refused.
fn slice_runs(setup: &Setup, grid: &GridValues, parts: Vec<PartResult>) -> Result<Vec<RunResult>> {
    let mut slices: Vec<Option<Vec<RunResult>>> = vec![None; grid.slices()];
    for p in parts {
        let Members::Slices(mine) = Members::of(setup, grid, &Part::Shard(p.shard))? else {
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
    Ok(slices
        .into_iter()
        .flat_map(|s| s.expect("every slice is in one shard"))
        .collect())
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
