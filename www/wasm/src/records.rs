//! Plain numbers the worker posts to the page: one fixed-stride record per run, and the
//! columns of a single run's time series.

use gggv::maneuver::{Phase, RunResult, Status, TimeSeries};
use wasm_bindgen::prelude::*;

/// Values per run: gz, v, ax, status code, ay_corr, ay_body, beta, kappa, steps, simulated_s,
/// mu.
pub const RECORD_STRIDE: usize = 11;

/// The status codes of a record (index 3).
pub fn status_code(s: Status) -> f64 {
    match s {
        Status::Understeer => 0.0,
        Status::Oversteer => 1.0,
        Status::Infeasible => 2.0,
        Status::Failed => 3.0,
    }
}

/// Appends the record of `r` (missing values as NaN).
pub fn push(out: &mut Vec<f64>, r: &RunResult) {
    let t = &r.target;
    let nan = f64::NAN;
    out.extend_from_slice(&[
        t.gz_mps2,
        t.v_mps,
        t.ax_mps2,
        status_code(r.status),
        r.ay_corr_mps2.unwrap_or(nan),
        r.ay_body_mps2.unwrap_or(nan),
        r.beta_rad.unwrap_or(nan),
        r.kappa_mps2_per_rad.unwrap_or(nan),
        r.steps as f64,
        r.simulated_s,
        t.mu,
    ]);
}

/// The phase codes of [`SingleRun::phase`].
pub fn phase_code(p: Phase) -> u8 {
    match p {
        Phase::Settle => 0,
        Phase::StepTest => 1,
        Phase::StepReturn => 2,
        Phase::WaitRamp => 3,
        Phase::Ramp => 4,
        Phase::Stopped => 5,
        Phase::Hold => 6,
    }
}

/// One run's time series, column by column, for the inspector.
#[wasm_bindgen]
pub struct SingleRun {
    result: String,
    columns: Vec<Vec<f64>>,
    phase: Vec<u8>,
}

/// Column order of [`SingleRun::column`].
const COLUMNS: [&str; 9] = [
    "t_s",
    "delta_rad",
    "ay_mps2",
    "yaw_err_radps",
    "v_mps",
    "torque_nm",
    "ext_force_x_n",
    "ax_mps2",
    "yaw_err_rate_radps2",
];

/// Collects the columns of `ts`.
pub fn series(r: &RunResult, ts: &TimeSeries) -> SingleRun {
    let mut columns = vec![Vec::with_capacity(ts.samples.len()); COLUMNS.len()];
    for s in &ts.samples {
        let values = [
            s.t_s,
            s.delta_rad,
            s.ay_mps2,
            s.yaw_err_radps,
            s.v_mps,
            s.torque_nm,
            s.ext_force_x_n,
            s.ax_mps2,
            s.yaw_err_rate_radps2,
        ];
        for (c, v) in columns.iter_mut().zip(values) {
            c.push(v);
        }
    }
    SingleRun {
        result: serde_json::to_string(r).expect("serialises"),
        columns,
        phase: ts.samples.iter().map(|s| phase_code(s.phase)).collect(),
    }
}

#[wasm_bindgen]
impl SingleRun {
    /// The run's result as JSON (status, stop reason, limit values, κ, …).
    #[wasm_bindgen(getter)]
    pub fn result(&self) -> String {
        self.result.clone()
    }

    /// Column names, in the order of [`SingleRun::column`].
    #[wasm_bindgen(js_name = columnNames)]
    pub fn column_names() -> Vec<String> {
        COLUMNS.iter().map(|s| s.to_string()).collect()
    }

    /// Column `i` (see `columnNames`).
    pub fn column(&self, i: usize) -> Vec<f64> {
        self.columns.get(i).cloned().unwrap_or_default()
    }

    /// Every column, one after the other (what `drawTimeSeries` takes).
    pub fn flat(&self) -> Vec<f64> {
        self.columns.concat()
    }

    /// Phase code of each sample: 0 settle, 1 step test, 2 step return, 3 wait for ramp,
    /// 4 ramp, 5 stopped.
    #[wasm_bindgen(getter)]
    pub fn phase(&self) -> Vec<u8> {
        self.phase.clone()
    }
}
