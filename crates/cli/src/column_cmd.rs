//! `rockfrag pushover`: the as-built fibre column with P-Delta
//! (`rockfrag_study::commands::pushover`).
use anyhow::Result;
use rockfrag_study::commands::pushover::PushoverRequest;
use std::process::ExitCode;

pub fn pushover_cmd(a: PushoverRequest) -> Result<ExitCode> {
    crate::output::emit(a.run()?)
}
