//! The assess crate's error: one enum, with the library crates' errors as sources and a
//! context variant that says which bridge, record or file failed (the chain prints as
//! `context: cause`).
use std::fmt::Display;

/// Everything that can go wrong assessing a bridge.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AssessError {
    /// A failure with what was being done when it happened (bridge, record, file).
    #[error("{context}")]
    Context {
        /// What was being done.
        context: String,
        /// The cause.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync + 'static>,
    },
    /// An invalid bridge, option value or input file; the message names it.
    #[error("{0}")]
    Invalid(String),
    /// Ground motions.
    #[error(transparent)]
    Motions(#[from] rockfrag_motions::MotionError),
    /// Time-history analyses.
    #[error(transparent)]
    Dynamics(#[from] rockfrag_dynamics::DynamicsError),
    /// The column section and the population.
    #[error(transparent)]
    Sampling(#[from] rockfrag_sampling::SamplingError),
    /// The stripe fits.
    #[error(transparent)]
    Learn(#[from] rockfrag_learn::LearnError),
    /// Fragility curves, design and exports.
    #[error(transparent)]
    Fragility(#[from] rockfrag_fragility::FragilityError),
    /// Reading or writing a file.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// JSON.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, AssessError>;

/// Adds context to a `Result` or an `Option` (as anyhow's trait of the same name).
pub trait Context<T> {
    /// Wraps the error (or the `None`) with `c`.
    fn context<C: Display>(self, c: C) -> Result<T>;
    /// Wraps the error (or the `None`) with `f()`, evaluated only on failure.
    fn with_context<C: Display, F: FnOnce() -> C>(self, f: F) -> Result<T>;
}

impl<T, E: std::error::Error + Send + Sync + 'static> Context<T> for std::result::Result<T, E> {
    fn context<C: Display>(self, c: C) -> Result<T> {
        self.map_err(|e| AssessError::Context { context: c.to_string(), source: Box::new(e) })
    }
    fn with_context<C: Display, F: FnOnce() -> C>(self, f: F) -> Result<T> {
        self.map_err(|e| AssessError::Context { context: f().to_string(), source: Box::new(e) })
    }
}

impl<T> Context<T> for Option<T> {
    fn context<C: Display>(self, c: C) -> Result<T> {
        self.ok_or_else(|| AssessError::Invalid(c.to_string()))
    }
    fn with_context<C: Display, F: FnOnce() -> C>(self, f: F) -> Result<T> {
        self.ok_or_else(|| AssessError::Invalid(f().to_string()))
    }
}

/// Returns early with [`AssessError::Invalid`] and a formatted message.
#[macro_export]
macro_rules! bail {
    ($($t:tt)*) => {
        return Err($crate::AssessError::Invalid(format!($($t)*)))
    };
}
