//! Which runs a part of a sweep holds: the whole grid, a [`Shard`] dealt by expected cost,
//! or a set of (g̃, μ, v) slices.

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
    pub(super) fn of(setup: &Setup, grid: &GridValues, part: &Part) -> Result<Self> {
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
}
