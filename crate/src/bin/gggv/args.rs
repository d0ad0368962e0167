//! The command line: the subcommands, their flags with their help texts, and the value
//! parsers (each error names what is allowed).

use std::ffi::OsStr;
use std::path::PathBuf;

use clap::builder::{EnumValueParser, PossibleValue, TypedValueParser};
use clap::{Args, Parser, Subcommand, ValueEnum};
use gggv::export;
use gggv::maneuver::Procedure;
use gggv::model::FrictionAxles;
use gggv::registry;
use gggv::setup::{Options, Range};
use gggv::sweep;
use gggv::Error;

/// g-g-g-v diagrams by quasi-steady-state black-box simulation.
///
/// For each (g̃, v, a_x) a vehicle model is held at speed v by a PID while virtual external
/// forces emulate a_x and g̃; a steering ramp then finds the largest open-loop-stable a_y.
#[derive(Parser)]
#[command(name = "gggv", version, about, long_about)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Run a whole grid and write DIR/gggv.csv and DIR/gggv.json.
    Sweep(SweepArgs),
    /// Run one (g̃, v, a_x) and write its time series to DIR/timeseries.csv.
    Run(RunArgs),
    /// Measure µs per model step and the CPU time of the default validation sweep.
    Bench(BenchArgs),
    /// Write planner formats from the gggv.json of an earlier sweep.
    Export(ExportArgs),
    /// Check every feasible run of a saved sweep (DIR or DIR/gggv.json) by held-steering
    /// tests from straight running, independent of the stability search; writes
    /// DIR/verify.csv and exits with 1 on any disagreement.
    Verify(crate::verify::VerifyArgs),
    /// Join the parts of a sharded sweep (`gggv sweep --shard I/N`) into DIR/gggv.csv and
    /// DIR/gggv.json: the same bytes as the unsharded sweep.
    Merge(MergeArgs),
}

/// Options shared by `sweep` and `run`.
#[derive(Args)]
pub(crate) struct Common {
    /// Vehicle model: one of the registry's (see `model_help`), or the path of an OCD
    /// DOUBLE_TRACK parameter file (.json). Optional with --config.
    #[arg(long, value_name = "NAME", help = model_help())]
    pub(crate) model: Option<String>,
    /// Integration step [s]; the default per model is the registry's (see `dt_help`).
    #[arg(
        long,
        value_name = "SECONDS",
        allow_hyphen_values = true,
        value_parser = finite,
        help = dt_help()
    )]
    pub(crate) dt: Option<f64>,
    /// Settings file: TOML with the keys of gggv.json's "setup", or the gggv.json of an
    /// earlier run (from the CLI or the web page) to reproduce it. Flags override it.
    #[arg(long, value_name = "FILE")]
    pub(crate) config: Option<PathBuf>,
    /// Manoeuvre constants: gggv (default; tighter settle test, ramp from the step-test
    /// angle) or reference (the paper's reference implementation's constants).
    #[arg(long, value_name = "NAME")]
    pub(crate) procedure: Option<ProcedureArg>,
    /// Override one setting by its key in gggv.json's "setup", e.g.
    /// --set validation.mass_kg=900 or --set maneuver.ramp.target_ay_rate_mps3=0.5, or one OCD
    /// parameter by its upstream key, e.g.
    /// --set vehicle_dynamics_double_track.mass_vehicle_kg=850 (tire keys take * for all four
    /// wheels; tables take [a, b, ...]). Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub(crate) sets: Vec<String>,
    /// Share of drive torque on the rear axle (OCD cDiff; 1 = rear-wheel drive) [0..1].
    #[arg(long, value_name = "SHARE", allow_hyphen_values = true, value_parser = finite)]
    pub(crate) cdiff: Option<f64>,
    /// Share of brake torque on the front axle (brake balance) [0..1].
    #[arg(long, value_name = "SHARE", allow_hyphen_values = true, value_parser = finite)]
    pub(crate) brake_balance: Option<f64>,
    /// The tires the friction scale μ (--mu) applies to on a double-track model: both
    /// axles (default), front or rear (the other axle keeps its grip).
    #[arg(long, value_name = "AXLES")]
    pub(crate) mu_axles: Option<AxlesArg>,
    /// After each limit from the stability search, also look for a stable branch detached
    /// from the one that grows from straight running: hold 2, 5 and 10 times the largest
    /// steady δ, raised in 4 s, and record a steady state more than 1 % above the limit
    /// (gggv.json's limit.detached; three more 64 s holds per searched run). The same as
    /// --set maneuver.search.detached_scan=true.
    #[arg(long)]
    pub(crate) detached: bool,
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR")]
    pub(crate) out: PathBuf,
}

#[derive(Args)]
pub(crate) struct SweepArgs {
    #[command(flatten)]
    pub(crate) common: Common,
    /// Speeds v [m/s] as min:max:count, or one value. Default 30:50:3.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = range)]
    pub(crate) v: Option<Range>,
    /// Total vertical acceleration g̃ [m/s²] (9.81 = flat road) as min:max:count, or one
    /// value. Default 10:12:2.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = range)]
    pub(crate) gz: Option<Range>,
    /// Longitudinal accelerations a_x [m/s²] as min:max:count, or one value; 0 is inserted
    /// before the first positive value unless --no-insert-zero. Default -30:20:50.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = range)]
    pub(crate) ax: Option<Range>,
    /// Friction scales μ [–] (> 0; 1 = the model as parametrised) as min:max:count, or one
    /// value: the validation model's a_max, the double-track model's λ on all four wheels
    /// (or one axle, --mu-axles). Default 1. With it, gggv.csv gets a mu column after gz_mps2.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = mu_range)]
    pub(crate) mu: Option<Range>,
    /// Do not insert a_x = 0 into the a_x values.
    #[arg(long)]
    pub(crate) no_insert_zero: bool,
    /// Refine a_x adaptively to TOL [m/s²] (> 0): --ax is the coarse start; each (g̃, μ, v)
    /// slice then bisects both ends of its feasible a_x range to within TOL and inserts
    /// midpoints where the envelope deviates from its chords by more than TOL. Every probe
    /// is a row of gggv.csv, sorted by a_x within its slice.
    #[arg(long, value_name = "TOL", allow_hyphen_values = true, value_parser = tolerance)]
    pub(crate) ax_adaptive: Option<f64>,
    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long, value_name = "N", value_parser = threads)]
    pub(crate) threads: Option<usize>,
    /// Also write planner formats into DIR, comma-separated: tumrt (polar NPY set of the TUM
    /// 3-D planners), ggv-csv (TUMFTM ggv.csv + ax_max_machines.csv), mlts (point-mass CSV),
    /// reference (the paper's 4-D array and flat CSV).
    #[arg(long, value_name = "FORMATS", value_delimiter = ',', value_parser = formats())]
    pub(crate) export: Vec<FormatArg>,
    /// Run only the I-th of N deterministic parts of the grid (1-based; balanced by expected
    /// cost; an adaptive sweep is split by whole (g̃, μ, v) slices) and write its partial
    /// result DIR/gggv-part-I-of-N.json; `gggv merge` joins the N parts into the bytes of
    /// the unsharded sweep.
    #[arg(long, value_name = "I/N", value_parser = shard)]
    pub(crate) shard: Option<sweep::Shard>,
}

#[derive(Args)]
pub(crate) struct MergeArgs {
    /// Folders holding the parts' gggv-part-I-of-N.json files (all of a folder's are read),
    /// or the part files themselves.
    #[arg(required = true, value_name = "DIR")]
    pub(crate) parts: Vec<PathBuf>,
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR")]
    pub(crate) out: PathBuf,
    /// Also write planner formats into DIR, as `gggv sweep --export` does.
    #[arg(long, value_name = "FORMATS", value_delimiter = ',', value_parser = formats())]
    pub(crate) export: Vec<FormatArg>,
}

#[derive(Args)]
pub(crate) struct ExportArgs {
    /// The gggv.json of an earlier sweep (from the CLI or the web page).
    pub(crate) result: PathBuf,
    /// Formats, comma-separated.
    #[arg(
        long,
        value_name = "FORMATS",
        value_delimiter = ',',
        required = true,
        value_parser = formats()
    )]
    pub(crate) format: Vec<FormatArg>,
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR")]
    pub(crate) out: PathBuf,
}

#[derive(Args)]
pub(crate) struct RunArgs {
    #[command(flatten)]
    pub(crate) common: Common,
    /// Speed v [m/s].
    #[arg(long, value_name = "MPS", allow_hyphen_values = true, value_parser = finite)]
    pub(crate) v: f64,
    /// Total vertical acceleration g̃ [m/s²] (9.81 = flat road).
    #[arg(
        long,
        value_name = "MPS2",
        allow_hyphen_values = true,
        value_parser = finite,
        default_value = "9.81"
    )]
    pub(crate) gz: f64,
    /// Longitudinal acceleration a_x [m/s²].
    #[arg(
        long,
        value_name = "MPS2",
        allow_hyphen_values = true,
        value_parser = finite,
        default_value = "0"
    )]
    pub(crate) ax: f64,
    /// Friction scale μ [–] (> 0; 1 = the model as parametrised).
    #[arg(
        long,
        value_name = "SCALE",
        allow_hyphen_values = true,
        value_parser = finite,
        default_value = "1"
    )]
    pub(crate) mu: f64,
}

#[derive(Args)]
pub(crate) struct BenchArgs {
    /// Print one JSON object and nothing else on stdout.
    #[arg(long)]
    pub(crate) json: bool,
}

/// The `--model` help: every listed model of the registry with its title.
pub(crate) fn model_help() -> String {
    let models: Vec<String> = registry::listed()
        .map(|e| format!("{} = {}", e.name, e.title))
        .collect();
    format!(
        "Vehicle model, one of: {}; or the path of an OCD DOUBLE_TRACK parameter file \
         (.json). Optional with --config",
        models.join("; ")
    )
}

/// The `--dt` help: each listed model's default step from the registry.
pub(crate) fn dt_help() -> String {
    let defaults: Vec<String> = registry::listed()
        .map(|e| format!("{} for {}", e.default_dt_s, e.name))
        .collect();
    format!(
        "Integration step [s]. Default per model: {} (above 40 m/s a step over 2 ms loses \
         accuracy on the double-track model; gggv warns)",
        defaults.join(", ")
    )
}

/// Builds the setup from --config, --model, --procedure, --dt and --set.
/// The options shared by `sweep` and `run`, for [`Setup::from_options`] (the one place the
/// flags are applied, in their order, for the CLI and the Python package).
pub(crate) fn options(c: &Common) -> Result<Options, String> {
    let config = match &c.config {
        Some(path) => Some((
            std::fs::read_to_string(path)
                .map_err(|e| format!("cannot read --config {}: {e}", path.display()))?,
            path.display().to_string(),
        )),
        None => None,
    };
    Ok(Options {
        model: c.model.clone(),
        config,
        procedure: c.procedure.map(Procedure::from),
        dt_s: c.dt,
        rear_drive_share: c.cdiff,
        brake_front_share: c.brake_balance,
        mu_axles: c.mu_axles.map(FrictionAxles::from),
        sets: c
            .detached
            .then(|| "maneuver.search.detached_scan=true".to_string())
            .into_iter()
            .chain(c.sets.iter().cloned())
            .collect(),
        ..Options::default()
    })
}

// The value parsers: each error names what is allowed; clap adds the flag and the value
// ("invalid value 'x' for '--dt <SECONDS>': expected a number") and exits with code 2.

/// A finite number (surrounding white space allowed).
pub(crate) fn finite(text: &str) -> Result<f64, String> {
    let x: f64 = text
        .trim()
        .parse()
        .map_err(|_| "expected a number".to_owned())?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err("must be a finite number".into())
    }
}

/// A grid range, `min:max:count` or one value (see [`Range::parse`]).
pub(crate) fn range(text: &str) -> Result<Range, String> {
    Range::parse("range", text).map_err(allowed)
}

/// The friction scales of `--mu`: a range of values > 0.
pub(crate) fn mu_range(text: &str) -> Result<Range, String> {
    let r = range(text)?;
    if r.min <= 0.0 {
        return Err("friction scales μ must be > 0 (1 = the model as parametrised)".into());
    }
    Ok(r)
}

/// The tolerance of `--ax-adaptive`: a finite number > 0.
pub(crate) fn tolerance(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(tol) if tol.is_finite() && tol > 0.0 => Ok(tol),
        _ => Err("the tolerance must be a finite number > 0 m/s² \
                  (leave the flag out for the plain a_x grid)"
            .into()),
    }
}

/// A shard `I/N` (see [`sweep::Shard`]).
pub(crate) fn shard(text: &str) -> Result<sweep::Shard, String> {
    text.parse().map_err(allowed)
}

/// A number of worker threads, >= 1.
pub(crate) fn threads(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err("must be a whole number >= 1".into()),
    }
}

/// What an error of the core says is allowed (the flag and the value are clap's to name).
pub(crate) fn allowed(e: Error) -> String {
    match e {
        Error::InvalidParameter { allowed, .. } => allowed,
        other => other.to_string(),
    }
}

/// The export formats of `--export` and `--format`, each name trimmed (`"tumrt, mlts"`).
pub(crate) fn formats() -> Trimmed<EnumValueParser<FormatArg>> {
    Trimmed(EnumValueParser::new())
}

/// A value parser applied to the value without surrounding white space.
#[derive(Clone)]
pub(crate) struct Trimmed<P>(P);

impl<P: TypedValueParser> TypedValueParser for Trimmed<P> {
    type Value = P::Value;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<Self::Value, clap::Error> {
        let trimmed = value.to_str().map_or(value, |s| OsStr::new(s.trim()));
        self.0.parse_ref(cmd, arg, trimmed)
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        self.0.possible_values()
    }
}

// The CLI's names of the core's enums. clap derives the names (kebab-case of the variants,
// listed by `--help`); each maps onto the core's variant of that name (checked by the tests
// below against the core's own names).

/// `--procedure`: [`Procedure`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum ProcedureArg {
    Gggv,
    Reference,
}

impl From<ProcedureArg> for Procedure {
    fn from(p: ProcedureArg) -> Self {
        match p {
            ProcedureArg::Gggv => Procedure::Gggv,
            ProcedureArg::Reference => Procedure::Reference,
        }
    }
}

/// `--mu-axles`: [`FrictionAxles`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum AxlesArg {
    Both,
    Front,
    Rear,
}

impl From<AxlesArg> for FrictionAxles {
    fn from(a: AxlesArg) -> Self {
        match a {
            AxlesArg::Both => FrictionAxles::Both,
            AxlesArg::Front => FrictionAxles::Front,
            AxlesArg::Rear => FrictionAxles::Rear,
        }
    }
}

/// `--export` and `--format`: [`export::Format`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum FormatArg {
    Tumrt,
    GgvCsv,
    Mlts,
    Reference,
}

impl From<FormatArg> for export::Format {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Tumrt => export::Format::Tumrt,
            FormatArg::GgvCsv => export::Format::GgvCsv,
            FormatArg::Mlts => export::Format::Mlts,
            FormatArg::Reference => export::Format::Reference,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_line_is_well_formed() {
        Cli::command().debug_assert();
    }

    fn names<T: ValueEnum>() -> Vec<String> {
        T::value_variants()
            .iter()
            .map(|v| v.to_possible_value().expect("listed").get_name().to_owned())
            .collect()
    }

    /// Every CLI name is the core's name of the variant it maps to, and every core variant
    /// has one (a variant added to the core fails here until the CLI lists it).
    #[test]
    fn the_cli_enums_are_the_cores_by_name() {
        for p in ProcedureArg::value_variants() {
            let name = p.to_possible_value().unwrap().get_name().to_owned();
            assert_eq!(name.parse::<Procedure>().unwrap(), Procedure::from(*p));
            assert_eq!(serde_json::to_value(Procedure::from(*p)).unwrap(), name);
        }
        // The core's variants, each back to the CLI's (exhaustive: a new one fails to build).
        let back = |p: Procedure| match p {
            Procedure::Gggv => ProcedureArg::Gggv,
            Procedure::Reference => ProcedureArg::Reference,
        };
        for p in ProcedureArg::value_variants() {
            assert_eq!(back(Procedure::from(*p)), *p);
        }

        assert_eq!(names::<AxlesArg>(), FrictionAxles::NAMES);
        for a in AxlesArg::value_variants() {
            let name = a.to_possible_value().unwrap().get_name().to_owned();
            assert_eq!(
                name.parse::<FrictionAxles>().unwrap(),
                FrictionAxles::from(*a)
            );
        }

        assert_eq!(names::<FormatArg>(), export::Format::NAMES);
        let mapped: Vec<export::Format> = FormatArg::value_variants()
            .iter()
            .map(|&f| f.into())
            .collect();
        assert_eq!(mapped, export::Format::ALL);
    }

    #[test]
    fn numbers_ranges_and_formats_parse_as_before() {
        assert_eq!(finite(" 0.002 "), Ok(0.002));
        assert!(finite("x").unwrap_err().contains("number"));
        assert!(finite("inf").unwrap_err().contains("finite"));
        assert_eq!(range("-30:20:50"), Ok(Range::new(-30.0, 20.0, 50)));
        assert!(range("50:30:3").unwrap_err().contains("greater than max"));
        assert!(mu_range("0:1:3").unwrap_err().contains("> 0"));
        assert!(tolerance("0").is_err() && tolerance("NaN").is_err());
        assert_eq!(threads("2"), Ok(2));
        assert!(threads("0").is_err());
        let cli = Cli::try_parse_from([
            "gggv",
            "sweep",
            "--export",
            "tumrt, ggv-csv",
            "--mu-axles",
            "rear",
            "--out",
            "x",
        ])
        .unwrap();
        let Command::Sweep(a) = cli.command else {
            panic!("a sweep")
        };
        assert_eq!(a.export, [FormatArg::Tumrt, FormatArg::GgvCsv]);
        assert_eq!(a.common.mu_axles, Some(AxlesArg::Rear));
        let e = Cli::try_parse_from(["gggv", "sweep", "--procedure", "x", "--out", "x"])
            .err()
            .unwrap();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("gggv, reference"), "{e}");
    }
}
