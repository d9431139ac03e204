//! `rockfrag_motions` from Python: records, the embedded suite, intensity measures,
//! spectra, stochastic motions and the NGA-West2 models.

use crate::convert::*;
use numpy::PyArray1;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use rockfrag_motions::synth::{Fault, PulseChoice, Scenario, ScenarioCount, SynthModel, SynthOptions};
use rockfrag_motions::{
    ImOptions, IntensityMeasures, Record, ResponseSpectrum, STANDARD_GRAVITY_M_S2, SeriesUnit, SpectrumGrid,
};
use rockfrag_study::StudyError;
use rockfrag_study::outputs;
use serde_json::Value;
use std::borrow::Cow;
use std::path::PathBuf;

// ---------------------------------------------------------------------------------
// Records
// ---------------------------------------------------------------------------------

/// Metadata of a record of the embedded FEMA P695 suite.
#[derive(Debug, Clone)]
pub(crate) struct SuiteMeta {
    set: String,
    event: String,
    magnitude: f64,
    station: String,
}

/// A ground-acceleration record: `acc_g` (numpy, g), `dt` (s), `npts`, `name`, `header`.
#[pyclass(name = "Record", module = "rockfrag", frozen)]
#[derive(Debug)]
pub(crate) struct PyRecord {
    rec: Record,
    meta: Option<SuiteMeta>,
}

pub(crate) fn unit_name(u: SeriesUnit) -> &'static str {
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
pub(crate) fn read_record(path: PathBuf) -> PyResult<PyRecord> {
    guard(|| Ok(PyRecord { rec: rockfrag_motions::read_record(&path).map_err(py_err)?, meta: None }))
}

/// The 100 horizontal components of the FEMA P695 far-field and near-field sets
/// compiled into rockfrag, with their metadata in `header`.
#[pyfunction]
pub(crate) fn embedded_suite() -> PyResult<Vec<PyRecord>> {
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
pub(crate) fn ims<'py>(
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
pub(crate) fn spectrum<'py>(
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
pub(crate) fn synth<'py>(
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

/// The model, scenario and periods of `gmm` and `conditional_spectrum` (periods default
/// to the 22 of the ASK14 table).
#[allow(
    clippy::too_many_arguments,
    reason = "the keyword arguments of gmm and conditional_spectrum, checked in one place"
)]
pub(crate) fn gmm_inputs(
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
pub(crate) fn gmm<'py>(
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
pub(crate) fn conditional_spectrum<'py>(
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

/// A record from `acc_g`: a [`PyRecord`] (then `dt` must be None or its own), or an
/// array of accelerations in g with its step `dt`, s.
/// A record is borrowed, not copied.
pub(crate) fn record_arg<'a>(acc_g: &'a Bound<'_, PyAny>, dt: Option<f64>, name: &str) -> PyResult<Cow<'a, Record>> {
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
