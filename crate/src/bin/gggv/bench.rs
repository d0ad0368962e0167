//! `gggv bench`: µs per model step of each model and the CPU time of the default sweep.

use std::time::Instant;

use gggv::maneuver::Target;
use gggv::setup::{ModelKind, Setup};
use gggv::sweep::{self, Hooks, PreparedModel};
use serde_json::json;

use crate::cpu;

/// Wall-clock µs per simulated step of a full QSS run (v = 40, g̃ = 9.81, a_x = 0), best of
/// several repetitions so a busy machine disturbs it less.
fn us_per_step(setup: &Setup) -> Result<f64, String> {
    let model = PreparedModel::new(setup).map_err(|e| e.to_string())?;
    let target = Target {
        gz_mps2: 9.81,
        v_mps: 40.0,
        ax_mps2: 0.0,
    };
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        let r = model.run(setup, &target, None, None);
        let us = t.elapsed().as_secs_f64() * 1e6 / r.steps.max(1) as f64;
        best = best.min(us);
    }
    Ok(best)
}

/// CPU seconds (user + system, all threads) of the default validation sweep.
fn sweep_cpu_s(threads: Option<usize>) -> Result<f64, String> {
    let setup = Setup::default();
    let hooks = Hooks {
        threads,
        ..Hooks::default()
    };
    let c0 = cpu::process_seconds();
    sweep::run(&setup, &hooks).map_err(|e| e.to_string())?;
    Ok(cpu::process_seconds() - c0)
}

pub fn run(as_json: bool) -> Result<(), String> {
    let mut per_step = serde_json::Map::new();
    for name in ModelKind::NAMES {
        let setup =
            Setup::from_text("{}", "defaults", Some(name), None).map_err(|e| e.to_string())?;
        per_step.insert(name.to_string(), json!(us_per_step(&setup)?));
    }
    let all = std::thread::available_parallelism().map_or(1, |n| n.get());
    let t1 = sweep_cpu_s(Some(1))?;
    let tall = sweep_cpu_s(Some(all))?;
    if as_json {
        let out = json!({
            "us_per_step": per_step,
            "validation_sweep_cpu_s": { "threads_1": t1, "threads_all": tall },
        });
        println!("{out}");
    } else {
        for (name, us) in &per_step {
            println!(
                "{name}: {:.4} µs per step (full QSS run, v = 40 m/s, a_x = 0)",
                us.as_f64().unwrap_or(f64::NAN)
            );
        }
        println!("default validation sweep (306 runs): {t1:.3} CPU-s on 1 thread, {tall:.3} CPU-s on {all} threads");
    }
    Ok(())
}
