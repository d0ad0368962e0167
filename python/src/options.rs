//! `Setup(...)`'s keywords as the core's [`Options`]: each Python value checked and turned
//! into what the CLI's flag gives (a number, a [`Range`], `--set` texts, a name), errors in
//! the core's words. The keywords are the core's ([`Options::NAMES`]); the setup is built
//! from the options by the core ([`gggv::setup::Setup::from_options`]).

use std::path::PathBuf;

use gggv::maneuver::Procedure;
use gggv::model::FrictionAxles;
use gggv::setup::{Options, Range};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};

use crate::{invalid, py_err};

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
pub(crate) fn set_texts(py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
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
pub(crate) fn options(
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
        if value.is_none() && Options::NAMES.contains(&key.as_str()) {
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
                    format!("allowed: {}", Options::NAMES.join(", ")),
                )))
            }
        }
    }
    Ok(o)
}
