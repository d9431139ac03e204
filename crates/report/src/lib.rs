//! `rockfrag-report`: the last stage of a study, and nothing else: it draws the figures
//! of an analysis ([`figures`], hand-written SVG in [`plot`]) and renders `report.md`
//! from the study's results through the section templates ([`render`]), and
//! `report.html` from that markdown ([`html`]: one self-contained page). It reads no
//! cases table and runs no analysis: `rockfrag_study::Study` computes the
//! [`rockfrag_study::Analysis`] and calls [`Report`], the [`rockfrag_study::Renderer`]
//! this crate implements. Every file is written through a temporary name and a rename.
//!
//! ```no_run
//! use rockfrag_study::{NoProgress, Study, StudyConfig, StudyOptions};
//! let mut cfg = StudyConfig::default_study();
//! cfg.n_bridges = 40;
//! let study = Study::new(cfg);
//! study.run("my-study".as_ref(), StudyOptions::default(), &rockfrag_report::Report, &NoProgress)?;
//! # Ok::<(), rockfrag_study::StudyError>(())
//! ```

pub mod assess;
pub mod figures;
pub mod html;
pub mod layout;
pub mod plot;
pub mod render;

use rockfrag_fragility::Capacities;
use rockfrag_study::analysis::{Analysis, Curves};
use rockfrag_study::io::write_atomic;
use rockfrag_study::pipeline::StageTimes;
use rockfrag_study::{StudyConfig, StudyError, StudyResults};
use std::path::Path;
use std::time::Instant;

/// Errors of the report: writing a figure or the report (the study's I/O errors), or a
/// template.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// Writing a file.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// A template failed to render.
    #[error(transparent)]
    Render(#[from] render::RenderError),
}

impl From<ReportError> for StudyError {
    fn from(e: ReportError) -> StudyError {
        match e {
            ReportError::Study(s) => s,
            other => rockfrag_study::pipeline::render_error(other),
        }
    }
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
    /// The decision's figures.
    pub decision: figures::DecisionFigures,
    /// The direct check's figures (Fig. 25).
    pub direct: Vec<DirectFigure>,
    /// The held-out validation's reliability diagrams (Fig. 26; empty without one).
    pub validation: Vec<DirectFigure>,
}

/// A figure of the direct check.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DirectFigure {
    /// File name.
    pub file: String,
    /// Caption.
    pub caption: String,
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
        direct: match &a.direct {
            Some(d) => assess::study_figures(d, out)?
                .into_iter()
                .map(|(file, caption)| DirectFigure { file, caption })
                .collect(),
            None => Vec::new(),
        },
        validation: match &a.results.validation {
            Some(v) => {
                figures::validation(out, v)?.into_iter().map(|(file, caption)| DirectFigure { file, caption }).collect()
            }
            None => Vec::new(),
        },
    })
}

/// Renders `report.md` into `out` from the results and the figures' file names, and
/// `report.html` from the same markdown with the figures of `out` inline ([`html`]).
pub fn write_report(results: &StudyResults, figs: &FigureFiles, out: &Path) -> Result<()> {
    let md = render::render("report.md.j2", results, figs)?;
    write_atomic(&out.join("report.md"), &md)?;
    let page = html::report_html(&md, out).map_err(StudyError::from)?;
    write_atomic(&out.join("report.html"), &page)?;
    Ok(())
}

/// `rockfrag validate`'s report: the held-out validation's figures (Fig. 26) and
/// `report.md` / `report.html` of its section alone, into `out`.
pub fn write_validation_report(v: &rockfrag_study::validation::ValidationResults, out: &Path) -> Result<()> {
    let figs: Vec<DirectFigure> =
        figures::validation(out, v)?.into_iter().map(|(file, caption)| DirectFigure { file, caption }).collect();
    #[derive(serde::Serialize)]
    struct Results<'a> {
        validation: &'a rockfrag_study::validation::ValidationResults,
    }
    #[derive(serde::Serialize)]
    struct Figs {
        validation: Vec<DirectFigure>,
    }
    let md = render::render_value("validation.md.j2", &Results { validation: v }, &Figs { validation: figs })?;
    let md = format!("# rockfrag validate\n{md}");
    write_atomic(&out.join("report.md"), &md)?;
    let page = html::report_html(&md, out).map_err(StudyError::from)?;
    write_atomic(&out.join("report.html"), &page)?;
    Ok(())
}

/// The report of a study: the figures, then `report.md`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Report;

impl rockfrag_study::Renderer for Report {
    fn render(&self, cfg: &StudyConfig, a: &Analysis, out: &Path) -> rockfrag_study::Result<StageTimes> {
        let t = Instant::now();
        let figs = draw_figures(out, a, cfg)?;
        let times = vec![("figures", t.elapsed().as_secs_f64())];
        write_report(&a.results, &figs, out)?;
        Ok(times)
    }
}
