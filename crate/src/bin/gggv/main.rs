//! `gggv`: g-g-g-v diagrams from the command line.

mod bench;
mod cpu;
mod verify;

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use clap::builder::{EnumValueParser, PossibleValue, TypedValueParser};
use clap::{Args, Parser, Subcommand, ValueEnum};
use gggv::export::{self, Summary};
use gggv::maneuver::{LimitMethod, Procedure, RunResult, Target, Verdict};
use gggv::model::FrictionAxles;
use gggv::registry;
use gggv::setup::{Options, Range, Setup};
use gggv::sweep::{self, Hooks, Job, Part, SweepResult};
use gggv::Error;

/// g-g-g-v diagrams by quasi-steady-state black-box simulation.
///
/// For each (g̃, v, a_x) a vehicle model is held at speed v by a PID while virtual external
/// forces emulate a_x and g̃; a steering ramp then finds the largest open-loop-stable a_y.
#[derive(Parser)]
#[command(name = "gggv", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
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
    Verify(verify::VerifyArgs),
    /// Join the parts of a sharded sweep (`gggv sweep --shard I/N`) into DIR/gggv.csv and
    /// DIR/gggv.json: the same bytes as the unsharded sweep.
    Merge(MergeArgs),
}

/// Options shared by `sweep` and `run`.
#[derive(Args)]
struct Common {
    /// Vehicle model: one of the registry's (see `model_help`), or the path of an OCD
    /// DOUBLE_TRACK parameter file (.json). Optional with --config.
    #[arg(long, value_name = "NAME", help = model_help())]
    model: Option<String>,
    /// Integration step [s]; the default per model is the registry's (see `dt_help`).
    #[arg(
        long,
        value_name = "SECONDS",
        allow_hyphen_values = true,
        value_parser = finite,
        help = dt_help()
    )]
    dt: Option<f64>,
    /// Settings file: TOML with the keys of gggv.json's "setup", or the gggv.json of an
    /// earlier run (from the CLI or the web page) to reproduce it. Flags override it.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Manoeuvre constants: gggv (default; tighter settle test, ramp from the step-test
    /// angle) or reference (the paper's reference implementation's constants).
    #[arg(long, value_name = "NAME")]
    procedure: Option<ProcedureArg>,
    /// Override one setting by its key in gggv.json's "setup", e.g.
    /// --set validation.mass_kg=900 or --set maneuver.target_ay_rate_mps3=0.5, or one OCD
    /// parameter by its upstream key, e.g.
    /// --set vehicle_dynamics_double_track.mass_vehicle_kg=850 (tire keys take * for all four
    /// wheels; tables take [a, b, ...]). Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Share of drive torque on the rear axle (OCD cDiff; 1 = rear-wheel drive) [0..1].
    #[arg(long, value_name = "SHARE", allow_hyphen_values = true, value_parser = finite)]
    cdiff: Option<f64>,
    /// Share of brake torque on the front axle (brake balance) [0..1].
    #[arg(long, value_name = "SHARE", allow_hyphen_values = true, value_parser = finite)]
    brake_balance: Option<f64>,
    /// The tires the friction scale μ (--mu) applies to on a double-track model: both
    /// axles (default), front or rear (the other axle keeps its grip).
    #[arg(long, value_name = "AXLES")]
    mu_axles: Option<AxlesArg>,
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

#[derive(Args)]
struct SweepArgs {
    #[command(flatten)]
    common: Common,
    /// Speeds v [m/s] as min:max:count, or one value. Default 30:50:3.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = range)]
    v: Option<Range>,
    /// Total vertical acceleration g̃ [m/s²] (9.81 = flat road) as min:max:count, or one
    /// value. Default 10:12:2.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = range)]
    gz: Option<Range>,
    /// Longitudinal accelerations a_x [m/s²] as min:max:count, or one value; 0 is inserted
    /// before the first positive value unless --no-insert-zero. Default -30:20:50.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = range)]
    ax: Option<Range>,
    /// Friction scales μ [–] (> 0; 1 = the model as parametrised) as min:max:count, or one
    /// value: the validation model's a_max, the double-track model's λ on all four wheels
    /// (or one axle, --mu-axles). Default 1. With it, gggv.csv gets a mu column after gz_mps2.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true, value_parser = mu_range)]
    mu: Option<Range>,
    /// Do not insert a_x = 0 into the a_x values.
    #[arg(long)]
    no_insert_zero: bool,
    /// Refine a_x adaptively to TOL [m/s²] (> 0): --ax is the coarse start; each (g̃, μ, v)
    /// slice then bisects both ends of its feasible a_x range to within TOL and inserts
    /// midpoints where the envelope deviates from its chords by more than TOL. Every probe
    /// is a row of gggv.csv, sorted by a_x within its slice.
    #[arg(long, value_name = "TOL", allow_hyphen_values = true, value_parser = tolerance)]
    ax_adaptive: Option<f64>,
    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long, value_name = "N", value_parser = threads)]
    threads: Option<usize>,
    /// Also write planner formats into DIR, comma-separated: tumrt (polar NPY set of the TUM
    /// 3-D planners), ggv-csv (TUMFTM ggv.csv + ax_max_machines.csv), mlts (point-mass CSV),
    /// reference (the paper's 4-D array and flat CSV).
    #[arg(long, value_name = "FORMATS", value_delimiter = ',', value_parser = formats())]
    export: Vec<FormatArg>,
    /// Run only the I-th of N deterministic parts of the grid (1-based; balanced by expected
    /// cost; an adaptive sweep is split by whole (g̃, μ, v) slices) and write its partial
    /// result DIR/gggv-part-I-of-N.json; `gggv merge` joins the N parts into the bytes of
    /// the unsharded sweep.
    #[arg(long, value_name = "I/N", value_parser = shard)]
    shard: Option<sweep::Shard>,
}

#[derive(Args)]
struct MergeArgs {
    /// Folders holding the parts' gggv-part-I-of-N.json files (all of a folder's are read),
    /// or the part files themselves.
    #[arg(required = true, value_name = "DIR")]
    parts: Vec<PathBuf>,
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Also write planner formats into DIR, as `gggv sweep --export` does.
    #[arg(long, value_name = "FORMATS", value_delimiter = ',', value_parser = formats())]
    export: Vec<FormatArg>,
}

#[derive(Args)]
struct ExportArgs {
    /// The gggv.json of an earlier sweep (from the CLI or the web page).
    result: PathBuf,
    /// Formats, comma-separated.
    #[arg(
        long,
        value_name = "FORMATS",
        value_delimiter = ',',
        required = true,
        value_parser = formats()
    )]
    format: Vec<FormatArg>,
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

#[derive(Args)]
struct RunArgs {
    #[command(flatten)]
    common: Common,
    /// Speed v [m/s].
    #[arg(long, value_name = "MPS", allow_hyphen_values = true, value_parser = finite)]
    v: f64,
    /// Total vertical acceleration g̃ [m/s²] (9.81 = flat road).
    #[arg(
        long,
        value_name = "MPS2",
        allow_hyphen_values = true,
        value_parser = finite,
        default_value = "9.81"
    )]
    gz: f64,
    /// Longitudinal acceleration a_x [m/s²].
    #[arg(
        long,
        value_name = "MPS2",
        allow_hyphen_values = true,
        value_parser = finite,
        default_value = "0"
    )]
    ax: f64,
    /// Friction scale μ [–] (> 0; 1 = the model as parametrised).
    #[arg(
        long,
        value_name = "SCALE",
        allow_hyphen_values = true,
        value_parser = finite,
        default_value = "1"
    )]
    mu: f64,
}

#[derive(Args)]
struct BenchArgs {
    /// Print one JSON object and nothing else on stdout.
    #[arg(long)]
    json: bool,
}

fn main() -> ExitCode {
    // Like other Unix tools, end quietly when stdout is a closed pipe (`gggv run … | head`).
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Sweep(a) => cmd_sweep(a),
        Command::Run(a) => cmd_run(a),
        Command::Bench(a) => bench::command(a.json),
        Command::Export(a) => cmd_export(a),
        Command::Merge(a) => cmd_merge(a),
        Command::Verify(a) => match verify::command(a) {
            Ok(true) => Ok(()),
            Ok(false) => return ExitCode::from(1),
            Err(e) => Err(e),
        },
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

/// The `--model` help: every listed model of the registry with its title.
fn model_help() -> String {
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
fn dt_help() -> String {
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
fn options(c: &Common) -> Result<Options, String> {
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
        sets: c.sets.clone(),
        ..Options::default()
    })
}

// The value parsers: each error names what is allowed; clap adds the flag and the value
// ("invalid value 'x' for '--dt <SECONDS>': expected a number") and exits with code 2.

/// A finite number (surrounding white space allowed).
fn finite(text: &str) -> Result<f64, String> {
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
fn range(text: &str) -> Result<Range, String> {
    Range::parse("range", text).map_err(allowed)
}

/// The friction scales of `--mu`: a range of values > 0.
fn mu_range(text: &str) -> Result<Range, String> {
    let r = range(text)?;
    if r.min <= 0.0 {
        return Err("friction scales μ must be > 0 (1 = the model as parametrised)".into());
    }
    Ok(r)
}

/// The tolerance of `--ax-adaptive`: a finite number > 0.
fn tolerance(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(tol) if tol.is_finite() && tol > 0.0 => Ok(tol),
        _ => Err("the tolerance must be a finite number > 0 m/s² \
                  (leave the flag out for the plain a_x grid)"
            .into()),
    }
}

/// A shard `I/N` (see [`sweep::Shard`]).
fn shard(text: &str) -> Result<sweep::Shard, String> {
    text.parse().map_err(allowed)
}

/// A number of worker threads, >= 1.
fn threads(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err("must be a whole number >= 1".into()),
    }
}

/// What an error of the core says is allowed (the flag and the value are clap's to name).
fn allowed(e: Error) -> String {
    match e {
        Error::InvalidParameter { allowed, .. } => allowed,
        other => other.to_string(),
    }
}

/// The export formats of `--export` and `--format`, each name trimmed (`"tumrt, mlts"`).
fn formats() -> Trimmed<EnumValueParser<FormatArg>> {
    Trimmed(EnumValueParser::new())
}

/// A value parser applied to the value without surrounding white space.
#[derive(Clone)]
struct Trimmed<P>(P);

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
enum ProcedureArg {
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
enum AxlesArg {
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
enum FormatArg {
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

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

fn prepare_out(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create --out {}: {e}", dir.display()))
}

fn write(dir: &Path, name: &str, contents: &str) -> Result<(), String> {
    let path = dir.join(name);
    std::fs::write(&path, contents).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn cmd_sweep(a: SweepArgs) -> Result<(), String> {
    let setup = Setup::from_options(&Options {
        v: a.v,
        gz: a.gz,
        ax: a.ax,
        mu: a.mu,
        ax_adaptive_tol_mps2: a.ax_adaptive,
        insert_zero_ax: a.no_insert_zero.then_some(false),
        ..options(&a.common)?
    })
    .map_err(err)?;
    let formats = core_formats(&a.export);
    if a.shard.is_some() && !formats.is_empty() {
        return Err(
            "--export needs the whole sweep, and --shard runs one part of it: merge \
                    the parts with `gggv merge DIR... --out DIR --export FORMATS`"
                .into(),
        );
    }
    warn_about_step(&setup, setup.grid.v.max, setup.grid.gz.max);
    // A shard's part is checked (and its size known) before anything is written.
    let part = match a.shard {
        Some(s) => Part::Shard(s),
        None => Part::Whole,
    };
    let job = Job::new(&setup, part).map_err(err)?;
    prepare_out(&a.common.out)?;

    let bar = indicatif::ProgressBar::new(job.progress().total as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs  {elapsed} elapsed, ~{eta} left",
        )
        .expect("a valid template"),
    );
    // An adaptive refinement adds runs round by round: the bar grows with them.
    let progress = |done: usize, total: usize| {
        if total as u64 > bar.length().unwrap_or(0) {
            bar.set_length(total as u64);
        }
        bar.set_position(done as u64);
    };
    let cancel = AtomicBool::new(false);
    let hooks = Hooks {
        progress: Some(&progress),
        cancel: Some(&cancel),
        threads: a.threads,
        ..Hooks::default()
    };
    let wall = Instant::now();
    let cpu0 = cpu::process_seconds();
    let job = sweep::run_job(job, &hooks).map_err(err)?;
    let cpu_s = cpu::process_seconds() - cpu0;
    bar.finish_and_clear();

    let (summary, wrote) = match a.shard {
        Some(shard) => {
            let part = job.into_part_result().map_err(err)?;
            let name = export::part_file_name(shard);
            write(&a.common.out, &name, &export::part_to_json(&part))?;
            (
                Summary::of_runs(&part.runs),
                format!("shard {shard}: {}", a.common.out.join(name).display()),
            )
        }
        None => {
            let result = job.into_sweep_result().map_err(err)?;
            write_result(&result, &formats, &a.common.out)?;
            (
                Summary::of(&result),
                a.common.out.join("gggv.csv").display().to_string(),
            )
        }
    };
    print_summary(
        &summary,
        &format!(
            "wall {:.3} s, CPU {:.3} s; wrote {wrote}",
            wall.elapsed().as_secs_f64(),
            cpu_s
        ),
    );
    Ok(())
}

/// Writes gggv.csv, gggv.json and the planner formats of a whole sweep into `dir`.
fn write_result(
    result: &SweepResult,
    formats: &[export::Format],
    dir: &Path,
) -> Result<(), String> {
    write(dir, "gggv.csv", &export::to_csv(result))?;
    write(dir, "gggv.json", &export::to_json(result))?;
    if !formats.is_empty() {
        export::write_exports(result, formats, dir).map_err(err)?;
    }
    Ok(())
}

fn print_summary(s: &Summary, tail: &str) {
    println!(
        "{} runs: {} feasible ({} understeer, {} oversteer), {} infeasible, {} failed; {} steps; {tail}",
        s.runs,
        s.feasible(),
        s.understeer,
        s.oversteer,
        s.infeasible,
        s.failed,
        s.steps,
    );
}

/// The part files of `gggv merge`'s arguments: every gggv-part-*.json of a folder, or a file.
fn part_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for path in paths {
        if path.is_dir() {
            let entries = std::fs::read_dir(path)
                .map_err(|e| format!("cannot read the folder {}: {e}", path.display()))?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(|n| n.starts_with("gggv-part-") && n.ends_with(".json"))
                })
                .collect();
            if found.is_empty() {
                return Err(format!(
                    "{} holds no part files (gggv-part-I-of-N.json, as `gggv sweep --shard I/N \
                     --out {}` writes them)",
                    path.display(),
                    path.display()
                ));
            }
            found.sort();
            files.extend(found);
        } else {
            files.push(path.clone());
        }
    }
    Ok(files)
}

fn cmd_merge(a: MergeArgs) -> Result<(), String> {
    let formats = core_formats(&a.export);
    let mut parts = Vec::new();
    for file in part_files(&a.parts)? {
        let text = std::fs::read_to_string(&file)
            .map_err(|e| format!("cannot read {}: {e}", file.display()))?;
        parts.push(export::part_from_json(&text, &file.display().to_string()).map_err(err)?);
    }
    let n = parts.len();
    let result = sweep::merge(parts).map_err(err)?;
    prepare_out(&a.out)?;
    write_result(&result, &formats, &a.out)?;
    print_summary(
        &Summary::of(&result),
        &format!(
            "merged {n} parts; wrote {}",
            a.out.join("gggv.csv").display()
        ),
    );
    Ok(())
}

fn core_formats(formats: &[FormatArg]) -> Vec<export::Format> {
    formats.iter().map(|&f| f.into()).collect()
}

fn cmd_export(a: ExportArgs) -> Result<(), String> {
    let formats = core_formats(&a.format);
    let text = std::fs::read_to_string(&a.result)
        .map_err(|e| format!("cannot read {}: {e}", a.result.display()))?;
    let result = export::from_json(&text, &a.result.display().to_string()).map_err(err)?;
    prepare_out(&a.out)?;
    let files = export::write_exports(&result, &formats, &a.out).map_err(err)?;
    println!("wrote {} files under {}", files.len(), a.out.display());
    Ok(())
}

/// Warns when the model's registry entry says the step is too coarse up to `v_max` and
/// `gz_max` ([`gggv::registry::Entry::coarse_step`]).
fn warn_about_step(setup: &Setup, v_max: f64, gz_max: f64) {
    let limit = setup
        .model_entry()
        .ok()
        .and_then(|e| e.coarse_step(setup.maneuver.dt_s, v_max, gz_max));
    if let Some(l) = limit {
        eprintln!(
            "warning: dt = {} s with v up to {v_max} m/s and g̃ up to {gz_max} m/s²: the double-track model \
             needs dt <= {} s above {} m/s or g̃ = {} m/s² to be accurate (about 7 % yaw-rate error at \
             80 m/s with 4 ms); see the README's step-size check",
            setup.maneuver.dt_s, l.dt_max_s, l.v_mps, l.gz_mps2
        );
    }
}

fn cmd_run(a: RunArgs) -> Result<(), String> {
    let setup = Setup::from_options(&options(&a.common)?).map_err(err)?;
    let target = Target {
        gz_mps2: a.gz,
        mu: a.mu,
        v_mps: a.v,
        ax_mps2: a.ax,
    };
    warn_about_step(&setup, target.v_mps, target.gz_mps2);
    prepare_out(&a.common.out)?;
    let (result, ts) = sweep::run_single(&setup, &target).map_err(err)?;
    write(
        &a.common.out,
        "timeseries.csv",
        &export::timeseries_csv(&ts),
    )?;
    if let Some(holds) = export::holds_csv(&ts) {
        write(&a.common.out, "holds.csv", &holds)?;
    }
    print_run(&result);
    Ok(())
}

fn print_run(r: &RunResult) {
    let t = &r.target;
    let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| v.to_string());
    println!(
        "g̃ = {} m/s², μ = {}, v = {} m/s, a_x = {} m/s²: {} ({})",
        t.gz_mps2,
        t.mu,
        t.v_mps,
        t.ax_mps2,
        r.status.as_str(),
        r.stop_reason.as_str()
    );
    println!(
        "  ay_max (a_y cosβ − a_x sinβ) = {} m/s²",
        opt(r.ay_corr_mps2)
    );
    println!(
        "  ay_body = {} m/s², a_y cosβ = {} m/s², β = {} rad",
        opt(r.ay_body_mps2),
        opt(r.ay_vf_mps2),
        opt(r.beta_rad)
    );
    println!(
        "  κ = {} m/s²/rad, δ̇ = {} rad/s",
        opt(r.kappa_mps2_per_rad),
        opt(r.delta_rate_radps)
    );
    println!("  {} steps, {} s simulated", r.steps, r.simulated_s);
    if !r.status.is_feasible() {
        println!("  why: {}", r.stop_sentence());
    }
    let Some(l) = &r.limit else { return };
    let method = match l.method {
        LimitMethod::RampPeak => {
            "the ramp's a_y peak (a clean understeer peak: the car was steady there)"
        }
        LimitMethod::RampLastStable => "the ramp's last stable sample before the instability",
        LimitMethod::RampReference => "the reference's scoring of the ramp",
        LimitMethod::StabilitySearch => "the stability search (held-steering tests)",
    };
    println!("  limit from {method}, at δ = {} rad", l.delta_rad);
    if l.method != LimitMethod::StabilitySearch {
        return;
    }
    println!(
        "  the ramp alone gave {} m/s² at δ = {} rad: it runs past the largest steady state",
        l.ramp_ay_corr_mps2, l.ramp_delta_rad
    );
    if let Some([lo, hi]) = l.bracket_rad {
        println!(
            "  bracket: largest steady δ = {} rad, smallest not steady δ = {} rad",
            opt(lo),
            opt(hi)
        );
    }
    if let Some([d, a]) = l.fold {
        println!("  fold fitted to the steady holds: δ_f = {d} rad, a_y cosβ = {a} m/s²");
    }
    println!("  hold tests (written to holds.csv, column hold):");
    for (k, h) in l.holds.iter().enumerate() {
        println!(
            "    {:>2}. δ = {:.7} rad  {:<9} a_y,corr = {:.4} m/s²  β = {:.5} rad  held {:.1} s",
            k + 1,
            h.delta_rad,
            match h.verdict {
                Verdict::Steady => "steady",
                Verdict::Leaving => "leaving",
                Verdict::Undecided => "undecided",
            },
            h.ay_corr_mps2,
            h.beta_rad,
            h.held_s
        );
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
