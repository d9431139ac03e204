//! The CLI's progress display behind the study's [`rockfrag_study::Progress`]: a bar
//! for a stage with a count, a spinner with the elapsed time for one without (issue
//! 42: no stage longer than a few seconds runs silently).
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::time::Duration;

/// The bar (hidden with `--quiet`).
pub struct Bar(ProgressBar);

impl Bar {
    /// A bar on stderr, hidden when `quiet`.
    pub fn new(quiet: bool) -> Bar {
        let pb = ProgressBar::new(0);
        if quiet {
            pb.set_draw_target(ProgressDrawTarget::hidden());
        }
        Bar(pb)
    }
}

fn counted() -> ProgressStyle {
    ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len}, {elapsed_precise} elapsed, ETA {eta}")
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ")
}

fn running() -> ProgressStyle {
    ProgressStyle::with_template("{spinner} {prefix}, {elapsed_precise} elapsed")
        .unwrap_or_else(|_| ProgressStyle::default_spinner())
}

impl rockfrag_study::Progress for Bar {
    fn start(&self, stage: &str, total: u64) {
        self.0.reset();
        if total == 0 {
            self.0.set_style(running());
            self.0.enable_steady_tick(Duration::from_millis(250));
        } else {
            self.0.disable_steady_tick();
            self.0.set_style(counted());
        }
        self.0.set_prefix(stage.to_string());
        self.0.set_length(total);
        self.0.set_position(0);
    }
    fn inc(&self, n: u64) {
        self.0.inc(n);
    }
    fn finish(&self) {
        self.0.disable_steady_tick();
        self.0.finish_and_clear();
    }
}
