//! Elastic response spectra by the exact piecewise-linear recurrence.
//!
//! For a linear SDOF oscillator u'' + 2 zeta w u' + w^2 u = -a_g(t) with a_g linear
//! between samples, the state at the next sample is an exact linear function of the
//! state and the two excitation samples (Nigam and Jennings 1969; Chopra, *Dynamics of
//! Structures*, 5th ed., section 5.2, Table 5.2.1). The recurrence is sequential in time
//! but independent across periods, so [`ResponseSpectrum::compute`] runs the time loop
//! outside and the period loop inside over structure-of-arrays coefficients, which the
//! compiler vectorises.

use crate::STANDARD_GRAVITY_M_S2;
use crate::error::{MotionError, Result};
use crate::record::Record;
use std::f64::consts::PI;

/// `n` periods log-spaced from `min_s` to `max_s` inclusive.
pub fn log_periods(min_s: f64, max_s: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![min_s];
    }
    let (l0, l1) = (min_s.ln(), max_s.ln());
    (0..n).map(|i| (l0 + (l1 - l0) * i as f64 / (n - 1) as f64).exp()).collect()
}

/// A validated period grid and damping ratio.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumGrid {
    periods_s: Vec<f64>,
    damping: f64,
}

impl SpectrumGrid {
    /// Checks that every period is positive and finite and `0 <= damping < 1`.
    pub fn new(periods_s: Vec<f64>, damping: f64) -> Result<SpectrumGrid> {
        if !(damping.is_finite() && (0.0..1.0).contains(&damping)) {
            return Err(MotionError::InvalidParameter {
                name: "damping",
                value: damping,
                reason: "the damping ratio must lie in [0, 1)",
            });
        }
        if periods_s.is_empty() {
            return Err(MotionError::InvalidParameter {
                name: "periods",
                value: 0.0,
                reason: "the period grid is empty",
            });
        }
        if let Some(&p) = periods_s.iter().find(|p| !(p.is_finite() && **p > 0.0)) {
            return Err(MotionError::InvalidParameter {
                name: "period_s",
                value: p,
                reason: "periods must be positive and finite",
            });
        }
        Ok(SpectrumGrid { periods_s, damping })
    }

    /// The study's default: 5 % damping, 200 periods log-spaced from 0.05 s to 5 s.
    pub fn study_default() -> SpectrumGrid {
        SpectrumGrid { periods_s: log_periods(0.05, 5.0, 200), damping: 0.05 }
    }

    /// Periods, s.
    pub fn periods_s(&self) -> &[f64] {
        &self.periods_s
    }

    /// Damping ratio.
    pub fn damping(&self) -> f64 {
        self.damping
    }
}

/// Response spectrum of one record on one grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseSpectrum {
    /// Periods, s.
    pub periods_s: Vec<f64>,
    /// Damping ratio.
    pub damping: f64,
    /// Spectral displacement max |u|, m.
    pub sd_m: Vec<f64>,
    /// Pseudo-spectral velocity w Sd, m/s.
    pub psv_m_s: Vec<f64>,
    /// Pseudo-spectral acceleration w^2 Sd, m/s^2.
    pub psa_m_s2: Vec<f64>,
}

/// The exact step of a linear SDOF oscillator under a ground acceleration linear over the
/// step (Nigam and Jennings 1969): u1 = a11 u0 + a12 v0 + b11 p0 + b12 p1 and
/// v1 = a21 u0 + a22 v0 + b21 p0 + b22 p1 with p = -a_g (Chopra, Table 5.2.1, unit mass,
/// k = w^2). Valid for 0 <= zeta < 1; the caller checks its parameters.
#[derive(Debug, Clone, Copy)]
pub struct NjCoefficients {
    a11: f64,
    a12: f64,
    a21: f64,
    a22: f64,
    b11: f64,
    b12: f64,
    b21: f64,
    b22: f64,
}

impl NjCoefficients {
    /// Advances (u m, v m/s) over the step with ground accelerations `ag0`, `ag1` (m/s^2)
    /// at its ends.
    #[inline]
    pub fn step(&self, u: f64, v: f64, ag0: f64, ag1: f64) -> (f64, f64) {
        let (p0, p1) = (-ag0, -ag1);
        (
            self.a11 * u + self.a12 * v + self.b11 * p0 + self.b12 * p1,
            self.a21 * u + self.a22 * v + self.b21 * p0 + self.b22 * p1,
        )
    }

    /// Coefficients for circular frequency `omega` (rad/s), damping ratio `zeta` and step
    /// `dt` (s).
    pub fn new(omega: f64, zeta: f64, dt: f64) -> NjCoefficients {
        let k = omega * omega;
        let sq = (1.0 - zeta * zeta).sqrt();
        let wd = omega * sq;
        let e = (-zeta * omega * dt).exp();
        let (s, c) = (wd * dt).sin_cos();
        let a11 = e * (zeta / sq * s + c);
        let a12 = e * s / wd;
        let a21 = -e * omega / sq * s;
        let a22 = e * (c - zeta / sq * s);
        let wdt = omega * dt;
        let b11 = (2.0 * zeta / wdt
            + e * (((1.0 - 2.0 * zeta * zeta) / (wd * dt) - zeta / sq) * s - (1.0 + 2.0 * zeta / wdt) * c))
            / k;
        let b12 = (1.0 - 2.0 * zeta / wdt + e * ((2.0 * zeta * zeta - 1.0) / (wd * dt) * s + 2.0 * zeta / wdt * c)) / k;
        let b21 = (-1.0 / dt + e * ((omega / sq + zeta / (dt * sq)) * s + c / dt)) / k;
        let b22 = (1.0 - e * (zeta / sq * s + c)) / (k * dt);
        NjCoefficients { a11, a12, a21, a22, b11, b12, b21, b22 }
    }
}

/// Pseudo-spectral acceleration Sa(T) of `record` at one period, m/s^2 (damping ratio
/// `damping`, e.g. 0.05): the exact Nigam-Jennings spectrum on a one-period grid, the one
/// Sa(T_n) of the study (stripes and the IM-choice table).
pub fn sa_at_period_m_s2(record: &Record, period_s: f64, damping: f64) -> Result<f64> {
    let grid = SpectrumGrid::new(vec![period_s], damping)?;
    Ok(ResponseSpectrum::compute(record, &grid).psa_m_s2[0])
}

/// Exact response history (u in m, u' in m/s) of a linear SDOF oscillator of circular
/// frequency `omega_rad_s` and damping `zeta` (< 1) to a piecewise-linear ground
/// acceleration, from rest (Nigam and Jennings 1969). Used as the independent reference
/// of the dynamics crate's full-contact phase.
pub fn sdof_history(accel_m_s2: &[f64], dt_s: f64, omega_rad_s: f64, zeta: f64) -> (Vec<f64>, Vec<f64>) {
    let c = NjCoefficients::new(omega_rad_s, zeta, dt_s);
    let mut u = Vec::with_capacity(accel_m_s2.len());
    let mut v = Vec::with_capacity(accel_m_s2.len());
    let (mut ui, mut vi) = (0.0, 0.0);
    u.push(0.0);
    v.push(0.0);
    for w in accel_m_s2.windows(2) {
        let (p0, p1) = (-w[0], -w[1]);
        let un = c.a11 * ui + c.a12 * vi + c.b11 * p0 + c.b12 * p1;
        let vn = c.a21 * ui + c.a22 * vi + c.b21 * p0 + c.b22 * p1;
        ui = un;
        vi = vn;
        u.push(ui);
        v.push(vi);
    }
    (u, v)
}

impl ResponseSpectrum {
    /// Spectrum of `record` on `grid`.
    pub fn compute(record: &Record, grid: &SpectrumGrid) -> ResponseSpectrum {
        Self::compute_with_extra(record, grid, &[]).0
    }

    /// The spectrum on `grid` plus Sd (m) at `extra_periods_s`, in one pass over the record.
    pub fn compute_with_extra(
        record: &Record,
        grid: &SpectrumGrid,
        extra_periods_s: &[f64],
    ) -> (ResponseSpectrum, Vec<f64>) {
        let mut all = grid.periods_s().to_vec();
        all.extend_from_slice(extra_periods_s);
        let mut sd = peak_displacements(record.accel_m_s2(), record.dt_s(), &all, grid.damping());
        let extra = sd.split_off(grid.periods_s().len());
        let omegas: Vec<f64> = grid.periods_s().iter().map(|t| 2.0 * PI / t).collect();
        let psv = sd.iter().zip(&omegas).map(|(d, w)| d * w).collect();
        let psa = sd.iter().zip(&omegas).map(|(d, w)| d * w * w).collect();
        (
            ResponseSpectrum {
                periods_s: grid.periods_s().to_vec(),
                damping: grid.damping(),
                sd_m: sd,
                psv_m_s: psv,
                psa_m_s2: psa,
            },
            extra,
        )
    }

    /// Pseudo-spectral accelerations in g.
    pub fn psa_g(&self) -> Vec<f64> {
        self.psa_m_s2.iter().map(|a| a / STANDARD_GRAVITY_M_S2).collect()
    }

    /// Index of the largest pseudo-acceleration (first on ties).
    pub fn peak_psa_index(&self) -> usize {
        argmax(&self.psa_m_s2)
    }

    /// Index of the largest pseudo-velocity (first on ties).
    pub fn peak_psv_index(&self) -> usize {
        argmax(&self.psv_m_s)
    }
}

fn argmax(x: &[f64]) -> usize {
    let mut best = 0;
    for (i, &v) in x.iter().enumerate() {
        if v > x[best] {
            best = i;
        }
    }
    best
}

/// Largest |p(s)| of the cubic Hermite interpolant of (u0, v0) and (u1, v1) over a step
/// of length `h`, at its interior stationary points (0 if none). Used to locate peaks
/// between steps here and in the dynamics crate.
pub fn hermite_interior_peak(u0: f64, v0: f64, u1: f64, v1: f64, h: f64) -> f64 {
    let (hv0, hv1) = (h * v0, h * v1);
    let a = 6.0 * u0 + 3.0 * hv0 - 6.0 * u1 + 3.0 * hv1;
    let b = -6.0 * u0 - 4.0 * hv0 + 6.0 * u1 - 2.0 * hv1;
    let c = hv0;
    let eval = |s: f64| {
        let s2 = s * s;
        let s3 = s2 * s;
        ((2.0 * s3 - 3.0 * s2 + 1.0) * u0 + (s3 - 2.0 * s2 + s) * hv0 + (-2.0 * s3 + 3.0 * s2) * u1 + (s3 - s2) * hv1)
            .abs()
    };
    let mut best = 0.0f64;
    let mut consider = |s: f64| {
        if s > 0.0 && s < 1.0 {
            best = best.max(eval(s));
        }
    };
    if a.abs() < 1e-14 * (b.abs() + c.abs()) {
        if b != 0.0 {
            consider(-c / b);
        }
    } else {
        let disc = b * b - 4.0 * a * c;
        if disc >= 0.0 {
            let q = -0.5 * (b + b.signum() * disc.sqrt());
            if q != 0.0 {
                consider(q / a);
                consider(c / q);
            }
        }
    }
    best
}

/// Peak |u| (m) for each period, the kernel of the spectrum. Periods are processed in
/// blocks so that the state stays in cache; within a block the period loop is innermost
/// and branch-free, so it vectorises.
///
/// The peak is located between samples, not read off them: the loop remembers, per
/// period, the step of the largest sampled |u| and the state before it; afterwards the
/// two steps around that sample are re-integrated and the cubic Hermite interpolant of
/// (u, u') on each is maximised. Read off the samples, Sa(0.2 s) of a 0.02 s record is
/// about 3 % low; the refined peak is within 0.1 % of the continuous one for
/// w dt <= 0.6. (Where two cycles have sampled peaks within that margin, the refinement
/// of the other cycle is not tried; the error is then below the same margin.)
pub(crate) fn peak_displacements(accel: &[f64], dt: f64, periods_s: &[f64], zeta: f64) -> Vec<f64> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the only precondition of the AVX2 build of the same function is a CPU
        // with AVX2, checked on the line above. Without FMA (Rust never contracts a * b + c)
        // both builds round every operation alike, so their results are bit-identical.
        #[allow(unsafe_code)]
        return unsafe { peak_displacements_avx2(accel, dt, periods_s, zeta) };
    }
    peak_displacements_portable(accel, dt, periods_s, zeta)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn peak_displacements_avx2(accel: &[f64], dt: f64, periods_s: &[f64], zeta: f64) -> Vec<f64> {
    peak_displacements_portable(accel, dt, periods_s, zeta)
}

/// `a` if it exceeds `b`, else `b` (the sweep's running peak; x86's MAXPD).
#[inline(always)]
fn larger(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// Periods swept together (one lane per period; the state of a block stays in cache).
const BLOCK: usize = 64;

/// The periods in equal blocks of at most [`BLOCK`], so no lanes are wasted on padding.
fn period_blocks(periods_s: &[f64]) -> std::slice::Chunks<'_, f64> {
    let nblocks = periods_s.len().div_ceil(BLOCK).max(1);
    periods_s.chunks(periods_s.len().div_ceil(nblocks).max(1))
}

/// The Nigam-Jennings coefficients of a block of periods, one row per coefficient
/// (a11, a12, a21, a22, b11, b12, b21, b22), one lane per period; unused lanes zero.
fn block_coefficients(chunk: &[f64], zeta: f64, dt: f64) -> [[f64; BLOCK]; 8] {
    let mut cf = [[0.0f64; BLOCK]; 8];
    for (j, &t) in chunk.iter().enumerate() {
        let c = NjCoefficients::new(2.0 * PI / t, zeta, dt);
        let vals = [c.a11, c.a12, c.a21, c.a22, c.b11, c.b12, c.b21, c.b22];
        for (row, v) in cf.iter_mut().zip(vals) {
            row[j] = v;
        }
    }
    cf
}

/// Lane `j` of [`block_coefficients`] back as one period's coefficients.
fn lane_coefficients(cf: &[[f64; BLOCK]; 8], j: usize) -> NjCoefficients {
    let [a11, a12, a21, a22, b11, b12, b21, b22] = cf.map(|row| row[j]);
    NjCoefficients { a11, a12, a21, a22, b11, b12, b21, b22 }
}

/// Steps per segment of the peak search: the state of every period is saved at the
/// start of each segment and its running peak at the end.
const SEGMENT_STEPS: usize = 128;

/// [`peak_displacements`] for any CPU; inlined into the AVX2 build.
///
/// The sweep over the record keeps only (u, v, peak) per period, so it loads and stores
/// three values per period and step. The step of the peak and the state before it are
/// found afterwards: the state at the start of every [`SEGMENT_STEPS`] steps and the
/// running peak at their ends are saved, the first segment whose running peak equals
/// the final one holds the (first) largest sample, and that segment alone is run again,
/// period by period, with the same arithmetic, so the state is bit for bit the one the
/// sweep had.
#[inline(always)]
fn peak_displacements_portable(accel: &[f64], dt: f64, periods_s: &[f64], zeta: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(periods_s.len());
    let steps = accel.len().saturating_sub(1);
    let nseg = steps.div_ceil(SEGMENT_STEPS);
    let mut seg_u = vec![[0.0f64; BLOCK]; nseg];
    let mut seg_v = vec![[0.0f64; BLOCK]; nseg];
    let mut seg_peak = vec![[0.0f64; BLOCK]; nseg];
    for chunk in period_blocks(periods_s) {
        let n = chunk.len();
        let cf = block_coefficients(chunk, zeta, dt);
        let [a11, a12, a21, a22, b11, b12, b21, b22] = &cf;
        let mut u = [0.0f64; BLOCK];
        let mut v = [0.0f64; BLOCK];
        let mut peak = [0.0f64; BLOCK];
        // The sweep runs over whole lanes of four (AVX2): padding periods have zero
        // coefficients and stay at rest.
        let lanes = n.next_multiple_of(4).min(BLOCK);
        for seg in 0..nseg {
            seg_u[seg] = u;
            seg_v[seg] = v;
            let part = &accel[seg * SEGMENT_STEPS..((seg + 1) * SEGMENT_STEPS + 1).min(accel.len())];
            // Two steps per pass over the periods (the state stays in registers between
            // them, halving the loads and stores); an odd last step alone.
            let pairs = (part.len() - 1) / 2;
            for w in part[..2 * pairs + 1].windows(3).step_by(2) {
                let (p0, p1, p2) = (-w[0], -w[1], -w[2]);
                for j in 0..lanes {
                    let (u0, v0) = (u[j], v[j]);
                    let u1 = a11[j] * u0 + a12[j] * v0 + b11[j] * p0 + b12[j] * p1;
                    let v1 = a21[j] * u0 + a22[j] * v0 + b21[j] * p0 + b22[j] * p1;
                    let u2 = a11[j] * u1 + a12[j] * v1 + b11[j] * p1 + b12[j] * p2;
                    let v2 = a21[j] * u1 + a22[j] * v1 + b21[j] * p1 + b22[j] * p2;
                    // One expression, not a conditional assignment (which LLVM turns
                    // into a masked store, microcoded and slow on AMD cores); `larger`
                    // is one MAXPD.
                    peak[j] = larger(u2.abs(), larger(u1.abs(), peak[j]));
                    u[j] = u2;
                    v[j] = v2;
                }
            }
            if part.len().is_multiple_of(2) {
                let (p0, p1) = (-part[part.len() - 2], -part[part.len() - 1]);
                for j in 0..lanes {
                    let (u0, v0) = (u[j], v[j]);
                    let un = a11[j] * u0 + a12[j] * v0 + b11[j] * p0 + b12[j] * p1;
                    let vn = a21[j] * u0 + a22[j] * v0 + b21[j] * p0 + b22[j] * p1;
                    peak[j] = larger(un.abs(), peak[j]);
                    u[j] = un;
                    v[j] = vn;
                }
            }
            seg_peak[seg] = peak;
        }
        for j in 0..n {
            if peak[j] == 0.0 {
                out.push(0.0);
                continue;
            }
            let c = lane_coefficients(&cf, j);
            let step = |u0: f64, v0: f64, i: usize| c.step(u0, v0, accel[i], accel[i + 1]);
            // The segment of the first largest sample, run again from its saved state:
            // step k (the state after it is the largest sample) and the state before it.
            let seg = seg_peak.iter().position(|p| p[j] == peak[j]).unwrap_or(0);
            let (mut uu, mut vv) = (seg_u[seg][j], seg_v[seg][j]);
            let mut best_so_far = if seg == 0 { 0.0 } else { seg_peak[seg - 1][j] };
            let (mut k, mut pu, mut pv) = (seg * SEGMENT_STEPS, 0.0, 0.0);
            for i in seg * SEGMENT_STEPS..((seg + 1) * SEGMENT_STEPS).min(steps) {
                let (un, vn) = step(uu, vv, i);
                if un.abs() > best_so_far {
                    best_so_far = un.abs();
                    (k, pu, pv) = (i, uu, vv);
                }
                (uu, vv) = (un, vn);
            }
            let (u1, v1) = step(pu, pv, k);
            let mut best = peak[j].max(hermite_interior_peak(pu, pv, u1, v1, dt));
            if k + 2 < accel.len() {
                let (u2, v2) = step(u1, v1, k + 1);
                best = best.max(hermite_interior_peak(u1, v1, u2, v2, dt));
            }
            out.push(best);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The single-sweep search this module used before the segmented one (it tracked
    /// the peak's step and state in the sweep itself): the reference the segmented
    /// search must equal bit for bit.
    fn reference_peak_displacements(accel: &[f64], dt: f64, periods_s: &[f64], zeta: f64) -> Vec<f64> {
        let mut out = Vec::with_capacity(periods_s.len());
        for chunk in period_blocks(periods_s) {
            let n = chunk.len();
            let cf = block_coefficients(chunk, zeta, dt);
            let [a11, a12, a21, a22, b11, b12, b21, b22] = &cf;
            let mut u = [0.0f64; BLOCK];
            let mut v = [0.0f64; BLOCK];
            let mut peak = [0.0f64; BLOCK];
            // Step index k (state at sample k+1 is the sampled max) and the state at sample k.
            let mut at = [0.0f64; BLOCK];
            let mut pu = [0.0f64; BLOCK];
            let mut pv = [0.0f64; BLOCK];
            for (k, w) in accel.windows(2).enumerate() {
                let (p0, p1) = (-w[0], -w[1]);
                let kf = k as f64;
                for j in 0..n {
                    let (u0, v0) = (u[j], v[j]);
                    let un = a11[j] * u0 + a12[j] * v0 + b11[j] * p0 + b12[j] * p1;
                    let vn = a21[j] * u0 + a22[j] * v0 + b21[j] * p0 + b22[j] * p1;
                    let better = un.abs() > peak[j];
                    peak[j] = if better { un.abs() } else { peak[j] };
                    at[j] = if better { kf } else { at[j] };
                    pu[j] = if better { u0 } else { pu[j] };
                    pv[j] = if better { v0 } else { pv[j] };
                    u[j] = un;
                    v[j] = vn;
                }
            }
            for j in 0..n {
                if peak[j] == 0.0 {
                    continue;
                }
                let k = at[j] as usize;
                let c = lane_coefficients(&cf, j);
                let step = |u0: f64, v0: f64, i: usize| c.step(u0, v0, accel[i], accel[i + 1]);
                let (u1, v1) = step(pu[j], pv[j], k);
                let mut best = peak[j].max(hermite_interior_peak(pu[j], pv[j], u1, v1, dt));
                if k + 2 < accel.len() {
                    let (u2, v2) = step(u1, v1, k + 1);
                    best = best.max(hermite_interior_peak(u1, v1, u2, v2, dt));
                }
                peak[j] = best;
            }
            out.extend_from_slice(&peak[..n]);
        }
        out
    }

    #[test]
    fn segmented_peak_search_equals_the_single_sweep_bit_for_bit() {
        let periods = log_periods(0.01, 10.0, 200);
        let noise = |n: usize, seed: u64| -> Vec<f64> {
            let mut s = seed;
            (0..n)
                .map(|i| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * (1.0 + (i as f64 * 0.003).sin())
                })
                .collect()
        };
        let mut records = vec![
            noise(6001, 1),
            noise(129, 2),
            noise(128, 3),
            noise(2, 4),
            vec![0.0; 700],
            (0..3000).map(|i| if i == 128 || i == 256 { 1.0 } else { 0.0 }).collect::<Vec<_>>(),
        ];
        // Equal sampled peaks in two segments: the first one must be taken.
        let mut twin = vec![0.0; 1200];
        twin[100] = 1.0;
        twin[900] = 1.0;
        records.push(twin);
        for (r, a) in records.iter().enumerate() {
            for zeta in [0.02, 0.05] {
                let got = peak_displacements(a, 0.01, &periods, zeta);
                let portable = peak_displacements_portable(a, 0.01, &periods, zeta);
                let want = reference_peak_displacements(a, 0.01, &periods, zeta);
                assert_eq!(got.len(), want.len());
                assert_eq!(portable.len(), want.len());
                for (p, ((x, y), z)) in got.iter().zip(&want).zip(&portable).enumerate() {
                    assert_eq!(x.to_bits(), y.to_bits(), "record {r}, period {p}: {x} vs {y}");
                    assert_eq!(z.to_bits(), y.to_bits(), "portable, record {r}, period {p}: {z} vs {y}");
                }
            }
        }
    }

    #[test]
    fn harmonic_steady_state_amplitude() {
        // a_g = A sin(W t): the steady-state amplitude is A / sqrt((w^2-W^2)^2 + (2 z w W)^2).
        // Long record, heavy damping so the transient dies: check Sd against the closed form.
        let (amp, big_w, zeta) = (1.0, 2.0 * PI * 0.7, 0.2);
        let dt = 0.002;
        let a: Vec<f64> = (0..40_000).map(|i| amp * (big_w * i as f64 * dt).sin()).collect();
        let t = 1.0;
        let w = 2.0 * PI / t;
        // Skip the transient by taking the peak over the last half only.
        let (u, _) = sdof_history(&a, dt, w, zeta);
        let tail_peak = u[20_000..].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let exact = amp / ((w * w - big_w * big_w).powi(2) + (2.0 * zeta * w * big_w).powi(2)).sqrt();
        assert_relative_eq!(tail_peak, exact, max_relative = 1e-4);
    }

    #[test]
    fn constant_acceleration_static_then_free() {
        // A step of constant acceleration a0 held forever: undamped u oscillates between 0
        // and -2 a0 / w^2 (dynamic amplification 2).
        let dt = 0.01;
        let a = vec![1.0; 2000];
        let w = 2.0 * PI;
        let sd = peak_displacements(&a, dt, &[1.0], 0.0);
        // First sample pair is 1,1 (a constant from t=0): exact peak 2/w^2.
        assert_relative_eq!(sd[0], 2.0 / (w * w), max_relative = 1e-6);
    }

    #[test]
    fn blocked_kernel_matches_scalar_history() {
        // The refined peak is never below the sampled peak of the independent scalar
        // recurrence and equals the continuous peak.
        let dt = 0.002;
        let a: Vec<f64> = (0..6000).map(|i| ((i as f64) * 0.037).sin() * (i as f64 * 0.0011).cos()).collect();
        let periods = log_periods(0.5, 5.0, 20);
        let sd = peak_displacements(&a, dt, &periods, 0.05);
        for (k, &t) in periods.iter().enumerate() {
            let (u, _) = sdof_history(&a, dt, 2.0 * PI / t, 0.05);
            let p = u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            // The continuous peak: the same linear input refined 8 times (exact recurrence).
            let fine: Vec<f64> = (0..(a.len() - 1) * 8 + 1)
                .map(|i| {
                    let (q, r) = (i / 8, i % 8);
                    if q + 1 >= a.len() { a[a.len() - 1] } else { a[q] + (a[q + 1] - a[q]) * r as f64 / 8.0 }
                })
                .collect();
            let (uf, _) = sdof_history(&fine, dt / 8.0, 2.0 * PI / t, 0.05);
            let pf = uf.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(sd[k] >= p * (1.0 - 1e-12), "T = {t}: {} below sampled {p}", sd[k]);
            assert_relative_eq!(sd[k], pf, max_relative = 1e-5);
        }
    }

    #[test]
    fn peak_between_samples_matches_fine_sampling() {
        // Coarse record (dt = 0.02 s) at T = 0.2 s: the continuous peak is the sampled peak
        // of the same piecewise-linear input integrated with 40 substeps (exact recurrence).
        let dt = 0.02;
        // Broadband pseudo-random input (an LCG), as records are: one dominant cycle.
        let mut state = 12345u64;
        let a: Vec<f64> = (0..1500)
            .map(|i| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let r = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                r * (-(i as f64 - 300.0).powi(2) / 2e4).exp()
            })
            .collect();
        let k = 40;
        let fine: Vec<f64> = (0..(a.len() - 1) * k + 1)
            .map(|i| {
                let (q, r) = (i / k, i % k);
                if q + 1 >= a.len() { a[a.len() - 1] } else { a[q] + (a[q + 1] - a[q]) * r as f64 / k as f64 }
            })
            .collect();
        for t in [0.2, 0.5, 1.0] {
            let (u, _) = sdof_history(&fine, dt / k as f64, 2.0 * PI / t, 0.05);
            let exact = u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let sd = peak_displacements(&a, dt, &[t], 0.05)[0];
            assert_relative_eq!(sd, exact, max_relative = 2e-3);
        }
    }

    #[test]
    fn grid_validation() {
        assert!(SpectrumGrid::new(vec![1.0], 1.0).is_err());
        assert!(SpectrumGrid::new(vec![0.0], 0.05).is_err());
        assert!(SpectrumGrid::new(vec![], 0.05).is_err());
        let g = SpectrumGrid::study_default();
        assert_eq!(g.periods_s().len(), 200);
        assert_relative_eq!(g.periods_s()[199], 5.0, max_relative = 1e-12);
    }
}
