//! Tests of the modulated filtered noise (`synth::noise`).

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
    assert!(err < 1e-4 * scale, "max error {err} of {scale}");
}

/// Filters of both models' forms (far field: a linear fall to the 0.3 Hz floor;
/// near fault: clamped before t_01 and after t_99), slow and fast drifts, rising
/// frequencies, light and heavy damping: the windowed sum (chirp and direct
/// windows as planned), the all-direct sum and the O(n^2) definition agree.
#[test]
fn chirp_and_direct_agree_with_the_definition() {
    let two_pi = 2.0 * std::f64::consts::PI;
    let dt = 0.005;
    let n = 3000;
    let t = move |i: usize| i as f64 * dt;
    type Filter = Box<dyn Fn(usize) -> f64>;
    let filters: Vec<(&str, f64, Filter)> = vec![
        ("far field to the floor", 0.2, Box::new(move |i| two_pi * (4.0 - 0.5 * t(i)).max(0.3))),
        ("slow fall, light damping", 0.05, Box::new(move |i| two_pi * (3.0 - 0.05 * t(i)))),
        ("rising, heavy damping", 0.6, Box::new(move |i| two_pi * (2.0 + 0.4 * t(i)))),
        ("near-fault clamps", 0.15, Box::new(move |i| two_pi * (5.0 - 0.3 * (t(i).clamp(2.0, 11.0) - 4.0)))),
        ("constant", 0.3, Box::new(move |_| two_pi * 2.5)),
        ("very light damping", 0.01, Box::new(move |i| two_pi * (6.0 - 0.2 * t(i)))),
    ];
    let q: Vec<f64> = (0..n).map(|i| (t(i) / 3.0).min(1.0) * (-(t(i) - 8.0).max(0.0) / 4.0).exp()).collect();
    let w: Vec<f64> = (0..n).map(|i| (((i * 7919 + 13) % 1000) as f64 / 500.0) - 1.0).collect();
    let mut chirped = 0;
    for (name, zeta, f) in &filters {
        let om: Vec<f64> = (0..n).map(f).collect();
        let planned = kernel::<false>(&q, &om, *zeta, &w, dt, Ways::Planned);
        let direct_only = kernel::<false>(&q, &om, *zeta, &w, dt, Ways::DirectOnly);
        let dispatched = modulated_filtered_noise(&q, &om, *zeta, &w, dt);
        let reference = direct(&q, &om, *zeta, &w, dt);
        let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let err = |a: &[f64]| a.iter().zip(&reference).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale;
        let apart = planned.iter().zip(&direct_only).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale;
        // The chirp windows follow their pulses at least as long as the direct sum
        // (to the slowest pulse's lags), so the two differ by tails below 1e-6.
        assert!(apart < 1e-5, "{name}: planned and direct sums {apart:e} apart");
        // The AVX2 build (where the CPU has it) rounds exactly as the portable one.
        assert!(
            dispatched.iter().zip(&planned).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{name}: dispatched and portable builds differ"
        );
        assert!(err(&planned) < 5e-5, "{name}: planned sum off by {:e} of the peak", err(&planned));
        assert!(err(&direct_only) < 5e-5, "{name}: direct sum off by {:e}", err(&direct_only));
        assert!(err(&dispatched) < 5e-5, "{name}: dispatched build off by {:e}", err(&dispatched));
        let plan = plan_windows(&om, (*zeta).clamp(ZETA_MIN, ZETA_MAX), dt);
        let covered: usize = plan
            .iter()
            .map(|w| match w {
                Window::Chirp { len, .. } | Window::Direct { len, .. } => *len,
            })
            .sum();
        assert_eq!(covered, n, "{name}: the windows cover every pulse once");
        chirped += plan.iter().filter(|w| matches!(w, Window::Chirp { .. })).count();
    }
    // The chirp path is taken (the study's filters are of these forms).
    assert!(chirped >= 6, "{chirped} chirp windows");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
    /// Any linear filter with a floor (both models' forms), any damping and record
    /// length: the planned sum (chirp windows where they pay) agrees with the all-
    /// direct sum, and every value is finite (about 40 % of such cases take chirp
    /// windows; 2.8e-6 of the peak apart at most over 300 cases).
    #[test]
    fn planned_and_direct_sums_agree_for_any_filter(
        n in 300usize..2500, zeta in 0.01f64..0.8, f0 in 0.5f64..12.0, slope in -0.6f64..0.3,
        dt in proptest::sample::select(vec![0.005f64, 0.01, 0.02]), seed in 0u64..1000,
    ) {
        let om: Vec<f64> = (0..n).map(|i| 2.0 * std::f64::consts::PI * (f0 + slope * i as f64 * dt).max(0.3)).collect();
        let q: Vec<f64> = (0..n).map(|i| (i as f64 / 50.0).min(1.0)).collect();
        let mut st = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
        let w: Vec<f64> = (0..n)
            .map(|_| {
                st = st.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (st >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect();
        let planned = modulated_filtered_noise(&q, &om, zeta, &w, dt);
        let direct_only = kernel::<false>(&q, &om, zeta, &w, dt, Ways::DirectOnly);
        let scale = direct_only.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        proptest::prop_assert!(planned.iter().all(|v| v.is_finite()));
        let apart = planned.iter().zip(&direct_only).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        proptest::prop_assert!(apart <= 1e-5 * scale, "apart {apart:e} of {scale:e}");
    }
}

/// Records of 0, 1, 2 and 70 samples, the damping at its floor and a frequency
/// that jumps: no panic, finite values, zero at the first sample, and the O(n^2)
/// definition matched.
#[test]
fn short_records_and_extreme_filters() {
    for n in [0usize, 1, 2, 70] {
        let q = vec![1.0; n];
        let w: Vec<f64> = (0..n).map(|i| if i % 2 == 0 { 1.0 } else { -0.5 }).collect();
        for (zeta, jump) in [(1e-4, false), (0.3, true), (0.999, false)] {
            let om: Vec<f64> = (0..n).map(|i| if jump && i > n / 2 { 40.0 } else { 12.0 + 0.01 * i as f64 }).collect();
            let x = modulated_filtered_noise(&q, &om, zeta, &w, 0.01);
            assert_eq!(x.len(), n);
            assert!(x.iter().all(|v| v.is_finite()));
            if n > 0 {
                assert_eq!(x[0], 0.0);
            }
            let reference = direct(&q, &om, zeta.clamp(ZETA_MIN, ZETA_MAX), &w, 0.01);
            for (a, b) in x.iter().zip(&reference) {
                assert!((a - b).abs() < 1e-4, "n {n}, zeta {zeta}: {a} vs {b}");
            }
        }
    }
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
