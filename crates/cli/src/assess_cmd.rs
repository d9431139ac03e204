//! `rockfrag assess`: direct multiple-stripe analysis of one bridge across slenderness
//! (`rockfrag_study::assess`), its files and report (`rockfrag_report::assess`).
use anyhow::Result;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rockfrag_study::assess::request::AssessRequest;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag assess`.
#[derive(Debug, clap::Args)]
pub struct AssessArgs {
    /// The bridge: `fig21` (the paper's sample bridge), `population:ID` (a bridge of the
    /// default population, or of --population) or a RON bridge file (name, column (a
    /// section inline or a section file's path), column_height_m, he_m, deck_mass_kg,
    /// zeta, footing: Massless, Block(height_m: .., unit_weight_kn_m3: ..) or
    /// Given(mass_kg: .., inertia_kg_m2: .., height_m: ..)); see --print-default-bridge
    /// and examples/bridges/.
    #[arg(long, default_value = "fig21")]
    bridge: String,
    /// Population RON file for `population:ID`.
    #[arg(long)]
    population: Option<String>,
    /// Motion set: paper-like, fema-p695, or a folder of AT2 files.
    #[arg(long, default_value = "fema-p695")]
    motions: String,
    /// Use N records of the set, evenly spaced (default: all).
    #[arg(long)]
    records: Option<usize>,
    /// Stripes IM:FROM:TO:N (N levels log-spaced; IM pgv in m/s, sa1 or satn in g).
    #[arg(long, default_value = "pgv:0.1:2.0:10")]
    stripes: String,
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
    #[arg(long, default_value = "fibre")]
    asbuilt: String,
    /// The fibre column's integration: hinge (plastic-hinge integration at the base,
    /// mesh-objective) or lobatto:N (Gauss-Lobatto with N points, OpenSees' default).
    #[arg(long, default_value = "hinge")]
    integration: String,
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
    /// The decision's tolerance: a criterion fails only where P_rocking - P_as-built
    /// exceeds this absolute probability, read from the first to the last stripe.
    #[arg(long, default_value_t = rockfrag_fragility::DEFAULT_DECISION_TOLERANCE)]
    tolerance: f64,
    /// Export the fragilities: nrml (fragility.xml) and/or pelicun (fragility_pelicun.csv).
    #[arg(long, value_delimiter = ',')]
    export: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = "rockfrag-assess")]
    out: PathBuf,
    /// Replace another run's results in --out (refused otherwise, naming the options
    /// that differ); the earlier run's files are removed first.
    #[arg(long)]
    overwrite: bool,
    /// Print decision.json.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Print the Fig. 21 bridge as a bridge file to start from, and exit.
    #[arg(long)]
    print_default_bridge: bool,
    /// Make the bridge's plausibility warnings (axial load ratio, T_n) errors.
    #[arg(long)]
    strict: bool,
}

pub fn assess_cmd(a: AssessArgs) -> Result<ExitCode> {
    if a.print_default_bridge {
        print!("{}", rockfrag_study::assess::bridge_file::default_bridge_ron()?);
        return Ok(ExitCode::SUCCESS);
    }
    let req = AssessRequest {
        bridge: a.bridge,
        population: a.population,
        motions: a.motions,
        records: a.records,
        stripes: a.stripes,
        scale_min: a.scale_min,
        scale_max: a.scale_max,
        alphas: a.alphas,
        impact_rule: a.impact_rule,
        asbuilt: a.asbuilt,
        integration: a.integration,
        models: a.models,
        hazard: a.hazard,
        bootstrap: a.bootstrap,
        seed: a.seed,
        massless_footing: a.massless_footing,
        export: a.export,
        tolerance: a.tolerance,
        strict: a.strict,
    };
    // Everything is checked before any analysis or file.
    let p = req.prepare()?;
    for w in &p.warnings {
        eprintln!("rockfrag: warning: {w}");
    }
    let tasks = (p.records.len() * p.options.stripes.levels.len()) as u64;
    let pb = if a.quiet {
        ProgressBar::hidden()
    } else {
        let pb = ProgressBar::with_draw_target(Some(tasks), ProgressDrawTarget::stderr());
        pb.set_style(ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} records x levels, {eta} left")?);
        pb.set_message(format!("assess {}", p.bridge.spec.name));
        pb
    };
    let tick = || pb.inc(1);
    let run = req.run_into(p, &a.out, a.overwrite, &tick, &rockfrag_report::assess::write)?;
    pb.finish_and_clear();
    let (res, files) = (run.assessment, run.files);
    if let Some(note) = run.claim.note(&a.out).filter(|_| !a.quiet) {
        eprintln!("rockfrag: {note}");
    }
    if a.json {
        print!("{}", std::fs::read_to_string(a.out.join("decision.json"))?);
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
