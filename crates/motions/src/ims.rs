//! The intensity measures of the study (section 4.1, 4.3 and Fig. 17).

use crate::STANDARD_GRAVITY_M_S2;
use crate::error::{MotionError, Result};
use crate::integrate::{BaselineCorrection, velocity_displacement};
use crate::record::Record;
use crate::spectrum::{ResponseSpectrum, SpectrumGrid};
use std::f64::consts::PI;

/// Options of [`IntensityMeasures::compute`].
#[derive(Debug, Clone, PartialEq)]
pub struct ImOptions {
    /// Acceleration threshold of CAV_2 and the exceedance time, in g (default 0.1 g; the
    /// study uses g tan(alpha) per bridge, i.e. `tan(alpha)` here).
    pub threshold_g: f64,
    /// Grid on which omega_p and omega_v are searched (default 5 %, 200 periods
    /// 0.05-5 s). Sa and PSV at 0.2 s and 1.0 s are computed at those exact periods with
    /// the grid's damping.
    pub grid: SpectrumGrid,
    /// Baseline correction before integration (default none).
    pub baseline: BaselineCorrection,
}

impl Default for ImOptions {
    fn default() -> Self {
        ImOptions { threshold_g: 0.1, grid: SpectrumGrid::study_default(), baseline: BaselineCorrection::None }
    }
}

/// Every IM of the study for one record, units in the names. Field order is the column
/// order of `rockfrag ims`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IntensityMeasures {
    /// Number of samples.
    pub npts: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// Duration (npts - 1) dt, s.
    pub duration_s: f64,
    /// Peak ground acceleration max |a|, g.
    pub pga_g: f64,
    /// Peak ground velocity max |v|, m/s.
    pub pgv_m_s: f64,
    /// Peak ground displacement max |d|, m.
    pub pgd_m: f64,
    /// Cumulative absolute velocity, integral of |a| dt (trapezoidal on |a|), m/s.
    pub cav_m_s: f64,
    /// Cumulative absolute displacement, integral of |v| dt, m.
    pub cad_m: f64,
    /// Arias intensity pi / (2 g) integral of a^2 dt, m/s.
    pub arias_m_s: f64,
    /// Velocity intensity I_V, integral of v^2 dt, m^2/s (the "specific energy density"
    /// of seismology; the study's I_V).
    pub iv_m2_s: f64,
    /// Pseudo-spectral acceleration at 0.2 s (grid damping), g.
    pub sa_0p2_g: f64,
    /// Pseudo-spectral acceleration at 1.0 s, g.
    pub sa_1p0_g: f64,
    /// Pseudo-spectral velocity at 0.2 s, m/s.
    pub psv_0p2_m_s: f64,
    /// Pseudo-spectral velocity at 1.0 s, m/s.
    pub psv_1p0_m_s: f64,
    /// omega_p: circular frequency 2 pi / T at the peak pseudo-acceleration of the grid, rad/s.
    pub omega_p_rad_s: f64,
    /// omega_v: circular frequency at the peak pseudo-velocity of the grid, rad/s.
    pub omega_v_rad_s: f64,
    /// PGA / PGV with PGA in m/s^2, 1/s.
    pub pga_over_pgv_1_s: f64,
    /// PGV / PGD, 1/s.
    pub pgv_over_pgd_1_s: f64,
    /// CAV_2: integral of |a| over the time where |a| exceeds the threshold, m/s.
    pub cav2_m_s: f64,
    /// Total time where |a| exceeds the threshold, s.
    pub t_exceed_s: f64,
}

/// CAV_2 (m/s) and the exceedance time (s) of `threshold_m_s2` for an acceleration
/// history linear between samples (Giouvanidis and Dimitrakopoulos 2018; the study's
/// Fig. 17 with threshold g tan(alpha)). Exact on the piecewise-linear interpolant:
/// each interval is split at its zero crossing and at the threshold crossings.
pub fn cav_above_threshold(accel_m_s2: &[f64], dt_s: f64, threshold_m_s2: f64) -> (f64, f64) {
    let thr = threshold_m_s2.max(0.0);
    let mut cav = 0.0;
    let mut time = 0.0;
    // |a| linear from x0 to x1 (both >= 0) over a length `len`.
    let mut piece = |x0: f64, x1: f64, len: f64| {
        let (lo, hi) = if x0 <= x1 { (x0, x1) } else { (x1, x0) };
        if lo >= thr {
            if hi > thr || lo > thr {
                cav += 0.5 * len * (x0 + x1);
                time += len;
            }
        } else if hi > thr {
            let f = (hi - thr) / (hi - lo);
            cav += 0.5 * f * len * (hi + thr);
            time += f * len;
        }
    };
    for w in accel_m_s2.windows(2) {
        let (a0, a1) = (w[0], w[1]);
        if a0 * a1 < 0.0 {
            let tz = a0 / (a0 - a1) * dt_s;
            piece(a0.abs(), 0.0, tz);
            piece(0.0, a1.abs(), dt_s - tz);
        } else {
            piece(a0.abs(), a1.abs(), dt_s);
        }
    }
    (cav, time)
}

fn peak_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Trapezoidal integral of a sampled series, without allocating (same summation order
/// as [`cumtrapz`], so the result equals its last value).
fn trapz(mut y: impl Iterator<Item = f64>, dt: f64) -> f64 {
    let Some(mut prev) = y.next() else { return 0.0 };
    let mut acc = 0.0;
    for v in y {
        acc += 0.5 * dt * (prev + v);
        prev = v;
    }
    acc
}

impl IntensityMeasures {
    /// All IMs of `record`.
    pub fn compute(record: &Record, opts: &ImOptions) -> Result<IntensityMeasures> {
        if !(opts.threshold_g.is_finite() && opts.threshold_g >= 0.0) {
            return Err(MotionError::InvalidParameter {
                name: "threshold_g",
                value: opts.threshold_g,
                reason: "the threshold must be non-negative",
            });
        }
        let a = record.accel_m_s2();
        let dt = record.dt_s();
        let (v, d) = velocity_displacement(a, dt, opts.baseline);
        let pga = peak_abs(a);
        let pgv = peak_abs(&v);
        let pgd = peak_abs(&d);
        let (spec, sd_exact) = ResponseSpectrum::compute_with_extra(record, &opts.grid, &[0.2, 1.0]);
        let (w02, w10) = (2.0 * PI / 0.2, 2.0 * PI);
        let ip = spec.peak_psa_index();
        let iv = spec.peak_psv_index();
        let (cav2, t_exceed) = cav_above_threshold(a, dt, opts.threshold_g * STANDARD_GRAVITY_M_S2);
        let ratio = |num: f64, den: f64| if den > 0.0 { num / den } else { 0.0 };
        Ok(IntensityMeasures {
            npts: record.npts(),
            dt_s: dt,
            duration_s: record.duration_s(),
            pga_g: pga / STANDARD_GRAVITY_M_S2,
            pgv_m_s: pgv,
            pgd_m: pgd,
            cav_m_s: trapz(a.iter().map(|x| x.abs()), dt),
            cad_m: trapz(v.iter().map(|x| x.abs()), dt),
            arias_m_s: PI / (2.0 * STANDARD_GRAVITY_M_S2) * trapz(a.iter().map(|x| x * x), dt),
            iv_m2_s: trapz(v.iter().map(|x| x * x), dt),
            sa_0p2_g: sd_exact[0] * w02 * w02 / STANDARD_GRAVITY_M_S2,
            sa_1p0_g: sd_exact[1] * w10 * w10 / STANDARD_GRAVITY_M_S2,
            psv_0p2_m_s: sd_exact[0] * w02,
            psv_1p0_m_s: sd_exact[1] * w10,
            omega_p_rad_s: 2.0 * PI / spec.periods_s[ip],
            omega_v_rad_s: 2.0 * PI / spec.periods_s[iv],
            pga_over_pgv_1_s: ratio(pga, pgv),
            pgv_over_pgd_1_s: ratio(pgv, pgd),
            cav2_m_s: cav2,
            t_exceed_s: t_exceed,
        })
    }

    /// Column names in output order (the `rockfrag ims` schema).
    pub const COLUMNS: [&'static str; 20] = [
        "npts",
        "dt_s",
        "duration_s",
        "pga_g",
        "pgv_m_s",
        "pgd_m",
        "cav_m_s",
        "cad_m",
        "arias_m_s",
        "iv_m2_s",
        "sa_0p2_g",
        "sa_1p0_g",
        "psv_0p2_m_s",
        "psv_1p0_m_s",
        "omega_p_rad_s",
        "omega_v_rad_s",
        "pga_over_pgv_1_s",
        "pgv_over_pgd_1_s",
        "cav2_m_s",
        "t_exceed_s",
    ];

    /// The measures from [`IntensityMeasures::values`] (the inverse of it); None if the
    /// sample count is not a whole non-negative number.
    pub fn from_values(v: &[f64; 20]) -> Option<IntensityMeasures> {
        (v[0] >= 0.0 && v[0].fract() == 0.0 && v[0] < 9.0e15).then(|| IntensityMeasures {
            npts: v[0] as usize,
            dt_s: v[1],
            duration_s: v[2],
            pga_g: v[3],
            pgv_m_s: v[4],
            pgd_m: v[5],
            cav_m_s: v[6],
            cad_m: v[7],
            arias_m_s: v[8],
            iv_m2_s: v[9],
            sa_0p2_g: v[10],
            sa_1p0_g: v[11],
            psv_0p2_m_s: v[12],
            psv_1p0_m_s: v[13],
            omega_p_rad_s: v[14],
            omega_v_rad_s: v[15],
            pga_over_pgv_1_s: v[16],
            pgv_over_pgd_1_s: v[17],
            cav2_m_s: v[18],
            t_exceed_s: v[19],
        })
    }

    /// Values in the order of [`IntensityMeasures::COLUMNS`].
    pub fn values(&self) -> [f64; 20] {
        [
            self.npts as f64,
            self.dt_s,
            self.duration_s,
            self.pga_g,
            self.pgv_m_s,
            self.pgd_m,
            self.cav_m_s,
            self.cad_m,
            self.arias_m_s,
            self.iv_m2_s,
            self.sa_0p2_g,
            self.sa_1p0_g,
            self.psv_0p2_m_s,
            self.psv_1p0_m_s,
            self.omega_p_rad_s,
            self.omega_v_rad_s,
            self.pga_over_pgv_1_s,
            self.pgv_over_pgd_1_s,
            self.cav2_m_s,
            self.t_exceed_s,
        ]
    }
}

/// One IM column of [`IntensityMeasures::COLUMNS`] for `record`, computed without the
/// 200-period spectrum where the column does not need it (peaks, cumulative measures and
/// Sa/PSV at 0.2 s and 1.0 s, by the same code as [`IntensityMeasures::compute`], so the
/// values are identical); the frequency and threshold columns compute every IM.
pub fn im_column(record: &Record, column: &str, opts: &ImOptions) -> Result<f64> {
    let a = record.accel_m_s2();
    let dt = record.dt_s();
    let peak_sd = |t: f64| -> f64 {
        let grid = SpectrumGrid::new(vec![t], opts.grid.damping()).expect("one positive period");
        ResponseSpectrum::compute_with_extra(record, &grid, &[t]).1[0]
    };
    let w = |t: f64| 2.0 * PI / t;
    Ok(match column {
        "pga_g" => peak_abs(a) / STANDARD_GRAVITY_M_S2,
        "pgv_m_s" | "pgd_m" | "cad_m" | "iv_m2_s" => {
            let (v, d) = velocity_displacement(a, dt, opts.baseline);
            match column {
                "pgv_m_s" => peak_abs(&v),
                "pgd_m" => peak_abs(&d),
                "cad_m" => trapz(v.iter().map(|x| x.abs()), dt),
                _ => trapz(v.iter().map(|x| x * x), dt),
            }
        }
        "cav_m_s" => trapz(a.iter().map(|x| x.abs()), dt),
        "arias_m_s" => PI / (2.0 * STANDARD_GRAVITY_M_S2) * trapz(a.iter().map(|x| x * x), dt),
        "sa_0p2_g" => peak_sd(0.2) * w(0.2) * w(0.2) / STANDARD_GRAVITY_M_S2,
        "sa_1p0_g" => peak_sd(1.0) * w(1.0) * w(1.0) / STANDARD_GRAVITY_M_S2,
        "psv_0p2_m_s" => peak_sd(0.2) * w(0.2),
        "psv_1p0_m_s" => peak_sd(1.0) * w(1.0),
        _ => {
            let i = IntensityMeasures::COLUMNS.iter().position(|c| *c == column).ok_or_else(|| MotionError::Parse {
                source_name: "IM column".into(),
                line: 0,
                message: format!(
                    "unknown IM {column:?}; the columns of rockfrag ims are {}",
                    IntensityMeasures::COLUMNS.join(", ")
                ),
            })?;
            IntensityMeasures::compute(record, opts)?.values()[i]
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const G: f64 = STANDARD_GRAVITY_M_S2;

    fn sine(amp: f64, freq_hz: f64, dt: f64, cycles: usize) -> Record {
        let n = (cycles as f64 / freq_hz / dt).round() as usize + 1;
        let a = (0..n).map(|i| amp * (2.0 * PI * freq_hz * i as f64 * dt).sin()).collect();
        Record::new("sine", dt, a).unwrap()
    }

    #[test]
    fn sine_closed_forms() {
        // a = A sin(W t), whole cycles: v = A/W (1 - cos W t), peak 2A/W;
        // d = A/W t - A/W^2 sin W t; integral |a| = 2A/W per half cycle... per cycle 4A/W.
        let (amp, f, dt, cyc) = (2.0, 1.0, 0.0005, 5);
        let w = 2.0 * PI * f;
        let r = sine(amp, f, dt, cyc);
        let m = IntensityMeasures::compute(&r, &ImOptions::default()).unwrap();
        assert_relative_eq!(m.pga_g, amp / G, max_relative = 1e-6);
        assert_relative_eq!(m.pgv_m_s, 2.0 * amp / w, max_relative = 1e-5);
        let dur = cyc as f64 / f;
        assert_relative_eq!(m.pgd_m, amp / w * dur, max_relative = 1e-4);
        assert_relative_eq!(m.cav_m_s, cyc as f64 * 4.0 * amp / w, max_relative = 1e-5);
        // Arias: pi/(2g) A^2 T/2.
        assert_relative_eq!(m.arias_m_s, PI / (2.0 * G) * amp * amp * dur / 2.0, max_relative = 1e-5);
        // I_V: integral of (A/W)^2 (1 - cos)^2 = (A/W)^2 * 1.5 * dur.
        assert_relative_eq!(m.iv_m2_s, (amp / w).powi(2) * 1.5 * dur, max_relative = 1e-5);
        // CAD: v >= 0 so CAD = integral v = (A/W) dur.
        assert_relative_eq!(m.cad_m, amp / w * dur, max_relative = 1e-5);
        assert_relative_eq!(m.pga_over_pgv_1_s, w / 2.0, max_relative = 1e-5);
        // Threshold A/2 (in g): |sin| > 1/2 on 2/3 of the time; integral of |a| over it is
        // per half cycle A/W * 2 cos(pi/6) = A sqrt(3)/W.
        let opts = ImOptions { threshold_g: amp / 2.0 / G, ..ImOptions::default() };
        let m2 = IntensityMeasures::compute(&r, &opts).unwrap();
        assert_relative_eq!(m2.t_exceed_s, dur * 2.0 / 3.0, max_relative = 1e-5);
        assert_relative_eq!(m2.cav2_m_s, 2.0 * cyc as f64 * amp * 3f64.sqrt() / w, max_relative = 1e-5);
    }

    #[test]
    fn triangular_pulse_cav2_exact() {
        // Triangle 0 -> 1 -> 0 over 2 s, sampled at the peak: |a| > 0.5 for 1 s, integral 0.75.
        let r = Record::new("tri", 1.0, vec![0.0, 1.0, 0.0]).unwrap();
        let (cav2, t) = cav_above_threshold(r.accel_m_s2(), 1.0, 0.5);
        assert_relative_eq!(cav2, 0.75, epsilon = 1e-12);
        assert_relative_eq!(t, 1.0, epsilon = 1e-12);
        // Sign change inside an interval: 1 -> -1 over 1 s with threshold 0.5.
        let (cav2, t) = cav_above_threshold(&[1.0, -1.0], 1.0, 0.5);
        assert_relative_eq!(t, 0.5, epsilon = 1e-12);
        assert_relative_eq!(cav2, 2.0 * 0.25 * 0.75, epsilon = 1e-12);
        // Zero threshold: CAV_2 is the exact integral of |a|.
        let (cav2, t) = cav_above_threshold(&[1.0, -1.0], 1.0, 0.0);
        assert_relative_eq!(cav2, 0.5, epsilon = 1e-12);
        assert_relative_eq!(t, 1.0, epsilon = 1e-12);
    }

    #[test]
    fn harmonic_spectrum_peak_frequency() {
        // A long 2 Hz sine: Sa(T) peaks at resonance, so omega_p is within a grid step of 4 pi.
        let r = sine(1.0, 2.0, 0.005, 60);
        let m = IntensityMeasures::compute(&r, &ImOptions::default()).unwrap();
        let step = (100f64).ln() / 199.0;
        assert!((m.omega_p_rad_s / (4.0 * PI)).ln().abs() <= step * 1.01, "{}", m.omega_p_rad_s);
    }

    #[test]
    fn single_columns_equal_the_full_computation() {
        let r = sine(1.3, 1.7, 0.01, 7);
        let opts = ImOptions::default();
        let all = IntensityMeasures::compute(&r, &opts).unwrap();
        for (c, v) in IntensityMeasures::COLUMNS.iter().zip(all.values()) {
            assert_eq!(im_column(&r, c, &opts).unwrap(), v, "{c}");
        }
        assert!(im_column(&r, "pgv", &opts).unwrap_err().to_string().contains("unknown IM"));
    }

    #[test]
    fn rejects_bad_threshold() {
        let r = sine(1.0, 1.0, 0.01, 1);
        let opts = ImOptions { threshold_g: f64::NAN, ..ImOptions::default() };
        assert!(IntensityMeasures::compute(&r, &opts).is_err());
    }
}
