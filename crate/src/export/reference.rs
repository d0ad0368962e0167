//! The layout of the paper's reference implementation, for comparison with it.
//!
//! In [`DIR`]:
//!
//! - `gg_array.npy`: `<f8`, C order, shape (N_g, N_V, N_ax, 5), indexed `[g̃, V, a_x, field]`
//!   with the [`FIELDS`]: a_y,max [m/s²] (a_y·cosβ, [`RunResult::ay_vf_mps2`], which is what the
//!   reference reports), the commanded a_x [m/s²], the a_x-infeasible flag (1/0), the
//!   open-loop-unstable flag (1 for an oversteer limit, 0 otherwise) and the lateral gain κ
//!   [m/s² per rad];
//! - `v_list.npy`, `g_list.npy`: the grid's speeds [m/s] and g̃ [m/s²];
//! - `gggv_results.csv`: the same content flat, header [`CSV_HEADER`], one row per run in grid
//!   order (g̃ slowest, a_x fastest, the order of `gg_array` flattened). Flags are written as
//!   `1`/`0`, numbers in their shortest round-trip form.
//!
//! What each kind of run holds:
//!
//! | run | a_y,max | infeasible | unstable | κ |
//! |---|---|---|---|---|
//! | understeer | a_y cosβ | 0 | 0 | κ |
//! | oversteer | a_y cosβ | 0 | 1 | κ |
//! | infeasible | 0 (as the reference) | 1 | 0 | 0 (never measured), or κ if it was |
//! | failed | NaN | 0 | 0 | κ if it was measured, else NaN |
//!
//! A failed run (settled, but no verdict: κ not measurable, values not finite, or the ramp
//! had not ended at the time limit) has neither a limit nor a proven-infeasible a_x, so it
//! is flagged by **NaN** in a_y,max (`NaN` in the CSV, read as nan by numpy and pandas): it
//! cannot be mistaken for the infeasible runs' 0 or for a valid limit, and any maximum over
//! a_y that includes it is NaN rather than silently wrong. A reference-style mask on
//! `ax_unfeasible == 0` keeps failed runs, so filter them with `isnan` as well.

use std::fmt::Write as _;

use super::npy::f64_array;
use super::slices::{self, num};
use crate::error::Result;
use crate::maneuver::{RunResult, Status};
use crate::sweep::SweepResult;

/// The folder, relative to the export folder.
pub const DIR: &str = "reference";
/// The files of [`DIR`], in the order they are written.
pub const FILES: [&str; 4] = [
    "gg_array.npy",
    "v_list.npy",
    "g_list.npy",
    "gggv_results.csv",
];
/// The fields of the last axis of `gg_array.npy`, by the CSV's column names.
pub const FIELDS: [&str; 5] = [
    "ay_max_mps2",
    "ax_mps2",
    "ax_unfeasible",
    "ol_unstable",
    "ay_gradient",
];
/// The header of `gggv_results.csv`.
pub const CSV_HEADER: &str =
    "gt_mps2,v_mps,ax_mps2,ay_max_mps2,ax_unfeasible,ol_unstable,ay_gradient";

/// The five fields of one run, in [`FIELDS`] order (see the table in the module docs).
pub fn fields(run: &RunResult) -> [f64; 5] {
    let ax = run.target.ax_mps2;
    let kappa = run.kappa_mps2_per_rad;
    match run.status {
        Status::Understeer | Status::Oversteer => [
            run.ay_vf_mps2.unwrap_or(f64::NAN),
            ax,
            0.0,
            if run.status == Status::Oversteer {
                1.0
            } else {
                0.0
            },
            kappa.unwrap_or(f64::NAN),
        ],
        Status::Infeasible => [0.0, ax, 1.0, 0.0, kappa.unwrap_or(0.0)],
        Status::Failed => [f64::NAN, ax, 0.0, 0.0, kappa.unwrap_or(f64::NAN)],
    }
}

/// `gg_array` flattened in C order (shape (N_g, N_V, N_ax, 5)).
pub fn gg_array(result: &SweepResult) -> Result<Vec<f64>> {
    slices::check_cube(result, "reference")?;
    Ok(result.runs.iter().flat_map(fields).collect())
}

/// `gggv_results.csv`.
pub fn results_csv(result: &SweepResult) -> Result<String> {
    slices::check_cube(result, "reference")?;
    let mut s = String::with_capacity(64 * (result.runs.len() + 1));
    s.push_str(CSV_HEADER);
    s.push('\n');
    for r in &result.runs {
        let f = fields(r);
        let t = &r.target;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            num(t.gz_mps2),
            num(t.v_mps),
            num(f[1]),
            num(f[0]),
            num(f[2]),
            num(f[3]),
            num(f[4])
        );
    }
    Ok(s)
}

/// The four files: (path relative to the export folder, bytes), in [`FILES`] order.
pub(crate) fn files(result: &SweepResult) -> Result<Vec<(String, Vec<u8>)>> {
    let g = &result.grid;
    let shape = [g.gz.len(), g.v.len(), g.ax.len(), FIELDS.len()];
    let path = |f: &str| format!("{DIR}/{f}");
    Ok(vec![
        (
            path(FILES[0]),
            f64_array(FILES[0], &shape, &gg_array(result)?)?,
        ),
        (path(FILES[1]), f64_array(FILES[1], &[g.v.len()], &g.v)?),
        (path(FILES[2]), f64_array(FILES[2], &[g.gz.len()], &g.gz)?),
        (path(FILES[3]), results_csv(result)?.into_bytes()),
    ])
}
