//! `gggv`: g-g-g-v diagrams from the command line.

mod args;
mod bench;
mod cpu;
mod print;
mod verify;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use clap::Parser;
use gggv::export::{self, Summary};
use gggv::maneuver::Target;
use gggv::setup::{Options, Setup};
use gggv::sweep::{self, Hooks, Job, Part, SweepResult};

use args::{options, Cli, Command, ExportArgs, FormatArg, MergeArgs, RunArgs, SweepArgs};
use print::{print_run, print_summary};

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
