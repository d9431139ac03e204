//! `rockfrag assess`: direct multiple-stripe analysis of one bridge across slenderness
//! (`rockfrag_study::assess`), its files and report (`rockfrag_report::assess`).
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rockfrag_study::assess::{self, bridge, options};
use rockfrag_study::config::{AsBuiltModel, FibreIntegration, Stripes};
use rockfrag_study::{motion_set, outputs};
use std::path::PathBuf;
use std::process::ExitCode;

fn parse_motions(s: &str) -> Result<motion_set::MotionSource, String> {
    motion_set::MotionSource::from_flag(s).map_err(|e| e.to_string())
}

fn parse_stripes(s: &str) -> Result<Stripes, String> {
    Stripes::parse(s).map_err(|e| e.to_string())
}

fn parse_integration(s: &str) -> Result<FibreIntegration, String> {
    match s {
        "hinge" => Ok(FibreIntegration::HingeRadau),
        _ => match s.strip_prefix("lobatto:").map(str::parse::<usize>) {
            Some(Ok(n)) if (3..=7).contains(&n) => Ok(FibreIntegration::Lobatto(n)),
            _ => Err(format!("{s:?}: `hinge` or `lobatto:N` with N from 3 to 7")),
        },
    }
}

fn parse_asbuilt(s: &str) -> Result<AsBuiltModel, String> {
    match s {
        "fibre" => Ok(AsBuiltModel::Fibre),
        "sdof" => Ok(AsBuiltModel::Sdof),
        _ => Err(format!("{s:?}: `fibre` or `sdof`")),
    }
}

/// Arguments of `rockfrag assess`.
#[derive(Debug, clap::Args)]
pub struct AssessArgs {
    /// The bridge: `fig21` (the paper's sample bridge), `population:ID` (a bridge of the
    /// default population, or of --population) or a RON bridge file (name, column
    /// (a ColumnSection), column_height_m, he_m, deck_mass_kg, zeta, footing: Massless,
    /// Block(height_m, unit_weight_kn_m3) or Given(mass_kg, inertia_kg_m2, height_m)).
    #[arg(long, default_value = "fig21")]
    bridge: String,
    /// Population RON file for `population:ID`.
    #[arg(long)]
    population: Option<PathBuf>,
    /// Motion set: paper-like, fema-p695, or a folder of AT2 files.
    #[arg(long, default_value = "fema-p695", value_parser = parse_motions)]
    motions: motion_set::MotionSource,
    /// Use N records of the set, evenly spaced (default: all).
    #[arg(long)]
    records: Option<usize>,
    /// Stripes IM:FROM:TO:N (N levels log-spaced; IM pgv in m/s, sa1 or satn in g).
    #[arg(long, default_value = "pgv:0.1:2.0:10", value_parser = parse_stripes)]
    stripes: Stripes,
    /// Smallest scale factor analysed.
    #[arg(long, default_value_t = 0.2)]
    scale_min: f64,
    /// Largest scale factor analysed.
    #[arg(long, default_value_t = 5.0)]
    scale_max: f64,
    /// The slenderness sweep FROM:TO:N (ends as numbers in rad or pi/N), in (0, pi/4).
    #[arg(long, default_value = "pi/30:pi/8:8")]
    alphas: String,
    /// Impact rule: contact, rigid, udot or all (the first of all gives the main results).
    #[arg(long, default_value = "contact")]
    impact_rule: String,
    /// As-built column: fibre or sdof.
    #[arg(long, default_value = "fibre", value_parser = parse_asbuilt)]
    asbuilt: AsBuiltModel,
    /// The fibre column's integration: hinge (plastic-hinge integration at the base,
    /// mesh-objective) or lobatto:N (Gauss-Lobatto with N points, OpenSees' default).
    #[arg(long, default_value = "hinge", value_parser = parse_integration)]
    integration: FibreIntegration,
    /// The study's models beside the direct curves (a models.ron or a built-in name).
    #[arg(long)]
    models: Option<String>,
    /// Hazard curve CSV (im,annual_rate in the stripes' unit) or `example` (PGV).
    #[arg(long, default_value = "example")]
    hazard: String,
    /// Bootstrap replicates (records resampled); 0 for none.
    #[arg(long, default_value_t = 500)]
    bootstrap: usize,
    /// Seed of the bootstrap.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The paper's massless footing instead of the bridge's own.
    #[arg(long)]
    massless_footing: bool,
    /// Export the fragilities: nrml (fragility.xml) and/or pelicun (fragility_pelicun.csv).
    #[arg(long, value_delimiter = ',')]
    export: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = "rockfrag-assess")]
    out: PathBuf,
    /// Print decision.json.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

pub fn assess_cmd(a: AssessArgs) -> Result<ExitCode> {
    // Everything is checked before any analysis or file.
    let mut stripes = a.stripes.clone();
    stripes.scale_min = a.scale_min;
    stripes.scale_max = a.scale_max;
    stripes.validate()?;
    let exports: Vec<options::Export> = a.export.iter().map(|s| s.parse()).collect::<Result<_, _>>()?;
    let opts = options::AssessOptions {
        hazard: options::parse_hazard(&a.hazard, stripes.im)?,
        stripes,
        alphas: options::parse_alphas(&a.alphas)?,
        rules: options::parse_rules(&a.impact_rule)?,
        asbuilt: a.asbuilt,
        integration: a.integration,
        bootstrap: a.bootstrap,
        seed: a.seed,
        exports: exports.clone(),
        massless_footing: a.massless_footing,
        ..options::AssessOptions::with_defaults()
    };
    opts.validate()?;
    if a.records == Some(0) {
        anyhow::bail!("--records 0: at least one record");
    }
    let models = a.models.as_deref().map(outputs::load_models).transpose()?;
    let population = match &a.population {
        Some(p) => {
            let t = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            Some(rockfrag_sampling::PopulationConfig::from_ron(&t, &p.display().to_string())?)
        }
        None => None,
    };
    let spec = bridge::parse_bridge(&a.bridge, population.as_ref())?;
    let b = spec.prepare()?;
    let d = rockfrag_study::StudyConfig::default_study();
    let n_motions = d.n_bridges * d.motions_per_bridge;
    let n_distinct = d.scale_groups.first().map(|g| g.count).unwrap_or(n_motions);
    let set = motion_set::build(&a.motions, n_distinct, n_motions)?;
    let (records, ims) = assess::pick_records(set.records, set.ims, a.records);
    let tasks = (records.len() * opts.stripes.levels.len()) as u64;
    let pb = if a.quiet {
        ProgressBar::hidden()
    } else {
        let pb = ProgressBar::with_draw_target(Some(tasks), ProgressDrawTarget::stderr());
        pb.set_style(ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} records x levels, {eta} left")?);
        pb.set_message(format!("assess {}", b.spec.name));
        pb
    };
    let tick = || pb.inc(1);
    let res = assess::assess(b, &a.motions.label(), &records, &ims, &opts, models.as_ref(), &tick)?;
    pb.finish_and_clear();
    let mut files = assess::output::write(&res, &a.out, &exports)?;
    files.extend(rockfrag_report::assess::write(&res, &a.out)?);
    if a.json {
        let text = std::fs::read_to_string(a.out.join("decision.json"))?;
        print!("{text}");
    } else {
        eprintln!(
            "rockfrag: {} rocking and {} as-built analyses in {:.1} s; {} written to {}",
            res.analyses.0,
            res.analyses.1,
            res.analyses_s,
            files.join(", "),
            a.out.display()
        );
        let d = &res.decisions[0];
        eprintln!("rockfrag: admissible alpha: {}", rockfrag_report::assess::range_text(&d.admissible));
    }
    Ok(ExitCode::SUCCESS)
}
