//! `rockfrag_sampling` and `rockfrag_fragility` from Python: the population and the
//! fragility curves of one bridge.

use crate::convert::*;
use pyo3::prelude::*;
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
