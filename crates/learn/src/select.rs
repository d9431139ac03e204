//! Forward selection of a logistic or a linear (Gaussian) model by held-out error: each
//! step adds the candidate whose model has the least pooled out-of-fold loss, the
//! negative log-likelihood per case of the held-out rows, on the given folds (folds
//! grouped by bridge in the study, so that the error is the error on bridges the fit
//! never saw), and the selection stops when no candidate lowers it by at least one nat
//! over the whole data set (1 / n per case: half the AIC's penalty of a term, so a term
//! must pay for itself in prediction, not in fit).
//!
//! Each fold's logistic fit is the unweighted maximum-likelihood fit, or Firth's
//! estimate where the fold's data are separated or the iteration does not converge, so
//! that every candidate is scored on every fold. Each fold's linear fit is ordinary
//! least squares, its error variance the fold's s^2, and a held-out row costs
//! ln(2 pi s^2) / 2 + (y - yhat)^2 / (2 s^2) nats (the lognormal demand models of
//! Eqs. (12)-(15) are scored on the same scale as the class models).

use crate::data::Dataset;
use crate::error::{LearnError, Result};
use crate::firth::fit_firth_estimate;
use crate::linear::fit_ols;
use crate::logistic::{Weights, fit_logistic, sigmoid};

/// One step of [`cv_forward_select`]: the predictors after it and their loss.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SelectionStep {
    /// The predictors, in order of entry (empty: the intercept alone).
    pub predictors: Vec<String>,
    /// Pooled out-of-fold log loss, nats per case.
    pub log_loss: f64,
}

/// Probabilities are kept within [1e-12, 1 - 1e-12] in the log loss (a fold that
/// predicts an observed outcome as impossible costs 27.6 nats, not infinity).
const P_FLOOR: f64 = 1e-12;

/// Out-of-fold linear predictors of the logistic model of `predictors` fitted with
/// `weights` on `folds` (test rows of each fold; every row in exactly one): row i's
/// eta from the fit on the other folds (the weighted share's logit for the intercept
/// alone; Firth's estimate where a fold separates or does not converge).
pub fn oof_linear_predictors(
    data: &Dataset,
    response: &str,
    predictors: &[String],
    weights: Weights,
    folds: &[Vec<usize>],
) -> Result<Vec<f64>> {
    let n = data.rows();
    let y = data.column(response)?;
    let cols: Vec<&[f64]> = predictors.iter().map(|p| data.column(p)).collect::<Result<_>>()?;
    let w1 = match weights {
        Weights::Minority(w) => w,
        _ => 1.0,
    };
    let mut eta = vec![f64::NAN; n];
    for test in folds {
        let mut is_test = vec![false; n];
        for &i in test {
            if !eta[i].is_nan() || is_test[i] {
                return Err(LearnError::Invalid { what: "folds", reason: format!("row {i} is tested twice") });
            }
            is_test[i] = true;
        }
        let train: Vec<usize> = (0..n).filter(|&i| !is_test[i]).collect();
        if train.is_empty() {
            return Err(LearnError::Invalid { what: "folds", reason: "a fold holds every row".into() });
        }
        let coef = if predictors.is_empty() {
            let (pos, all) = train.iter().fold((0.0, 0.0), |(p, a), &i| (p + w1 * y[i], a + w1 * y[i] + (1.0 - y[i])));
            let m = (pos / all).clamp(P_FLOOR, 1.0 - P_FLOOR);
            vec![(m / (1.0 - m)).ln()]
        } else {
            let sub = data.subset(&train);
            match fit_logistic(&sub, response, predictors, weights) {
                Ok(f) => f.coefficients,
                Err(LearnError::Separation { .. }) | Err(LearnError::NoConvergence(_)) => {
                    fit_firth_estimate(&sub, response, predictors, weights)?.coefficients
                }
                Err(e) => return Err(e),
            }
        };
        for &i in test {
            eta[i] = coef[0] + cols.iter().zip(&coef[1..]).map(|(c, b)| b * c[i]).sum::<f64>();
        }
    }
    if let Some(i) = eta.iter().position(|e| e.is_nan()) {
        return Err(LearnError::Invalid { what: "folds", reason: format!("row {i} is in no fold") });
    }
    Ok(eta)
}

/// Pooled out-of-fold log loss of the unweighted logistic model of `predictors` on
/// `folds` ([`oof_linear_predictors`]), nats per case.
pub fn cv_log_loss(data: &Dataset, response: &str, predictors: &[String], folds: &[Vec<usize>]) -> Result<f64> {
    let y = data.column(response)?;
    let eta = oof_linear_predictors(data, response, predictors, Weights::Unit, folds)?;
    let loss: f64 = eta
        .iter()
        .zip(y)
        .map(|(&e, &y)| {
            let p = sigmoid(e).clamp(P_FLOOR, 1.0 - P_FLOOR);
            -(y * p.ln() + (1.0 - y) * (1.0 - p).ln())
        })
        .sum();
    Ok(loss / eta.len() as f64)
}

/// Pooled out-of-fold Gaussian negative log-likelihood of the linear model of
/// `predictors` on `folds`, nats per case (module docs).
pub fn cv_gaussian_loss(data: &Dataset, response: &str, predictors: &[String], folds: &[Vec<usize>]) -> Result<f64> {
    let n = data.rows();
    let y = data.column(response)?;
    let cols: Vec<&[f64]> = predictors.iter().map(|p| data.column(p)).collect::<Result<_>>()?;
    let mut tested = vec![false; n];
    let mut loss = 0.0;
    for test in folds {
        for &i in test {
            if tested[i] {
                return Err(LearnError::Invalid { what: "folds", reason: format!("row {i} is tested twice") });
            }
            tested[i] = true;
        }
        let is_test: std::collections::HashSet<usize> = test.iter().copied().collect();
        let train: Vec<usize> = (0..n).filter(|i| !is_test.contains(i)).collect();
        let f = fit_ols(&data.subset(&train), response, predictors)?;
        let s2 = f.residual_variance.max(f64::MIN_POSITIVE);
        for &i in test {
            let yhat =
                f.coefficients[0] + cols.iter().enumerate().map(|(j, c)| f.coefficients[j + 1] * c[i]).sum::<f64>();
            loss += 0.5 * (2.0 * std::f64::consts::PI * s2).ln() + (y[i] - yhat).powi(2) / (2.0 * s2);
        }
    }
    if let Some(i) = tested.iter().position(|t| !t) {
        return Err(LearnError::Invalid { what: "folds", reason: format!("row {i} is in no fold") });
    }
    Ok(loss / n as f64)
}

/// The model family a selection scores.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeldOutLoss {
    /// Logistic, [`cv_log_loss`].
    Logistic,
    /// Linear with a Gaussian error, [`cv_gaussian_loss`].
    Gaussian,
}

/// Forward selection over `candidates` by [`cv_log_loss`] on `folds`, at most
/// `max_terms` predictors: the path from the intercept alone, each step the best
/// addition, until none lowers the loss by at least 1 / n nats per case. The last
/// step is the selected model.
pub fn cv_forward_select(
    data: &Dataset,
    response: &str,
    candidates: &[String],
    folds: &[Vec<usize>],
    max_terms: usize,
) -> Result<Vec<SelectionStep>> {
    cv_forward_select_with(data, response, candidates, folds, max_terms, HeldOutLoss::Logistic)
}

/// [`cv_forward_select`] of a model of the family `loss` (the step's `log_loss` is then
/// that family's held-out negative log-likelihood per case).
pub fn cv_forward_select_with(
    data: &Dataset,
    response: &str,
    candidates: &[String],
    folds: &[Vec<usize>],
    max_terms: usize,
    loss: HeldOutLoss,
) -> Result<Vec<SelectionStep>> {
    let score = |preds: &[String]| match loss {
        HeldOutLoss::Logistic => cv_log_loss(data, response, preds, folds),
        HeldOutLoss::Gaussian => cv_gaussian_loss(data, response, preds, folds),
    };
    let n = data.rows();
    if n == 0 {
        return Err(LearnError::Invalid { what: "selection", reason: "no rows".into() });
    }
    let min_gain = 1.0 / n as f64;
    let mut path = vec![SelectionStep { predictors: vec![], log_loss: score(&[])? }];
    let mut left: Vec<String> = candidates.to_vec();
    while path.len() <= max_terms && !left.is_empty() {
        let current = path.last().expect("the path starts with the intercept");
        let mut best: Option<(usize, f64)> = None;
        for (k, c) in left.iter().enumerate() {
            let mut trial = current.predictors.clone();
            trial.push(c.clone());
            // A candidate whose fit fails on some fold (collinear with the model) is
            // not a candidate at this step.
            let Ok(l) = score(&trial) else { continue };
            if l.is_finite() && best.is_none_or(|(_, b)| l < b) {
                best = Some((k, l));
            }
        }
        match best {
            Some((k, l)) if current.log_loss - l >= min_gain => {
                let mut predictors = current.predictors.clone();
                predictors.push(left.remove(k));
                path.push(SelectionStep { predictors, log_loss: l });
            }
            _ => break,
        }
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// The intercept-only loss is the binary entropy of the training share, by hand:
    /// 2 folds of 4 rows, y = (1, 0, 0, 0 | 1, 1, 0, 0). Fold 1 tests rows 0-3 with the
    /// share 1/2 of rows 4-7: 4 ln 2; fold 2 tests rows 4-7 with 1/4: -(2 ln 1/4 + 2 ln
    /// 3/4). Mean over 8 rows.
    #[test]
    fn the_intercept_loss_is_the_held_out_entropy() {
        let y = vec![1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0];
        let d = Dataset::new(vec!["y".into()], vec![y]).unwrap();
        let folds = vec![vec![0, 1, 2, 3], vec![4, 5, 6, 7]];
        let l = cv_log_loss(&d, "y", &[], &folds).unwrap();
        let by_hand = (4.0 * 2f64.ln() - 2.0 * 0.25f64.ln() - 2.0 * 0.75f64.ln()) / 8.0;
        assert!((l - by_hand).abs() < 1e-14, "{l} vs {by_hand}");
        // Weighted 2 on y = 1: fold 1's training share 2 x 2 / (2 x 2 + 2) = 2/3, eta
        // ln 2; fold 2's 2 / (2 + 3) = 2/5, eta ln(2/3).
        let eta = oof_linear_predictors(&d, "y", &[], Weights::Minority(2.0), &folds).unwrap();
        assert!((eta[0] - 2f64.ln()).abs() < 1e-14 && (eta[7] - (2.0f64 / 3.0).ln()).abs() < 1e-14, "{eta:?}");
        assert!(oof_linear_predictors(&d, "y", &[], Weights::Unit, &folds[..1]).is_err(), "rows in no fold");
    }

    /// The Gaussian held-out loss by hand: 2 folds, y = (0, 2 | 1, 3), intercept only.
    /// Fold 1 trains on (1, 3): mean 2, s^2 = 2; its test rows cost ln(4 pi) / 2 + 4 / 4
    /// and ln(4 pi) / 2 + 0. Fold 2 trains on (0, 2): mean 1, s^2 = 2; (1 - 1)^2 and
    /// (3 - 1)^2 = 4 give the same. Mean: ln(4 pi) / 2 + 1 / 2.
    #[test]
    fn the_gaussian_intercept_loss_by_hand() {
        let d = Dataset::new(vec!["y".into()], vec![vec![0.0, 2.0, 1.0, 3.0]]).unwrap();
        let l = cv_gaussian_loss(&d, "y", &[], &[vec![0, 1], vec![2, 3]]).unwrap();
        let by_hand = 0.5 * (4.0 * std::f64::consts::PI).ln() + 0.5;
        assert!((l - by_hand).abs() < 1e-14, "{l} vs {by_hand}");
        assert!(cv_gaussian_loss(&d, "y", &[], &[vec![0, 1]]).is_err(), "rows in no fold");
    }

    /// A linear model: the informative predictor enters, the noise one does not.
    #[test]
    fn the_gaussian_selection_takes_the_signal() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(8);
        let n = 400;
        let x: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let z: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let y: Vec<f64> = x.iter().map(|&x| 1.0 + 0.8 * x + rng.random_range(-0.5..0.5)).collect();
        let d = Dataset::new(vec!["y".into(), "x".into(), "z".into()], vec![y, x, z]).unwrap();
        let folds = crate::kfold(n, 5, 3).unwrap();
        let path =
            cv_forward_select_with(&d, "y", &["z".into(), "x".into()], &folds, 4, HeldOutLoss::Gaussian).unwrap();
        assert_eq!(path.last().unwrap().predictors, vec!["x".to_string()]);
    }

    /// The informative predictor enters and the noise one does not.
    #[test]
    fn the_informative_predictor_is_selected_and_noise_is_not() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(5);
        let n = 600;
        let x: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let z: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let y: Vec<f64> =
            x.iter().map(|&x| if rng.random_range(0.0..1.0) < sigmoid(-0.5 + 2.0 * x) { 1.0 } else { 0.0 }).collect();
        let d = Dataset::new(vec!["y".into(), "x".into(), "z".into()], vec![y, x, z]).unwrap();
        let folds = crate::kfold(n, 10, 3).unwrap();
        let path = cv_forward_select(&d, "y", &["z".into(), "x".into()], &folds, 4).unwrap();
        assert_eq!(path.last().unwrap().predictors, vec!["x".to_string()]);
        assert!(path[1].log_loss < path[0].log_loss);
    }
}
