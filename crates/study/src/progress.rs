//! Progress of the long stages of a study, reported to whoever shows it (the CLI's
//! progress bar, the Python module's stderr lines).

/// Progress of a long stage (the time-history analyses); implemented by the CLI's
/// progress bar. Calls come from worker threads.
pub trait Progress: Sync {
    /// A stage of `total` items starts.
    fn start(&self, stage: &str, total: u64);
    /// `n` more items are done.
    fn inc(&self, n: u64);
    /// The stage is over.
    fn finish(&self);
}

/// Progress that is not shown.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&self, _stage: &str, _total: u64) {}
    fn inc(&self, _n: u64) {}
    fn finish(&self) {}
}
