//! What every binding shares: library errors as Python exceptions, the panic guard,
//! arrays in place, JSON and tables as pandas DataFrames.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{
    PyFileNotFoundError, PyImportError, PyOSError, PyPermissionError, PyRuntimeError, PyTypeError, PyValueError,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rockfrag_motions::MotionError;
use rockfrag_study::StudyError;
use serde_json::Value;
use std::panic::AssertUnwindSafe;
use std::path::Path;

// ---------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------

/// The operating-system error behind `e`, looking through the library errors that
/// forward their display (`#[error(transparent)]`) and so hide it from `source()`.
pub(crate) fn io_kind(e: &(dyn std::error::Error + 'static)) -> Option<std::io::ErrorKind> {
    let mut cur: Option<&(dyn std::error::Error + 'static)> = Some(e);
    while let Some(c) = cur {
        if let Some(io) = c.downcast_ref::<std::io::Error>() {
            return Some(io.kind());
        }
        if let Some(MotionError::Io { source, .. }) = c.downcast_ref::<MotionError>() {
            return Some(source.kind());
        }
        if let Some(s) = c.downcast_ref::<StudyError>() {
            match s {
                StudyError::Io(io) => return Some(io.kind()),
                StudyError::Motions(MotionError::Io { source, .. }) => return Some(source.kind()),
                _ => {}
            }
        }
        cur = c.source();
    }
    None
}

/// A library error as a Python exception: the whole chain in one message (as the
/// binary prints it), `OSError` (or its `FileNotFoundError` / `PermissionError`
/// subclass) when a file could not be read or written, `ValueError` otherwise.
pub(crate) fn py_err<E: std::error::Error + 'static>(e: E) -> PyErr {
    let mut msg = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        let s = c.to_string();
        if !msg.contains(&s) {
            msg.push_str(": ");
            msg.push_str(&s);
        }
        cur = c.source();
    }
    match io_kind(&e) {
        Some(std::io::ErrorKind::NotFound) => PyFileNotFoundError::new_err(msg),
        Some(std::io::ErrorKind::PermissionDenied) => PyPermissionError::new_err(msg),
        Some(_) => PyOSError::new_err(msg),
        None => PyValueError::new_err(msg),
    }
}

/// Runs `f`, turning a panic (a bug in rockfrag) into `RuntimeError` so that none
/// crosses into Python as PyO3's `PanicException` (a `BaseException`).
pub(crate) fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match std::panic::catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => {
            let what = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(PyRuntimeError::new_err(format!("rockfrag internal error (please report it): {what}")))
        }
    }
}

pub(crate) fn value_err(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

// ---------------------------------------------------------------------------------
// Arrays, JSON and tables
// ---------------------------------------------------------------------------------

/// Calls `f` with `obj` as a slice of f64: in place for a C-contiguous float64 1-D
/// array, otherwise after one conversion by numpy. `name` names the argument in errors.
pub(crate) fn with_slice<R>(obj: &Bound<'_, PyAny>, name: &str, f: impl FnOnce(&[f64]) -> PyResult<R>) -> PyResult<R> {
    if let Ok(a) = obj.cast::<PyArray1<f64>>() {
        let ro = a.readonly();
        if let Ok(s) = ro.as_slice() {
            return f(s);
        }
    }
    let np = obj.py().import("numpy")?;
    let arr = np.call_method1("asarray", (obj,)).map_err(|e| {
        PyTypeError::new_err(format!("{name} must be a 1-D array of real numbers: numpy cannot read it ({e})"))
    })?;
    let dtype = arr.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u" | "f") {
        return Err(PyTypeError::new_err(format!(
            "{name} must be an array of real numbers, got dtype {}",
            dtype.str()?
        )));
    }
    let ndim: usize = arr.getattr("ndim")?.extract()?;
    if ndim != 1 {
        return Err(value_err(format!("{name} must be one-dimensional, got shape {}", arr.getattr("shape")?.str()?)));
    }
    let arr = np.call_method1("ascontiguousarray", (arr, "float64"))?;
    let a = arr.cast::<PyArray1<f64>>()?;
    let ro = a.readonly();
    let s = ro.as_slice().map_err(|e| value_err(format!("{name}: {e}")))?;
    f(s)
}

/// A JSON value as a Python object (objects keep their key order).
pub(crate) fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_u64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(json_to_py(py, x)?)?;
            }
            l.into_any()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A Python object (dict, list, str, number, bool, None) as JSON, through `json.dumps`.
pub(crate) fn py_to_json(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Value> {
    let text: String = obj
        .py()
        .import("json")?
        .call_method1("dumps", (obj,))
        .map_err(|e| PyTypeError::new_err(format!("{what} must be JSON-like (dict, list, str, number): {e}")))?
        .extract()?;
    serde_json::from_str(&text).map_err(|e| value_err(format!("{what}: {e}")))
}

pub(crate) fn pandas(py: Python<'_>) -> PyResult<Bound<'_, PyModule>> {
    py.import("pandas")
        .map_err(|_| PyImportError::new_err("rockfrag returns tables as pandas DataFrames: pip install pandas"))
}

/// A DataFrame of CSV text as the binary prints it: every float exact, only empty
/// cells missing (a record named `NA`
/// stays a name).
pub(crate) fn frame_of_csv<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let buf = py.import("io")?.call_method1("StringIO", (text,))?;
    read_csv_frame(py, &buf)
}

pub(crate) fn read_csv_frame<'py>(py: Python<'py>, source: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let pd = pandas(py)?;
    let kw = PyDict::new(py);
    // pandas 3 parses floats exactly by default and deprecates the option; pandas 1-2
    // need it for the last bit.
    let version: String = pd.getattr("__version__")?.extract()?;
    if version.split('.').next().and_then(|m| m.parse::<u32>().ok()).is_some_and(|m| m < 3) {
        kw.set_item("float_precision", "round_trip")?;
    }
    kw.set_item("keep_default_na", false)?;
    kw.set_item("na_values", PyList::new(py, [""])?)?;
    pd.call_method("read_csv", (source,), Some(&kw))
}

pub(crate) fn array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

pub(crate) fn read_text(path: &Path) -> PyResult<String> {
    std::fs::read_to_string(path).map_err(|e| {
        py_err(StudyError::Context { context: format!("reading {}", path.display()), source: Box::new(e) })
    })
}

pub(crate) fn read_table<'py>(py: Python<'py>, path: &Path) -> PyResult<Bound<'py, PyAny>> {
    frame_of_csv(py, &read_text(path)?)
}
