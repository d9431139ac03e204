//! `rockfrag fit` (OLS or weighted logistic regression of a CSV file, stepwise selection
//! and cross-validation) and `rockfrag fragility-fit` (a fragility function fitted to
//! binary outcomes by maximum likelihood).

use super::Printed;
use crate::{Result, bail, outputs};
use rockfrag_learn::{Criterion, Dataset, Family, Weights, cv_logistic, cv_ols, stepwise};
use serde_json::Value;
use std::path::PathBuf;

/// The options of `rockfrag fit`.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct FitRequest {
    /// CSV file with a header row.
    #[cfg_attr(feature = "clap", arg(long))]
    pub data: PathBuf,
    /// Response column.
    #[cfg_attr(feature = "clap", arg(long))]
    pub response: String,
    /// Predictor columns, comma separated (the candidates with --stepwise).
    #[cfg_attr(feature = "clap", arg(long, value_delimiter = ','))]
    pub predictors: Vec<String>,
    /// Logistic regression (0/1 response) instead of OLS.
    #[cfg_attr(feature = "clap", arg(long))]
    pub logistic: bool,
    /// Weight of every y = 1 row (logistic).
    #[cfg_attr(feature = "clap", arg(long))]
    pub minority_weight: Option<f64>,
    /// Firth's bias-reduced logistic regression (exists for separated data), with
    /// profile penalised-likelihood confidence intervals and p-values (with --logistic).
    #[cfg_attr(feature = "clap", arg(long, requires = "logistic", conflicts_with_all = ["stepwise", "folds"]))]
    pub firth: bool,
    /// Forward-backward stepwise selection over --predictors.
    #[cfg_attr(feature = "clap", arg(long))]
    pub stepwise: bool,
    /// Stepwise criterion: pvalue (default, 0.05 in / 0.10 out), aic or bic.
    #[cfg_attr(feature = "clap", arg(long, default_value = "pvalue", value_parser = parse_criterion))]
    pub criterion: Criterion,
    /// k-fold cross-validation of the final model.
    #[cfg_attr(feature = "clap", arg(long))]
    pub folds: Option<usize>,
    /// Seed of the fold shuffle.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1))]
    pub seed: u64,
}

/// `--criterion`: pvalue (0.05 in / 0.10 out), aic or bic.
pub fn parse_criterion(s: &str) -> std::result::Result<Criterion, String> {
    match s {
        "pvalue" => Ok(Criterion::default()),
        "aic" => Ok(Criterion::Aic),
        "bic" => Ok(Criterion::Bic),
        other => Err(format!("unknown criterion {other:?} (pvalue, aic or bic)")),
    }
}

/// The options of `rockfrag fragility-fit`.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct FragilityFitRequest {
    /// CSV file with a header row (e.g. a study's cases.csv).
    #[cfg_attr(feature = "clap", arg(long))]
    pub data: PathBuf,
    /// IM column (positive).
    #[cfg_attr(feature = "clap", arg(long))]
    pub im: String,
    /// Outcome column: 1 failed, 0 survived.
    #[cfg_attr(feature = "clap", arg(long))]
    pub failed: String,
    /// Covariate columns, comma separated (entered linearly; log-transform them in the
    /// file if they act in ln).
    #[cfg_attr(feature = "clap", arg(long, value_delimiter = ','))]
    pub covariates: Vec<String>,
    /// Link: probit (the lognormal fragility) or logit.
    #[cfg_attr(feature = "clap", arg(long, default_value = "probit", value_parser = ["probit", "logit"]))]
    pub link: String,
}

impl FitRequest {
    /// The fit (and its cross-validation) as JSON.
    pub fn run(&self) -> Result<Printed> {
        if self.predictors.is_empty() && self.stepwise {
            bail!("--stepwise needs candidate --predictors");
        }
        let mut wanted = vec![self.response.clone()];
        wanted.extend(self.predictors.iter().cloned());
        let d = Dataset::read_csv(&self.data, &wanted)?;
        let weights = self.minority_weight.map_or(Weights::Unit, Weights::Minority);
        let family = if self.logistic { Family::Binomial(weights) } else { Family::Gaussian };
        if self.firth {
            let f = rockfrag_learn::fit_firth(&d, &self.response, &self.predictors, weights)?;
            return Printed::json(&outputs::firth_json(&f));
        }
        let (model, selected) = if self.stepwise {
            let s = stepwise(&d, &self.response, &self.predictors, family, self.criterion)?;
            (s.fit, Some(s.selected))
        } else {
            (rockfrag_learn::fit(&d, &self.response, &self.predictors, family)?, None)
        };
        let mut out = outputs::fit_json(d.rows(), &model, selected.as_deref());
        if let Some(k) = self.folds {
            let (preds, seed) = (model.predictors().to_vec(), self.seed);
            let cv = if self.logistic {
                outputs::cv_logistic_json(k, seed, &cv_logistic(&d, &self.response, &preds, weights, k, seed)?)
            } else {
                outputs::cv_ols_json(k, seed, &cv_ols(&d, &self.response, &preds, k, seed)?)
            };
            out.insert("cv".into(), cv);
        }
        Printed::json(&Value::Object(out))
    }
}

impl FragilityFitRequest {
    /// The fitted fragility as JSON.
    pub fn run(&self) -> Result<Printed> {
        let mut wanted = vec![self.im.clone(), self.failed.clone()];
        wanted.extend(self.covariates.iter().cloned());
        let d = Dataset::read_csv(&self.data, &wanted)?;
        let link = if self.link == "logit" { rockfrag_learn::Link::Logit } else { rockfrag_learn::Link::Probit };
        let z: Vec<Vec<f64>> =
            self.covariates.iter().map(|c| d.column(c).map(|v| v.to_vec())).collect::<std::result::Result<_, _>>()?;
        let f = rockfrag_learn::fit_fragility(d.column(&self.im)?, d.column(&self.failed)?, &z, link)?;
        Printed::json(&outputs::fragility_fit_json(&f, &self.link, &self.covariates))
    }
}
