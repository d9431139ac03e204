//! `rockfrag_sampling` and `rockfrag_fragility` from Python: the population and the
//! fragility curves of one bridge.

use crate::convert::*;
use pyo3::prelude::*;
use rockfrag_study::commands::case::{CaseRequest, FragilityRequest, Values};
use rockfrag_study::outputs;
use std::path::PathBuf;

// ---------------------------------------------------------------------------------
// Population and fragility
// ---------------------------------------------------------------------------------

/// The Latin-hypercube population of pre-1971 California single-column box-girder
/// bridges (Table 1) with their derived properties, as `rockfrag sample --csv`.
/// `config`: a `PopulationConfig` RON file (None: the paper's); `n`, `seed` override it.
#[pyfunction]
#[pyo3(signature = (n = None, seed = None, config = None))]
pub(crate) fn sample_population<'py>(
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
pub(crate) fn pgv_arg(pgv: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<f64>> {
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
pub(crate) fn fragility<'py>(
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
        // The binary's request (`rockfrag fragility`), its defaults the Fig. 21 bridge's.
        let d = rockfrag_fragility::SampleCase::default();
        let case = CaseRequest {
            models: Some(models.to_string()),
            pgv: Values(pgv_arg(pgv)?),
            alpha,
            fr: fr.unwrap_or(d.fr_rad_s),
            omega_n: omega_n.unwrap_or(d.omega_n_rad_s),
            zeta: zeta.unwrap_or(d.zeta),
            omega_p: omega_p.unwrap_or(d.omega_p_rad_s),
            omega_v,
            cav2: cav2.unwrap_or(d.cav2_m_s),
            method: method.to_string(),
            samples,
            seed,
            independent_levels,
        };
        let req = FragilityRequest {
            case,
            bootstrap_cases: None,
            bootstrap: 0,
            bootstrap_seed: 0,
            bootstrap_reselect: false,
        };
        let curves = py.detach(|| req.run()).map_err(py_err)?;
        for w in &curves.printed.stderr {
            let msg = std::ffi::CString::new(w.as_str()).map_err(|e| value_err(e.to_string()))?;
            PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyUserWarning>(), &msg, 1)?;
        }
        frame_of_csv(py, &curves.printed.stdout)
    })
}
