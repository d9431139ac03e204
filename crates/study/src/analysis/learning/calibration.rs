//! How well the class models' probabilities match the observed shares: out-of-fold
//! predictions on folds grouped by bridge, their reliability diagram and Brier score
//! (issue 39).

use crate::Result;
use crate::config::StudyConfig;
use rockfrag_learn::{Dataset, Weights};

/// How well a class model's probabilities match the observed shares: out-of-fold
/// predictions of the paper form (the study's folds, grouped by bridge) against the cases' classes.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Calibration {
    /// Model key (`p_uplift`, `p_overturn_given_uplift`).
    pub key: String,
    /// `unweighted MLE`, `paper weighting` or `paper weighting, prior-corrected`.
    pub fit: String,
    /// Cases.
    pub n: usize,
    /// Brier score of the out-of-fold predictions.
    pub brier: f64,
    /// Mean out-of-fold prediction less the observed share (all cases).
    pub mean_bias: f64,
    /// The reliability diagram (10 equal bins).
    pub bins: Vec<rockfrag_learn::ReliabilityBin>,
    /// The largest |observed - predicted| over bins of at least 30 cases (None: none).
    pub worst_gap_30: Option<f64>,
}

/// The dataset column holding each row's bridge (the groups of [`bridge_folds`]).
pub(super) const BRIDGE_COLUMN: &str = "bridge_id";

/// The study's `folds` folds of `d` grouped by bridge: a fold's test cases are bridges
/// the training cases never saw, as a surrogate is used (on a bridge it was not fitted
/// to); fewer bridges than folds: one fold per bridge; a single bridge: by case.
pub(super) fn bridge_folds(cfg: &StudyConfig, d: &Dataset) -> Result<Vec<Vec<usize>>> {
    let groups: Vec<usize> = d.column(BRIDGE_COLUMN)?.iter().map(|&b| b as usize).collect();
    let mut distinct = groups.clone();
    distinct.sort_unstable();
    distinct.dedup();
    Ok(if distinct.len() >= 2 {
        rockfrag_learn::group_kfold(&groups, cfg.folds.min(distinct.len()), cfg.cv_seed)?
    } else {
        rockfrag_learn::kfold(d.rows(), cfg.folds.min(d.rows()), cfg.cv_seed)?
    })
}

/// Out-of-fold probabilities of a logistic model of `preds` on `d` with `w` (prior-
/// corrected when `correct`), on the study's folds grouped by bridge ([`bridge_folds`]);
/// Firth's fit on a separated fold.
fn oof_probabilities(cfg: &StudyConfig, d: &Dataset, preds: &[String], w: Weights, correct: bool) -> Result<Vec<f64>> {
    let folds = bridge_folds(cfg, d)?;
    let eta = rockfrag_learn::oof_linear_predictors(d, "y", preds, w, &folds)?;
    // The prior correction moves the intercept by -ln w (0 without a weight).
    let shift = if correct { rockfrag_learn::prior_corrected(&[0.0], w)?[0] } else { 0.0 };
    Ok(eta.iter().map(|e| rockfrag_learn::sigmoid(e + shift)).collect())
}

/// The calibration of one fit (its out-of-fold predictions against `d`'s response).
pub(super) fn calibration(
    cfg: &StudyConfig,
    key: &str,
    fit: &str,
    d: &Dataset,
    preds: &[String],
    w: Weights,
    correct: bool,
) -> Result<Calibration> {
    let p = oof_probabilities(cfg, d, preds, w, correct)?;
    let y = d.column("y")?;
    let bins = rockfrag_learn::reliability(&p, y, 10)?;
    let worst_gap_30 = bins.iter().filter(|b| b.n >= 30).map(|b| b.gap().abs()).reduce(f64::max);
    Ok(Calibration {
        key: key.to_string(),
        fit: fit.to_string(),
        n: p.len(),
        brier: rockfrag_learn::brier(&p, y)?,
        mean_bias: (p.iter().sum::<f64>() - y.iter().sum::<f64>()) / p.len() as f64,
        bins,
        worst_gap_30,
    })
}
