//! k-fold cross-validation with a seeded shuffle, and the minority-weight sensitivity of
//! Fig. 11.

use crate::data::Dataset;
use crate::error::{LearnError, Result};
use crate::linear::fit_ols;
use crate::logistic::{Weights, accuracy_recall, fit_logistic};
use rand::{RngExt, SeedableRng};

/// Test-row indices of each of `k` folds: the rows are shuffled with a generator seeded
/// by `seed` (Fisher-Yates on `StdRng`), and position i of the shuffle goes to fold
/// i mod k. The same (n, k, seed) gives the same folds everywhere.
pub fn kfold(n: usize, k: usize, seed: u64) -> Result<Vec<Vec<usize>>> {
    if k < 2 || k > n {
        return Err(LearnError::Invalid { what: "folds", reason: format!("need 2 <= k <= n, got k = {k}, n = {n}") });
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut idx: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = rng.random_range(0..=i);
        idx.swap(i, j);
    }
    let mut folds = vec![Vec::new(); k];
    for (pos, &i) in idx.iter().enumerate() {
        folds[pos % k].push(i);
    }
    folds.iter_mut().for_each(|f| f.sort_unstable());
    Ok(folds)
}

/// Test-row indices of `k` folds grouped by `groups[i]` (e.g. a case's bridge): every
/// row of a group falls in one fold, so that a fold's test rows are groups the
/// training rows never saw (grouped k-fold, as scikit-learn's `GroupKFold` means it;
/// here the distinct groups are shuffled by [`kfold`] with `seed` and dealt to the
/// folds in turn). Rows of each fold in increasing order.
pub fn group_kfold(groups: &[usize], k: usize, seed: u64) -> Result<Vec<Vec<usize>>> {
    let mut distinct: Vec<usize> = groups.to_vec();
    distinct.sort_unstable();
    distinct.dedup();
    if k < 2 || k > distinct.len() {
        return Err(LearnError::Invalid {
            what: "folds",
            reason: format!("need 2 <= k <= groups, got k = {k}, {} groups", distinct.len()),
        });
    }
    let group_folds = kfold(distinct.len(), k, seed)?;
    let mut fold_of = vec![0usize; distinct.len()];
    for (f, members) in group_folds.iter().enumerate() {
        for &g in members {
            fold_of[g] = f;
        }
    }
    let mut folds = vec![Vec::new(); k];
    for (i, g) in groups.iter().enumerate() {
        let pos = distinct.binary_search(g).expect("every group is in the distinct list");
        folds[fold_of[pos]].push(i);
    }
    Ok(folds)
}

fn train_of(n: usize, test: &[usize]) -> Vec<usize> {
    let mut mark = vec![true; n];
    test.iter().for_each(|&i| mark[i] = false);
    (0..n).filter(|&i| mark[i]).collect()
}

/// Cross-validated regression performance.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RegressionCv {
    /// Folds.
    pub folds: usize,
    /// R^2 of the pooled out-of-fold predictions, 1 - sum (y - yhat)^2 / sum (y - ybar)^2.
    pub r2: f64,
    /// Root-mean-square out-of-fold error.
    pub rmse: f64,
    /// Mean of the training residual variances over the folds.
    pub residual_variance_mean: f64,
    /// Out-of-fold predictions, by row.
    pub predictions: Vec<f64>,
}

/// Cross-validated classifier performance.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ClassifierCv {
    /// Folds.
    pub folds: usize,
    /// Mean test accuracy over the folds.
    pub accuracy: f64,
    /// Mean test recall over the folds that hold a positive row.
    pub recall: f64,
    /// Test accuracy of each fold.
    pub accuracy_folds: Vec<f64>,
    /// Test recall of each fold (0 where the fold has no positive row).
    pub recall_folds: Vec<f64>,
    /// Folds whose training fit failed (separation in a fold).
    pub failed_folds: usize,
}

/// k-fold CV of an OLS model.
pub fn cv_ols(data: &Dataset, response: &str, predictors: &[String], k: usize, seed: u64) -> Result<RegressionCv> {
    let n = data.rows();
    let folds = kfold(n, k, seed)?;
    let y = data.column(response)?;
    let mut pred = vec![0.0; n];
    let mut s2 = 0.0;
    for test in &folds {
        let train = data.subset(&train_of(n, test));
        let f = fit_ols(&train, response, predictors)?;
        s2 += f.residual_variance;
        let cols: Vec<&[f64]> = predictors.iter().map(|p| data.column(p)).collect::<Result<_>>()?;
        for &i in test {
            let x: Vec<f64> = cols.iter().map(|c| c[i]).collect();
            pred[i] = f.predict(&x);
        }
    }
    let ybar = y.iter().sum::<f64>() / n as f64;
    let sse: f64 = y.iter().zip(&pred).map(|(a, b)| (a - b).powi(2)).sum();
    let sst: f64 = y.iter().map(|a| (a - ybar).powi(2)).sum();
    Ok(RegressionCv {
        folds: k,
        r2: if sst > 0.0 { 1.0 - sse / sst } else { 0.0 },
        rmse: (sse / n as f64).sqrt(),
        residual_variance_mean: s2 / k as f64,
        predictions: pred,
    })
}

/// k-fold CV of a weighted logistic model (accuracy and recall unweighted, at 0.5).
pub fn cv_logistic(
    data: &Dataset,
    response: &str,
    predictors: &[String],
    weights: Weights,
    k: usize,
    seed: u64,
) -> Result<ClassifierCv> {
    let n = data.rows();
    let folds = kfold(n, k, seed)?;
    let y = data.column(response)?;
    let cols: Vec<&[f64]> = predictors.iter().map(|p| data.column(p)).collect::<Result<_>>()?;
    let (mut accs, mut recs) = (Vec::new(), Vec::new());
    let (mut rec_sum, mut rec_n, mut failed) = (0.0, 0usize, 0usize);
    for test in &folds {
        let train = data.subset(&train_of(n, test));
        let f = match fit_logistic(&train, response, predictors, weights) {
            Ok(f) => f,
            Err(LearnError::Separation { .. }) | Err(LearnError::NoConvergence(_)) => {
                failed += 1;
                continue;
            }
            Err(e) => return Err(e),
        };
        let yt: Vec<f64> = test.iter().map(|&i| y[i]).collect();
        let pt: Vec<f64> = test.iter().map(|&i| f.predict(&cols.iter().map(|c| c[i]).collect::<Vec<_>>())).collect();
        let (a, r) = accuracy_recall(&yt, &pt);
        accs.push(a);
        recs.push(r);
        if yt.contains(&1.0) {
            rec_sum += r;
            rec_n += 1;
        }
    }
    if accs.is_empty() {
        return Err(LearnError::Invalid { what: "cross-validation", reason: "every fold's fit failed".into() });
    }
    Ok(ClassifierCv {
        folds: k,
        accuracy: accs.iter().sum::<f64>() / accs.len() as f64,
        recall: if rec_n > 0 { rec_sum / rec_n as f64 } else { 0.0 },
        accuracy_folds: accs,
        recall_folds: recs,
        failed_folds: failed,
    })
}

/// One point of the weight sensitivity (Fig. 11).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WeightPoint {
    /// Normalised factor: the weight divided by n0 / n1.
    pub factor: f64,
    /// Weight on each y = 1 row.
    pub weight: f64,
    /// CV accuracy.
    pub accuracy: f64,
    /// CV recall.
    pub recall: f64,
}

/// CV accuracy and recall for minority weights `factor x n0 / n1` (n0, n1 the counts of
/// y = 0 and y = 1), and the balance point where |accuracy - recall| is smallest (the
/// paper finds about 0.81 at 0.9 n0 / n1).
pub fn weight_sensitivity(
    data: &Dataset,
    response: &str,
    predictors: &[String],
    factors: &[f64],
    k: usize,
    seed: u64,
) -> Result<(Vec<WeightPoint>, WeightPoint)> {
    let y = data.column(response)?;
    let n1 = y.iter().filter(|v| **v == 1.0).count();
    let n0 = y.len() - n1;
    if n1 == 0 || n0 == 0 {
        return Err(LearnError::Invalid { what: "weight sensitivity", reason: "both classes must be present".into() });
    }
    let ratio = n0 as f64 / n1 as f64;
    let mut pts = Vec::new();
    for &f in factors {
        let w = f * ratio;
        let cv = cv_logistic(data, response, predictors, Weights::Minority(w), k, seed)?;
        pts.push(WeightPoint { factor: f, weight: w, accuracy: cv.accuracy, recall: cv.recall });
    }
    let best = *pts
        .iter()
        .min_by(|a, b| (a.accuracy - a.recall).abs().total_cmp(&(b.accuracy - b.recall).abs()))
        .ok_or(LearnError::Invalid { what: "weight factors", reason: "none given".into() })?;
    Ok((pts, best))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Grouped folds keep each group whole, cover every row once, and are the same for
    /// the same seed (hand-checked property of the construction).
    #[test]
    fn group_kfold_keeps_groups_whole() {
        let groups: Vec<usize> = (0..60).map(|i| (i / 3) * 7).collect();
        let folds = group_kfold(&groups, 5, 11).unwrap();
        let mut seen = vec![0; groups.len()];
        for f in &folds {
            assert!(!f.is_empty());
            for &i in f {
                seen[i] += 1;
                // Every row of i's group is in this fold.
                assert!(groups.iter().enumerate().filter(|(_, g)| **g == groups[i]).all(|(j, _)| f.contains(&j)));
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
        // 20 groups of 3 rows dealt to 5 folds: 4 groups, 12 rows each.
        assert!(folds.iter().all(|f| f.len() == 12));
        assert_eq!(folds, group_kfold(&groups, 5, 11).unwrap());
        assert!(group_kfold(&groups, 21, 11).is_err());
    }
}
