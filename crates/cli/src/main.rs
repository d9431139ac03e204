//! `rockfrag`: the command line of the rockfrag toolkit. It parses arguments, calls the
//! library crates and prints; all computation lives in the libraries.
use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod assess_cmd;
mod column_cmd;
mod dynamics_cmd;
mod fragility_cmd;
mod gmm_cmd;
mod learn_cmd;
mod motions_cmd;
mod network_cmd;
mod output;
mod portfolio_cmd;
mod progress;
mod sampling_cmd;
mod select_cmd;
mod study_cmd;
mod synth_cmd;
mod validate_cmd;

/// Probabilistic seismic fragility of single-column bridges with rocking isolation.
#[derive(Debug, Parser)]
#[command(name = "rockfrag", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Intensity measures of records (default: the embedded FEMA P695 suite).
    Ims(motions_cmd::ImsArgs),
    /// Elastic response spectrum of one record.
    Spectrum(motions_cmd::SpectrumArgs),
    /// One rocking (or fixed-base) time-history analysis.
    Simulate(dynamics_cmd::SimulateArgs),
    /// Displacement-controlled pushover of the fibre as-built column (P-Delta on).
    Pushover(rockfrag_study::commands::pushover::PushoverRequest),
    /// The Latin-hypercube bridge population, or with --design the bridge-motion cases.
    Sample(sampling_cmd::SampleArgs),
    /// OLS or weighted logistic regression of a CSV file, with stepwise selection and CV.
    Fit(learn_cmd::FitArgs),
    /// A fragility function fitted to binary outcomes by maximum likelihood (probit or logit on ln IM).
    FragilityFit(learn_cmd::FragilityFitArgs),
    /// Fragility curves of a model set for one bridge (Eqs. (5)-(7), as-built DS1-DS4).
    Fragility(fragility_cmd::FragilityArgs),
    /// Mean annual frequency and 50-year probability of each damage state from a hazard curve.
    Risk(fragility_cmd::RiskArgs),
    /// The slenderness sweep of section 5 and the admissible alpha range.
    Design(fragility_cmd::DesignArgs),
    /// Stochastic ground motions of earthquake scenarios (AT2 files and motions.csv).
    Synth(rockfrag_study::commands::synth::SynthRequest),
    /// Median and ln standard deviation of PGA, PGV and PSA from an NGA-West2 model.
    Gmm(rockfrag_study::commands::gmm::GmmRequest),
    /// Select and scale motions from record pools to a target IM distribution or spectrum.
    Select(select_cmd::SelectArgs),
    /// The whole study: population, analyses, learning, fragility and the report.
    Study(study_cmd::StudyArgs),
    /// Direct multiple-stripe analysis of one bridge as built and rocking across alpha, and the slenderness decision from it.
    Assess(assess_cmd::AssessArgs),
    /// Every model set of a finished study against direct simulation on held-out bridges (reliability and multiple stripes).
    Validate(validate_cmd::ValidateArgs),
    /// Join the shards of a sharded study (`study --shard K/N`) and finish it.
    Merge(study_cmd::MergeArgs),
    /// The one-screen summary of a finished study directory.
    Summary(study_cmd::SummaryArgs),
    /// Scenario damage and annual risk of a bridge inventory under spatially correlated ground motion.
    Portfolio(portfolio_cmd::PortfolioArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Ims(a) => motions_cmd::ims(a),
        Command::Spectrum(a) => motions_cmd::spectrum(a),
        Command::Simulate(a) => dynamics_cmd::simulate(a),
        Command::Pushover(a) => column_cmd::pushover_cmd(a),
        Command::Sample(a) => sampling_cmd::sample(a),
        Command::Fit(a) => learn_cmd::fit(a),
        Command::FragilityFit(a) => learn_cmd::fragility_fit(a),
        Command::Fragility(a) => fragility_cmd::fragility(a),
        Command::Design(a) => fragility_cmd::design(a),
        Command::Risk(a) => fragility_cmd::risk(a),
        Command::Synth(a) => synth_cmd::synth(a),
        Command::Gmm(a) => gmm_cmd::gmm(a),
        Command::Select(a) => select_cmd::select(a),
        Command::Study(a) => study_cmd::study(a),
        Command::Assess(a) => assess_cmd::assess_cmd(a),
        Command::Merge(a) => study_cmd::merge(a),
        Command::Summary(a) => study_cmd::summary(a),
        Command::Validate(a) => validate_cmd::validate(a),
        Command::Portfolio(a) => portfolio_cmd::portfolio(a),
    };
    match result {
        Ok(code) => code,
        Err(e) if broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rockfrag: error: {}", chain_once(&e));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes, `outer: inner: cause`, each once: a transparent wrapper
/// (a library error forwarding its source's message) repeats its cause's text, which is
/// printed only the first time.
fn chain_once(e: &anyhow::Error) -> String {
    let mut out: Vec<String> = Vec::new();
    for c in e.chain() {
        let s = c.to_string();
        if !out.iter().any(|o| o.ends_with(&s)) {
            out.push(s);
        }
    }
    out.join(": ")
}

/// A closed downstream pipe (`rockfrag sample | head`) ends output quietly.
fn broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            || c.downcast_ref::<csv::Error>().is_some_and(
                |ce| matches!(ce.kind(), csv::ErrorKind::Io(io) if io.kind() == std::io::ErrorKind::BrokenPipe),
            )
    })
}
