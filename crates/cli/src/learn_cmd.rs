//! `rockfrag fit`: OLS or weighted logistic regression of a CSV file.
use crate::output::print_json;
use anyhow::{Result, bail};
use rockfrag_learn::{Criterion, Dataset, Family, Weights, cv_logistic, cv_ols, stepwise};
use rockfrag_study::outputs;
use serde_json::Value;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag fit`.
#[derive(Debug, clap::Args)]
pub struct FitArgs {
    /// CSV file with a header row.
    #[arg(long)]
    data: PathBuf,
    /// Response column.
    #[arg(long)]
    response: String,
    /// Predictor columns, comma separated (the candidates with --stepwise).
    #[arg(long, value_delimiter = ',')]
    predictors: Vec<String>,
    /// Logistic regression (0/1 response) instead of OLS.
    #[arg(long)]
    logistic: bool,
    /// Weight of every y = 1 row (logistic).
    #[arg(long)]
    minority_weight: Option<f64>,
    /// Firth's bias-reduced logistic regression (exists for separated data), with
    /// profile penalised-likelihood confidence intervals and p-values (with --logistic).
    #[arg(long, requires = "logistic", conflicts_with_all = ["stepwise", "folds"])]
    firth: bool,
    /// Forward-backward stepwise selection over --predictors.
    #[arg(long)]
    stepwise: bool,
    /// Stepwise criterion: pvalue (default, 0.05 in / 0.10 out), aic or bic.
    #[arg(long, default_value = "pvalue", value_parser = parse_criterion)]
    criterion: Criterion,
    /// k-fold cross-validation of the final model.
    #[arg(long)]
    folds: Option<usize>,
    /// Seed of the fold shuffle.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print JSON (the only format).
    #[arg(long)]
    json: bool,
}

/// `--criterion`: pvalue (0.05 in / 0.10 out), aic or bic.
fn parse_criterion(s: &str) -> Result<Criterion, String> {
    match s {
        "pvalue" => Ok(Criterion::default()),
        "aic" => Ok(Criterion::Aic),
        "bic" => Ok(Criterion::Bic),
        other => Err(format!("unknown criterion {other:?} (pvalue, aic or bic)")),
    }
}

pub fn fit(a: FitArgs) -> Result<ExitCode> {
    if a.predictors.is_empty() && a.stepwise {
        bail!("--stepwise needs candidate --predictors");
    }
    let mut wanted = vec![a.response.clone()];
    wanted.extend(a.predictors.iter().cloned());
    let d = Dataset::read_csv(&a.data, &wanted)?;
    let weights = a.minority_weight.map_or(Weights::Unit, Weights::Minority);
    let family = if a.logistic { Family::Binomial(weights) } else { Family::Gaussian };
    if a.firth {
        print_json(&outputs::firth_json(&rockfrag_learn::fit_firth(&d, &a.response, &a.predictors, weights)?))?;
        return Ok(ExitCode::SUCCESS);
    }
    let (model, selected) = if a.stepwise {
        let s = stepwise(&d, &a.response, &a.predictors, family, a.criterion)?;
        (s.fit, Some(s.selected))
    } else {
        (rockfrag_learn::fit(&d, &a.response, &a.predictors, family)?, None)
    };
    let mut out = outputs::fit_json(d.rows(), &model, selected.as_deref());
    if let Some(k) = a.folds {
        let preds = model.predictors().to_vec();
        let cv = if a.logistic {
            outputs::cv_logistic_json(k, a.seed, &cv_logistic(&d, &a.response, &preds, weights, k, a.seed)?)
        } else {
            outputs::cv_ols_json(k, a.seed, &cv_ols(&d, &a.response, &preds, k, a.seed)?)
        };
        out.insert("cv".into(), cv);
    }
    print_json(&Value::Object(out))?;
    Ok(ExitCode::SUCCESS)
}

/// Arguments of `rockfrag fragility-fit`.
#[derive(Debug, clap::Args)]
pub struct FragilityFitArgs {
    /// CSV file with a header row (e.g. a study's cases.csv).
    #[arg(long)]
    data: PathBuf,
    /// IM column (positive).
    #[arg(long)]
    im: String,
    /// Outcome column: 1 failed, 0 survived.
    #[arg(long)]
    failed: String,
    /// Covariate columns, comma separated (entered linearly; log-transform them in the
    /// file if they act in ln).
    #[arg(long, value_delimiter = ',')]
    covariates: Vec<String>,
    /// Link: probit (the lognormal fragility) or logit.
    #[arg(long, default_value = "probit", value_parser = ["probit", "logit"])]
    link: String,
    /// Print JSON (the only format).
    #[arg(long)]
    json: bool,
}

/// `rockfrag fragility-fit`: a fragility function fitted to binary outcomes by maximum
/// likelihood.
pub fn fragility_fit(a: FragilityFitArgs) -> Result<ExitCode> {
    let mut wanted = vec![a.im.clone(), a.failed.clone()];
    wanted.extend(a.covariates.iter().cloned());
    let d = Dataset::read_csv(&a.data, &wanted)?;
    let link = if a.link == "logit" { rockfrag_learn::Link::Logit } else { rockfrag_learn::Link::Probit };
    let z: Vec<Vec<f64>> =
        a.covariates.iter().map(|c| d.column(c).map(|v| v.to_vec())).collect::<std::result::Result<_, _>>()?;
    let f = rockfrag_learn::fit_fragility(d.column(&a.im)?, d.column(&a.failed)?, &z, link)?;
    let out = outputs::fragility_fit_json(&f, &a.link, &a.covariates);
    print_json(&out)?;
    Ok(ExitCode::SUCCESS)
}
