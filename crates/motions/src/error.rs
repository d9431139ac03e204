//! The motions crate's one error type: a malformed record (file and line named), an
//! unphysical parameter, or a model asked outside its range of validity.

use std::path::PathBuf;

/// Everything that can go wrong reading a record or computing its measures.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MotionError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// The file's content is not a valid record.
    #[error("{source_name}{}: {message}", line_suffix(*line))]
    Parse {
        /// The file (or the name the caller gave the text).
        source_name: String,
        /// 1-based line number where the problem was found (0 for the file as a whole).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A parameter given by the caller is out of its physical range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The series contains a NaN or an infinity.
    #[error("{source_name}: sample {index} is not finite ({value})")]
    NonFinite {
        /// Name of the record.
        source_name: String,
        /// 0-based index of the sample.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// A simulation scenario outside its model's range, or one the model cannot realise.
    #[error("scenario: {0}")]
    Scenario(String),
    /// A selection whose target the pool cannot meet, or whose input is invalid.
    #[error("selection: {0}")]
    Selection(String),
    /// An input file (a target spectrum, a scenario list) that cannot be read or does
    /// not parse; the message names the file and line.
    #[error("{0}")]
    File(String),
    /// A record named in the embedded suite or a suite directory is missing.
    #[error("record {0:?} not found")]
    UnknownRecord(String),
    /// A record folder with no record in it.
    #[error("{0}: no *.AT2 or *.AT2.gz record in this folder")]
    EmptyRecordDir(std::path::PathBuf),
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, MotionError>;

fn line_suffix(line: usize) -> String {
    if line == 0 { String::new() } else { format!(":{line}") }
}
