//! `gggv verify DIR`: the held-steering check of every feasible run of a saved sweep.

use std::path::PathBuf;

use clap::Args;
use gggv::export;
use gggv::maneuver::HeldSpec;
use gggv::verify;

/// Arguments of `gggv verify`.
#[derive(Args)]
pub struct VerifyArgs {
    /// The folder of an earlier sweep (its gggv.json), or the gggv.json itself.
    result: PathBuf,
    /// Worker threads (default: all cores). The check does not depend on it.
    #[arg(long, value_name = "N", value_parser = crate::args::threads)]
    threads: Option<usize>,
    /// Also look for a stable branch detached from the one that grows from straight running:
    /// each fold's run is held at 2, 5 and 10 times its largest steady δ, raised in 4 s. Found
    /// branches are listed after the table, in verify.csv's detached_* columns and in the
    /// runs' limit.detached of the gggv.json; they do not make a check disagree (three more
    /// 64 s holds per oversteer run).
    #[arg(long)]
    detached: bool,
}

/// Runs the check, prints the table and writes verify.csv beside the gggv.json. `Ok(false)`
/// when any run disagrees.
pub fn command(a: VerifyArgs) -> Result<bool, String> {
    let path = if a.result.is_dir() {
        a.result.join("gggv.json")
    } else {
        a.result.clone()
    };
    let dir = path
        .parent()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("."));
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let result = export::from_json(&text, &path.display().to_string()).map_err(super::err)?;
    let spec = HeldSpec::default();
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} held tests  {elapsed} elapsed, ~{eta} left",
        )
        .expect("a valid template"),
    );
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads.unwrap_or(0))
        .build()
        .map_err(|e| format!("cannot start the thread pool: {e}"))?;
    let checks = pool
        .install(|| verify::verify(&result, &spec, a.detached, &progress))
        .map_err(super::err)?;
    bar.finish_and_clear();
    println!(
        "{:>8} {:>5} {:>6} {:>8} {:<10} {:>10} {:>10} {:>8}  verdict",
        "g̃", "μ", "v", "a_x", "status", "reported", "held", "diff"
    );
    for c in &checks {
        let r = &result.runs[c.run];
        let t = &r.target;
        println!(
            "{:>8} {:>5} {:>6} {:>8} {:<10} {:>10.4} {:>10} {:>8}  {}",
            t.gz_mps2,
            t.mu,
            t.v_mps,
            t.ax_mps2,
            r.status.as_str(),
            c.reported_ay_vf_mps2,
            c.held_ay_vf_mps2
                .map_or("-".to_string(), |v| format!("{v:.4}")),
            c.difference
                .map_or("-".to_string(), |d| format!("{:+.2}%", 100.0 * d)),
            c.verdict
        );
    }
    let found: Vec<_> = checks
        .iter()
        .filter_map(|c| c.detached.map(|d| (c, d)))
        .collect();
    if a.detached {
        println!(
            "detached stable branches above the limit (held when steered into in 4 s from straight running): {}",
            found.len()
        );
        for (c, d) in &found {
            let t = &result.runs[c.run].target;
            let slip = d.alpha_rad.map_or(String::new(), |[f, r]| {
                format!(", slip angles front {f:.4} rear {r:.4} rad")
            });
            println!(
                "  g̃ {} μ {} v {} a_x {}: δ {:.6}–{:.6} rad, a_y cosβ up to {:.4} m/s² (limit {:.4}){slip}",
                t.gz_mps2,
                t.mu,
                t.v_mps,
                t.ax_mps2,
                d.delta_rad[0],
                d.delta_rad[1],
                d.ay_vf_mps2,
                c.reported_ay_vf_mps2
            );
        }
    }
    if !found.is_empty() {
        // gggv.json records each found branch with its run (`limit.detached`), as a sweep
        // with `search.detached_scan` does; the limits and everything else stay as they were.
        let mut recorded = result.clone();
        for (c, d) in &found {
            if let Some(l) = recorded.runs[c.run].limit.as_mut() {
                l.detached = Some(*d);
            }
        }
        std::fs::write(&path, export::to_json(&recorded))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        println!(
            "recorded the {} detached branches in {} (limit.detached of their runs)",
            found.len(),
            path.display()
        );
    }
    let bad = checks.iter().filter(|c| !c.agrees).count();
    let out = dir.join("verify.csv");
    std::fs::write(&out, verify::to_csv(&result, &checks))
        .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    let below = |k| {
        checks
            .iter()
            .filter(|c| c.confirmed_below == Some(k))
            .count()
    };
    let (force, flat) = (
        below(verify::Below::ForceLimit),
        below(verify::Below::FlatFold),
    );
    let margin = if force + flat > 0 {
        format!(
            " ({force} at a force limit, {flat} at a flat fold: confirmed {} % below the limit)",
            100.0 * verify::MARGIN_SHARE
        )
    } else {
        String::new()
    };
    let late = checks.iter().filter(|c| c.settled_late).count();
    let late = if late > 0 {
        format!(
            " ({late} at a flat fold that settles only when held {:.0} s)",
            verify::LONG_HOLD_S
        )
    } else {
        String::new()
    };
    println!(
        "{} feasible runs checked: {} agree{margin}{late}, {} disagree; wrote {}",
        checks.len(),
        checks.len() - bad,
        bad,
        out.display()
    );
    Ok(bad == 0)
}
