//! `rockfrag select`: motions and scale factors from record pools to match a target IM
//! distribution or a target spectrum; a design file that `rockfrag study` accepts.

use super::Printed;
use crate::motion_files::load_pools;
use crate::selection::{Target, select_design};
use crate::{Context, Result, bail};
use rockfrag_motions::gmm::{Gmm, conditional_spectrum};
use rockfrag_motions::select::{ImTarget, SelectOptions, SpectrumTarget};
use std::path::PathBuf;

/// The options of `rockfrag select`.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct SelectRequest {
    /// Record pool: `fema-p695` (the embedded suite) or a directory of AT2 files (for
    /// example the output of `rockfrag synth`); repeatable.
    #[cfg_attr(feature = "clap", arg(long, required = true))]
    pub pool: Vec<String>,
    /// Target IM, a column of `rockfrag ims` (e.g. pgv_m_s, pga_g, sa_1p0_g).
    #[cfg_attr(feature = "clap", arg(long, conflicts_with = "target_spectrum"))]
    pub target_im: Option<String>,
    /// Median of a lognormal target.
    #[cfg_attr(feature = "clap", arg(long, requires = "target_im"))]
    pub target_median: Option<f64>,
    /// Dispersion (standard deviation of ln IM) of a lognormal target.
    #[cfg_attr(feature = "clap", arg(long, requires = "target_median"))]
    pub target_dispersion: Option<f64>,
    /// Target quantiles instead of a lognormal, as `p:value,p:value,...`.
    #[cfg_attr(feature = "clap", arg(long, requires = "target_im", conflicts_with = "target_median", value_parser = parse_quantiles))]
    pub target_quantiles: Option<Quantiles>,
    /// Target spectrum: CSV with columns period_s, mean_ln_sa_g, sd_ln_sa.
    #[cfg_attr(feature = "clap", arg(long, conflicts_with = "target_scenario"))]
    pub target_spectrum: Option<PathBuf>,
    /// Conditional-spectrum target of a scenario `M,R_RUP_KM,VS30_M_S` (Baker 2011): the
    /// conditional mean spectrum and standard deviation of --gmm given epsilon at
    /// --conditioning-period.
    #[cfg_attr(feature = "clap", arg(long, value_parser = parse_scenario, requires = "conditioning_period", conflicts_with = "target_im"))]
    pub target_scenario: Option<(f64, f64, f64)>,
    /// Conditioning period T* of a --target-scenario, s.
    #[cfg_attr(feature = "clap", arg(long, requires = "target_scenario"))]
    pub conditioning_period: Option<f64>,
    /// Epsilon of ln Sa(T*) of a --target-scenario (0: Sa(T*) at the model's median; take
    /// it from the hazard deaggregation at the level of interest).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.0, requires = "target_scenario"))]
    pub epsilon: f64,
    /// Ground-motion model of a --target-scenario: bssa14 or ask14.
    #[cfg_attr(feature = "clap", arg(long, default_value = "bssa14", value_parser = super::gmm::parse_gmm))]
    pub gmm: Gmm,
    /// Periods of a --target-scenario, s, comma-separated (T* is added).
    #[cfg_attr(
        feature = "clap",
        arg(long, value_delimiter = ',', default_value = "0.05,0.1,0.2,0.3,0.5,0.75,1,1.5,2,3,4")
    )]
    pub periods: Vec<f64>,
    #[cfg_attr(feature = "clap", command(flatten))]
    pub site: super::gmm::SiteRequest,
    /// Damping ratio of the spectra of a spectrum target.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.05))]
    pub damping: f64,
    /// Number of motions.
    #[cfg_attr(feature = "clap", arg(long))]
    pub n: usize,
    /// Lowest scale factor.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1.0))]
    pub scale_min: f64,
    /// Highest scale factor.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1.0))]
    pub scale_max: f64,
    /// Most uses of one record (1: distinct records).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1))]
    pub max_uses: usize,
    /// Seed.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1))]
    pub seed: u64,
    /// Also write the design file here.
    #[cfg_attr(feature = "clap", arg(long))]
    pub out: Option<PathBuf>,
}

/// `M,R_RUP_KM,VS30_M_S`.
pub fn parse_scenario(s: &str) -> std::result::Result<(f64, f64, f64), String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|e| format!("{x:?} is not a number: {e}")))
        .collect::<std::result::Result<_, _>>()?;
    match v[..] {
        [m, r, vs] => Ok((m, r, vs)),
        _ => Err(format!("need M,R_RUP_KM,VS30_M_S (three numbers), got {} in {s:?}", v.len())),
    }
}

/// `--target-quantiles p:value,...` (one clap value).
#[derive(Debug, Clone)]
pub struct Quantiles(pub Vec<(f64, f64)>);

pub fn parse_quantiles(s: &str) -> std::result::Result<Quantiles, String> {
    crate::selection::parse_quantiles(s).map(Quantiles).map_err(|e| e.to_string())
}

/// The selection target from the options (a target spectrum's file read here).
fn target(a: &SelectRequest) -> Result<Target> {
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

impl SelectRequest {
    /// The design file as CSV (also written to `--out`), with a line on the match.
    pub fn run(&self) -> Result<Printed> {
        let target = target(self)?;
        let pool = load_pools(&self.pool)?;
        let opts = SelectOptions {
            n: self.n,
            scale_min: self.scale_min,
            scale_max: self.scale_max,
            max_uses: self.max_uses,
            seed: self.seed,
        };
        let (design, msg) = select_design(&pool, &target, self.damping, &opts)?;
        let text = design.to_csv()?;
        if let Some(out) = &self.out {
            crate::io::write_atomic(out, text.as_bytes())?;
        }
        let line = format!("rockfrag select: {} motions from a pool of {}; {msg}", design.rows.len(), pool.len());
        Ok(Printed { stdout: text, stderr: vec![line] })
    }
}
