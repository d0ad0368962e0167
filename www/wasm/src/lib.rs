//! WebAssembly face of gggv: a thin mirror of the core for the page and its sweep worker.
//!
//! No physics lives here. The worker builds a [`SweepJob`] and runs it in batches (posting
//! each batch's numbers and honouring cancel in between); the main thread validates setups,
//! encodes share links and draws the charts (plotters needs the DOM for text, so charts are
//! never drawn in a worker).

mod charts;
mod records;

use gggv::export;
use gggv::maneuver::Procedure;
use gggv::setup::{ModelKind, Setup};
use gggv::share::{self, View};
use gggv::sweep::{Hooks, Prepared};
use serde::Serialize;
use wasm_bindgen::prelude::*;

pub use charts::*;
pub use records::RECORD_STRIDE;

#[cfg(feature = "threads")]
pub use wasm_bindgen_rayon::init_thread_pool;

fn js_error(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

fn parse_setup(json: &str) -> Result<Setup, gggv::Error> {
    Setup::from_text(json, "the page's settings", None, None)
}

/// What the page can show: its charts and index arithmetic are for a cube with one μ.
fn page_limits(setup: &Setup) -> Result<(), gggv::Error> {
    if setup.grid.mu.count > 1 {
        return Err(gggv::Error::invalid(
            "grid.mu",
            setup.grid.mu,
            "the page runs one friction scale μ at a time (a single value > 0); sweep \
             several with gggv sweep --mu",
        ));
    }
    if setup.grid.ax_adaptive_tol_mps2 != 0.0 {
        return Err(gggv::Error::invalid(
            "grid.ax_adaptive_tol_mps2",
            setup.grid.ax_adaptive_tol_mps2,
            "the page runs the a_x grid as given (0); refine adaptively with gggv sweep \
             --ax-adaptive",
        ));
    }
    Ok(())
}

/// Checks a setup against the page's limits and prepares its sweep.
fn prepare(setup: &Setup) -> Result<Prepared, gggv::Error> {
    page_limits(setup)?;
    Prepared::new(setup)
}

/// Whether this module was built with the thread pool.
#[wasm_bindgen(js_name = hasThreads)]
pub fn has_threads() -> bool {
    cfg!(feature = "threads")
}

/// The number of values per run in the records [`SweepJob::run_batch`] returns.
#[wasm_bindgen(js_name = recordStride)]
pub fn record_stride() -> usize {
    RECORD_STRIDE
}

/// The default setup of a model and procedure, as JSON.
#[wasm_bindgen(js_name = defaultSetup)]
pub fn default_setup(model: &str, procedure: &str) -> Result<String, JsError> {
    let kind = ModelKind::parse(model).map_err(js_error)?;
    let procedure: Procedure = procedure.parse().map_err(js_error)?;
    Ok(serde_json::to_string(&Setup::defaults_for(model, kind, procedure)).expect("serialises"))
}

/// The OCD parameters of a setup (JSON) as a flat JSON map by OCD key, with its overrides
/// applied (`resolved`) or without them (the base set, for "default" hints).
#[wasm_bindgen(js_name = ocdParameters)]
pub fn ocd_parameters(setup_json: &str, resolved: bool) -> Result<String, JsError> {
    let mut setup = parse_setup(setup_json).map_err(js_error)?;
    if !resolved && setup.model != gggv::setup::OCD_FILE {
        setup.ocd.set.clear();
    }
    let params = setup.ocd_params().map_err(js_error)?;
    Ok(serde_json::Value::Object(params.to_json_map()).to_string())
}

/// Every model name the page can choose.
#[wasm_bindgen(js_name = modelNames)]
pub fn model_names() -> Vec<String> {
    ModelKind::NAMES.iter().map(|s| s.to_string()).collect()
}

#[derive(Serialize)]
struct Checked {
    ok: bool,
    /// The field the error is about (`validation.mass_kg`, `grid.v`, …).
    field: Option<String>,
    message: Option<String>,
    runs: usize,
}

/// Checks a setup (JSON). Returns `{ok, field, message, runs}` as JSON; never throws.
#[wasm_bindgen(js_name = checkSetup)]
pub fn check_setup(json: &str) -> String {
    let checked = match parse_setup(json).and_then(|s| prepare(&s)) {
        Ok(p) => Checked {
            ok: true,
            field: None,
            message: None,
            runs: p.len(),
        },
        Err(e) => Checked {
            ok: false,
            field: match &e {
                gggv::Error::InvalidParameter { name, .. } => Some(name.clone()),
                _ => None,
            },
            message: Some(e.to_string()),
            runs: 0,
        },
    };
    serde_json::to_string(&checked).expect("serialises")
}

/// The share-link fragment (without `#`) of a setup and view (both JSON).
#[wasm_bindgen(js_name = encodeShare)]
pub fn encode_share(setup_json: &str, view_json: &str) -> Result<String, JsError> {
    let setup = parse_setup(setup_json).map_err(js_error)?;
    let view: View = serde_json::from_str(view_json).map_err(js_error)?;
    share::encode(&setup, &view).map_err(js_error)
}

/// Reads a share-link fragment; returns `{"setup": …, "view": …}` as JSON, or throws an
/// error saying what was wrong with the link.
#[wasm_bindgen(js_name = decodeShare)]
pub fn decode_share(fragment: &str) -> Result<String, JsError> {
    let (setup, view) = share::decode(fragment).map_err(js_error)?;
    Ok(serde_json::json!({ "setup": setup, "view": view }).to_string())
}

/// A sweep in progress: run batch by batch (`runBatch`, any build), or, in the threaded
/// build, all at once on the pool in the background (`start`, then `poll` for the runs that
/// finished, `cancel`), so rayon balances the whole grid over its threads.
#[wasm_bindgen]
pub struct SweepJob {
    shared: std::sync::Arc<Shared>,
}

/// What the worker's thread and the pool's threads share.
struct Shared {
    prepared: Prepared,
    runs: std::sync::Mutex<Vec<Option<gggv::maneuver::RunResult>>>,
    /// Indices finished since the last `poll`.
    fresh: std::sync::Mutex<Vec<usize>>,
    cancel: std::sync::atomic::AtomicBool,
    finished: std::sync::atomic::AtomicBool,
}

impl Shared {
    #[cfg(feature = "threads")]
    fn store(&self, index: usize, r: gggv::maneuver::RunResult) {
        self.runs.lock().unwrap_or_else(|e| e.into_inner())[index] = Some(r);
        self.fresh
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(index);
    }
}

#[wasm_bindgen]
impl SweepJob {
    /// Prepares the sweep of a setup (JSON); throws a readable error for a bad setup.
    #[wasm_bindgen(constructor)]
    pub fn new(setup_json: &str) -> Result<SweepJob, JsError> {
        let setup = parse_setup(setup_json).map_err(js_error)?;
        let prepared = prepare(&setup).map_err(js_error)?;
        let runs = vec![None; prepared.len()];
        Ok(SweepJob {
            shared: std::sync::Arc::new(Shared {
                prepared,
                runs: std::sync::Mutex::new(runs),
                fresh: std::sync::Mutex::new(Vec::new()),
                cancel: std::sync::atomic::AtomicBool::new(false),
                finished: std::sync::atomic::AtomicBool::new(false),
            }),
        })
    }

    /// Number of runs.
    #[wasm_bindgen(getter)]
    pub fn len(&self) -> usize {
        self.shared.prepared.len()
    }

    /// Whether the grid is empty (never for a valid setup).
    #[wasm_bindgen(js_name = isEmpty)]
    pub fn is_empty(&self) -> bool {
        self.shared.prepared.is_empty()
    }

    /// Starts every run on the thread pool and returns at once (threaded build only).
    #[cfg(feature = "threads")]
    pub fn start(&self) {
        use rayon::prelude::*;
        use std::sync::atomic::Ordering;
        let shared = self.shared.clone();
        rayon::spawn(move || {
            let order = shared.prepared.schedule(0..shared.prepared.len());
            order.into_par_iter().with_max_len(1).for_each(|i| {
                if shared.cancel.load(Ordering::Relaxed) {
                    return;
                }
                let r = shared.prepared.run_one(i, None, Some(&shared.cancel));
                shared.store(i, r);
            });
            shared.finished.store(true, Ordering::Release);
        });
    }

    /// Records of the runs finished since the last call: `1 + RECORD_STRIDE` numbers each,
    /// the grid index first.
    pub fn poll(&self) -> Vec<f64> {
        let fresh: Vec<usize> =
            std::mem::take(&mut *self.shared.fresh.lock().unwrap_or_else(|e| e.into_inner()));
        let runs = self.shared.runs.lock().unwrap_or_else(|e| e.into_inner());
        let mut out = Vec::with_capacity(fresh.len() * (RECORD_STRIDE + 1));
        for i in fresh {
            if let Some(r) = &runs[i] {
                out.push(i as f64);
                records::push(&mut out, r);
            }
        }
        out
    }

    /// Asks the background runs to stop (each stops within a few thousand steps).
    pub fn cancel(&self) {
        self.shared
            .cancel
            .store(true, std::sync::atomic::Ordering::Relaxed);
    }

    /// Whether the background runs have all returned (finished or cancelled).
    #[wasm_bindgen(js_name = isFinished)]
    pub fn is_finished(&self) -> bool {
        self.shared
            .finished
            .load(std::sync::atomic::Ordering::Acquire)
    }

    /// Runs grid indices `start .. start + count` (on the thread pool when there is one) and
    /// returns their records, `RECORD_STRIDE` numbers per run.
    #[wasm_bindgen(js_name = runBatch)]
    pub fn run_batch(&self, start: usize, count: usize) -> Vec<f64> {
        let end = (start + count).min(self.shared.prepared.len());
        let results = self
            .shared
            .prepared
            .run_range(start..end, &Hooks::default());
        let mut out = Vec::with_capacity(results.len() * RECORD_STRIDE);
        for (i, r) in results.into_iter().enumerate() {
            records::push(&mut out, &r);
            self.shared.runs.lock().unwrap_or_else(|e| e.into_inner())[start + i] = Some(r);
        }
        out
    }

    /// Steps the model `steps` times from straight driving at grid point 0's speed with no
    /// inputs (a plain cost measurement, as `gggv bench` does for a model whose QSS run ends
    /// at once).
    #[wasm_bindgen(js_name = stepPlainly)]
    pub fn step_plainly(&self, steps: usize) {
        let p = &self.shared.prepared;
        p.model()
            .step_plainly(&p.grid().target(0), p.setup().maneuver.dt_s, steps);
    }

    /// Whether every run is done.
    #[wasm_bindgen(js_name = isDone)]
    pub fn is_done(&self) -> bool {
        self.shared
            .runs
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .iter()
            .all(Option::is_some)
    }

    /// `gggv.csv` of the finished sweep (the same bytes as the CLI).
    pub fn csv(&self) -> Result<String, JsError> {
        Ok(export::to_csv(&self.result()?))
    }

    /// `gggv.json` of the finished sweep (`gggv sweep --config gggv.json` reproduces it).
    pub fn json(&self) -> Result<String, JsError> {
        Ok(export::to_json(&self.result()?))
    }

    /// Planner exports of the finished sweep: `formats` is comma-separated (tumrt, ggv-csv,
    /// mlts, reference); returns `[{path, bytes}]` with the same relative paths and bytes as
    /// `gggv sweep --export`.
    #[wasm_bindgen(js_name = exportFiles)]
    pub fn export_files(&self, formats: &str) -> Result<js_sys::Array, JsError> {
        let formats: Vec<export::Format> = formats
            .split(',')
            .map(|f| f.trim().parse::<export::Format>())
            .collect::<Result<_, _>>()
            .map_err(js_error)?;
        let files = export::export_files(&self.result()?, &formats).map_err(js_error)?;
        let out = js_sys::Array::new();
        for (path, bytes) in files {
            let o = js_sys::Object::new();
            js_sys::Reflect::set(&o, &"path".into(), &path.into())
                .map_err(|_| JsError::new("cannot build the file list"))?;
            js_sys::Reflect::set(
                &o,
                &"bytes".into(),
                &js_sys::Uint8Array::from(bytes.as_slice()).into(),
            )
            .map_err(|_| JsError::new("cannot build the file list"))?;
            out.push(&o);
        }
        Ok(out)
    }

    /// The grid's axis values as JSON `{gz: [...], v: [...], ax: [...]}`.
    #[wasm_bindgen(js_name = gridJson)]
    pub fn grid_json(&self) -> String {
        serde_json::to_string(self.shared.prepared.grid()).expect("serialises")
    }

    /// Runs grid index `index` alone and returns its time series (see [`records::series`]).
    #[wasm_bindgen(js_name = runSingle)]
    pub fn run_single(&self, index: usize) -> Result<SingleRun, JsError> {
        if index >= self.shared.prepared.len() {
            return Err(JsError::new(&format!(
                "run {index} is not in the grid of {} runs",
                self.shared.prepared.len()
            )));
        }
        let mut ts = gggv::maneuver::TimeSeries::default();
        let r = self.shared.prepared.run_one(index, Some(&mut ts), None);
        Ok(records::series(&r, &ts))
    }
}

impl SweepJob {
    fn result(&self) -> Result<gggv::sweep::SweepResult, JsError> {
        let runs: Option<Vec<_>> = self
            .shared
            .runs
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .iter()
            .copied()
            .collect();
        let runs = runs.ok_or_else(|| JsError::new("the sweep has not finished"))?;
        Ok(self.shared.prepared.clone().finish(runs))
    }
}

pub use records::SingleRun;

#[cfg(test)]
mod tests {
    use super::*;

    fn checked(grid: &str) -> serde_json::Value {
        let json = format!("{{\"grid\": {grid}}}");
        serde_json::from_str(&check_setup(&json)).unwrap()
    }

    /// The page runs cubes with one μ: a single μ ≠ 1 is fine, a μ sweep or an adaptive a_x
    /// grid is refused at its field with the CLI flag that does it.
    #[test]
    fn the_page_takes_one_mu_and_no_adaptive_refinement() {
        assert_eq!(checked("{\"mu\": \"0.8\"}")["ok"], true);
        let c = checked("{\"mu\": \"0.6:1:3\"}");
        assert_eq!(c["ok"], false);
        assert_eq!(c["field"], "grid.mu");
        assert!(c["message"].as_str().unwrap().contains("--mu"));
        let c = checked("{\"ax_adaptive_tol_mps2\": 0.5}");
        assert_eq!(c["field"], "grid.ax_adaptive_tol_mps2");
        assert!(c["message"].as_str().unwrap().contains("--ax-adaptive"));
    }
}
