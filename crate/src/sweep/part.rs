//! Which runs a part of a sweep holds: the whole grid, a [`Shard`] dealt by expected cost,
//! or a set of (g̃, μ, v) slices.

use std::ops::RangeInclusive;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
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

    /// How many shards the grid of `setup` can be split into: from 1 to one per run for a
    /// cube, to one per (g̃, μ, v) slice for an adaptive sweep (its refinement needs whole
    /// slices). The limits [`Part::Shard`] is checked against (`gggv sweep --shard I/N`).
    pub fn counts(setup: &Setup, grid: &GridValues) -> RangeInclusive<usize> {
        let most = if is_adaptive(setup) {
            grid.slices()
        } else {
            grid.len()
        };
        1..=most
    }

    /// The number of runs each of `count` shards of the grid of `setup` starts with, shard 1
    /// first, as [`Part::Shard`] deals them: its grid points for a cube, the coarse runs of
    /// its slices for an adaptive sweep (which its refinement adds to). Refuses a count the
    /// grid does not allow ([`Shard::counts`]) in the words of `gggv sweep --shard`. A
    /// scheduler's progress counts by them (the Python package's Dask sweeps).
    pub fn sizes(setup: &Setup, grid: &GridValues, count: usize) -> Result<Vec<usize>> {
        Members::of(setup, grid, &Part::Shard(Shard::new(1, count)?))?;
        let (items, runs_each) = if is_adaptive(setup) {
            (grid.slices(), grid.ax.len())
        } else {
            (grid.len(), 1)
        };
        let mut sizes = vec![0; count];
        for k in 0..items {
            sizes[dealt_to(k, count)] += runs_each;
        }
        Ok(sizes)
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

fn is_adaptive(setup: &Setup) -> bool {
    setup.grid.ax_adaptive_tol_mps2 > 0.0
}

/// What a part runs: grid points of a cube, or whole slices of an adaptive sweep.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Members {
    /// Grid indices, increasing.
    Points(Vec<usize>),
    /// Slice indices, increasing.
    Slices(Vec<usize>),
}

/// The expected cost order of a cube's points: longest first. Small |a_x| at high speed has
/// the largest a_y and so the longest ramp; ties keep grid order.
pub(super) fn by_expected_cost(grid: &GridValues, indices: &mut [usize]) {
    indices.sort_by(|&a, &b| {
        let (ta, tb) = (grid.target(a), grid.target(b));
        ta.ax_mps2
            .abs()
            .total_cmp(&tb.ax_mps2.abs())
            .then(tb.v_mps.total_cmp(&ta.v_mps))
            .then(a.cmp(&b))
    });
}

/// The part (0-based) that the `k`-th item goes to when items are dealt to `count` parts
/// like cards, back and forth (1, 2, …, N, N, …, 2, 1, 1, 2, …).
fn dealt_to(k: usize, count: usize) -> usize {
    let (round, seat) = (k / count, k % count);
    if round % 2 == 0 {
        seat
    } else {
        count - 1 - seat
    }
}

/// Deals `items` (in the order given, most expensive first) to `count` parts ([`dealt_to`]),
/// so every part gets its share of the long and the short ones; returns part `index`
/// (0-based), increasing.
fn deal(items: &[usize], index: usize, count: usize) -> Vec<usize> {
    let mut mine: Vec<usize> = items
        .iter()
        .enumerate()
        .filter(|&(k, _)| dealt_to(k, count) == index)
        .map(|(_, &i)| i)
        .collect();
    mine.sort_unstable();
    mine
}

impl Members {
    pub(super) fn of(setup: &Setup, grid: &GridValues, part: &Part) -> Result<Self> {
        let adaptive = is_adaptive(setup);
        let n_slices = grid.slices();
        let most = *Shard::counts(setup, grid).end();
        match part {
            Part::Whole if adaptive => Ok(Members::Slices((0..n_slices).collect())),
            Part::Whole => Ok(Members::Points((0..grid.len()).collect())),
            &Part::Shard(Shard { index, count }) => {
                Shard::new(index, count)?;
                if adaptive {
                    if count > most {
                        return Err(Error::invalid(
                            "shard",
                            format!("{index}/{count}"),
                            format!(
                                "an adaptive sweep is sharded by whole (g̃, μ, v) slices, and \
                                 this grid has {most}: at most {most} shards"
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
                    if count > most {
                        return Err(Error::invalid(
                            "shard",
                            format!("{index}/{count}"),
                            format!("at most one shard per run: this grid has {most}"),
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
    pub(super) fn points(&self, grid: &GridValues) -> Vec<usize> {
        match self {
            Members::Points(p) => p.clone(),
            Members::Slices(s) => {
                let n_ax = grid.ax.len();
                s.iter().flat_map(|s| s * n_ax..(s + 1) * n_ax).collect()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// The shard counts a grid allows, and the runs each shard of them starts with: its
    /// points as a job lays them out, every grid point in one shard; an adaptive sweep's
    /// shards hold whole slices.
    #[test]
    fn shard_counts_and_sizes_are_the_dealt_parts() {
        let cube = r#"{"grid": {"gz": "9.81", "v": "30:50:3", "ax": "-30:20:5"}}"#;
        let adaptive = r#"{"grid": {"gz": "9.81", "v": "30:50:4", "ax": "-30:20:5",
            "ax_adaptive_tol_mps2": 1.0}}"#;
        for (json, slices) in [(cube, false), (adaptive, true)] {
            let setup = Setup::from_text(json, "test", None, None).unwrap();
            let grid = setup.grid.values().unwrap();
            let most = if slices { 4 } else { grid.len() };
            assert_eq!(Shard::counts(&setup, &grid), 1..=most);
            for count in [1, 3, most] {
                let parts: Vec<Vec<usize>> = (1..=count)
                    .map(|i| {
                        let part = Part::Shard(Shard::new(i, count).unwrap());
                        Members::of(&setup, &grid, &part).unwrap().points(&grid)
                    })
                    .collect();
                let sizes: Vec<usize> = parts.iter().map(Vec::len).collect();
                assert_eq!(Shard::sizes(&setup, &grid, count).unwrap(), sizes);
                let mut all = parts.concat();
                all.sort_unstable();
                assert_eq!(all, (0..grid.len()).collect::<Vec<_>>());
                if slices {
                    assert!(sizes.iter().all(|n| n % grid.ax.len() == 0));
                }
            }
            let e = Shard::sizes(&setup, &grid, most + 1)
                .unwrap_err()
                .to_string();
            assert!(e.contains(&format!("has {most}")), "{e}");
        }
    }
}
