//! `rockfrag simulate`: one rocking or fixed-base analysis
//! (`rockfrag_study::commands::simulate`).
use anyhow::Result;
use rockfrag_study::commands::simulate::SimulateRequest;
use std::process::ExitCode;

/// Arguments of `rockfrag simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    req: SimulateRequest,
    /// Print JSON (the only format).
    #[arg(long)]
    json: bool,
}

pub fn simulate(a: SimulateArgs) -> Result<ExitCode> {
    crate::output::emit(a.req.run()?)
}
