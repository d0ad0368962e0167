//! Records one held-steering test of `gggv verify` (δ raised from straight running at the
//! run's ramp rate, or in 4 s, then held) as a `timeseries.csv`, for looking at a
//! disagreement: `cargo run --release --example held_trace DIR/gggv.json RUN DELTA OUT.csv`
//! (`HOLD_S=300` to hold longer than 60 s).

use gggv::export;
use gggv::maneuver::{HeldSpec, TimeSeries};
use gggv::sweep::PreparedModel;

fn main() -> Result<(), String> {
    let a: Vec<String> = std::env::args().collect();
    let [_, path, run, delta, out] = &a[..] else {
        return Err("usage: held_trace GGGV_JSON RUN_INDEX DELTA_RAD OUT_CSV".into());
    };
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let result = export::from_json(&text, path).map_err(|e| e.to_string())?;
    let run: usize = run.parse().map_err(|e| format!("RUN_INDEX: {e}"))?;
    let delta: f64 = delta.parse().map_err(|e| format!("DELTA_RAD: {e}"))?;
    let r = result
        .runs
        .get(run)
        .ok_or_else(|| format!("the sweep has {} runs", result.runs.len()))?;
    let model = PreparedModel::new(&result.setup).map_err(|e| e.to_string())?;
    // `HOLD_S=300` holds longer than verify's 60 s (a slow mode near a fold).
    let mut spec = HeldSpec::default().at_rate(delta, r.delta_rate_radps);
    if let Ok(h) = std::env::var("HOLD_S") {
        spec.hold_s = h.parse().map_err(|e| format!("HOLD_S: {e}"))?;
    }
    let mut ts = TimeSeries::default();
    let h = model.held_recorded(&result.setup, &r.target, &spec, delta, &mut ts);
    println!("{h:#?}");
    std::fs::write(out, export::timeseries_csv(&ts)).map_err(|e| e.to_string())
}
