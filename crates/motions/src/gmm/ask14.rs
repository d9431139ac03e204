//! Abrahamson, Silva and Kamai (2014), "Summary of the ASK14 ground motion relation for
//! active crustal regions", Earthquake Spectra 30(3), 1025-1055 (ASK14), global
//! (California) version for mainshocks, with V_s30 measured. The terms carry the paper's
//! names: ln Sa = f1 + F_RV f7 + F_N f8 + F_HW f4 + f5 + f6 (+ f10 = 0: no basin term,
//! Z_1.0 at its V_s30 centre; f11 = 0: no aftershocks; no regional terms).

use super::table::{CoeffTable, coefficients};
use super::{GmmScenario as Scenario, Mechanism, TermSet};
use std::sync::OnceLock;

coefficients!(
    /// One row of the ASK14 table.
    Row {
        period, m1, m2, v_lin, b, c, n, c4, a1, a2, a3, a4, a5, a6, a7, a8, a10, a11, a12, a13, a15, a17, s1m, s2m,
        s3, s4
    }
);

pub(crate) fn rows() -> &'static [Row] {
    static ROWS: OnceLock<Vec<Row>> = OnceLock::new();
    ROWS.get_or_init(|| Row::from_table(&CoeffTable::parse("ask14.csv", include_str!("../../data/gmm/ask14.csv"))))
}

/// V_1 of the V_s30 scaling: 1500 m/s up to 0.5 s (and for PGA and PGV, as in the
/// authors' and Baker's implementations), log-linear in T to 800 m/s at 3 s, then 800.
fn v1(period_s: f64) -> f64 {
    if period_s <= 0.5 {
        1500.0
    } else if period_s < 3.0 {
        (-0.35 * (period_s / 0.5).ln() + 1500f64.ln()).exp()
    } else {
        800.0
    }
}

/// f1: the magnitude and distance scaling of the base model.
fn f1(r: &Row, s: &Scenario) -> f64 {
    let m = s.magnitude;
    let c4m = if m > 5.0 {
        r.c4
    } else if m > 4.0 {
        r.c4 - (r.c4 - 1.0) * (5.0 - m)
    } else {
        1.0
    };
    let ln_r = (s.rrup_km * s.rrup_km + c4m * c4m).sqrt().ln();
    if m > r.m1 {
        r.a1 + r.a5 * (m - r.m1) + r.a8 * (8.5 - m).powi(2) + (r.a2 + r.a3 * (m - r.m1)) * ln_r + r.a17 * s.rrup_km
    } else if m >= r.m2 {
        r.a1 + r.a4 * (m - r.m1) + r.a8 * (8.5 - m).powi(2) + (r.a2 + r.a3 * (m - r.m1)) * ln_r + r.a17 * s.rrup_km
    } else {
        r.a1 + r.a4 * (r.m2 - r.m1)
            + r.a8 * (8.5 - r.m2).powi(2)
            + r.a6 * (m - r.m2)
            + r.a7 * (m - r.m2).powi(2)
            + (r.a2 + r.a3 * (r.m2 - r.m1)) * ln_r
            + r.a17 * s.rrup_km
    }
}

/// f4: the hanging-wall term, for sites on the hanging wall (R_x >= 0 of a dipping
/// fault); T5 from R_JB (no R_y0).
fn f4(r: &Row, s: &Scenario) -> f64 {
    if s.rx_km < 0.0 || s.dip_deg >= 90.0 {
        return 0.0;
    }
    let (m, dip) = (s.magnitude, s.dip_deg);
    let t1 = if dip > 30.0 { (90.0 - dip) / 45.0 } else { 60.0 / 45.0 };
    let a2hw = 0.2;
    let t2 = if m > 6.5 {
        1.0 + a2hw * (m - 6.5)
    } else if m > 5.5 {
        1.0 + a2hw * (m - 6.5) - (1.0 - a2hw) * (m - 6.5).powi(2)
    } else {
        0.0
    };
    let width_km = (18.0 / dip.to_radians().sin()).min(10f64.powf(-1.75 + 0.45 * m));
    let r1 = width_km * dip.to_radians().cos();
    let r2 = 3.0 * r1;
    let (h1, h2, h3) = (0.25, 1.5, -0.75);
    let x = s.rx_km;
    let t3 = if x <= r1 {
        h1 + h2 * (x / r1) + h3 * (x / r1).powi(2)
    } else if x < r2 {
        1.0 - (x - r1) / (r2 - r1)
    } else {
        0.0
    };
    let t4 = if s.ztor_km < 10.0 { 1.0 - s.ztor_km.powi(2) / 100.0 } else { 0.0 };
    let t5 = (1.0 - s.rjb_km / 30.0).clamp(0.0, 1.0);
    r.a13 * t1 * t2 * t3 * t4 * t5
}

/// Everything but the site term f5: f1 + f4 + f6 + f7/f8.
fn ln_without_site(r: &Row, s: &Scenario) -> f64 {
    let m = s.magnitude;
    let f6 = r.a15 * (s.ztor_km / 20.0).clamp(0.0, 1.0);
    let style = (m - 4.0).clamp(0.0, 1.0);
    let f78 = match s.mechanism {
        Mechanism::Reverse => r.a11 * style,
        Mechanism::Normal => r.a12 * style,
        Mechanism::StrikeSlip | Mechanism::Unspecified => 0.0,
    };
    f1(r, s) + f4(r, s) + f6 + f78
}

/// Median and standard deviations at one tabulated row.
pub(crate) fn at_row(i: usize, s: &Scenario) -> TermSet {
    let r = &rows()[i];
    let v1 = v1(r.period);
    let base = ln_without_site(r, s);
    // Sa_1180: the median on V_s30 = 1180 m/s rock, where f5 is linear (V_s30* >= V_lin).
    let vs_ref = 1180f64.min(v1) / r.v_lin;
    let sa1180 = (base + (r.a10 + r.b * r.n) * vs_ref.ln()).exp();
    let ratio = s.vs30_m_s.min(v1) / r.v_lin;
    let f5 = if s.vs30_m_s >= r.v_lin {
        (r.a10 + r.b * r.n) * ratio.ln()
    } else {
        r.a10 * ratio.ln() - r.b * (sa1180 + r.c).ln() + r.b * (sa1180 + r.c * ratio.powf(r.n)).ln()
    };
    // Aleatory variability: phi_A and tau_A by magnitude, phi_amp = 0.4, and the
    // nonlinear site amplification's derivative d ln Amp / d ln Sa_1180.
    let m = s.magnitude;
    let phi_a = r.s1m + (r.s2m - r.s1m) * ((m - 4.0) / 2.0).clamp(0.0, 1.0);
    let tau_a = r.s3 + (r.s4 - r.s3) * ((m - 5.0) / 2.0).clamp(0.0, 1.0);
    let phi_amp = 0.4f64;
    let phi_b = (phi_a * phi_a - phi_amp * phi_amp).max(0.0).sqrt();
    let deriv = if s.vs30_m_s >= r.v_lin {
        0.0
    } else {
        -r.b * sa1180 / (sa1180 + r.c) + r.b * sa1180 / (sa1180 + r.c * (s.vs30_m_s / r.v_lin).powf(r.n))
    };
    let tau = tau_a * (1.0 + deriv);
    let phi = (phi_b * phi_b * (1.0 + deriv).powi(2) + phi_amp * phi_amp).sqrt();
    TermSet { ln_median: base + f5, tau, phi }
}
