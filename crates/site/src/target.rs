//! The target of one stripe: what the site's records look like given PGV = the stripe's
//! level.
//!
//! - **The conditional spectrum given PGV** (Baker 2011's conditional spectrum with PGV
//!   as the conditioning IM, as Bradley 2010's GCIM does for any IM): with
//!   epsilon = (ln x - mu_lnPGV) / sigma_lnPGV at the site,
//!   mu(ln Sa_i | x) = mu_i + rho_i epsilon sigma_i, sigma(ln Sa_i | x) =
//!   sigma_i sqrt(1 - rho_i^2), and the conditional covariance
//!   sigma_i sigma_j (rho_ij - rho_i rho_j), with rho_i = Bradley (2012) (PGV with Sa),
//!   rho_ij = Baker and Jayaram (2008), mu and sigma the ground-motion model's.
//! - **The pulse probability given PGV**: Shahi and Baker (2014) give the share of
//!   pulse-like motions at the site from R_rup and the directivity geometry, p_0. Given
//!   PGV = x, Bayes' rule with the ln PGV distributions of pulse-like and non-pulse
//!   motions gives p(x) = p_0 f_p(x) / (p_0 f_p(x) + (1 - p_0) f_n(x)). f_p and f_n
//!   are normal in ln PGV with the means of the site scenario's simulated pulse-like
//!   and non-pulse motions (Dabaghi and Der Kiureghian 2018) and their pooled standard
//!   deviation, as linear discriminant analysis takes them: logit p(x) = logit p_0 +
//!   (mu_p - mu_n) / s^2 (ln x - (mu_p + mu_n) / 2), which rises with PGV as the
//!   pulse's amplification of PGV implies. (Separate deviations would hand the far tail
//!   to whichever kind has the wider spread in a sample of 60, an artefact.) No
//!   published model gives these distributions, so the simulation's are used, as the
//!   issue allows.
//! - **The pulse period**: Shahi and Baker (2011), ln T_p = -6.207 + 1.075 M, sigma
//!   0.61 (the successor of Baker 2007, fitted to the 179 pulses of their rotated
//!   classification); reported beside the selected pulse-like records' own periods.
//! - **CAV_2 and omega_v given PGV**: no published correlation with PGV exists for
//!   them, so the regression of ln CAV_2 and ln omega_v on ln PGV over the site
//!   scenario's simulated motions gives the conditional mean and the residual standard
//!   deviation (CAV_2 at the study's default threshold, over the motions that exceed
//!   it: a motion that never does has no log). They are reported against the selected records (a KS distance), not
//!   enforced in the selection.

use crate::error::{Result, invalid, motions};
use crate::hazard::SiteHazard;
use rockfrag_motions::gmm::{Gmm, GmmScenario, Im};
use rockfrag_motions::select::{SpectrumTarget, baker_jayaram_2008};
use rockfrag_portfolio::correlation::bradley_2012_pgv;
use serde::Serialize;

/// A normal distribution of a log IM.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LnNormal {
    /// Mean of the log.
    pub mean: f64,
    /// Standard deviation of the log.
    pub sd: f64,
}

impl LnNormal {
    /// The CDF at `x` (in the log's argument's units).
    pub fn cdf(&self, x: f64) -> f64 {
        use statrs::distribution::{ContinuousCDF, Normal};
        if self.sd <= 0.0 {
            return if x.ln() >= self.mean { 1.0 } else { 0.0 };
        }
        Normal::standard().cdf((x.ln() - self.mean) / self.sd)
    }

    /// Mean and standard deviation of a sample of logs (None for fewer than 3).
    pub fn of(ln: &[f64]) -> Option<LnNormal> {
        if ln.len() < 3 {
            return None;
        }
        let n = ln.len() as f64;
        let mean = ln.iter().sum::<f64>() / n;
        let sd = (ln.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        Some(LnNormal { mean, sd })
    }
}

/// ln y = a + b ln PGV + e, e ~ N(0, s^2): the conditional distribution of an IM given
/// PGV from a sample (least squares).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OnPgv {
    /// Intercept a.
    pub intercept: f64,
    /// Slope b.
    pub slope: f64,
    /// Residual standard deviation s.
    pub residual_sd: f64,
}

impl OnPgv {
    /// The least-squares fit of `ln_y` on `ln_pgv` (None for fewer than 5 points or no
    /// spread in PGV).
    pub fn fit(ln_pgv: &[f64], ln_y: &[f64]) -> Option<OnPgv> {
        let n = ln_pgv.len();
        if n < 5 || ln_y.len() != n {
            return None;
        }
        let nf = n as f64;
        let (mx, my) = (ln_pgv.iter().sum::<f64>() / nf, ln_y.iter().sum::<f64>() / nf);
        let sxx: f64 = ln_pgv.iter().map(|x| (x - mx).powi(2)).sum();
        if sxx <= 1e-12 {
            return None;
        }
        let sxy: f64 = ln_pgv.iter().zip(ln_y).map(|(x, y)| (x - mx) * (y - my)).sum();
        let slope = sxy / sxx;
        let intercept = my - slope * mx;
        let rss: f64 = ln_pgv.iter().zip(ln_y).map(|(x, y)| (y - intercept - slope * x).powi(2)).sum();
        Some(OnPgv { intercept, slope, residual_sd: (rss / (nf - 2.0)).sqrt() })
    }

    /// The distribution at PGV = `pgv_m_s`.
    pub fn at(&self, pgv_m_s: f64) -> LnNormal {
        LnNormal { mean: self.intercept + self.slope * pgv_m_s.ln(), sd: self.residual_sd }
    }
}

/// What the site scenario's simulated motions say about the IMs no model gives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScenarioSpread {
    /// Shahi and Baker (2014) pulse probability at the site, p_0.
    pub pulse_probability: f64,
    /// ln PGV of pulse-like motions at the site (shifted to the site's distance).
    pub ln_pgv_pulse: LnNormal,
    /// ln PGV of non-pulse motions at the site.
    pub ln_pgv_no_pulse: LnNormal,
    /// The pooled standard deviation of ln PGV of the two kinds.
    pub pooled_sd_ln_pgv: f64,
    /// ln CAV_2 (m/s) on ln PGV.
    pub cav2: Option<OnPgv>,
    /// ln omega_v (rad/s) on ln PGV.
    pub omega_v: Option<OnPgv>,
}

/// The target of one stripe (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StripeTarget {
    /// The stripe's PGV, m/s.
    pub level_m_s: f64,
    /// epsilon of ln PGV at the site.
    pub epsilon: f64,
    /// Conditional mean and standard deviation of ln Sa (g) at the target periods.
    pub spectrum: SpectrumTarget,
    /// Bradley (2012) correlation of each period's ln Sa with ln PGV.
    pub rho_pgv: Vec<f64>,
    /// The conditional covariance of ln Sa (periods x periods).
    #[serde(skip)]
    pub cov: Vec<Vec<f64>>,
    /// Probability that a motion of PGV = level at the site is pulse-like.
    pub pulse_probability: f64,
    /// Shahi and Baker (2011) ln T_p, s.
    pub pulse_period: LnNormal,
    /// ln CAV_2 given PGV (None when the pool is too small to fit it).
    pub cav2: Option<LnNormal>,
    /// ln omega_v given PGV.
    pub omega_v: Option<LnNormal>,
}

/// The periods of a bridge's target, s: 12 log-spaced from 0.2 T_n to the longer of
/// 3 T_n and 3 s (the rocking bridge responds at and beyond the column's period: its
/// apparent period grows with the rotation), within the model's 0.01-10 s.
pub fn target_periods(tn_s: f64) -> Result<Vec<f64>> {
    if !(tn_s.is_finite() && tn_s > 0.0) {
        invalid!("the bridge's period T_n = {tn_s} s: need a positive period");
    }
    let lo = (0.2 * tn_s).clamp(0.01, 2.0);
    let hi = (3.0 * tn_s).clamp(3.0, 10.0);
    Ok(rockfrag_motions::log_periods(lo, hi, 12))
}

/// The pulse probability given PGV = x (module docs).
pub fn pulse_given_pgv(spread: &ScenarioSpread, pgv_m_s: f64) -> f64 {
    let p0 = spread.pulse_probability.clamp(0.0, 1.0);
    let s2 = spread.pooled_sd_ln_pgv.powi(2);
    if p0 == 0.0 || p0 == 1.0 || s2.is_nan() || s2 <= 0.0 {
        return p0;
    }
    let (mp, mn) = (spread.ln_pgv_pulse.mean, spread.ln_pgv_no_pulse.mean);
    let logit = (p0 / (1.0 - p0)).ln() + (mp - mn) / s2 * (pgv_m_s.ln() - 0.5 * (mp + mn));
    1.0 / (1.0 + (-logit).exp())
}

/// The conditional spectrum given PGV = `level_m_s` (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct GivenPgv {
    /// epsilon of ln PGV.
    pub epsilon: f64,
    /// Conditional mean and standard deviation of ln Sa (g).
    pub spectrum: SpectrumTarget,
    /// Bradley (2012) correlation of each period's ln Sa with ln PGV.
    pub rho_pgv: Vec<f64>,
    /// The conditional covariance of ln Sa.
    pub cov: Vec<Vec<f64>>,
}

/// The conditional spectrum given PGV = `level_m_s` under `gmm` at `scenario` (module
/// docs).
pub fn cs_given_pgv(gmm: Gmm, scenario: &GmmScenario, periods_s: &[f64], level_m_s: f64) -> Result<GivenPgv> {
    if !(level_m_s.is_finite() && level_m_s > 0.0) {
        invalid!("stripe PGV {level_m_s} m/s: need a positive level");
    }
    let ctx = || format!("the conditional spectrum given PGV {level_m_s} m/s");
    let pgv = gmm.predict(scenario, Im::Pgv).map_err(motions(ctx()))?;
    let eps = (level_m_s / pgv.median).ln() / pgv.ln_std;
    let preds: Vec<_> =
        periods_s.iter().map(|&t| gmm.predict(scenario, Im::Sa(t)).map_err(motions(ctx()))).collect::<Result<_>>()?;
    let rho: Vec<f64> = periods_s.iter().map(|&t| bradley_2012_pgv(t)).collect();
    let np = periods_s.len();
    let sig: Vec<f64> = preds.iter().map(|p| p.ln_std).collect();
    let cov: Vec<Vec<f64>> = (0..np)
        .map(|i| {
            (0..np)
                .map(|j| sig[i] * sig[j] * (baker_jayaram_2008(periods_s[i], periods_s[j]) - rho[i] * rho[j]))
                .collect()
        })
        .collect();
    let spectrum = SpectrumTarget {
        periods_s: periods_s.to_vec(),
        mean_ln_sa_g: (0..np).map(|i| preds[i].median.ln() + rho[i] * eps * sig[i]).collect(),
        sd_ln_sa: (0..np).map(|i| sig[i] * (1.0 - rho[i] * rho[i]).max(0.0).sqrt()).collect(),
        conditioning_period_s: None,
    };
    spectrum.validate().map_err(motions(ctx()))?;
    Ok(GivenPgv { epsilon: eps, spectrum, rho_pgv: rho, cov })
}

/// The target of the stripe at PGV `level_m_s` (module docs).
pub fn stripe_target(
    hazard: &SiteHazard,
    periods_s: &[f64],
    spread: &ScenarioSpread,
    level_m_s: f64,
) -> Result<StripeTarget> {
    let g = cs_given_pgv(hazard.model(), &hazard.scenario, periods_s, level_m_s)?;
    Ok(StripeTarget {
        level_m_s,
        epsilon: g.epsilon,
        spectrum: g.spectrum,
        rho_pgv: g.rho_pgv,
        cov: g.cov,
        pulse_probability: pulse_given_pgv(spread, level_m_s),
        pulse_period: LnNormal {
            mean: rockfrag_motions::synth::near_fault::shahi_baker_2011_pulse_period_s(hazard.magnitude).ln(),
            sd: 0.61,
        },
        cav2: spread.cav2.map(|m| m.at(level_m_s)),
        omega_v: spread.omega_v.map(|m| m.at(level_m_s)),
    })
}
