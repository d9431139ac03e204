//! `rockfrag_portfolio` from Python: scenario damage and annual risk.

use crate::convert::*;
use pyo3::prelude::*;
use std::path::PathBuf;

/// The request of a portfolio run from keyword arguments (the flags of the same names).
#[allow(clippy::too_many_arguments, reason = "one keyword argument per flag of the command line")]
pub(crate) fn portfolio_request(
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
/// raises ValueError (or FileNotFoundError) before any field, with nothing written;
/// another run's `out_dir` raises unless `overwrite` (the binary's `--overwrite`).
#[pyfunction]
#[pyo3(signature = (
    out_dir, inventory, rupture, fragility, gmm = "bssa14", correlation = "jb2009", vs30_clustering = false,
    truncation = None, fields = 10_000, seed = 42, cluster_km = "auto", retrofit = None, vs30 = None,
    taxonomy = None, cost_ratios = None, write_fields = false, overwrite = false
))]
#[allow(clippy::too_many_arguments, reason = "a Python signature: every parameter is one keyword argument")]
pub(crate) fn portfolio_scenario<'py>(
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
    overwrite: bool,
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
        py.detach(move || rockfrag_portfolio::request::run_scenario(&req, &out, overwrite, &|_| {}).map(|_| ()))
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
    taxonomy = None, cost_ratios = None, overwrite = false
))]
#[allow(clippy::too_many_arguments, reason = "a Python signature: every parameter is one keyword argument")]
pub(crate) fn portfolio_risk<'py>(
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
    overwrite: bool,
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
        py.detach(move || rockfrag_portfolio::request::run_risk(&req, &ruptures, &out, overwrite, &|_| {}).map(|_| ()))
            .map_err(py_err)?;
        let text = read_text(&out_dir.join("risk_summary.json"))?;
        py.import("json")?.call_method1("loads", (text,))
    })
}
