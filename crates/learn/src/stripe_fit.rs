//! The lognormal fragility function fitted to multiple-stripe counts by maximum
//! likelihood (Baker 2015, "Efficient analytical fragility function fitting using dynamic
//! structural analysis", Earthquake Spectra 31(1), Eq. (11)): at stripe j, n_j analyses at
//! the level x_j of which z_j exceed the limit state, P(x) = Phi(ln(x / theta) / beta),
//! and (theta, beta) maximise sum_j [z_j ln P(x_j) + (n_j - z_j) ln(1 - P(x_j))].
//!
//! The counts z_j may be fractional: when a lognormal capacity is convolved with each
//! observed demand (rockfrag's `assess`), z_j is the expected number of exceedances,
//! sum_i P(C < D_ij), and the binomial likelihood is then a quasi-likelihood whose score
//! equations are the same (Wedderburn 1974; what statsmodels' GLM-binomial with
//! `var_weights = n_j` and proportions z_j / n_j maximises, the reference of the tests).
//!
//! Fitted by Fisher scoring on a + b ln x (probit link), started from the probit
//! regression of the clamped fractions, with step halving on the likelihood; theta =
//! exp(-a / b), beta = 1 / b, standard errors by the delta method from the inverse
//! information.

use crate::error::{LearnError, Result};
use statrs::distribution::{Continuous, ContinuousCDF, Normal};

/// A fragility function fitted to stripe counts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StripeFragility {
    /// Median theta, in the IM's unit.
    pub median: f64,
    /// Dispersion beta (of ln IM).
    pub beta: f64,
    /// Standard error of the median (delta method).
    pub se_median: f64,
    /// Standard error of beta (delta method).
    pub se_beta: f64,
    /// Log-likelihood at the estimate.
    pub log_likelihood: f64,
    /// Analyses over all stripes.
    pub trials: f64,
    /// Exceedances over all stripes (expected, when fractional).
    pub events: f64,
}

impl StripeFragility {
    /// Phi(ln(x / theta) / beta).
    pub fn probability(&self, x: f64) -> f64 {
        Normal::standard().cdf((x / self.median).ln() / self.beta)
    }
}

fn log_phi(x: f64) -> f64 {
    let c = Normal::standard().cdf(x);
    if c > 1e-300 { c.ln() } else { -0.5 * x * x - (-x).ln() - 0.5 * (2.0 * std::f64::consts::PI).ln() }
}

/// Fits Phi(ln(x / theta) / beta) to `events` out of `trials` at `levels` (module
/// docs). Stripes with no trials are skipped. Errors: columns of different lengths, a
/// level that is not positive, counts that are negative, not finite or above the trials,
/// no exceedance or nothing but exceedances, fewer than two stripes with trials, or
/// stripes that separate (every stripe below a level has none and every stripe above has
/// only exceedances: no finite estimate).
pub fn fit_stripe_fragility(levels: &[f64], trials: &[f64], events: &[f64]) -> Result<StripeFragility> {
    if trials.len() != levels.len() || events.len() != levels.len() {
        return Err(LearnError::Invalid { what: "stripe data", reason: "columns of different lengths".into() });
    }
    let mut d = Vec::with_capacity(levels.len());
    for (j, ((&x, &n), &z)) in levels.iter().zip(trials).zip(events).enumerate() {
        if !(x.is_finite() && x > 0.0) {
            return Err(LearnError::Invalid {
                what: "stripe level",
                reason: format!("stripe {j}: {x} is not positive"),
            });
        }
        if !(n.is_finite() && n >= 0.0 && z.is_finite() && z >= 0.0 && z <= n * (1.0 + 1e-12)) {
            return Err(LearnError::Invalid {
                what: "stripe counts",
                reason: format!("stripe {j}: {z} exceedances in {n} trials"),
            });
        }
        if n > 0.0 {
            d.push((x.ln(), n, z.min(n)));
        }
    }
    let (nt, zt) = d.iter().fold((0.0, 0.0), |a, s| (a.0 + s.1, a.1 + s.2));
    if d.len() < 2 {
        return Err(LearnError::TooFewRows { rows: d.len(), params: 2 });
    }
    if zt <= 0.0 || zt >= nt {
        return Err(LearnError::Invalid {
            what: "stripe counts",
            reason: format!("{zt} exceedances in {nt} trials: a fragility function needs both outcomes"),
        });
    }
    let ll = |a: f64, b: f64| -> f64 {
        d.iter()
            .map(|&(lx, n, z)| {
                let eta = a + b * lx;
                let (l1, l0) = (log_phi(eta), log_phi(-eta));
                let s1 = if z > 0.0 { z * l1 } else { 0.0 };
                let s0 = if n - z > 0.0 { (n - z) * l0 } else { 0.0 };
                s1 + s0
            })
            .sum()
    };
    let nrm = Normal::standard();
    let (mut a, mut b) = start(&d);
    let mut cur = ll(a, b);
    let mut info = [[0.0; 2]; 2];
    let mut converged = false;
    for _ in 0..500 {
        let (mut u0, mut u1) = (0.0, 0.0);
        info = [[0.0; 2]; 2];
        for &(lx, n, z) in &d {
            let eta = a + b * lx;
            let mu = nrm.cdf(eta).clamp(1e-300, 1.0 - 1e-16);
            let ph = nrm.pdf(eta);
            let v = mu * (1.0 - mu);
            let s = (z - n * mu) * ph / v;
            let w = n * ph * ph / v;
            u0 += s;
            u1 += s * lx;
            info[0][0] += w;
            info[0][1] += w * lx;
            info[1][1] += w * lx * lx;
        }
        info[1][0] = info[0][1];
        let det = info[0][0] * info[1][1] - info[0][1] * info[1][0];
        if !(det.is_finite() && det > 0.0) {
            break;
        }
        let da = (info[1][1] * u0 - info[0][1] * u1) / det;
        let db = (info[0][0] * u1 - info[1][0] * u0) / det;
        let mut t = 1.0;
        let mut moved = false;
        for _ in 0..60 {
            let (ca, cb) = (a + t * da, b + t * db);
            let l = ll(ca, cb);
            if l.is_finite() && l >= cur - 1e-13 * cur.abs().max(1.0) {
                let step = (t * da).abs().max((t * db).abs());
                a = ca;
                b = cb;
                cur = l;
                moved = true;
                converged = step < 1e-11 * (1.0 + a.abs().max(b.abs()));
                break;
            }
            t *= 0.5;
        }
        if converged || !moved {
            converged = converged || (!moved && b.abs() < 1e6);
            break;
        }
    }
    if !converged || b > 1e6 || separated(&d) {
        if separated(&d) {
            return Err(LearnError::Invalid {
                what: "stripe counts",
                reason:
                    "the stripes separate (none below a level, all above it): no finite maximum-likelihood estimate"
                        .into(),
            });
        }
        return Err(LearnError::Invalid {
            what: "stripe counts",
            reason: "no finite maximum-likelihood estimate (the dispersion tends to 0: the exceedances sit at one end of the stripes or step between two levels)".into(),
        });
    }
    if b <= 0.0 {
        return Err(LearnError::Invalid {
            what: "stripe fit",
            reason: format!(
                "the exceedance probability decreases with the IM (slope {b:.4}): not a fragility function"
            ),
        });
    }
    // Covariance of (a, b) = inverse information.
    let det = info[0][0] * info[1][1] - info[0][1] * info[1][0];
    let (vaa, vab, vbb) = (info[1][1] / det, -info[0][1] / det, info[0][0] / det);
    let median = (-a / b).exp();
    let (dm_da, dm_db) = (-median / b, median * a / (b * b));
    let se_median = (dm_da * dm_da * vaa + 2.0 * dm_da * dm_db * vab + dm_db * dm_db * vbb).max(0.0).sqrt();
    Ok(StripeFragility {
        median,
        beta: 1.0 / b,
        se_median,
        se_beta: vbb.max(0.0).sqrt() / (b * b),
        log_likelihood: cur,
        trials: nt,
        events: zt,
    })
}

/// The start of the scoring: least squares of probit(fraction) on ln x, fractions
/// clamped to [0.5 / n, 1 - 0.5 / n]; a flat or decreasing start falls back to a slope
/// of 2 (beta = 0.5) about the weighted mean of ln x.
fn start(d: &[(f64, f64, f64)]) -> (f64, f64) {
    let nrm = Normal::standard();
    let (mut sx, mut sy, mut sxx, mut sxy, mut sw) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(lx, n, z) in d {
        let f = (z / n).clamp(0.5 / n, 1.0 - 0.5 / n);
        let y = nrm.inverse_cdf(f);
        sw += n;
        sx += n * lx;
        sy += n * y;
        sxx += n * lx * lx;
        sxy += n * lx * y;
    }
    let var = sxx - sx * sx / sw;
    let mut b = if var > 0.0 { (sxy - sx * sy / sw) / var } else { 0.0 };
    if !(b.is_finite() && b > 0.05) {
        b = 2.0;
    }
    ((sy - b * sx) / sw, b)
}

/// Every stripe all-or-nothing with the fractions stepping up once: no finite MLE.
fn separated(d: &[(f64, f64, f64)]) -> bool {
    let allornone = d.iter().all(|&(_, n, z)| z <= 0.0 || z >= n);
    let mut seen_one = false;
    let monotone = d.iter().all(|&(_, n, z)| {
        let one = z >= n;
        let ok = !seen_one || one;
        seen_one |= one;
        ok
    });
    allornone && monotone
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact counts of a lognormal fragility (theta 0.8, beta 0.4) at 200 trials per
    /// stripe: the expected counts are a fixed point of the likelihood equations, so
    /// the fit returns the generating parameters.
    #[test]
    fn expected_counts_give_back_the_generating_curve() {
        let levels = [0.2, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0];
        let n = [200.0; 7];
        let f = |x: f64| Normal::standard().cdf((x / 0.8f64).ln() / 0.4);
        let z: Vec<f64> = levels.iter().map(|&x| 200.0 * f(x)).collect();
        let fit = fit_stripe_fragility(&levels, &n, &z).unwrap();
        approx::assert_relative_eq!(fit.median, 0.8, max_relative = 1e-9);
        approx::assert_relative_eq!(fit.beta, 0.4, max_relative = 1e-9);
    }

    #[test]
    fn separated_and_degenerate_stripes_are_errors() {
        let e = fit_stripe_fragility(&[0.1, 0.2, 0.4], &[10.0; 3], &[0.0, 10.0, 10.0]).unwrap_err();
        assert!(e.to_string().contains("separate"), "{e}");
        let e = fit_stripe_fragility(&[0.1, 0.2], &[10.0; 2], &[0.0, 0.0]).unwrap_err();
        assert!(e.to_string().contains("both outcomes"), "{e}");
        let e = fit_stripe_fragility(&[0.1, -0.2], &[10.0; 2], &[1.0, 2.0]).unwrap_err();
        assert!(e.to_string().contains("stripe 1"), "{e}");
        let e = fit_stripe_fragility(&[0.1, 0.2], &[10.0; 2], &[1.0, 12.0]).unwrap_err();
        assert!(e.to_string().contains("12 exceedances in 10"), "{e}");
    }
}
