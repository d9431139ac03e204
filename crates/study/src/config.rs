//! The study configuration (one embedded RON file with every seed).
use crate::{Context, Result, bail};
pub use rockfrag_assess::spec::{
    AsBuiltModel, FibreIntegration, RockingColumn, StripeIm, Stripes, check_alphas, parse_alphas,
};
use rockfrag_dynamics::{Hysteresis, ImpactRule};
use rockfrag_sampling::ScaleGroup;
use std::path::Path;

/// The embedded default study.
pub const DEFAULT_STUDY_RON: &str = include_str!("default_study.ron");

/// The study's convolution of demand and capacity.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum FragilityMethod {
    /// Phi((mu_D - ln C_m) / sqrt(s_D^2 + beta_C^2)).
    #[default]
    ClosedForm,
    /// The paper's Monte Carlo (section 4.3).
    MonteCarlo,
}

/// The Fig. 21 bridge assessed by direct multiple-stripe simulation on the study's own
/// motion set (`rockfrag_study::assess`, the report's "Fig. 21 by direct simulation").
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DirectCheck {
    /// Records of the study's motion set, evenly spaced (0: all of them).
    pub records: usize,
    /// Stripes `IM:FROM:TO:N`, as `rockfrag assess --stripes`.
    pub stripes: String,
    /// The sweep `FROM:TO:N`, as `rockfrag assess --alphas`.
    pub alphas: String,
    /// Bootstrap replicates of the records (0: none).
    pub bootstrap: usize,
    /// Seed of the bootstrap.
    pub seed: u64,
}

impl DirectCheck {
    /// The stripes (caps 0.2 and 5) and alphas, parsed.
    pub fn parse(&self) -> Result<(Stripes, Vec<f64>)> {
        let st = Stripes::parse(&self.stripes).map_err(|e| crate::StudyError::Invalid(format!("direct: {e}")))?;
        let al = parse_alphas(&self.alphas).map_err(|e| crate::StudyError::Invalid(format!("direct: {e}")))?;
        if self.bootstrap == 1 {
            bail!("direct: bootstrap 1: use 0 (no bands) or at least 2 replicates");
        }
        Ok((st, al))
    }
}

/// The footing of the rocking analyses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum FootingModel {
    /// Each bridge's footing from the population (mass, rotary inertia, height).
    #[default]
    Sampled,
    /// The paper's massless footing.
    Massless,
}

/// Everything a study run depends on.
///
/// Read strictly (`rockfrag_config`): an unknown key is refused with the nearest valid
/// one, and a key left out takes the value of the embedded default
/// ([`DEFAULT_STUDY_RON`], what `rockfrag study --print-default-config` prints), the one
/// source of defaults.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyConfig {
    /// Population configuration file (None: the paper's).
    pub population_file: Option<String>,
    /// Number of bridges.
    pub n_bridges: usize,
    /// Seed of the Latin hypercube.
    pub population_seed: u64,
    /// Directory of AT2 records (kept for older configurations; when given it overrides
    /// `motions`, as `motions: Dir(...)` would). None: `motions` decides.
    pub records_dir: Option<String>,
    /// The motion set (the embedded default study uses the PaperLike preset).
    pub motions: crate::motion_set::MotionSource,
    /// Scale groups of the motion set.
    pub scale_groups: Vec<ScaleGroup>,
    /// Motions per bridge.
    pub motions_per_bridge: usize,
    /// Seed of the design.
    pub design_seed: u64,
    /// Impact rule of the main results (default `contact`, the rule the mechanics
    /// determines).
    pub impact_rule: ImpactRule,
    /// Repeat the rocking analyses under the two other impact rules (the sensitivity
    /// section of the report).
    pub compare_impact_rules: bool,
    /// A multiple-stripe study (None: the paper's cloud of scaled motions).
    pub stripes: Option<Stripes>,
    /// The footing of the rocking analyses: `Sampled` (the default: each bridge's own
    /// footing, a concrete block 2b x 2b x h_f with the lower half of the column lumped
    /// in, from the population) or `Massless` (the paper's model).
    pub footing: FootingModel,
    /// The rocking bridge's column: `Hysteretic` (the default: the as-built SDOF column
    /// calibrated to the fibre pushover, nonlinear at every amplitude, issue 44),
    /// `FibreInitial` (linear at the fibre column's small-amplitude stiffness) or
    /// `Caltrans` (linear at the population's cracked I_eff); the last two are the
    /// report's sensitivity rows.
    pub rocking_column: RockingColumn,
    /// Free-vibration tail of the rocking analyses, s.
    pub rocking_tail_s: f64,
    /// RK4 step as w h of the rocking phase.
    pub rocking_omega_h: f64,
    /// The as-built column: `Fibre` (the default, when absent) or `Sdof`.
    pub asbuilt: AsBuiltModel,
    /// How the fibre column integrates along its height: `HingeRadau` (the default) or
    /// `Lobatto(N)`.
    pub fibre_integration: FibreIntegration,
    /// Also run the other as-built model on every case (its drift and collapse in
    /// `asbuilt_<model>_*` columns; the report compares the two once).
    pub compare_asbuilt: bool,
    /// Hysteresis of the SDOF as-built column.
    pub hysteresis: Hysteresis,
    /// Free-vibration tail of the as-built analyses, s.
    pub fixed_base_tail_s: f64,
    /// Cross-validation folds.
    pub folds: usize,
    /// Seed of the fold shuffle.
    pub cv_seed: u64,
    /// Stepwise entry p-value.
    pub p_enter: f64,
    /// Stepwise removal p-value.
    pub p_remove: f64,
    /// Normalised minority weight factors of the P(O|U) sensitivity (multiples of n0/n1).
    pub weight_factors: Vec<f64>,
    /// How the fragility curves convolve demand and capacity: ClosedForm (the default,
    /// exact for lognormal demand and capacity) or MonteCarlo (the paper's procedure,
    /// with `mc_samples` and `mc_seed`). The report compares the two once either way.
    pub fragility_method: FragilityMethod,
    /// Bootstrap replicates of every model (case resampling; at least 2).
    pub bootstrap: usize,
    /// Seed of the bootstrap.
    pub bootstrap_seed: u64,
    /// Rerun the stepwise selection in every replicate (default: keep each model's
    /// predictors).
    pub bootstrap_reselect: bool,
    /// Monte Carlo samples per level.
    pub mc_samples: usize,
    /// Monte Carlo seed.
    pub mc_seed: u64,
    /// First PGV level, m/s.
    pub pgv_from_m_s: f64,
    /// Last PGV level, m/s.
    pub pgv_to_m_s: f64,
    /// Number of PGV levels.
    pub pgv_levels: usize,
    /// The slenderness decision's tolerance: a criterion fails only where
    /// P_rocking - P_as-built exceeds it (absolute probability), read within the PGV
    /// range of the cases (`rockfrag_fragility::decision::DecisionRule`; 0.01 by default).
    pub decision_tolerance: f64,
    /// The Fig. 21 bridge by direct multiple-stripe simulation on the study's motion set
    /// (None: not run).
    pub direct: Option<DirectCheck>,
    /// Every model set checked against direct simulation on held-out bridges
    /// (`crate::validation`; None: not run, `rockfrag study --validate` sets the default).
    pub validation: Option<Validation>,
    /// Training cases where the decision is made (`crate::run::decision`; None: the
    /// cloud alone, as the paper): multiple-stripe cases of some of the population's
    /// bridges at each alpha of a sweep, which the study's own model sets (stepwise,
    /// held-out selection) learn from beside the cloud; the paper's forms keep the cloud.
    pub decision_cases: Option<DecisionCases>,
    /// The report's sensitivity rows of the rocking column (`crate::sensitivity`): the
    /// cloud, learning and direct check again with each of these columns (the study's
    /// own is its row already); empty (the default when absent): none.
    #[serde(default)]
    pub column_sensitivity: Vec<RockingColumn>,
}

impl StudyConfig {
    /// The impact rules repeated beside the main one (empty unless
    /// `compare_impact_rules`), in `ImpactRule::ALL` order.
    pub fn other_rules(&self) -> Vec<ImpactRule> {
        if !self.compare_impact_rules {
            return Vec::new();
        }
        ImpactRule::ALL.into_iter().filter(|r| *r != self.impact_rule).collect()
    }

    /// The fragility crate's method for `fragility_method`.
    pub fn method(&self) -> rockfrag_fragility::Method {
        match self.fragility_method {
            FragilityMethod::ClosedForm => rockfrag_fragility::Method::ClosedForm,
            FragilityMethod::MonteCarlo => {
                rockfrag_fragility::Method::MonteCarlo { samples: self.mc_samples, seed: self.mc_seed, common: true }
            }
        }
    }

    /// The report's words for `fragility_method`.
    pub fn method_label(&self) -> String {
        match self.fragility_method {
            FragilityMethod::ClosedForm => "closed form".to_string(),
            FragilityMethod::MonteCarlo => format!("Monte Carlo with N = {} per level", self.mc_samples),
        }
    }

    /// Parses and checks a configuration (RON errors with line and column).
    /// Keys left out take the embedded default's values; an unknown key is an error
    /// naming it, its line and the nearest valid key.
    pub fn from_ron(text: &str, name: &str) -> Result<StudyConfig> {
        let c: StudyConfig = rockfrag_config::from_ron_with_defaults(text, DEFAULT_STUDY_RON, name)
            .map_err(|e| crate::StudyError::Invalid(e.0))?;
        c.validate()?;
        Ok(c)
    }

    /// The embedded default (read without defaults: it holds every key).
    pub fn default_study() -> StudyConfig {
        let c: StudyConfig = rockfrag_config::from_ron(DEFAULT_STUDY_RON, "<default>")
            .expect("the embedded study configuration is valid");
        c.validate().expect("the embedded study configuration is valid");
        c
    }

    /// Loads a file, or the default.
    pub fn load(path: Option<&Path>) -> Result<StudyConfig> {
        match path {
            Some(p) => {
                let t = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
                Self::from_ron(&t, &p.display().to_string())
            }
            None => Ok(Self::default_study()),
        }
    }

    /// (distinct motions the scale groups need first, motions in all): the sizes a
    /// motion set is built to ([`crate::motion_set::build`]).
    pub fn motion_counts(&self) -> (usize, usize) {
        let n_motions = self.n_bridges * self.motions_per_bridge;
        (self.scale_groups.first().map(|g| g.count).unwrap_or(n_motions), n_motions)
    }

    /// The motion source, with `records_dir` read as `Dir`.
    pub fn motion_source(&self) -> crate::motion_set::MotionSource {
        match &self.records_dir {
            Some(d) => crate::motion_set::MotionSource::Dir(d.clone()),
            None => self.motions.clone(),
        }
    }

    /// Checks that the files and folders the configuration names exist (the motion
    /// folder, scenario, design and population files, the selection's pools), so that
    /// a study that cannot run fails before it writes anything.
    pub fn check_inputs(&self) -> Result<()> {
        use crate::motion_set::MotionSource;
        let need = |p: &str, what: &str, dir: bool| -> Result<()> {
            let path = Path::new(p);
            let ok = if dir { path.is_dir() } else { path.is_file() };
            if !ok {
                bail!("{what} {p:?} does not exist{}", if dir { " (or is not a folder)" } else { "" });
            }
            Ok(())
        };
        let pool = |p: &String| if p == "fema-p695" { Ok(()) } else { need(p, "motion pool", true) };
        match self.motion_source() {
            MotionSource::Dir(d) => need(&d, "motion folder", true)?,
            MotionSource::Synthetic { scenarios, .. } => need(&scenarios, "scenario file", false)?,
            MotionSource::Design { file, pools } => {
                need(&file, "design file", false)?;
                pools.iter().try_for_each(pool)?;
            }
            MotionSource::Select { pools, .. } => pools.iter().try_for_each(pool)?,
            MotionSource::FemaP695 | MotionSource::PaperLike { .. } => {}
        }
        if let Some(f) = &self.population_file {
            need(f, "population file", false)?;
        }
        Ok(())
    }

    fn validate(&self) -> Result<()> {
        if let FibreIntegration::Lobatto(n) = self.fibre_integration
            && !(3..=7).contains(&n)
        {
            bail!("fibre_integration: Lobatto({n}): Gauss-Lobatto takes 3 to 7 points");
        }
        if let Some(d) = &self.direct {
            d.parse()?;
        }
        if self.n_bridges == 0 {
            bail!("n_bridges must be at least 1");
        }
        if let Some(st) = &self.stripes {
            st.validate()?;
        }
        if self.folds < 2 {
            bail!("folds must be at least 2, got {}", self.folds);
        }
        if !(self.p_enter > 0.0 && self.p_enter <= self.p_remove && self.p_remove < 1.0) {
            bail!("need 0 < p_enter <= p_remove < 1");
        }
        if self.bootstrap < 2 {
            bail!("bootstrap = {}: the bootstrap needs at least 2 replicates", self.bootstrap);
        }
        if self.mc_samples == 0 {
            bail!("mc_samples must be at least 1");
        }
        if !(self.pgv_from_m_s > 0.0 && self.pgv_to_m_s >= self.pgv_from_m_s && self.pgv_levels >= 2) {
            bail!("PGV levels: need 0 < from <= to and at least 2 levels");
        }
        if let Some(v) = &self.validation {
            v.check()?;
        }
        if let Some(d) = &self.decision_cases {
            d.parse(self.n_bridges)?;
        }
        if !(self.decision_tolerance.is_finite() && (0.0..1.0).contains(&self.decision_tolerance)) {
            bail!("decision_tolerance must lie in [0, 1), got {}", self.decision_tolerance);
        }
        if self.weight_factors.iter().any(|w| !(w.is_finite() && *w > 0.0)) || self.weight_factors.is_empty() {
            bail!("weight_factors must be positive");
        }
        let total: usize = self.scale_groups.iter().map(|g| g.count).sum();
        if total != self.n_bridges * self.motions_per_bridge {
            let need = self.n_bridges * self.motions_per_bridge;
            // The default groups' shares, rescaled to `need`, as a ready edit.
            let mut counts: Vec<usize> = self
                .scale_groups
                .iter()
                .map(|g| (g.count as f64 * need as f64 / total.max(1) as f64).round() as usize)
                .collect();
            let drift = need as i64 - counts.iter().sum::<usize>() as i64;
            if let Some(last) = counts.last_mut() {
                *last = (*last as i64 + drift).max(0) as usize;
            }
            let groups: Vec<String> = self
                .scale_groups
                .iter()
                .zip(&counts)
                .map(|(g, c)| format!("(count: {c}, low: {}, high: {})", g.low, g.high))
                .collect();
            bail!(
                "the scale groups hold {total} motions, but {} bridges x {} motions need {need}: edit `scale_groups` so \
                 that their counts sum to {need}, e.g. scale_groups: [{}]",
                self.n_bridges,
                self.motions_per_bridge,
                groups.join(", ")
            );
        }
        Ok(())
    }
}

/// The resolved configuration's file in a study directory.
pub const CONFIG_FILE: &str = "study_config.ron";

/// The configuration as RON (what `study_config.ron` holds and the hash covers).
pub fn config_ron(cfg: &StudyConfig) -> Result<String> {
    Ok(ron::ser::to_string_pretty(cfg, ron::ser::PrettyConfig::default())?)
}

/// FNV-1a 64 of the configuration's RON and the rockfrag version: shards of one
/// configuration carry the same hash, and the merge refuses a mismatch.
pub fn config_hash(cfg: &StudyConfig) -> Result<String> {
    Ok(crate::io::fnv1a_hex(&format!("{}\n{}", env!("CARGO_PKG_VERSION"), config_ron(cfg)?)))
}

/// The validation of a study (`validation` of the configuration).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Validation {
    /// Held-out bridges K.
    pub bridges: usize,
    /// Seed of their population, and of the cloud's motions and design.
    pub seed: u64,
    /// Motions per bridge of the held-out cloud (a).
    pub motions: usize,
    /// Records of the study's motion set for the stripes (b), evenly spaced (0: all).
    pub records: usize,
    /// Stripes of (b), `IM:FROM:TO:N` (PGV).
    pub stripes: String,
    /// The sweep of (b), `FROM:TO:N`.
    pub alphas: String,
}

impl Default for Validation {
    /// K = 12 bridges, seed 20261224, 40 motions each, 50 records on 6 PGV stripes from
    /// 0.25 to 2 m/s, alpha pi/20 to pi/8 in 4.
    fn default() -> Self {
        Validation {
            bridges: 12,
            seed: 20261224,
            motions: 40,
            records: 50,
            stripes: "pgv:0.25:2.0:6".into(),
            alphas: "pi/20:pi/8:4".into(),
        }
    }
}

impl Validation {
    /// Checks the values (the stripes and alphas as `assess` takes them).
    pub fn check(&self) -> Result<()> {
        if self.bridges == 0 {
            bail!("validation: bridges 0: at least one held-out bridge");
        }
        if self.motions == 0 {
            bail!("validation: motions 0: at least one motion per held-out bridge");
        }
        let st = Stripes::parse(&self.stripes).map_err(|e| crate::StudyError::Invalid(format!("validation: {e}")))?;
        if st.im != StripeIm::Pgv {
            bail!("validation: stripes {:?}: the model sets are PGV models; use pgv:FROM:TO:N", self.stripes);
        }
        parse_alphas(&self.alphas).map_err(|e| crate::StudyError::Invalid(format!("validation: {e}")))?;
        Ok(())
    }
}

/// Training cases where decisions are made (issue 39, item 4): `bridges` of the
/// population's bridges (evenly spaced ids), each copied at every alpha of `alphas` with
/// its footing resized (`Bridge::with_alpha`), under `records` records of the study's
/// motion set per PGV stripe of `stripes`, each drawn at random (one seeded stream per
/// bridge) among the records whose scale factor to the level lies within the stripes'
/// caps [0.2, 5]. One motion is one as-built analysis and one rocking analysis per
/// alpha (the main impact rule).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DecisionCases {
    /// Bridges of the population copied (a population of fewer bridges copies all of
    /// them).
    pub bridges: usize,
    /// Records per bridge and stripe.
    pub records: usize,
    /// Stripes `pgv:FROM:TO:N`.
    pub stripes: String,
    /// The sweep `FROM:TO:N`, as `rockfrag assess --alphas`.
    pub alphas: String,
    /// Seed of the record draws.
    pub seed: u64,
}

impl DecisionCases {
    /// The bridges copied from a population of `n_bridges` (`bridges`, or all of them),
    /// the stripes and the alphas, parsed and checked.
    pub fn parse(&self, n_bridges: usize) -> Result<(usize, Stripes, Vec<f64>)> {
        let bad = |e: rockfrag_assess::AssessError| crate::StudyError::Invalid(format!("decision_cases: {e}"));
        if self.bridges == 0 || n_bridges == 0 {
            bail!("decision_cases: bridges {}: at least one bridge to copy", self.bridges);
        }
        if self.records == 0 {
            bail!("decision_cases: records 0: at least one record per bridge and stripe");
        }
        let st = Stripes::parse(&self.stripes).map_err(bad)?;
        if st.im != StripeIm::Pgv {
            bail!("decision_cases: stripes {:?}: the model sets are PGV models; use pgv:FROM:TO:N", self.stripes);
        }
        Ok((self.bridges.min(n_bridges), st, parse_alphas(&self.alphas).map_err(bad)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fewer bridges than the default groups hold: the message gives the edit, the
    /// default groups' shares rescaled to the motions needed.
    #[test]
    fn scale_groups_that_do_not_fit_the_bridges_say_what_to_edit() {
        let mut c = StudyConfig::default_study();
        c.n_bridges = 20;
        let e = c.validate().unwrap_err().to_string();
        let need = 20 * c.motions_per_bridge;
        assert!(e.contains(&format!("edit `scale_groups` so that their counts sum to {need}")), "{e}");
        let total: usize = c.scale_groups.iter().map(|g| g.count).sum();
        let first = (c.scale_groups[0].count as f64 * need as f64 / total as f64).round() as usize;
        assert!(e.contains(&format!("scale_groups: [(count: {first}, low: {}", c.scale_groups[0].low)), "{e}");
        assert!(e.contains(&format!("(count: {}, low: {}", need - first, c.scale_groups[1].low)), "{e}");
    }
}
