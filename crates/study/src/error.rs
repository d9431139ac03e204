//! The study crate's error: one enum, with the library crates' errors as sources and a
//! context variant that says which file, case or stage failed (the chain prints as
//! `context: cause`, as the CLI shows it).
use std::fmt::Display;

/// Everything that can go wrong running a study.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// A failure with what was being done when it happened (file, case, stage).
    #[error("{context}")]
    Context {
        /// What was being done.
        context: String,
        /// The cause.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync + 'static>,
    },
    /// An invalid configuration, input file or option value; the message names it.
    #[error("{0}")]
    Invalid(String),
    /// Ground motions.
    #[error(transparent)]
    Motions(#[from] rockfrag_motions::MotionError),
    /// Time-history analyses.
    #[error(transparent)]
    Dynamics(#[from] rockfrag_dynamics::DynamicsError),
    /// The population and the design.
    #[error(transparent)]
    Sampling(#[from] rockfrag_sampling::SamplingError),
    /// Regressions.
    #[error(transparent)]
    Learn(#[from] rockfrag_learn::LearnError),
    /// Fragility curves, design and risk.
    #[error(transparent)]
    Fragility(#[from] rockfrag_fragility::FragilityError),
    /// A direct assessment (`rockfrag-assess`).
    #[error(transparent)]
    Assess(#[from] rockfrag_assess::AssessError),
    /// A site's stripes (`rockfrag-site`).
    #[error(transparent)]
    Site(#[from] rockfrag_site::SiteError),
    /// Reading or writing a file.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// The output directory (another run's results, `--overwrite`).
    #[error(transparent)]
    OutDir(#[from] rockfrag_outdir::OutDirError),
    /// A CSV table.
    #[error(transparent)]
    Csv(#[from] csv::Error),
    /// JSON.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// RON output.
    #[error(transparent)]
    Ron(#[from] ron::Error),
    /// Writing Parquet (`--format parquet`).
    #[cfg(feature = "parquet")]
    #[error(transparent)]
    Parquet(#[from] parquet::errors::ParquetError),
    /// The figures or the report failed to render (the renderer's error).
    #[error(transparent)]
    Render(Box<dyn std::error::Error + Send + Sync + 'static>),
    /// A template of the distributed plans failed to render.
    #[error(transparent)]
    Template(#[from] minijinja::Error),
    /// RON input (line and column in the message).
    #[error(transparent)]
    RonSpanned(#[from] ron::error::SpannedError),
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, StudyError>;

impl StudyError {
    /// Wraps the error with what was being done.
    pub fn context(self, c: impl Display) -> Self {
        StudyError::Context { context: c.to_string(), source: Box::new(self) }
    }

    /// The whole chain, `outer: inner: cause` (what the cases table records for a
    /// failed analysis and the CLI prints).
    pub fn chain(&self) -> String {
        let mut s = self.to_string();
        let mut cur: Option<&(dyn std::error::Error + 'static)> = std::error::Error::source(self);
        while let Some(e) = cur {
            s.push_str(": ");
            s.push_str(&e.to_string());
            cur = e.source();
        }
        s
    }
}

/// Adds context to a `Result` or an `Option` (as anyhow's trait of the same name).
pub trait Context<T> {
    /// Wraps the error (or the `None`) with `c`.
    fn context<C: Display>(self, c: C) -> Result<T>;
    /// Wraps the error (or the `None`) with `f()`, evaluated only on failure.
    fn with_context<C: Display, F: FnOnce() -> C>(self, f: F) -> Result<T>;
}

impl<T, E: std::error::Error + Send + Sync + 'static> Context<T> for std::result::Result<T, E> {
    fn context<C: Display>(self, c: C) -> Result<T> {
        self.map_err(|e| StudyError::Context { context: c.to_string(), source: Box::new(e) })
    }
    fn with_context<C: Display, F: FnOnce() -> C>(self, f: F) -> Result<T> {
        self.map_err(|e| StudyError::Context { context: f().to_string(), source: Box::new(e) })
    }
}

impl<T> Context<T> for Option<T> {
    fn context<C: Display>(self, c: C) -> Result<T> {
        self.ok_or_else(|| StudyError::Invalid(c.to_string()))
    }
    fn with_context<C: Display, F: FnOnce() -> C>(self, f: F) -> Result<T> {
        self.ok_or_else(|| StudyError::Invalid(f().to_string()))
    }
}

/// Returns early with [`StudyError::Invalid`] and a formatted message.
#[macro_export]
macro_rules! bail {
    ($($t:tt)*) => {
        return Err($crate::StudyError::Invalid(format!($($t)*)))
    };
}
