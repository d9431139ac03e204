//! Boore, Stewart, Seyhan and Atkinson (2014), "NGA-West2 equations for predicting PGA,
//! PGV, and 5 % damped PSA for shallow crustal earthquakes", Earthquake Spectra 30(3),
//! 1057-1085 (BSSA14), global (California) version, with the revised coefficients of
//! 2014-07-15. The terms carry the paper's names: ln Y = F_E + F_P + F_S (event, path,
//! site), sigma from tau(M) and phi(M, R_JB, V_s30).

use super::table::{CoeffTable, coefficients};
use super::{GmmScenario as Scenario, Mechanism, TermSet};
use std::sync::OnceLock;

coefficients!(
    /// One row of the BSSA14 table.
    Row {
        period, e_0, e_1, e_2, e_3, e_4, e_5, e_6, M_h, c_1, c_2, c_3, M_ref, R_ref, h, dc_3global, c, V_c,
        V_ref, f_1, f_3, f_4, f_5, R_1, R_2, dphi_R, dphi_V, V_1, V_2, phi_1, phi_2, tau_1, tau_2
    }
);

pub(crate) fn rows() -> &'static [Row] {
    static ROWS: OnceLock<Vec<Row>> = OnceLock::new();
    ROWS.get_or_init(|| Row::from_table(&CoeffTable::parse("bssa14.csv", include_str!("../../data/gmm/bssa14.csv"))))
}

/// ln of the reference-rock (V_s30 = 760 m/s) response: the event term F_E (Eq. 2) plus
/// the path term F_P (global Delta c_3 = 0).
fn ln_rock(r: &Row, s: &Scenario) -> f64 {
    let m = s.magnitude;
    let e = match s.mechanism {
        Mechanism::Unspecified => r.e_0,
        Mechanism::StrikeSlip => r.e_1,
        Mechanism::Normal => r.e_2,
        Mechanism::Reverse => r.e_3,
    };
    let f_e = if m <= r.M_h { e + r.e_4 * (m - r.M_h) + r.e_5 * (m - r.M_h).powi(2) } else { e + r.e_6 * (m - r.M_h) };
    let dist = (s.rjb_km * s.rjb_km + r.h * r.h).sqrt();
    let f_p = (r.c_1 + r.c_2 * (m - r.M_ref)) * (dist / r.R_ref).ln() + (r.c_3 + r.dc_3global) * (dist - r.R_ref);
    f_e + f_p
}

/// Median and standard deviations at one tabulated row.
pub(crate) fn at_row(i: usize, s: &Scenario) -> TermSet {
    let rows = rows();
    let r = &rows[i];
    let pga_row = &rows[super::Gmm::Bssa14.pga_row()];
    // PGA_r, the median PGA on V_s30 = 760 m/s rock (g), drives the nonlinear site term.
    let pga_r = ln_rock(pga_row, s).exp();
    let v = s.vs30_m_s;
    // Site term F_S = F_lin + F_nl; no basin term (delta z_1 = 0, Z_1.0 at its V_s30 centre).
    let f_lin = r.c * (v.min(r.V_c) / r.V_ref).ln();
    let f_2 = r.f_4 * ((r.f_5 * (v.min(760.0) - 360.0)).exp() - (r.f_5 * (760.0 - 360.0)).exp());
    let f_nl = r.f_1 + f_2 * ((pga_r + r.f_3) / r.f_3).ln();
    let ln_median = ln_rock(r, s) + f_lin + f_nl;
    // Aleatory variability: tau(M), phi(M), then phi's R_JB and V_s30 adjustments.
    let mw = s.magnitude.clamp(4.5, 5.5) - 4.5;
    let tau = r.tau_1 + (r.tau_2 - r.tau_1) * mw;
    let mut phi = r.phi_1 + (r.phi_2 - r.phi_1) * mw;
    phi += r.dphi_R * ((s.rjb_km.max(r.R_1) / r.R_1).ln() / (r.R_2 / r.R_1).ln()).clamp(0.0, 1.0);
    phi -= r.dphi_V * ((r.V_2 / v).ln() / (r.V_2 / r.V_1).ln()).clamp(0.0, 1.0);
    TermSet { ln_median, tau, phi }
}
