//! `rockfrag select`: motions and scale factors from record pools to match a target IM
//! distribution or a target spectrum; prints (and writes) a design file that
//! `rockfrag study` accepts.
use crate::output::num;
use anyhow::{Context, Result, bail};
use rayon::prelude::*;
use rockfrag_motions::gmm::{Gmm, conditional_spectrum};
use rockfrag_motions::select::{
    ImTarget, SelectOptions, SpectrumTarget, scale_exponent, select_to_im, select_to_spectrum,
};
use rockfrag_motions::{ImOptions, Record, ResponseSpectrum, SpectrumGrid, im_column};
use rockfrag_study::motion_files::load_pools;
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
    #[arg(long, requires = "target_im", conflicts_with = "target_median")]
    target_quantiles: Option<String>,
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

fn parse_quantiles(s: &str) -> Result<Vec<(f64, f64)>> {
    s.split(',')
        .map(|pair| {
            let (p, v) =
                pair.split_once(':').with_context(|| format!("--target-quantiles: {pair:?} is not p:value"))?;
            Ok((
                p.trim().parse().with_context(|| format!("probability {p:?}"))?,
                v.trim().parse().with_context(|| format!("value {v:?}"))?,
            ))
        })
        .collect()
}

/// A design: (record name, scale factor) plus value columns.
pub struct Design {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// Runs a selection on loaded records.
pub fn run_selection(a: &SelectArgs, pool: &[Record]) -> Result<(Design, String)> {
    let opts =
        SelectOptions { n: a.n, scale_min: a.scale_min, scale_max: a.scale_max, max_uses: a.max_uses, seed: a.seed };
    let target = match (&a.target_spectrum, a.target_scenario) {
        (Some(path), _) => Some(SpectrumTarget::read_csv(path)?),
        (None, Some((m, r, vs))) => {
            let t_star = a.conditioning_period.context("--target-scenario needs --conditioning-period")?;
            let scenario = a.site.scenario(m, r, vs);
            Some(conditional_spectrum(a.gmm, &scenario, t_star, a.epsilon, &a.periods)?)
        }
        (None, None) => None,
    };
    if let Some(target) = target {
        let grid = SpectrumGrid::new(target.periods_s.clone(), a.damping)?;
        let ln_sa: Vec<Vec<f64>> = pool
            .par_iter()
            .map(|r| ResponseSpectrum::compute(r, &grid).psa_g().iter().map(|v| v.ln()).collect())
            .collect();
        let s = select_to_spectrum(&ln_sa, &target, &opts)?;
        let mut header = vec!["record".to_string(), "scale_factor".into()];
        header.extend(target.periods_s.iter().map(|t| format!("psa_{t}s_g")));
        let rows = s
            .picks
            .iter()
            .map(|p| {
                let mut r = vec![pool[p.candidate].name.clone(), num(p.scale_factor)];
                r.extend(ln_sa[p.candidate].iter().map(|l| num(l.exp() * p.scale_factor)));
                r
            })
            .collect();
        let mut msg = String::from("spectrum match (ln Sa, set minus target):");
        for (k, t) in target.periods_s.iter().enumerate() {
            msg += &format!(" T={t}s mean {:+.3} sd {:+.3};", s.mean_error[k], s.sd_error[k]);
        }
        return Ok((Design { header, rows }, msg));
    }
    let im = a.target_im.as_deref().context(
        "give --target-im with --target-median/--target-dispersion or --target-quantiles, --target-spectrum, or --target-scenario with --conditioning-period",
    )?;
    let exponent = scale_exponent(im).with_context(|| {
        format!(
            "--target-im {im:?} is not a scalable IM column of rockfrag ims (e.g. pgv_m_s, pga_g, sa_1p0_g, arias_m_s)"
        )
    })?;
    let target = match (&a.target_quantiles, a.target_median, a.target_dispersion) {
        (Some(q), _, _) => ImTarget::Quantiles(parse_quantiles(q)?),
        (None, Some(m), Some(b)) => ImTarget::Lognormal { median: m, dispersion: b },
        _ => bail!("a target IM needs --target-median and --target-dispersion, or --target-quantiles"),
    };
    let iopts = ImOptions::default();
    let ims: Vec<f64> = pool
        .par_iter()
        .map(|r| im_column(r, im, &iopts).with_context(|| format!("{im} of {}", r.name)))
        .collect::<Result<_>>()?;
    let s = select_to_im(&ims, exponent, &target, &opts)?;
    let header = vec!["record".to_string(), "scale_factor".into(), im.to_string()];
    let rows =
        s.picks.iter().map(|p| vec![pool[p.candidate].name.clone(), num(p.scale_factor), num(p.im_scaled)]).collect();
    let msg = format!(
        "KS distance {:.4} (p = {:.3}) of {im} against the target, n = {}; {} target values not met exactly",
        s.ks_distance, s.ks_p_value, a.n, s.missed
    );
    Ok((Design { header, rows }, msg))
}

/// Writes a design CSV to a writer.
pub fn write_design(w: impl Write, d: &Design) -> Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    wr.write_record(&d.header)?;
    for r in &d.rows {
        wr.write_record(r)?;
    }
    wr.flush()?;
    Ok(())
}

pub fn select(a: SelectArgs) -> Result<ExitCode> {
    let pool = load_pools(&a.pool)?;
    let (design, msg) = run_selection(&a, &pool)?;
    if let Some(out) = &a.out {
        let tmp = out.with_extension("csv.tmp");
        write_design(std::fs::File::create(&tmp).with_context(|| format!("writing {}", tmp.display()))?, &design)?;
        std::fs::rename(&tmp, out).with_context(|| format!("writing {}", out.display()))?;
    }
    write_design(std::io::stdout().lock(), &design)?;
    eprintln!("rockfrag select: {} motions from a pool of {}; {msg}", design.rows.len(), pool.len());
    Ok(ExitCode::SUCCESS)
}
