//! `rockfrag gmm` (`rockfrag_study::commands::gmm`).
use anyhow::Result;
use rockfrag_study::commands::gmm::GmmRequest;
use std::process::ExitCode;

pub fn gmm(a: GmmRequest) -> Result<ExitCode> {
    crate::output::emit(a.run()?)
}
