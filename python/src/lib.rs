//! `gggv._gggv`: the pyo3 glue between the core crate and the Python package.
//!
//! Glue only: setups are built by the core ([`Setup::from_options`], [`Range::parse`],
//! [`Setup::with_overrides`], [`Setup::from_text`], [`share::decode`]), sweeps run in the
//! core ([`sweep::run_setup`]) and files are written by the core's writers ([`export::to_csv`],
//! [`export::to_json`], [`export::write_exports`]). Every error of the core becomes a
//! `ValueError` with the core's message (a write error an `OSError`, a cancelled sweep a
//! `KeyboardInterrupt`).

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

use gggv::export::{self, Get, RunColumn, SampleColumn};
use gggv::maneuver::{Procedure, Target, TimeSeries};
use gggv::model::FrictionAxles;
use gggv::setup::{Options, Range, Setup};
use gggv::share;
use gggv::sweep::{self, Hooks, SweepResult};
use numpy::IntoPyArray;
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// The core's error as a Python exception, with the core's message.
fn py_err(e: gggv::Error) -> PyErr {
    match e {
        gggv::Error::Write { .. } => PyOSError::new_err(e.to_string()),
        gggv::Error::Cancelled => PyKeyboardInterrupt::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// A `ValueError` in the core's words: "invalid NAME = VALUE: ALLOWED".
fn invalid(name: &str, value: &Bound<'_, PyAny>, allowed: &str) -> PyErr {
    let shown = value
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".into());
    py_err(gggv::Error::invalid(name, shown, allowed))
}

/// The keywords of `Setup(...)` (and `Setup.load(path, ...)`), in the order they are listed.
const KEYWORDS: &[&str] = &[
    "model",
    "v",
    "gz",
    "ax",
    "mu",
    "dt",
    "ax_adaptive",
    "set",
    "procedure",
    "mu_axles",
    "cdiff",
    "brake_balance",
    "insert_zero_ax",
];

/// A number for `key`: an int or a float (numpy's too), not a bool or a string.
fn number(key: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    let numeric = value.is_instance_of::<PyFloat>()
        || value.is_instance_of::<PyInt>()
        || value.hasattr("__float__")?;
    if value.is_instance_of::<PyBool>() || value.is_instance_of::<PyString>() || !numeric {
        return Err(invalid(key, value, "expected a number"));
    }
    value.extract::<f64>()
}

/// A grid axis for `key`: one number, a `"min:max:count"` string or a list of evenly spaced
/// values (numpy.linspace).
fn range(key: &str, value: &Bound<'_, PyAny>) -> PyResult<Range> {
    if let Ok(text) = value.cast::<PyString>() {
        return Range::parse(key, &text.to_cow()?).map_err(py_err);
    }
    let allowed = "a number, a \"min:max:count\" string or a list of evenly spaced numbers";
    if value.is_instance_of::<PyBool>() {
        return Err(invalid(key, value, allowed));
    }
    if value.is_instance_of::<PyFloat>() || value.is_instance_of::<PyInt>() {
        let x = value.extract::<f64>()?;
        let r = Range::single(x);
        r.validate(key).map_err(py_err)?;
        return Ok(r);
    }
    match value.extract::<Vec<f64>>() {
        Ok(values) => Range::from_values(key, &values).map_err(py_err),
        Err(_) => {
            // A numpy 0-d value or another scalar with __float__.
            if value.hasattr("__float__")? && !value.hasattr("__len__")? {
                let r = Range::single(value.extract::<f64>()?);
                r.validate(key).map_err(py_err)?;
                return Ok(r);
            }
            Err(invalid(key, value, allowed))
        }
    }
}

/// The text of one `set=` value as `--set KEY=VALUE` takes it: numbers in their shortest
/// round-trip form, `true`/`false`, strings as they are, lists as JSON.
fn set_text(py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(if b.is_true() { "true" } else { "false" }.into());
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(s.to_cow()?.into_owned());
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(value.str()?.to_string());
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(value.extract::<f64>()?.to_string());
    }
    // Lists (tables) and numpy values: as JSON (numpy arrays through .tolist()).
    let plain = if value.hasattr("tolist")? {
        value.call_method0("tolist")?
    } else {
        value.clone()
    };
    let json = py.import("json")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("allow_nan", false)?;
    json.call_method("dumps", (plain,), Some(&kwargs))
        .and_then(|t| t.extract::<String>())
        .map_err(|_| {
            invalid(
                key,
                value,
                "a number, true/false, a string or a list of numbers",
            )
        })
}

/// `set={key: value}` as `--set KEY=VALUE` texts, in the dict's order.
fn set_texts(py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    let dict = value.cast::<PyDict>().map_err(|_| {
        invalid(
            "set",
            value,
            "a dict of setting keys (as --set takes them) to values",
        )
    })?;
    let mut out = Vec::with_capacity(dict.len());
    for (k, v) in dict.iter() {
        let key = k.cast::<PyString>().map_err(|_| {
            invalid(
                "set",
                &k,
                "keys are strings: setup keys as in gggv.json's \"setup\" or OCD parameter keys",
            )
        })?;
        let key = key.to_cow()?.into_owned();
        let text = set_text(py, &key, &v)?;
        out.push(format!("{key}={text}"));
    }
    Ok(out)
}

/// The model keyword: a registry name or the path of an OCD parameter file.
fn model_name(value: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(s.to_cow()?.into_owned());
    }
    match value.extract::<PathBuf>() {
        Ok(p) => Ok(p.display().to_string()),
        Err(_) => Err(invalid(
            "model",
            value,
            &format!(
                "a model name ({}) or the path of an OCD DOUBLE_TRACK .json file",
                gggv::registry::names().join(", ")
            ),
        )),
    }
}

/// A keyword that takes a string (`procedure`, `mu_axles`).
fn text<'py>(key: &str, value: &Bound<'py, PyAny>, allowed: &str) -> PyResult<String> {
    match value.cast::<PyString>() {
        Ok(s) => Ok(s.to_cow()?.into_owned()),
        Err(_) => Err(invalid(key, value, allowed)),
    }
}

/// The core's options from `Setup(...)`'s keywords.
fn options(
    py: Python<'_>,
    model: Option<&Bound<'_, PyAny>>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<Options> {
    let mut o = Options::default();
    if let Some(m) = model.filter(|m| !m.is_none()) {
        o.model = Some(model_name(m)?);
    }
    let Some(kwargs) = kwargs else {
        return Ok(o);
    };
    for (k, value) in kwargs.iter() {
        let key: String = k.extract()?;
        if value.is_none() && KEYWORDS.contains(&key.as_str()) {
            continue; // None = the default, as an omitted keyword.
        }
        match key.as_str() {
            "model" => {
                if model.is_some_and(|m| !m.is_none()) {
                    return Err(py_err(gggv::Error::invalid(
                        "model",
                        "given twice",
                        "give the model once",
                    )));
                }
                o.model = Some(model_name(&value)?);
            }
            "v" => o.v = Some(range("v", &value)?),
            "gz" => o.gz = Some(range("gz", &value)?),
            "ax" => o.ax = Some(range("ax", &value)?),
            "mu" => o.mu = Some(range("mu", &value)?),
            "dt" => o.dt_s = Some(number("dt", &value)?),
            "ax_adaptive" => o.ax_adaptive_tol_mps2 = Some(number("ax_adaptive", &value)?),
            "cdiff" => o.rear_drive_share = Some(number("cdiff", &value)?),
            "brake_balance" => o.brake_front_share = Some(number("brake_balance", &value)?),
            "set" => o.sets = set_texts(py, &value)?,
            "procedure" => {
                let p = text("procedure", &value, "allowed: gggv, reference")?;
                o.procedure = Some(p.parse::<Procedure>().map_err(py_err)?);
            }
            "mu_axles" => {
                let allowed = format!("allowed: {}", FrictionAxles::NAMES.join(", "));
                let a = text("mu_axles", &value, &allowed)?;
                o.mu_axles = Some(a.parse::<FrictionAxles>().map_err(|_| {
                    py_err(gggv::Error::invalid("mu_axles", format!("{a:?}"), allowed))
                })?);
            }
            "insert_zero_ax" => match value.cast::<PyBool>() {
                Ok(b) => o.insert_zero_ax = Some(b.is_true()),
                Err(_) => return Err(invalid("insert_zero_ax", &value, "True or False")),
            },
            other => {
                return Err(py_err(gggv::Error::invalid(
                    "keyword",
                    other,
                    format!("allowed: {}", KEYWORDS.join(", ")),
                )))
            }
        }
    }
    Ok(o)
}

/// A sweep's setup: model, parameters, grid and manoeuvre settings, checked by the core.
///
/// `Setup(model="validation")` is `gggv sweep --model validation`'s setup; every keyword
/// is one of the CLI's options (`v`, `gz`, `ax`, `mu`: a number, "min:max:count" or a list
/// of evenly spaced values; `dt`, `ax_adaptive`, `set={key: value}` as `--set`,
/// `procedure`, `mu_axles`, `cdiff`, `brake_balance`, `insert_zero_ax`).
#[pyclass(name = "Setup", module = "gggv", frozen, eq)]
#[derive(Clone, PartialEq)]
struct PySetup {
    inner: Setup,
}

#[pymethods]
impl PySetup {
    #[new]
    #[pyo3(signature = (model=None, **kwargs))]
    fn new(
        py: Python<'_>,
        model: Option<&Bound<'_, PyAny>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let o = options(py, model, kwargs)?;
        Ok(Self {
            inner: Setup::from_options(&o).map_err(py_err)?,
        })
    }

    /// Reads a setup from a file: TOML with the keys of gggv.json's "setup", or the
    /// gggv.json of an earlier sweep; keywords as `Setup(...)`'s override it (as the CLI's
    /// flags override `--config`).
    #[staticmethod]
    #[pyo3(signature = (path, **kwargs))]
    fn load(py: Python<'_>, path: PathBuf, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path)?;
        let mut o = options(py, None, kwargs)?;
        o.config = Some((text, path.display().to_string()));
        Ok(Self {
            inner: Setup::from_options(&o).map_err(py_err)?,
        })
    }

    /// The setup of a share link: the page's URL (or its fragment, `#v1=…`).
    #[staticmethod]
    fn from_share(link: &str) -> PyResult<Self> {
        let fragment = link.split_once('#').map_or(link, |(_, f)| f);
        let (inner, _view) = share::decode(fragment).map_err(py_err)?;
        inner.validate().map_err(py_err)?;
        Ok(Self { inner })
    }

    /// A setup from the JSON of [`to_json`](Self::to_json) (or a whole gggv.json).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let inner = Setup::from_text(text, "the setup JSON", None, None).map_err(py_err)?;
        inner.validate().map_err(py_err)?;
        Ok(Self { inner })
    }

    /// The setup as JSON: gggv.json's "setup" (`gggv sweep --config` reads it).
    fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.inner).expect("a setup serialises")
    }

    /// The share link's fragment (`#v1=…`, append it to the page's URL).
    fn share_link(&self) -> PyResult<String> {
        let fragment = share::encode(&self.inner, &share::View::default()).map_err(py_err)?;
        Ok(format!("#{fragment}"))
    }

    /// A copy with settings overridden by key, as `set=` (and `--set`) takes them.
    fn with_set(&self, py: Python<'_>, set: &Bound<'_, PyAny>) -> PyResult<Self> {
        let sets = set_texts(py, set)?;
        let inner = self.inner.with_overrides(&sets).map_err(py_err)?;
        inner.validate().map_err(py_err)?;
        Ok(Self { inner })
    }

    /// The model's name.
    #[getter]
    fn model(&self) -> &str {
        &self.inner.model
    }

    /// Whether a_x is refined adaptively (`ax_adaptive` > 0).
    #[getter]
    fn adaptive(&self) -> bool {
        self.inner.grid.ax_adaptive_tol_mps2 > 0.0
    }

    /// The grid's axis values: a dict of numpy arrays gz, mu, v, ax (a_x with the inserted
    /// zero; for an adaptive sweep the coarse start).
    #[getter]
    fn grid<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let g = self.inner.grid.values().map_err(py_err)?;
        grid_dict(py, &g)
    }

    /// Number of (g̃, μ, v) slices of the grid.
    #[getter]
    fn slices(&self) -> PyResult<usize> {
        Ok(self.inner.grid.values().map_err(py_err)?.slices())
    }

    /// Number of runs of the grid (for an adaptive sweep: of the coarse start).
    fn __len__(&self) -> PyResult<usize> {
        Ok(self.inner.grid.values().map_err(py_err)?.len())
    }

    fn __repr__(&self) -> String {
        let g = &self.inner.grid;
        let mut s = format!(
            "gggv.Setup(model={:?}, gz=\"{}\", mu=\"{}\", v=\"{}\", ax=\"{}\", dt={}",
            self.inner.model, g.gz, g.mu, g.v, g.ax, self.inner.maneuver.dt_s
        );
        if g.ax_adaptive_tol_mps2 > 0.0 {
            s.push_str(&format!(", ax_adaptive={}", g.ax_adaptive_tol_mps2));
        }
        s.push(')');
        s
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from_json = py.get_type::<PySetup>().getattr("from_json")?;
        let args = PyTuple::new(py, [slf.get().to_json()])?;
        PyTuple::new(py, [from_json, args.into_any()])
    }
}

fn grid_dict<'py>(py: Python<'py>, g: &gggv::setup::GridValues) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("gz", g.gz.clone().into_pyarray(py))?;
    d.set_item("mu", g.mu.clone().into_pyarray(py))?;
    d.set_item("v", g.v.clone().into_pyarray(py))?;
    d.set_item("ax", g.ax.clone().into_pyarray(py))?;
    Ok(d)
}

/// The core's sweep result: the setup, the grid and the runs in gggv.csv's order.
#[pyclass(name = "SweepResult", module = "gggv", frozen)]
struct PySweepResult {
    inner: Arc<SweepResult>,
}

/// One column of `rows` for Python: a float64 array (NaN where a value is missing), a
/// uint64 array of whole numbers, a bool array of flags, or a list of names.
fn column<'py, T>(py: Python<'py>, get: &Get<T>, rows: &[T]) -> PyResult<Bound<'py, PyAny>> {
    Ok(match get {
        Get::Number(f) => rows
            .iter()
            .map(|x| f(x).unwrap_or(f64::NAN))
            .collect::<Vec<f64>>()
            .into_pyarray(py)
            .into_any(),
        Get::Whole(f) => rows
            .iter()
            .map(f)
            .collect::<Vec<u64>>()
            .into_pyarray(py)
            .into_any(),
        Get::Flag(f) => rows
            .iter()
            .map(f)
            .collect::<Vec<bool>>()
            .into_pyarray(py)
            .into_any(),
        Get::Code(f) => PyList::new(py, rows.iter().map(|x| f(x).1))?.into_any(),
    })
}

#[pymethods]
impl PySweepResult {
    /// Reads the result of a gggv.json (the core's reader).
    #[staticmethod]
    #[pyo3(signature = (text, source="gggv.json"))]
    fn from_json(text: &str, source: &str) -> PyResult<Self> {
        let inner = export::from_json(text, source).map_err(py_err)?;
        Ok(Self {
            inner: Arc::new(inner),
        })
    }

    /// gggv.json's text (the core's writer).
    fn to_json(&self) -> String {
        export::to_json(&self.inner)
    }

    /// gggv.csv's text (the core's writer).
    fn to_csv(&self) -> String {
        export::to_csv(&self.inner)
    }

    /// Writes DIR/gggv.csv and DIR/gggv.json, the CLI's bytes; creates DIR if missing.
    fn save(&self, dir: PathBuf) -> PyResult<Vec<PathBuf>> {
        std::fs::create_dir_all(&dir).map_err(|e| py_err(gggv::Error::write(&dir, e)))?;
        let mut written = Vec::with_capacity(2);
        for (name, text) in [
            ("gggv.csv", export::to_csv(&self.inner)),
            ("gggv.json", export::to_json(&self.inner)),
        ] {
            let path = dir.join(name);
            std::fs::write(&path, text).map_err(|e| py_err(gggv::Error::write(&path, e)))?;
            written.push(path);
        }
        Ok(written)
    }

    /// The planner formats' files in memory: a list of (relative path, bytes).
    fn export_files<'py>(
        &self,
        py: Python<'py>,
        formats: Vec<String>,
    ) -> PyResult<Vec<(String, Bound<'py, PyBytes>)>> {
        let formats = parse_formats(&formats)?;
        let files = export::export_files(&self.inner, &formats).map_err(py_err)?;
        Ok(files
            .into_iter()
            .map(|(p, b)| (p, PyBytes::new(py, &b)))
            .collect())
    }

    /// Writes the planner formats below DIR (created if missing), the bytes of `--export`;
    /// returns the paths written.
    fn write_exports(&self, formats: Vec<String>, dir: PathBuf) -> PyResult<Vec<PathBuf>> {
        let formats = parse_formats(&formats)?;
        export::write_exports(&self.inner, &formats, &dir).map_err(py_err)
    }

    /// The setup that was run.
    #[getter]
    fn setup(&self) -> PySetup {
        PySetup {
            inner: self.inner.setup.clone(),
        }
    }

    /// The grid's axis values (dict of numpy arrays gz, mu, v, ax).
    #[getter]
    fn grid<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        grid_dict(py, &self.inner.grid)
    }

    /// Whether a_x was refined adaptively.
    #[getter]
    fn adaptive(&self) -> bool {
        self.inner.is_adaptive()
    }

    /// Whether gggv.csv has the mu column.
    #[getter]
    fn csv_has_mu(&self) -> bool {
        export::csv_has_mu(&self.inner)
    }

    fn __len__(&self) -> usize {
        self.inner.runs.len()
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PySweepResult>()
            .is_ok_and(|o| *o.get().inner == *self.inner)
    }

    /// Every run's values as numpy arrays, in gggv.csv's row order (missing values NaN), by
    /// their Python names: the core's run columns that have one ([`RunColumn`]).
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for c in RunColumn::ALL {
            let spec = c.spec();
            if let Some(name) = spec.python {
                d.set_item(name, column(py, &spec.get, &self.inner.runs)?)?;
            }
        }
        Ok(d)
    }

    /// One run's full record (the core's JSON of it: limit detail, holds, …).
    fn run_json(&self, index: usize) -> PyResult<String> {
        let r = self.inner.runs.get(index).ok_or_else(|| {
            py_err(gggv::Error::invalid(
                "index",
                index,
                format!("a run index below {}", self.inner.runs.len()),
            ))
        })?;
        Ok(serde_json::to_string(r).expect("a run serialises"))
    }
}

fn parse_formats(names: &[String]) -> PyResult<Vec<export::Format>> {
    names
        .iter()
        .map(|n| n.trim().parse::<export::Format>().map_err(py_err))
        .collect()
}

/// Wakes the calling thread when the sweep's thread is done.
#[derive(Default)]
struct Done {
    flag: Mutex<bool>,
    wake: Condvar,
}

impl Done {
    fn set(&self) {
        *self.flag.lock().unwrap_or_else(|e| e.into_inner()) = true;
        self.wake.notify_all();
    }

    /// Waits up to `timeout`; whether the sweep is done.
    fn wait(&self, timeout: Duration) -> bool {
        let guard = self.flag.lock().unwrap_or_else(|e| e.into_inner());
        let (guard, _) = self
            .wake
            .wait_timeout_while(guard, timeout, |done| !*done)
            .unwrap_or_else(|e| e.into_inner());
        *guard
    }
}

/// How often the calling thread looks for Ctrl-C and reports progress while a sweep runs.
const POLL: Duration = Duration::from_millis(100);

/// Runs `work` (a sweep of the core, given its hooks) on its own thread with the GIL
/// released, on the core's thread pool of `threads` workers (default all cores). The calling
/// thread waits, calls `progress(done, total)` when the count moved, and checks for signals:
/// a `KeyboardInterrupt` (Ctrl-C) cancels the sweep (the runs in flight stop at their next
/// poll) and is raised once the workers stopped.
fn with_signals<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    total: usize,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&Hooks) -> gggv::Result<T> + Send,
) -> PyResult<T> {
    if threads == Some(0) {
        return Err(py_err(gggv::Error::invalid(
            "threads",
            0,
            "must be a whole number >= 1",
        )));
    }
    let cancel = AtomicBool::new(false);
    let done_runs = AtomicUsize::new(0);
    let total_runs = AtomicUsize::new(total);
    let done = Done::default();
    std::thread::scope(|s| -> PyResult<T> {
        let worker = s.spawn(|| {
            let report = |n: usize, total: usize| {
                done_runs.fetch_max(n, Ordering::Relaxed);
                total_runs.fetch_max(total, Ordering::Relaxed);
            };
            let hooks = Hooks {
                progress: Some(&report),
                cancel: Some(&cancel),
                threads,
                ..Hooks::default()
            };
            let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&hooks)));
            done.set();
            result
        });
        let mut shown = (usize::MAX, usize::MAX);
        let mut failure: Option<PyErr> = None;
        loop {
            let finished = py.detach(|| done.wait(POLL));
            if failure.is_none() {
                let now = (
                    done_runs.load(Ordering::Relaxed),
                    total_runs.load(Ordering::Relaxed),
                );
                if let Some(f) = progress {
                    if now != shown {
                        shown = now;
                        if let Err(e) = f.call1(now) {
                            failure = Some(e);
                        }
                    }
                }
                if failure.is_none() {
                    if let Err(e) = py.check_signals() {
                        failure = Some(e);
                    }
                }
                if failure.is_some() {
                    cancel.store(true, Ordering::Relaxed);
                }
            }
            if finished {
                break;
            }
        }
        let joined = py.detach(|| worker.join());
        if let Some(e) = failure {
            return Err(e);
        }
        match joined {
            Ok(Ok(result)) => result.map_err(py_err),
            _ => Err(PyRuntimeError::new_err("the sweep's thread panicked")),
        }
    })
}

/// Runs `setup`'s sweep ([`sweep::run_setup`]) as [`with_signals`] describes.
#[pyfunction]
#[pyo3(signature = (setup, threads=None, progress=None))]
fn run_sweep(
    py: Python<'_>,
    setup: &Bound<'_, PySetup>,
    threads: Option<usize>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<PySweepResult> {
    let setup = setup.get().inner.clone();
    let total = setup.grid.values().map_err(py_err)?.len();
    let result = with_signals(py, threads, total, progress.as_ref(), |hooks| {
        sweep::run_setup(&setup, hooks)
    })?;
    Ok(PySweepResult {
        inner: Arc::new(result),
    })
}

/// Runs shard `index` of `count` of `setup`'s sweep ([`sweep::run_part`], as `gggv sweep
/// --shard I/N`) and returns its part result as the core's JSON ([`export::part_to_json`]).
#[pyfunction]
#[pyo3(signature = (setup, index, count, threads=None))]
fn run_shard(
    py: Python<'_>,
    setup: &Bound<'_, PySetup>,
    index: usize,
    count: usize,
    threads: Option<usize>,
) -> PyResult<String> {
    let setup = setup.get().inner.clone();
    let shard = sweep::Shard::new(index, count).map_err(py_err)?;
    let total = setup.grid.values().map_err(py_err)?.len();
    let part = with_signals(py, threads, total, None, |hooks| {
        sweep::run_part(&setup, sweep::Part::Shard(shard), hooks)
    })?;
    Ok(export::part_to_json(&part))
}

/// Joins the part results (the core's JSON of each shard) into the whole sweep's result
/// ([`sweep::merge`]: the unsharded result exactly; refuses missing, doubled or foreign
/// parts).
#[pyfunction]
fn merge_shards(parts: Vec<String>) -> PyResult<PySweepResult> {
    let parts = parts
        .iter()
        .enumerate()
        .map(|(i, text)| export::part_from_json(text, &format!("shard part {}", i + 1)))
        .collect::<gggv::Result<Vec<_>>>()
        .map_err(py_err)?;
    let result = sweep::merge(parts).map_err(py_err)?;
    Ok(PySweepResult {
        inner: Arc::new(result),
    })
}

/// A time series as a dict of columns (the columns of the CLI's timeseries.csv: the core's
/// sample columns ([`SampleColumn`]), then the model's signals by name), with the column
/// order under "columns".
fn series_dict<'py>(py: Python<'py>, ts: &TimeSeries) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let mut order: Vec<&str> = Vec::new();
    for c in SampleColumn::ALL {
        let spec = c.spec();
        order.push(spec.name);
        d.set_item(spec.name, column(py, &spec.get, &ts.samples)?)?;
    }
    let width = ts.signal_names.len();
    for (j, name) in ts.signal_names.iter().enumerate() {
        let values: Vec<f64> = (0..ts.samples.len())
            .map(|i| ts.signals[i * width + j])
            .collect();
        order.push(name);
        d.set_item(name, values.into_pyarray(py))?;
    }
    d.set_item("columns", order)?;
    Ok(d)
}

/// One run of `setup` at (gz, mu, v, ax) with its time series: (the run's record as the
/// core's JSON, the series as columns, the held-steering tests' series).
#[pyfunction]
fn run_single<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PySetup>,
    gz: f64,
    mu: f64,
    v: f64,
    ax: f64,
) -> PyResult<(String, Bound<'py, PyDict>, Vec<Bound<'py, PyDict>>)> {
    let setup = setup.get().inner.clone();
    let target = Target {
        gz_mps2: gz,
        mu,
        v_mps: v,
        ax_mps2: ax,
    };
    let (result, ts) = py
        .detach(|| sweep::run_single(&setup, &target))
        .map_err(py_err)?;
    let record = serde_json::to_string(&result).expect("a run serialises");
    let holds = ts
        .holds
        .iter()
        .map(|h| series_dict(py, h))
        .collect::<PyResult<_>>()?;
    Ok((record, series_dict(py, &ts)?, holds))
}

/// The listed models: name → title.
#[pyfunction]
fn models() -> BTreeMap<&'static str, &'static str> {
    gggv::registry::listed()
        .map(|e| (e.name, e.title))
        .collect()
}

/// The export formats' names.
#[pyfunction]
fn export_formats() -> Vec<&'static str> {
    export::Format::NAMES.to_vec()
}

/// A run column for Python: (name, gggv.csv column or None, units, long name, whether it is
/// a grid axis).
type RunColumnRow = (
    &'static str,
    Option<&'static str>,
    &'static str,
    &'static str,
    bool,
);

/// The core's run columns that Python holds, in column order ([`RunColumnRow`]): the names
/// of `SweepResult.columns()` and the units and long names of the xarray views.
#[pyfunction]
fn run_columns() -> Vec<RunColumnRow> {
    RunColumn::ALL
        .iter()
        .map(|c| c.spec())
        .filter_map(|s| Some((s.python?, s.csv, s.unit, s.long_name, s.axis)))
        .collect()
}

/// The core's time-series columns, in column order (the first of timeseries.csv and of
/// `run_single`'s series): (name, units, long name).
#[pyfunction]
fn sample_columns() -> Vec<(&'static str, &'static str, &'static str)> {
    SampleColumn::ALL
        .iter()
        .map(|c| c.spec())
        .map(|s| (s.name, s.unit, s.long_name))
        .collect()
}

#[pymodule]
fn _gggv(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySetup>()?;
    m.add_class::<PySweepResult>()?;
    m.add_function(wrap_pyfunction!(run_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(run_single, m)?)?;
    m.add_function(wrap_pyfunction!(run_shard, m)?)?;
    m.add_function(wrap_pyfunction!(merge_shards, m)?)?;
    m.add_function(wrap_pyfunction!(models, m)?)?;
    m.add_function(wrap_pyfunction!(export_formats, m)?)?;
    m.add_function(wrap_pyfunction!(run_columns, m)?)?;
    m.add_function(wrap_pyfunction!(sample_columns, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
