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
    run::write_atomic(&out.join("models.ron"), &a.learned.stepwise.to_ron())?;
    run::write_atomic(&out.join("models_paper_form.ron"), &a.learned.paper_form.to_ron())?;
    for (r, al) in &a.others {
        run::write_atomic(&out.join(format!("models_paper_form_{}.ron", r.as_str())), &al.paper_form.to_ron())?;
    }
    run::write_atomic(&out.join("fragility.csv"), &a.fragility_csv)?;
    run::write_atomic(&out.join("decision.csv"), &analysis::decision::decision_csv(&a.results.decision))?;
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
