//! The excitation: a uniformly sampled ground acceleration, linear between samples.

use crate::error::{DynamicsError, Result};
use std::f64::consts::PI;

/// A validated ground-acceleration history (m/s^2, linear between samples). Positive
/// ground acceleration pushes the deck toward -x.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundMotion {
    dt_s: f64,
    accel_m_s2: Vec<f64>,
}

/// Analytical pulse shapes (Zhang and Makris 2001): `cosine` is a_p cos(w_p t) and `sine`
/// a_p sin(w_p t) for 0 <= t <= 2 pi / w_p, zero after.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PulseShape {
    /// One cycle of a_p cos(w_p t).
    Cosine,
    /// One cycle of a_p sin(w_p t).
    Sine,
}

impl GroundMotion {
    /// Checks dt > 0, at least two samples, all finite.
    pub fn new(dt_s: f64, accel_m_s2: Vec<f64>) -> Result<GroundMotion> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(crate::error::invalid("dt_s", dt_s, "the time step must be positive"));
        }
        if accel_m_s2.len() < 2 {
            return Err(DynamicsError::TooShort(accel_m_s2.len()));
        }
        if let Some((index, &value)) = accel_m_s2.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(DynamicsError::NonFiniteInput { index, value });
        }
        Ok(GroundMotion { dt_s, accel_m_s2 })
    }

    /// A one-cycle pulse of amplitude `ap_m_s2` and circular frequency `wp_rad_s`, sampled
    /// at T_p / 2000 (linear interpolation error below 2e-6 of a_p).
    pub fn pulse(shape: PulseShape, ap_m_s2: f64, wp_rad_s: f64) -> Result<GroundMotion> {
        if !(ap_m_s2.is_finite()) {
            return Err(crate::error::invalid("ap_m_s2", ap_m_s2, "the pulse amplitude must be finite"));
        }
        if !(wp_rad_s.is_finite() && wp_rad_s > 0.0) {
            return Err(crate::error::invalid("wp_rad_s", wp_rad_s, "the pulse frequency must be positive"));
        }
        let n = 2000;
        let tp = 2.0 * PI / wp_rad_s;
        let dt = tp / n as f64;
        let a = (0..=n)
            .map(|i| {
                let x = wp_rad_s * i as f64 * dt;
                ap_m_s2
                    * match shape {
                        PulseShape::Cosine => x.cos(),
                        PulseShape::Sine => x.sin(),
                    }
            })
            .collect();
        GroundMotion::new(dt, a)
    }

    /// Time step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Samples, m/s^2.
    pub fn accel_m_s2(&self) -> &[f64] {
        &self.accel_m_s2
    }

    /// Duration (n - 1) dt, s.
    pub fn duration_s(&self) -> f64 {
        (self.accel_m_s2.len() - 1) as f64 * self.dt_s
    }
}
