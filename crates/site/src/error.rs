//! The site crate's one error type: every error names the value, the stripe or the file.

/// Everything that can go wrong preparing or running a site's assessment.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SiteError {
    /// A value out of its admissible range, or a stripe that cannot be filled.
    #[error("{0}")]
    Invalid(String),
    /// The ground-motion model or a simulation refused a value.
    #[error("{context}: {source}")]
    Motions {
        /// What was being computed.
        context: String,
        /// The motions crate's error.
        #[source]
        source: rockfrag_motions::MotionError,
    },
    /// A rupture or ruptures file.
    #[error(transparent)]
    Portfolio(#[from] rockfrag_portfolio::PortfolioError),
    /// The assessment of the stripes.
    #[error(transparent)]
    Assess(#[from] rockfrag_assess::AssessError),
    /// A hazard curve.
    #[error(transparent)]
    Fragility(#[from] rockfrag_fragility::FragilityError),
}

/// The crate's result.
pub type Result<T> = std::result::Result<T, SiteError>;

/// A motions error with what was being computed.
pub(crate) fn motions(context: impl Into<String>) -> impl FnOnce(rockfrag_motions::MotionError) -> SiteError {
    let context = context.into();
    move |source| SiteError::Motions { context, source }
}

/// `Err(SiteError::Invalid(format!(..)))`.
macro_rules! invalid {
    ($($t:tt)*) => { return Err($crate::error::SiteError::Invalid(format!($($t)*))) };
}
pub(crate) use invalid;
