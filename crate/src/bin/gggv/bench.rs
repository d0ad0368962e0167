//! `gggv bench`: µs per model step of each model and the CPU time of the default sweep.

use std::time::Instant;

use gggv::maneuver::Target;
use gggv::registry;
use gggv::setup::Setup;
use gggv::sweep::{self, Hooks, PreparedModel};
use serde_json::json;

use crate::cpu;

/// Step of the plain-stepping measurement [s]: LINEAR's default stiffness needs h < 0.15 ms.
const PLAIN_STEP_S: f64 = 1e-4;

/// Wall-clock µs per simulated step of a full QSS run (v = 40, g̃ = 9.81, a_x = 0), best of
/// several repetitions so a busy machine disturbs it less; also the run's step count. A model
/// whose run ends within a few steps (ocd-linear diverges) is timed over 5000 plain steps
/// from the same start instead, at a step small enough to stay stable (`PLAIN_STEP_S`), so
/// the cost of arithmetic on finite numbers is measured, not of a diverged state.
fn us_per_step(setup: &Setup) -> Result<(f64, u64), String> {
    let model = PreparedModel::new(setup).map_err(|e| e.to_string())?;
    let target = Target {
        gz_mps2: 9.81,
        mu: 1.0,
        v_mps: 40.0,
        ax_mps2: 0.0,
    };
    let mut best = f64::INFINITY;
    let mut steps = 0;
    for _ in 0..5 {
        let t = Instant::now();
        let r = model.run_target(setup, &target, None, None);
        let us = t.elapsed().as_secs_f64() * 1e6 / r.steps.max(1) as f64;
        best = best.min(us);
        steps = r.steps;
    }
    if steps < 1000 {
        best = f64::INFINITY;
        for _ in 0..5 {
            let t = Instant::now();
            model.step_plainly(&target, PLAIN_STEP_S, 5000);
            best = best.min(t.elapsed().as_secs_f64() * 1e6 / 5000.0);
        }
    }
    Ok((best, steps))
}

/// CPU seconds (user + system, all threads) of the default validation sweep.
fn sweep_cpu_s(threads: Option<usize>) -> Result<f64, String> {
    let setup = Setup::default();
    let hooks = Hooks {
        threads,
        ..Hooks::default()
    };
    let c0 = cpu::process_seconds();
    sweep::run_setup(&setup, &hooks).map_err(|e| e.to_string())?;
    Ok(cpu::process_seconds() - c0)
}

/// CPU seconds and model steps of the MF52 sweep: v 30:50:2, g̃ 9.81, a_x -25:15:11
/// (24 runs with the inserted 0), dt = 4 ms, on all threads.
fn mf52_sweep() -> Result<(f64, u64), String> {
    let mut setup =
        Setup::from_text("{}", "defaults", Some("ocd-mf52"), None).map_err(|e| e.to_string())?;
    setup.grid.v = gggv::setup::Range::new(30.0, 50.0, 2);
    setup.grid.gz = gggv::setup::Range::single(9.81);
    setup.grid.ax = gggv::setup::Range::new(-25.0, 15.0, 11);
    setup.maneuver.dt_s = 0.004;
    let c0 = cpu::process_seconds();
    let r = sweep::run_setup(&setup, &Hooks::default()).map_err(|e| e.to_string())?;
    Ok((
        cpu::process_seconds() - c0,
        r.runs.iter().map(|x| x.steps).sum(),
    ))
}

pub fn command(as_json: bool) -> Result<(), String> {
    let mut per_step = serde_json::Map::new();
    let mut steps_per_run = Vec::new();
    for name in registry::names() {
        let setup =
            Setup::from_text("{}", "defaults", Some(name), None).map_err(|e| e.to_string())?;
        let (us, steps) = us_per_step(&setup)?;
        per_step.insert(name.to_string(), json!(us));
        steps_per_run.push((name, us, steps, setup.maneuver.dt_s));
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
        return Ok(());
    }
    for (name, us, steps, dt) in &steps_per_run {
        println!("{name}: {us:.4} µs per step; its QSS run at v = 40 m/s, g̃ = 9.81, a_x = 0 takes {steps} steps of {dt} s");
    }
    println!("default validation sweep (306 runs): {t1:.3} CPU-s on 1 thread, {tall:.3} CPU-s on {all} threads");
    let (cpu_s, steps) = mf52_sweep()?;
    println!(
        "MF52 sweep v 30:50:2, g̃ 9.81, a_x -25:15:11, dt 4 ms (24 runs): {cpu_s:.3} CPU-s, {steps} model steps ({:.0} per run)",
        steps as f64 / 24.0
    );
    Ok(())
}
