//! `rockfrag_study` from Python: whole studies and their results.

use crate::convert::*;
use pyo3::exceptions::{PyFileNotFoundError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::Value;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

// ---------------------------------------------------------------------------------
// Whole studies
// ---------------------------------------------------------------------------------

/// Merges `user` into `base` (objects key by key; an unknown key is refused with the
/// valid ones).
pub(crate) fn merge_json(base: &mut Value, user: Value, path: &str) -> PyResult<()> {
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
pub(crate) struct PyStudy {
    cfg: rockfrag_study::StudyConfig,
}

/// Progress on stderr, one line at every tenth of a stage (no Python call: the study
/// runs without the GIL).
#[derive(Debug, Default)]
pub(crate) struct StderrProgress {
    shown: bool,
    total: AtomicU64,
    done: AtomicU64,
}

impl rockfrag_study::Progress for StderrProgress {
    fn start(&self, stage: &str, total: u64) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(0, Ordering::Relaxed);
        if self.shown {
            if total == 0 {
                eprintln!("rockfrag: {stage} ...");
            } else {
                eprintln!("rockfrag: {stage}: {total}");
            }
        }
    }
    fn inc(&self, n: u64) {
        let before = self.done.fetch_add(n, Ordering::Relaxed);
        let total = self.total.load(Ordering::Relaxed).max(1);
        let (a, b) = (before * 10 / total, (before + n) * 10 / total);
        if self.shown && b > a {
            eprintln!("rockfrag: {} of {total} done", before + n);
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
pub(crate) struct PyStudyResult {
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

/// A study's cases table (`cases.csv`, or `cases.parquet` through pandas and pyarrow)
/// as a DataFrame. A CSV is first read by rockfrag's typed table, so a malformed cell
/// is refused with its line and column.
#[pyfunction]
pub(crate) fn read_cases<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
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
