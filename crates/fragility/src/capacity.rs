//! Lognormal capacity models (HAZUS limit states, Yi et al. 2007).

use crate::error::{FragilityError, Result};

/// A lognormal limit state: median and dispersion (standard deviation of the log).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Capacity {
    /// Median capacity (same unit as the EDP).
    pub median: f64,
    /// Dispersion beta.
    pub beta: f64,
}

impl Capacity {
    /// Checks median > 0 and beta >= 0.
    pub fn new(median: f64, beta: f64) -> Result<Capacity> {
        if !(median.is_finite() && median > 0.0) {
            return Err(FragilityError::Invalid { what: "capacity median", value: median, reason: "must be positive" });
        }
        if !(beta.is_finite() && beta >= 0.0) {
            return Err(FragilityError::Invalid { what: "capacity dispersion", value: beta, reason: "must be >= 0" });
        }
        Ok(Capacity { median, beta })
    }
}

/// The capacities of the study.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Capacities {
    /// Column drift ratio u_max / H_e at DS1-DS4 (slight, moderate, extensive,
    /// complete): medians 0.7 %, 1.5 %, 2.5 %, 5 %, dispersion 0.35 (Yi et al. 2007).
    pub column: [Capacity; 4],
    /// Rocking impact damage at theta_max / alpha = 0.25, dispersion 0.35.
    pub impact: Capacity,
}

impl Default for Capacities {
    fn default() -> Self {
        let c = |m| Capacity { median: m, beta: 0.35 };
        Capacities { column: [c(0.007), c(0.015), c(0.025), c(0.05)], impact: c(0.25) }
    }
}
