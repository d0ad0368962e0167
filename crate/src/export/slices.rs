//! What every export needs from a sweep: its (g̃, v) slices and their feasible points.

use crate::error::{Error, Result};
use crate::maneuver::{RunResult, G_MPS2};
use crate::num::max0;
use crate::sweep::SweepResult;

/// Which lateral acceleration an export reads from a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Frame {
    /// a_y orthogonal to the velocity vector: [`RunResult::ay_corr_mps2`]
    /// = a_y cosβ − a_x sinβ [m/s²] (the paper's side-slip-corrected result).
    Velocity,
    /// a_y along the body's y axis: [`RunResult::ay_body_mps2`] [m/s²].
    Vehicle,
}

impl Frame {
    /// The run's a_y in this frame [m/s²], if the run has one.
    pub fn ay(self, run: &RunResult) -> Option<f64> {
        match self {
            Frame::Velocity => run.ay_corr_mps2,
            Frame::Vehicle => run.ay_body_mps2,
        }
    }
}

/// The runs of a checked result by slice, for the exports that read (g̃, v) slices.
pub(crate) struct Slices<'a> {
    result: &'a SweepResult,
    ranges: Vec<std::ops::Range<usize>>,
}

impl<'a> Slices<'a> {
    /// The runs of the (g̃ index `i_gz`, v index `i_v`) slice (of the one μ), sorted by a_x.
    pub(crate) fn slice(&self, i_gz: usize, i_v: usize) -> &'a [RunResult] {
        let range = self.ranges[i_gz * self.result.grid.v.len() + i_v].clone();
        &self.result.runs[range]
    }
}

/// Checks that the result holds its runs in grid order (every slice sorted by a_x, as a cube
/// or after adaptive refinement) with one friction scale μ, and splits it into slices. The
/// exports describe a car on one road surface; a μ sweep is exported one μ at a time.
pub(crate) fn check(result: &SweepResult) -> Result<Slices<'_>> {
    let ranges = result.slice_ranges()?;
    let mu = &result.grid.mu;
    if mu.len() != 1 {
        let values: Vec<String> = mu.iter().map(|x| x.to_string()).collect();
        return Err(Error::invalid(
            "grid.mu",
            format!("[{}]", values.join(", ")),
            "a planner export holds one friction scale μ; export_files writes one set per \
             μ (mu_<μ>/), or run a single --mu value",
        ));
    }
    Ok(Slices { result, ranges })
}

/// [`check`], and that the result is a cube (no adaptive refinement): what the formats with
/// a fixed a_x axis need.
pub(crate) fn check_cube<'a>(result: &'a SweepResult, format: &str) -> Result<Slices<'a>> {
    let slices = check(result)?;
    if result.is_adaptive() {
        return Err(Error::invalid(
            "grid.ax_adaptive_tol_mps2",
            result.setup.grid.ax_adaptive_tol_mps2,
            format!(
                "the {format} export needs the same a_x values in every slice (an array over \
                 a_x); export a sweep without --ax-adaptive (tumrt, ggv-csv and mlts read \
                 adaptive sweeps)"
            ),
        ));
    }
    Ok(slices)
}

/// The feasible points (a_x, a_y) [m/s²] of a slice, sorted by a_x: runs that found a limit
/// (understeer or oversteer) with a finite a_y in `frame`; a_y is taken as |a_y| (a left turn
/// and a right turn are the same limit). Infeasible and failed runs are left out, so the
/// envelope joins their feasible neighbours.
pub(crate) fn feasible_points(runs: &[RunResult], frame: Frame) -> Vec<(f64, f64)> {
    let mut points: Vec<(f64, f64)> = runs
        .iter()
        .filter(|r| r.status.is_feasible() && r.target.ax_mps2.is_finite())
        .filter_map(|r| {
            frame
                .ay(r)
                .filter(|ay| ay.is_finite())
                .map(|ay| (r.target.ax_mps2, max0(ay.abs())))
        })
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    points
}

/// Index of the g̃ nearest to 9.81 m/s² (a flat road); the lower one on a tie.
pub(crate) fn flat_road_index(gz: &[f64]) -> usize {
    let mut best = 0;
    for (i, g) in gz.iter().enumerate() {
        if (g - G_MPS2).abs() < (gz[best] - G_MPS2).abs() {
            best = i;
        }
    }
    best
}

/// A number as gggv writes it in CSV: Rust's shortest round-trip form (reads back to the same
/// f64; `NaN` for a missing value where a format needs a number).
pub(crate) fn num(x: f64) -> String {
    x.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_road_is_the_nearest_gz() {
        assert_eq!(flat_road_index(&[9.81]), 0);
        assert_eq!(flat_road_index(&[5.0, 9.0, 11.0]), 1);
        assert_eq!(flat_road_index(&[10.0, 12.0]), 0);
        assert_eq!(flat_road_index(&[4.905, 9.81, 14.715]), 1);
    }
}
