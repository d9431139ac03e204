//! "One column, two systems" (issue 30), the check: over the cases that stay in full
//! contact, where the rocking bridge is a fixed-base elastic column, the ratio of the
//! rocking model's peak column drift to the as-built column's. With the rocking column
//! at the as-built fibre column's small-amplitude stiffness (`rocking_column:
//! FibreInitial`) the median is near 1.

use crate::Result;
use crate::table::{CaseStatus, Table};
use rockfrag_dynamics::ResponseClass;
use serde::{Deserialize, Serialize};

/// The drift ratio's distribution over the full-contact cases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ColumnMatch {
    /// The rocking column's stiffness (`fibre-initial` or `caltrans`).
    pub rocking_column: String,
    /// Full-contact cases with both drifts positive.
    pub cases: usize,
    /// 10 % quantile of rocking drift / as-built drift.
    pub p10: f64,
    /// Median.
    pub p50: f64,
    /// 90 % quantile.
    pub p90: f64,
}

/// The check on `t` (None without a full-contact case).
pub fn column_match(t: &Table, rocking_column: &str) -> Result<Option<ColumnMatch>> {
    let status = t.status()?;
    let class = t.class("class")?;
    let (d, a) = (t.f("drift_ratio")?, t.f("asbuilt_drift_ratio")?);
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
    Ok(Some(ColumnMatch {
        rocking_column: rocking_column.into(),
        cases: r.len(),
        p10: q(0.1),
        p50: q(0.5),
        p90: q(0.9),
    }))
}
