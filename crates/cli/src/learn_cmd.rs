//! `rockfrag fit` and `rockfrag fragility-fit` (`rockfrag_study::commands::learn`).
use anyhow::Result;
use rockfrag_study::commands::learn::{FitRequest, FragilityFitRequest};
use std::process::ExitCode;

/// Arguments of `rockfrag fit`.
#[derive(Debug, clap::Args)]
pub struct FitArgs {
    #[command(flatten)]
    req: FitRequest,
    /// Print JSON (the only format).
    #[arg(long)]
    json: bool,
}

/// Arguments of `rockfrag fragility-fit`.
#[derive(Debug, clap::Args)]
pub struct FragilityFitArgs {
    #[command(flatten)]
    req: FragilityFitRequest,
    /// Print JSON (the only format).
    #[arg(long)]
    json: bool,
}

pub fn fit(a: FitArgs) -> Result<ExitCode> {
    crate::output::emit(a.req.run()?)
}

pub fn fragility_fit(a: FragilityFitArgs) -> Result<ExitCode> {
    crate::output::emit(a.req.run()?)
}
