//! Probabilities that mean what they say (issue 39): the prior correction of a
//! class-weighted logistic fit, reliability diagrams and the Brier score.
//!
//! **Prior correction.** A logistic model fitted with weight w on every y = 1 row
//! maximises the likelihood of a sample in which the y = 1 class is w times as common as
//! it is: weighting is choice-based sampling by another name, and for a correctly
//! specified logit it shifts only the intercept, by ln w (King and Zeng 2001, "Logistic
//! regression in rare events data", Political Analysis 9(2), Eq. (7), with
//! (1 - tau) / tau x ybar / (1 - ybar) = w). The paper's P(O|U) (Eq. (11)) is fitted with
//! w = 0.9 n_rocking / n_overturned for a classifier's balance of accuracy and recall;
//! used as a probability it overstates the odds of overturning about w times.
//! [`prior_corrected`] subtracts ln w from the intercept. For an intercept-only model,
//! or any saturated one, the correction gives the unweighted MLE exactly (a test).
//!
//! **Reliability.** [`reliability`] bins predicted probabilities into equal-width bins
//! and gives each bin's count, mean prediction and observed share (a reliability
//! diagram; Wilks 2011, Statistical Methods in the Atmospheric Sciences, section 8.4.4);
//! [`brier`] is the mean squared difference of prediction and outcome (Brier 1950).

use crate::error::{LearnError, Result};
use crate::logistic::Weights;

/// The coefficients of a fit made with `weights`, prior-corrected to the unweighted
/// population (module docs): the intercept less ln w for [`Weights::Minority`]`(w)`,
/// unchanged for [`Weights::Unit`].
pub fn prior_corrected(coefficients: &[f64], weights: Weights) -> Result<Vec<f64>> {
    let mut c = coefficients.to_vec();
    if c.is_empty() {
        return Err(LearnError::Invalid { what: "prior correction", reason: "no coefficients".into() });
    }
    if let Weights::Minority(w) = weights {
        if !(w.is_finite() && w > 0.0) {
            return Err(LearnError::Invalid { what: "prior correction", reason: format!("minority weight {w}") });
        }
        c[0] -= w.ln();
    }
    Ok(c)
}

/// One bin of a reliability diagram.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ReliabilityBin {
    /// Lower edge of the predicted probability.
    pub from: f64,
    /// Upper edge.
    pub to: f64,
    /// Cases in the bin.
    pub n: usize,
    /// Mean predicted probability of the bin's cases.
    pub predicted: f64,
    /// Observed share of y = 1 among them.
    pub observed: f64,
}

impl ReliabilityBin {
    /// Observed minus predicted.
    pub fn gap(&self) -> f64 {
        self.observed - self.predicted
    }
}

fn check(pred: &[f64], obs: &[f64]) -> Result<()> {
    if pred.len() != obs.len() || pred.is_empty() {
        return Err(LearnError::Invalid {
            what: "calibration",
            reason: format!("{} predictions against {} outcomes", pred.len(), obs.len()),
        });
    }
    if let Some((i, p)) = pred.iter().enumerate().find(|(_, p)| !(**p >= 0.0 && **p <= 1.0)) {
        return Err(LearnError::Invalid { what: "calibration", reason: format!("prediction {i} is {p}") });
    }
    if let Some((i, y)) = obs.iter().enumerate().find(|(_, y)| !(**y >= 0.0 && **y <= 1.0)) {
        return Err(LearnError::Invalid { what: "calibration", reason: format!("outcome {i} is {y}") });
    }
    Ok(())
}

/// A reliability diagram of `bins` equal-width bins over [0, 1] (a prediction of exactly
/// 1 falls in the last); empty bins are left out. Outcomes may be fractions (a stripe's
/// share), which then count as that many successes.
pub fn reliability(pred: &[f64], obs: &[f64], bins: usize) -> Result<Vec<ReliabilityBin>> {
    check(pred, obs)?;
    if bins == 0 {
        return Err(LearnError::Invalid { what: "reliability diagram", reason: "0 bins".into() });
    }
    let mut acc = vec![(0usize, 0.0f64, 0.0f64); bins];
    for (p, y) in pred.iter().zip(obs) {
        let k = ((p * bins as f64) as usize).min(bins - 1);
        acc[k].0 += 1;
        acc[k].1 += p;
        acc[k].2 += y;
    }
    Ok(acc
        .iter()
        .enumerate()
        .filter(|(_, a)| a.0 > 0)
        .map(|(k, a)| ReliabilityBin {
            from: k as f64 / bins as f64,
            to: (k + 1) as f64 / bins as f64,
            n: a.0,
            predicted: a.1 / a.0 as f64,
            observed: a.2 / a.0 as f64,
        })
        .collect())
}

/// The Brier score: the mean of (prediction - outcome)^2.
pub fn brier(pred: &[f64], obs: &[f64]) -> Result<f64> {
    check(pred, obs)?;
    Ok(pred.iter().zip(obs).map(|(p, y)| (p - y).powi(2)).sum::<f64>() / pred.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Dataset, fit_logistic};

    #[test]
    fn prior_correction_recovers_the_unweighted_fit_of_a_saturated_model() {
        // One binary predictor: the logit is saturated (two cells), so the weighted MLE
        // is the unweighted one with ln w added to the intercept, exactly.
        // Cell x = 0: 3 of 20 positive; cell x = 1: 9 of 15.
        let (mut x, mut y) = (vec![], vec![]);
        for (xv, n, k) in [(0.0, 20, 3), (1.0, 15, 9)] {
            for i in 0..n {
                x.push(xv);
                y.push(if i < k { 1.0 } else { 0.0 });
            }
        }
        let d = Dataset::new(vec!["x".into(), "y".into()], vec![x, y]).unwrap();
        let p = ["x".to_string()];
        let unit = fit_logistic(&d, "y", &p, Weights::Unit).unwrap();
        let w = Weights::Minority(4.25);
        let weighted = fit_logistic(&d, "y", &p, w).unwrap();
        // By hand: logit(3/17) = ln(3/17), logit(9/6) slope ln(9/6) - ln(3/17).
        assert!((unit.coefficients[0] - (3.0f64 / 17.0).ln()).abs() < 1e-9);
        assert!((weighted.coefficients[0] - (4.25f64 * 3.0 / 17.0).ln()).abs() < 1e-9);
        let c = prior_corrected(&weighted.coefficients, w).unwrap();
        for (a, b) in c.iter().zip(&unit.coefficients) {
            assert!((a - b).abs() < 1e-9, "{c:?} vs {:?}", unit.coefficients);
        }
        assert_eq!(prior_corrected(&[1.0, 2.0], Weights::Unit).unwrap(), vec![1.0, 2.0]);
        assert!(prior_corrected(&[1.0], Weights::Minority(0.0)).is_err());
        assert!(prior_corrected(&[], Weights::Unit).is_err());
    }

    #[test]
    fn reliability_and_brier_by_hand() {
        let pred = [0.05, 0.15, 0.12, 0.95, 1.0, 0.5];
        let obs = [0.0, 1.0, 0.0, 1.0, 1.0, 0.25];
        let r = reliability(&pred, &obs, 10).unwrap();
        assert_eq!(r.len(), 4);
        assert_eq!((r[0].n, r[0].predicted, r[0].observed), (1, 0.05, 0.0));
        assert_eq!(r[1].n, 2);
        assert!((r[1].predicted - 0.135).abs() < 1e-15 && (r[1].observed - 0.5).abs() < 1e-15);
        assert!((r[1].gap() - 0.365).abs() < 1e-15);
        assert_eq!((r[2].from, r[2].n, r[2].observed), (0.5, 1, 0.25));
        // 0.95 and 1.0 share the last bin.
        assert_eq!((r[3].n, r[3].observed), (2, 1.0));
        let b = brier(&pred, &obs).unwrap();
        let by_hand = (0.0025 + 0.7225 + 0.0144 + 0.0025 + 0.0 + 0.0625) / 6.0;
        assert!((b - by_hand).abs() < 1e-15, "{b}");
        assert!(reliability(&[0.1], &[0.0, 1.0], 10).is_err());
        assert!(reliability(&[f64::NAN], &[0.0], 10).is_err());
        assert!(brier(&[0.5], &[2.0]).is_err());
        assert!(reliability(&[0.5], &[1.0], 0).is_err());
    }
}
