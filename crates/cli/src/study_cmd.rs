//! `rockfrag study` and `rockfrag merge`: argument parsing, the progress bar and
//! printing around `rockfrag-study` (stages 1-4) and `rockfrag-report` (stages 5-7).
use crate::progress::Bar;
use anyhow::{Context, Result};
use rockfrag_report::Report;
use rockfrag_study::config::{self, StudyConfig};
use rockfrag_study::plan::{self, PlanOptions};
use rockfrag_study::run::{RunOptions, Shard, StoreOutcome};
use rockfrag_study::table::Format;
use rockfrag_study::{Study, StudyOptions, motion_set};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// `K/N` of `--shard`, checked before any work.
fn parse_shard(s: &str) -> Result<Shard, String> {
    Shard::parse(s).map_err(|e| e.to_string())
}

/// `--motions`: a set's name or an existing folder, checked before any work.
fn parse_motions(s: &str) -> Result<motion_set::MotionSource, String> {
    motion_set::MotionSource::from_flag(s).map_err(|e| e.to_string())
}

/// `IM:FROM:TO:N` of `--stripes`, checked before any work.
fn parse_stripes(s: &str) -> Result<config::Stripes, String> {
    config::Stripes::parse(s).map_err(|e| e.to_string())
}

/// Arguments of `rockfrag study`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// Study configuration (RON); default: the paper's study.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "rockfrag-study")]
    out: PathBuf,
    /// Skip the cases already in DIR/cases.partial.csv.
    #[arg(long)]
    resume: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Record failed analyses in the cases table and go on.
    #[arg(long)]
    keep_going: bool,
    /// Repeat the rocking analyses under all three impact rules (on by default in the
    /// default configuration).
    #[arg(long)]
    compare_impact_rules: bool,
    /// Print the embedded default configuration and exit.
    #[arg(long)]
    print_default_config: bool,
    /// Stop after the cases table (no learning, no report).
    #[arg(long)]
    cases_only: bool,
    /// Motion set, overriding the configuration: paper-like, fema-p695, or a folder of
    /// AT2 files.
    #[arg(long, value_parser = parse_motions)]
    motions: Option<motion_set::MotionSource>,
    /// Replace a study of another configuration in --out (refused otherwise, naming the
    /// keys that differ).
    #[arg(long)]
    overwrite: bool,
    /// Rerun the stepwise selection in every bootstrap replicate.
    #[arg(long)]
    bootstrap_reselect: bool,
    /// Check every model set against direct simulation on held-out bridges (the
    /// configuration's `validation`, or its default: 12 bridges), into the report's
    /// "The surrogates against direct simulation on held-out bridges".
    #[arg(long)]
    validate: bool,
    /// A multiple-stripe study, IM:FROM:TO:N with IM pgv, satn or sa1 and N levels evenly
    /// spaced in ln IM, e.g. pgv:0.05:2.0:12 (overrides the configuration's `stripes`).
    #[arg(long, value_parser = parse_stripes)]
    stripes: Option<config::Stripes>,
    /// Run only shard K of N (0 <= K < N: the cases whose id is K modulo N) and write
    /// DIR/shards/K-of-N.csv; `rockfrag merge DIR` joins the shards.
    #[arg(long, conflicts_with = "plan", value_parser = parse_shard)]
    shard: Option<Shard>,
    /// Write a ready submission script for a distributed engine into DIR/plan and exit:
    /// hyperqueue (Python API or the hq command line) or slurm (a job array and a
    /// dependent merge job).
    #[arg(long, requires = "shards")]
    plan: Option<plan::Engine>,
    /// Number of shards of the plan.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    shards: Option<u64>,
    /// Format of the cases table: csv (the default), or parquet (cases.parquet beside
    /// cases.csv; the `parquet` feature, on by default).
    #[arg(long, default_value = "csv")]
    format: Format,
    /// Build and store the motion set (DIR/motion_set.bin.gz and motions.csv) and exit:
    /// the step a distributed plan runs once before its shard array.
    #[arg(long, conflicts_with_all = ["plan", "shard", "cases_only"])]
    motions_only: bool,
    /// CPUs per shard task of the plan (threads of each `rockfrag study --shard`).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    cpus_per_task: u64,
}

/// Runs the study.
pub fn study(a: StudyArgs) -> Result<ExitCode> {
    if a.print_default_config {
        print!("{}", config::DEFAULT_STUDY_RON);
        return Ok(ExitCode::SUCCESS);
    }
    let mut cfg = StudyConfig::load(a.config.as_deref())?;
    if a.compare_impact_rules {
        cfg.compare_impact_rules = true;
    }
    if a.bootstrap_reselect {
        cfg.bootstrap_reselect = true;
    }
    if a.validate && cfg.validation.is_none() {
        cfg.validation = Some(rockfrag_study::validation::Validation::default());
    }
    if let Some(st) = &a.stripes {
        cfg.stripes = Some(st.clone());
    }
    if let Some(m) = &a.motions {
        cfg.records_dir = None;
        cfg.motions = m.clone();
    }
    let opts = RunOptions { resume: a.resume, keep_going: a.keep_going };
    let bar = Bar::new(a.quiet);
    let study = Study::new(cfg).overwrite(a.overwrite);
    if a.motions_only {
        let t = Instant::now();
        let inp = study.build_motions(&a.out)?;
        if !a.quiet {
            eprintln!("{}", store_line(inp.motion_store.as_ref(), &a.out, inp.motion_set_s, t.elapsed().as_secs_f64()));
        }
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(engine) = a.plan {
        let plan = PlanOptions {
            exe: std::env::current_exe().context("locating the rockfrag executable")?,
            engine,
            shards: a.shards.unwrap_or(1) as usize,
            cpus: a.cpus_per_task as usize,
            keep_going: a.keep_going,
            cases_only: a.cases_only,
        };
        print!("{}", study.plan(&a.out, &plan)?);
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(shard) = a.shard {
        let t_all = Instant::now();
        let done = study.run_shard(&a.out, shard, opts, &bar)?;
        if !a.quiet {
            eprintln!(
                "shard {} of {}: {} cases in {} ({:.1} s)",
                shard.index,
                shard.count,
                done.cases,
                done.csv_path.display(),
                t_all.elapsed().as_secs_f64()
            );
        }
        return Ok(ExitCode::SUCCESS);
    }
    let run_opts =
        StudyOptions { resume: a.resume, keep_going: a.keep_going, cases_only: a.cases_only, format: a.format };
    let done = study.run(&a.out, run_opts, &Report, &bar)?;
    if !a.quiet {
        eprintln!("{}", store_line(done.motion_store.as_ref(), &a.out, done.motion_set_s, done.prepare_s));
    }
    if done.failures > 0 {
        eprintln!("rockfrag: {} cases failed; see the status column of cases.csv", done.failures);
    }
    if !a.quiet && !a.cases_only {
        eprintln!("study written to {} in {:.1} s", a.out.display(), done.wall_s);
    }
    if let Some(ans) = &done.answer {
        println!("{}", ans.line());
    }
    Ok(ExitCode::SUCCESS)
}

/// What became of the stored motion set, for the terminal.
fn store_line(o: Option<&StoreOutcome>, out: &std::path::Path, motion_s: f64, secs: f64) -> String {
    let what = StoreOutcome::describe(o, out);
    format!("{what} in {motion_s:.2} s; population, motions and design in {secs:.1} s")
}

/// Arguments of `rockfrag merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The study directory (with study_config.ron and shards/).
    dir: PathBuf,
    /// Stop after cases.csv (no learning, no report).
    #[arg(long)]
    cases_only: bool,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
    /// Format of the cases table: csv (the default) or parquet (cases.parquet beside
    /// cases.csv; the `parquet` feature, on by default).
    #[arg(long, default_value = "csv")]
    format: Format,
}

/// Runs the merge, then (unless `--cases-only`) the learning stage and the report.
pub fn merge(a: MergeArgs) -> Result<ExitCode> {
    let t_all = Instant::now();
    let m = Study::merge(&a.dir, a.format)?;
    if !a.quiet {
        eprintln!(
            "merged {} shards, {} cases, into {}",
            m.shards,
            m.inputs.cases.len(),
            a.dir.join("cases.csv").display()
        );
    }
    if a.cases_only {
        return Ok(ExitCode::SUCCESS);
    }
    let times = vec![("population, motion set, design, record IMs, merge", t_all.elapsed().as_secs_f64())];
    let bar = Bar::new(a.quiet);
    let answer = Study::new(m.cfg).finish(&m.inputs, &a.dir, m.failures, &Report, times, t_all, &bar)?;
    if !a.quiet {
        eprintln!("study written to {} in {:.1} s", a.dir.display(), t_all.elapsed().as_secs_f64());
    }
    if let Some(ans) = &answer {
        println!("{}", ans.line());
    }
    Ok(ExitCode::SUCCESS)
}

/// Arguments of `rockfrag summary`.
#[derive(Debug, clap::Args)]
pub struct SummaryArgs {
    /// A finished study's directory (its summary.json and timings.json).
    dir: PathBuf,
    /// The motion set's label for the heading.
    #[arg(long, default_value = "the study's")]
    motions: String,
}

/// Prints the one-screen summary of a finished study (`rockfrag_study::screen`).
pub fn summary(a: SummaryArgs) -> Result<ExitCode> {
    print!("{}", rockfrag_study::screen::screen_of(&a.dir, &a.motions)?);
    Ok(ExitCode::SUCCESS)
}
