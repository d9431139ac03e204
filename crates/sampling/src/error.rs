//! The sampling crate's one error type: a population configuration or section that
//! does not parse or is unphysical (file, field and value named).

/// Errors of the sampling crate.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SamplingError {
    /// The RON configuration does not parse: the file, line and key or value named
    /// (`rockfrag_config`: an unknown key with the nearest valid one).
    #[error("configuration {0}")]
    Config(String),
    /// A configured value is impossible.
    #[error("invalid {what}: {reason}")]
    Invalid {
        /// Which parameter.
        what: String,
        /// Why.
        reason: String,
    },
    /// The section analysis failed (no equilibrium).
    #[error("section analysis of bridge {bridge}: {reason}")]
    Section {
        /// Bridge index.
        bridge: usize,
        /// What failed.
        reason: String,
    },
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, SamplingError>;

pub(crate) fn invalid(what: impl Into<String>, reason: impl Into<String>) -> SamplingError {
    SamplingError::Invalid { what: what.into(), reason: reason.into() }
}
