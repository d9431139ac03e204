//! Progress of the long stages of a study, reported to whoever shows it (the CLI's
//! progress bar, the Python module's stderr lines).

/// Progress of a long stage; implemented by the CLI's progress bar and the Python
/// module's stderr lines. Every stage of a study longer than about 2 s reports here
/// (issue 42): the population and motion set, the time-history analyses, learning and
/// the bootstrap, the direct simulation, the held-out validation, and the figures and
/// report. Calls come from worker threads.
pub trait Progress: Sync {
    /// A stage of `total` items starts (0: a stage without a count, shown as running
    /// with its elapsed time).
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

/// A progress that names its stages with a prefix (a sub-study's stages inside a
/// stage of its own, e.g. the validation's held-out cloud).
pub struct Prefixed<'a>(pub &'a str, pub &'a dyn Progress);

impl Progress for Prefixed<'_> {
    fn start(&self, stage: &str, total: u64) {
        self.1.start(&format!("{}{stage}", self.0), total);
    }
    fn inc(&self, n: u64) {
        self.1.inc(n);
    }
    fn finish(&self) {
        self.1.finish();
    }
}
