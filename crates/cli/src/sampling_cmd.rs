//! `rockfrag sample`: the bridge population and the bridge-motion design.
use anyhow::Result;
use rockfrag_sampling::{
    Bridge, DEFAULT_POPULATION_RON, DesignConfig, build_design, quantiles_5_50_95, sample_population,
};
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
    let mut w = csv::Writer::from_writer(std::io::stdout().lock());
    if a.design {
        let names = record_names(a.records.as_ref())?;
        let total = a.motions.unwrap_or(2 * cfg.n);
        let dcfg = DesignConfig::with_total(total, cfg.seed.wrapping_add(1));
        let d = build_design(cfg.n, &names, &dcfg)?;
        w.write_record(["case_id", "bridge_id", "record", "scale_factor"])?;
        for c in &d.cases {
            w.write_record([
                c.case_id.to_string(),
                c.bridge_id.to_string(),
                c.record.clone(),
                c.scale_factor.to_string(),
            ])?;
        }
        w.flush()?;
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
    drop(w);
    std::io::Write::write_all(
        &mut std::io::stdout().lock(),
        rockfrag_study::outputs::population_csv(&pop)?.as_bytes(),
    )?;
    if !a.quiet {
        let col = |f: fn(&Bridge) -> f64| pop.bridges.iter().map(f).collect::<Vec<f64>>();
        eprintln!(
            "{} bridges; max |rank correlation| between LHS columns {:.3} before, {:.3} after restructuring",
            pop.bridges.len(),
            pop.max_rank_correlation_before,
            pop.max_rank_correlation_after
        );
        if !pop.redrawn.is_empty() {
            let ids: Vec<String> = pop.redrawn.iter().map(|(i, k)| format!("{i} ({k})")).collect();
            eprintln!(
                "{} bridges could not carry their axial load at the first draw and were redrawn (bridge (redraws)): {}",
                pop.redrawn.len(),
                ids.join(", ")
            );
        }
        for (name, v) in [
            ("tn_s", col(|b| b.props.tn_s)),
            ("alpha_rad", col(|b| b.props.alpha_rad)),
            ("fr_rad_s", col(|b| b.props.fr_rad_s)),
            ("omega_n_rad_s", col(|b| b.props.omega_n_rad_s)),
            ("uy_m", col(|b| b.props.uy_m)),
            ("post_yield_ratio", col(|b| b.props.post_yield_ratio)),
            ("ieff_over_ig", col(|b| b.props.ieff_over_ig)),
        ] {
            let q = quantiles_5_50_95(&v);
            eprintln!("  {name:>17}: 5 % {:.4}, 50 % {:.4}, 95 % {:.4}", q[0], q[1], q[2]);
        }
    }
    Ok(ExitCode::SUCCESS)
}
