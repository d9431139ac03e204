//! Parallel batches of analyses.
use rayon::prelude::*;

/// Runs `f` over `cases` in parallel (rayon) and returns the results in input order.
/// Each case is analysed independently, so results are identical for any number of
/// threads.
pub fn run_batch<C: Sync, R: Send>(cases: &[C], f: impl Fn(&C) -> R + Sync + Send) -> Vec<R> {
    cases.par_iter().map(f).collect()
}
