//! `rockfrag synth` (`rockfrag_study::commands::synth`).
use anyhow::Result;
use rockfrag_study::commands::synth::SynthRequest;
use std::process::ExitCode;

pub fn synth(a: SynthRequest) -> Result<ExitCode> {
    crate::output::emit(a.run()?)
}
