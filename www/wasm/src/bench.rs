//! The page's `gggv bench`: µs per model step of one full QSS run of each model, measured
//! as the CLI measures it (`crate/src/bin/gggv/bench.rs`), which `www/bench.mjs` compares
//! with. The procedure belongs in the core, where both would call it; until then this is
//! its one copy outside the CLI.

use gggv::maneuver::Target;
use gggv::setup::Setup;
use gggv::sweep::PreparedModel;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    /// The page's (or the worker's) clock [ms].
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn performance_now() -> f64;
}

/// Step of the plain-stepping measurement [s]: LINEAR's default stiffness needs h < 0.15 ms.
pub const PLAIN_STEP_S: f64 = 1e-4;
/// Plain steps timed for a model whose QSS run ends at once.
const PLAIN_STEPS: usize = 5000;
/// Repetitions; the best counts, so a busy machine disturbs the figure less.
const REPEAT: usize = 5;

/// The run timed: v = 40, g̃ = 9.81, a_x = 0, μ = 1.
pub const BENCH_TARGET: Target = Target {
    gz_mps2: 9.81,
    mu: 1.0,
    v_mps: 40.0,
    ax_mps2: 0.0,
};

/// µs per simulated step of a full QSS run of `setup` at [`BENCH_TARGET`] by the clock
/// `now_us`, best of [`REPEAT`], and the run's step count. A model whose run ends within a
/// few steps (ocd-linear diverges) is timed over plain steps from the same start instead, at
/// a step small enough to stay stable ([`PLAIN_STEP_S`]), so the cost of arithmetic on finite
/// numbers is measured, not of a diverged state.
pub fn us_per_step(setup: &Setup, now_us: impl Fn() -> f64) -> gggv::Result<(f64, u64)> {
    let model = PreparedModel::new(setup)?;
    let mut best = f64::INFINITY;
    let mut steps = 0;
    for _ in 0..REPEAT {
        let t = now_us();
        let r = model.run_target(setup, &BENCH_TARGET, None, None);
        best = best.min((now_us() - t) / r.steps.max(1) as f64);
        steps = r.steps;
    }
    if steps < 1000 {
        best = f64::INFINITY;
        for _ in 0..REPEAT {
            let t = now_us();
            model.step_plainly(&BENCH_TARGET, PLAIN_STEP_S, PLAIN_STEPS);
            best = best.min((now_us() - t) / PLAIN_STEPS as f64);
        }
    }
    Ok((best, steps))
}

/// µs per model step of the default setup of `model` ([`us_per_step`]), timed here in the
/// browser: what the worker answers `window.gggvBench` with.
#[wasm_bindgen(js_name = usPerStep)]
pub fn us_per_step_of(model: &str) -> Result<f64, JsError> {
    let setup = Setup::from_text("{}", "defaults", Some(model), None)
        .map_err(|e| JsError::new(&e.to_string()))?;
    let (us, _) = us_per_step(&setup, || 1000.0 * performance_now())
        .map_err(|e| JsError::new(&e.to_string()))?;
    Ok(us)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Instant;

    fn setup(model: &str) -> Setup {
        Setup::from_text("{}", "defaults", Some(model), None).unwrap()
    }

    /// The QSS run is timed where it runs long enough; ocd-linear integrated with upstream's
    /// wheel-speed lag, whose run diverges at once, is timed over plain steps, which stay
    /// finite at 0.1 ms where its setup's 2 ms diverges.
    #[test]
    fn each_model_is_timed_over_finite_steps() {
        let start = Instant::now();
        let clock = || start.elapsed().as_secs_f64() * 1e6;
        let (us, steps) = us_per_step(&setup("validation"), clock).unwrap();
        assert!(
            steps >= 1000 && us.is_finite() && us > 0.0,
            "{us} µs, {steps} steps"
        );
        let mut linear = setup("ocd-linear");
        linear.maneuver.integration.lagged_wheel_speeds = true;
        let (us, steps) = us_per_step(&linear, clock).unwrap();
        assert!(steps < 1000 && us.is_finite(), "{us} µs, {steps} steps");
        let model = PreparedModel::new(&linear).unwrap();
        let v = model
            .step_plainly(&BENCH_TARGET, PLAIN_STEP_S, PLAIN_STEPS)
            .v_x_mps;
        assert!(
            v.is_finite() && (v - 40.0).abs() < 5.0,
            "v after 0.5 s: {v}"
        );
        assert_eq!(linear.maneuver.dt_s, 2e-3);
        let v = model
            .step_plainly(&BENCH_TARGET, linear.maneuver.dt_s, PLAIN_STEPS)
            .v_x_mps;
        assert!(!v.is_finite(), "ocd-linear at 2 ms should diverge: {v}");
    }
}
