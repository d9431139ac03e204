//! `rockfrag portfolio`: scenario damage and annual risk of a bridge inventory under
//! spatially correlated ground motion (`rockfrag_portfolio`).
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rockfrag_portfolio::request::{self, ScenarioRequest, Shard};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag portfolio`.
#[derive(Debug, clap::Args)]
pub struct PortfolioArgs {
    #[command(subcommand)]
    command: PortfolioCommand,
}

#[derive(Debug, clap::Subcommand)]
enum PortfolioCommand {
    /// Damage of every bridge in ground-motion fields of one rupture (OpenQuake's scenario_damage).
    Scenario(ScenarioArgs),
    /// Expected annual damage and loss, and their exceedance curves, over rated ruptures.
    Risk(RiskArgs),
    /// Join the shards of `portfolio scenario --shard K/N` and write the outputs.
    Merge(MergeArgs),
    /// Every bridge its own fragility and footing from the study's surrogates (M samples a bridge), HAZUS classes for the rest.
    Fragility(crate::network_cmd::FragilityArgs),
    /// Which bridges to retrofit for each budget, on the same correlated fields for every choice.
    Optimise(crate::network_cmd::OptimiseArgs),
    /// Direct simulation of chosen bridges on a cluster (--plan), and the merge of their curves (--merge).
    Assess(crate::network_cmd::NetworkAssessArgs),
}

/// The inputs and options shared by scenario and risk runs.
#[derive(Debug, clap::Args)]
struct Common {
    /// Inventory CSV: id,lon,lat,vs30_m_s,taxonomy[,replacement_cost] (WGS84 degrees); other columns are kept.
    #[arg(long)]
    inventory: Option<PathBuf>,
    /// Fragility file: OpenQuake NRML fragilityModel (.xml, continuous logncdf) or pelicun CSV (.csv); repeat for several.
    #[arg(long)]
    fragility: Vec<PathBuf>,
    /// Ground-motion model: bssa14 or ask14.
    #[arg(long, default_value = "bssa14")]
    gmm: String,
    /// Spatial correlation of within-event residuals: jb2009 (Jayaram-Baker 2009) or none.
    #[arg(long, default_value = "jb2009")]
    correlation: String,
    /// JB2009 case 2 (V_s30 values clustered).
    #[arg(long)]
    vs30_clustering: bool,
    /// Truncation of the standard normals: none or K standard deviations.
    #[arg(long, default_value = "none")]
    truncation: String,
    /// Ground-motion fields (events) per rupture.
    #[arg(long, default_value_t = 10_000)]
    fields: usize,
    /// Seed of the fields.
    #[arg(long, default_value_t = 42)]
    seed: u64,
    /// Grouping of sites for the correlation factor: auto (exact up to 10^4 positions), exact, or a grid cell in km.
    #[arg(long, default_value = "auto")]
    cluster_km: String,
    /// Retrofit map CSV id,taxonomy: the same fields with these taxonomies, reported side by side.
    #[arg(long)]
    retrofit: Option<PathBuf>,
    /// V_s30 (m/s) of every bridge, for an inventory without a vs30_m_s column.
    #[arg(long)]
    vs30: Option<f64>,
    /// Taxonomy of every bridge, for an inventory without a taxonomy column.
    #[arg(long)]
    taxonomy: Option<String>,
    /// Repair-cost ratios of the damage states, comma-separated (default HAZUS 0.03,0.08,0.25,1 for four states).
    #[arg(long, value_delimiter = ',')]
    cost_ratios: Option<Vec<f64>>,
    /// Output directory.
    #[arg(long, default_value = "rockfrag-portfolio")]
    out: PathBuf,
    /// Replace another run's results in --out (refused otherwise, naming the options
    /// that differ); the earlier run's files are removed first.
    #[arg(long)]
    overwrite: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(Debug, clap::Args)]
struct ScenarioArgs {
    /// Rupture: OpenQuake NRML 0.5 singlePlaneRupture.
    #[arg(long)]
    rupture: Option<PathBuf>,
    /// Write every field at every bridge to gmf.csv (event_id,site_id,imt,value; g and m/s).
    #[arg(long)]
    write_fields: bool,
    /// Run only shard K of N of the fields (blocks of 128) into DIR/shards; `portfolio merge DIR` joins them.
    #[arg(long, conflicts_with = "plan")]
    shard: Option<String>,
    /// Read the inputs from a request file (DIR/portfolio_request.json of a plan) instead of the options.
    #[arg(long)]
    request: Option<PathBuf>,
    /// Write submission scripts for hyperqueue or slurm (with --shards) instead of running.
    #[arg(long, requires = "shards")]
    plan: Option<String>,
    /// Number of shards of the plan.
    #[arg(long)]
    shards: Option<usize>,
    /// CPUs of each shard task of the plan.
    #[arg(long, default_value_t = 1)]
    cpus_per_task: usize,
    #[command(flatten)]
    common: Common,
}

#[derive(Debug, clap::Args)]
struct RiskArgs {
    /// Ruptures CSV: rupture,annual_rate[,name] (rupture files relative to it).
    #[arg(long)]
    ruptures: PathBuf,
    #[command(flatten)]
    common: Common,
}

#[derive(Debug, clap::Args)]
struct MergeArgs {
    /// The directory of the sharded run.
    dir: PathBuf,
}

fn request_of(c: &Common, rupture: Option<PathBuf>, write_fields: bool) -> Result<ScenarioRequest> {
    Ok(ScenarioRequest {
        inventory: c.inventory.clone().context("--inventory FILE is needed")?,
        rupture: rupture.unwrap_or_default(),
        fragility: c.fragility.clone(),
        gmm: c.gmm.clone(),
        correlation: c.correlation.clone(),
        vs30_clustering: c.vs30_clustering,
        truncation: c.truncation.clone(),
        fields: c.fields,
        seed: c.seed,
        cluster_km: c.cluster_km.clone(),
        retrofit: c.retrofit.clone(),
        vs30_m_s: c.vs30,
        taxonomy: c.taxonomy.clone(),
        cost_ratios: c.cost_ratios.clone(),
        write_fields,
        base_dir: None,
    })
}

fn bar(quiet: bool, total: u64) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if let Ok(st) = ProgressStyle::with_template("{bar:40} {pos}/{len} fields {elapsed_precise} (eta {eta})") {
        pb.set_style(st);
    }
    pb
}

fn headline(summary: &std::path::Path) -> Result<String> {
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(summary)?)?;
    let ls = v["limit_states"].as_array().cloned().unwrap_or_default();
    let h = if ls.len() >= 3 { 2 } else { ls.len().saturating_sub(1) };
    let name = ls.get(h).and_then(|x| x.as_str()).unwrap_or("").to_string();
    let line = |sys: &str| -> Option<String> {
        let m = &v[sys]["bridges_at_or_beyond"][&name];
        let mean = m["mean"].as_f64()?;
        let loss = v[sys]["loss"]["mean"].as_f64().map(|l| format!(", mean loss {l:.4e}")).unwrap_or_default();
        Some(format!(
            "{sys}: {mean:.1} bridges at or beyond {name} on average (90 %: {:.1}, 99 %: {:.1}){loss}",
            m["p90"].as_f64().unwrap_or(0.0),
            m["p99"].as_f64().unwrap_or(0.0)
        ))
    };
    Ok([line("as_built"), line("retrofit")].into_iter().flatten().collect::<Vec<_>>().join("\n"))
}

pub fn portfolio(a: PortfolioArgs) -> Result<ExitCode> {
    match a.command {
        PortfolioCommand::Scenario(s) => scenario(s),
        PortfolioCommand::Risk(r) => risk(r),
        PortfolioCommand::Fragility(f) => crate::network_cmd::fragility(f),
        PortfolioCommand::Optimise(o) => crate::network_cmd::optimise(o),
        PortfolioCommand::Assess(a) => crate::network_cmd::assess(a),
        PortfolioCommand::Merge(m) => {
            let (n, files) = request::merge(&m.dir)?;
            writeln!(std::io::stdout(), "merged {n} shards into {}: {}", m.dir.display(), files.join(", "))?;
            writeln!(std::io::stdout(), "{}", headline(&m.dir.join("summary.json"))?)?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn scenario(a: ScenarioArgs) -> Result<ExitCode> {
    let c = &a.common;
    let req = match &a.request {
        Some(p) => request::read_request(p)?,
        None => request_of(c, Some(a.rupture.clone().context("--rupture FILE.xml is needed")?), a.write_fields)?,
    };
    if let Some(engine) = &a.plan {
        let exe = std::env::current_exe()?;
        let msg =
            rockfrag_portfolio::plan::write_plan(&req, &c.out, engine, a.shards.unwrap_or(1), a.cpus_per_task, &exe)?;
        writeln!(std::io::stdout(), "{msg}")?;
        return Ok(ExitCode::SUCCESS);
    }
    let t0 = std::time::Instant::now();
    if let Some(sh) = &a.shard {
        let shard: Shard = sh.parse()?;
        let pb = bar(c.quiet, 0);
        let blocks = request::run_shard(&req, &c.out, shard, &|n| pb.inc(n as u64))?;
        pb.finish_and_clear();
        writeln!(
            std::io::stdout(),
            "shard {} of {}: blocks {}..{} ({:.1} s); `rockfrag portfolio merge {}` joins the shards",
            shard.index,
            shard.count,
            blocks.start,
            blocks.end,
            t0.elapsed().as_secs_f64(),
            c.out.display()
        )?;
        return Ok(ExitCode::SUCCESS);
    }
    let s = req.prepare()?;
    let pb = bar(c.quiet, req.fields as u64);
    let (_, files, claim) = request::run_prepared_into(&req, &s, &c.out, c.overwrite, &|n| pb.inc(n as u64))?;
    pb.finish_and_clear();
    if let Some(note) = claim.note(&c.out).filter(|_| !c.quiet) {
        eprintln!("rockfrag: {note}");
    }
    writeln!(
        std::io::stdout(),
        "{} bridges x {} fields ({} correlation nodes) in {:.1} s; wrote {} in {}",
        s.inventory.bridges.len(),
        req.fields,
        s.nodes.len(),
        t0.elapsed().as_secs_f64(),
        files.join(", "),
        c.out.display()
    )?;
    for note in &s.inventory.assumed {
        writeln!(std::io::stdout(), "assumed: {note}")?;
    }
    writeln!(std::io::stdout(), "{}", headline(&c.out.join("summary.json"))?)?;
    Ok(ExitCode::SUCCESS)
}

fn risk(a: RiskArgs) -> Result<ExitCode> {
    let c = &a.common;
    let req = request_of(c, None, false)?;
    let t0 = std::time::Instant::now();
    let pb = bar(c.quiet, 0);
    let (r, files) = request::run_risk(&req, &a.ruptures, &c.out, c.overwrite, &|n| pb.inc(n as u64))?;
    pb.finish_and_clear();
    writeln!(
        std::io::stdout(),
        "{} ruptures in {:.1} s; wrote {} files in {}",
        r.ruptures.len(),
        t0.elapsed().as_secs_f64(),
        files.len(),
        c.out.display()
    )?;
    let h = r.headline_state;
    for (k, name) in r.systems.iter().enumerate() {
        let eal = r.expected_annual_loss[k].map(|l| format!(", expected annual loss {l:.4e}")).unwrap_or_default();
        writeln!(
            std::io::stdout(),
            "{name}: {:.4} bridges per year at or beyond {}{eal}",
            r.annual_bridges_at_or_beyond[k][h],
            r.limit_states[h]
        )?;
    }
    Ok(ExitCode::SUCCESS)
}
