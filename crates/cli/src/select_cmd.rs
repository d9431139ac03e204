//! `rockfrag select`: motions and scale factors from record pools to match a target IM
//! distribution or a target spectrum; prints (and writes) a design file that
//! `rockfrag study` accepts.
use anyhow::{Context, Result, bail};
use rockfrag_motions::gmm::{Gmm, conditional_spectrum};
use rockfrag_motions::select::{ImTarget, SelectOptions, SpectrumTarget};
use rockfrag_study::motion_files::load_pools;
use rockfrag_study::selection::{Target, select_design};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag select`.
#[derive(Debug, clap::Args)]
pub struct SelectArgs {
    /// Record pool: `fema-p695` (the embedded suite) or a directory of AT2 files (for
    /// example the output of `rockfrag synth`); repeatable.
    #[arg(long, required = true)]
    pool: Vec<String>,
    /// Target IM, a column of `rockfrag ims` (e.g. pgv_m_s, pga_g, sa_1p0_g).
    #[arg(long, conflicts_with = "target_spectrum")]
    target_im: Option<String>,
    /// Median of a lognormal target.
    #[arg(long, requires = "target_im")]
    target_median: Option<f64>,
    /// Dispersion (standard deviation of ln IM) of a lognormal target.
    #[arg(long, requires = "target_median")]
    target_dispersion: Option<f64>,
    /// Target quantiles instead of a lognormal, as `p:value,p:value,...`.
    #[arg(long, requires = "target_im", conflicts_with = "target_median", value_parser = parse_quantiles)]
    target_quantiles: Option<Quantiles>,
    /// Target spectrum: CSV with columns period_s, mean_ln_sa_g, sd_ln_sa.
    #[arg(long, conflicts_with = "target_scenario")]
    target_spectrum: Option<PathBuf>,
    /// Conditional-spectrum target of a scenario `M,R_RUP_KM,VS30_M_S` (Baker 2011): the
    /// conditional mean spectrum and standard deviation of --gmm given epsilon at
    /// --conditioning-period.
    #[arg(long, value_parser = parse_scenario, requires = "conditioning_period", conflicts_with = "target_im")]
    target_scenario: Option<(f64, f64, f64)>,
    /// Conditioning period T* of a --target-scenario, s.
    #[arg(long, requires = "target_scenario")]
    conditioning_period: Option<f64>,
    /// Epsilon of ln Sa(T*) of a --target-scenario (0: Sa(T*) at the model's median; take
    /// it from the hazard deaggregation at the level of interest).
    #[arg(long, default_value_t = 0.0, requires = "target_scenario")]
    epsilon: f64,
    /// Ground-motion model of a --target-scenario: bssa14 or ask14.
    #[arg(long, default_value = "bssa14", value_parser = crate::gmm_cmd::parse_gmm)]
    gmm: Gmm,
    /// Periods of a --target-scenario, s, comma-separated (T* is added).
    #[arg(long, value_delimiter = ',', default_value = "0.05,0.1,0.2,0.3,0.5,0.75,1,1.5,2,3,4")]
    periods: Vec<f64>,
    #[command(flatten)]
    site: crate::gmm_cmd::SiteArgs,
    /// Damping ratio of the spectra of a spectrum target.
    #[arg(long, default_value_t = 0.05)]
    damping: f64,
    /// Number of motions.
    #[arg(long)]
    n: usize,
    /// Lowest scale factor.
    #[arg(long, default_value_t = 1.0)]
    scale_min: f64,
    /// Highest scale factor.
    #[arg(long, default_value_t = 1.0)]
    scale_max: f64,
    /// Most uses of one record (1: distinct records).
    #[arg(long, default_value_t = 1)]
    max_uses: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print CSV (the default and only format).
    #[arg(long)]
    csv: bool,
    /// Also write the design file here.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn parse_scenario(s: &str) -> Result<(f64, f64, f64), String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|e| format!("{x:?} is not a number: {e}")))
        .collect::<Result<_, _>>()?;
    match v[..] {
        [m, r, vs] => Ok((m, r, vs)),
        _ => Err(format!("need M,R_RUP_KM,VS30_M_S (three numbers), got {} in {s:?}", v.len())),
    }
}

/// `--target-quantiles p:value,...` (one clap value).
#[derive(Debug, Clone)]
struct Quantiles(Vec<(f64, f64)>);

fn parse_quantiles(s: &str) -> Result<Quantiles, String> {
    rockfrag_study::selection::parse_quantiles(s).map(Quantiles).map_err(|e| e.to_string())
}

/// The selection target from the options (a target spectrum's file read here).
fn target(a: &SelectArgs) -> Result<Target> {
    if let Some(path) = &a.target_spectrum {
        return Ok(Target::Spectrum(SpectrumTarget::read_csv(path)?));
    }
    if let Some((m, r, vs)) = a.target_scenario {
        let t_star = a.conditioning_period.context("--target-scenario needs --conditioning-period")?;
        let scenario = a.site.scenario(m, r, vs);
        return Ok(Target::Spectrum(conditional_spectrum(a.gmm, &scenario, t_star, a.epsilon, &a.periods)?));
    }
    let column = a.target_im.clone().context(
        "give --target-im with --target-median/--target-dispersion or --target-quantiles, --target-spectrum, or --target-scenario with --conditioning-period",
    )?;
    let target = match (&a.target_quantiles, a.target_median, a.target_dispersion) {
        (Some(q), _, _) => ImTarget::Quantiles(q.0.clone()),
        (None, Some(m), Some(b)) => ImTarget::Lognormal { median: m, dispersion: b },
        _ => bail!("a target IM needs --target-median and --target-dispersion, or --target-quantiles"),
    };
    Ok(Target::Im { column, target })
}

pub fn select(a: SelectArgs) -> Result<ExitCode> {
    let target = target(&a)?;
    let pool = load_pools(&a.pool)?;
    let opts =
        SelectOptions { n: a.n, scale_min: a.scale_min, scale_max: a.scale_max, max_uses: a.max_uses, seed: a.seed };
    let (design, msg) = select_design(&pool, &target, a.damping, &opts)?;
    let text = design.to_csv()?;
    if let Some(out) = &a.out {
        rockfrag_study::io::write_atomic(out, text.as_bytes())?;
    }
    std::io::stdout().lock().write_all(text.as_bytes())?;
    eprintln!("rockfrag select: {} motions from a pool of {}; {msg}", design.rows.len(), pool.len());
    Ok(ExitCode::SUCCESS)
}
