//! `rockfrag select` (`rockfrag_study::commands::select`).
use anyhow::Result;
use rockfrag_study::commands::select::SelectRequest;
use std::process::ExitCode;

/// Arguments of `rockfrag select`.
#[derive(Debug, clap::Args)]
pub struct SelectArgs {
    #[command(flatten)]
    req: SelectRequest,
    /// Print CSV (the default and only format).
    #[arg(long)]
    csv: bool,
}

pub fn select(a: SelectArgs) -> Result<ExitCode> {
    crate::output::emit(a.req.run()?)
}
