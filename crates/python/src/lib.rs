//! `rockfrag` from Python: the library crates as a CPython extension module (PyO3,
//! stable ABI 3.9+), numpy arrays in and pandas DataFrames out.
//!
//! Every function calls the same library code as the `rockfrag` binary, and the
//! tables and dictionaries are the binary's own: the keys of `simulate --json` come from
//! `rockfrag_study::outputs::rocking_json`, the columns of `sample --csv` from
//! `rockfrag_study::outputs::population_csv`, and so on. A table reaches pandas as the
//! very CSV text the binary prints, so every number is the binary's to the last bit
//! (`float_precision="round_trip"` on pandas 1-2; pandas 3 parses exactly by default).
//!
//! Conventions:
//! - accelerations in g (as in AT2 files), SI everywhere else, units in the names;
//! - a float64, C-contiguous 1-D array is read in place; anything else array-like is
//!   converted once by numpy (a complex, string or object array, or one that is not
//!   1-D, is refused);
//! - errors are Python exceptions with rockfrag's messages: `FileNotFoundError` /
//!   `PermissionError` / `OSError` for files, `ValueError` for bad values, `TypeError`
//!   for arguments of the wrong kind; a Rust panic (a bug) becomes `RuntimeError`;
//! - long calls (`ims`, `spectrum`, `synth`, the simulations, `fragility`,
//!   `Study.run`) release the GIL, and rayon runs in parallel inside them.
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{
    PyFileNotFoundError, PyImportError, PyOSError, PyPermissionError, PyRuntimeError, PyTypeError, PyValueError,
    PyWarning,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use rockfrag_dynamics::{
    ColumnModel, ColumnOptions, FixedBaseColumn, Footing, GroundMotion, Hysteresis, ImpactRule, RockingBridge,
    RockingOptions,
};
use rockfrag_motions::synth::{Fault, PulseChoice, Scenario, ScenarioCount, SynthModel, SynthOptions};
use rockfrag_motions::{
    ImOptions, IntensityMeasures, MotionError, Record, ResponseSpectrum, STANDARD_GRAVITY_M_S2, SeriesUnit,
    SpectrumGrid,
};
use rockfrag_study::StudyError;
use rockfrag_study::outputs;
use serde_json::Value;
use std::borrow::Cow;
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

// ---------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------

/// The operating-system error behind `e`, looking through the library errors that
/// forward their display (`#[error(transparent)]`) and so hide it from `source()`.
fn io_kind(e: &(dyn std::error::Error + 'static)) -> Option<std::io::ErrorKind> {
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
fn py_err<E: std::error::Error + 'static>(e: E) -> PyErr {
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
fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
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

fn value_err(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

fn positive(x: f64, what: &str) -> PyResult<f64> {
    if x.is_finite() && x > 0.0 { Ok(x) } else { Err(value_err(format!("{what} must be positive, got {x}"))) }
}

// ---------------------------------------------------------------------------------
// Arrays, JSON and tables
// ---------------------------------------------------------------------------------

/// Calls `f` with `obj` as a slice of f64: in place for a C-contiguous float64 1-D
/// array, otherwise after one conversion by numpy. `name` names the argument in errors.
fn with_slice<R>(obj: &Bound<'_, PyAny>, name: &str, f: impl FnOnce(&[f64]) -> PyResult<R>) -> PyResult<R> {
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

/// A record from `acc_g`: a [`PyRecord`] (then `dt` must be None or its own), or an
/// array of accelerations in g with its step `dt`, s.
/// A record is borrowed, not copied.
fn record_arg<'a>(acc_g: &'a Bound<'_, PyAny>, dt: Option<f64>, name: &str) -> PyResult<Cow<'a, Record>> {
    if let Ok(r) = acc_g.cast::<PyRecord>() {
        let rec = &r.get().rec;
        if let Some(dt) = dt
            && dt != rec.dt_s()
        {
            return Err(value_err(format!(
                "dt = {dt} s disagrees with the record's own dt = {} s: leave dt out for a Record",
                rec.dt_s()
            )));
        }
        return Ok(Cow::Borrowed(rec));
    }
    let dt = dt.ok_or_else(|| PyTypeError::new_err(format!("{name} is an array: give its time step dt (s)")))?;
    with_slice(acc_g, name, |s| {
        Ok(Cow::Owned(Record::new(name, dt, s.iter().map(|a| a * STANDARD_GRAVITY_M_S2).collect()).map_err(py_err)?))
    })
}

/// A JSON value as a Python object (objects keep their key order).
fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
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
fn py_to_json(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Value> {
    let text: String = obj
        .py()
        .import("json")?
        .call_method1("dumps", (obj,))
        .map_err(|e| PyTypeError::new_err(format!("{what} must be JSON-like (dict, list, str, number): {e}")))?
        .extract()?;
    serde_json::from_str(&text).map_err(|e| value_err(format!("{what}: {e}")))
}

fn pandas(py: Python<'_>) -> PyResult<Bound<'_, PyModule>> {
    py.import("pandas")
        .map_err(|_| PyImportError::new_err("rockfrag returns tables as pandas DataFrames: pip install pandas"))
}

/// A DataFrame of CSV text as the binary prints it: every float exact, only empty
/// cells missing (a record named `NA`
/// stays a name).
fn frame_of_csv<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let buf = py.import("io")?.call_method1("StringIO", (text,))?;
    read_csv_frame(py, &buf)
}

fn read_csv_frame<'py>(py: Python<'py>, source: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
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

fn array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

// ---------------------------------------------------------------------------------
// Records
// ---------------------------------------------------------------------------------

/// Metadata of a record of the embedded FEMA P695 suite.
#[derive(Debug, Clone)]
struct SuiteMeta {
    set: String,
    event: String,
    magnitude: f64,
    station: String,
}

/// A ground-acceleration record: `acc_g` (numpy, g), `dt` (s), `npts`, `name`, `header`.
#[pyclass(name = "Record", module = "rockfrag", frozen)]
#[derive(Debug)]
struct PyRecord {
    rec: Record,
    meta: Option<SuiteMeta>,
}

fn unit_name(u: SeriesUnit) -> &'static str {
    match u {
        SeriesUnit::G => "g",
        SeriesUnit::CmPerS2 => "cm/s2",
        SeriesUnit::MPerS2 => "m/s2",
        SeriesUnit::CmPerS => "cm/s",
        SeriesUnit::MPerS => "m/s",
        SeriesUnit::Cm => "cm",
        SeriesUnit::M => "m",
    }
}

#[pymethods]
impl PyRecord {
    /// A record from accelerations in g sampled at `dt` seconds (at least 2 finite samples).
    #[staticmethod]
    #[pyo3(signature = (acc_g, dt, name = "array"))]
    fn from_array(acc_g: &Bound<'_, PyAny>, dt: f64, name: &str) -> PyResult<PyRecord> {
        guard(|| {
            let mut rec = record_arg(acc_g, Some(dt), "acc_g")?.into_owned();
            rec.name = name.to_string();
            Ok(PyRecord { rec, meta: None })
        })
    }

    /// Ground acceleration, g (a new float64 array on each access).
    #[getter]
    fn acc_g<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.rec.accel_m_s2().iter().map(|a| a / STANDARD_GRAVITY_M_S2).collect())
    }

    /// Ground acceleration, m/s^2 (as rockfrag holds it).
    #[getter]
    fn acc_m_s2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.rec.accel_m_s2().to_vec())
    }

    /// Time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.rec.dt_s()
    }

    /// Number of samples.
    #[getter]
    fn npts(&self) -> usize {
        self.rec.npts()
    }

    /// Duration (npts - 1) dt, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.rec.duration_s()
    }

    /// The record's name (its file name for a file).
    #[getter]
    fn name(&self) -> String {
        self.rec.name.clone()
    }

    /// Header metadata: `lines`, `event`, `station`, `component`, `unit`; for the
    /// embedded suite also `set` and `magnitude`.
    #[getter]
    fn header<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let h = &self.rec.header;
        let d = PyDict::new(py);
        d.set_item("lines", PyList::new(py, &h.lines)?)?;
        d.set_item("event", &h.event)?;
        d.set_item("station", &h.station)?;
        d.set_item("component", &h.component)?;
        d.set_item("unit", h.unit.map(unit_name))?;
        if let Some(m) = &self.meta {
            d.set_item("set", &m.set)?;
            d.set_item("event", &m.event)?;
            d.set_item("magnitude", m.magnitude)?;
            d.set_item("station", &m.station)?;
        }
        Ok(d)
    }

    /// The record scaled in amplitude by `factor` (> 0).
    fn scaled(&self, factor: f64) -> PyResult<PyRecord> {
        guard(|| Ok(PyRecord { rec: self.rec.scaled(factor).map_err(py_err)?, meta: self.meta.clone() }))
    }

    /// Writes the record as a PEER AT2 file (g, ten significant digits).
    #[pyo3(signature = (path, description = None))]
    fn write_at2(&self, path: PathBuf, description: Option<&str>) -> PyResult<()> {
        let text = self.rec.to_peer_at2(description.unwrap_or("written by rockfrag"));
        std::fs::write(&path, text).map_err(|e| {
            py_err(StudyError::Context { context: format!("writing {}", path.display()), source: Box::new(e) })
        })
    }

    fn __len__(&self) -> usize {
        self.rec.npts()
    }

    fn __repr__(&self) -> String {
        format!(
            "Record(name={:?}, npts={}, dt={} s, duration={:.3} s)",
            self.rec.name,
            self.rec.npts(),
            self.rec.dt_s(),
            self.rec.duration_s()
        )
    }
}

/// Reads a PEER record (AT2, optionally .gz).
#[pyfunction]
fn read_record(path: PathBuf) -> PyResult<PyRecord> {
    guard(|| Ok(PyRecord { rec: rockfrag_motions::read_record(&path).map_err(py_err)?, meta: None }))
}

/// The 100 horizontal components of the FEMA P695 far-field and near-field sets
/// compiled into rockfrag, with their metadata in `header`.
#[pyfunction]
fn embedded_suite() -> PyResult<Vec<PyRecord>> {
    guard(|| {
        Ok(rockfrag_motions::embedded_suite()
            .map_err(py_err)?
            .into_iter()
            .map(|r| PyRecord {
                rec: r.record,
                meta: Some(SuiteMeta { set: r.set, event: r.event, magnitude: r.magnitude, station: r.station }),
            })
            .collect())
    })
}

// ---------------------------------------------------------------------------------
// Intensity measures and spectra
// ---------------------------------------------------------------------------------

/// Every IM of the study, keyed as the columns of `rockfrag ims --csv` (without `file`).
#[pyfunction]
#[pyo3(signature = (acc_g, dt = None, threshold_g = 0.1))]
fn ims<'py>(
    py: Python<'py>,
    acc_g: &Bound<'py, PyAny>,
    dt: Option<f64>,
    threshold_g: f64,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let rec = record_arg(acc_g, dt, "acc_g")?;
        let opts = ImOptions { threshold_g, ..ImOptions::default() };
        let m = py.detach(|| IntensityMeasures::compute(&rec, &opts)).map_err(py_err)?;
        json_to_py(py, &Value::Object(outputs::ims_json(&m)))
    })
}

/// The linear elastic response spectrum (Nigam-Jennings, exact for piecewise-linear
/// excitation): `period_s`, `sd_m`, `psv_m_s`, `psa_g`. `periods` None: the study's
/// grid (200 periods log-spaced 0.05-5 s), as `rockfrag spectrum`.
#[pyfunction]
#[pyo3(signature = (acc_g, dt = None, periods = None, zeta = 0.05))]
fn spectrum<'py>(
    py: Python<'py>,
    acc_g: &Bound<'py, PyAny>,
    dt: Option<f64>,
    periods: Option<&Bound<'py, PyAny>>,
    zeta: f64,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let rec = record_arg(acc_g, dt, "acc_g")?;
        let periods = match periods {
            Some(p) => with_slice(p, "periods", |s| Ok(s.to_vec()))?,
            None => SpectrumGrid::study_default().periods_s().to_vec(),
        };
        let grid = SpectrumGrid::new(periods, zeta).map_err(py_err)?;
        let s = py.detach(|| ResponseSpectrum::compute(&rec, &grid));
        let d = PyDict::new(py);
        d.set_item("period_s", array(py, s.periods_s))?;
        d.set_item("sd_m", array(py, s.sd_m))?;
        d.set_item("psv_m_s", array(py, s.psv_m_s))?;
        d.set_item("psa_g", array(py, s.psa_m_s2.iter().map(|a| a / STANDARD_GRAVITY_M_S2).collect()))?;
        Ok(d)
    })
}

// ---------------------------------------------------------------------------------
// Stochastic motions
// ---------------------------------------------------------------------------------

/// `n` stochastic motions of one scenario, as `rockfrag synth`: the records and the
/// `motions.csv` table (scenario, sampled parameters, checks and every IM).
#[pyfunction]
#[pyo3(signature = (model, magnitude, rrup_km, vs30, n = 1, seed = 1, fault = "strike-slip", pulse = "auto",
                    dt = 0.005, ztor_km = 0.0, s_or_d_km = 0.0, theta_or_phi_deg = 0.0, calibrate = None))]
#[allow(
    clippy::too_many_arguments,
    reason = "a Python signature: every parameter is one keyword argument of the function"
)]
fn synth<'py>(
    py: Python<'py>,
    model: &str,
    magnitude: f64,
    rrup_km: f64,
    vs30: f64,
    n: usize,
    seed: u64,
    fault: &str,
    pulse: &str,
    dt: f64,
    ztor_km: f64,
    s_or_d_km: f64,
    theta_or_phi_deg: f64,
    calibrate: Option<&str>,
) -> PyResult<Bound<'py, PyTuple>> {
    guard(|| {
        let calibrate: Option<rockfrag_motions::gmm::Gmm> = calibrate.map(|g| g.parse()).transpose().map_err(py_err)?;
        if n == 0 {
            return Err(value_err("n must be at least 1"));
        }
        let model = SynthModel::parse(model)
            .ok_or_else(|| value_err(format!("model {model:?}: use far-field or near-fault")))?;
        let fault =
            Fault::parse(fault).ok_or_else(|| value_err(format!("fault {fault:?}: use strike-slip or reverse")))?;
        let pulse =
            PulseChoice::parse(pulse).ok_or_else(|| value_err(format!("pulse {pulse:?}: use auto, yes or no")))?;
        let scenario =
            Scenario { model, magnitude, rrup_km, vs30_m_s: vs30, fault, pulse, ztor_km, s_or_d_km, theta_or_phi_deg };
        scenario.validate().map_err(py_err)?;
        let rows = vec![ScenarioCount { scenario, count: n }];
        let opts = SynthOptions { dt_s: dt };
        let (motions, table) = py
            .detach(|| -> rockfrag_study::Result<_> {
                let motions = match calibrate {
                    None => rockfrag_study::motion_files::simulate_set(&rows, seed, &opts)?,
                    Some(g) => rockfrag_study::motion_files::simulate_set_calibrated(&rows, seed, &opts, g)?.0,
                };
                let table = rockfrag_study::motion_files::motions_csv(&motions)?;
                Ok((motions, table))
            })
            .map_err(py_err)?;
        let frame = frame_of_csv(py, &table)?;
        let records: Vec<PyRecord> = motions.into_iter().map(|m| PyRecord { rec: m.record, meta: None }).collect();
        PyTuple::new(py, [records.into_pyobject(py)?.into_any(), frame])
    })
}

// ---------------------------------------------------------------------------------
// Time-history analyses
// ---------------------------------------------------------------------------------

fn motion_of(acc_g: &Bound<'_, PyAny>, dt: Option<f64>, scale: f64) -> PyResult<GroundMotion> {
    let rec = record_arg(acc_g, dt, "acc_g")?.scaled(scale).map_err(py_err)?;
    GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec()).map_err(py_err)
}

fn required(x: Option<f64>, name: &str, unit: &str) -> PyResult<f64> {
    x.ok_or_else(|| PyTypeError::new_err(format!("missing {name} ({unit})")))
}

/// The 2-DOF flexible rocking bridge (Eqs. 1-4) under a record, as `rockfrag simulate
/// --json`; with `history=True` the dictionary also holds `history`, a DataFrame of
/// `t_s, u_m, theta_rad, u_dot_m_s, theta_dot_rad_s, pivot`.
#[pyfunction]
#[pyo3(signature = (acc_g, dt = None, omega_n = None, zeta = None, he = None, b = None, *, alpha = None,
                    size_r = None, impact_rule = "contact", scale = 1.0, history = false, column = "flexible",
                    tail_s = 30.0, footing_mass_ratio = 0.0, footing_inertia_ratio = None, footing_height = None))]
#[allow(
    clippy::too_many_arguments,
    reason = "a Python signature: every parameter is one keyword argument of the function"
)]
fn simulate_rocking<'py>(
    py: Python<'py>,
    acc_g: &Bound<'py, PyAny>,
    dt: Option<f64>,
    omega_n: Option<f64>,
    zeta: Option<f64>,
    he: Option<f64>,
    b: Option<f64>,
    alpha: Option<f64>,
    size_r: Option<f64>,
    impact_rule: &str,
    scale: f64,
    history: bool,
    column: &str,
    tail_s: f64,
    footing_mass_ratio: f64,
    footing_inertia_ratio: Option<f64>,
    footing_height: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let motion = motion_of(acc_g, dt, scale)?;
        let omega_n = required(omega_n, "omega_n", "rad/s")?;
        let zeta = required(zeta, "zeta", "damping ratio")?;
        let rule: ImpactRule = impact_rule.parse().map_err(|e| value_err(format!("impact_rule: {e}")))?;
        let column: ColumnModel = column.parse().map_err(|e| value_err(format!("column: {e}")))?;
        let bridge = match (he, b, alpha, size_r) {
            (Some(he), Some(b), None, None) => RockingBridge::from_he_b(omega_n, zeta, he, b),
            (None, None, Some(al), Some(r)) => RockingBridge::from_alpha_r(omega_n, zeta, al, r),
            _ => return Err(PyTypeError::new_err("give the bridge as he and b (m), or as alpha (rad) and size_r (m)")),
        }
        .map_err(py_err)?;
        let bridge = match (footing_mass_ratio, footing_inertia_ratio, footing_height) {
            (0.0, None, None) => bridge,
            (_, _, None) => return Err(value_err("a footing needs its height: give footing_height (m)")),
            (m, Some(i), Some(h)) => bridge.with_footing(Footing::new(m, i, h).map_err(py_err)?).map_err(py_err)?,
            (m, None, Some(h)) => {
                bridge.with_footing(Footing::block(m, bridge.b_m, h).map_err(py_err)?).map_err(py_err)?
            }
        };
        let opts = RockingOptions { impact_rule: rule, column, tail_s, record_history: history, ..Default::default() };
        let r = py.detach(|| rockfrag_dynamics::simulate_rocking(&bridge, &motion, &opts)).map_err(py_err)?;
        if r.coarse_sampling {
            let msg = format!(
                "the record's dt = {} s is coarser than T_n / 10 = {:.4} s; the column's response between samples is only as good as the linear interpolation of the record",
                motion.dt_s(),
                bridge.tn_s() / 10.0
            );
            PyErr::warn(py, &py.get_type::<PyWarning>(), &std::ffi::CString::new(msg)?, 1)?;
        }
        let out = json_to_py(py, &outputs::rocking_json(&r, rule))?;
        if history {
            let h = &r.history;
            let d = PyDict::new(py);
            d.set_item("t_s", array(py, h.iter().map(|p| p.t_s).collect()))?;
            d.set_item("u_m", array(py, h.iter().map(|p| p.u_m).collect()))?;
            d.set_item("theta_rad", array(py, h.iter().map(|p| p.theta_rad).collect()))?;
            d.set_item("u_dot_m_s", array(py, h.iter().map(|p| p.u_dot_m_s).collect()))?;
            d.set_item("theta_dot_rad_s", array(py, h.iter().map(|p| p.theta_dot_rad_s).collect()))?;
            d.set_item("pivot", PyArray1::from_vec(py, h.iter().map(|p| p.pivot).collect()))?;
            out.set_item("history", pandas(py)?.call_method1("DataFrame", (d,))?)?;
        }
        Ok(out)
    })
}

/// The as-built fixed-base column under a record, as `rockfrag simulate --fixed-base
/// --json`: `column="sdof"` (the nonlinear SDOF: omega_n, zeta, he, uy, post_yield,
/// hysteresis) or `column="fibre"` (the fibre beam-column with P-Delta: section, a
/// `ColumnSection` RON file, height_m, mass_kg, zeta, axial_load_kn, p_delta).
#[pyfunction]
#[pyo3(signature = (acc_g, dt = None, omega_n = None, zeta = None, he = None, uy = None, post_yield = None, *,
                    hysteresis = "bilinear", scale = 1.0, tail_s = 30.0, column = "sdof", section = None,
                    height_m = None, mass_kg = None, axial_load_kn = None, p_delta = true))]
#[allow(
    clippy::too_many_arguments,
    reason = "a Python signature: every parameter is one keyword argument of the function"
)]
fn simulate_fixed_base<'py>(
    py: Python<'py>,
    acc_g: &Bound<'py, PyAny>,
    dt: Option<f64>,
    omega_n: Option<f64>,
    zeta: Option<f64>,
    he: Option<f64>,
    uy: Option<f64>,
    post_yield: Option<f64>,
    hysteresis: &str,
    scale: f64,
    tail_s: f64,
    column: &str,
    section: Option<PathBuf>,
    height_m: Option<f64>,
    mass_kg: Option<f64>,
    axial_load_kn: Option<f64>,
    p_delta: bool,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let motion = motion_of(acc_g, dt, scale)?;
        let zeta = required(zeta, "zeta", "damping ratio")?;
        // As the binary: at most 10 s of free vibration after the motion.
        let tail = tail_s.min(10.0);
        match column {
            "sdof" => {
                let hysteresis: Hysteresis = hysteresis.parse().map_err(|e| value_err(format!("hysteresis: {e}")))?;
                let col = FixedBaseColumn::new(
                    required(omega_n, "omega_n", "rad/s")?,
                    zeta,
                    required(he, "he", "column height, m")?,
                    required(uy, "uy", "yield displacement, m")?,
                    required(post_yield, "post_yield", "post-yield stiffness ratio")?,
                    hysteresis,
                )
                .map_err(py_err)?;
                let r = py.detach(|| rockfrag_dynamics::simulate_fixed_base(&col, &motion, tail)).map_err(py_err)?;
                json_to_py(py, &outputs::fixed_base_json(&r))
            }
            "fibre" => {
                if omega_n.is_some() {
                    return Err(value_err(
                        "omega_n does not apply to column='fibre': w_n follows from the section after gravity",
                    ));
                }
                let path = section.ok_or_else(|| PyTypeError::new_err("column='fibre' needs section (a RON file)"))?;
                let sec = outputs::read_section(&path).map_err(py_err)?;
                let h = positive(required(height_m, "height_m", "m")?, "height_m")?;
                let m = positive(required(mass_kg, "mass_kg", "kg")?, "mass_kg")?;
                let p = match axial_load_kn {
                    Some(p) if p.is_finite() && p >= 0.0 => p * 1e3,
                    Some(p) => return Err(value_err(format!("axial_load_kn must be >= 0 (compression), got {p}"))),
                    None => m * STANDARD_GRAVITY_M_S2,
                };
                let fs = sec.fibre_section(rockfrag_sampling::FIBRE_LAYERS).map_err(py_err)?;
                let opts = ColumnOptions { p_delta, ..Default::default() };
                let r = py
                    .detach(|| rockfrag_dynamics::simulate_fibre_column(&fs, h, m, p, zeta, &motion, tail, opts))
                    .map_err(|e| {
                        py_err(StudyError::Context {
                            context: format!("fibre column of {}", path.display()),
                            source: Box::new(e),
                        })
                    })?;
                json_to_py(py, &outputs::fibre_json(&r, p, p_delta))
            }
            other => Err(value_err(format!("unknown as-built column {other:?} (sdof or fibre)"))),
        }
    })
}

// ---------------------------------------------------------------------------------
// Population and fragility
// ---------------------------------------------------------------------------------

/// The Latin-hypercube population of pre-1971 California single-column box-girder
/// bridges (Table 1) with their derived properties, as `rockfrag sample --csv`.
/// `config`: a `PopulationConfig` RON file (None: the paper's); `n`, `seed` override it.
#[pyfunction]
#[pyo3(signature = (n = None, seed = None, config = None))]
fn sample_population<'py>(
    py: Python<'py>,
    n: Option<usize>,
    seed: Option<u64>,
    config: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let mut cfg = outputs::load_population_config(config.as_deref()).map_err(py_err)?;
        if let Some(n) = n {
            cfg.n = n;
        }
        if let Some(s) = seed {
            cfg.seed = s;
        }
        cfg.validate().map_err(py_err)?;
        let csv = py
            .detach(|| -> rockfrag_study::Result<String> {
                outputs::population_csv(&rockfrag_sampling::sample_population(&cfg)?)
            })
            .map_err(py_err)?;
        frame_of_csv(py, &csv)
    })
}

/// PGV levels: None (0.02-2 m/s, 50 log-spaced), "FROM:TO:N", or an array of levels.
fn pgv_arg(pgv: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<f64>> {
    let spec = match pgv {
        None => "0.02:2.0:50".to_string(),
        Some(p) => match p.extract::<String>() {
            Ok(s) => s,
            Err(_) => return with_slice(p, "pgv", |s| Ok(s.to_vec())),
        },
    };
    let (a, b, n) = outputs::parse_range(&spec, "pgv").map_err(py_err)?;
    rockfrag_fragility::pgv_levels(a, b, n).map_err(py_err)
}

/// Fragility curves of one bridge by total probability (Eqs. 5-7), as `rockfrag
/// fragility --csv`. Bridge and motion parameters left None take the Fig. 21 values
/// (f_r 1.1 rad/s, omega_n 10 rad/s, zeta 4.5 %, omega_p 20 rad/s, omega_v 5 f_r,
/// CAV_2 3 m/s, alpha pi/15).
#[pyfunction]
#[pyo3(signature = (models = "study", alpha = None, pgv = None, *, fr = None, omega_n = None, zeta = None,
                    omega_p = None, omega_v = None, cav2 = None, method = "closed-form", samples = 1_000_000,
                    seed = 1, independent_levels = false))]
#[allow(
    clippy::too_many_arguments,
    reason = "a Python signature: every parameter is one keyword argument of the function"
)]
fn fragility<'py>(
    py: Python<'py>,
    models: &str,
    alpha: Option<f64>,
    pgv: Option<&Bound<'py, PyAny>>,
    fr: Option<f64>,
    omega_n: Option<f64>,
    zeta: Option<f64>,
    omega_p: Option<f64>,
    omega_v: Option<f64>,
    cav2: Option<f64>,
    method: &str,
    samples: usize,
    seed: u64,
    independent_levels: bool,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let set = outputs::load_models(models).map_err(py_err)?;
        if set.is_paper_as_printed() {
            let msg =
                std::ffi::CString::new(outputs::PAPER_AS_PRINTED_WARNING).map_err(|e| value_err(e.to_string()))?;
            PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyUserWarning>(), &msg, 1)?;
        }
        let d = rockfrag_fragility::SampleCase::default();
        let fr = fr.unwrap_or(d.fr_rad_s);
        let case = rockfrag_fragility::SampleCase {
            alpha_rad: alpha.unwrap_or(d.alpha_rad),
            fr_rad_s: fr,
            omega_n_rad_s: omega_n.unwrap_or(d.omega_n_rad_s),
            zeta: zeta.unwrap_or(d.zeta),
            omega_p_rad_s: omega_p.unwrap_or(d.omega_p_rad_s),
            omega_v_rad_s: omega_v.unwrap_or(5.0 * fr),
            cav2_m_s: cav2.unwrap_or(d.cav2_m_s),
        };
        let method = match method {
            "closed-form" => rockfrag_fragility::Method::ClosedForm,
            "monte-carlo" if samples == 0 => return Err(value_err("samples must be at least 1")),
            "monte-carlo" => rockfrag_fragility::Method::MonteCarlo { samples, seed, common: !independent_levels },
            other => return Err(value_err(format!("method {other:?}: use closed-form or monte-carlo"))),
        };
        let pgvs = pgv_arg(pgv)?;
        let caps = rockfrag_fragility::Capacities::default();
        let csv = py
            .detach(|| -> rockfrag_study::Result<String> {
                outputs::curves_csv(&rockfrag_fragility::fragility_curves(&set, &caps, &case, &pgvs, method)?)
            })
            .map_err(py_err)?;
        frame_of_csv(py, &csv)
    })
}

/// The model, scenario and periods of `gmm` and `conditional_spectrum` (periods default
/// to the 22 of the ASK14 table).
#[allow(
    clippy::too_many_arguments,
    reason = "the keyword arguments of gmm and conditional_spectrum, checked in one place"
)]
fn gmm_inputs(
    model: &str,
    magnitude: f64,
    rrup_km: f64,
    vs30: f64,
    periods: Option<Vec<f64>>,
    rjb_km: Option<f64>,
    rx_km: Option<f64>,
    ztor_km: f64,
    dip_deg: f64,
    fault: &str,
) -> PyResult<(rockfrag_motions::gmm::Gmm, rockfrag_motions::gmm::GmmScenario, Vec<f64>)> {
    let scenario = rockfrag_motions::gmm::GmmScenario {
        magnitude,
        rrup_km,
        rjb_km: rjb_km.unwrap_or(rrup_km),
        rx_km: rx_km.unwrap_or(rrup_km),
        vs30_m_s: vs30,
        ztor_km,
        dip_deg,
        mechanism: fault.parse().map_err(py_err)?,
    };
    Ok((
        model.parse().map_err(py_err)?,
        scenario,
        periods.unwrap_or_else(|| rockfrag_motions::gmm::COMMON_PERIODS_S.to_vec()),
    ))
}

/// Median and ln standard deviation of PGA (g), PGV (m/s) and PSA (g) from an NGA-West2
/// model (`bssa14`, `ask14`), as `rockfrag gmm --csv`.
#[pyfunction]
#[pyo3(signature = (model, magnitude, rrup_km, vs30, periods = None, *, rjb_km = None, rx_km = None,
                    ztor_km = 0.0, dip_deg = 90.0, fault = "strike-slip"))]
#[allow(
    clippy::too_many_arguments,
    reason = "a Python signature: every parameter is one keyword argument of the function"
)]
fn gmm<'py>(
    py: Python<'py>,
    model: &str,
    magnitude: f64,
    rrup_km: f64,
    vs30: f64,
    periods: Option<Vec<f64>>,
    rjb_km: Option<f64>,
    rx_km: Option<f64>,
    ztor_km: f64,
    dip_deg: f64,
    fault: &str,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let (g, s, periods) =
            gmm_inputs(model, magnitude, rrup_km, vs30, periods, rjb_km, rx_km, ztor_km, dip_deg, fault)?;
        frame_of_csv(py, &outputs::gmm_csv(g, &s, &periods).map_err(py_err)?)
    })
}

/// The conditional mean spectrum and its standard deviation (Baker 2011) given epsilon
/// at the conditioning period, as a frame `period_s, mean_ln_sa_g, sd_ln_sa` (the
/// target-spectrum format of `rockfrag select`).
#[pyfunction]
#[pyo3(signature = (model, magnitude, rrup_km, vs30, conditioning_period, epsilon = 0.0, periods = None, *,
                    rjb_km = None, rx_km = None, ztor_km = 0.0, dip_deg = 90.0, fault = "strike-slip"))]
#[allow(
    clippy::too_many_arguments,
    reason = "a Python signature: every parameter is one keyword argument of the function"
)]
fn conditional_spectrum<'py>(
    py: Python<'py>,
    model: &str,
    magnitude: f64,
    rrup_km: f64,
    vs30: f64,
    conditioning_period: f64,
    epsilon: f64,
    periods: Option<Vec<f64>>,
    rjb_km: Option<f64>,
    rx_km: Option<f64>,
    ztor_km: f64,
    dip_deg: f64,
    fault: &str,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let (g, s, periods) =
            gmm_inputs(model, magnitude, rrup_km, vs30, periods, rjb_km, rx_km, ztor_km, dip_deg, fault)?;
        let t = rockfrag_motions::gmm::conditional_spectrum(g, &s, conditioning_period, epsilon, &periods)
            .map_err(py_err)?;
        frame_of_csv(py, &outputs::spectrum_target_csv(&t).map_err(py_err)?)
    })
}

// ---------------------------------------------------------------------------------
// Whole studies
// ---------------------------------------------------------------------------------

/// Merges `user` into `base` (objects key by key; an unknown key is refused with the
/// valid ones).
fn merge_json(base: &mut Value, user: Value, path: &str) -> PyResult<()> {
    match (base, user) {
        (Value::Object(b), Value::Object(u)) => {
            for (k, v) in u {
                let here = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
                match b.get_mut(&k) {
                    Some(slot) => {
                        if slot.is_object() && v.is_object() {
                            merge_json(slot, v, &here)?
                        } else {
                            *slot = v
                        }
                    }
                    None => {
                        let keys: Vec<&str> = b.keys().map(String::as_str).collect();
                        let hint = match rockfrag_config::nearest(&k, &keys) {
                            Some(n) => format!("did you mean {n:?}? "),
                            None => String::new(),
                        };
                        return Err(value_err(format!(
                            "unknown configuration key {here:?}: {hint}(known: {})",
                            keys.join(", ")
                        )));
                    }
                }
            }
            Ok(())
        }
        (b, u) => {
            *b = u;
            Ok(())
        }
    }
}

/// The study of the paper as a library call: `Study(config)` with config None (the
/// default study), a path to a RON file, or a dict of the fields to change in the
/// default (the keys of `rockfrag study --print-default-config`).
#[pyclass(name = "Study", module = "rockfrag")]
#[derive(Debug)]
struct PyStudy {
    cfg: rockfrag_study::StudyConfig,
}

/// Progress on stderr, one line at every tenth of a stage (no Python call: the study
/// runs without the GIL).
#[derive(Debug, Default)]
struct StderrProgress {
    shown: bool,
    total: AtomicU64,
    done: AtomicU64,
}

impl rockfrag_study::Progress for StderrProgress {
    fn start(&self, stage: &str, total: u64) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(0, Ordering::Relaxed);
        if self.shown {
            eprintln!("rockfrag: {stage}: {total} cases");
        }
    }
    fn inc(&self, n: u64) {
        let before = self.done.fetch_add(n, Ordering::Relaxed);
        let total = self.total.load(Ordering::Relaxed).max(1);
        let (a, b) = (before * 10 / total, (before + n) * 10 / total);
        if self.shown && b > a {
            eprintln!("rockfrag: {} of {total} cases done", before + n);
        }
    }
    fn finish(&self) {}
}

#[pymethods]
impl PyStudy {
    #[new]
    #[pyo3(signature = (config = None))]
    fn new(config: Option<&Bound<'_, PyAny>>) -> PyResult<PyStudy> {
        guard(|| {
            let cfg = match config {
                None => rockfrag_study::StudyConfig::default_study(),
                Some(c) if c.is_instance_of::<PyDict>() => {
                    let mut base = serde_json::to_value(rockfrag_study::StudyConfig::default_study())
                        .map_err(|e| value_err(e.to_string()))?;
                    merge_json(&mut base, py_to_json(c, "config")?, "")?;
                    let cfg: rockfrag_study::StudyConfig =
                        serde_json::from_value(base).map_err(|e| value_err(format!("config: {e}")))?;
                    // Through RON so that the configuration is checked as a file is.
                    let ron = rockfrag_study::config_ron(&cfg).map_err(py_err)?;
                    rockfrag_study::StudyConfig::from_ron(&ron, "config").map_err(py_err)?
                }
                Some(c) => {
                    let path: PathBuf = c
                        .extract()
                        .map_err(|_| PyTypeError::new_err("config must be None, a path to a RON file or a dict"))?;
                    rockfrag_study::StudyConfig::load(Some(&path)).map_err(py_err)?
                }
            };
            Ok(PyStudy { cfg })
        })
    }

    /// The resolved configuration as a dict.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &serde_json::to_value(&self.cfg).map_err(|e| value_err(e.to_string()))?)
    }

    /// The resolved configuration as RON (what `study_config.ron` holds).
    fn to_ron(&self) -> PyResult<String> {
        rockfrag_study::config_ron(&self.cfg).map_err(py_err)
    }

    /// Runs the whole study into `out_dir` (as `rockfrag study --out`): the population,
    /// motion set and design, every time-history analysis into `cases.csv`, then
    /// learning, the analyses, the figures and `report.md` (unless `cases_only`).
    #[pyo3(signature = (out_dir, progress = true, resume = false, keep_going = false, cases_only = false, overwrite = false))]
    #[allow(
        clippy::too_many_arguments,
        reason = "a Python signature: every parameter is one keyword argument of the function"
    )]
    fn run(
        &self,
        py: Python<'_>,
        out_dir: PathBuf,
        progress: bool,
        resume: bool,
        keep_going: bool,
        cases_only: bool,
        overwrite: bool,
    ) -> PyResult<PyStudyResult> {
        guard(|| {
            let opts = rockfrag_study::StudyOptions { resume, keep_going, cases_only, ..Default::default() };
            let bar = StderrProgress { shown: progress, ..Default::default() };
            let study = rockfrag_study::Study::new(self.cfg.clone()).overwrite(overwrite);
            let outcome = py.detach(|| study.run(&out_dir, opts, &rockfrag_report::Report, &bar)).map_err(py_err)?;
            Ok(PyStudyResult { out_dir, cases_only, failures: outcome.failures, n_cases: outcome.cases })
        })
    }

    fn __repr__(&self) -> String {
        format!("Study(n_bridges={}, motions={:?})", self.cfg.n_bridges, self.cfg.motion_source())
    }
}

/// A study written to `out_dir`: `cases`, `motions` (DataFrames), `summary` (dict, None
/// with `cases_only`), `report_path`, `failures`.
#[pyclass(name = "StudyResult", module = "rockfrag", frozen)]
#[derive(Debug)]
struct PyStudyResult {
    out_dir: PathBuf,
    cases_only: bool,
    failures: usize,
    n_cases: usize,
}

#[pymethods]
impl PyStudyResult {
    /// The study directory.
    #[getter]
    fn out_dir(&self) -> PathBuf {
        self.out_dir.clone()
    }

    /// Analyses that failed (their rows carry the status).
    #[getter]
    fn failures(&self) -> usize {
        self.failures
    }

    /// The cases table (`cases.csv`) as a DataFrame.
    #[getter]
    fn cases<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        read_cases(py, self.out_dir.join("cases.csv"))
    }

    /// The motion set with its IMs (`motions.csv`) as a DataFrame.
    #[getter]
    fn motions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        read_table(py, &self.out_dir.join("motions.csv"))
    }

    /// `summary.json` as a dict (None when the run stopped at the cases table).
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        if self.cases_only {
            return Ok(py.None().into_bound(py));
        }
        let path = self.out_dir.join("summary.json");
        let text = read_text(&path)?;
        // Python's own parser: every float exactly as written.
        py.import("json")?.call_method1("loads", (text,))
    }

    /// `report.md` (None when the run stopped at the cases table).
    #[getter]
    fn report_path(&self) -> Option<PathBuf> {
        (!self.cases_only).then(|| self.out_dir.join("report.md"))
    }

    fn __repr__(&self) -> String {
        format!("StudyResult(out_dir={:?}, cases={}, failures={})", self.out_dir, self.n_cases, self.failures)
    }
}

fn read_text(path: &Path) -> PyResult<String> {
    std::fs::read_to_string(path).map_err(|e| {
        py_err(StudyError::Context { context: format!("reading {}", path.display()), source: Box::new(e) })
    })
}

fn read_table<'py>(py: Python<'py>, path: &Path) -> PyResult<Bound<'py, PyAny>> {
    frame_of_csv(py, &read_text(path)?)
}

/// A study's cases table (`cases.csv`, or `cases.parquet` through pandas and pyarrow)
/// as a DataFrame. A CSV is first read by rockfrag's typed table, so a malformed cell
/// is refused with its line and column.
#[pyfunction]
fn read_cases<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("parquet")) {
            if !path.exists() {
                return Err(PyFileNotFoundError::new_err(format!("{}: no such file", path.display())));
            }
            return pandas(py)?.call_method1("read_parquet", (path,));
        }
        let p = path.clone();
        py.detach(|| rockfrag_study::table::Table::read(&p)).map_err(py_err)?;
        read_table(py, &path)
    })
}

/// `rockfrag assess` (direct multiple-stripe analysis of one bridge as built and rocking
/// across alpha) into `out_dir`, with the binary's files and report; returns
/// `decision.json` as a dict. Every argument is the flag of the same name.
#[pyfunction]
#[pyo3(signature = (
    out_dir, bridge = "fig21", motions = "fema-p695", records = None, stripes = "pgv:0.1:2.0:10",
    alphas = "pi/30:pi/8:8", impact_rule = "contact", asbuilt = "fibre", integration = "hinge",
    models = None, hazard = "example", bootstrap = 500, seed = 1, export = Vec::new(),
    scale_min = 0.2, scale_max = 5.0, population = None, massless_footing = false,
    tolerance = rockfrag_fragility::DEFAULT_DECISION_TOLERANCE
))]
#[allow(
    clippy::too_many_arguments,
    reason = "a Python signature: every parameter is one keyword argument of the function"
)]
fn assess<'py>(
    py: Python<'py>,
    out_dir: PathBuf,
    bridge: &str,
    motions: &str,
    records: Option<usize>,
    stripes: &str,
    alphas: &str,
    impact_rule: &str,
    asbuilt: &str,
    integration: &str,
    models: Option<String>,
    hazard: &str,
    bootstrap: usize,
    seed: u64,
    export: Vec<String>,
    scale_min: f64,
    scale_max: f64,
    population: Option<String>,
    massless_footing: bool,
    tolerance: f64,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let req = rockfrag_study::assess::request::AssessRequest {
            bridge: bridge.into(),
            population,
            motions: motions.into(),
            records,
            stripes: stripes.into(),
            scale_min,
            scale_max,
            alphas: alphas.into(),
            impact_rule: impact_rule.into(),
            asbuilt: asbuilt.into(),
            integration: integration.into(),
            models,
            hazard: hazard.into(),
            bootstrap,
            seed,
            massless_footing,
            export,
            tolerance,
        };
        let out = out_dir.clone();
        py.detach(move || -> Result<(), StudyError> {
            let p = req.prepare()?;
            let a = rockfrag_study::assess::assess(
                p.bridge,
                &p.motions,
                &p.records,
                &p.ims,
                &p.options,
                p.models.as_ref(),
                &|| {},
            )?;
            rockfrag_study::assess::output::write(&a, &out, &p.exports)?;
            rockfrag_report::assess::write(&a, &out)?;
            Ok(())
        })
        .map_err(py_err)?;
        let text = read_text(&out_dir.join("decision.json"))?;
        py.import("json")?.call_method1("loads", (text,))
    })
}

/// The request of a portfolio run from keyword arguments (the flags of the same names).
#[allow(clippy::too_many_arguments, reason = "one keyword argument per flag of the command line")]
fn portfolio_request(
    inventory: PathBuf,
    rupture: Option<PathBuf>,
    fragility: Vec<PathBuf>,
    gmm: &str,
    correlation: &str,
    vs30_clustering: bool,
    truncation: Option<f64>,
    fields: usize,
    seed: u64,
    cluster_km: &str,
    retrofit: Option<PathBuf>,
    vs30: Option<f64>,
    taxonomy: Option<String>,
    cost_ratios: Option<Vec<f64>>,
    write_fields: bool,
) -> rockfrag_portfolio::request::ScenarioRequest {
    rockfrag_portfolio::request::ScenarioRequest {
        inventory,
        rupture: rupture.unwrap_or_default(),
        fragility,
        gmm: gmm.into(),
        correlation: correlation.into(),
        vs30_clustering,
        truncation: truncation.map(|k| k.to_string()).unwrap_or_else(|| "none".into()),
        fields,
        seed,
        cluster_km: cluster_km.into(),
        retrofit,
        vs30_m_s: vs30,
        taxonomy,
        cost_ratios,
        write_fields,
        base_dir: None,
    }
}

/// `rockfrag portfolio scenario` into `out_dir` (the binary's files); returns
/// `summary.json` as a dict. `fragility` is a list of NRML or pelicun files; every other
/// argument is the flag of the same name (`truncation=None`: untruncated). Bad input
/// raises ValueError (or FileNotFoundError) before any field, with nothing written.
#[pyfunction]
#[pyo3(signature = (
    out_dir, inventory, rupture, fragility, gmm = "bssa14", correlation = "jb2009", vs30_clustering = false,
    truncation = None, fields = 10_000, seed = 42, cluster_km = "auto", retrofit = None, vs30 = None,
    taxonomy = None, cost_ratios = None, write_fields = false
))]
#[allow(clippy::too_many_arguments, reason = "a Python signature: every parameter is one keyword argument")]
fn portfolio_scenario<'py>(
    py: Python<'py>,
    out_dir: PathBuf,
    inventory: PathBuf,
    rupture: PathBuf,
    fragility: Vec<PathBuf>,
    gmm: &str,
    correlation: &str,
    vs30_clustering: bool,
    truncation: Option<f64>,
    fields: usize,
    seed: u64,
    cluster_km: &str,
    retrofit: Option<PathBuf>,
    vs30: Option<f64>,
    taxonomy: Option<String>,
    cost_ratios: Option<Vec<f64>>,
    write_fields: bool,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let req = portfolio_request(
            inventory,
            Some(rupture),
            fragility,
            gmm,
            correlation,
            vs30_clustering,
            truncation,
            fields,
            seed,
            cluster_km,
            retrofit,
            vs30,
            taxonomy,
            cost_ratios,
            write_fields,
        );
        let out = out_dir.clone();
        py.detach(move || rockfrag_portfolio::request::run_scenario(&req, &out, &|_| {}).map(|_| ()))
            .map_err(py_err)?;
        let text = read_text(&out_dir.join("summary.json"))?;
        py.import("json")?.call_method1("loads", (text,))
    })
}

/// `rockfrag portfolio risk` into `out_dir`; returns `risk_summary.json` as a dict.
#[pyfunction]
#[pyo3(signature = (
    out_dir, ruptures, inventory, fragility, gmm = "bssa14", correlation = "jb2009", vs30_clustering = false,
    truncation = None, fields = 10_000, seed = 42, cluster_km = "auto", retrofit = None, vs30 = None,
    taxonomy = None, cost_ratios = None
))]
#[allow(clippy::too_many_arguments, reason = "a Python signature: every parameter is one keyword argument")]
fn portfolio_risk<'py>(
    py: Python<'py>,
    out_dir: PathBuf,
    ruptures: PathBuf,
    inventory: PathBuf,
    fragility: Vec<PathBuf>,
    gmm: &str,
    correlation: &str,
    vs30_clustering: bool,
    truncation: Option<f64>,
    fields: usize,
    seed: u64,
    cluster_km: &str,
    retrofit: Option<PathBuf>,
    vs30: Option<f64>,
    taxonomy: Option<String>,
    cost_ratios: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let req = portfolio_request(
            inventory,
            None,
            fragility,
            gmm,
            correlation,
            vs30_clustering,
            truncation,
            fields,
            seed,
            cluster_km,
            retrofit,
            vs30,
            taxonomy,
            cost_ratios,
            false,
        );
        let out = out_dir.clone();
        py.detach(move || rockfrag_portfolio::request::run_risk(&req, &ruptures, &out, &|_| {}).map(|_| ()))
            .map_err(py_err)?;
        let text = read_text(&out_dir.join("risk_summary.json"))?;
        py.import("json")?.call_method1("loads", (text,))
    })
}

/// Panics with `message`: the test hook of the panic guard (a panic must reach
/// Python as `RuntimeError`, never as PyO3's `PanicException`).
#[pyfunction]
fn _panic(message: &str) -> PyResult<()> {
    guard(|| panic!("{message}"))
}

/// The Python module `rockfrag`.
#[pymodule]
fn rockfrag(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<PyRecord>()?;
    m.add_class::<PyStudy>()?;
    m.add_class::<PyStudyResult>()?;
    m.add_function(wrap_pyfunction!(read_record, m)?)?;
    m.add_function(wrap_pyfunction!(embedded_suite, m)?)?;
    m.add_function(wrap_pyfunction!(ims, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(synth, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_rocking, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_fixed_base, m)?)?;
    m.add_function(wrap_pyfunction!(sample_population, m)?)?;
    m.add_function(wrap_pyfunction!(fragility, m)?)?;
    m.add_function(wrap_pyfunction!(gmm, m)?)?;
    m.add_function(wrap_pyfunction!(conditional_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(read_cases, m)?)?;
    m.add_function(wrap_pyfunction!(assess, m)?)?;
    m.add_function(wrap_pyfunction!(portfolio_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(portfolio_risk, m)?)?;
    m.add_function(wrap_pyfunction!(_panic, m)?)?;
    Ok(())
}
