//! What `gggv sweep` and `gggv run` print: the summary of a sweep, a run in the core's words.

use gggv::export::Summary;
use gggv::maneuver::words::{limit_method_words, HOLD_COLUMNS};
use gggv::maneuver::{LimitMethod, RunResult};

pub(crate) fn print_summary(s: &Summary, tail: &str) {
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

pub(crate) fn print_run(r: &RunResult) {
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
    println!(
        "  limit from {}, at δ = {} rad",
        limit_method_words(l.method),
        l.delta_rad
    );
    if l.method != LimitMethod::StabilitySearch {
        return;
    }
    if let Some(summary) = r.hold_summary() {
        println!("  {summary}: the ramp runs past the largest steady state");
    }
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
    if let Some(d) = &l.detached {
        println!(
            "  detached stable branch (not the limit: the car reaches it only when steered quickly): {}",
            gggv::maneuver::detached::words(d)
        );
    }
    println!("  hold tests (written to holds.csv, column hold):");
    let c = &HOLD_COLUMNS;
    println!(
        "    {:>3} {:>11} {:<9} {:>15} {:>9} {:>8}",
        c[0], c[1], c[2], c[3], c[4], c[5]
    );
    for [k, delta, verdict, ay, beta, held] in r.hold_cells() {
        println!("    {k:>3} {delta:>11} {verdict:<9} {ay:>15} {beta:>9} {held:>8}");
    }
}
