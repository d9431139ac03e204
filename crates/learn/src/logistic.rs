//! Weighted logistic regression, Eq. (9), by Newton's method (iteratively reweighted
//! least squares).
//!
//! Maximises the weighted log-likelihood sum w_i [y_i ln p_i + (1 - y_i) ln(1 - p_i)]
//! with p = 1 / (1 + exp(-x' beta)). Each Newton step solves I(beta) step = U(beta) with
//! the information I = X' diag(w p (1 - p)) X and the score U = X' w (y - p) (the
//! weighted least-squares problem of IRLS in its normal equations; McCullagh and Nelder
//! 1989, section 4.4), by the Cholesky factor of I scaled to a unit diagonal, with step
//! halving whenever the likelihood would fall. The sums over rows run in fixed blocks,
//! in parallel on large tables ([`crate::rows`]): no n x p matrix is formed, and a
//! 10^6-row fit is a few passes over its columns per step (issue 32; until then each
//! step was a Householder QR of the weighted n x p design). The fixed point is the zero
//! of the score, which is summed exactly as before, so the estimate is the same MLE;
//! the two agree to 1e-10 on the study's fits (`tests/logistic.rs`).
//!
//! Converged when the change of the log-likelihood is below 1e-12 (relative) and the
//! largest coefficient change below 1e-10 (relative). Standard errors are the square
//! roots of the diagonal of I^-1 at the estimate and p-values are Wald's, 2 Phi(-|z|),
//! as statsmodels' GLM with `freq_weights` reports them.

use crate::data::Dataset;
use crate::error::{LearnError, Result};
use crate::linear::{check_rank, columns};
use crate::rows::{ScaledCholesky, information_and_score};
use nalgebra::DVector;
use statrs::distribution::{ContinuousCDF, Normal};

/// Observation weights of a logistic fit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Weights {
    /// All rows weigh 1.
    Unit,
    /// Rows with y = 1 (the minority class of the study) weigh the factor; others 1.
    Minority(f64),
}

impl Weights {
    fn of(&self, y: f64) -> f64 {
        match *self {
            Weights::Unit => 1.0,
            Weights::Minority(w) => {
                if y == 1.0 {
                    w
                } else {
                    1.0
                }
            }
        }
    }
}

/// A logistic fit. Coefficient vectors start with the intercept.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LogisticFit {
    /// Predictor names (without the intercept), in model order.
    pub predictors: Vec<String>,
    /// Coefficients [intercept, predictors...].
    pub coefficients: Vec<f64>,
    /// Standard errors from the inverse observed information.
    pub std_errors: Vec<f64>,
    /// Wald z statistics.
    pub z_values: Vec<f64>,
    /// Two-sided Wald p-values.
    pub p_values: Vec<f64>,
    /// Rows.
    pub n: usize,
    /// Weighted log-likelihood.
    pub log_likelihood: f64,
    /// Unweighted accuracy at the 0.5 boundary (predict 1 when p > 0.5).
    pub accuracy: f64,
    /// Unweighted recall of class 1 at the 0.5 boundary (0 when no row has y = 1).
    pub recall: f64,
    /// AIC = -2 llf + 2 p.
    pub aic: f64,
    /// BIC = -2 llf + p ln(n).
    pub bic: f64,
    /// IRLS iterations used.
    pub iterations: usize,
}

/// ln(1 + e^x) without overflow.
pub(crate) fn log1pexp(x: f64) -> f64 {
    if x > 35.0 {
        x
    } else if x < -35.0 {
        x.exp()
    } else {
        x.exp().ln_1p()
    }
}

/// Logistic function.
pub fn sigmoid(eta: f64) -> f64 {
    if eta >= 0.0 {
        1.0 / (1.0 + (-eta).exp())
    } else {
        let e = eta.exp();
        e / (1.0 + e)
    }
}

/// The fit at coefficients `b`: the linear predictor eta = b_0 + sum_j b_j x_j (terms
/// added in column order), the probabilities p = 1 / (1 + e^-eta), the weighted
/// log-likelihood, stable for p near 0 or 1 (sum w (y eta - ln(1 + e^eta)) with
/// ln(1 + e^eta) = max(eta, 0) + ln(1 + e^-|eta|): one exponential per row for both),
/// and the information and score of the Newton step from there, all in one pass over
/// the rows in blocks (in parallel on large tables, the block sums added in order).
struct Point {
    prob: Vec<f64>,
    llf: f64,
    info: nalgebra::DMatrix<f64>,
    score: DVector<f64>,
}

fn evaluate(cols: &[&[f64]], n: usize, b: &DVector<f64>, y: &[f64], w: &[f64]) -> Point {
    use crate::rows::{BLOCK, PARALLEL_ROWS, information_block, information_from, information_width};
    use rayon::prelude::*;
    let p = cols.len() + 1;
    let width = information_width(p) + 1;
    let mut prob = vec![0.0; n];
    let block = |(k, pc): (usize, &mut [f64])| -> Vec<f64> {
        let (a, m) = (k * BLOCK, pc.len());
        let mut eta = vec![b[0]; m];
        for (j, c) in cols.iter().enumerate() {
            let bj = b[j + 1];
            eta.iter_mut().zip(&c[a..a + m]).for_each(|(e, x)| *e += bj * x);
        }
        let (mut cw, mut dw) = (vec![0.0; m], vec![0.0; m]);
        let mut l = 0.0;
        for i in 0..m {
            let t = eta[i];
            let e = (-t.abs()).exp();
            let pi = if t >= 0.0 { 1.0 / (1.0 + e) } else { e / (1.0 + e) };
            pc[i] = pi;
            let (wi, yi) = (w[a + i], y[a + i]);
            l += wi * (yi * t - (t.max(0.0) + e.ln_1p()));
            cw[i] = wi * (pi * (1.0 - pi)).max(1e-300);
            dw[i] = wi * (yi - pi);
        }
        let mut out = vec![0.0; width];
        information_block(cols, a, &cw, &dw, &mut out[1..]);
        out[0] = l;
        out
    };
    let parts: Vec<Vec<f64>> = if n >= PARALLEL_ROWS {
        prob.par_chunks_mut(BLOCK).enumerate().map(block).collect()
    } else {
        prob.chunks_mut(BLOCK).enumerate().map(block).collect()
    };
    let mut total = vec![0.0; width];
    for q in &parts {
        total.iter_mut().zip(q).for_each(|(t, v)| *t += v);
    }
    let (info, score) = information_from(p, &total[1..]);
    Point { prob, llf: total[0], info, score }
}

impl LogisticFit {
    /// Probability of class 1 for predictor values in model order.
    pub fn predict(&self, x: &[f64]) -> f64 {
        sigmoid(self.coefficients[0] + self.coefficients[1..].iter().zip(x).map(|(b, v)| b * v).sum::<f64>())
    }
}

/// (accuracy, recall) at the 0.5 boundary, unweighted.
pub fn accuracy_recall(y: &[f64], p: &[f64]) -> (f64, f64) {
    let (mut correct, mut tp, mut pos) = (0usize, 0usize, 0usize);
    for (&yi, &pi) in y.iter().zip(p) {
        let pred = if pi > 0.5 { 1.0 } else { 0.0 };
        if pred == yi {
            correct += 1;
        }
        if yi == 1.0 {
            pos += 1;
            if pred == 1.0 {
                tp += 1;
            }
        }
    }
    let acc = if y.is_empty() { 0.0 } else { correct as f64 / y.len() as f64 };
    (acc, if pos > 0 { tp as f64 / pos as f64 } else { 0.0 })
}

/// Newton steps after which a fit that has not converged is tested for separation.
/// The converging fits of the study take 1-20 steps (2 600 fits of the 20 000-case
/// `learn_million` bench: 96 % within 13); a separated one never converges.
const SEPARATION_CHECK_AFTER: usize = 30;

/// Fits the weighted logistic regression of the 0/1 `response` on `predictors`.
pub fn fit_logistic(data: &Dataset, response: &str, predictors: &[String], weights: Weights) -> Result<LogisticFit> {
    fit_logistic_from(data, response, predictors, weights, None)
}

/// [`fit_logistic`] with Newton's method started at `start` ([intercept, predictors...],
/// used when it has that length and is finite) instead of the intercept of the weighted
/// mean: the warm start of a stepwise candidate from the model it extends (its
/// coefficients and 0 for the new term), which takes about half the steps. The
/// estimate is the same MLE to the convergence tolerance.
pub fn fit_logistic_from(
    data: &Dataset,
    response: &str,
    predictors: &[String],
    weights: Weights,
    start: Option<&[f64]>,
) -> Result<LogisticFit> {
    if let Weights::Minority(w) = weights
        && !(w.is_finite() && w > 0.0)
    {
        return Err(LearnError::Invalid { what: "minority weight", reason: format!("{w} must be positive") });
    }
    let y = data.column(response)?;
    if let Some((row, &value)) = y.iter().enumerate().find(|(_, v)| **v != 0.0 && **v != 1.0) {
        return Err(LearnError::NotBinary { row, value });
    }
    let cols = columns(data, predictors)?;
    let (n, p) = (data.rows(), cols.len() + 1);
    // Rank check once on the unweighted design (its Gram matrix: no n x p matrix).
    check_rank(data, &cols, n, predictors)?;
    let w: Vec<f64> = y.iter().map(|&v| weights.of(v)).collect();
    let mut beta = DVector::<f64>::zeros(p);
    // Start from the intercept of the weighted mean.
    let (sw, swy) = w.iter().zip(y).fold((0.0, 0.0), |(a, b), (wi, yi)| (a + wi, b + wi * yi));
    let ybar = (swy / sw).clamp(1e-6, 1.0 - 1e-6);
    beta[0] = (ybar / (1.0 - ybar)).ln();
    if let Some(b) = start.filter(|b| b.len() == p && b.iter().all(|v| v.is_finite())) {
        beta.copy_from_slice(b);
    }
    let mut at = evaluate(&cols, n, &beta, y, &w);
    let names = predictors.to_vec();
    // Separation is decided by the linear program of `separation` (Konis 2007), which
    // names the separating predictors. It runs when IRLS has not converged: a converged
    // Newton iteration (coefficient change below 1e-10) is a finite stationary point of
    // the strictly concave log-likelihood, i.e. the MLE, which separated data do not have
    // (their Newton steps stay of order one as the coefficients diverge).
    let separation_error = |s: crate::separation::Separation| {
        let mut named: Vec<String> =
            s.columns.iter().map(|&j| if j == 0 { "intercept".to_string() } else { names[j - 1].clone() }).collect();
        if named.is_empty() {
            named = names.clone();
        }
        LearnError::Separation { kind: s.kind, rows: s.rows_on_boundary, predictors: named }
    };
    let max_iter = 200;
    let mut iterations = 0;
    let mut converged = false;
    for it in 0..max_iter {
        iterations = it + 1;
        // Not converged after `SEPARATION_CHECK_AFTER` Newton steps: the LP decides now
        // instead of after all 200 (the answer is the same: separated data never
        // converge, and a fit that is not separated goes on). On a large table of
        // separated candidates this is most of the time of a stepwise search.
        if it == SEPARATION_CHECK_AFTER
            && let Some(s) = crate::separation::detect_separation_columns(&cols, y)
        {
            return Err(separation_error(s));
        }
        // The Newton step from the information and score at the current estimate.
        let Some(chol) = ScaledCholesky::new(&at.info) else { break };
        let mut step = chol.solve(&at.score);
        let mut accepted = false;
        for _ in 0..40 {
            let cand = &beta + &step;
            let next = evaluate(&cols, n, &cand, y, &w);
            let (l, llf) = (next.llf, at.llf);
            if l >= llf - 1e-12 * llf.abs().max(1.0) {
                let dl = (l - llf).abs();
                let db = step.iter().zip(cand.iter()).map(|(s, b)| s.abs() / (1.0 + b.abs())).fold(0.0, f64::max);
                beta = cand;
                at = next;
                accepted = true;
                if dl <= 1e-12 * (l.abs() + 1.0) && db <= 1e-10 {
                    converged = true;
                }
                break;
            }
            step *= 0.5;
        }
        if converged || !accepted {
            break;
        }
    }
    if !converged {
        // The LP has already run if IRLS went past `SEPARATION_CHECK_AFTER` steps.
        if iterations <= SEPARATION_CHECK_AFTER
            && let Some(s) = crate::separation::detect_separation_columns(&cols, y)
        {
            return Err(separation_error(s));
        }
        return Err(LearnError::NoConvergence(iterations));
    }
    // Covariance from the information at the estimate (p (1 - p) not floored here).
    let (prob, llf) = (at.prob, at.llf);
    let (info, _) = information_and_score(&cols, n, |i| (w[i] * prob[i] * (1.0 - prob[i]), 0.0));
    let cov_diag = ScaledCholesky::new(&info)
        .ok_or(LearnError::Separation { kind: "quasi-complete", rows: 0, predictors: predictors.to_vec() })?
        .inverse_diagonal();
    let se: Vec<f64> = cov_diag.iter().map(|v| v.sqrt()).collect();
    let coefficients: Vec<f64> = beta.iter().cloned().collect();
    let z: Vec<f64> = coefficients.iter().zip(&se).map(|(b, s)| b / s).collect();
    let normal = Normal::standard();
    let pv = z.iter().map(|z| (2.0 * normal.cdf(-z.abs())).min(1.0)).collect();
    let (accuracy, recall) = accuracy_recall(y, &prob);
    Ok(LogisticFit {
        predictors: names,
        coefficients,
        std_errors: se,
        z_values: z,
        p_values: pv,
        n,
        log_likelihood: llf,
        accuracy,
        recall,
        aic: -2.0 * llf + 2.0 * p as f64,
        bic: -2.0 * llf + p as f64 * (n as f64).ln(),
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn two_group_closed_form() {
        // One binary predictor: the MLE reproduces the group log-odds exactly.
        // x = 0: 3 of 10 positive -> b0 = ln(3/7); x = 1: 6 of 8 -> b0 + b1 = ln(6/2).
        let mut x = vec![0.0; 10];
        x.extend(vec![1.0; 8]);
        let mut y = vec![1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        y.extend(vec![1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0]);
        let d = Dataset::new(vec!["x".into(), "y".into()], vec![x, y]).unwrap();
        let f = fit_logistic(&d, "y", &["x".into()], Weights::Unit).unwrap();
        assert_relative_eq!(f.coefficients[0], (3.0f64 / 7.0).ln(), epsilon = 1e-10);
        assert_relative_eq!(f.coefficients[1], 3f64.ln() - (3.0f64 / 7.0).ln(), epsilon = 1e-10);
        // SE of the group log-odds: sqrt(1/3 + 1/7) for the intercept.
        assert_relative_eq!(f.std_errors[0], (1.0 / 3.0 + 1.0 / 7.0f64).sqrt(), epsilon = 1e-8);
        // Weight 2 on positives doubles the positive counts: ln(6/7).
        let f = fit_logistic(&d, "y", &["x".into()], Weights::Minority(2.0)).unwrap();
        assert_relative_eq!(f.coefficients[0], (6.0f64 / 7.0).ln(), epsilon = 1e-10);
    }

    #[test]
    fn separation_is_an_error() {
        let x: Vec<f64> = (0..20).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| if *v >= 10.0 { 1.0 } else { 0.0 }).collect();
        let d = Dataset::new(vec!["x".into(), "y".into()], vec![x.clone(), y]).unwrap();
        let e = fit_logistic(&d, "y", &["x".into()], Weights::Unit).unwrap_err();
        assert!(
            matches!(&e, LearnError::Separation { kind: "complete", predictors, .. } if predictors.contains(&"x".to_string())),
            "{e}"
        );
        // Quasi-complete: overlap at one point only.
        let mut y2: Vec<f64> = x.iter().map(|v| if *v > 10.0 { 1.0 } else { 0.0 }).collect();
        let mut x2 = x.clone();
        x2.push(10.0);
        y2.push(1.0);
        let d = Dataset::new(vec!["x".into(), "y".into()], vec![x2, y2]).unwrap();
        let e = fit_logistic(&d, "y", &["x".into()], Weights::Unit).unwrap_err();
        assert!(matches!(e, LearnError::Separation { .. }), "{e}");
        let d = Dataset::new(vec!["x".into(), "y".into()], vec![x, vec![2.0; 20]]).unwrap();
        assert!(matches!(
            fit_logistic(&d, "y", &["x".into()], Weights::Unit),
            Err(LearnError::NotBinary { row: 0, .. })
        ));
    }
}
