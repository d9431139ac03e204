//! The results of a study as data: [`StudyResults`] holds every number `report.md` and
//! `summary.json` show (serialisable, named fields only, so the report's templates read
//! them by name), and [`Analysis`] adds what the figures are drawn from (the typed
//! table, the fitted models and their bootstrap replicates).

use super::curves::McCheck;
use super::learning::{Bootstrap, Learned, ModelReport};
use super::summary::{ClassCounts, NotFitted, Summary};
use super::{decision, im_choice, outcomes, stripes};
use crate::table::Table;
use rockfrag_dynamics::ImpactRule;
use serde::Serialize;

/// What the configuration and the inputs say of the set-up.
#[derive(Debug, Clone, Serialize)]
pub struct Setup {
    /// Bridges.
    pub n_bridges: usize,
    /// Seed of the population.
    pub population_seed: u64,
    /// Largest |rank correlation| between sampled columns before and after Iman-Conover.
    pub rank_correlation: RankCorrelation,
    /// Bridges redrawn within their strata (their first column could not carry the
    /// deck).
    pub redrawn: Vec<Redrawn>,
    /// Cases.
    pub n_cases: usize,
    /// Records the design uses.
    pub records_used: usize,
    /// Fewest and most uses of one record.
    pub record_uses: RecordUses,
    /// The motion source's label.
    pub motion_source: String,
    /// The motion set is `PaperLike`.
    pub paper_like: bool,
    /// Scale factors come from the selection (the scale groups do not apply).
    pub explicit_motions: bool,
    /// Scale groups.
    pub scale_groups: Vec<rockfrag_sampling::ScaleGroup>,
    /// Main impact rule.
    pub impact_rule: String,
    /// The other rules run.
    pub other_rules: Vec<String>,
    /// Footing model (`Sampled`, `Massless`).
    pub footing: String,
    /// RK4 step w h.
    pub rocking_omega_h: f64,
    /// Free-vibration tail of the rocking analyses, s.
    pub rocking_tail_s: f64,
    /// As-built hysteresis rule.
    pub hysteresis: String,
    /// The as-built model (`fibre` or `sdof`).
    pub asbuilt: String,
    /// The fibre column's integration along its height, in words.
    pub fibre_integration: String,
    /// The other as-built model runs too.
    pub compare_asbuilt: bool,
    /// Free-vibration tail of the as-built analyses, s.
    pub fixed_base_tail_s: f64,
    /// Stepwise p-values to enter and to leave.
    pub p_enter: f64,
    /// Stepwise p-value to leave.
    pub p_remove: f64,
    /// Cross-validation folds and seed.
    pub folds: usize,
    /// Seed of the folds.
    pub cv_seed: u64,
    /// How P(D > C) is computed (`closed form`, `Monte Carlo with N = ...`).
    pub method: String,
    /// PGV levels of the curves, and their range, m/s.
    pub pgv_levels: usize,
    /// Lowest level, m/s.
    pub pgv_from_m_s: f64,
    /// Highest level, m/s.
    pub pgv_to_m_s: f64,
    /// Monte Carlo samples per level and seed of the check.
    pub mc_samples: usize,
    /// Seed of the Monte Carlo check.
    pub mc_seed: u64,
    /// The Monte Carlo check on the Fig. 21 curves.
    pub mc_check: McCheck,
    /// Failed analyses.
    pub failures: usize,
}

/// The motion set (section 3.2).
#[derive(Debug, Clone, Serialize)]
pub struct MotionSummary {
    /// How the set was built.
    pub notes: Vec<String>,
    /// Cases.
    pub n_cases: usize,
    /// Scaled PGV 5/50/95 %, m/s.
    pub pgv_quantiles_m_s: Quantiles,
    /// Paper-like set: the paper-implied scaled PGV 5/50/95 % for these scale factors.
    pub paper_implied_quantiles_m_s: Option<Quantiles>,
    /// The preset's unscaled target (median m/s).
    pub paper_target: Lognormal,
    /// The target solved again on this study's own cases, or why not.
    pub implied_again: Option<std::result::Result<Lognormal, String>>,
}

/// One row of the population and motion quantile table (Figs. 6 and 7).
#[derive(Debug, Clone, Serialize)]
pub struct QuantileRow {
    /// Quantity and unit.
    pub name: String,
    /// 5, 50, 95 %.
    pub q: Quantiles,
    /// The paper's figure.
    pub paper: String,
}

/// The response classes of each rule and what the paper's equations expect.
#[derive(Debug, Clone, Serialize)]
pub struct ClassTable {
    /// Each rule's counts, the main rule first.
    pub rules: Vec<RuleClasses>,
    /// Paper-like set: Eqs. (10)-(11) on these cases with the paper-implied lognormal.
    pub paper_expected: Option<ExpectedClasses>,
}

/// A fitted model with the paper's equation beside it.
#[derive(Debug, Clone, Serialize)]
pub struct EquationRow {
    /// `Eq. (10)` ...
    pub equation: &'static str,
    /// The refit.
    pub report: ModelReport,
    /// The printed coefficients (intercept first).
    pub paper_coefficients: Vec<f64>,
    /// The paper's CV figure and error term.
    pub paper_performance: PaperPerformance,
}

/// The paper's performance figures of Eqs. (10)-(15): (key, equation, CV metric, error
/// term). The printed coefficients are those of [`ModelSet::paper`].
pub const PAPER_PERFORMANCE: [(&str, &str, &str, &str); 6] = [
    ("p_uplift", "Eq. (10)", "accuracy 94 %, recall 96 %", "-"),
    ("p_overturn_given_uplift", "Eq. (11)", "accuracy 81 %, recall 81 % (w = 0.9 n1/n2)", "-"),
    ("drift_full_contact", "Eq. (12)", "CV R^2 0.81", "variance 0.18"),
    ("drift_rocking", "Eq. (13)", "CV R^2 0.89", "variance 0.03"),
    ("theta_rocking", "Eq. (14)", "CV R^2 0.72", "variance 0.40"),
    ("drift_asbuilt", "Eq. (15)", "CV R^2 0.90", "dispersion 0.35 (variance 0.1225)"),
];

/// The admissible slenderness of one model set.
#[derive(Debug, Clone, Serialize)]
pub struct DesignRow {
    /// Model set label (`study, paper form`, `paper (as printed)`, ...).
    pub label: String,
    /// Admissible alpha range, rad.
    #[serde(serialize_with = "rockfrag_fragility::named_range::serialize")]
    pub admissible: Option<(f64, f64)>,
}

/// The case-resampling bootstrap and what survives it.
#[derive(Debug, Clone, Serialize)]
pub struct BootstrapSummary {
    /// Replicates B.
    pub replicates: usize,
    /// The stepwise selection was rerun in every resample.
    pub reselect: bool,
    /// Logistic refits by Firth.
    pub firth_refits: usize,
    /// Replicates left out.
    pub skipped: usize,
    /// This study's admissible range (paper form).
    #[serde(serialize_with = "rockfrag_fragility::named_range::serialize")]
    pub admissible: Option<(f64, f64)>,
    /// Share of resamples with a non-empty range.
    pub nonempty_share: f64,
    /// Among those, 5-95 % of the lower and upper ends, rad.
    pub ends: Option<EndBands>,
    /// The stepwise models' admissible range and share of resamples with one.
    #[serde(serialize_with = "rockfrag_fragility::named_range::serialize")]
    pub stepwise_admissible: Option<(f64, f64)>,
    /// Share of stepwise resamples with a non-empty range.
    pub stepwise_nonempty_share: f64,
    /// Share of resamples in which alpha is admissible, every fifth alpha of the sweep.
    pub alpha_shares: Vec<AlphaShare>,
    /// The PGV of the conclusions (the level nearest 0.5 m/s), m/s.
    pub conclusion_pgv_m_s: f64,
    /// Share of resamples with P_C below as-built DS1 there.
    pub column_lower_share: f64,
    /// Share of resamples with P_O below as-built DS4 there.
    pub overturn_lower_share: f64,
}

/// Mean annual frequency of one damage state on the example hazard curve.
#[derive(Debug, Clone, Serialize)]
pub struct RiskRow {
    /// Damage state.
    pub state: String,
    /// Annual rate.
    pub rate: f64,
    /// Bootstrap 5 % and 95 %.
    pub band: Band,
    /// 50-year probability.
    pub p_50_years: f64,
}

/// The impact rules side by side.
#[derive(Debug, Clone, Serialize)]
pub struct RuleRow {
    /// Rule.
    pub rule: String,
    /// Classes.
    pub classes: ClassCounts,
    /// Impacts over all cases.
    pub impacts: f64,
    /// Impacts that would have gained energy.
    pub energy_gain: f64,
    /// Chatter sequences ended at their accumulation point.
    pub truncated: f64,
    /// Admissible alpha of the rule's paper-form refit.
    #[serde(serialize_with = "rockfrag_fragility::named_range::serialize")]
    pub admissible: Option<(f64, f64)>,
}

/// One coefficient of the paper-form models under every rule.
#[derive(Debug, Clone, Serialize)]
pub struct RuleCoefficient {
    /// Model key.
    pub model: String,
    /// Term (`intercept` or a predictor).
    pub term: String,
    /// Value under each rule (None: the rule's model lacks it).
    pub values: Vec<Option<f64>>,
}

/// The impact-rule section.
#[derive(Debug, Clone, Serialize)]
pub struct ImpactRules {
    /// Cases flagged `coarse_sampling`.
    pub coarse: f64,
    /// Rows, the main rule first (only the main rule when the others were not run).
    pub rows: Vec<RuleRow>,
    /// The other rules were run.
    pub compared: bool,
    /// Landings under the main rule.
    pub landings: Landings,
    /// Paper-form coefficients under each rule.
    pub coefficients: Vec<RuleCoefficient>,
    /// Largest relative change of a slope coefficient from the main rule.
    pub max_relative_change: f64,
    /// Full-contact counts across the rules.
    pub full_contact_spread: Spread,
    /// Overturned counts across the rules.
    pub overturned_spread: Spread,
    /// The admissible ranges agree within 0.02 rad.
    pub designs_agree: bool,
    /// No rule has an admissible range.
    pub all_none: bool,
}

/// The training cases where the decision is made (`crate::run::decision`), and what
/// they add where the cloud is thin.
#[derive(Debug, Clone, Serialize)]
pub struct DecisionCasesResults {
    /// Population bridges copied (distinct in the table).
    pub bridges: usize,
    /// Records per bridge and stripe.
    pub records: usize,
    /// The stripes, as configured.
    pub stripes: String,
    /// The alpha sweep, as configured.
    pub alphas: String,
    /// Alphas of the sweep.
    pub alpha_count: usize,
    /// Motions (each one as-built analysis).
    pub motions: usize,
    /// Analysed cases (rocking analyses).
    pub cases: usize,
    /// Their classes under the main rule.
    pub classes: ClassCounts,
    /// Overturned cases with alpha above pi/14.
    pub overturned_above_pi_14: CloudAndDecision,
    /// Uplifted cases with alpha above 0.3 rad and f_r PGV / (g tan alpha) in [0.4, 0.8],
    /// where P(O|U) turns.
    pub uplifted_in_the_turn: CloudAndDecision,
}

/// A count in the cloud and in the decision cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct CloudAndDecision {
    /// In the cloud.
    pub cloud: usize,
    /// In the decision cases.
    pub decision: usize,
}

impl DecisionCasesResults {
    /// The counts of the decision table `d` beside the cloud `cloud` (`design`: the
    /// records, stripes and alphas as configured).
    pub fn new(cloud: &Table, d: &Table, design: &crate::config::DecisionCases) -> crate::Result<Self> {
        use rockfrag_dynamics::ResponseClass::{FullContact, Overturned};
        let counts = |t: &Table| -> crate::Result<[usize; 2]> {
            let (a, c, pgv, fr) =
                (t.floats("alpha_rad")?, t.class("class")?, t.floats("pgv_m_s")?, t.floats("fr_rad_s")?);
            let mut out = [0usize; 2];
            for i in 0..t.n {
                out[0] += usize::from(c[i] == Some(Overturned) && a[i] > std::f64::consts::PI / 14.0);
                let x = fr[i] * pgv[i] / (rockfrag_motions::STANDARD_GRAVITY_M_S2 * a[i].tan());
                let up = c[i].is_some_and(|k| k != FullContact);
                out[1] += usize::from(up && a[i] > 0.3 && (0.4..=0.8).contains(&x));
            }
            Ok(out)
        };
        let (cl, de) = (counts(cloud)?, counts(d)?);
        let classes = ClassCounts::of(d.class("class")?);
        Ok(DecisionCasesResults {
            bridges: d.f("bridge_id")?.iter().map(|x| *x as u64).collect::<std::collections::BTreeSet<_>>().len(),
            records: design.records,
            stripes: design.stripes.clone(),
            alphas: design.alphas.clone(),
            alpha_count: crate::config::parse_alphas(&design.alphas)
                .map_err(|e| crate::StudyError::Invalid(format!("decision_cases: {e}")))?
                .len(),
            motions: d.f("asbuilt_drift_ratio")?.iter().filter(|x| x.is_finite()).count(),
            cases: classes.full_contact + classes.rocking + classes.overturned,
            classes,
            overturned_above_pi_14: CloudAndDecision { cloud: cl[0], decision: de[0] },
            uplifted_in_the_turn: CloudAndDecision { cloud: cl[1], decision: de[1] },
        })
    }
}

/// Every number of the report and of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct StudyResults {
    /// rockfrag's version.
    pub version: String,
    /// Set-up.
    pub setup: Setup,
    /// The motion set.
    pub motions: MotionSummary,
    /// Population and motion quantiles.
    pub quantiles: Vec<QuantileRow>,
    /// Response classes.
    pub classes: ClassTable,
    /// The paper's forms refitted.
    pub equations: Vec<EquationRow>,
    /// Stepwise models.
    pub stepwise: Vec<ModelReport>,
    /// Size of the stepwise candidate pool.
    pub stepwise_pool: usize,
    /// Size of the as-built drift's candidate pool (`learning::ASBUILT_POOL`).
    pub asbuilt_pool: usize,
    /// The training cases where the decision is made (None without them).
    pub decision_cases: Option<DecisionCasesResults>,
    /// Exploratory selections over every IM.
    pub full_pool: Vec<PoolSelection>,
    /// Models not fitted.
    pub not_fitted: Vec<NotFitted>,
    /// Weight sensitivity of P(O|U) and its balance point.
    pub weights: Option<WeightSensitivity>,
    /// What the paper's class-balancing weight of P(O|U) does to the probabilities.
    pub weighting: Weighting,
    /// Admissible slenderness of every model set.
    pub designs: Vec<DesignRow>,
    /// The bootstrap.
    pub bootstrap: BootstrapSummary,
    /// Risk on the example hazard curve.
    pub risk: Vec<RiskRow>,
    /// Fragility straight from the outcomes.
    pub outcomes: outcomes::OutcomeFragility,
    /// Efficiency and sufficiency of candidate IMs.
    pub im_choice: im_choice::ImChoice,
    /// Multiple stripes.
    pub stripes: Option<stripes::StripeResults>,
    /// The impact rules.
    pub impact_rules: ImpactRules,
    /// The slenderness decision explained.
    pub decision: decision::DecisionResults,
    /// The rocking model's column against the as-built one in full contact.
    pub column_match: Option<super::column_match::ColumnMatch>,
    /// The Fig. 21 bridge by direct simulation (`direct` of the configuration; filled by
    /// `Study::direct` after the analysis).
    pub direct: Option<crate::assess::direct::DirectSummary>,
    /// The surrogates against direct simulation on held-out bridges (`validation` of the
    /// configuration; filled by `Study::validate`).
    pub validation: Option<crate::analysis::validation::ValidationResults>,
    /// The study's one answer (`analysis::answer`; filled by `Study::answer`).
    pub answer: Option<super::answer::StudyAnswer>,
    /// `summary.json`.
    pub summary: Summary,
}

/// The class models' calibration and what the paper's weighting of P(O|U) does to the
/// Fig. 21 bridge's overturning probability (issue 39).
#[derive(Debug, Clone, Serialize)]
pub struct Weighting {
    /// The paper's minority weight (the balance point), None without a P(O|U) fit.
    pub weight: Option<f64>,
    /// Out-of-fold calibration of each class model and fit.
    pub calibration: Vec<super::learning::Calibration>,
    /// P_O of the Fig. 21 bridge by the unweighted, weighted and prior-corrected P(O|U).
    pub p_overturn: Vec<WeightingPoint>,
    /// The models selected by held-out error (the set `study, held-out selection`).
    pub held_out: Vec<HeldOutSelection>,
}

/// One model selected by held-out error on folds grouped by bridge.
#[derive(Debug, Clone, Serialize)]
pub struct HeldOutSelection {
    /// Model key.
    pub key: String,
    /// Predictors selected.
    pub predictors: Vec<String>,
    /// Its coefficients, intercept first.
    pub coefficients: Vec<f64>,
    /// The path: predictors and pooled out-of-fold negative log-likelihood (nats per
    /// case) per step.
    pub steps: Vec<rockfrag_learn::SelectionStep>,
}

/// P_O at one alpha and PGV by the three fits of P(O|U) (the rest of the paper form the
/// same).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WeightingPoint {
    /// Slenderness, rad.
    pub alpha_rad: f64,
    /// PGV, m/s.
    pub pgv_m_s: f64,
    /// Unweighted MLE (the study's).
    pub calibrated: f64,
    /// The paper's weighting.
    pub weighted: f64,
    /// The paper's weighting, prior-corrected.
    pub corrected: f64,
}

/// Everything the report is rendered from: the typed cases table, the fitted models and
/// their bootstrap replicates (for the figures), and the results.
#[derive(Debug)]
pub struct Analysis {
    /// The cases table.
    pub table: Table,
    /// The main rule's models.
    pub learned: Learned,
    /// The other rules' models.
    pub others: Vec<(ImpactRule, Learned)>,
    /// Bootstrap replicates of the main rule's models.
    pub boot: Bootstrap,
    /// PGV levels of the curves, m/s.
    pub pgvs: Vec<f64>,
    /// `fragility.csv`: the Fig. 21 bridge's paper-form curves with their bootstrap band
    /// ([`banded_curves_csv`], from the curves the bootstrap summary computes).
    pub fragility_csv: String,
    /// Every number of the report.
    pub results: StudyResults,
    /// The direct assessment of the Fig. 21 bridge (for its figures).
    pub direct: Option<crate::assess::Assessment>,
}

/// Three quantiles of a quantity: 5, 50 and 95 %.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quantiles {
    /// 5 %.
    pub p5: f64,
    /// 50 %.
    pub p50: f64,
    /// 95 %.
    pub p95: f64,
}

impl From<[f64; 3]> for Quantiles {
    fn from([p5, p50, p95]: [f64; 3]) -> Quantiles {
        Quantiles { p5, p50, p95 }
    }
}

/// A lognormal distribution of a quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Lognormal {
    /// Median, in the quantity's unit.
    pub median: f64,
    /// Dispersion (standard deviation of the logarithm).
    pub dispersion: f64,
}

/// A 5-95 % band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Band {
    /// 5 %.
    pub lo: f64,
    /// 95 %.
    pub hi: f64,
}

/// The largest |rank correlation| between sampled columns, before and after the
/// Iman-Conover restructuring.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RankCorrelation {
    /// Before.
    pub before: f64,
    /// After.
    pub after: f64,
}

/// A bridge redrawn within its Latin-hypercube strata.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Redrawn {
    /// Bridge id.
    pub bridge: usize,
    /// Redraws it took.
    pub redraws: usize,
}

/// How often the design uses one record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct RecordUses {
    /// Fewest uses.
    pub fewest: usize,
    /// Most uses.
    pub most: usize,
}

/// The response classes of one impact rule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RuleClasses {
    /// Rule.
    pub rule: String,
    /// Counts.
    pub classes: ClassCounts,
}

/// Expected class counts (fractional: sums of probabilities).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExpectedClasses {
    /// Full contact.
    pub full_contact: f64,
    /// Rocking.
    pub rocking: f64,
    /// Overturned.
    pub overturned: f64,
}

/// The paper's performance figures of one equation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PaperPerformance {
    /// Its cross-validation figure.
    pub metric: &'static str,
    /// Its error term.
    pub error: &'static str,
}

/// An exploratory stepwise selection over the full IM pool.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoolSelection {
    /// Model key.
    pub key: String,
    /// Predictors selected.
    pub selected: Vec<String>,
    /// Fit score (R^2 or accuracy), when there is one.
    pub score: Option<f64>,
}

/// The weight sensitivity of P(O|U) (Fig. 11).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WeightSensitivity {
    /// Every factor tried.
    pub points: Vec<rockfrag_learn::WeightPoint>,
    /// The balance point.
    pub balance: rockfrag_learn::WeightPoint,
}

/// 5-95 % bands of the two ends of the bootstrap's non-empty admissible ranges, rad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EndBands {
    /// Lower end, 5 %.
    pub lower_lo_rad: f64,
    /// Lower end, 95 %.
    pub lower_hi_rad: f64,
    /// Upper end, 5 %.
    pub upper_lo_rad: f64,
    /// Upper end, 95 %.
    pub upper_hi_rad: f64,
}

/// The share of bootstrap resamples in which one alpha is admissible.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AlphaShare {
    /// Alpha, rad.
    pub alpha_rad: f64,
    /// Share of resamples.
    pub share: f64,
}

/// Landings under the main impact rule, over all cases.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Landings {
    /// Flat.
    pub flat: f64,
    /// On the new corner.
    pub corner: f64,
}

/// A class count across the impact rules.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Spread {
    /// Lowest.
    pub lowest: usize,
    /// Highest.
    pub highest: usize,
    /// It depends on the rule (spread above 15 % of the highest).
    pub depends_on_rule: bool,
}
