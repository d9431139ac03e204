//! A fitted model as the report shows it: its predictors, coefficients, standard
//! errors, p-values and fit and cross-validation figures.

/// One fitted model, as the report shows it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ModelReport {
    /// Key (`p_uplift`, ...).
    pub key: String,
    /// How it was chosen (`stepwise`, `paper form`).
    pub how: String,
    /// Rows used.
    pub n: usize,
    /// Rows dropped for non-finite predictors.
    pub dropped_rows: usize,
    /// Candidates excluded (non-finite in too many rows).
    pub excluded: Vec<String>,
    /// Predictors in order of entry.
    pub predictors: Vec<String>,
    /// [intercept, ...].
    pub coefficients: Vec<f64>,
    /// Standard errors.
    pub std_errors: Vec<f64>,
    /// p-values.
    pub p_values: Vec<f64>,
    /// R^2 (OLS) on the fitted data.
    pub r2: Option<f64>,
    /// Residual variance (OLS).
    pub residual_variance: Option<f64>,
    /// Accuracy and recall at 0.5 on the fitted data (logistic).
    #[serde(serialize_with = "accuracy_recall")]
    pub accuracy_recall: Option<(f64, f64)>,
    /// Cross-validated R^2 (OLS).
    pub cv_r2: Option<f64>,
    /// Cross-validated accuracy and recall (logistic).
    #[serde(serialize_with = "accuracy_recall")]
    pub cv_accuracy_recall: Option<(f64, f64)>,
    /// Minority weight (logistic P(O|U)).
    pub minority_weight: Option<f64>,
    /// Out-of-fold predictions and actual values (OLS), for the predicted-versus-actual plots.
    #[serde(skip)]
    pub oof: Vec<(f64, f64)>,
}

/// An (accuracy, recall) pair with its names, `{"accuracy", "recall"}` or null, for
/// the report's templates.
fn accuracy_recall<S: serde::Serializer>(x: &Option<(f64, f64)>, s: S) -> std::result::Result<S::Ok, S::Error> {
    #[derive(serde::Serialize)]
    struct AccuracyRecall {
        accuracy: f64,
        recall: f64,
    }
    serde::Serialize::serialize(&x.map(|(accuracy, recall)| AccuracyRecall { accuracy, recall }), s)
}
