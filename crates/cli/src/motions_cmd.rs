//! `rockfrag ims` and `rockfrag spectrum`.
use anyhow::{Context, Result};
use rockfrag_motions::{
    ImOptions, IntensityMeasures, Record, ResponseSpectrum, SeriesUnit, SpectrumGrid, embedded_suite, parse_plain,
    read_record,
};
use rockfrag_study::outputs::{ims_table_csv, ims_table_json};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag ims`.
#[derive(Debug, clap::Args)]
pub struct ImsArgs {
    /// AT2 files (optionally .gz); none: the embedded FEMA P695 suite.
    files: Vec<PathBuf>,
    /// Acceleration threshold of CAV_2 and the exceedance time, in g.
    #[arg(long, default_value_t = 0.1)]
    threshold_g: f64,
    /// Print a JSON array of objects.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Print CSV (the default).
    #[arg(long)]
    csv: bool,
    /// Read the files as plain text (one value a line, or `time value` columns) sampled
    /// at this step, s, instead of PEER files.
    #[arg(long)]
    dt: Option<f64>,
    /// Unit of plain-text values: g, m/s2, cm/s2 (with --dt).
    #[arg(long, default_value = "g", requires = "dt", value_parser = parse_unit)]
    units: SeriesUnit,
}

fn parse_unit(s: &str) -> Result<SeriesUnit, String> {
    SeriesUnit::parse(s).ok_or_else(|| format!("unknown unit {s:?} (g, m/s2 or cm/s2)"))
}

/// Reads a PEER record, or a plain-text one when `dt` is given.
pub fn load(path: &std::path::Path, dt: Option<f64>, unit: SeriesUnit) -> Result<Record> {
    match dt {
        None => Ok(read_record(path)?),
        Some(dt) => {
            let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
            Ok(parse_plain(&text, &path.display().to_string(), dt, unit)?)
        }
    }
}

/// Arguments of `rockfrag spectrum`.
#[derive(Debug, clap::Args)]
pub struct SpectrumArgs {
    /// The AT2 file.
    file: PathBuf,
    /// Damping ratio.
    #[arg(long, default_value_t = 0.05)]
    damping: f64,
    /// Print CSV (the default and only format).
    #[arg(long)]
    csv: bool,
}

pub fn ims(a: ImsArgs) -> Result<ExitCode> {
    let opts = ImOptions { threshold_g: a.threshold_g, ..ImOptions::default() };
    let mut rows: Vec<(String, IntensityMeasures)> = Vec::new();
    let mut failed = false;
    if a.files.is_empty() {
        for r in embedded_suite().context("decoding the embedded suite")? {
            rows.push((r.record.name.clone(), IntensityMeasures::compute(&r.record, &opts)?));
        }
    } else {
        for f in &a.files {
            match load(f, a.dt, a.units).and_then(|r| Ok(IntensityMeasures::compute(&r, &opts)?)) {
                Ok(m) => rows.push((f.display().to_string(), m)),
                Err(e) => {
                    // Plain text needs its time step: say so for a file that is not AT2.
                    let at2 = f.to_string_lossy().to_ascii_lowercase();
                    let hint = if a.dt.is_none() && !(at2.ends_with(".at2") || at2.ends_with(".at2.gz")) {
                        " (a plain text file of accelerations needs --dt SECONDS, and --units g|cm/s2|m/s2)"
                    } else {
                        ""
                    };
                    eprintln!("rockfrag: {e:#}{hint}");
                    failed = true;
                }
            }
        }
    }
    // Nothing read: no table at all (not a header over no rows).
    if rows.is_empty() && failed {
        return Ok(ExitCode::FAILURE);
    }
    let text = if a.json {
        format!("{}\n", serde_json::to_string_pretty(&ims_table_json(&rows))?)
    } else {
        ims_table_csv(&rows)?
    };
    std::io::stdout().lock().write_all(text.as_bytes())?;
    Ok(if failed { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}

pub fn spectrum(a: SpectrumArgs) -> Result<ExitCode> {
    let rec: Record = read_record(&a.file)?;
    let grid = SpectrumGrid::new(SpectrumGrid::study_default().periods_s().to_vec(), a.damping)?;
    let s = ResponseSpectrum::compute(&rec, &grid);
    std::io::stdout().lock().write_all(rockfrag_study::outputs::spectrum_csv(&s)?.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}
