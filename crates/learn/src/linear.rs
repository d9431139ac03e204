//! Ordinary least squares (the Gaussian GLM of Eqs. (8) and (12)-(15)) by the normal
//! equations with iterative refinement, and the Householder QR that judges rank near
//! collinearity.

use crate::data::Dataset;
use crate::error::{LearnError, Result};
use crate::rows::{ScaledCholesky, information_and_score, reduce_blocks};
use nalgebra::{DMatrix, DVector};
use statrs::distribution::{ContinuousCDF, StudentsT};

/// The predictor columns of a design, checked for at least as many rows as parameters.
pub(crate) fn columns<'a>(data: &'a Dataset, predictors: &[String]) -> Result<Vec<&'a [f64]>> {
    let cols: Vec<&[f64]> = predictors.iter().map(|p| data.column(p)).collect::<Result<_>>()?;
    if data.rows() < cols.len() + 1 {
        return Err(LearnError::TooFewRows { rows: data.rows(), params: cols.len() + 1 });
    }
    Ok(cols)
}

/// The linear predictor b_0 + sum_j b_j x_j from the columns, without a design matrix
/// (terms added in column order, as a matrix-vector product adds them).
pub(crate) fn linear_predictor(cols: &[&[f64]], n: usize, b: &DVector<f64>) -> DVector<f64> {
    let mut eta = DVector::from_element(n, b[0]);
    for (j, c) in cols.iter().enumerate() {
        let bj = b[j + 1];
        eta.iter_mut().zip(c.iter()).for_each(|(e, x)| *e += bj * x);
    }
    eta
}

/// Builds [1, x_1, ..., x_k] from named predictors.
pub(crate) fn design(data: &Dataset, predictors: &[String]) -> Result<DMatrix<f64>> {
    let cols = columns(data, predictors)?;
    Ok(DMatrix::from_fn(data.rows(), cols.len() + 1, |i, j| if j == 0 { 1.0 } else { cols[j - 1][i] }))
}

/// QR of `x` with a rank check: a column whose diagonal |R_jj| is below 1e-9 of its own
/// norm is (numerically) a combination of the columns before it. Returns R's inverse
/// (p x p, upper triangular) and Q' applied later by the caller through `qr`.
pub(crate) fn checked_qr(
    x: DMatrix<f64>,
    names: &[String],
) -> Result<(nalgebra::linalg::QR<f64, nalgebra::Dyn, nalgebra::Dyn>, DMatrix<f64>)> {
    let norms: Vec<f64> = x.column_iter().map(|c| c.norm()).collect();
    let qr = x.qr();
    let r = qr.r();
    let p = r.ncols();
    for j in 0..p {
        let d = r[(j, j)].abs();
        if d.is_nan() || d <= 1e-9 * norms[j].max(f64::MIN_POSITIVE) {
            let predictor = if j == 0 { "intercept".to_string() } else { names[j - 1].clone() };
            return Err(LearnError::RankDeficient { predictor });
        }
    }
    let rinv = r.try_inverse().ok_or_else(|| LearnError::RankDeficient { predictor: "intercept".into() })?;
    Ok((qr, rinv))
}

/// The columns' rank, as the QR of the unweighted design would judge it (a column whose
/// |R_jj| is below 1e-9 of its norm is a combination of the ones before it): decided from
/// the Gram matrix's scaled Cholesky pivots, (R_jj / ||x_j||)^2, when every one is above
/// 1e-6, and by the QR itself otherwise (rare: nearly collinear candidates).
pub(crate) fn check_rank(data: &Dataset, cols: &[&[f64]], n: usize, predictors: &[String]) -> Result<()> {
    let (g, _) = information_and_score(cols, n, |_| (1.0, 0.0));
    check_rank_of(data, &g, predictors)
}

/// [`check_rank`] from the Gram matrix X'X of the design, already summed.
pub(crate) fn check_rank_of(data: &Dataset, gram: &DMatrix<f64>, predictors: &[String]) -> Result<()> {
    if let Some(c) = ScaledCholesky::new(gram)
        && c.pivots().iter().all(|&d| d > 1e-6)
    {
        return Ok(());
    }
    checked_qr(design(data, predictors)?, predictors).map(|_| ())
}

/// Two-sided p-value of a t statistic with `df` degrees of freedom, from the lower tail
/// directly (2 F(-|t|)), so values like 1e-11 keep their digits.
pub(crate) fn t_pvalue(t: f64, df: f64) -> f64 {
    match StudentsT::new(0.0, 1.0, df) {
        Ok(d) => (2.0 * d.cdf(-t.abs())).min(1.0),
        Err(_) => 1.0,
    }
}

/// An OLS fit. Coefficient vectors start with the intercept.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OlsFit {
    /// Predictor names (without the intercept), in model order.
    pub predictors: Vec<String>,
    /// Coefficients [intercept, predictors...].
    pub coefficients: Vec<f64>,
    /// Standard errors sqrt(s^2 diag((X'X)^-1)).
    pub std_errors: Vec<f64>,
    /// t statistics.
    pub t_values: Vec<f64>,
    /// Two-sided p-values from Student's t with n - p degrees of freedom.
    pub p_values: Vec<f64>,
    /// Rows.
    pub n: usize,
    /// R^2.
    pub r2: f64,
    /// Adjusted R^2.
    pub adj_r2: f64,
    /// Residual variance s^2 = SSE / (n - p): the variance of the model error
    /// epsilon ~ N(0, s^2) of Eqs. (12)-(15).
    pub residual_variance: f64,
    /// Gaussian log-likelihood at the MLE of the variance (SSE / n), as statsmodels.
    pub log_likelihood: f64,
    /// AIC = -2 llf + 2 p.
    pub aic: f64,
    /// BIC = -2 llf + p ln n.
    pub bic: f64,
}

impl OlsFit {
    /// Prediction beta' x for predictor values in model order.
    pub fn predict(&self, x: &[f64]) -> f64 {
        self.coefficients[0] + self.coefficients[1..].iter().zip(x).map(|(b, v)| b * v).sum::<f64>()
    }
}

/// Fits y = b0 + sum b_j x_j + e by least squares: the normal equations X'X b = X'y by
/// the Cholesky factor of X'X scaled to a unit diagonal, then one step of iterative
/// refinement on the residual (b += (X'X)^-1 X'(y - X b)), which takes the error of the
/// normal equations (of order cond(X)^2 eps) to that of QR; the sums over rows in fixed
/// blocks ([`crate::rows`]: no n x p matrix, parallel on large tables, the same bits
/// on any number of threads). Until issue 32 this was a Householder QR of the n x p
/// design; the two agree to 1e-12 on the study's fits.
pub fn fit_ols(data: &Dataset, response: &str, predictors: &[String]) -> Result<OlsFit> {
    let y = DVector::from_column_slice(data.column(response)?);
    let cols = columns(data, predictors)?;
    let (n, p) = (data.rows(), cols.len() + 1);
    if n <= p {
        return Err(LearnError::TooFewRows { rows: n, params: p });
    }
    let ys = y.as_slice();
    let (gram, xty) = information_and_score(&cols, n, |i| (1.0, ys[i]));
    check_rank_of(data, &gram, predictors)?;
    let chol = ScaledCholesky::new(&gram).ok_or_else(|| LearnError::RankDeficient { predictor: "intercept".into() })?;
    let mut beta = chol.solve(&xty);
    // One refinement step: X' r at the first solution.
    let r0 = &y - linear_predictor(&cols, n, &beta);
    let xtr = crate::rows::cross(&cols, n, r0.as_slice());
    beta += chol.solve(&xtr);
    let resid = &y - linear_predictor(&cols, n, &beta);
    let sse = reduce_blocks(n, 1, |a, b, out| out[0] = resid.as_slice()[a..b].iter().map(|r| r * r).sum())[0];
    let ybar = y.mean();
    let sst = y.iter().map(|v| (v - ybar).powi(2)).sum::<f64>();
    let df = (n - p) as f64;
    let s2 = sse / df;
    let cov_diag: Vec<f64> = chol.inverse_diagonal().iter().map(|v| v * s2).collect();
    let se: Vec<f64> = cov_diag.iter().map(|v| v.sqrt()).collect();
    let coefficients: Vec<f64> = beta.iter().cloned().collect();
    let t: Vec<f64> = coefficients.iter().zip(&se).map(|(b, s)| if *s > 0.0 { b / s } else { 0.0 }).collect();
    let pv = t.iter().map(|&t| t_pvalue(t, df)).collect();
    let r2 = if sst > 0.0 { 1.0 - sse / sst } else { 0.0 };
    let nf = n as f64;
    let llf = -0.5 * nf * ((2.0 * std::f64::consts::PI * sse / nf).max(f64::MIN_POSITIVE).ln() + 1.0);
    Ok(OlsFit {
        predictors: predictors.to_vec(),
        coefficients,
        std_errors: se,
        t_values: t,
        p_values: pv,
        n,
        r2,
        adj_r2: 1.0 - (1.0 - r2) * (nf - 1.0) / df,
        residual_variance: s2,
        log_likelihood: llf,
        aic: -2.0 * llf + 2.0 * p as f64,
        bic: -2.0 * llf + p as f64 * nf.ln(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn perfect_line() {
        let x: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| 3.0 - 0.5 * v).collect();
        let d = Dataset::new(vec!["x".into(), "y".into()], vec![x, y]).unwrap();
        let f = fit_ols(&d, "y", &["x".into()]).unwrap();
        assert_relative_eq!(f.coefficients[0], 3.0, epsilon = 1e-12);
        assert_relative_eq!(f.coefficients[1], -0.5, epsilon = 1e-12);
        assert_relative_eq!(f.r2, 1.0, epsilon = 1e-12);
        assert!(f.p_values.iter().all(|p| p.is_finite()));
    }

    #[test]
    fn rank_deficiency_names_the_column() {
        let x: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let dup = x.iter().map(|v| 2.0 * v).collect();
        let y: Vec<f64> = x.iter().map(|v| v * v).collect();
        let d = Dataset::new(vec!["x".into(), "x2".into(), "c".into(), "y".into()], vec![x, dup, vec![5.0; 10], y])
            .unwrap();
        let e = fit_ols(&d, "y", &["x".into(), "x2".into()]).unwrap_err();
        assert_eq!(e, LearnError::RankDeficient { predictor: "x2".into() });
        let e = fit_ols(&d, "y", &["c".into()]).unwrap_err();
        assert_eq!(e, LearnError::RankDeficient { predictor: "c".into() });
    }
}
