//! An assessment as a user asks for it (the flags of `rockfrag assess`, the arguments of
//! Python's `rockfrag.assess`), checked and resolved into options, a bridge and records
//! before any analysis: the binary and the Python package both go through here.

use super::bridge::AssessBridge;
use super::bridge_file::parse_bridge;
use super::options::{self, AssessOptions, Export};
use super::pick_records;
use crate::config::{AsBuiltModel, FibreIntegration, RockingColumn, Stripes};
use crate::motion_set::{self, MotionSource};
use crate::{Context, Result, bail};
use rockfrag_fragility::ModelSet;
use rockfrag_motions::{IntensityMeasures, Record};

/// The request, as strings and numbers (defaults: [`AssessRequest::default`]; with the
/// `clap` feature it is also the flags of `rockfrag assess`, with the same defaults). Its
/// JSON is the output directory's key ([`rockfrag_outdir`]): another request's
/// directory is refused unless `--overwrite`.
#[derive(Debug, Clone, serde::Serialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct AssessRequest {
    /// The bridge: `fig21` (the paper's sample bridge), `population:ID` (a bridge of the
    /// default population, or of --population) or a RON bridge file (name, column (a
    /// section inline or a section file's path), column_height_m, he_m, deck_mass_kg,
    /// zeta, footing: Massless, Block(height_m: .., unit_weight_kn_m3: ..) or
    /// Given(mass_kg: .., inertia_kg_m2: .., height_m: ..)); see --print-default-bridge
    /// and examples/bridges/.
    #[cfg_attr(feature = "clap", arg(long, default_value = "fig21"))]
    pub bridge: String,
    /// Population RON file for `population:ID`.
    #[cfg_attr(feature = "clap", arg(long))]
    pub population: Option<String>,
    /// Motion set: paper-like, fema-p695, or a folder of AT2 files.
    #[cfg_attr(feature = "clap", arg(long, default_value = "fema-p695"))]
    pub motions: String,
    /// Use N records of the set, evenly spaced (default: all).
    #[cfg_attr(feature = "clap", arg(long))]
    pub records: Option<usize>,
    /// Stripes IM:FROM:TO:N (N levels log-spaced; IM pgv in m/s, sa1 or satn in g).
    #[cfg_attr(feature = "clap", arg(long, default_value = "pgv:0.1:2.0:10"))]
    pub stripes: String,
    /// Smallest scale factor analysed.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.2))]
    pub scale_min: f64,
    /// Largest scale factor analysed.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 5.0))]
    pub scale_max: f64,
    /// The slenderness sweep FROM:TO:N (ends as numbers in rad or pi/N), in (0, pi/4).
    #[cfg_attr(feature = "clap", arg(long, default_value = "pi/30:pi/8:8"))]
    pub alphas: String,
    /// Impact rule: contact, rigid, udot or all (the first of all gives the main results).
    #[cfg_attr(feature = "clap", arg(long, default_value = "contact"))]
    pub impact_rule: String,
    /// As-built column: fibre or sdof.
    #[cfg_attr(feature = "clap", arg(long, default_value = "fibre"))]
    pub asbuilt: String,
    /// The fibre column's integration: hinge (plastic-hinge integration at the base,
    /// mesh-objective) or lobatto:N (Gauss-Lobatto with N points, OpenSees' default).
    #[cfg_attr(feature = "clap", arg(long, default_value = "hinge"))]
    pub integration: String,
    /// The rocking bridge's column: hysteretic (the as-built SDOF column calibrated to
    /// the fibre pushover, nonlinear at every amplitude), fibre-initial (linear at the
    /// fibre column's small-amplitude stiffness) or caltrans (linear at the section's
    /// cracked I_eff, Caltrans SDC).
    #[cfg_attr(feature = "clap", arg(long, default_value = "hysteretic"))]
    pub rocking_column: String,
    /// The study's models beside the direct curves (a models.ron or a built-in name).
    #[cfg_attr(feature = "clap", arg(long))]
    pub models: Option<String>,
    /// Hazard curve CSV (im,annual_rate in the stripes' unit) or `example` (PGV).
    #[cfg_attr(feature = "clap", arg(long, default_value = "example"))]
    pub hazard: String,
    /// Bootstrap replicates (records resampled); 0 for none.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 500))]
    pub bootstrap: usize,
    /// Seed of the bootstrap.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1))]
    pub seed: u64,
    /// The paper's massless footing instead of the bridge's own.
    #[cfg_attr(feature = "clap", arg(long))]
    pub massless_footing: bool,
    /// Export the fragilities: nrml (fragility.xml) and/or pelicun (fragility_pelicun.csv).
    #[cfg_attr(feature = "clap", arg(long, value_delimiter = ','))]
    pub export: Vec<String>,
    /// The decision's tolerance: a criterion fails only where P_rocking - P_as-built
    /// exceeds this absolute probability, read from the first to the last stripe.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = rockfrag_fragility::DEFAULT_DECISION_TOLERANCE))]
    pub tolerance: f64,
    /// Make the bridge's plausibility warnings (axial load ratio, T_n) errors.
    #[cfg_attr(feature = "clap", arg(long))]
    pub strict: bool,
    /// A site's own stripes (`--site`, `--rupture`, ...; [`super::site::SiteFlags`]).
    #[cfg_attr(feature = "clap", command(flatten))]
    pub site: super::site::SiteFlags,
}

impl Default for AssessRequest {
    fn default() -> Self {
        AssessRequest {
            bridge: "fig21".into(),
            population: None,
            motions: "fema-p695".into(),
            records: None,
            stripes: "pgv:0.1:2.0:10".into(),
            scale_min: 0.2,
            scale_max: 5.0,
            alphas: "pi/30:pi/8:8".into(),
            impact_rule: "contact".into(),
            asbuilt: "fibre".into(),
            integration: "hinge".into(),
            rocking_column: "hysteretic".into(),
            models: None,
            hazard: "example".into(),
            bootstrap: 500,
            seed: 1,
            massless_footing: false,
            export: Vec::new(),
            tolerance: rockfrag_fragility::DEFAULT_DECISION_TOLERANCE,
            strict: false,
            site: super::site::SiteFlags::default(),
        }
    }
}

/// A request resolved: what [`super::assess`] takes.
#[derive(Debug)]
pub struct Prepared {
    /// The bridge with its column's stiffness.
    pub bridge: AssessBridge,
    /// The options.
    pub options: AssessOptions,
    /// The records.
    pub records: Vec<Record>,
    /// Their unscaled IMs.
    pub ims: Vec<IntensityMeasures>,
    /// The motion set's label.
    pub motions: String,
    /// The surrogate's models.
    pub models: Option<ModelSet>,
    /// The exports.
    pub exports: Vec<Export>,
    /// The bridge's plausibility warnings (`bridge_file::plausibility`).
    pub warnings: Vec<String>,
    /// A site's inputs and stripes (`--site`).
    pub site: Option<(rockfrag_site::SiteInputs, rockfrag_site::run::PreparedSite)>,
    /// The scaled sets a site's answer is compared with.
    pub compare: Vec<(String, MotionSource)>,
}

/// `hinge` or `lobatto:N`.
pub fn parse_integration(s: &str) -> Result<FibreIntegration> {
    match s {
        "hinge" => Ok(FibreIntegration::HingeRadau),
        _ => match s.strip_prefix("lobatto:").map(str::parse::<usize>) {
            Some(Ok(n)) if (3..=7).contains(&n) => Ok(FibreIntegration::Lobatto(n)),
            _ => bail!("--integration {s:?}: `hinge` or `lobatto:N` with N from 3 to 7"),
        },
    }
}

/// `--rocking-column`: `hysteretic`, `fibre-initial` or `caltrans`.
pub fn parse_rocking_column(s: &str) -> Result<RockingColumn> {
    s.parse::<RockingColumn>().map_err(|e| crate::StudyError::Invalid(format!("--rocking-column: {e}")))
}

/// `--asbuilt`: `fibre` or `sdof`.
pub fn parse_asbuilt(s: &str) -> Result<AsBuiltModel> {
    match s {
        "fibre" => Ok(AsBuiltModel::Fibre),
        "sdof" => Ok(AsBuiltModel::Sdof),
        _ => bail!("--asbuilt {s:?}: `fibre` or `sdof`"),
    }
}

impl AssessRequest {
    /// Checks every value and resolves the bridge, the models and the motion set; no
    /// analysis runs and nothing is written.
    pub fn prepare(&self) -> Result<Prepared> {
        let mut stripes = Stripes::parse(&self.stripes)?;
        stripes.scale_min = self.scale_min;
        stripes.scale_max = self.scale_max;
        stripes.validate()?;
        if self.site.site.is_some() && stripes.im != crate::config::StripeIm::Pgv {
            bail!(
                "--site: the site's stripes are levels of PGV (the conditioning IM); give --stripes pgv:FROM:TO:N, not {}",
                self.stripes
            );
        }
        let exports: Vec<Export> =
            self.export.iter().map(|s| s.parse()).collect::<std::result::Result<_, rockfrag_assess::AssessError>>()?;
        let options = AssessOptions {
            hazard: options::parse_hazard(&self.hazard, stripes.im)?,
            stripes,
            alphas: options::parse_alphas(&self.alphas)?,
            rules: options::parse_rules(&self.impact_rule)?,
            asbuilt: parse_asbuilt(&self.asbuilt)?,
            integration: parse_integration(&self.integration)?,
            bootstrap: self.bootstrap,
            seed: self.seed,
            massless_footing: self.massless_footing,
            tolerance: self.tolerance,
            ..AssessOptions::with_defaults()
        };
        options.validate()?;
        if self.records == Some(0) {
            bail!("--records 0: at least one record");
        }
        let source = MotionSource::from_flag(&self.motions)?;
        let models = self.models.as_deref().map(crate::outputs::load_models).transpose()?;
        let population = match &self.population {
            Some(p) => {
                let t = std::fs::read_to_string(p).with_context(|| format!("reading {p}"))?;
                Some(rockfrag_sampling::PopulationConfig::from_ron(&t, p)?)
            }
            None => None,
        };
        // `population:ID` without a population file: the default study's population.
        let population = population.unwrap_or_else(|| {
            let mut c = rockfrag_sampling::PopulationConfig::study_default();
            let s = crate::StudyConfig::default_study();
            c.n = s.n_bridges;
            c.seed = s.population_seed;
            c
        });
        // The rocking column is the bridge's (`AssessBridge::rocking_column`).
        let column = parse_rocking_column(&self.rocking_column)?;
        let bridge = parse_bridge(&self.bridge, &population, column, options.integration)?
            .prepare_with(column, options.integration)?;
        let warnings = rockfrag_assess::bridge_file::check_plausible(&bridge, self.strict)?;
        if self.site.site.is_some() {
            return self.prepare_site(bridge, options, source, models, exports, warnings);
        }
        if self.site.rupture.is_some() || self.site.ruptures.is_some() {
            bail!("--rupture and --ruptures belong to a site's stripes: give --site LON,LAT[,VS30] too");
        }
        let (n_distinct, n_motions) = crate::StudyConfig::default_study().motion_counts();
        let set = motion_set::build(&source, n_distinct, n_motions)?;
        if let Some(n) = self.records.filter(|&n| n > set.records.len()) {
            bail!(
                "--records {n} is more than the {} records of the motion set ({}); give at most {}, or leave --records out for all",
                set.records.len(),
                source.label(),
                set.records.len()
            );
        }
        let (records, ims) = pick_records(set.records, set.ims, self.records);
        // Every stripe reachable within the scale caps, before any file is written.
        rockfrag_assess::assessment::check_stripes(&bridge, &records, &ims, &options)?;
        Ok(Prepared {
            bridge,
            options,
            records,
            ims,
            motions: source.label(),
            models,
            exports,
            warnings,
            site: None,
            compare: Vec::new(),
        })
    }

    /// [`AssessRequest::prepare`] of a site (`--site`): the stripes made and checked.
    #[allow(clippy::too_many_arguments, reason = "the parts prepare resolved")]
    fn prepare_site(
        &self,
        bridge: AssessBridge,
        mut options: AssessOptions,
        source: MotionSource,
        models: Option<ModelSet>,
        exports: Vec<Export>,
        warnings: Vec<String>,
    ) -> Result<Prepared> {
        if self.records.is_some() {
            bail!("--records with --site: a site's stripes choose their own records (--per-stripe N)");
        }
        let compare = self.site.compare_sets()?;
        let (inputs, prepared) = self.site.prepare(&bridge, &mut options, &source, self.seed)?;
        let motions = format!(
            "records selected for the site {} on {}",
            self.site.site.as_deref().unwrap_or(""),
            inputs.rupture.source
        );
        Ok(Prepared {
            bridge,
            options,
            records: prepared.records.clone(),
            ims: prepared.ims.clone(),
            motions,
            models,
            exports,
            warnings,
            site: Some((inputs, prepared)),
            compare,
        })
    }
}

/// What [`AssessRequest::run_into`] did.
#[derive(Debug)]
pub struct AssessRun {
    /// The assessment.
    pub assessment: super::Assessment,
    /// The files written, relative to the directory.
    pub files: Vec<String>,
    /// What claiming the directory removed or kept ([`rockfrag_outdir::claim`]).
    pub claim: rockfrag_outdir::Claim,
    /// The site's assessment (`--site`) and its comparisons.
    pub site: Option<(rockfrag_site::SiteAssessment, Vec<super::site::Comparison>)>,
}

impl AssessRequest {
    /// The whole assessment into `out` (the binary and the Python package both call
    /// this): the directory claimed for this request ([`rockfrag_outdir::claim`]: another
    /// run's results refused unless `overwrite`, and then removed first), the analyses
    /// (`tick` after each record and level), `output::write`, the report by `report`
    /// (`rockfrag_report::assess::write`; this crate does not depend on it), and the run
    /// recorded ([`rockfrag_outdir::complete`]).
    pub fn run_into(
        &self,
        p: Prepared,
        out: &std::path::Path,
        overwrite: bool,
        tick: &(dyn Fn() + Sync),
        report: &dyn Fn(&super::Assessment, &std::path::Path) -> Result<Vec<String>>,
    ) -> Result<AssessRun> {
        let claim = rockfrag_outdir::claim(out, "assess", &serde_json::to_value(self)?, overwrite)?;
        let (a, site) = match p.site {
            None => {
                (super::assess(p.bridge, &p.motions, &p.records, &p.ims, &p.options, p.models.as_ref(), tick)?, None)
            }
            Some((_, prepared)) => {
                let models: Vec<&ModelSet> = p.models.iter().collect();
                let caps = (self.scale_min, self.scale_max);
                let cmp = super::site::compare(&p.bridge, &p.options, &p.compare, caps)?;
                let s = rockfrag_site::assess_site(p.bridge, prepared, &p.options, &models, tick)?;
                (s.assessment.clone(), Some((s, cmp)))
            }
        };
        let mut files = super::output::write(&a, out, &p.exports)?;
        // A site's files first: the report renders its `site.md` to `site.html`.
        if let Some((s, cmp)) = &site {
            files.extend(rockfrag_site::output::write(s, cmp, out)?);
        }
        files.extend(report(&a, out)?);
        rockfrag_outdir::complete(out)?;
        Ok(AssessRun { assessment: a, files, claim, site })
    }
}
