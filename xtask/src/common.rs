//! What the tasks share.
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

/// `--out DIR` of a task's `args` (else `default` under the root), whether `--table`
/// asks for the table of the runs already there, and, unless it does, the one build
/// (`cargo test --workspace --no-run`) whose binary the task runs.
pub fn task_setup(args: &[String], root: &Path, default: &str) -> Result<(PathBuf, bool)> {
    let out = match args.iter().position(|a| a == "--out") {
        Some(i) => PathBuf::from(args.get(i + 1).context("--out needs a directory")?),
        None => root.join(default),
    };
    let table_only = args.iter().any(|a| a == "--table");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    if !table_only
        && !Command::new(&cargo).current_dir(root).args(["test", "--workspace", "--no-run"]).status()?.success()
    {
        bail!("the build failed");
    }
    Ok((out, table_only))
}
