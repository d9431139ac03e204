//! `rockfrag assess` from Python.

use crate::convert::*;
use pyo3::prelude::*;
use rockfrag_study::StudyError;
use std::path::PathBuf;

/// `rockfrag assess` (direct multiple-stripe analysis of one bridge as built and rocking
/// across alpha) into `out_dir`, with the binary's files and report; returns
/// `decision.json` as a dict. Every argument is the flag of the same name (`overwrite`:
/// replace another run's results in `out_dir`, refused otherwise); `site` with
/// `rupture` gives a site's own stripes (`rockfrag assess --site`, its files and
/// `site.json` beside the others).
#[pyfunction]
#[pyo3(signature = (
    out_dir, bridge = "fig21", motions = "fema-p695", records = None, stripes = "pgv:0.1:2.0:10",
    alphas = "pi/30:pi/8:8", impact_rule = "contact", asbuilt = "fibre", integration = "hinge",
    rocking_column = "hysteretic", models = None, hazard = "example", bootstrap = 500, seed = 1, export = Vec::new(),
    scale_min = 0.2, scale_max = 5.0, population = None, massless_footing = false,
    tolerance = rockfrag_fragility::DEFAULT_DECISION_TOLERANCE, overwrite = false, strict = false,
    site = None, rupture = None, ruptures = None, gmm = "bssa14", per_stripe = 40, site_scale_min = 0.5,
    site_scale_max = 2.0, site_compare = "fema-p695,paper-like"
))]
#[allow(
    clippy::too_many_arguments,
    reason = "a Python signature: every parameter is one keyword argument of the function"
)]
pub(crate) fn assess<'py>(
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
    rocking_column: &str,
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
    overwrite: bool,
    strict: bool,
    site: Option<String>,
    rupture: Option<String>,
    ruptures: Option<String>,
    gmm: &str,
    per_stripe: usize,
    site_scale_min: f64,
    site_scale_max: f64,
    site_compare: &str,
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
            rocking_column: rocking_column.into(),
            models,
            hazard: hazard.into(),
            bootstrap,
            seed,
            massless_footing,
            export,
            tolerance,
            strict,
            site: rockfrag_study::assess::site::SiteFlags {
                site,
                rupture,
                ruptures,
                gmm: gmm.into(),
                per_stripe,
                site_scale_min,
                site_scale_max,
                site_compare: site_compare.into(),
            },
        };
        let out = out_dir.clone();
        py.detach(move || -> Result<(), StudyError> {
            let p = req.prepare()?;
            for w in &p.warnings {
                eprintln!("rockfrag: warning: {w}");
            }
            req.run_into(p, &out, overwrite, &|| {}, &rockfrag_report::assess::write)?;
            Ok(())
        })
        .map_err(py_err)?;
        let text = read_text(&out_dir.join("decision.json"))?;
        py.import("json")?.call_method1("loads", (text,))
    })
}
