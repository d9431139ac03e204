//! "One column, two systems" (issues 30 and 44), the check: over the cases that stay in
//! full contact, where the rocking bridge is its column on a fixed base, the ratio of
//! the rocking model's peak column drift to the as-built column's: the study's as-built
//! model (the fibre column by default), and the calibrated SDOF column where the study
//! runs it (`asbuilt_sdof_drift_ratio`, `compare_asbuilt`). With the hysteretic rocking
//! column (`rocking_column: Hysteretic`) the ratio to the SDOF column is 1 to solver
//! tolerance (the two are one integration, `tests/integration/hysteretic_rocking.rs`),
//! and the ratio to the fibre column measures the calibration.

use crate::Result;
use crate::table::{CaseStatus, Table};
use rockfrag_dynamics::ResponseClass;
use serde::{Deserialize, Serialize};

/// The drift ratio's distribution over the full-contact cases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ColumnMatch {
    /// The rocking column (`hysteretic`, `fibre-initial` or `caltrans`).
    pub rocking_column: String,
    /// The same ratio against the calibrated SDOF as-built column, where the study runs
    /// it as its as-built model or as the other one (None otherwise).
    #[serde(default)]
    pub sdof: Option<Ratio>,
    /// Full-contact cases with both drifts positive.
    pub cases: usize,
    /// 10 % quantile of rocking drift / as-built drift.
    pub p10: f64,
    /// Median.
    pub p50: f64,
    /// 90 % quantile.
    pub p90: f64,
}

/// The check of the study `cfg` on its cases `t`: against its as-built model and, where
/// it runs one, the calibrated SDOF column.
pub fn for_study(cfg: &crate::StudyConfig, t: &Table) -> Result<Option<ColumnMatch>> {
    let sdof_drift = match (cfg.asbuilt, cfg.compare_asbuilt) {
        (crate::config::AsBuiltModel::Sdof, _) => Some("asbuilt_drift_ratio"),
        (_, true) => Some("asbuilt_sdof_drift_ratio"),
        _ => None,
    };
    column_match(t, cfg.rocking_column.as_str(), sdof_drift)
}

/// A ratio's distribution over the full-contact cases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ratio {
    /// Full-contact cases with both drifts positive.
    pub cases: usize,
    /// 10 % quantile.
    pub p10: f64,
    /// Median.
    pub p50: f64,
    /// 90 % quantile.
    pub p90: f64,
}

/// The check on `t` (None without a full-contact case). `sdof_drift`: the column of
/// the SDOF as-built column's drift (`asbuilt_drift_ratio` when it is the study's
/// as-built model, `asbuilt_sdof_drift_ratio` when it is the other one; None: not run).
pub fn column_match(t: &Table, rocking_column: &str, sdof_drift: Option<&str>) -> Result<Option<ColumnMatch>> {
    let Some(main) = ratio(t, "asbuilt_drift_ratio")? else { return Ok(None) };
    let sdof = match sdof_drift {
        Some(c) => ratio(t, c)?,
        None => None,
    };
    Ok(Some(ColumnMatch {
        rocking_column: rocking_column.into(),
        sdof,
        cases: main.cases,
        p10: main.p10,
        p50: main.p50,
        p90: main.p90,
    }))
}

/// Rocking drift / the drift of column `asbuilt` over the full-contact cases.
fn ratio(t: &Table, asbuilt: &str) -> Result<Option<Ratio>> {
    let status = t.status()?;
    let class = t.class("class")?;
    let (d, a) = (t.f("drift_ratio")?, t.f(asbuilt)?);
    let mut r: Vec<f64> = (0..status.len())
        .filter(|&i| status[i] == CaseStatus::Ok && class[i] == Some(ResponseClass::FullContact))
        .filter(|&i| d[i] > 0.0 && a[i] > 0.0 && d[i].is_finite() && a[i].is_finite())
        .map(|i| d[i] / a[i])
        .collect();
    if r.is_empty() {
        return Ok(None);
    }
    r.sort_by(f64::total_cmp);
    let q = |p| rockfrag_learn::bootstrap::quantile_sorted(&r, p);
    Ok(Some(Ratio { cases: r.len(), p10: q(0.1), p50: q(0.5), p90: q(0.9) }))
}
