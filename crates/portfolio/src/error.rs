//! The portfolio crate's one error type. Every error names what is wrong where: the
//! file and its line (and the XML element), the inventory row, the site and the value.

use std::path::PathBuf;

/// Everything that can go wrong reading a portfolio's inputs or running it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PortfolioError {
    /// A file could not be opened, read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// A file's content is malformed: the file, the 1-based line (0: the file as a
    /// whole) and what is wrong (naming the element or column).
    #[error("{file}{}: {message}", line_suffix(*line))]
    Parse {
        /// The file.
        file: String,
        /// 1-based line (0 when the file as a whole is wrong).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A value is out of its physical or admissible range.
    #[error("{0}")]
    Invalid(String),
    /// The ground-motion model refused a site or the rupture.
    #[error("{context}: {source}")]
    Gmm {
        /// Which site (id and inventory row) or rupture.
        context: String,
        /// The model's error.
        #[source]
        source: rockfrag_motions::MotionError,
    },
    /// A correlation matrix could not be factored.
    #[error("{0}")]
    Factor(String),
    /// Shards that do not belong together, or a shard missing.
    #[error("{0}")]
    Shard(String),
    /// The output directory holds another run's results (`--overwrite`).
    #[error(transparent)]
    OutDir(#[from] rockfrag_outdir::OutDirError),
}

fn line_suffix(line: usize) -> String {
    if line == 0 { String::new() } else { format!(":{line}") }
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, PortfolioError>;

/// An [`PortfolioError::Invalid`] from a format string.
macro_rules! invalid {
    ($($t:tt)*) => { $crate::error::PortfolioError::Invalid(format!($($t)*)) };
}
pub(crate) use invalid;

/// A [`PortfolioError::Parse`].
pub(crate) fn parse_err(file: &str, line: usize, message: impl Into<String>) -> PortfolioError {
    PortfolioError::Parse { file: file.to_string(), line, message: message.into() }
}

/// Reads a file, naming it on failure.
pub(crate) fn read_text(path: &std::path::Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| PortfolioError::Io { path: path.to_path_buf(), source })
}
