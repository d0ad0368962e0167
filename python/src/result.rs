//! `gggv.SweepResult` and the core's column tables: a sweep's result with its files written
//! by the core's writers, its runs as numpy arrays by the core's run columns ([`RunColumn`]),
//! a time series by its sample columns ([`SampleColumn`]); the tables themselves give the
//! xarray views their names, units and long names.

use std::path::PathBuf;
use std::sync::Arc;

use gggv::export::{self, Get, RunColumn, SampleColumn};
use gggv::maneuver::TimeSeries;
use gggv::sweep::SweepResult;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

use crate::py_err;
use crate::setup::{grid_dict, PySetup};

/// The core's sweep result: the setup, the grid and the runs in gggv.csv's order.
#[pyclass(name = "SweepResult", module = "gggv", frozen)]
pub(crate) struct PySweepResult {
    pub(crate) inner: Arc<SweepResult>,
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

/// A time series as a dict of columns (the columns of the CLI's timeseries.csv: the core's
/// sample columns ([`SampleColumn`]), then the model's signals by name), with the column
/// order under "columns".
pub(crate) fn series_dict<'py>(py: Python<'py>, ts: &TimeSeries) -> PyResult<Bound<'py, PyDict>> {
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
pub(crate) fn run_columns() -> Vec<RunColumnRow> {
    RunColumn::ALL
        .iter()
        .map(|c| c.spec())
        .filter_map(|s| Some((s.python?, s.csv, s.unit, s.long_name, s.axis)))
        .collect()
}

/// The core's time-series columns, in column order (the first of timeseries.csv and of
/// `run_single`'s series): (name, units, long name).
#[pyfunction]
pub(crate) fn sample_columns() -> Vec<(&'static str, &'static str, &'static str)> {
    SampleColumn::ALL
        .iter()
        .map(|c| c.spec())
        .map(|s| (s.name, s.unit, s.long_name))
        .collect()
}
