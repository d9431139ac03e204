//! The modulated, filtered white-noise process shared by both stochastic models, and
//! the high-pass filter that brings velocity and displacement back to rest.
//!
//! Rezaeian and Der Kiureghian (2008, 2010), Eq. (3) of the 2010 paper:
//!
//! ```text
//! x(t) = q(t) * sum_i h[t - t_i, lambda(t_i)] w_i / sigma_h(t),
//! sigma_h(t)^2 = sum_i h[t - t_i, lambda(t_i)]^2,     t_i <= t,
//! h(t, lambda) = omega_f / sqrt(1 - zeta^2) exp(-zeta omega_f t) sin(omega_f sqrt(1 - zeta^2) t)
//! ```
//!
//! with w_i independent standard normal pulses at the sample times t_i = i dt and the
//! filter frequency omega_f(t_i) taken at the *pulse* time, as the model defines it (the
//! filter is not a time-varying ODE). No FFT applies to a filter that changes with the
//! pulse time, so the sum is evaluated directly: each pulse's impulse response is a
//! damped phasor advanced by one complex multiplication per sample, all active pulses
//! are advanced together (a loop without dependencies between iterations, which the
//! compiler vectorises), and a pulse is dropped once its envelope exp(-zeta omega_f t)
//! has decayed below [`PULSE_DECAY_TOLERANCE`]. The normalisation sigma_h(t) is summed
//! over the same pulses, so x(t) has unit variance before the modulation.

/// A pulse's impulse response is dropped once its envelope has fallen below this
/// fraction of its initial amplitude (exp(-6.9)): the neglected tail carries less than
/// 1e-6 of the pulse's energy, so x and sigma_h change by less than 2e-3 relative.
pub const PULSE_DECAY_TOLERANCE: f64 = 1e-3;

/// Filter damping ratios are kept in [1e-3, 0.995]: at zeta = 1 the underdamped impulse
/// response degenerates (omega_d = 0); 0.995 differs from it by less than 0.1 % in
/// response.
const ZETA_MAX: f64 = 0.995;
const ZETA_MIN: f64 = 1e-3;

/// x(t) of the module docs for the modulating samples `q` (m/s^2), the filter
/// frequencies at the pulse times `omega_rad_s` and the white-noise pulses `w` (all of
/// the record's length), filter damping `zeta` and step `dt_s`.
pub fn modulated_filtered_noise(q: &[f64], omega_rad_s: &[f64], zeta: f64, w: &[f64], dt_s: f64) -> Vec<f64> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the only precondition of the AVX2 build of the same function is a CPU
        // with AVX2, checked on the line above. Without FMA (Rust never contracts a * b + c)
        // both builds round every operation alike, so their results are bit-identical.
        #[allow(unsafe_code)]
        return unsafe { modulated_filtered_noise_avx2(q, omega_rad_s, zeta, w, dt_s) };
    }
    modulated_filtered_noise_portable(q, omega_rad_s, zeta, w, dt_s)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn modulated_filtered_noise_avx2(q: &[f64], omega_rad_s: &[f64], zeta: f64, w: &[f64], dt_s: f64) -> Vec<f64> {
    kernel::<true>(q, omega_rad_s, zeta, w, dt_s)
}

/// [`modulated_filtered_noise`] for any CPU (the loop vectorised by the compiler, SSE2
/// lanes on x86-64).
fn modulated_filtered_noise_portable(q: &[f64], omega_rad_s: &[f64], zeta: f64, w: &[f64], dt_s: f64) -> Vec<f64> {
    kernel::<false>(q, omega_rad_s, zeta, w, dt_s)
}

/// The phasor sum; `AVX2` selects the explicit AVX2 lanes, and is true only in
/// [`modulated_filtered_noise_avx2`] (a CPU with AVX2).
#[inline(always)]
fn kernel<const AVX2: bool>(q: &[f64], omega_rad_s: &[f64], zeta: f64, w: &[f64], dt_s: f64) -> Vec<f64> {
    let n = q.len();
    debug_assert!(omega_rad_s.len() == n && w.len() == n);
    let zeta = zeta.clamp(ZETA_MIN, ZETA_MAX);
    let sq = (1.0 - zeta * zeta).sqrt();
    // Per-pulse constants: the one-step phasor (zr, zi), the amplitude times the pulse
    // (aw) and the squared amplitude (a2), and the pulse's lifetime in samples.
    let mut zr = vec![0.0; n];
    let mut zi = vec![0.0; n];
    let mut aw = vec![0.0; n];
    let mut a2 = vec![0.0; n];
    let mut life = vec![0usize; n];
    let tol_ln = -PULSE_DECAY_TOLERANCE.ln();
    for i in 0..n {
        let om = omega_rad_s[i].max(1e-6);
        let decay = (-zeta * om * dt_s).exp();
        let ph = om * sq * dt_s;
        zr[i] = decay * ph.cos();
        zi[i] = decay * ph.sin();
        let amp = om / sq;
        aw[i] = amp * w[i];
        a2[i] = amp * amp;
        life[i] = (tol_ln / (zeta * om * dt_s)).ceil() as usize + 1;
    }
    // Current phasors of the active pulses (re, im); pulse i starts at 1 + 0i at t_i.
    let mut pr = vec![0.0; n];
    let mut pi = vec![0.0; n];
    let mut x = vec![0.0; n];
    let mut start = 0usize;
    for k in 0..n {
        pr[k] = 1.0;
        pi[k] = 0.0;
        while start < k && k - start > life[start] {
            start += 1;
        }
        let (prs, pis) = (&mut pr[start..=k], &mut pi[start..=k]);
        let (zrs, zis, aws, a2s) = (&zr[start..=k], &zi[start..=k], &aw[start..=k], &a2[start..=k]);
        let m = prs.len();
        let body = m - m % 4;
        #[cfg(target_arch = "x86_64")]
        let (mut y, mut s2) = if AVX2 {
            // SAFETY: `AVX2` is true only in the AVX2 build, which runs on CPUs with AVX2.
            #[allow(unsafe_code)]
            unsafe {
                advance_avx2(&mut prs[..body], &mut pis[..body], &zrs[..body], &zis[..body], &aws[..body], &a2s[..body])
            }
        } else {
            advance(&mut prs[..body], &mut pis[..body], &zrs[..body], &zis[..body], &aws[..body], &a2s[..body])
        };
        #[cfg(not(target_arch = "x86_64"))]
        let (mut y, mut s2) =
            advance(&mut prs[..body], &mut pis[..body], &zrs[..body], &zis[..body], &aws[..body], &a2s[..body]);
        for j in body..m {
            let (re, im) = (prs[j], pis[j]);
            y[0] += aws[j] * im;
            s2[0] += a2s[j] * im * im;
            prs[j] = re * zrs[j] - im * zis[j];
            pis[j] = re * zis[j] + im * zrs[j];
        }
        let yy = (y[0] + y[1]) + (y[2] + y[3]);
        let ss = (s2[0] + s2[1]) + (s2[2] + s2[3]);
        x[k] = if ss > 0.0 { q[k] * yy / ss.sqrt() } else { 0.0 };
    }
    x
}

/// Advances the pulses' phasors (re, im) by one step (z) and returns the lane sums of
/// aw im and a2 im^2: lane l sums the pulses l, l + 4, ... in order. The slices hold a
/// whole number of lanes of four.
#[inline(always)]
fn advance(pr: &mut [f64], pi: &mut [f64], zr: &[f64], zi: &[f64], aw: &[f64], a2: &[f64]) -> ([f64; 4], [f64; 4]) {
    let (mut y, mut s2) = ([0.0f64; 4], [0.0f64; 4]);
    for ((((pr4, pi4), zr4), zi4), (aw4, a24)) in pr
        .chunks_exact_mut(4)
        .zip(pi.chunks_exact_mut(4))
        .zip(zr.chunks_exact(4))
        .zip(zi.chunks_exact(4))
        .zip(aw.chunks_exact(4).zip(a2.chunks_exact(4)))
    {
        for l in 0..4 {
            let (re, im) = (pr4[l], pi4[l]);
            y[l] += aw4[l] * im;
            s2[l] += a24[l] * im * im;
            pr4[l] = re * zr4[l] - im * zi4[l];
            pi4[l] = re * zi4[l] + im * zr4[l];
        }
    }
    (y, s2)
}

/// [`advance`] in explicit AVX2 lanes: the same operations in the same order on each
/// lane (no FMA), so the same bits, 1.8 times faster than the compiler's vectorisation
/// of [`advance`] for AVX2 (which leaves the lane sums partly scalar).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(unsafe_code)]
fn advance_avx2(
    pr: &mut [f64],
    pi: &mut [f64],
    zr: &[f64],
    zi: &[f64],
    aw: &[f64],
    a2: &[f64],
) -> ([f64; 4], [f64; 4]) {
    use std::arch::x86_64::*;
    let n = pr.len();
    assert!(n.is_multiple_of(4) && pi.len() == n && zr.len() == n && zi.len() == n && aw.len() == n && a2.len() == n);
    let mut yv = _mm256_setzero_pd();
    let mut sv = _mm256_setzero_pd();
    for c in (0..n).step_by(4) {
        // SAFETY: c + 4 <= n, the length of every slice (asserted above); unaligned
        // loads and stores.
        unsafe {
            let re = _mm256_loadu_pd(pr.as_ptr().add(c));
            let im = _mm256_loadu_pd(pi.as_ptr().add(c));
            let zrv = _mm256_loadu_pd(zr.as_ptr().add(c));
            let ziv = _mm256_loadu_pd(zi.as_ptr().add(c));
            let awv = _mm256_loadu_pd(aw.as_ptr().add(c));
            let a2v = _mm256_loadu_pd(a2.as_ptr().add(c));
            yv = _mm256_add_pd(yv, _mm256_mul_pd(awv, im));
            sv = _mm256_add_pd(sv, _mm256_mul_pd(_mm256_mul_pd(a2v, im), im));
            _mm256_storeu_pd(pr.as_mut_ptr().add(c), _mm256_sub_pd(_mm256_mul_pd(re, zrv), _mm256_mul_pd(im, ziv)));
            _mm256_storeu_pd(pi.as_mut_ptr().add(c), _mm256_add_pd(_mm256_mul_pd(re, ziv), _mm256_mul_pd(im, zrv)));
        }
    }
    let (mut y, mut s2) = ([0.0f64; 4], [0.0f64; 4]);
    // SAFETY: each array holds four f64, the width of the store.
    unsafe {
        _mm256_storeu_pd(y.as_mut_ptr(), yv);
        _mm256_storeu_pd(s2.as_mut_ptr(), sv);
    }
    (y, s2)
}

/// High-pass filter of Rezaeian and Der Kiureghian (2010, section 2.3): the simulated
/// acceleration x(t) drives a critically damped oscillator
/// u'' + 2 omega_c u' + omega_c^2 u = x(t), and the corrected acceleration is its
/// response u''(t) = x - 2 omega_c u' - omega_c^2 u. Because u and u' are the
/// velocity and displacement of the corrected motion, both return to rest once the
/// oscillator has come to rest, with no baseline fit. The step is exact for x linear
/// between samples (the critically damped transition matrix; a particular solution of
/// the linear forcing).
pub fn critically_damped_highpass(x: &[f64], dt_s: f64, corner_hz: f64) -> Vec<f64> {
    let w = 2.0 * std::f64::consts::PI * corner_hz;
    let h = dt_s;
    let e = (-w * h).exp();
    // Transition of the homogeneous solution over one step.
    let (m11, m12, m21, m22) = (e * (1.0 + w * h), e * h, -e * w * w * h, e * (1.0 - w * h));
    let (mut u, mut v) = (0.0f64, 0.0f64);
    let mut out = Vec::with_capacity(x.len());
    out.push(x.first().copied().unwrap_or(0.0));
    for s in x.windows(2) {
        // Forcing c0 + c1 t on the step; particular solution up(t) = (c0 + c1 t - 2 c1 / w) / w^2.
        let (c0, c1) = (s[0], (s[1] - s[0]) / h);
        let up0 = (c0 - 2.0 * c1 / w) / (w * w);
        let vp = c1 / (w * w);
        let (du, dv) = (u - up0, v - vp);
        let (du1, dv1) = (m11 * du + m12 * dv, m21 * du + m22 * dv);
        u = du1 + up0 + vp * h;
        v = dv1 + vp;
        out.push(s[1] - 2.0 * w * v - w * w * u);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Direct O(n^2) evaluation of the sum, for checking the phasor recursion.
    fn direct(q: &[f64], om: &[f64], zeta: f64, w: &[f64], dt: f64) -> Vec<f64> {
        let sq = (1.0 - zeta * zeta).sqrt();
        (0..q.len())
            .map(|k| {
                let (mut y, mut s2) = (0.0, 0.0);
                for i in 0..=k {
                    let t = (k - i) as f64 * dt;
                    let h = om[i] / sq * (-zeta * om[i] * t).exp() * (om[i] * sq * t).sin();
                    y += h * w[i];
                    s2 += h * h;
                }
                if s2 > 0.0 { q[k] * y / s2.sqrt() } else { 0.0 }
            })
            .collect()
    }

    #[test]
    fn phasor_sum_equals_direct_sum() {
        let n = 600;
        let dt = 0.01;
        let q: Vec<f64> = (0..n).map(|i| (i as f64 * dt).sin().abs() + 0.1).collect();
        let om: Vec<f64> = (0..n).map(|i| 2.0 * std::f64::consts::PI * (6.0 - 0.5 * i as f64 * dt)).collect();
        let w: Vec<f64> = (0..n).map(|i| ((i * 7919 % 1000) as f64 / 500.0) - 1.0).collect();
        let a = modulated_filtered_noise(&q, &om, 0.3, &w, dt);
        let b = direct(&q, &om, 0.3, &w, dt);
        // The dispatched build (AVX2 where the CPU has it) and the portable one agree
        // bit for bit.
        let portable = modulated_filtered_noise_portable(&q, &om, 0.3, &w, dt);
        assert!(a.iter().zip(&portable).all(|(x, y)| x.to_bits() == y.to_bits()));
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let err = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(err < 2e-3 * scale, "max error {err} of {scale}");
    }

    #[test]
    fn highpass_matches_fine_time_stepping_and_returns_to_rest() {
        // A one-sided acceleration pulse (net velocity 1 m/s) followed by silence.
        let dt = 0.01;
        let n = 4000;
        let x: Vec<f64> = (0..n).map(|i| if i < 100 { 1.0 } else { 0.0 }).collect();
        let y = critically_damped_highpass(&x, dt, 0.2);
        // Reference: RK4 with 100 sub-steps per sample on the same piecewise-linear input.
        let w = 2.0 * std::f64::consts::PI * 0.2;
        let (mut u, mut v) = (0.0f64, 0.0f64);
        let f = |u: f64, v: f64, p: f64| (v, p - 2.0 * w * v - w * w * u);
        let sub = 100;
        let h = dt / sub as f64;
        for k in 0..n - 1 {
            for j in 0..sub {
                let p0 = x[k] + (x[k + 1] - x[k]) * j as f64 / sub as f64;
                let pm = x[k] + (x[k + 1] - x[k]) * (j as f64 + 0.5) / sub as f64;
                let p1 = x[k] + (x[k + 1] - x[k]) * (j as f64 + 1.0) / sub as f64;
                let k1 = f(u, v, p0);
                let k2 = f(u + 0.5 * h * k1.0, v + 0.5 * h * k1.1, pm);
                let k3 = f(u + 0.5 * h * k2.0, v + 0.5 * h * k2.1, pm);
                let k4 = f(u + h * k3.0, v + h * k3.1, p1);
                u += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                v += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            }
            let a = x[k + 1] - 2.0 * w * v - w * w * u;
            assert!((a - y[k + 1]).abs() < 1e-9, "step {k}: {a} vs {}", y[k + 1]);
        }
        // Velocity and displacement of the corrected motion are back to rest (to the
        // accuracy of trapezoidal integration of the sampled acceleration).
        let (vel, disp) = crate::integrate::velocity_displacement(&y, dt, crate::BaselineCorrection::None);
        let peak = |s: &[f64]| s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (pgv, pgd) = (peak(&vel), peak(&disp));
        let (ve, de) = (vel.last().unwrap().abs(), disp.last().unwrap().abs());
        assert!(ve < 1e-3 * pgv && de < 1e-2 * pgd, "v_end {ve} of {pgv}, d_end {de} of {pgd}");
    }

    /// The critically damped high-pass's gain is r^2 / (1 + r^2) at r = f / f_c (its
    /// transfer function u''/x = s^2 / (s + w_c)^2); a fourth-order Butterworth's is
    /// 1 / sqrt(1 + r^-8) in one pass and 1 / (1 + r^-4) as a second-order filter run
    /// forward and backward. The claims of the module docs of `synth`: below 8 %
    /// difference from 3.4 f_c up, 12-14 % at 2.5 f_c. The discrete filter's steady-state
    /// gain on a sine at 2.5 f_c and 5 f_c is the closed form within 0.2 %.
    #[test]
    fn highpass_gain_against_butterworth() {
        let crit = |r: f64| r * r / (1.0 + r * r);
        let bw_one = |r: f64| 1.0 / (1.0 + r.powi(-8)).sqrt();
        let bw_fb = |r: f64| 1.0 / (1.0 + r.powi(-4));
        for r in [3.4, 4.0, 6.0, 10.0] {
            for bw in [bw_one(r), bw_fb(r)] {
                assert!((bw - crit(r)) / bw < 0.08, "r = {r}: {} vs {bw}", crit(r));
            }
        }
        let d = |bw: f64| (bw - crit(2.5)) / bw;
        assert!((0.11..0.14).contains(&d(bw_fb(2.5))) && (0.13..0.14).contains(&d(bw_one(2.5))));
        assert!(d(bw_one(3.3)) > 0.08, "3.4 f_c is the threshold, not a loose bound");
        // The discrete filter: a 0.2 Hz corner, sines at 0.5 and 1 Hz, dt 0.005 s.
        let (fc, dt) = (0.2, 0.005);
        for r in [2.5, 5.0] {
            let f = r * fc;
            let n = (60.0 / dt) as usize;
            let x: Vec<f64> = (0..n).map(|i| (2.0 * std::f64::consts::PI * f * i as f64 * dt).sin()).collect();
            let y = critically_damped_highpass(&x, dt, fc);
            // Amplitude over the last 20 s (the transient has decayed: exp(-2 pi 0.2 40)).
            let amp = y[n - (20.0 / dt) as usize..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!((amp / crit(r) - 1.0).abs() < 2e-3, "r = {r}: gain {amp} vs {}", crit(r));
            // Two passes (the near-fault residual): the square of the gain (0.743 at
            // 2.5 f_c, 0.925 at 5 f_c), rolling off as r^4 below the corner.
            let y2 = critically_damped_highpass(&y, dt, fc);
            let amp2 = y2[n - (20.0 / dt) as usize..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!((amp2 / crit(r).powi(2) - 1.0).abs() < 4e-3, "r = {r}: two-pass gain {amp2}");
        }
    }
}
