//! Forward-backward stepwise selection (section 4.1; James et al. 2013, section 6.1).

use crate::data::Dataset;
use crate::error::{LearnError, Result};
use crate::linear::{OlsFit, fit_ols};
use crate::logistic::{LogisticFit, Weights, fit_logistic, fit_logistic_from};

/// Model family.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Family {
    /// Gaussian (OLS), t-test p-values.
    Gaussian,
    /// Binomial (logistic) with the given weights, Wald p-values.
    Binomial(Weights),
}

/// Selection criterion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Criterion {
    /// Enter the candidate with the smallest p-value below `enter`; then remove the term
    /// with the largest p-value above `remove`.
    PValue {
        /// Entry threshold (default 0.05).
        enter: f64,
        /// Removal threshold (default 0.10).
        remove: f64,
    },
    /// Add or drop the term that lowers AIC most, while it does.
    Aic,
    /// Add or drop the term that lowers BIC most, while it does.
    Bic,
}

impl Default for Criterion {
    fn default() -> Self {
        Criterion::PValue { enter: 0.05, remove: 0.10 }
    }
}

/// A fitted model of either family.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Fit {
    /// OLS.
    Ols(OlsFit),
    /// Logistic.
    Logistic(LogisticFit),
}

impl Fit {
    /// p-values [intercept, predictors...].
    pub fn p_values(&self) -> &[f64] {
        match self {
            Fit::Ols(f) => &f.p_values,
            Fit::Logistic(f) => &f.p_values,
        }
    }

    /// AIC.
    pub fn aic(&self) -> f64 {
        match self {
            Fit::Ols(f) => f.aic,
            Fit::Logistic(f) => f.aic,
        }
    }

    /// BIC.
    pub fn bic(&self) -> f64 {
        match self {
            Fit::Ols(f) => f.bic,
            Fit::Logistic(f) => f.bic,
        }
    }

    /// Predictors in model order.
    pub fn predictors(&self) -> &[String] {
        match self {
            Fit::Ols(f) => &f.predictors,
            Fit::Logistic(f) => &f.predictors,
        }
    }
}

/// Fits `predictors` in `family`.
pub fn fit(data: &Dataset, response: &str, predictors: &[String], family: Family) -> Result<Fit> {
    match family {
        Family::Gaussian => fit_ols(data, response, predictors).map(Fit::Ols),
        Family::Binomial(w) => fit_logistic(data, response, predictors, w).map(Fit::Logistic),
    }
}

/// [`fit`] of a model near `from` (a fitted model of the same data): a logistic fit
/// starts from `from`'s coefficients, 0 for a predictor `from` does not have
/// ([`fit_logistic_from`]); OLS is direct.
fn fit_near(data: &Dataset, response: &str, predictors: &[String], family: Family, from: &Fit) -> Result<Fit> {
    match (family, from) {
        (Family::Binomial(w), Fit::Logistic(f)) => {
            let coef = |name: &String| {
                f.predictors.iter().position(|q| q == name).map(|k| f.coefficients[k + 1]).unwrap_or(0.0)
            };
            let start: Vec<f64> = std::iter::once(f.coefficients[0]).chain(predictors.iter().map(coef)).collect();
            fit_logistic_from(data, response, predictors, w, Some(&start)).map(Fit::Logistic)
        }
        _ => fit(data, response, predictors, family),
    }
}

/// One step of the selection.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Step {
    /// A term entered with this p-value (or criterion value).
    Enter(String, f64),
    /// A term left with this p-value (or criterion value).
    Remove(String, f64),
}

/// Result of a stepwise selection.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stepwise {
    /// The selected predictors, in order of entry.
    pub selected: Vec<String>,
    /// Every step taken.
    pub steps: Vec<Step>,
    /// The final model.
    pub fit: Fit,
}

/// Forward-backward stepwise selection from the intercept-only model over `candidates`.
/// Each round tries to add one term, then to remove one; it stops when a round changes
/// nothing or returns to a model already visited (the guard against cycling). A
/// candidate whose fit fails (rank deficiency, separation) is skipped for that round.
pub fn stepwise(
    data: &Dataset,
    response: &str,
    candidates: &[String],
    family: Family,
    criterion: Criterion,
) -> Result<Stepwise> {
    if let Criterion::PValue { enter, remove } = criterion
        && !(enter > 0.0 && enter < 1.0 && remove >= enter && remove <= 1.0)
    {
        return Err(LearnError::Invalid {
            what: "stepwise thresholds",
            reason: format!("need 0 < enter ({enter}) <= remove ({remove}) <= 1"),
        });
    }
    let score = |f: &Fit| match criterion {
        Criterion::Aic => f.aic(),
        Criterion::Bic => f.bic(),
        Criterion::PValue { .. } => 0.0,
    };
    let mut model: Vec<String> = Vec::new();
    let mut steps = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    let mut current = fit(data, response, &model, family)?;
    for _round in 0..(4 * candidates.len() + 4) {
        let mut changed = false;
        // Forward.
        let mut best: Option<(String, f64, Fit)> = None;
        for c in candidates {
            if model.contains(c) {
                continue;
            }
            let mut trial = model.clone();
            trial.push(c.clone());
            let Ok(f) = fit_near(data, response, &trial, family, &current) else { continue };
            let key = match criterion {
                Criterion::PValue { .. } => *f.p_values().last().unwrap_or(&1.0),
                _ => score(&f),
            };
            if best.as_ref().is_none_or(|b| key < b.1) {
                best = Some((c.clone(), key, f));
            }
        }
        if let Some((c, key, f)) = best {
            let accept = match criterion {
                Criterion::PValue { enter, .. } => key < enter,
                _ => key < score(&current),
            };
            if accept {
                model.push(c.clone());
                steps.push(Step::Enter(c, key));
                current = f;
                changed = true;
            }
        }
        // Backward.
        if !model.is_empty() {
            match criterion {
                Criterion::PValue { remove, .. } => {
                    let pv = &current.p_values()[1..];
                    let (worst, &pw) =
                        pv.iter().enumerate().fold((0, &pv[0]), |a, (i, p)| if *p > *a.1 { (i, p) } else { a });
                    if pw > remove {
                        let gone = model.remove(worst);
                        steps.push(Step::Remove(gone, pw));
                        current = fit_near(data, response, &model, family, &current)?;
                        changed = true;
                    }
                }
                _ => {
                    let mut best: Option<(usize, f64, Fit)> = None;
                    for i in 0..model.len() {
                        let mut trial = model.clone();
                        trial.remove(i);
                        let Ok(f) = fit_near(data, response, &trial, family, &current) else { continue };
                        let s = score(&f);
                        if best.as_ref().is_none_or(|b| s < b.1) {
                            best = Some((i, s, f));
                        }
                    }
                    if let Some((i, s, f)) = best
                        && s < score(&current)
                    {
                        let gone = model.remove(i);
                        steps.push(Step::Remove(gone, s));
                        current = f;
                        changed = true;
                    }
                }
            }
        }
        let mut key = model.clone();
        key.sort();
        if !changed || !seen.insert(key) {
            break;
        }
    }
    Ok(Stepwise { selected: model, steps, fit: current })
}
