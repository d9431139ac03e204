//! `rockfrag select` as data: motions and scale factors picked from a record pool to
//! match a target IM distribution ([`select_to_im`]) or a target spectrum, such as a
//! conditional mean spectrum of an NGA-West2 model ([`select_to_spectrum`]), written as
//! the design file that `rockfrag study` accepts (`record,scale_factor,...`).
use crate::format::num;
use crate::outputs::table_csv;
use crate::{Context, Result, StudyError};
use rayon::prelude::*;
use rockfrag_motions::select::{
    ImTarget, SelectOptions, SpectrumTarget, scale_exponent, select_to_im, select_to_spectrum,
};
use rockfrag_motions::{ImOptions, Record, ResponseSpectrum, SpectrumGrid, im_column};

/// What the selection matches.
#[derive(Debug, Clone)]
pub enum Target {
    /// A target spectrum (ln Sa mean and standard deviation per period).
    Spectrum(SpectrumTarget),
    /// A distribution of one scalable IM column of `rockfrag ims` (e.g. `pgv_m_s`).
    Im { column: String, target: ImTarget },
}

/// A selected design: `record`, `scale_factor`, then the matched IMs of the scaled
/// motion (the IM, or PSA in g at each target period).
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Column names.
    pub header: Vec<String>,
    /// One row a selected motion.
    pub rows: Vec<Vec<String>>,
}

impl Design {
    /// The design file's CSV text.
    pub fn to_csv(&self) -> Result<String> {
        table_csv(&self.header, self.rows.iter().cloned())
    }
}

/// `p:value,p:value,...`: target quantiles of an IM (`--target-quantiles`).
pub fn parse_quantiles(s: &str) -> Result<Vec<(f64, f64)>> {
    s.split(',')
        .map(|pair| {
            let bad = |why: String| StudyError::Invalid(format!("target quantiles {s:?}: {why}"));
            let (p, v) = pair.split_once(':').ok_or_else(|| bad(format!("{pair:?} is not p:value")))?;
            let p = p.trim().parse().map_err(|_| bad(format!("probability {p:?} is not a number")))?;
            let v = v.trim().parse().map_err(|_| bad(format!("value {v:?} is not a number")))?;
            Ok((p, v))
        })
        .collect()
}

/// Selects `opts.n` motions of `pool` to `target` (spectra at `damping`), returning the
/// design and a one-line account of the match (per-period ln Sa error of the set, or
/// the Kolmogorov-Smirnov distance of the IM).
pub fn select_design(pool: &[Record], target: &Target, damping: f64, opts: &SelectOptions) -> Result<(Design, String)> {
    match target {
        Target::Spectrum(target) => {
            let grid = SpectrumGrid::new(target.periods_s.clone(), damping)?;
            let ln_sa: Vec<Vec<f64>> = pool
                .par_iter()
                .map(|r| ResponseSpectrum::compute(r, &grid).psa_g().iter().map(|v| v.ln()).collect())
                .collect();
            let s = select_to_spectrum(&ln_sa, target, opts)?;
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
            Ok((Design { header, rows }, msg))
        }
        Target::Im { column: im, target } => {
            let exponent = scale_exponent(im).ok_or_else(|| {
                StudyError::Invalid(format!(
                    "target IM {im:?} is not a scalable IM column of rockfrag ims (e.g. pgv_m_s, pga_g, sa_1p0_g, arias_m_s)"
                ))
            })?;
            let iopts = ImOptions::default();
            let ims: Vec<f64> = pool
                .par_iter()
                .map(|r| im_column(r, im, &iopts).with_context(|| format!("{im} of {}", r.name)))
                .collect::<Result<_>>()?;
            let s = select_to_im(&ims, exponent, target, opts)?;
            let header = vec!["record".to_string(), "scale_factor".into(), im.to_string()];
            let rows = s
                .picks
                .iter()
                .map(|p| vec![pool[p.candidate].name.clone(), num(p.scale_factor), num(p.im_scaled)])
                .collect();
            let msg = format!(
                "KS distance {:.4} (p = {:.3}) of {im} against the target, n = {}; {} target values not met exactly",
                s.ks_distance, s.ks_p_value, opts.n, s.missed
            );
            Ok((Design { header, rows }, msg))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_parse_and_bad_pairs_are_named() {
        assert_eq!(parse_quantiles("0.1:0.2, 0.9:1.5").unwrap(), vec![(0.1, 0.2), (0.9, 1.5)]);
        let e = parse_quantiles("0.1:0.2,0.5").unwrap_err().to_string();
        assert!(e.contains("\"0.5\" is not p:value"), "{e}");
        let e = parse_quantiles("x:0.2").unwrap_err().to_string();
        assert!(e.contains("probability \"x\""), "{e}");
    }

    #[test]
    fn an_unscalable_im_is_refused() {
        let target =
            Target::Im { column: "no_such_im".into(), target: ImTarget::Lognormal { median: 1.0, dispersion: 0.5 } };
        let opts = SelectOptions { n: 1, scale_min: 1.0, scale_max: 1.0, max_uses: 1, seed: 1 };
        let e = select_design(&[], &target, 0.05, &opts).unwrap_err().to_string();
        assert!(e.contains("not a scalable IM column"), "{e}");
    }
}
