//! `rockfrag assess --site`: the flags of a site's stripes ([`SiteFlags`], flattened into
//! `AssessRequest`), resolved into `rockfrag_site::SiteInputs` and the prepared stripes
//! before any analysis or file, and the comparison of the site's answer with the same
//! bridge on the scaled FEMA P695 and paper-like sets (the site's hazard curve for all
//! three, so that the risk- and cost-optimal alphas are comparable).

use super::bridge::AssessBridge;
use super::options::AssessOptions;
use crate::motion_set::{self, MotionSource};
use crate::{Result, bail};
use rockfrag_site::pool::Recorded;
use rockfrag_site::run::{PreparedSite, SiteInputs};
use rockfrag_site::stripes::StripeOptions;
use serde::Serialize;

/// The flags of a site assessment (all unset: a scaled set's assessment).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct SiteFlags {
    /// The site, LON,LAT[,VS30] (degrees, m/s; V_s30 360 when left out): stripes of
    /// records selected for the site from its own hazard (the conditional spectrum given
    /// PGV, the pulse share) instead of one set scaled to every stripe. Needs --rupture.
    #[cfg_attr(feature = "clap", arg(long, allow_hyphen_values = true))]
    pub site: Option<String>,
    /// The rupture (OpenQuake NRML 0.5 `singlePlaneRupture`) whose motions the site's
    /// stripes are selected for.
    #[cfg_attr(feature = "clap", arg(long))]
    pub rupture: Option<String>,
    /// Rated ruptures (`rupture,annual_rate[,name]`, as `rockfrag portfolio risk` reads
    /// them): the site's PGV hazard curve for the risk- and cost-optimal alphas, in
    /// place of --hazard.
    #[cfg_attr(feature = "clap", arg(long))]
    pub ruptures: Option<String>,
    /// The ground-motion model of the site's targets: bssa14 or ask14.
    #[cfg_attr(feature = "clap", arg(long, default_value = "bssa14"))]
    pub gmm: String,
    /// Records selected per stripe.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 40))]
    pub per_stripe: usize,
    /// Smallest scale factor of a site's stripe.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.5))]
    pub site_scale_min: f64,
    /// Largest scale factor of a site's stripe.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 2.0))]
    pub site_scale_max: f64,
    /// The scaled sets the site's answer is compared with (comma-separated:
    /// fema-p695, paper-like; `none` for no comparison).
    #[cfg_attr(feature = "clap", arg(long, default_value = "fema-p695,paper-like"))]
    pub site_compare: String,
}

impl Default for SiteFlags {
    fn default() -> Self {
        SiteFlags {
            site: None,
            rupture: None,
            ruptures: None,
            gmm: "bssa14".into(),
            per_stripe: 40,
            site_scale_min: 0.5,
            site_scale_max: 2.0,
            site_compare: "fema-p695,paper-like".into(),
        }
    }
}

impl SiteFlags {
    /// The comparison sets named by `--site-compare`.
    pub fn compare_sets(&self) -> Result<Vec<(String, MotionSource)>> {
        if self.site_compare.trim() == "none" || self.site_compare.trim().is_empty() {
            return Ok(Vec::new());
        }
        self.site_compare
            .split(',')
            .map(|s| match s.trim() {
                n @ ("fema-p695" | "paper-like") => Ok((n.to_string(), MotionSource::from_flag(n)?)),
                o => bail!("--site-compare {o:?}: fema-p695, paper-like or none"),
            })
            .collect()
    }

    /// The site's inputs and its prepared stripes (`rockfrag_site::run::prepare_site`):
    /// every value checked and every stripe filled before any analysis or file.
    pub fn prepare(
        &self,
        bridge: &AssessBridge,
        options: &mut AssessOptions,
        motions: &MotionSource,
        seed: u64,
    ) -> Result<(SiteInputs, PreparedSite)> {
        let Some(site) = &self.site else { bail!("--site: no site given") };
        let Some(rupture) = &self.rupture else {
            bail!("--site needs --rupture FILE (the NRML rupture whose motions the stripes are selected for)")
        };
        let site = rockfrag_site::Site::parse(site)?;
        let gmm: rockfrag_motions::gmm::Gmm = self.gmm.parse()?;
        let rupture =
            rockfrag_portfolio::Rupture::read(std::path::Path::new(rupture)).map_err(rockfrag_site::SiteError::from)?;
        let ruptures = match &self.ruptures {
            Some(p) => {
                let list = rockfrag_portfolio::risk::read_ruptures(std::path::Path::new(p))
                    .map_err(rockfrag_site::SiteError::from)?;
                let rups =
                    rockfrag_portfolio::risk::read_rupture_files(&list).map_err(rockfrag_site::SiteError::from)?;
                Some((list, rups))
            }
            None => None,
        };
        // The recorded part of the pool: the FEMA P695 set (its near-field pulse records,
        // FEMA P695 Table A-4C records 1-14, marked pulse-like by their set) or a folder.
        let recorded = match motions {
            MotionSource::FemaP695 | MotionSource::Dir(_) => {
                let (n_distinct, n_motions) = crate::StudyConfig::default_study().motion_counts();
                let set = motion_set::build(motions, n_distinct, n_motions)?;
                let pulse = set.rows.iter().map(|r| r.get(1).is_some_and(|k| k == "recorded, near-field-pulse"));
                let pulse: Vec<bool> = pulse.collect();
                set.records
                    .into_iter()
                    .zip(set.ims)
                    .zip(pulse)
                    .map(|((record, ims), pulse_like)| Recorded { record, ims, pulse_like })
                    .collect()
            }
            _ => bail!(
                "--site with --motions {}: the site's pool is recorded motions (fema-p695 or a folder of AT2 files) plus motions simulated for the site; compare with the paper-like set by --site-compare",
                motions.label()
            ),
        };
        let stripes = StripeOptions {
            n: self.per_stripe,
            scale_min: self.site_scale_min,
            scale_max: self.site_scale_max,
            seed,
            ..StripeOptions::default()
        };
        let inputs = SiteInputs { rupture, site, gmm, recorded, ruptures, stripes };
        let prepared = rockfrag_site::run::prepare_site(bridge, options, &inputs)?;
        Ok((inputs, prepared))
    }
}

pub use rockfrag_site::run::Comparison;

/// Runs the comparison assessments (module docs).
pub fn compare(
    bridge: &AssessBridge,
    options: &AssessOptions,
    sets: &[(String, MotionSource)],
    scale: (f64, f64),
) -> Result<Vec<Comparison>> {
    let (n_distinct, n_motions) = crate::StudyConfig::default_study().motion_counts();
    let mut out = Vec::new();
    for (name, src) in sets {
        let set = motion_set::build(src, n_distinct, n_motions)?;
        let mut o = options.clone();
        o.stripes.scale_min = scale.0;
        o.stripes.scale_max = scale.1;
        let a = super::assess(bridge.clone(), name, &set.records, &set.ims, &o, None, &|| ())?;
        let rule = a.rules[0].clone();
        let out_of_range = a
            .rows
            .iter()
            .filter(|r| r.impact_rule == rule && r.alpha_rad == a.alphas[0])
            .map(|r| r.out_of_range)
            .collect();
        out.push(Comparison {
            motions: name.clone(),
            scale_caps: scale,
            decision: a.decisions[0].clone(),
            overturned: rockfrag_site::run::overturned(&a),
            out_of_range,
        });
    }
    Ok(out)
}
