//! The result cube as files: `gggv.csv` (one row per run) and `gggv.json` (everything).

use serde::{Deserialize, Serialize};

use super::columns::{RunColumn, RunSpec};
use crate::error::{Error, Result};
use crate::sweep::{PartResult, SweepResult};

/// Format tag and version of `gggv.json`.
pub const JSON_FORMAT: &str = "gggv-result";
/// Version of the `gggv.json` layout.
pub const JSON_VERSION: u32 = 1;

/// Format tag of a shard's partial result ([`part_to_json`]).
pub const PART_FORMAT: &str = "gggv-part";

/// The file name of shard `I/N`'s partial result in its `--out` folder: the N parts of one
/// sweep can share a folder, and `gggv merge` reads every such file of the folders it is given.
pub fn part_file_name(shard: crate::sweep::Shard) -> String {
    format!("gggv-part-{}-of-{}.json", shard.index, shard.count)
}

/// Whether `gggv.csv` of this result has the `mu` column: when the grid's μ is anything but
/// the default single value 1.
pub fn csv_has_mu(result: &SweepResult) -> bool {
    result.setup.grid.mu != crate::setup::Range::single(1.0)
}

/// The columns of `gggv.csv`: the [`RunColumn`]s with a `csv` name, `mu` only `with_mu`.
fn csv_columns(with_mu: bool) -> impl Iterator<Item = (&'static str, RunSpec)> {
    RunColumn::ALL
        .iter()
        .filter(move |&&c| with_mu || c != RunColumn::Mu)
        .filter_map(|c| {
            let spec = c.spec();
            Some((spec.csv?, spec))
        })
}

/// The header of `gggv.csv` (without its line end): the `csv` names of the [`RunColumn`]s,
/// `mu` only `with_mu` ([`csv_has_mu`]).
pub fn csv_header(with_mu: bool) -> String {
    csv_columns(with_mu)
        .map(|(name, _)| name)
        .collect::<Vec<_>>()
        .join(",")
}

/// `gggv.csv`: one row per run in grid order (for an adaptive sweep: slices in grid order,
/// every run of a slice, probes included, sorted by a_x), in the columns of [`csv_header`].
/// Numbers use Rust's shortest round-trip form, so they read back to the same f64; a missing
/// value is an empty field. The `mu` column (after `gz_mps2`) is there only for a grid with
/// μ other than the single 1 ([`csv_has_mu`]).
pub fn to_csv(result: &SweepResult) -> String {
    let with_mu = csv_has_mu(result);
    let specs: Vec<RunSpec> = csv_columns(with_mu).map(|(_, spec)| spec).collect();
    let mut s = String::with_capacity(96 * (result.runs.len() + 1));
    s.push_str(&csv_header(with_mu));
    s.push('\n');
    for r in &result.runs {
        for (i, spec) in specs.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            spec.get.write_text(r, &mut s);
        }
        s.push('\n');
    }
    s
}

/// Summary counts written into `gggv.json`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Number of runs.
    pub runs: usize,
    /// Runs that ended in understeer.
    pub understeer: usize,
    /// Runs that ended in oversteer.
    pub oversteer: usize,
    /// Runs whose target was infeasible.
    pub infeasible: usize,
    /// Runs that failed.
    pub failed: usize,
    /// Model steps in all runs.
    pub steps: u64,
}

impl Summary {
    /// Counts the statuses of a sweep.
    pub fn of(result: &SweepResult) -> Self {
        Self::of_runs(&result.runs)
    }

    /// Counts the statuses of some runs (a shard's, say).
    pub fn of_runs(runs: &[crate::maneuver::RunResult]) -> Self {
        use crate::maneuver::Status;
        let mut s = Summary {
            runs: runs.len(),
            ..Summary::default()
        };
        for r in runs {
            s.steps += r.steps;
            match r.status {
                Status::Understeer => s.understeer += 1,
                Status::Oversteer => s.oversteer += 1,
                Status::Infeasible => s.infeasible += 1,
                Status::Failed => s.failed += 1,
            }
        }
        s
    }

    /// Runs with a limit.
    pub fn feasible(&self) -> usize {
        self.understeer + self.oversteer
    }
}

#[derive(Serialize)]
struct JsonOut<'a> {
    format: &'static str,
    version: u32,
    generator: String,
    #[serde(flatten)]
    result: &'a SweepResult,
    summary: Summary,
}

/// `gggv.json`: the full result plus every setting needed to reproduce it
/// (`gggv sweep --config gggv.json`).
pub fn to_json(result: &SweepResult) -> String {
    let out = JsonOut {
        format: JSON_FORMAT,
        version: JSON_VERSION,
        generator: format!("gggv {}", env!("CARGO_PKG_VERSION")),
        result,
        summary: Summary::of(result),
    };
    serde_json::to_string_pretty(&out).expect("a sweep result serialises")
}

/// Reads back the result of a `gggv.json` (checking its format tag and version);
/// `source_name` (the file, for instance) goes into the error message.
pub fn from_json(text: &str, source_name: &str) -> Result<SweepResult> {
    read_tagged(text, source_name, JSON_FORMAT, "a gggv result")
}

/// Reads a JSON document whose `format` is `format` and `version` is [`JSON_VERSION`]
/// (`what` names the kind of document in the error message).
fn read_tagged<T: serde::de::DeserializeOwned>(
    text: &str,
    source_name: &str,
    format: &str,
    what: &str,
) -> Result<T> {
    let refuse = |message: String| Error::Config {
        source_name: source_name.to_string(),
        message,
    };
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| refuse(format!("invalid JSON: {e}")))?;
    if value.get("format").and_then(|f| f.as_str()) != Some(format) {
        return Err(refuse(format!(
            "not {what} (expected \"format\": \"{format}\")"
        )));
    }
    let version = value.get("version").and_then(|v| v.as_u64()).unwrap_or(0);
    if version != u64::from(JSON_VERSION) {
        return Err(refuse(format!(
            "{format} version {version} is not supported (this gggv reads version {JSON_VERSION})"
        )));
    }
    serde_path_to_error::deserialize(value)
        .map_err(|e| refuse(format!("{}: {}", e.path(), e.inner())))
}

#[derive(Serialize)]
struct PartOut<'a> {
    format: &'static str,
    version: u32,
    #[serde(flatten)]
    part: &'a PartResult,
}

/// A shard's partial result as JSON (read back by [`part_from_json`], joined by
/// [`crate::sweep::merge`]); its numbers read back bit for bit.
pub fn part_to_json(part: &PartResult) -> String {
    serde_json::to_string_pretty(&PartOut {
        format: PART_FORMAT,
        version: JSON_VERSION,
        part,
    })
    .expect("a part result serialises")
}

/// Reads a shard's partial result (checking its format tag and version); `source_name` (the
/// file, for instance) goes into the error message.
pub fn part_from_json(text: &str, source_name: &str) -> Result<PartResult> {
    read_tagged(text, source_name, PART_FORMAT, "a gggv shard result")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::{Range, Setup};

    /// `gggv.json` reads back to the same f64 everywhere (serde_json's float_roundtrip), so an
    /// export made from a saved result equals one made from the live result.
    #[test]
    fn json_reads_back_bit_for_bit() {
        let mut setup = Setup::default();
        setup.grid.v = Range::single(40.0);
        setup.grid.gz = Range::single(9.81);
        setup.grid.ax = Range::new(-30.0, 20.0, 50);
        let result = crate::sweep::run_setup(&setup, &crate::sweep::Hooks::default()).unwrap();
        let back = from_json(&to_json(&result), "gggv.json").unwrap();
        assert_eq!(back, result);
        assert_eq!(to_csv(&back), to_csv(&result));
    }

    /// The headers of `gggv.csv`, pinned: the file is read by other tools.
    #[test]
    fn the_csv_keeps_its_columns() {
        assert_eq!(
            csv_header(false),
            "gz_mps2,v_mps,ax_mps2,ay_max_mps2,ay_body_mps2,beta_rad,kappa_mps2_per_rad,status,\
             steps,simulated_s"
        );
        assert_eq!(
            csv_header(true),
            "gz_mps2,mu,v_mps,ax_mps2,ay_max_mps2,ay_body_mps2,beta_rad,kappa_mps2_per_rad,\
             status,steps,simulated_s"
        );
    }

    #[test]
    fn bad_json_is_the_crates_error_naming_the_source() {
        for (text, why) in [
            ("{", "invalid JSON"),
            ("{\"format\": \"other\"}", "not a gggv result"),
            (
                &format!("{{\"format\": \"{JSON_FORMAT}\", \"version\": 999}}"),
                "version 999 is not supported",
            ),
        ] {
            let e = from_json(text, "old/gggv.json").unwrap_err();
            assert!(matches!(e, Error::Config { .. }), "{e:?}");
            let text = e.to_string();
            assert!(
                text.starts_with("cannot read old/gggv.json: ") && text.contains(why),
                "{text}"
            );
        }
    }
}
