//! `rockfrag_dynamics` from Python: the rocking bridge and the as-built column under a
//! record.

use crate::convert::*;
use crate::motions::record_arg;
use numpy::PyArray1;
use pyo3::exceptions::{PyTypeError, PyWarning};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rockfrag_dynamics::GroundMotion;
use rockfrag_study::commands::simulate::{SimulateRequest, Simulated};
use std::path::PathBuf;

// ---------------------------------------------------------------------------------
// Time-history analyses
// ---------------------------------------------------------------------------------

pub(crate) fn motion_of(acc_g: &Bound<'_, PyAny>, dt: Option<f64>, scale: f64) -> PyResult<GroundMotion> {
    let rec = record_arg(acc_g, dt, "acc_g")?.scaled(scale).map_err(py_err)?;
    GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec()).map_err(py_err)
}

pub(crate) fn required(x: Option<f64>, name: &str, unit: &str) -> PyResult<f64> {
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
pub(crate) fn simulate_rocking<'py>(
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
        if !matches!((he, b, alpha, size_r), (Some(_), Some(_), None, None) | (None, None, Some(_), Some(_))) {
            return Err(PyTypeError::new_err("give the bridge as he and b (m), or as alpha (rad) and size_r (m)"));
        }
        let req = SimulateRequest {
            impact_rule: impact_rule.parse().map_err(|e| value_err(format!("impact_rule: {e}")))?,
            column: Some(column.to_string()),
            tail: tail_s,
            he,
            b,
            alpha,
            size_r,
            footing_mass_ratio,
            footing_inertia_ratio,
            footing_height,
            ..SimulateRequest::new(Some(omega_n), zeta)
        };
        let sim = py.detach(|| req.analyse(&motion, history)).map_err(py_err)?;
        if let Some(msg) = sim.coarse_warning(&motion) {
            PyErr::warn(py, &py.get_type::<PyWarning>(), &std::ffi::CString::new(msg)?, 1)?;
        }
        let out = json_to_py(py, &sim.json())?;
        if let (true, Simulated::Rocking { response, .. }) = (history, &sim) {
            let h = &response.history;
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
pub(crate) fn simulate_fixed_base<'py>(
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
        // The binary's analysis (at most 10 s of free vibration after the motion); the
        // missing values are named here with their units, as TypeErrors.
        let req = match column {
            "sdof" => SimulateRequest {
                he: Some(required(he, "he", "column height, m")?),
                uy: Some(required(uy, "uy", "yield displacement, m")?),
                post_yield: Some(required(post_yield, "post_yield", "post-yield stiffness ratio")?),
                hysteresis: hysteresis.parse().map_err(|e| value_err(format!("hysteresis: {e}")))?,
                ..SimulateRequest::new(Some(required(omega_n, "omega_n", "rad/s")?), zeta)
            },
            "fibre" => SimulateRequest {
                section: Some(
                    section.ok_or_else(|| PyTypeError::new_err("column='fibre' needs section (a RON file)"))?,
                ),
                height_m: Some(required(height_m, "height_m", "m")?),
                mass_kg: Some(required(mass_kg, "mass_kg", "kg")?),
                axial_load_kn,
                no_p_delta: !p_delta,
                ..SimulateRequest::new(omega_n, zeta)
            },
            other => return Err(value_err(format!("unknown as-built column {other:?} (sdof or fibre)"))),
        };
        let req = SimulateRequest { column: Some(column.to_string()), fixed_base: true, tail: tail_s, ..req };
        let sim = py.detach(|| req.analyse(&motion, false)).map_err(py_err)?;
        json_to_py(py, &sim.json())
    })
}
