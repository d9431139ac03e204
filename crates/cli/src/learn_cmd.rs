//! `rockfrag fit`: OLS or weighted logistic regression of a CSV file.
use crate::output::{json_num, print_json};
use anyhow::{Result, bail};
use rockfrag_learn::{Criterion, Dataset, Family, Fit, Weights, cv_logistic, cv_ols, fit_logistic, fit_ols, stepwise};
use serde_json::{Map, Value, json};
use std::path::{Path, PathBuf};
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
    #[arg(long, default_value = "pvalue")]
    criterion: String,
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

/// Reads the named numeric columns of a CSV file ([`Dataset::read_csv`]).
pub fn read_columns(path: &Path, wanted: &[String]) -> Result<Dataset> {
    Ok(Dataset::read_csv(path, wanted)?)
}

fn keyed(names: &[String], v: &[f64]) -> Value {
    let mut m = Map::new();
    m.insert("intercept".into(), json_num(v[0]));
    for (n, x) in names.iter().zip(&v[1..]) {
        m.insert(n.clone(), json_num(*x));
    }
    Value::Object(m)
}

pub fn fit(a: FitArgs) -> Result<ExitCode> {
    if a.predictors.is_empty() && a.stepwise {
        bail!("--stepwise needs candidate --predictors");
    }
    let mut wanted = vec![a.response.clone()];
    wanted.extend(a.predictors.iter().cloned());
    let d = read_columns(&a.data, &wanted)?;
    let weights = match a.minority_weight {
        Some(w) => Weights::Minority(w),
        None => Weights::Unit,
    };
    let family = if a.logistic { Family::Binomial(weights) } else { Family::Gaussian };
    let criterion = match a.criterion.as_str() {
        "pvalue" => Criterion::default(),
        "aic" => Criterion::Aic,
        "bic" => Criterion::Bic,
        other => bail!("unknown criterion {other:?} (pvalue, aic or bic)"),
    };
    if a.firth {
        let f = rockfrag_learn::fit_firth(&d, &a.response, &a.predictors, weights)?;
        let out = json!({
            "n": f.n, "predictors": f.predictors, "method": "firth",
            "coefficients": keyed(&f.predictors, &f.coefficients),
            "std_errors": keyed(&f.predictors, &f.std_errors),
            "ci_95_lower": keyed(&f.predictors, &f.ci_lower),
            "ci_95_upper": keyed(&f.predictors, &f.ci_upper),
            "p_values": keyed(&f.predictors, &f.p_values),
            "penalized_log_likelihood": json_num(f.penalized_log_likelihood),
            "log_likelihood": json_num(f.log_likelihood),
        });
        print_json(&out)?;
        return Ok(ExitCode::SUCCESS);
    }
    let (model, selected) = if a.stepwise {
        let s = stepwise(&d, &a.response, &a.predictors, family, criterion)?;
        (s.fit, Some(s.selected))
    } else if a.logistic {
        (Fit::Logistic(fit_logistic(&d, &a.response, &a.predictors, weights)?), None)
    } else {
        (Fit::Ols(fit_ols(&d, &a.response, &a.predictors)?), None)
    };
    let mut out = Map::new();
    out.insert("n".into(), json!(d.rows()));
    out.insert("predictors".into(), json!(model.predictors()));
    match &model {
        Fit::Ols(f) => {
            out.insert("coefficients".into(), keyed(&f.predictors, &f.coefficients));
            out.insert("std_errors".into(), keyed(&f.predictors, &f.std_errors));
            out.insert("p_values".into(), keyed(&f.predictors, &f.p_values));
            out.insert("r2".into(), json_num(f.r2));
            out.insert("adj_r2".into(), json_num(f.adj_r2));
            out.insert("residual_variance".into(), json_num(f.residual_variance));
            out.insert("log_likelihood".into(), json_num(f.log_likelihood));
            out.insert("aic".into(), json_num(f.aic));
            out.insert("bic".into(), json_num(f.bic));
        }
        Fit::Logistic(f) => {
            out.insert("coefficients".into(), keyed(&f.predictors, &f.coefficients));
            out.insert("std_errors".into(), keyed(&f.predictors, &f.std_errors));
            out.insert("p_values".into(), keyed(&f.predictors, &f.p_values));
            out.insert("log_likelihood".into(), json_num(f.log_likelihood));
            out.insert("accuracy".into(), json_num(f.accuracy));
            out.insert("recall".into(), json_num(f.recall));
            out.insert("aic".into(), json_num(f.aic));
            out.insert("bic".into(), json_num(f.bic));
        }
    }
    if let Some(s) = selected {
        out.insert("selected".into(), json!(s));
    }
    if let Some(k) = a.folds {
        let preds = model.predictors().to_vec();
        let cv = if a.logistic {
            let c = cv_logistic(&d, &a.response, &preds, weights, k, a.seed)?;
            json!({"folds": k, "seed": a.seed, "accuracy": json_num(c.accuracy), "recall": json_num(c.recall),
                   "accuracy_folds": c.accuracy_folds, "recall_folds": c.recall_folds, "failed_folds": c.failed_folds})
        } else {
            let c = cv_ols(&d, &a.response, &preds, k, a.seed)?;
            json!({"folds": k, "seed": a.seed, "r2": json_num(c.r2), "rmse": json_num(c.rmse),
                   "residual_variance_mean": json_num(c.residual_variance_mean)})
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
    let d = read_columns(&a.data, &wanted)?;
    let link = if a.link == "logit" { rockfrag_learn::Link::Logit } else { rockfrag_learn::Link::Probit };
    let z: Vec<Vec<f64>> =
        a.covariates.iter().map(|c| d.column(c).map(|v| v.to_vec())).collect::<std::result::Result<_, _>>()?;
    let f = rockfrag_learn::fit_fragility(d.column(&a.im)?, d.column(&a.failed)?, &z, link)?;
    let mut names = vec!["ln_im".to_string()];
    names.extend(a.covariates.iter().cloned());
    let out = json!({
        "n": f.n,
        "failures": f.failures,
        "link": a.link,
        "median": json_num(f.median),
        "beta": json_num(f.beta),
        "se_median": json_num(f.se_median),
        "se_beta": json_num(f.se_beta),
        "log_likelihood": json_num(f.log_likelihood),
        "coefficients": keyed(&names, &f.coefficients),
        "std_errors": keyed(&names, &f.std_errors),
        "covariate_means": a.covariates.iter().cloned().zip(f.covariate_means.iter().map(|v| json_num(*v))).collect::<Map<String, Value>>(),
    });
    print_json(&out)?;
    Ok(ExitCode::SUCCESS)
}
