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

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Wrap {
        #[command(flatten)]
        a: SimulateArgs,
    }

    /// The flags' defaults are `SimulateRequest::new` (what Python's `simulate_rocking`
    /// and `simulate_fixed_base` start from).
    #[test]
    fn flag_defaults_are_the_request_defaults() {
        let parsed = Wrap::try_parse_from(["simulate", "--omega-n", "10", "--zeta", "0.05"]).unwrap().a.req;
        assert_eq!(format!("{parsed:?}"), format!("{:?}", SimulateRequest::new(Some(10.0), 0.05)));
    }
}
