//! The learn crate's one error type: data that cannot be fitted (rank, separation,
//! too few rows, non-finite values), named by predictor or row.

/// Errors of the learn crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LearnError {
    /// A data file that cannot be read, or a cell that is not a finite number.
    #[error("{0}")]
    File(String),
    /// A named column is missing.
    #[error("no column named {0:?}")]
    UnknownColumn(String),
    /// Columns of different lengths.
    #[error("column {name:?} has {len} rows, expected {expected}")]
    Length {
        /// Column.
        name: String,
        /// Its length.
        len: usize,
        /// The expected length.
        expected: usize,
    },
    /// A NaN or infinity in the data.
    #[error("row {row}, column {column:?}: value {value} is not finite")]
    NonFinite {
        /// 0-based row.
        row: usize,
        /// Column name.
        column: String,
        /// The value.
        value: f64,
    },
    /// Fewer rows than parameters.
    #[error("{rows} rows cannot fit {params} parameters")]
    TooFewRows {
        /// Rows.
        rows: usize,
        /// Parameters (with the intercept).
        params: usize,
    },
    /// The design matrix is rank deficient.
    #[error(
        "rank-deficient design: {predictor:?} is a linear combination of the intercept and earlier predictors (constant or duplicate column)"
    )]
    RankDeficient {
        /// The offending predictor (`intercept` for an all-zero design).
        predictor: String,
    },
    /// A logistic response that is not 0/1.
    #[error("row {row}: logistic response {value} is not 0 or 1")]
    NotBinary {
        /// 0-based row.
        row: usize,
        /// The value.
        value: f64,
    },
    /// Complete or quasi-complete separation: the MLE does not exist.
    #[error(
        "{kind} separation (linear-programming test, Konis 2007): a direction of {predictors:?} separates the classes ({rows} rows on its boundary), so the maximum-likelihood estimate does not exist (coefficients diverge); use Firth's penalised fit (--firth), or drop or combine the separating predictor(s)"
    )]
    Separation {
        /// `complete` or `quasi-complete`.
        kind: &'static str,
        /// Rows on the separating hyperplane (0 for complete separation).
        rows: usize,
        /// The separating terms (`intercept` for the constant).
        predictors: Vec<String>,
    },
    /// IRLS did not converge.
    #[error("logistic regression did not converge in {0} iterations")]
    NoConvergence(usize),
    /// A parameter out of range.
    #[error("invalid {what}: {reason}")]
    Invalid {
        /// Which parameter.
        what: &'static str,
        /// Why.
        reason: String,
    },
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, LearnError>;
