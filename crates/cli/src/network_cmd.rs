//! `rockfrag portfolio fragility`, `optimise` and `assess` (`rockfrag_network`, issue 40).
use anyhow::{Context, Result};
use rockfrag_network::request::{FragilityRequest, OptimiseRequest};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag portfolio fragility`.
#[derive(Debug, clap::Args)]
pub struct FragilityArgs {
    /// Inventory CSV (id,lon,lat[,vs30_m_s][,replacement_cost] and what is known: yearBuilt, mainSpans, length_LENG, deck_width_m, column_shape, column_width_m, column_depth_m, column_height_m, columns_per_bent).
    #[arg(long)]
    inventory: PathBuf,
    /// HAZUS table of the bridges outside the class (default: the embedded HAZUS-MH 2.1 rows, crates/network/data/hazus_bridge_classes.csv).
    #[arg(long)]
    hazus: Option<PathBuf>,
    /// Rated ruptures CSV for each bridge's PGV hazard (the cost-optimal alpha); default: the study's example hazard curve.
    #[arg(long)]
    ruptures: Option<PathBuf>,
    /// Ground-motion model of the hazard curves: bssa14 or ask14.
    #[arg(long, default_value = "bssa14")]
    gmm: String,
    /// Samples per in-class bridge (M), each from the population's distributions where the inventory says nothing.
    #[arg(long, default_value_t = 20)]
    samples: usize,
    /// Seed of the samples (bridge i draws from stream i).
    #[arg(long, default_value_t = 2024)]
    seed: u64,
    /// The alpha sweep FROM:TO:N (pi/30:pi/8:8) or one angle.
    #[arg(long, default_value = "pi/30:pi/8:8")]
    alphas: String,
    /// The surrogates: a built-in model set (study, study-stepwise, paper-as-printed, paper-corrected) or a RON file.
    #[arg(long, default_value = "study")]
    models: String,
    /// Each sample's w_n: scaled (the cracked column's times 1.068, fast) or calibrated (a fibre pushover per sample).
    #[arg(long, default_value = "scaled")]
    column: String,
    /// The class: built before this year (and two or three spans).
    #[arg(long, default_value_t = 1971)]
    before_year: i32,
    /// Decision tolerance (the study's).
    #[arg(long, default_value_t = 0.01)]
    tolerance: f64,
    /// V_s30 of every bridge (m/s), for an inventory without a vs30_m_s column.
    #[arg(long)]
    vs30: Option<f64>,
    /// Output directory.
    #[arg(long, default_value = "rockfrag-network")]
    out: PathBuf,
    /// Replace another run's results in --out.
    #[arg(long)]
    overwrite: bool,
}

/// Arguments of `rockfrag portfolio optimise`.
#[derive(Debug, clap::Args)]
pub struct OptimiseArgs {
    /// Inventory with its taxonomies (inventory.csv of `portfolio fragility`).
    #[arg(long)]
    inventory: PathBuf,
    /// Fragility files (fragility.xml of `portfolio fragility`, or a merged one); repeat for several.
    #[arg(long, required = true)]
    fragility: Vec<PathBuf>,
    /// designs.csv of `portfolio fragility`.
    #[arg(long)]
    designs: PathBuf,
    /// Rated ruptures CSV: rupture,annual_rate[,name].
    #[arg(long)]
    ruptures: PathBuf,
    /// Budgets, comma-separated (e.g. 0.5e9,1e9,2e9).
    #[arg(long, value_delimiter = ',', required = true, allow_hyphen_values = true)]
    budget: Vec<f64>,
    /// Objective: eal, ds3_mean or ds3_q90.
    #[arg(long, default_value = "eal")]
    objective: String,
    /// Retrofit cost: column (the inventory's retrofit_cost), deck:COST_PER_M2 or footing:COST_PER_M3.
    #[arg(long, default_value = "deck:800")]
    cost_model: String,
    /// Ground-motion fields per rupture (the same for every choice).
    #[arg(long, default_value_t = 10_000)]
    fields: usize,
    /// Seed of the fields.
    #[arg(long, default_value_t = 42)]
    seed: u64,
    /// Ground-motion model: bssa14 or ask14.
    #[arg(long, default_value = "bssa14")]
    gmm: String,
    /// Interest rate of OpenQuake's benefit-cost ratio, 1/yr.
    #[arg(long, default_value_t = 0.03)]
    interest_rate: f64,
    /// Asset life of OpenQuake's benefit-cost ratio, years.
    #[arg(long, default_value_t = 50.0)]
    asset_life: f64,
    /// An earlier optimise directory whose choice this one is compared with (how much the choice moved).
    #[arg(long)]
    compare: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "rockfrag-optimise")]
    out: PathBuf,
    /// Replace another run's results in --out.
    #[arg(long)]
    overwrite: bool,
}

/// Arguments of `rockfrag portfolio assess`.
#[derive(Debug, clap::Args)]
pub struct NetworkAssessArgs {
    /// The `portfolio fragility` directory of the bridges.
    #[arg(long, required_unless_present = "merge")]
    design: Option<PathBuf>,
    /// The bridges: chosen.csv of `optimise` (its largest budget) or any CSV with an id column.
    #[arg(long, required_unless_present = "merge")]
    bridges: Option<PathBuf>,
    /// hyperqueue or slurm.
    #[arg(long, required_unless_present = "merge")]
    plan: Option<String>,
    /// Plan directory.
    #[arg(long, default_value = "rockfrag-network-assess")]
    out: PathBuf,
    /// Merge a finished plan's assessments into DIR/fragility.xml instead of planning.
    #[arg(long, conflicts_with_all = ["design", "bridges", "plan"])]
    merge: Option<PathBuf>,
    /// The options of each `rockfrag assess` (after --), e.g. -- --records 20 --stripes pgv:0.2:1.5:4.
    #[arg(last = true)]
    assess_args: Vec<String>,
}

pub fn fragility(a: FragilityArgs) -> Result<ExitCode> {
    let req = FragilityRequest {
        inventory: a.inventory,
        hazus: a.hazus,
        ruptures: a.ruptures,
        gmm: a.gmm,
        samples: a.samples,
        seed: a.seed,
        alphas: rockfrag_study::assess::spec::parse_alphas(&a.alphas)?,
        models: a.models,
        column: a.column,
        before_year: a.before_year,
        tolerance: a.tolerance,
        vs30_m_s: a.vs30,
    };
    let t0 = std::time::Instant::now();
    let (d, files) = req.run_into(&a.out, a.overwrite)?;
    let inc = d.bridges.iter().filter(|b| b.in_class).count();
    let with = d.bridges.iter().filter(|b| b.cost_optimal_alpha.is_some()).count();
    let mut out = std::io::stdout();
    writeln!(
        out,
        "{} bridges ({} in the class, {} of them with an admissible alpha) x {} samples in {:.1} s; wrote {} in {}",
        d.bridges.len(),
        inc,
        with,
        d.options.samples,
        t0.elapsed().as_secs_f64(),
        files.join(", "),
        a.out.display()
    )?;
    Ok(ExitCode::SUCCESS)
}

pub fn optimise(a: OptimiseArgs) -> Result<ExitCode> {
    let req = OptimiseRequest {
        inventory: a.inventory,
        fragility: a.fragility,
        designs: a.designs,
        ruptures: a.ruptures,
        budgets: a.budget,
        objective: a.objective,
        cost_model: a.cost_model,
        fields: a.fields,
        seed: a.seed,
        gmm: a.gmm,
        interest_rate: a.interest_rate,
        asset_life_years: a.asset_life,
        compare: a.compare,
    };
    let (ans, files, moved) = req.run_into(&a.out, a.overwrite)?;
    let mut out = std::io::stdout();
    for b in &ans.budgets {
        writeln!(out, "{}", rockfrag_network::optimise::output::headline(&ans, b))?;
    }
    for (budget, kept, added, removed) in moved {
        writeln!(
            out,
            "against the earlier choice, with {budget:?}: {kept} bridges stay, {added} added, {removed} dropped"
        )?;
    }
    writeln!(out, "wrote {} in {}", files.join(", "), a.out.display())?;
    Ok(ExitCode::SUCCESS)
}

pub fn assess(a: NetworkAssessArgs) -> Result<ExitCode> {
    let mut out = std::io::stdout();
    if let Some(dir) = &a.merge {
        let r = rockfrag_network::cluster::merge(dir)?;
        let ids: std::collections::BTreeSet<&str> = r.iter().map(|x| x.id.as_str()).collect();
        writeln!(
            out,
            "merged {} directly simulated functions of {} bridges into {}; merged.csv gives each median against the surrogate's",
            r.len(),
            ids.len(),
            dir.join("fragility.xml").display()
        )?;
        return Ok(ExitCode::SUCCESS);
    }
    let design = a.design.context("--design DIR is needed")?;
    let ids = rockfrag_network::cluster::read_bridges(&a.bridges.context("--bridges FILE is needed")?)?;
    let exe = std::env::current_exe()?;
    let msg = rockfrag_network::cluster::write_plan(
        &design,
        &ids,
        &a.plan.context("--plan hyperqueue|slurm is needed")?,
        &a.assess_args,
        &a.out,
        &exe,
    )?;
    writeln!(out, "{} bridges planned in {}; {msg}", ids.len(), a.out.display())?;
    Ok(ExitCode::SUCCESS)
}
