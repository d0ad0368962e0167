//! WebAssembly face of gggv: a thin mirror of the core for the page and its sweep worker.
//!
//! No physics and no scheduling lives here. The worker builds a [`SweepJob`] (the core's
//! [`Job`]) and runs it on the thread pool or in batches (posting the numbers of the finished
//! runs and honouring cancel as it goes, adaptive rounds included) and times the models
//! (`bench.rs`); the main thread validates setups, encodes share links, draws the charts
//! (plotters needs the DOM for text, so charts are never drawn in a worker) and finds the
//! run under the mouse, and says everything about runs and setups in words (`words.rs`), so
//! the page formats no value of its own.

mod bench;
mod carfile;
mod charts;
mod compare;
mod fields;
mod records;
mod words;

use gggv::export;
use gggv::maneuver::Procedure;
use gggv::registry;
use gggv::setup::Setup;
use gggv::sweep::{Job, Part, Prepared};
use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use wasm_bindgen::prelude::*;

pub use bench::us_per_step_of;
pub use carfile::*;
pub use charts::*;
pub use compare::*;
pub use fields::*;
pub use records::{
    phase_names, record_layout, status_names, stop_reason_names, Field, RECORD_STRIDE,
};
pub use words::*;

#[cfg(feature = "threads")]
pub use wasm_bindgen_rayon::init_thread_pool;

fn js_error(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

fn parse_setup(json: &str) -> Result<Setup, gggv::Error> {
    Setup::from_text(json, "the page's settings", None, None)
}

/// Whether this module was built with the thread pool.
#[wasm_bindgen(js_name = hasThreads)]
pub fn has_threads() -> bool {
    cfg!(feature = "threads")
}

/// The default setup of a model and procedure, as JSON.
#[wasm_bindgen(js_name = defaultSetup)]
pub fn default_setup(model: &str, procedure: &str) -> Result<String, JsError> {
    let procedure: Procedure = procedure.parse().map_err(js_error)?;
    let setup = Setup::for_model(model, procedure).map_err(js_error)?;
    Ok(serde_json::to_string(&setup).expect("serialises"))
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
    registry::names().into_iter().map(String::from).collect()
}

/// Every model the registry knows, as a JSON list of its entries (`name`, `title`,
/// `default_dt_s`, `params`: "validation" or "ocd", `base`, `listed`): the page's model list
/// and titles, and the kind of parameter editor a model needs.
#[wasm_bindgen]
pub fn models() -> String {
    serde_json::to_string(registry::MODELS).expect("serialises")
}

/// The analytic limit the g-g slice draws under the runs of a setup (JSON): `[a_max, drag]`
/// [m/s²] of the validation model's force circle (radius μ·a_max about a_x = −drag), as
/// JSON, or `null` for a model without one.
#[wasm_bindgen(js_name = analyticCircle)]
pub fn analytic_circle(setup_json: &str) -> Result<String, JsError> {
    let s = parse_setup(setup_json).map_err(js_error)?;
    let entry = s.model_entry().map_err(js_error)?;
    let circle = (entry.schema == registry::Schema::Validation)
        .then_some([s.validation.a_max_mps2, s.validation.drag_mps2]);
    Ok(serde_json::to_string(&circle).expect("serialises"))
}

#[derive(Serialize)]
struct Checked {
    ok: bool,
    /// The field the error is about (`validation.mass_kg`, `grid.v`, …).
    field: Option<String>,
    message: Option<String>,
    runs: usize,
    /// The model's step limit that the setup's dt exceeds over its grid, if any (the
    /// registry's `coarse_step`: what the page's dt warning says).
    coarse_step: Option<registry::StepLimit>,
}

/// Checks a setup (JSON). Returns `{ok, field, message, runs, coarse_step}` as JSON; never
/// throws.
#[wasm_bindgen(js_name = checkSetup)]
pub fn check_setup(json: &str) -> String {
    let checked = match parse_setup(json).and_then(|s| Ok((Prepared::new(&s)?, s))) {
        Ok((p, s)) => Checked {
            ok: true,
            field: None,
            message: None,
            runs: p.len(),
            coarse_step: s
                .model_entry()
                .ok()
                .and_then(|e| e.coarse_step(s.maneuver.dt_s, s.grid.v.max, s.grid.gz.max)),
        },
        Err(e) => Checked {
            ok: false,
            field: match &e {
                gggv::Error::InvalidParameter { name, .. } => Some(name.clone()),
                _ => None,
            },
            message: Some(e.to_string()),
            runs: 0,
            coarse_step: None,
        },
    };
    serde_json::to_string(&checked).expect("serialises")
}

/// A sweep in progress, glue over the core's [`Job`]: run batch by batch (`runBatch`, any
/// build), or, in the threaded build, all at once on the pool in the background (`start`,
/// then `poll` for the runs that finished, `cancel`), so rayon balances the whole grid over
/// its threads.
///
/// Runs are numbered as the job numbers its tasks: the cube's grid points first (run index =
/// grid index), then, for an adaptive setup, the probes of each refinement round. The
/// records carry their own (g̃, μ, v, a_x), so the page needs no grid arithmetic; the CSV and
/// JSON keep the CLI's order (slice by slice, sorted by a_x).
#[wasm_bindgen]
pub struct SweepJob {
    shared: Arc<Shared>,
}

/// What the worker's thread and the pool's threads share.
struct Shared {
    prepared: Arc<Prepared>,
    job: Mutex<Job>,
    /// The job's cancel flag (set without waiting for the job's lock).
    cancel: Arc<AtomicBool>,
    /// Run indices finished since the last `poll`.
    fresh: Mutex<Vec<usize>>,
    finished: AtomicBool,
}

impl Shared {
    fn job(&self) -> MutexGuard<'_, Job> {
        self.job.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn fresh(&self) -> MutexGuard<'_, Vec<usize>> {
        self.fresh.lock().unwrap_or_else(|e| e.into_inner())
    }
}

#[wasm_bindgen]
impl SweepJob {
    /// Prepares the sweep of a setup (JSON); throws a readable error for a bad setup.
    #[wasm_bindgen(constructor)]
    pub fn new(setup_json: &str) -> Result<SweepJob, JsError> {
        let setup = parse_setup(setup_json).map_err(js_error)?;
        let job = Job::new(&setup, Part::Whole).map_err(js_error)?;
        Ok(SweepJob {
            shared: Arc::new(Shared {
                prepared: job.prepared_sweep().clone(),
                cancel: job.cancel_flag().clone(),
                job: Mutex::new(job),
                fresh: Mutex::new(Vec::new()),
                finished: AtomicBool::new(false),
            }),
        })
    }

    /// Number of runs started so far (the cube, plus the probes of the refinement rounds
    /// started; it grows while an adaptive sweep runs).
    #[wasm_bindgen(getter)]
    pub fn len(&self) -> usize {
        self.shared.job().progress().total
    }

    /// Number of runs of the cube (the grid without adaptive probes).
    #[wasm_bindgen(getter, js_name = cubeLen)]
    pub fn cube_len(&self) -> usize {
        self.shared.prepared.len()
    }

    /// Adaptive refinement rounds started so far.
    #[wasm_bindgen(getter)]
    pub fn rounds(&self) -> usize {
        self.shared.job().progress().rounds
    }

    /// Whether there is nothing to run (never, for a valid setup).
    #[wasm_bindgen(js_name = isEmpty)]
    pub fn is_empty(&self) -> bool {
        self.shared.prepared.is_empty()
    }

    /// Starts every run on the thread pool and returns at once (threaded build only): the
    /// core's [`gggv::sweep::drive`], the cube longest runs first, then each refinement
    /// round.
    #[cfg(feature = "threads")]
    pub fn start(&self) {
        let shared = self.shared.clone();
        rayon::spawn(move || {
            let note = |id: usize, _: &gggv::maneuver::RunResult| shared.fresh().push(id);
            let hooks = gggv::sweep::Hooks {
                on_result: Some(&note),
                ..Default::default()
            };
            // A cancelled job ends with `Cancelled`, which the page learns from `cancel`.
            let _ = gggv::sweep::drive(&shared.job, &hooks);
            shared.finished.store(true, Ordering::Release);
        });
    }

    /// Records of the runs finished since the last call: `1 + RECORD_STRIDE` numbers each,
    /// the run index first.
    pub fn poll(&self) -> Vec<f64> {
        let fresh = std::mem::take(&mut *self.shared.fresh());
        let job = self.shared.job();
        let mut out = Vec::with_capacity(fresh.len() * (RECORD_STRIDE + 1));
        for i in fresh {
            if let Some(r) = job.result(i) {
                out.push(i as f64);
                records::push(&mut out, r);
            }
        }
        out
    }

    /// Asks the background runs to stop (each stops within a few thousand steps).
    pub fn cancel(&self) {
        self.shared.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether the background runs have all returned (finished or cancelled).
    #[wasm_bindgen(js_name = isFinished)]
    pub fn is_finished(&self) -> bool {
        self.shared.finished.load(Ordering::Acquire)
    }

    /// Runs the next `count` runs (fewer when the sweep completes) on this thread and
    /// returns their records as `poll` does: the run index, then `RECORD_STRIDE` numbers.
    #[wasm_bindgen(js_name = runBatch)]
    pub fn run_batch(&self, count: usize) -> Vec<f64> {
        let shared = &self.shared;
        let mut left = count;
        while left > 0 {
            let tasks = shared.job().next_batch(left);
            if tasks.is_empty() {
                break;
            }
            left -= tasks.len();
            for task in tasks {
                let r = task.run_on(&shared.prepared, None, Some(&shared.cancel));
                shared.job().tell(task.id, r);
                shared.fresh().push(task.id);
            }
        }
        self.poll()
    }

    /// Whether the sweep is complete (every run, refinement included).
    #[wasm_bindgen(js_name = isDone)]
    pub fn is_done(&self) -> bool {
        self.shared.job().is_done()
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

    /// The grid's axis values as JSON `{gz: [...], mu: [...], v: [...], ax: [...]}` (for an
    /// adaptive sweep `ax` is the coarse start).
    #[wasm_bindgen(js_name = gridJson)]
    pub fn grid_json(&self) -> String {
        serde_json::to_string(self.shared.prepared.grid()).expect("serialises")
    }

    /// Runs run `index` (a grid point or a probe) alone and returns its time series (see
    /// [`records::series`]).
    #[wasm_bindgen(js_name = runSingle)]
    pub fn run_single(&self, index: usize) -> Result<SingleRun, JsError> {
        let task = self.shared.job().tasks().get(index).copied();
        let task = task.ok_or_else(|| {
            JsError::new(&format!(
                "run {index} is not among the {} runs of this sweep",
                self.len()
            ))
        })?;
        let mut ts = gggv::maneuver::TimeSeries::default();
        let prepared = &self.shared.prepared;
        let mut r = task.run_on(prepared, Some(&mut ts), None);
        prepared.model().look_for_detached(prepared.setup(), &mut r);
        Ok(records::series(&r, &ts))
    }
}

impl SweepJob {
    fn result(&self) -> Result<gggv::sweep::SweepResult, JsError> {
        self.shared.job().sweep_result().map_err(js_error)
    }
}

pub use records::SingleRun;

#[cfg(test)]
mod tests {
    use super::*;

    use gggv::sweep::{self, Hooks};

    fn checked(setup: &str) -> serde_json::Value {
        serde_json::from_str(&check_setup(setup)).unwrap()
    }

    /// Runs a job to the end in batches of `batch` and returns (its records by run index,
    /// its CSV).
    fn run_in_batches(setup: &str, batch: usize) -> (Vec<Vec<f64>>, String) {
        let job = SweepJob::new(setup).unwrap();
        let mut records: Vec<Option<Vec<f64>>> = Vec::new();
        while !job.is_done() {
            let out = job.run_batch(batch);
            assert!(
                !out.is_empty(),
                "a batch of an unfinished sweep runs something"
            );
            for r in out.chunks_exact(RECORD_STRIDE + 1) {
                let i = r[0] as usize;
                if records.len() <= i {
                    records.resize(i + 1, None);
                }
                assert!(records[i].is_none(), "run {i} reported twice");
                records[i] = Some(r[1..].to_vec());
            }
        }
        assert_eq!(records.len(), job.len());
        (
            records
                .into_iter()
                .map(|r| r.expect("every run reported"))
                .collect(),
            job.csv().unwrap(),
        )
    }

    /// The page's model list is the registry's: every listed name with its title, each
    /// with a default setup, `ocd-file` known but not offered.
    #[test]
    fn the_page_gets_its_models_and_titles_from_the_registry() {
        let models: Vec<serde_json::Value> = serde_json::from_str(&models()).unwrap();
        let listed: Vec<&str> = models
            .iter()
            .filter(|m| m["listed"] == true)
            .map(|m| m["name"].as_str().unwrap())
            .collect();
        assert_eq!(listed, model_names());
        assert!(listed.len() >= 5 && listed.contains(&"ocd-mf52"));
        for m in &models {
            let name = m["name"].as_str().unwrap();
            assert!(!m["title"].as_str().unwrap().is_empty(), "{name}");
            let setup: serde_json::Value =
                serde_json::from_str(&default_setup(name, "gggv").unwrap()).unwrap();
            assert_eq!(setup["maneuver"]["dt_s"], m["default_dt_s"], "{name}");
            let ocd = name.starts_with("ocd-");
            assert_eq!(
                m["params"],
                if ocd { "ocd" } else { "validation" },
                "{name}"
            );
        }
        assert!(models
            .iter()
            .any(|m| m["name"] == "ocd-file" && m["listed"] == false));
    }

    const ADAPTIVE: &str = r#"{"grid": {"gz": "9.81", "v": "40", "ax": "-30:20:9",
        "ax_adaptive_tol_mps2": 0.5}}"#;

    /// The page's adaptive sweep, run in batches of any size, is the CLI's sweep: the same
    /// CSV bytes, every probe reported once, 29 runs as in the README.
    #[test]
    fn an_adaptive_sweep_in_batches_is_the_clis() {
        let setup = parse_setup(ADAPTIVE).unwrap();
        let cli = export::to_csv(&sweep::run_setup(&setup, &Hooks::default()).unwrap());
        for batch in [1, 7, 1000] {
            let (records, csv) = run_in_batches(ADAPTIVE, batch);
            assert_eq!(csv, cli, "batch {batch}");
            assert_eq!(records.len(), 29);
            // The cube first (grid order), the probes after it.
            assert_eq!(Field::AxMps2.in_record(&records[0]), -30.0);
            assert!(records[10..]
                .iter()
                .all(|r| Field::VMps.in_record(r) == 40.0 && Field::GzMps2.in_record(r) == 9.81));
        }
    }

    /// Adaptive rounds over several μ and speeds at once: still the CLI's bytes.
    #[test]
    fn an_adaptive_mu_sweep_in_batches_is_the_clis() {
        let json = r#"{"grid": {"gz": "9.81", "mu": "0.6:1:2", "v": "30:40:2",
            "ax": "-30:20:5", "ax_adaptive_tol_mps2": 1.0}}"#;
        let setup = parse_setup(json).unwrap();
        let cli = export::to_csv(&sweep::run_setup(&setup, &Hooks::default()).unwrap());
        let (records, csv) = run_in_batches(json, 13);
        assert_eq!(csv, cli);
        assert!(
            records.len() > 4 * 6,
            "{} runs: the refinement added probes",
            records.len()
        );
    }

    /// The validation model's force circle, of its setup's radius and drag; none for MF52.
    #[test]
    fn only_the_validation_model_has_an_analytic_circle() {
        let c = analytic_circle(r#"{"validation": {"a_max_mps2": 18, "drag_mps2": 1.5}}"#);
        assert_eq!(c.unwrap(), "[18.0,1.5]");
        assert_eq!(analytic_circle(r#"{"model": "ocd-mf52"}"#).unwrap(), "null");
    }

    /// A μ sweep: each record carries its μ, in grid order g̃, μ, v, a_x.
    #[test]
    fn records_carry_mu() {
        let setup = r#"{"grid": {"gz": "9.81", "mu": "0.6:1:3", "v": "40", "ax": "-30:20:6"}}"#;
        assert_eq!(checked(setup)["ok"], true);
        let (records, csv) = run_in_batches(setup, 5);
        assert_eq!(records.len(), 3 * 6);
        let mus: Vec<f64> = records.iter().map(|r| Field::Mu.in_record(r)).collect();
        assert_eq!(&mus[..6], &[0.6; 6]);
        assert_eq!(&mus[12..], &[1.0; 6]);
        assert!(csv.starts_with(&export::csv_header(true)));
        // The validation model's circle of radius 20 μ at a_x = 0.
        for r in records.iter().filter(|r| Field::AxMps2.in_record(r) == 0.0) {
            let exact = ((20.0 * Field::Mu.in_record(r)).powi(2) - 4.0_f64).sqrt();
            assert!(
                (Field::AyCorrMps2.in_record(r) - exact).abs() < 1e-9,
                "{r:?}"
            );
        }
    }

    /// The page's dt warning comes from the registry's step limit, with its numbers.
    #[test]
    fn a_coarse_step_is_reported_with_its_limit() {
        let c = checked(
            r#"{"model": "ocd-mf52", "maneuver": {"dt_s": 0.004},
            "grid": {"gz": "9.81", "v": "50", "ax": "0"}}"#,
        );
        assert_eq!(c["ok"], true);
        assert_eq!(
            c["coarse_step"],
            serde_json::json!({"dt_max_s": 0.002, "v_mps": 40.0, "gz_mps2": 12.0})
        );
        let c = checked(r#"{"model": "ocd-mf52", "grid": {"gz": "9.81", "v": "50", "ax": "0"}}"#);
        assert_eq!(c["coarse_step"], serde_json::Value::Null);
    }

    /// Errors name their field, so the page marks it.
    #[test]
    fn a_bad_mu_is_refused_at_its_field() {
        let c = checked(r#"{"grid": {"mu": "0:1:3"}}"#);
        assert_eq!(c["ok"], false);
        assert_eq!(c["field"], "grid.mu");
        let c = checked(r#"{"grid": {"mu_axles": "front"}}"#);
        assert_eq!(c["field"], "grid.mu_axles");
    }
}
