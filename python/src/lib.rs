//! `gggv._gggv`: the pyo3 glue between the core crate and the Python package.
//!
//! Glue only: setups are built by the core ([`Setup::from_options`], [`Range::parse`],
//! [`Setup::with_overrides`], [`Setup::from_text`], [`share::decode`]), sweeps run as the
//! core's jobs ([`sweep::Job`]) and files are written by the core's writers
//! ([`export::to_csv`], [`export::to_json`], [`export::write_exports`]). Every error of the
//! core becomes a `ValueError` with the core's message (a write error an `OSError`, a
//! cancelled sweep a `KeyboardInterrupt`).
//!
//! By concern:
//!
//! - [`options`]: `Setup(...)`'s keywords as the core's options;
//! - [`setup`]: the `Setup` class;
//! - [`result`]: the `SweepResult` class, runs and time series as arrays, the column tables;
//! - [`run`]: sweeps, shards and single runs, followed for progress and Ctrl-C.
//!
//! [`Setup::from_options`]: gggv::setup::Setup::from_options
//! [`Range::parse`]: gggv::setup::Range::parse
//! [`Setup::with_overrides`]: gggv::setup::Setup::with_overrides
//! [`Setup::from_text`]: gggv::setup::Setup::from_text
//! [`share::decode`]: gggv::share::decode
//! [`sweep::Job`]: gggv::sweep::Job
//! [`export::to_csv`]: gggv::export::to_csv
//! [`export::to_json`]: gggv::export::to_json
//! [`export::write_exports`]: gggv::export::write_exports

mod options;
mod result;
mod run;
mod setup;

use std::collections::BTreeMap;

use gggv::export;
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyValueError};
use pyo3::prelude::*;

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

#[pymodule]
fn _gggv(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<setup::PySetup>()?;
    m.add_class::<result::PySweepResult>()?;
    m.add_function(wrap_pyfunction!(run::run_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_single, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_shard, m)?)?;
    m.add_function(wrap_pyfunction!(run::shard_counts, m)?)?;
    m.add_function(wrap_pyfunction!(run::shard_sizes, m)?)?;
    m.add_function(wrap_pyfunction!(run::merge_shards, m)?)?;
    m.add_function(wrap_pyfunction!(models, m)?)?;
    m.add_function(wrap_pyfunction!(export_formats, m)?)?;
    m.add_function(wrap_pyfunction!(result::run_columns, m)?)?;
    m.add_function(wrap_pyfunction!(result::sample_columns, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
