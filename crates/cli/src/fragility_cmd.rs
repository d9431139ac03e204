//! `rockfrag fragility`, `rockfrag design` and `rockfrag risk`
//! (`rockfrag_study::commands::case`), with the charts drawn here.
use anyhow::Result;
use rockfrag_report::plot::{curves_chart, design_chart, render_svg};
use rockfrag_study::commands::case::{DesignRequest, FragilityRequest, RiskRequest};
use rockfrag_study::io::write_atomic;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag fragility`.
#[derive(Debug, clap::Args)]
pub struct FragilityArgs {
    #[command(flatten)]
    req: FragilityRequest,
    /// Draw the curves into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// CSV output (the default and only format).
    #[arg(long)]
    csv: bool,
}

/// Arguments of `rockfrag design`.
#[derive(Debug, clap::Args)]
pub struct DesignArgs {
    #[command(flatten)]
    req: DesignRequest,
    /// Draw the sweep into this SVG file (without --json).
    #[arg(long)]
    svg: Option<PathBuf>,
    /// CSV output (the default without --json).
    #[arg(long)]
    csv: bool,
}

/// Arguments of `rockfrag risk`.
#[derive(Debug, clap::Args)]
pub struct RiskArgs {
    #[command(flatten)]
    req: RiskRequest,
    /// Print JSON (the only format).
    #[arg(long)]
    json: bool,
}

pub fn fragility(a: FragilityArgs) -> Result<ExitCode> {
    let c = a.req.run()?;
    if let Some(path) = a.svg.as_ref().filter(|_| !c.points.is_empty()) {
        write_atomic(path, render_svg(&curves_chart(&c.title, &c.points)))?;
    }
    crate::output::emit(c.printed)
}

pub fn design(a: DesignArgs) -> Result<ExitCode> {
    let s = a.req.run()?;
    if let Some(path) = a.svg.as_ref().filter(|_| !s.points.is_empty()) {
        write_atomic(path, render_svg(&design_chart(&s.models, &s.points, s.alpha_range_rad)))?;
    }
    crate::output::emit(s.printed)
}

pub fn risk(a: RiskArgs) -> Result<ExitCode> {
    crate::output::emit(a.req.run()?)
}
