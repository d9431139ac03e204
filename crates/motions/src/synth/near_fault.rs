//! Near-fault model of Dabaghi and Der Kiureghian (2017, "Stochastic model for
//! simulation of near-fault ground motions", EESD 46:963-984; 2018, "Simulation of
//! orthogonal horizontal components of near-fault ground motion for specified
//! earthquake source and site characteristics", EESD 47:1369-1393), strike-normal
//! component.
//!
//! A pulse-like motion is a velocity pulse (the modified Mavroeidis-Papageorgiou pulse
//! of DK 2017, Eq. (2)-(3), with the residual displacement removed) plus a residual
//! modulated, filtered white noise; a non-pulse-like motion is the filtered noise
//! alone. The probability that a motion is pulse-like is Shahi and Baker's (2014)
//! logistic model of the site-source geometry. The transformed model parameters
//! nu = beta' x + e follow from the regressors x of [`regressors`] and correlated normal
//! residuals e (tables in `near_fault_tables.rs`).
//!
//! The coefficient table has eight columns. rockfrag reads them as
//! `[1, M, max(M - 6.5, 0), ln sqrt(R^2 + 6^2), M ln sqrt(R^2 + 6^2), F min(Z_tor, 1),
//! ln min(V_s30, 1100), s_or_d]` (smelt builds a seven-term vector against the
//! eight-column table). This is the order in which every row gives the trends of the
//! data: saturation of V_p with M (the M and hinge coefficients cancel exactly),
//! magnitude-dependent geometric spreading of I_a, f_mid increasing with V_s30, T_p
//! growing with M and s (2.7 s at M 7, near the 1.9-3.3 s of published T_p models) and
//! V_p = 0.45 m/s at M 7, R 10 km, V_s30 400 m/s (Bray and Rodriguez-Marek 2004: 0.57 m/s).

use super::near_fault_tables as t;
use super::{Fault, FromNormal, ModelParameters, PulseParameters, Scenario, correlated_normals};
use crate::error::Result;
use rand::Rng;
use std::f64::consts::PI;

/// Validity: M 6.0-7.9, R_rup 0-30 km (the near-fault records of the calibration),
/// V_s30 180-1100 m/s (the regression caps V_s30 at 1100 m/s).
pub const MAGNITUDE_RANGE: (f64, f64) = (6.0, 7.9);
/// R_rup range, km.
pub const RRUP_RANGE_KM: (f64, f64) = (0.0, 30.0);
/// V_s30 range, m/s.
pub const VS30_RANGE_M_S: (f64, f64) = (180.0, 1100.0);

/// Corner frequency of the high-pass filter, Hz: f_c = 10^(1.4071 - 0.3452 M)
/// (DK 2017).
pub fn corner_hz(magnitude: f64) -> f64 {
    10f64.powf(1.4071 - 0.3452 * magnitude)
}

/// Regressors of the predictive equations (see the module docs for the column order).
pub fn regressors(s: &Scenario) -> [f64; 8] {
    let m = s.magnitude;
    let lr = (s.rrup_km * s.rrup_km + 36.0).sqrt().ln();
    let f = match s.fault {
        Fault::StrikeSlip => 0.0,
        Fault::Reverse => 1.0,
    };
    [1.0, m, (m - 6.5).max(0.0), lr, m * lr, f * s.ztor_km.min(1.0), s.vs30_m_s.min(1100.0).ln(), s.s_or_d_km]
}

/// Median pulse period of the model's predictive equation, s: exp(beta_Tp' x) with the
/// regressors of [`regressors`] (DK 2018's T_p row; before the redraws of [`sample`],
/// which drop pulses longer than twice their peak time and so lower the sampled median
/// slightly). It grows by exp(0.670) per magnitude unit, against exp(1.11) in Baker
/// (2007, ln T_p = -6.45 + 1.11 M, sigma 0.56) and exp(1.075) in Shahi and Baker (2011,
/// ln T_p = -6.207 + 1.075 M, sigma 0.61): close to both at M 6-6.5, about half of them
/// at M 7.5 (`pulse_period_against_its_equation_and_published_models`).
pub fn median_pulse_period_s(s: &Scenario) -> f64 {
    normal_means(&t::BETA_PULSE, s)[1].exp()
}

/// Median pulse period of Baker (2007), s: ln T_p = -6.45 + 1.11 M (sigma 0.56), fitted
/// to the 91 pulse-like NGA records his wavelet classification found.
pub fn baker_2007_pulse_period_s(magnitude: f64) -> f64 {
    (-6.45 + 1.11 * magnitude).exp()
}

/// Median pulse period of Shahi and Baker (2011), s: ln T_p = -6.207 + 1.075 M (sigma
/// 0.61), fitted to the 179 pulse-like NGA records of their rotated classification.
pub fn shahi_baker_2011_pulse_period_s(magnitude: f64) -> f64 {
    (-6.207 + 1.075 * magnitude).exp()
}

/// Shahi and Baker (2014) probability that a near-fault motion is pulse-like.
pub fn pulse_probability(s: &Scenario) -> f64 {
    let (c0, c1, c2, c3) = match s.fault {
        Fault::StrikeSlip => (0.457, 0.126, 0.244, 0.013),
        Fault::Reverse => (0.304, 0.072, 0.208, 0.021),
    };
    1.0 / (1.0 + (c0 + c1 * s.rrup_km - c2 * s.s_or_d_km.max(0.0).sqrt() + c3 * s.theta_or_phi_deg).exp())
}

/// Means of the transformed parameters.
pub fn normal_means<const N: usize>(beta: &[[f64; 8]; N], s: &Scenario) -> [f64; N] {
    let x = regressors(s);
    std::array::from_fn(|i| beta[i].iter().zip(&x).map(|(b, x)| b * x).sum())
}

/// Residual parameters of one component from its seven normal values.
fn residual(nu: &[f64]) -> ModelParameters {
    let tr = FromNormal;
    let (a, b, c, lb) = t::FSLOPE_DOUBLE_EXP;
    let (za, zb, zlo, zhi) = t::LN_ZETA_BETA;
    ModelParameters {
        arias_m_s: nu[0].exp() / 100.0,
        d5_95_s: nu[1].exp(),
        d0_5_s: Some(nu[2].exp()),
        t_mid_s: nu[3].exp(),
        f_mid_hz: nu[4].exp(),
        f_slope_hz_s: tr.double_exponential(nu[5], a, b, c, lb),
        zeta_f: (zlo + (zhi - zlo) * tr.beta(nu[6], za, zb)).exp(),
        pulse: None,
    }
}

/// One draw of the parameters, pulse-like or not. Draws whose pulse would start before
/// the record (t_max,p < T_p gamma / 2) or whose durations are not ordered
/// (D_0-5 < D_0-30 < D_0-5 + D_5-95) are redrawn, as in the model's simulation
/// procedure.
pub fn sample(s: &Scenario, pulse_like: bool, rng: &mut impl Rng) -> Result<ModelParameters> {
    loop {
        let p = if pulse_like {
            let mu = normal_means(&t::BETA_PULSE, s);
            let e = correlated_normals(&t::CORR_PULSE, rng);
            let nu: [f64; 19] = std::array::from_fn(|i| mu[i] + t::SD_PULSE[i] * e[i]);
            let tr = FromNormal;
            let (ga, gb, glo, ghi) = t::GAMMA_BETA;
            let pulse = PulseParameters {
                vp_m_s: nu[0].exp() / 100.0,
                tp_s: nu[1].exp(),
                gamma: glo + (ghi - glo) * tr.beta(nu[2], ga, gb),
                nu_phase: t::NU_RANGE.0 + (t::NU_RANGE.1 - t::NU_RANGE.0) * tr.phi(nu[3]),
                t_max_s: nu[4].exp(),
            };
            let mut r = residual(&nu[5..12]);
            if pulse.t_max_s < 0.5 * pulse.tp_s * pulse.gamma {
                continue;
            }
            r.pulse = Some(pulse);
            r
        } else {
            let mu = normal_means(&t::BETA_NOPULSE, s);
            let e = correlated_normals(&t::CORR_NOPULSE, rng);
            let nu: [f64; 14] = std::array::from_fn(|i| mu[i] + t::SD_NOPULSE[i] * e[i]);
            residual(&nu[0..7])
        };
        let d05 = p.d0_5_s.unwrap_or(0.0);
        if !(d05 < p.t_mid_s && p.t_mid_s < d05 + p.d5_95_s) {
            continue;
        }
        return Ok(p);
    }
}

/// Velocity (m/s) and acceleration (m/s^2) of the pulse at time `t_s`: DK 2017 Eq. (3),
/// the Mavroeidis-Papageorgiou pulse with its residual displacement D removed,
/// v = [V_p/2 cos(2 pi f_p tau + nu pi) - D f_p / gamma] (1 + cos(2 pi f_p tau / gamma))
/// for |tau| <= gamma / (2 f_p), tau = t - t_max,p, and
/// D = V_p cos(nu pi) sin(gamma pi) / (2 pi f_p (1 - gamma^2)) its displacement without
/// the correction. The acceleration is the exact derivative.
pub fn pulse_velocity_acceleration(p: &PulseParameters, t_s: f64) -> (f64, f64) {
    let fp = 1.0 / p.tp_s;
    let tau = t_s - p.t_max_s;
    if tau.abs() > 0.5 * p.gamma / fp {
        return (0.0, 0.0);
    }
    let a = 2.0 * PI * fp;
    let b = a / p.gamma;
    let phase = p.nu_phase * PI;
    let d = residual_displacement_m(p);
    let g = 0.5 * p.vp_m_s * (a * tau + phase).cos() - d * fp / p.gamma;
    let e = 1.0 + (b * tau).cos();
    let dg = -0.5 * p.vp_m_s * a * (a * tau + phase).sin();
    let de = -b * (b * tau).sin();
    (g * e, dg * e + g * de)
}

/// The pulse velocity of [`pulse_velocity_acceleration`] (m/s) at the sample times
/// i dt_s, i in `range`, that lie on the pulse's support (elsewhere it is zero), as
/// (i, v). The two cosines are advanced by rotation from sample to sample and restarted
/// from cos and sin every 256 samples (within 1e-12 of the closed form). For fitting
/// the pulse to a velocity record, where it is evaluated thousands of times
/// (`synth::pulse_period_from_velocity`).
pub fn pulse_velocity_samples(
    p: &PulseParameters,
    dt_s: f64,
    range: std::ops::RangeInclusive<usize>,
) -> impl Iterator<Item = (usize, f64)> {
    let fp = 1.0 / p.tp_s;
    let half = 0.5 * p.gamma / fp;
    let (a, phase, d) = (2.0 * PI * fp, p.nu_phase * PI, residual_displacement_m(p));
    let b = a / p.gamma;
    let (vp, t_max, offset) = (p.vp_m_s, p.t_max_s, d * fp / p.gamma);
    let (first, last) = if half.is_finite() {
        (
            (((t_max - half) / dt_s).floor().max(0.0) as usize).max(*range.start()),
            (((t_max + half) / dt_s).ceil().max(0.0) as usize).min(*range.end()),
        )
    } else {
        (1, 0)
    };
    let (ra, rb) = ((a * dt_s).sin_cos(), (b * dt_s).sin_cos());
    let (mut c1, mut s1, mut c2, mut s2) = (1.0, 0.0, 1.0, 0.0);
    (first..=last).filter_map(move |i| {
        let tau = i as f64 * dt_s - t_max;
        if (i - first) % 256 == 0 {
            (s1, c1) = (a * tau + phase).sin_cos();
            (s2, c2) = (b * tau).sin_cos();
        }
        let v = (tau.abs() <= half).then_some((0.5 * vp * c1 - offset) * (1.0 + c2));
        (c1, s1) = (c1 * ra.1 - s1 * ra.0, s1 * ra.1 + c1 * ra.0);
        (c2, s2) = (c2 * rb.1 - s2 * rb.0, s2 * rb.1 + c2 * rb.0);
        v.map(|v| (i, v))
    })
}

/// D of [`pulse_velocity_acceleration`], m.
pub fn residual_displacement_m(p: &PulseParameters) -> f64 {
    let a = 2.0 * PI / p.tp_s;
    p.vp_m_s * (p.nu_phase * PI).cos() * (p.gamma * PI).sin() / (a * (1.0 - p.gamma * p.gamma))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rotated samples equal the closed form of [`pulse_velocity_acceleration`] on
    /// the pulse's support (to 1e-12 of V_p), are absent off it, and cover every
    /// sample where the closed form is not zero.
    #[test]
    fn pulse_velocity_samples_equal_the_closed_form() {
        let dt = 0.005;
        for (tp, gamma, nu, t_max) in [(1.2, 1.8, 0.3, 6.0), (4.5, 2.6, 1.7, 20.0), (0.6, 1.6, 0.0, 0.4)] {
            let p = PulseParameters { vp_m_s: 0.9, tp_s: tp, gamma, nu_phase: nu, t_max_s: t_max };
            let got: Vec<(usize, f64)> = pulse_velocity_samples(&p, dt, 0..=12_000).collect();
            assert!(got.len() > 100);
            for &(i, v) in &got {
                let exact = pulse_velocity_acceleration(&p, i as f64 * dt).0;
                assert!((v - exact).abs() < 1e-12 * p.vp_m_s, "T_p {tp}, sample {i}: {v} vs {exact}");
            }
            let on: Vec<usize> = got.iter().map(|g| g.0).collect();
            for i in 0..=12_000usize {
                if pulse_velocity_acceleration(&p, i as f64 * dt).0 != 0.0 {
                    assert!(on.binary_search(&i).is_ok(), "T_p {tp}: sample {i} of the support missing");
                }
            }
            // A range that ends before the pulse holds none of it.
            let onset = t_max - 0.5 * gamma * tp;
            if onset > 0.1 {
                assert_eq!(pulse_velocity_samples(&p, dt, 0..=((onset / dt) as usize - 2)).count(), 0);
            }
        }
    }
}
