//! The result cube as files.
//!
//! - gggv's own files: [`to_csv`] (`gggv.csv`, one row per run) and [`to_json`] (`gggv.json`,
//!   everything needed to reproduce the sweep); of one run, [`timeseries_csv`] and
//!   [`holds_csv`] (`gggv run`'s time series).
//! - The [`columns`] of a run and of a time-series sample, one table each, which those CSV
//!   files, the web page's records and the Python package's arrays read.
//! - The formats downstream planners and lap-time tools read (`shared/formats/exports.md`),
//!   chosen by [`Format`] and written by [`write_exports`] (to a folder) or [`export_files`]
//!   (in memory, for the web page, which has no file system):
//!   - [`tumrt`]: the polar NPY set of the TUM 3-D racing-line planners, in the velocity and
//!     the vehicle frame, with the "diamond" fit;
//!   - [`ggv`]: TUMFTM's 2-D `ggv.csv` and `ax_max_machines.csv`;
//!   - [`mlts`]: the point-mass CSV of `mlts-point-mass`;
//!   - [`reference`](mod@reference): the layout of the paper's reference implementation.
//!
//! Every writer builds its bytes in memory first, so a refused grid writes nothing, and the
//! same sweep always gives the same bytes. tumrt, ggv-csv and mlts read each (g̃, v) slice's
//! feasible points, so they take an adaptive sweep (`--ax-adaptive`) as well as a cube; the
//! reference layout needs the cube. All four describe one road surface and refuse a sweep
//! over several friction scales μ.

pub mod columns;
mod gggv;
pub mod ggv;
pub mod mlts;
mod npy;
pub mod reference;
mod slices;
mod timeseries;
pub mod tumrt;

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

pub use columns::{Get, RunColumn, SampleColumn};
pub use gggv::{
    csv_has_mu, csv_header, from_json, part_file_name, part_from_json, part_to_json, to_csv,
    to_json, Summary, JSON_FORMAT, JSON_VERSION, PART_FORMAT,
};
pub use slices::Frame;
pub use timeseries::{holds_csv, timeseries_csv};

use crate::error::{Error, Result};
use crate::sweep::SweepResult;

/// One export format of [`write_exports`], by its name in [`Format::NAMES`] (strum's table:
/// kebab-case of the variant, which [`FromStr`], [`Format::name`] and the CLI read).
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    strum::IntoStaticStr,
    strum::VariantNames,
    strum::VariantArray,
)]
#[strum(serialize_all = "kebab-case")]
pub enum Format {
    /// `tumrt`: `tumrt/velocity_frame/*.npy` and `tumrt/vehicle_frame/*.npy` ([`tumrt`]).
    Tumrt,
    /// `ggv-csv`: `ggv.csv` and `ax_max_machines.csv` ([`ggv`]).
    GgvCsv,
    /// `mlts`: `mlts.csv` ([`mlts`]).
    Mlts,
    /// `reference`: `reference/gg_array.npy`, `v_list.npy`, `g_list.npy` and
    /// `gggv_results.csv` ([`reference`](mod@reference)).
    Reference,
}

impl Format {
    /// Every format, in the order of [`Format::NAMES`].
    pub const ALL: &'static [Format] = <Self as strum::VariantArray>::VARIANTS;

    /// The accepted names, one per format.
    pub const NAMES: &'static [&'static str] = <Self as strum::VariantNames>::VARIANTS;

    /// The format's name (what [`FromStr`] accepts).
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The files the format writes, as paths relative to the export folder (`/`-separated).
    pub fn files(self) -> Vec<String> {
        match self {
            Format::Tumrt => [tumrt::VELOCITY_DIR, tumrt::VEHICLE_DIR]
                .iter()
                .flat_map(|dir| tumrt::FILES.iter().map(move |f| format!("{dir}/{f}")))
                .collect(),
            Format::GgvCsv => vec![ggv::GGV_FILE.into(), ggv::MACHINES_FILE.into()],
            Format::Mlts => vec![mlts::FILE.into()],
            Format::Reference => reference::FILES
                .iter()
                .map(|f| format!("{}/{f}", reference::DIR))
                .collect(),
        }
    }

    /// Builds the format's files in memory: (relative path, bytes), in [`Format::files`] order.
    pub fn build(self, result: &SweepResult) -> Result<Vec<(String, Vec<u8>)>> {
        match self {
            Format::Tumrt => tumrt::files(result),
            Format::GgvCsv => ggv::files(result),
            Format::Mlts => mlts::files(result),
            Format::Reference => reference::files(result),
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Format {
    type Err = Error;

    /// Parses one name of [`Format::NAMES`] (exact, lower case).
    fn from_str(s: &str) -> Result<Self> {
        Format::ALL
            .iter()
            .copied()
            .find(|f| f.name() == s)
            .ok_or_else(|| {
                Error::invalid(
                    "export format",
                    s,
                    format!("allowed: {}", Format::NAMES.join(", ")),
                )
            })
    }
}

/// Every file of `formats` in memory, as (path relative to the export folder with `/`
/// separators, bytes). A format named twice is built once; the files come in the order the
/// formats are named. Nothing is returned if any format refuses the result.
///
/// The planners' formats describe one road surface: a sweep of several friction scales μ
/// gets one set per μ, below `mu_<μ>/` (`mu_0.6/ggv.csv`, …), each the bytes a sweep of
/// that μ alone exports.
pub fn export_files(result: &SweepResult, formats: &[Format]) -> Result<Vec<(String, Vec<u8>)>> {
    if result.grid.mu.len() > 1 {
        let mut out = Vec::new();
        for &mu in &result.grid.mu {
            for (path, bytes) in export_files(&result.at_mu(mu)?, formats)? {
                out.push((format!("mu_{mu}/{path}"), bytes));
            }
        }
        return Ok(out);
    }
    let mut seen = Vec::with_capacity(formats.len());
    let mut out = Vec::new();
    for &format in formats {
        if seen.contains(&format) {
            continue;
        }
        seen.push(format);
        out.extend(format.build(result)?);
    }
    Ok(out)
}

/// Writes every file of `formats` below `dir` (created if missing) and returns the paths
/// written, in the order of [`export_files`]. The layout:
///
/// ```text
/// DIR/tumrt/velocity_frame/{v_list,g_list,alpha_list,rho,gg_exponent,ax_min,ax_max,ay_max}.npy
/// DIR/tumrt/vehicle_frame/  (the same files)
/// DIR/ggv.csv
/// DIR/ax_max_machines.csv
/// DIR/mlts.csv
/// DIR/reference/{gg_array,v_list,g_list}.npy
/// DIR/reference/gggv_results.csv
/// ```
///
/// and for a sweep of several μ the same below `DIR/mu_<μ>/` for each μ.
///
/// All files are built before the first is written, so a refused grid leaves `dir` as it was.
pub fn write_exports(result: &SweepResult, formats: &[Format], dir: &Path) -> Result<Vec<PathBuf>> {
    let files = export_files(result, formats)?;
    let mut written = Vec::with_capacity(files.len());
    for (rel, bytes) in files {
        let path = rel
            .split('/')
            .fold(dir.to_path_buf(), |p, part| p.join(part));
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| Error::write(parent, e))?;
        }
        std::fs::write(&path, bytes).map_err(|e| Error::write(&path, e))?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_names_round_trip_and_unknown_names_list_the_allowed_ones() {
        for (f, name) in Format::ALL.iter().zip(Format::NAMES) {
            assert_eq!(f.name(), *name);
            assert_eq!(name.parse::<Format>().unwrap(), *f);
            assert_eq!(f.to_string(), *name);
        }
        let e = "npz".parse::<Format>().unwrap_err().to_string();
        assert_eq!(
            e,
            "invalid export format = npz: allowed: tumrt, ggv-csv, mlts, reference"
        );
        assert!("TUMRT".parse::<Format>().is_err());
    }

    #[test]
    fn the_file_lists_match_the_documented_layout() {
        assert_eq!(Format::Tumrt.files().len(), 16);
        assert_eq!(Format::Tumrt.files()[0], "tumrt/velocity_frame/v_list.npy");
        assert_eq!(Format::Tumrt.files()[15], "tumrt/vehicle_frame/ay_max.npy");
        assert_eq!(Format::GgvCsv.files(), ["ggv.csv", "ax_max_machines.csv"]);
        assert_eq!(Format::Mlts.files(), ["mlts.csv"]);
        assert_eq!(
            Format::Reference.files(),
            [
                "reference/gg_array.npy",
                "reference/v_list.npy",
                "reference/g_list.npy",
                "reference/gggv_results.csv"
            ]
        );
    }
}
