//! `rockfrag-report`: the last stages of a study, from its cases table to the files a
//! reviewer reads. [`finish`] runs `rockfrag_study::analysis::analyse` (learning,
//! bootstrap and every analysis, gathered in one `StudyResults`), draws the figures
//! ([`figures`]), renders `report.md` from the results through the section templates
//! ([`render`]) and writes `summary.json` (a serialised part of the results),
//! `models*.ron`, `fragility.csv` and `timings.json`. Every file is written through a
//! temporary name and a rename.
//!
//! ```no_run
//! use rockfrag_study::{StudyConfig, NoProgress, run::{self, RunOptions, Shard}};
//! let mut cfg = StudyConfig::default_study();
//! cfg.n_bridges = 40;
//! let out = std::path::Path::new("my-study");
//! rockfrag_study::prepare_dir(&cfg, out, false)?;
//! let inputs = run::prepare(&cfg)?;
//! run::write_motions(out, &inputs)?;
//! let failed = run::run_cases(&cfg, &inputs, &out.join("cases.csv"), Shard::ALL,
//!                             RunOptions::default(), &NoProgress)?;
//! rockfrag_report::finish(&cfg, &inputs, out, failed, Vec::new(), std::time::Instant::now())?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod figures;
pub mod plot;
pub mod render;

use rockfrag_fragility::Capacities;
use rockfrag_study::analysis::{self, Analysis, Curves};
use rockfrag_study::fit::Table;
use rockfrag_study::{StudyConfig, run};
use std::path::Path;
use std::time::Instant;

/// Errors of the report: the study's (reading the cases, fitting, writing a file) and
/// the templates'.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The study failed (cases table, learning, an analysis, a file).
    #[error(transparent)]
    Study(#[from] rockfrag_study::StudyError),
    /// A template failed to render.
    #[error(transparent)]
    Render(#[from] render::RenderError),
    /// JSON output.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, ReportError>;

/// The file names of every figure, for the templates.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FigureFiles {
    /// Fig. 7.
    pub fig7: String,
    /// Figs. 10-21.
    #[serde(flatten)]
    pub main: figures::Figures,
    /// Fig. 22, one per damage state.
    pub fig22: Vec<String>,
    /// The decision: (criteria margins, rates and costs) against alpha.
    pub decision: (String, String),
}

/// Draws every figure of `a` into `out`.
pub fn draw_figures(out: &Path, a: &Analysis, cfg: &StudyConfig) -> Result<FigureFiles> {
    let caps = Capacities::default();
    let curves = Curves::new(a.pgvs.clone(), cfg.method(), &caps, &a.boot.paper_form);
    Ok(FigureFiles {
        fig7: figures::fig7(out, a)?,
        main: figures::figures(out, a, &curves)?,
        fig22: figures::fig22(out, a)?,
        decision: figures::decision(out, a)?,
    })
}

/// Stages 5-7 from `out/cases.csv`: learning, curves, figures, `report.md`,
/// `summary.json` and the model files. `times` are the earlier stages' wall times
/// (written to `timings.json` only: the report and the summary are byte-identical on
/// any number of threads).
pub fn finish(
    cfg: &StudyConfig,
    inp: &run::Inputs,
    out: &Path,
    failures: usize,
    mut times: Vec<(&'static str, f64)>,
    t_all: Instant,
) -> Result<()> {
    let table = Table::read_for_analysis(&out.join("cases.csv"))?;
    let (a, stage_times) = analysis::analyse(cfg, inp, table, failures)?;
    times.extend(stage_times);
    run::write_atomic(&out.join("models.ron"), a.learned.stepwise.to_ron())?;
    run::write_atomic(&out.join("models_paper_form.ron"), a.learned.paper_form.to_ron())?;
    for (r, al) in &a.others {
        run::write_atomic(&out.join(format!("models_paper_form_{}.ron", r.as_str())), al.paper_form.to_ron())?;
    }
    run::write_atomic(&out.join("fragility.csv"), &a.fragility_csv)?;
    run::write_atomic(&out.join("decision.csv"), analysis::decision::decision_csv(&a.results.decision))?;
    let t = Instant::now();
    let figs = draw_figures(out, &a, cfg)?;
    times.push(("figures", t.elapsed().as_secs_f64()));
    let md = render::render("report.md.j2", &a.results, &figs)?;
    run::write_atomic(&out.join("report.md"), &md)?;
    run::write_atomic(&out.join("summary.json"), &serde_json::to_string_pretty(&a.results.summary)?)?;
    let timings = serde_json::json!({
        "stage_seconds": times.iter().map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
        "wall_seconds": t_all.elapsed().as_secs_f64(),
        "threads": rayon::current_num_threads(),
    });
    run::write_atomic(&out.join("timings.json"), &serde_json::to_string_pretty(&timings)?)?;
    Ok(())
}

/// Options of a whole study run ([`run_study`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct RunStudyOptions {
    /// Skip the cases already in `cases.partial.csv`.
    pub resume: bool,
    /// Record failed analyses in the cases table and go on.
    pub keep_going: bool,
    /// Stop after the cases table (no learning, no report).
    pub cases_only: bool,
    /// The cases table's format (Parquet beside the CSV needs the `parquet` feature).
    pub format: rockfrag_study::parquet_out::Format,
}

/// What [`run_study`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyOutcome {
    /// Cases in the table.
    pub cases: usize,
    /// Analyses that failed (recorded in the status column with `keep_going`).
    pub failures: usize,
    /// Wall time, s.
    pub wall_s: f64,
    /// What became of the stored motion set.
    pub motion_store: Option<rockfrag_study::motion_store::StoreOutcome>,
    /// Wall time of the motion set, population and design stage, s.
    pub prepare_s: f64,
    /// Wall time of the motion set alone (built, or read from the store), s.
    pub motion_set_s: f64,
}

/// A whole study into `out`, as `rockfrag study --out DIR` runs it (not sharded): the
/// configuration, the population, motion set and design, `motions.csv`, every
/// time-history analysis into `cases.csv` and, unless `cases_only`, [`finish`]. Used by
/// the CLI and the Python package.
pub fn run_study(
    cfg: &StudyConfig,
    out: &Path,
    opts: RunStudyOptions,
    progress: &dyn rockfrag_study::Progress,
) -> Result<StudyOutcome> {
    use rockfrag_study::parquet_out::{self, Format};
    let t_all = Instant::now();
    if opts.format == Format::Parquet {
        parquet_out::ensure_available()?;
    }
    rockfrag_study::prepare_dir(cfg, out, false)?;
    let mut times: Vec<(&str, f64)> = Vec::new();
    let t = Instant::now();
    let inp = run::prepare_in(cfg, Some(out))?;
    run::write_motions(out, &inp)?;
    let prepare_s = t.elapsed().as_secs_f64();
    times.push(("population, motion set, design, record IMs", prepare_s));
    let t = Instant::now();
    let run_opts = run::RunOptions { resume: opts.resume, keep_going: opts.keep_going };
    let failures = run::run_cases(cfg, &inp, &out.join("cases.csv"), run::Shard::ALL, run_opts, progress)?;
    times.push(("time-history analyses (rocking under each rule, as-built)", t.elapsed().as_secs_f64()));
    if opts.format == Format::Parquet {
        parquet_out::write(&out.join("cases.csv"), &out.join("cases.parquet"))?;
    }
    if !opts.cases_only {
        finish(cfg, &inp, out, failures, times, t_all)?;
    }
    Ok(StudyOutcome {
        cases: inp.cases.len(),
        failures,
        wall_s: t_all.elapsed().as_secs_f64(),
        motion_store: inp.motion_store.clone(),
        prepare_s,
        motion_set_s: inp.motion_set_s,
    })
}
