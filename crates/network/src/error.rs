//! The network crate's one error type: every error names the file and row, the bridge
//! or the value.

/// Everything that can go wrong in `portfolio fragility`, `optimise` and `assess`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum NetworkError {
    /// A value out of its admissible range (named).
    #[error("{0}")]
    Invalid(String),
    /// A file's content is malformed: the file, its 1-based line and what is wrong.
    #[error("{file}:{line}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// What is wrong (the column and value).
        message: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// The inventory, a rupture, a fragility file or the fields.
    #[error(transparent)]
    Portfolio(#[from] rockfrag_portfolio::PortfolioError),
    /// A bridge's samples.
    #[error(transparent)]
    Sampling(#[from] rockfrag_sampling::SamplingError),
    /// The surrogates or a hazard curve.
    #[error(transparent)]
    Fragility(#[from] rockfrag_fragility::FragilityError),
    /// A bridge file or a calibrated column.
    #[error(transparent)]
    Assess(#[from] rockfrag_assess::AssessError),
    /// A site's hazard.
    #[error(transparent)]
    Site(#[from] rockfrag_site::SiteError),
    /// The output directory holds another run's results (`--overwrite`).
    #[error(transparent)]
    OutDir(#[from] rockfrag_outdir::OutDirError),
}

/// The crate's result.
pub type Result<T> = std::result::Result<T, NetworkError>;

/// `NetworkError::Invalid(format!(..))`.
macro_rules! invalid {
    ($($t:tt)*) => { $crate::error::NetworkError::Invalid(format!($($t)*)) };
}
pub(crate) use invalid;

/// A [`NetworkError::Parse`].
pub(crate) fn parse_err(file: &str, line: usize, message: impl Into<String>) -> NetworkError {
    NetworkError::Parse { file: file.to_string(), line, message: message.into() }
}

/// Reads a file, naming it on failure.
pub(crate) fn read_text(path: &std::path::Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| NetworkError::Io { path: path.to_path_buf(), source })
}

/// Writes a file, naming it on failure.
pub(crate) fn write_text(path: &std::path::Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|source| NetworkError::Io { path: path.to_path_buf(), source })
}
