//! `rockfrag sample`: the bridge population and the bridge-motion design.
use anyhow::Result;
use rockfrag_sampling::{DEFAULT_POPULATION_RON, DesignConfig, build_design, sample_population};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag sample`.
#[derive(Debug, clap::Args)]
pub struct SampleArgs {
    /// Population configuration (RON); default: the paper's (see --print-default-config).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Number of bridges (overrides the configuration).
    #[arg(long)]
    n: Option<usize>,
    /// Seed (overrides the configuration).
    #[arg(long)]
    seed: Option<u64>,
    /// Print the embedded default configuration and exit.
    #[arg(long)]
    print_default_config: bool,
    /// Write the bridge-motion case table instead of the bridges.
    #[arg(long)]
    design: bool,
    /// Number of motions of the design (default: 2 per bridge, split 456 : 184 as the paper).
    #[arg(long)]
    motions: Option<usize>,
    /// Directory of AT2 records for the design (default: the embedded FEMA P695 suite).
    #[arg(long)]
    records: Option<PathBuf>,
    /// CSV output (the default and only format).
    #[arg(long)]
    csv: bool,
    /// No summary on stderr.
    #[arg(long)]
    quiet: bool,
}

pub fn record_names(dir: Option<&PathBuf>) -> Result<Vec<String>> {
    Ok(match dir {
        Some(d) => rockfrag_motions::load_record_dir(d)?.into_iter().map(|r| r.name).collect(),
        None => rockfrag_motions::embedded_suite()?.into_iter().map(|r| r.record.name).collect(),
    })
}

pub fn sample(a: SampleArgs) -> Result<ExitCode> {
    if a.print_default_config {
        print!("{DEFAULT_POPULATION_RON}");
        return Ok(ExitCode::SUCCESS);
    }
    let mut cfg = rockfrag_study::outputs::load_population_config(a.config.as_deref())?;
    if let Some(n) = a.n {
        cfg.n = n;
    }
    if let Some(s) = a.seed {
        cfg.seed = s;
    }
    cfg.validate()?;
    if a.design {
        let names = record_names(a.records.as_ref())?;
        let total = a.motions.unwrap_or(2 * cfg.n);
        let dcfg = DesignConfig::with_total(total, cfg.seed.wrapping_add(1));
        let d = build_design(cfg.n, &names, &dcfg)?;
        std::io::Write::write_all(
            &mut std::io::stdout().lock(),
            rockfrag_study::outputs::design_cases_csv(&d)?.as_bytes(),
        )?;
        if !a.quiet {
            let (lo, hi) = d.record_use.iter().fold((usize::MAX, 0), |(l, h), r| (l.min(r.1), h.max(r.1)));
            eprintln!(
                "{} cases, {} motions from {} records (each used {lo} to {hi} times)",
                d.cases.len(),
                d.motions.len(),
                names.len()
            );
        }
        return Ok(ExitCode::SUCCESS);
    }
    let pop = sample_population(&cfg)?;
    std::io::Write::write_all(
        &mut std::io::stdout().lock(),
        rockfrag_study::outputs::population_csv(&pop)?.as_bytes(),
    )?;
    if !a.quiet {
        eprint!("{}", rockfrag_study::outputs::population_summary(&pop));
    }
    Ok(ExitCode::SUCCESS)
}
