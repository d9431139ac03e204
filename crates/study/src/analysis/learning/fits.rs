//! The report of one fitted model: ordinary least squares, the logistic MLE (Firth's
//! penalised likelihood where the data separate), their cross-validation.

use super::ModelReport;
use crate::Result;
use crate::config::StudyConfig;
use rockfrag_learn::{Dataset, Weights, cv_logistic, cv_ols, fit_logistic, fit_ols};

pub(super) fn ols_report(
    cfg: &StudyConfig,
    key: &str,
    how: &str,
    d: &Dataset,
    preds: &[String],
    dropped: usize,
    excluded: Vec<String>,
) -> Result<ModelReport> {
    let f = fit_ols(d, "y", preds)?;
    let cv = cv_ols(d, "y", preds, cfg.folds, cfg.cv_seed)?;
    let y = d.column("y")?;
    Ok(ModelReport {
        key: key.into(),
        how: how.into(),
        n: f.n,
        dropped_rows: dropped,
        excluded,
        predictors: f.predictors.clone(),
        coefficients: f.coefficients.clone(),
        std_errors: f.std_errors.clone(),
        p_values: f.p_values.clone(),
        r2: Some(f.r2),
        residual_variance: Some(f.residual_variance),
        accuracy_recall: None,
        cv_r2: Some(cv.r2),
        cv_accuracy_recall: None,
        minority_weight: None,
        oof: cv.predictions.iter().zip(y).map(|(p, a)| (*p, *a)).collect(),
    })
}

#[allow(
    clippy::too_many_arguments,
    reason = "the one logistic report builder, shared by the stepwise and paper-form fits"
)]
pub(super) fn logit_report(
    cfg: &StudyConfig,
    key: &str,
    how: &str,
    d: &Dataset,
    preds: &[String],
    w: Weights,
    dropped: usize,
    excluded: Vec<String>,
) -> Result<ModelReport> {
    let f = match fit_logistic(d, "y", preds, w) {
        Ok(f) => f,
        // Separated data (the linear-programming test): Firth's penalised fit, said so.
        Err(rockfrag_learn::LearnError::Separation { kind, predictors, .. }) => {
            return firth_report(cfg, key, how, d, preds, w, dropped, excluded, kind, &predictors);
        }
        Err(e) => return Err(e.into()),
    };
    let cv = cv_logistic(d, "y", preds, w, cfg.folds, cfg.cv_seed)?;
    let fit = Classifier {
        n: f.n,
        predictors: &f.predictors,
        coefficients: &f.coefficients,
        std_errors: &f.std_errors,
        p_values: &f.p_values,
        accuracy_recall: (f.accuracy, f.recall),
        cv_accuracy_recall: (cv.accuracy, cv.recall),
    };
    Ok(classifier_report(key, how.into(), dropped, excluded, fit, w))
}

/// A fitted classifier's numbers, for its report.
struct Classifier<'a> {
    n: usize,
    predictors: &'a [String],
    coefficients: &'a [f64],
    std_errors: &'a [f64],
    p_values: &'a [f64],
    accuracy_recall: (f64, f64),
    cv_accuracy_recall: (f64, f64),
}

fn classifier_report(
    key: &str,
    how: String,
    dropped: usize,
    excluded: Vec<String>,
    f: Classifier,
    w: Weights,
) -> ModelReport {
    ModelReport {
        key: key.into(),
        how,
        n: f.n,
        dropped_rows: dropped,
        excluded,
        predictors: f.predictors.to_vec(),
        coefficients: f.coefficients.to_vec(),
        std_errors: f.std_errors.to_vec(),
        p_values: f.p_values.to_vec(),
        r2: None,
        residual_variance: None,
        accuracy_recall: Some(f.accuracy_recall),
        cv_r2: None,
        cv_accuracy_recall: Some(f.cv_accuracy_recall),
        minority_weight: match w {
            Weights::Minority(x) => Some(x),
            Weights::Unit => None,
        },
        oof: vec![],
    }
}

/// A logistic model fitted by Firth's penalised likelihood because the data are
/// separated; cross-validated with Firth fits on the training folds.
#[allow(
    clippy::too_many_arguments,
    reason = "the Firth report builder takes what logit_report takes, and the separation"
)]
fn firth_report(
    cfg: &StudyConfig,
    key: &str,
    how: &str,
    d: &Dataset,
    preds: &[String],
    w: Weights,
    dropped: usize,
    excluded: Vec<String>,
    kind: &str,
    separating: &[String],
) -> Result<ModelReport> {
    let f = rockfrag_learn::fit_firth(d, "y", preds, w)?;
    let y = d.column("y")?;
    let cols: Vec<&[f64]> = preds.iter().map(|p| d.column(p)).collect::<std::result::Result<_, _>>()?;
    let prob = |coef: &[f64], i: usize| {
        rockfrag_learn::sigmoid(coef[0] + cols.iter().enumerate().map(|(j, c)| coef[j + 1] * c[i]).sum::<f64>())
    };
    let all: Vec<f64> = (0..d.rows()).map(|i| prob(&f.coefficients, i)).collect();
    let (accuracy, recall) = rockfrag_learn::accuracy_recall(y, &all);
    let folds = rockfrag_learn::kfold(d.rows(), cfg.folds, cfg.cv_seed)?;
    let (mut yy, mut pp) = (Vec::new(), Vec::new());
    for test in &folds {
        let train: Vec<usize> = (0..d.rows()).filter(|i| !test.contains(i)).collect();
        let ft = rockfrag_learn::fit_firth(&d.subset(&train), "y", preds, w)?;
        for &i in test {
            yy.push(y[i]);
            pp.push(prob(&ft.coefficients, i));
        }
    }
    let (cva, cvr) = rockfrag_learn::accuracy_recall(&yy, &pp);
    let how = format!("{how}; Firth's penalised likelihood ({kind} separation by {})", separating.join(", "));
    let fit = Classifier {
        n: f.n,
        predictors: &f.predictors,
        coefficients: &f.coefficients,
        std_errors: &f.std_errors,
        p_values: &f.p_values,
        accuracy_recall: (accuracy, recall),
        cv_accuracy_recall: (cva, cvr),
    };
    Ok(classifier_report(key, how, dropped, excluded, fit, w))
}
