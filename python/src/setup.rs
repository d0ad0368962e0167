//! `gggv.Setup`: the core's [`Setup`] as a frozen Python class, built from keywords (by the
//! core's options), a file, a share link or JSON, pickled as its JSON; its grid's axes as
//! numpy arrays.

use std::path::PathBuf;

use gggv::setup::{GridValues, Setup};
use gggv::share;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::options::{options, set_texts};
use crate::py_err;

/// A sweep's setup: model, parameters, grid and manoeuvre settings, checked by the core.
///
/// `Setup(model="validation")` is `gggv sweep --model validation`'s setup; every keyword
/// is one of the CLI's options (`v`, `gz`, `ax`, `mu`: a number, "min:max:count" or a list
/// of evenly spaced values; `dt`, `ax_adaptive`, `set={key: value}` as `--set`,
/// `procedure`, `mu_axles`, `cdiff`, `brake_balance`, `insert_zero_ax`).
#[pyclass(name = "Setup", module = "gggv", frozen, eq)]
#[derive(Clone, PartialEq)]
pub(crate) struct PySetup {
    pub(crate) inner: Setup,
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

pub(crate) fn grid_dict<'py>(py: Python<'py>, g: &GridValues) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("gz", g.gz.clone().into_pyarray(py))?;
    d.set_item("mu", g.mu.clone().into_pyarray(py))?;
    d.set_item("v", g.v.clone().into_pyarray(py))?;
    d.set_item("ax", g.ax.clone().into_pyarray(py))?;
    Ok(d)
}
