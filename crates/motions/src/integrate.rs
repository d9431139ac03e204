//! Velocity and displacement of a record by trapezoidal integration.
//!
//! PEER NGA records are already baseline-corrected and filtered, so the default is to
//! integrate the record as given, with zero initial velocity and displacement: the
//! trapezoidal rule is exact for the piecewise-linear acceleration the rest of rockfrag
//! assumes between samples (velocity), and the displacement is the trapezoidal integral
//! of that velocity. [`BaselineCorrection::Linear`] optionally removes the least-squares
//! straight line from the velocity history (equivalently a constant offset from the
//! acceleration), the simplest of the standard corrections (Boore 2001); it is off by
//! default.

/// Optional baseline correction applied before integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum BaselineCorrection {
    /// Integrate the record as given (default).
    #[default]
    None,
    /// Remove the least-squares line from the velocity (a constant acceleration offset).
    Linear,
}

/// Cumulative trapezoidal integral of `y` sampled at `dt`, starting at 0.
pub fn cumtrapz(y: &[f64], dt: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(y.len());
    let mut acc = 0.0;
    if let Some(&first) = y.first() {
        out.push(0.0);
        let mut prev = first;
        for &v in &y[1..] {
            acc += 0.5 * dt * (prev + v);
            out.push(acc);
            prev = v;
        }
    }
    out
}

/// Ground velocity (m/s) and displacement (m) of an acceleration history (m/s^2).
pub fn velocity_displacement(accel_m_s2: &[f64], dt_s: f64, correction: BaselineCorrection) -> (Vec<f64>, Vec<f64>) {
    let mut vel = cumtrapz(accel_m_s2, dt_s);
    if correction == BaselineCorrection::Linear && vel.len() > 1 {
        // Least-squares line v = c0 + c1 t through the velocity; subtract its slope from the
        // acceleration, i.e. c1 t from the velocity (keeping v(0) = 0).
        let n = vel.len() as f64;
        let t: Vec<f64> = (0..vel.len()).map(|i| i as f64 * dt_s).collect();
        let tm = t.iter().sum::<f64>() / n;
        let vm = vel.iter().sum::<f64>() / n;
        let sxy: f64 = t.iter().zip(&vel).map(|(ti, vi)| (ti - tm) * (vi - vm)).sum();
        let sxx: f64 = t.iter().map(|ti| (ti - tm) * (ti - tm)).sum();
        let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
        vel.iter_mut().zip(&t).for_each(|(v, ti)| *v -= slope * ti);
    }
    let disp = cumtrapz(&vel, dt_s);
    (vel, disp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn constant_acceleration_closed_form() {
        // a = 2 m/s^2 for 1 s: v = 2 t, d = t^2 (trapezoid on the linear v: exact up to
        // dt^2/4 per ... the trapezoidal rule on v = 2t is exact).
        let a = vec![2.0; 101];
        let (v, d) = velocity_displacement(&a, 0.01, BaselineCorrection::None);
        assert_relative_eq!(v[100], 2.0, epsilon = 1e-12);
        assert_relative_eq!(d[100], 1.0, epsilon = 1e-12);
    }

    #[test]
    fn linear_correction_removes_offset() {
        let a = vec![0.5; 201];
        let (v, _) = velocity_displacement(&a, 0.01, BaselineCorrection::Linear);
        assert!(v.iter().all(|x| x.abs() < 1e-10));
    }
}
