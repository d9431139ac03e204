//! NGA-West2 ground-motion models: medians and total ln standard deviations of PGA, PGV
//! and 5 %-damped PSA (RotD50) for shallow crustal earthquakes in active regions.
//!
//! * [`Gmm::Bssa14`]: Boore, Stewart, Seyhan and Atkinson (2014), Earthquake Spectra
//!   30(3), 1057-1085 (revised coefficients of 2014-07-15).
//! * [`Gmm::Ask14`]: Abrahamson, Silva and Kamai (2014), Earthquake Spectra 30(3),
//!   1025-1055.
//!
//! Both in their global (California) form for mainshocks, with no basin term (the depth
//! Z_1.0 at the models' own V_s30-dependent centre) and no regional adjustments. The
//! coefficient tables are the published ones (`data/gmm/SOURCE.md`); the code is
//! rockfrag's own and is checked against pygmm 0.8.0 (`tests/integration/gmm.rs`, within
//! 1e-3 relative for medians and sigmas).
//!
//! Between tabulated periods, ln median and sigma are interpolated linearly in ln T (as
//! pygmm and Baker's GMM codes do). Inputs outside a model's stated range are refused,
//! not extrapolated. Units: PGA and Sa in g, PGV in m/s.
//!
//! [`conditional_spectrum`] builds the conditional mean spectrum and its conditional
//! standard deviation (Baker 2011) from a model and the Baker-Jayaram (2008) correlation,
//! as a [`SpectrumTarget`] that [`select_to_spectrum`](crate::select::select_to_spectrum)
//! matches.
//!
//! ```
//! use rockfrag_motions::gmm::{Gmm, GmmScenario, Im};
//! let s = GmmScenario::vertical_strike_slip(7.0, 20.0, 760.0);
//! let pgv = Gmm::Bssa14.predict(&s, Im::Pgv).unwrap();
//! assert!(pgv.median > 0.1 && pgv.median < 0.3); // m/s
//! assert!(Gmm::Ask14.predict(&s, Im::Sa(0.01 / 2.0)).is_err()); // below the table
//! ```

mod ask14;
mod bssa14;
pub(crate) mod table;

use crate::error::{MotionError, Result};
use crate::select::{SpectrumTarget, baker_jayaram_2008};
use std::sync::OnceLock;

/// The 22 PSA periods of the ASK14 table, s, which BSSA14 tabulates too: the default
/// periods of `rockfrag gmm`.
pub const COMMON_PERIODS_S: [f64; 22] = [
    0.01, 0.02, 0.03, 0.05, 0.075, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.5,
    10.0,
];

/// Style of faulting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mechanism {
    /// Strike-slip.
    StrikeSlip,
    /// Normal.
    Normal,
    /// Reverse (and reverse-oblique).
    Reverse,
    /// Unspecified (BSSA14 only; ASK14 needs a mechanism).
    Unspecified,
}

impl std::str::FromStr for Mechanism {
    type Err = MotionError;
    fn from_str(s: &str) -> Result<Mechanism> {
        match s.to_ascii_lowercase().as_str() {
            "strike-slip" | "ss" => Ok(Mechanism::StrikeSlip),
            "normal" | "ns" => Ok(Mechanism::Normal),
            "reverse" | "rs" => Ok(Mechanism::Reverse),
            "unspecified" | "u" => Ok(Mechanism::Unspecified),
            _ => Err(MotionError::Scenario(format!(
                "unknown fault mechanism {s:?}: known are strike-slip, normal, reverse, unspecified"
            ))),
        }
    }
}

/// An earthquake scenario and a site: the inputs of the models.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GmmScenario {
    /// Moment magnitude.
    pub magnitude: f64,
    /// Closest distance to the rupture plane, km.
    pub rrup_km: f64,
    /// Joyner-Boore distance (to the surface projection of the rupture), km.
    pub rjb_km: f64,
    /// Horizontal distance from the top edge of the rupture, perpendicular to strike,
    /// positive on the hanging wall, km.
    pub rx_km: f64,
    /// Time-averaged shear-wave velocity of the top 30 m, m/s.
    pub vs30_m_s: f64,
    /// Depth to the top of the rupture, km.
    pub ztor_km: f64,
    /// Fault dip, degrees (90: vertical).
    pub dip_deg: f64,
    /// Style of faulting.
    pub mechanism: Mechanism,
}

impl GmmScenario {
    /// A vertical strike-slip fault with its top at the surface: R_JB = R_x = R_rup,
    /// Z_tor = 0, dip 90.
    pub fn vertical_strike_slip(magnitude: f64, rrup_km: f64, vs30_m_s: f64) -> GmmScenario {
        GmmScenario {
            magnitude,
            rrup_km,
            rjb_km: rrup_km,
            rx_km: rrup_km,
            vs30_m_s,
            ztor_km: 0.0,
            dip_deg: 90.0,
            mechanism: Mechanism::StrikeSlip,
        }
    }

    fn check_common(&self) -> Result<()> {
        let bad = |what: &str, v: f64, why: &str| Err(MotionError::Scenario(format!("{what} = {v}: {why}")));
        let fields = [
            ("magnitude", self.magnitude),
            ("R_rup (km)", self.rrup_km),
            ("R_JB (km)", self.rjb_km),
            ("R_x (km)", self.rx_km),
            ("V_s30 (m/s)", self.vs30_m_s),
            ("Z_tor (km)", self.ztor_km),
            ("dip (deg)", self.dip_deg),
        ];
        for (n, v) in fields {
            if !v.is_finite() {
                return bad(n, v, "not a finite number");
            }
        }
        if self.rrup_km < 0.0 || self.rjb_km < 0.0 {
            return bad("distance (km)", self.rrup_km.min(self.rjb_km), "distances cannot be negative");
        }
        if self.rjb_km > self.rrup_km + 1e-9 {
            return bad("R_JB (km)", self.rjb_km, "the Joyner-Boore distance cannot exceed R_rup");
        }
        if !(0.0..=20.0).contains(&self.ztor_km) {
            return bad("Z_tor (km)", self.ztor_km, "the models cover 0-20 km");
        }
        if !(self.dip_deg > 0.0 && self.dip_deg <= 90.0) {
            return bad("dip (deg)", self.dip_deg, "need 0 < dip <= 90");
        }
        Ok(())
    }
}

/// An intensity measure a model predicts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Im {
    /// Peak ground acceleration (median in g).
    Pga,
    /// Peak ground velocity (median in m/s).
    Pgv,
    /// 5 %-damped pseudo-spectral acceleration at a period in s (median in g).
    Sa(f64),
}

/// A model's prediction of one IM.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Prediction {
    /// Median: g for PGA and Sa, m/s for PGV.
    pub median: f64,
    /// Total standard deviation of the natural log, sqrt(tau^2 + phi^2).
    pub ln_std: f64,
    /// Between-event standard deviation (ln units).
    pub tau: f64,
    /// Within-event standard deviation (ln units).
    pub phi: f64,
}

/// ln median and the two standard deviations at one tabulated row.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TermSet {
    pub(crate) ln_median: f64,
    pub(crate) tau: f64,
    pub(crate) phi: f64,
}

/// Rows of a coefficient table: PGA (period 0), PGV (period -1), and the PSA rows as
/// (period, row) by increasing period.
#[derive(Debug)]
struct TableIndex {
    pga: usize,
    pgv: usize,
    psa: Vec<(f64, usize)>,
}

impl TableIndex {
    fn of(periods: impl Iterator<Item = f64>) -> TableIndex {
        let periods: Vec<f64> = periods.collect();
        let row = |p: f64| periods.iter().position(|&q| q == p).expect("the tables have PGA and PGV rows");
        let mut psa: Vec<(f64, usize)> =
            periods.iter().enumerate().filter(|(_, p)| **p > 0.0).map(|(i, p)| (*p, i)).collect();
        psa.sort_by(|a, b| a.0.total_cmp(&b.0));
        TableIndex { pga: row(0.0), pgv: row(-1.0), psa }
    }
}

/// An NGA-West2 ground-motion model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Gmm {
    /// Boore, Stewart, Seyhan and Atkinson (2014).
    Bssa14,
    /// Abrahamson, Silva and Kamai (2014).
    Ask14,
}

impl std::str::FromStr for Gmm {
    type Err = MotionError;
    fn from_str(s: &str) -> Result<Gmm> {
        match s.to_ascii_lowercase().as_str() {
            "bssa14" => Ok(Gmm::Bssa14),
            "ask14" => Ok(Gmm::Ask14),
            _ => Err(MotionError::Scenario(format!("unknown ground-motion model {s:?}: known are bssa14, ask14"))),
        }
    }
}

impl std::fmt::Display for Gmm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Gmm {
    /// The model's abbreviation, `BSSA14` or `ASK14`.
    pub fn name(&self) -> &'static str {
        match self {
            Gmm::Bssa14 => "BSSA14",
            Gmm::Ask14 => "ASK14",
        }
    }

    /// The tabulated PSA periods, s, increasing.
    pub fn periods_s(&self) -> Vec<f64> {
        self.index().psa.iter().map(|(t, _)| *t).collect()
    }

    /// The table's row index, built once per model.
    fn index(&self) -> &'static TableIndex {
        static BSSA14: OnceLock<TableIndex> = OnceLock::new();
        static ASK14: OnceLock<TableIndex> = OnceLock::new();
        match self {
            Gmm::Bssa14 => BSSA14.get_or_init(|| TableIndex::of(bssa14::rows().iter().map(|r| r.period))),
            Gmm::Ask14 => ASK14.get_or_init(|| TableIndex::of(ask14::rows().iter().map(|r| r.period))),
        }
    }

    /// The row of PGA in the table.
    pub(crate) fn pga_row(&self) -> usize {
        self.index().pga
    }

    fn at_row(&self, i: usize, s: &GmmScenario) -> TermSet {
        match self {
            Gmm::Bssa14 => bssa14::at_row(i, s),
            Gmm::Ask14 => ask14::at_row(i, s),
        }
    }

    /// Checks a scenario against the model's range of applicability (BSSA14: M 3-8.5,
    /// 3-7 for normal faults, R_JB <= 400 km, V_s30 150-1500 m/s; ASK14: M 3-8.5,
    /// R_rup <= 300 km, V_s30 180-1000 m/s, a specified mechanism).
    pub fn check(&self, s: &GmmScenario) -> Result<()> {
        s.check_common()?;
        let out = |what: &str, v: f64, range: &str| {
            Err(MotionError::Scenario(format!("{what} = {v} is outside {}'s range {range}", self.name())))
        };
        match self {
            Gmm::Bssa14 => {
                let m_max = if s.mechanism == Mechanism::Normal { 7.0 } else { 8.5 };
                if !(3.0..=m_max).contains(&s.magnitude) {
                    return out("magnitude", s.magnitude, if m_max < 8.0 { "3-7 (normal faults)" } else { "3-8.5" });
                }
                if s.rjb_km > 400.0 {
                    return out("R_JB (km)", s.rjb_km, "0-400 km");
                }
                if !(150.0..=1500.0).contains(&s.vs30_m_s) {
                    return out("V_s30 (m/s)", s.vs30_m_s, "150-1500 m/s");
                }
            }
            Gmm::Ask14 => {
                if !(3.0..=8.5).contains(&s.magnitude) {
                    return out("magnitude", s.magnitude, "3-8.5");
                }
                if s.rrup_km > 300.0 {
                    return out("R_rup (km)", s.rrup_km, "0-300 km");
                }
                if !(180.0..=1000.0).contains(&s.vs30_m_s) {
                    return out("V_s30 (m/s)", s.vs30_m_s, "180-1000 m/s");
                }
                if s.mechanism == Mechanism::Unspecified {
                    return Err(MotionError::Scenario(
                        "ASK14 needs a fault mechanism (strike-slip, normal or reverse)".into(),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The median and standard deviations of one IM.
    pub fn predict(&self, s: &GmmScenario, im: Im) -> Result<Prediction> {
        self.check(s)?;
        let idx = self.index();
        let t = match im {
            Im::Pga => self.at_row(idx.pga, s),
            Im::Pgv => {
                let mut t = self.at_row(idx.pgv, s);
                t.ln_median -= 100f64.ln(); // the tables give cm/s
                t
            }
            Im::Sa(period_s) => self.sa_terms(s, period_s, &idx.psa)?,
        };
        Ok(Prediction {
            median: t.ln_median.exp(),
            ln_std: (t.tau * t.tau + t.phi * t.phi).sqrt(),
            tau: t.tau,
            phi: t.phi,
        })
    }

    fn sa_terms(&self, s: &GmmScenario, period_s: f64, psa: &[(f64, usize)]) -> Result<TermSet> {
        let (lo, hi) = (psa[0].0, psa[psa.len() - 1].0);
        if !(period_s.is_finite() && period_s >= lo * (1.0 - 1e-9) && period_s <= hi * (1.0 + 1e-9)) {
            return Err(MotionError::Scenario(format!(
                "period {period_s} s is outside {}'s table ({lo}-{hi} s)",
                self.name()
            )));
        }
        if let Some(&(_, i)) = psa.iter().find(|(p, _)| (p - period_s).abs() <= 1e-9 * period_s) {
            return Ok(self.at_row(i, s));
        }
        let k = psa.iter().position(|(p, _)| *p > period_s).expect("inside the table");
        let ((t0, i0), (t1, i1)) = (psa[k - 1], psa[k]);
        let w = (period_s / t0).ln() / (t1 / t0).ln();
        let (a, b) = (self.at_row(i0, s), self.at_row(i1, s));
        let lerp = |x: f64, y: f64| x + w * (y - x);
        // The total sigma is interpolated linearly in ln T (as pygmm does); tau and phi
        // are interpolated likewise and scaled so that sqrt(tau^2 + phi^2) is that total.
        let (sa, sb) = ((a.tau.powi(2) + a.phi.powi(2)).sqrt(), (b.tau.powi(2) + b.phi.powi(2)).sqrt());
        let total = lerp(sa, sb);
        let (tau, phi) = (lerp(a.tau, b.tau), lerp(a.phi, b.phi));
        let k_scale = total / (tau * tau + phi * phi).sqrt();
        Ok(TermSet { ln_median: lerp(a.ln_median, b.ln_median), tau: tau * k_scale, phi: phi * k_scale })
    }

    /// Medians and standard deviations of PSA at several periods.
    pub fn spectrum(&self, s: &GmmScenario, periods_s: &[f64]) -> Result<Vec<Prediction>> {
        periods_s.iter().map(|&t| self.predict(s, Im::Sa(t))).collect()
    }
}

/// The conditional mean spectrum and its conditional standard deviation (Baker 2011,
/// "Conditional mean spectrum: tool for ground-motion selection", J. Struct. Eng.
/// 137(3), 322-331, Eqs. 1-3 and 6): given that ln Sa(T*) lies `epsilon` standard
/// deviations above the model's median,
///
/// mu(T_i | T*) = mu(T_i) + rho(T_i, T*) epsilon sigma(T_i),
/// sigma(T_i | T*) = sigma(T_i) sqrt(1 - rho(T_i, T*)^2),
///
/// with rho from Baker and Jayaram (2008). T* is added to the periods if it is not among
/// them. The target carries T*, so that selection simulates spectra with the
/// conditional covariance sigma_i sigma_j (rho_ij - rho_i* rho_j*) (Jayaram, Lin and
/// Baker 2011).
pub fn conditional_spectrum(
    gmm: Gmm,
    scenario: &GmmScenario,
    conditioning_period_s: f64,
    epsilon: f64,
    periods_s: &[f64],
) -> Result<SpectrumTarget> {
    if !epsilon.is_finite() {
        return Err(MotionError::Scenario(format!("epsilon = {epsilon}: not a finite number")));
    }
    let mut periods: Vec<f64> = periods_s.to_vec();
    if let Some(p) = periods.iter().find(|p| !(p.is_finite() && **p > 0.0)) {
        return Err(MotionError::Scenario(format!("period {p} s: need a positive period")));
    }
    if !periods.iter().any(|p| (p - conditioning_period_s).abs() <= 1e-9 * conditioning_period_s) {
        periods.push(conditioning_period_s);
    }
    periods.sort_by(f64::total_cmp);
    periods.dedup();
    gmm.predict(scenario, Im::Sa(conditioning_period_s))?;
    let preds = gmm.spectrum(scenario, &periods)?;
    let mut t = SpectrumTarget {
        periods_s: periods.clone(),
        mean_ln_sa_g: Vec::with_capacity(periods.len()),
        sd_ln_sa: Vec::with_capacity(periods.len()),
        conditioning_period_s: Some(conditioning_period_s),
    };
    for (p, pr) in periods.iter().zip(&preds) {
        let rho = baker_jayaram_2008(*p, conditioning_period_s);
        t.mean_ln_sa_g.push(pr.median.ln() + rho * epsilon * pr.ln_std);
        t.sd_ln_sa.push(pr.ln_std * (1.0 - rho * rho).max(0.0).sqrt());
    }
    t.validate()?;
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_parse_with_their_pga_and_pgv_rows() {
        for g in [Gmm::Bssa14, Gmm::Ask14] {
            let idx = g.index();
            assert_ne!(idx.pga, idx.pgv, "{g}: PGA and PGV rows");
            let psa = g.periods_s();
            assert_eq!(psa.first(), Some(&0.01), "{g}");
            assert_eq!(psa.last(), Some(&10.0), "{g}");
            assert!(psa.windows(2).all(|w| w[0] < w[1]), "{g}: periods increase");
        }
        assert_eq!(Gmm::Bssa14.periods_s().len(), 105);
        assert_eq!(Gmm::Ask14.periods_s(), COMMON_PERIODS_S.to_vec());
        let b = Gmm::Bssa14.periods_s();
        assert!(COMMON_PERIODS_S.iter().all(|t| b.contains(t)));
    }

    /// A hand calculation of BSSA14 at PGA for M 7, R_JB 10 km, V_s30 760 m/s
    /// (strike-slip), from the table's PGA row: at the reference velocity F_lin = 0 and
    /// f_2 = 0, so ln PGA = e_1 + e_6 (M - M_h) + (c_1 + c_2 (M - M_ref)) ln(R / R_ref)
    /// + c_3 (R - R_ref) with R = sqrt(10^2 + h^2).
    #[test]
    fn bssa14_pga_on_reference_rock_by_hand() {
        // PGA row: e_1 0.4856, e_6 -0.1662, M_h 5.5, c_1 -1.134, c_2 0.1917,
        // c_3 -0.008088, M_ref 4.5, R_ref 1, h 4.5.
        let r = (100.0f64 + 4.5 * 4.5).sqrt();
        let ln = 0.4856 - 0.1662 * 1.5 + (-1.134 + 0.1917 * 2.5) * r.ln() - 0.008088 * (r - 1.0);
        let s = GmmScenario::vertical_strike_slip(7.0, 10.0, 760.0);
        let p = Gmm::Bssa14.predict(&s, Im::Pga).unwrap();
        assert!((p.median.ln() - ln).abs() < 1e-12, "{} vs {}", p.median.ln(), ln);
        // sigma at M >= 5.5: tau_2 = 0.348, phi_2 = 0.495; R_JB = 10 < R_1 = 110 and
        // V_s30 = 760 > V_2 = 300, so no adjustments.
        assert!((p.ln_std - (0.348f64.powi(2) + 0.495f64.powi(2)).sqrt()).abs() < 1e-12);
    }

    /// ASK14 PGA for M 7, R_rup 10 km, V_s30 760 m/s, vertical strike-slip at the
    /// surface, by hand from the PGA row (M > M1 = 6.75, V_s30 >= V_lin = 660: linear
    /// site term).
    #[test]
    fn ask14_pga_by_hand() {
        // PGA row: a1 0.587, a2 -0.79, a3 0.275, a5 -0.41, a8 -0.015, a10 1.735, a17 -0.0072,
        // b -1.47, n 1.5, c4 4.5, v_lin 660.
        let ln_r = (100.0f64 + 4.5 * 4.5).sqrt().ln();
        let f1 = 0.587 - 0.41 * 0.25 - 0.015 * 1.5f64.powi(2) + (-0.79 + 0.275 * 0.25) * ln_r - 0.0072 * 10.0;
        let f5 = (1.735 - 1.47 * 1.5) * (760.0f64 / 660.0).ln();
        let s = GmmScenario::vertical_strike_slip(7.0, 10.0, 760.0);
        let p = Gmm::Ask14.predict(&s, Im::Pga).unwrap();
        assert!((p.median.ln() - (f1 + f5)).abs() < 1e-12, "{} vs {}", p.median.ln(), f1 + f5);
        // M > 7 -> tau = s4; M > 6 -> phi_A = s2m; linear site: phi = sqrt(phi_B^2 + 0.4^2) = s2m.
        let (s2m, s4) = (0.501f64, 0.36f64);
        assert!((p.ln_std - (s2m * s2m + s4 * s4).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn interpolation_is_linear_in_ln_period() {
        let s = GmmScenario::vertical_strike_slip(6.5, 20.0, 500.0);
        let (a, b) = (Gmm::Ask14.predict(&s, Im::Sa(1.0)).unwrap(), Gmm::Ask14.predict(&s, Im::Sa(1.5)).unwrap());
        let t = (1.0f64 * 1.5).sqrt(); // halfway in ln T
        let m = Gmm::Ask14.predict(&s, Im::Sa(t)).unwrap();
        assert!((m.median.ln() - 0.5 * (a.median.ln() + b.median.ln())).abs() < 1e-12);
        assert!((m.ln_std - 0.5 * (a.ln_std + b.ln_std)).abs() < 1e-12);
    }

    #[test]
    fn bad_scenarios_are_refused_with_the_value() {
        let ok = GmmScenario::vertical_strike_slip(7.0, 20.0, 760.0);
        let e = |g: Gmm, s: GmmScenario, im: Im| g.predict(&s, im).unwrap_err().to_string();
        assert!(e(Gmm::Bssa14, GmmScenario { magnitude: 9.0, ..ok }, Im::Pga).contains("magnitude = 9"));
        assert!(e(Gmm::Ask14, GmmScenario { vs30_m_s: 1200.0, ..ok }, Im::Pga).contains("180-1000"));
        assert!(e(Gmm::Ask14, GmmScenario { rrup_km: 350.0, rjb_km: 350.0, ..ok }, Im::Pga).contains("300"));
        assert!(e(Gmm::Bssa14, GmmScenario { rjb_km: 30.0, ..ok }, Im::Pga).contains("cannot exceed"));
        assert!(e(Gmm::Bssa14, GmmScenario { magnitude: f64::NAN, ..ok }, Im::Pga).contains("finite"));
        assert!(e(Gmm::Bssa14, ok, Im::Sa(12.0)).contains("outside BSSA14's table"));
        assert!(e(Gmm::Ask14, ok, Im::Sa(0.005)).contains("0.01-10 s"));
        let normal = GmmScenario { mechanism: Mechanism::Normal, magnitude: 7.5, ..ok };
        assert!(e(Gmm::Bssa14, normal, Im::Pga).contains("normal"));
        assert!("cb14".parse::<Gmm>().unwrap_err().to_string().contains("bssa14, ask14"));
    }

    /// The conditional spectrum at T* is the model's median times exp(epsilon sigma),
    /// with zero conditional deviation; far from T* it tends to the median.
    #[test]
    fn conditional_spectrum_at_and_away_from_the_conditioning_period() {
        let s = GmmScenario::vertical_strike_slip(7.0, 15.0, 600.0);
        let cs = conditional_spectrum(Gmm::Bssa14, &s, 1.0, 2.0, &[0.1, 0.5, 2.0]).unwrap();
        assert_eq!(cs.periods_s, vec![0.1, 0.5, 1.0, 2.0]);
        let at = Gmm::Bssa14.predict(&s, Im::Sa(1.0)).unwrap();
        assert!((cs.mean_ln_sa_g[2] - (at.median.ln() + 2.0 * at.ln_std)).abs() < 1e-12);
        assert!(cs.sd_ln_sa[2].abs() < 1e-6);
        assert!(
            cs.sd_ln_sa
                .iter()
                .zip(&[0.1, 0.5, 1.0, 2.0])
                .all(|(sd, t)| { *sd <= Gmm::Bssa14.predict(&s, Im::Sa(*t)).unwrap().ln_std + 1e-12 })
        );
    }
}
