//! Stage 5: the learning of section 4 from the typed cases table: the stepwise and
//! paper-form models of every class and demand (Eqs. (10)-(15)), their cross-validation,
//! the weight sensitivity of P(O|U), and the case-resampling bootstrap.

use crate::config::StudyConfig;
use crate::table::{CaseStatus, SCENARIO_COLUMNS, SCENARIO_WIDTH, Table};
use crate::{Context, Result, bail};
use rockfrag_dynamics::ResponseClass;
use rockfrag_fragility::{ClassModel, DemandModel, LinearPredictor, ModelSet, Predictor, Scenario};
use rockfrag_learn::{
    Criterion, Dataset, Family, Fit, HeldOutLoss, SelectionStep, WeightPoint, Weights, stepwise, weight_sensitivity,
};

mod bootstrap;
mod calibration;
mod fits;
mod report;
mod scenarios;
pub use bootstrap::{Bootstrap, bootstrap};
pub use calibration::Calibration;
use calibration::{BRIDGE_COLUMN, bridge_folds, calibration};
use fits::{logit_report, ols_report};
pub use report::ModelReport;
use scenarios::scenario_at;
pub use scenarios::table_scenarios;

/// The candidates that the fragility sample case defines (PGV, omega_p, omega_v, CAV_2
/// and the bridge parameters): the pool of the models that go into `models.ron`, so the
/// curves of Figs. 14-21 can be drawn from them (section 4.2: PGV is kept as the
/// intensity measure "which would in general favor the development and comparisons of
/// the system fragility curves").
pub const FRAGILITY_POOL: &[Predictor] = &[
    Predictor::LnPgvOverGTanA,
    Predictor::LnFrPgvOverGTanA,
    Predictor::LnPgvOverWnHe,
    Predictor::LnGTanAOverWn2He,
    Predictor::LnPgvOverFrHe,
    Predictor::LnOmegaVTerm,
    Predictor::LnTanA,
    Predictor::LnFrCav2OverG,
    Predictor::LnFrPgvOverG,
    Predictor::LnOmegaPTerm,
    Predictor::LnGOverWn2He,
    Predictor::LnZeta,
    Predictor::LnOmegaPOverWn,
    Predictor::LnOmegaVOverFr,
    Predictor::LnOmegaVOverWn,
    Predictor::LnWnOverFr,
    Predictor::LnOmegaPOverFr,
    Predictor::LnRestitution,
    Predictor::LnOnePlusMfOverM,
    Predictor::LnIfOverMR2,
];

/// The footing's predictors (issue 39): offered only where the rocking analyses rock a
/// footing (`FootingModel::Sampled`); a study of the paper's massless footing has none,
/// whatever the population's footing columns say.
pub const FOOTING: &[Predictor] = &[Predictor::LnOnePlusMfOverM, Predictor::LnIfOverMR2];

/// The candidates of the as-built column's drift model: the predictors of
/// [`FRAGILITY_POOL`] that read neither alpha nor f_r, which are the
/// rocking footing's geometry (R = sqrt(H_e^2 + b^2)) and of which the fixed-base column
/// knows nothing. Offered them, a fit on the cloud takes f_r as a proxy of the bridge's
/// size, and the as-built probability of a bridge then changes with its footing.
pub const ASBUILT_POOL: &[Predictor] = &[
    Predictor::LnPgvOverWnHe,
    Predictor::LnOmegaPTerm,
    Predictor::LnGOverWn2He,
    Predictor::LnZeta,
    Predictor::LnOmegaPOverWn,
    Predictor::LnOmegaVOverWn,
];

/// The stepwise candidate pool of the model `key`: [`ASBUILT_POOL`] for the as-built
/// drift, else [`FRAGILITY_POOL`] without [`FOOTING`] in a study of the massless
/// footing.
pub fn pool_of(cfg: &StudyConfig, key: &str) -> Vec<Predictor> {
    if key == "drift_asbuilt" {
        return ASBUILT_POOL.to_vec();
    }
    let massless = cfg.footing == crate::config::FootingModel::Massless;
    FRAGILITY_POOL.iter().copied().filter(|p| !(massless && FOOTING.contains(p))).collect()
}

/// The paper form with P(O|U) fitted as the paper fits it, with the minority weight of
/// the accuracy-recall balance point (Fig. 11), and the same fit prior-corrected (King
/// and Zeng 2001): the two model sets that show what the weighting does to the curves
/// and to the answer (issue 39).
#[derive(Debug, Clone)]
pub struct PaperWeighting {
    /// The weighted P(O|U) fit.
    pub report: ModelReport,
    /// The paper form with the weighted P(O|U) (`study_paper_weighting`).
    pub weighted: ModelSet,
    /// The paper form with the weighted P(O|U), its intercept less ln w
    /// (`study_paper_weighting_prior_corrected`).
    pub corrected: ModelSet,
}

impl PaperWeighting {
    fn new(paper_form: &ModelSet, m: &ModelReport) -> Result<PaperWeighting> {
        let w = m.minority_weight.map_or(Weights::Unit, Weights::Minority);
        let corrected = rockfrag_learn::prior_corrected(&m.coefficients, w)?;
        let set = |coef: &[f64], name: &str, note: &str| -> Result<ModelSet> {
            let fits: Vec<Coefs> = vec![(m.key.clone(), m.predictors.clone(), coef.to_vec(), None)];
            let mut s = model_set_from(&fits, name, format!("{} {note}", paper_form.notes), paper_form)?;
            s.name = name.to_string();
            Ok(s)
        };
        Ok(PaperWeighting {
            weighted: set(
                &m.coefficients,
                "study_paper_weighting",
                "P(O|U) fitted with the paper's class-balancing minority weight (not a calibrated probability).",
            )?,
            corrected: set(
                &corrected,
                "study_paper_weighting_prior_corrected",
                "P(O|U) fitted with the paper's minority weight w, its intercept less ln w (King and Zeng 2001).",
            )?,
            report: m.clone(),
        })
    }
}

/// Everything stage 5 produces.
#[derive(Debug)]
pub struct Learned {
    /// The paper's weighting of P(O|U), for comparison (None when P(O|U) was not fitted).
    pub paper_weighting: Option<PaperWeighting>,
    /// The out-of-fold calibration of the class models (the unweighted fits, and P(O|U)
    /// with the paper's weighting and with its prior correction).
    pub calibration: Vec<Calibration>,
    /// The stepwise models (written to models.ron).
    pub stepwise: ModelSet,
    /// The paper's equation forms refitted to this study's data.
    pub paper_form: ModelSet,
    /// Reports of the stepwise models.
    pub stepwise_reports: Vec<ModelReport>,
    /// Reports of the paper-form refits.
    pub paper_form_reports: Vec<ModelReport>,
    /// Weight sensitivity of P(O|U) (paper form) and its balance point (None when
    /// P(O|U) could not be fitted).
    pub weights: Option<(Vec<WeightPoint>, WeightPoint)>,
    /// Models that could not be fitted (key, reason); the model sets use the paper's
    /// equation for them.
    pub not_fitted: Vec<(String, String)>,
    /// Class counts of the cloud (full contact, rocking, overturned).
    pub classes: (usize, usize, usize),
    /// Rows whose analyses failed.
    pub failed: usize,
    /// Exploratory stepwise selections over the full IM pool (key, selected).
    pub full_pool: Vec<(String, Vec<String>, Option<f64>)>,
    /// Every model selected by its held-out negative log-likelihood on folds grouped by
    /// bridge (`rockfrag_learn::cv_forward_select_with`); a model whose selection cannot
    /// be made keeps its stepwise fit.
    pub held_out: ModelSet,
    /// Reports of those models.
    pub held_out_reports: Vec<ModelReport>,
    /// Their selection paths (key, steps).
    pub held_out_paths: Vec<(String, Vec<SelectionStep>)>,
}

/// Which response columns to learn from (the main impact rule or one of the others).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// `class`, `drift_ratio`, `theta_ratio`.
    Main,
    /// `class_<rule>`, `drift_ratio_<rule>`, `theta_ratio_<rule>`.
    Other(rockfrag_dynamics::ImpactRule),
}

impl Rule {
    /// The column suffix.
    pub fn suffix(&self) -> String {
        match self {
            Rule::Main => String::new(),
            Rule::Other(r) => format!("_{}", r.as_str()),
        }
    }
}

/// The analysed cases of one rule: their classes and responses, and the tables' IM and
/// bridge columns, from which each case's [`Scenario`] is built when a predictor needs
/// it (nothing is copied per case: a 10^6-case table is learned in place). The cloud's
/// cases come first (`n_cloud`), the decision cases after them
/// (`crate::run::decision`).
struct Rows<'t> {
    /// (table, row) of each analysed case.
    at: Vec<(usize, usize)>,
    class: Vec<ResponseClass>,
    drift: Vec<f64>,
    theta: Vec<f64>,
    asbuilt: Vec<f64>,
    /// Failed or unanalysed rows of the cloud.
    failed: usize,
    /// The scenario columns of each table, in the order of [`Rows::scen`].
    cols: Vec<[&'t [f64]; SCENARIO_WIDTH]>,
    /// The bridge of each analysed case (the groups of the grouped folds).
    bridge: Vec<f64>,
    /// Analysed cases of the cloud (the first ones).
    n_cloud: usize,
}

impl Rows<'_> {
    /// Number of analysed cases.
    fn len(&self) -> usize {
        self.at.len()
    }

    /// The scenario of analysed case `k` (accelerations from g to m/s^2).
    fn scen(&self, k: usize) -> Scenario {
        let (t, i) = self.at[k];
        scenario_at(&self.cols[t], i)
    }

    /// Whether analysed case `k` is one of the cloud's.
    fn in_cloud(&self, k: usize) -> bool {
        k < self.n_cloud
    }
}

/// The analysed cases of the cloud `t` and, where given, of the decision cases.
fn rows<'a>(t: &'a Table, decision: Option<&'a Table>, rule: Rule) -> Result<Rows<'a>> {
    let tables: Vec<&Table> = std::iter::once(t).chain(decision).collect();
    rows_with(&tables, rule, "asbuilt_drift_ratio")
}

/// [`rows`] of `tables` (the cloud first) with the as-built drift read from the column
/// `asbuilt`.
fn rows_with<'a>(tables: &[&'a Table], rule: Rule, asbuilt: &str) -> Result<Rows<'a>> {
    let sfx = rule.suffix();
    let mut out = Rows {
        at: vec![],
        class: vec![],
        drift: vec![],
        theta: vec![],
        asbuilt: vec![],
        failed: 0,
        cols: vec![],
        bridge: vec![],
        n_cloud: 0,
    };
    for (ti, t) in tables.iter().enumerate() {
        let status = t.status()?;
        let class = t.class(&format!("class{sfx}"))?;
        let drift = t.f(&format!("drift_ratio{sfx}"))?;
        let theta = t.f(&format!("theta_ratio{sfx}"))?;
        let asb = t.f(asbuilt)?;
        let bridge = t.f("bridge_id")?;
        let mut cols: [&[f64]; SCENARIO_WIDTH] = [&[]; SCENARIO_WIDTH];
        for (c, name) in cols.iter_mut().zip(SCENARIO_COLUMNS) {
            *c = t.floats(name)?;
        }
        out.cols.push(cols);
        for i in 0..t.n {
            let (CaseStatus::Ok, Some(c)) = (status[i], class[i]) else {
                if ti == 0 {
                    out.failed += 1;
                }
                continue;
            };
            out.at.push((ti, i));
            out.class.push(c);
            out.drift.push(drift[i]);
            out.theta.push(theta[i]);
            out.asbuilt.push(asb[i]);
            out.bridge.push(bridge[i]);
        }
        if ti == 0 {
            out.n_cloud = out.at.len();
        }
    }
    Ok(out)
}

/// A dataset of `y` and the `pool` predictors over the rows `idx`. A predictor that is
/// non-finite in some rows (ln of 0: CAV_2 or the exceedance time of a motion that never
/// exceeds g tan(alpha)) is excluded from a candidate pool (`drop_rows` false), so no
/// informative row is lost; in a fixed equation form (`drop_rows` true) the form is the
/// paper's and is kept: those rows are dropped instead and the count is reported (the
/// paper's Eq. (14) is defined only where CAV_2 > 0).
fn dataset(
    r: &Rows,
    idx: &[usize],
    y: &dyn Fn(usize) -> f64,
    pool: &[Predictor],
    drop_rows: bool,
) -> Result<(Dataset, Vec<Predictor>, usize, Vec<String>)> {
    // Indices into `pool` of the predictors kept, and their values; an excluded
    // predictor's column is dropped as soon as it is computed (a 10^6-case dataset holds
    // only the kept columns).
    let mut keep = Vec::new();
    let mut excluded = Vec::new();
    let mut vals: Vec<Vec<f64>> = Vec::new();
    for (j, p) in pool.iter().enumerate() {
        let v: Vec<f64> = idx.iter().map(|&i| p.value(&r.scen(i)).unwrap_or(f64::NAN)).collect();
        // A candidate that does not vary (a footing predictor of a massless footing) says
        // nothing and would make the design rank-deficient: excluded too.
        let constant = v.first().is_some_and(|f| v.iter().all(|x| x == f));
        if !drop_rows && (constant || v.iter().any(|x| !x.is_finite())) {
            excluded.push(p.name().to_string());
            vals.push(Vec::new());
        } else {
            keep.push(j);
            vals.push(v);
        }
    }
    let ys: Vec<f64> = idx.iter().map(|&i| y(i)).collect();
    let ok: Vec<usize> =
        (0..idx.len()).filter(|&k| ys[k].is_finite() && keep.iter().all(|&j| vals[j][k].is_finite())).collect();
    let dropped = idx.len() - ok.len();
    let mut names = vec!["y".to_string()];
    let all = ok.len() == idx.len();
    let mut cols = vec![if all { ys } else { ok.iter().map(|&k| ys[k]).collect::<Vec<f64>>() }];
    for &j in &keep {
        names.push(pool[j].name().to_string());
        // Every row kept: the column moves into the dataset instead of being copied.
        cols.push(if all { std::mem::take(&mut vals[j]) } else { ok.iter().map(|&k| vals[j][k]).collect() });
    }
    drop(vals);
    // The bridge of each row, for folds grouped by bridge (not a predictor).
    names.push(BRIDGE_COLUMN.to_string());
    cols.push(ok.iter().map(|&k| r.bridge[idx[k]]).collect());
    let keep = keep.into_iter().map(|j| pool[j]).collect();
    Ok((Dataset::new(names, cols)?, keep, dropped, excluded))
}

fn lp_of(predictors: &[String], coef: &[f64]) -> Result<LinearPredictor> {
    let terms = predictors
        .iter()
        .zip(&coef[1..])
        .map(|(n, b)| Predictor::from_name(n).map(|p| (p, *b)).with_context(|| format!("unknown predictor {n}")))
        .collect::<Result<Vec<_>>>()?;
    Ok(LinearPredictor { intercept: coef[0], terms })
}

fn names(ps: &[Predictor]) -> Vec<String> {
    ps.iter().map(|p| p.name().to_string()).collect()
}

/// Exploratory selection: (key, selected predictors, fit score).
type FullPool = (String, Vec<String>, Option<f64>);
/// Weight sensitivity points and the balance point.
type Sensitivity = (Vec<WeightPoint>, WeightPoint);
/// One model's paper-form and stepwise reports, its exploratory selection, weights and
/// (P(O|U) only) the paper form fitted with the paper's class-balancing weight.
struct Fitted {
    paper_form: ModelReport,
    stepwise: ModelReport,
    full_pool: Option<FullPool>,
    weights: Option<Sensitivity>,
    paper_weighting: Option<ModelReport>,
    calibration: Vec<Calibration>,
    held_out: Option<(ModelReport, Vec<SelectionStep>)>,
}

/// The most predictors the held-out selection of a model takes.
pub const HELD_OUT_MAX_TERMS: usize = 5;
/// The most cases the held-out selection scores candidates on (a larger table: every
/// k-th case), so that a 10^6-case study selects in seconds, not hours.
pub const HELD_OUT_MAX_ROWS: usize = 20_000;

struct Spec<'a> {
    key: &'a str,
    /// The model's cases: the cloud's and the decision cases'.
    idx: Vec<usize>,
    y: Box<dyn Fn(usize) -> f64 + 'a>,
    logistic: bool,
    paper: Vec<Predictor>,
}

/// The six models of the study over the rows `pool` (case indices, repeats allowed:
/// a bootstrap replicate): key, rows of its class, response, family and the paper's
/// predictors (Eqs. (10)-(15)).
fn specs<'a>(r: &'a Rows, pool: &[usize]) -> Vec<Spec<'a>> {
    use Predictor::*;
    use ResponseClass::{FullContact, Overturned, Rocking};
    let of = |c: ResponseClass| -> Vec<usize> { pool.iter().cloned().filter(|&i| r.class[i] == c).collect() };
    let up: Vec<usize> = pool.iter().cloned().filter(|&i| r.class[i] != FullContact).collect();
    let mut out = vec![
        Spec {
            key: "p_uplift",
            idx: pool.to_vec(),
            y: Box::new(|i| if r.class[i] == FullContact { 0.0 } else { 1.0 }),
            logistic: true,
            paper: vec![LnPgvOverGTanA],
        },
        Spec {
            key: "p_overturn_given_uplift",
            idx: up,
            y: Box::new(|i| if r.class[i] == Overturned { 1.0 } else { 0.0 }),
            logistic: true,
            paper: vec![LnFrPgvOverGTanA],
        },
        Spec {
            key: "drift_full_contact",
            idx: of(FullContact),
            y: Box::new(|i| r.drift[i].ln()),
            logistic: false,
            paper: vec![LnPgvOverWnHe],
        },
        Spec {
            key: "drift_rocking",
            idx: of(Rocking),
            y: Box::new(|i| r.drift[i].ln()),
            logistic: false,
            paper: vec![LnGTanAOverWn2He, LnPgvOverFrHe],
        },
        Spec {
            key: "theta_rocking",
            idx: of(Rocking),
            y: Box::new(|i| r.theta[i].ln()),
            logistic: false,
            paper: vec![LnOmegaVTerm, LnTanA, LnFrCav2OverG, LnFrPgvOverG],
        },
        Spec {
            key: "drift_asbuilt",
            idx: pool.to_vec(),
            y: Box::new(|i| r.asbuilt[i].ln()),
            logistic: false,
            paper: vec![LnPgvOverWnHe, LnOmegaPTerm, LnGOverWn2He, LnZeta],
        },
    ];
    // A decision case's as-built response is on its sweep's first alpha only.
    if let Some(s) = out.iter_mut().find(|s| s.key == "drift_asbuilt") {
        s.idx.retain(|&i| r.in_cloud(i) || r.asbuilt[i].is_finite());
    }
    out
}

impl Spec<'_> {
    /// The model's cases of the cloud alone (the paper's forms learn from these).
    fn cloud(&self, r: &Rows) -> Vec<usize> {
        self.idx.iter().copied().filter(|&i| r.in_cloud(i)).collect()
    }
}

/// One fitted model: key, predictors, coefficients, residual variance (OLS).
type Coefs = (String, Vec<String>, Vec<f64>, Option<f64>);

/// A model set from fitted models; keys without a fit take `fallback`'s model.
fn model_set_from(fits: &[Coefs], name: &str, notes: String, fallback: &ModelSet) -> Result<ModelSet> {
    let get = |k: &str| fits.iter().find(|m| m.0 == k);
    let class = |k: &str, fb: &ClassModel| -> Result<ClassModel> {
        match get(k) {
            Some(m) => Ok(ClassModel { eta: lp_of(&m.1, &m.2)? }),
            None => Ok(fb.clone()),
        }
    };
    let demand = |k: &str, fb: &DemandModel| -> Result<DemandModel> {
        match get(k) {
            Some(m) => Ok(DemandModel { mean: lp_of(&m.1, &m.2)?, variance: m.3.unwrap_or(0.0) }),
            None => Ok(fb.clone()),
        }
    };
    Ok(ModelSet {
        name: name.into(),
        notes,
        p_uplift: class("p_uplift", &fallback.p_uplift)?,
        p_overturn_given_uplift: class("p_overturn_given_uplift", &fallback.p_overturn_given_uplift)?,
        drift_full_contact: demand("drift_full_contact", &fallback.drift_full_contact)?,
        drift_rocking: demand("drift_rocking", &fallback.drift_rocking)?,
        theta_rocking: demand("theta_rocking", &fallback.theta_rocking)?,
        drift_asbuilt: demand("drift_asbuilt", &fallback.drift_asbuilt)?,
    })
}

/// Eq. (15) refitted on the as-built drift of the column `asbuilt` (the other as-built
/// model's `asbuilt_<model>_drift_ratio`): (paper form, stepwise) reports.
pub fn asbuilt_refit(cfg: &StudyConfig, table: &Table, asbuilt: &str) -> Result<(ModelReport, ModelReport)> {
    let r = rows_with(&[table], Rule::Main, asbuilt)?;
    let all: Vec<usize> = (0..r.len()).collect();
    let specs = specs(&r, &all);
    let s = specs.iter().find(|s| s.key == "drift_asbuilt").context("the as-built model")?;
    let crit = Criterion::PValue { enter: cfg.p_enter, remove: cfg.p_remove };
    let f = fit_spec(cfg, &r, s, crit).with_context(|| format!("Eq. (15) on {asbuilt}"))?;
    Ok((f.paper_form, f.stepwise))
}

/// A model set with its as-built model replaced by the paper-form report `pf`.
pub fn with_asbuilt(set: &ModelSet, pf: &ModelReport, name: &str) -> Result<ModelSet> {
    let fits: Vec<Coefs> = vec![(pf.key.clone(), pf.predictors.clone(), pf.coefficients.clone(), pf.residual_variance)];
    let mut out =
        model_set_from(&fits, name, format!("{} Eq. (15) refitted on the other as-built model.", set.notes), set)?;
    out.name = name.to_string();
    Ok(out)
}

/// Cases a bootstrap refit needs: 20 for a logistic model, 10 for a linear one.
pub(super) fn bootstrap_min_rows(logistic: bool) -> usize {
    if logistic { 20 } else { 10 }
}

/// Fits one model: its paper form (with the weight sensitivity of P(O|U)), the stepwise
/// selection over the fragility pool and the exploratory selection over every IM.
///
/// Every logistic model that the fragility curves use as a probability is the
/// unweighted maximum-likelihood fit (Firth's where separated): a calibrated
/// probability (issue 39). The paper fits P(O|U) with the minority weight of its
/// accuracy-recall balance point (section 4.2, Fig. 11), which multiplies the fitted
/// odds of overturning by about that weight (`rockfrag_learn::prior_corrected`); that
/// fit is kept as the `paper weighting` report, beside the calibrated paper form.
fn fit_spec(cfg: &StudyConfig, r: &Rows, s: &Spec, crit: Criterion) -> Result<Fitted> {
    // Twice the bootstrap's minimum, so that a resample of the class falls short of
    // a refit only rarely (P(Poisson(20) < 10) = 0.5 %).
    let min_rows = 2 * bootstrap_min_rows(s.logistic);
    let cloud = s.cloud(r);
    if cloud.len() < min_rows {
        bail!(
            "only {} cases in the class (at least {min_rows} needed: twice the {} a bootstrap refit needs)",
            cloud.len(),
            bootstrap_min_rows(s.logistic)
        );
    }
    // Paper form. Each dataset is dropped before the next is built (a 10^6-case
    // table holds one model's columns at a time).
    let (pf, wts, weighted, calib) = {
        let (d, keep, dropped, excluded) = dataset(r, &cloud, &*s.y, &s.paper, true)?;
        let preds = names(&keep);
        let mut wts = None;
        let mut weighted = None;
        let mut calib = Vec::new();
        let pf = if s.logistic {
            calib.push(calibration(cfg, s.key, "unweighted MLE", &d, &preds, Weights::Unit, false)?);
            if s.key == "p_overturn_given_uplift" {
                let (pts, best) = weight_sensitivity(&d, "y", &preds, &cfg.weight_factors, cfg.folds, cfg.cv_seed)?;
                let w = Weights::Minority(best.weight);
                wts = Some((pts, best));
                calib.push(calibration(cfg, s.key, "paper weighting", &d, &preds, w, false)?);
                calib.push(calibration(cfg, s.key, "paper weighting, prior-corrected", &d, &preds, w, true)?);
                weighted = Some(logit_report(
                    cfg,
                    s.key,
                    "paper form, paper weighting",
                    &d,
                    &preds,
                    w,
                    dropped,
                    excluded.clone(),
                )?);
            }
            logit_report(cfg, s.key, "paper form", &d, &preds, Weights::Unit, dropped, excluded)?
        } else {
            ols_report(cfg, s.key, "paper form", &d, &preds, dropped, excluded)?
        };
        (pf, wts, weighted, calib)
    };
    let fam = if s.logistic { Family::Binomial(Weights::Unit) } else { Family::Gaussian };
    // The candidates' dataset, built once for the stepwise and the held-out selections.
    let (d, keep, dropped, excluded) = dataset(r, &s.idx, &*s.y, &pool_of(cfg, s.key), false)?;
    let cands = names(&keep);
    // Stepwise over the pool; a selection that cannot be made (a class with one outcome
    // only, a separation at its start) leaves the study's paper form in the stepwise
    // set, said so, and never costs the paper form.
    let stepwise_fit = || -> Result<ModelReport> {
        let sel = stepwise(&d, "y", &cands, fam, crit).with_context(|| format!("stepwise selection of {}", s.key))?;
        if s.logistic {
            logit_report(cfg, s.key, "stepwise", &d, &sel.selected, Weights::Unit, dropped, excluded.clone())
        } else {
            ols_report(cfg, s.key, "stepwise", &d, &sel.selected, dropped, excluded.clone())
        }
    };
    let sw = stepwise_fit().unwrap_or_else(|e| ModelReport {
        how: format!("paper form (the stepwise selection failed: {})", e.chain()),
        ..pf.clone()
    });
    // Selected by held-out error (issue 39): every model, by its held-out negative
    // log-likelihood on folds grouped by bridge.
    let held_out_fit = || -> Result<(ModelReport, Vec<SelectionStep>)> {
        // A large table selects on every k-th case (at most HELD_OUT_MAX_ROWS), its folds
        // still grouped by bridge; the selected model is then fitted on every case.
        let stride = d.rows().div_ceil(HELD_OUT_MAX_ROWS).max(1);
        let thinned = (stride > 1).then(|| d.subset(&(0..d.rows()).step_by(stride).collect::<Vec<_>>()));
        let sub = thinned.as_ref().unwrap_or(&d);
        let folds = bridge_folds(cfg, sub)?;
        let loss = if s.logistic { HeldOutLoss::Logistic } else { HeldOutLoss::Gaussian };
        let path = rockfrag_learn::cv_forward_select_with(sub, "y", &cands, &folds, HELD_OUT_MAX_TERMS, loss)
            .with_context(|| format!("held-out selection of {}", s.key))?;
        drop(thinned);
        let sel = path.last().map(|p| p.predictors.clone()).unwrap_or_default();
        let rep = if s.logistic {
            logit_report(cfg, s.key, "held-out selection", &d, &sel, Weights::Unit, dropped, excluded.clone())?
        } else {
            ols_report(cfg, s.key, "held-out selection", &d, &sel, dropped, excluded.clone())?
        };
        Ok((rep, path))
    };
    // Where it cannot be made, the held-out set keeps the stepwise model.
    let held_out = held_out_fit().ok();
    drop(d);
    // Exploratory: the full IM pool.
    let (d, keep, _, _) = dataset(r, &s.idx, &*s.y, Predictor::ALL, false)?;
    let full = stepwise(&d, "y", &names(&keep), fam, crit).ok().map(|full| {
        let score = match &full.fit {
            Fit::Ols(f) => Some(f.r2),
            Fit::Logistic(f) => Some(f.accuracy),
        };
        (s.key.to_string(), full.selected, score)
    });
    Ok(Fitted {
        paper_form: pf,
        stepwise: sw,
        full_pool: full,
        weights: wts,
        paper_weighting: weighted,
        calibration: calib,
        held_out,
    })
}

/// Runs stage 5 on `cases.csv` for the given impact rule's responses, with the
/// decision cases (`decision_cases.csv`, `crate::run::decision`) where given: the
/// study's own model sets learn from both, the paper's forms from the cloud alone.
pub fn learn(cfg: &StudyConfig, table: &Table, decision: Option<&Table>, rule: Rule) -> Result<Learned> {
    let r = rows(table, decision, rule)?;
    let n = r.len();
    if r.n_cloud < 20 {
        bail!("only {} successful cases: too few to learn from", r.n_cloud);
    }
    let all: Vec<usize> = (0..n).collect();
    let specs = specs(&r, &all);
    let cloud = &r.class[..r.n_cloud];
    let count = |k: ResponseClass| cloud.iter().filter(|x| **x == k).count();
    let classes = (count(ResponseClass::FullContact), count(ResponseClass::Rocking), count(ResponseClass::Overturned));
    let crit = Criterion::PValue { enter: cfg.p_enter, remove: cfg.p_remove };
    let mut sw_reports = Vec::new();
    let mut pf_reports = Vec::new();
    let mut full_pool = Vec::new();
    let mut weights_out = None;
    let mut weighted_report = None;
    let mut calibrations = Vec::new();
    let mut held_out = Vec::new();
    let mut not_fitted = Vec::new();
    for s in &specs {
        let one = || fit_spec(cfg, &r, s, crit);
        match one() {
            Ok(f) => {
                pf_reports.push(f.paper_form);
                sw_reports.push(f.stepwise);
                full_pool.extend(f.full_pool);
                if f.weights.is_some() {
                    weights_out = f.weights;
                }
                if f.paper_weighting.is_some() {
                    weighted_report = f.paper_weighting;
                }
                calibrations.extend(f.calibration);
                held_out.extend(f.held_out);
            }
            Err(e) => not_fitted.push((s.key.to_string(), e.chain())),
        }
    }
    let paper = ModelSet::paper();
    let to_set = |reps: &[ModelReport], name: &str, notes: &str| -> Result<ModelSet> {
        let mut notes = notes.to_string();
        for (k, why) in &not_fitted {
            notes.push_str(&format!(" {k}: not fitted ({why}); the paper's equation is used."));
        }
        let fits: Vec<Coefs> = reps
            .iter()
            .map(|m| (m.key.clone(), m.predictors.clone(), m.coefficients.clone(), m.residual_variance))
            .collect();
        model_set_from(&fits, name, notes, &paper)
    };
    let rule_name = match rule {
        Rule::Main => cfg.impact_rule.as_str(),
        Rule::Other(r) => r.as_str(),
    };
    let paper_form = to_set(
        &pf_reports,
        "study_paper_form",
        &format!("The paper's equation forms refitted by rockfrag study ({rule_name} impact rule)."),
    )?;
    let paper_weighting = match &weighted_report {
        Some(m) => Some(PaperWeighting::new(&paper_form, m)?),
        None => None,
    };
    // The stepwise set with every model replaced by its held-out selection.
    let held_out_reports: Vec<ModelReport> = held_out.iter().map(|h| h.0.clone()).collect();
    let held_out_set: Vec<ModelReport> =
        sw_reports.iter().map(|m| held_out_reports.iter().find(|h| h.key == m.key).unwrap_or(m).clone()).collect();
    let held_out_set = to_set(
        &held_out_set,
        "study_held_out",
        &format!(
            "Models fitted by rockfrag study ({rule_name} impact rule), each selected by its held-out negative log-likelihood on folds grouped by bridge."
        ),
    )?;
    Ok(Learned {
        held_out: held_out_set,
        held_out_paths: held_out.into_iter().map(|(m, p)| (m.key, p)).collect(),
        held_out_reports,
        paper_weighting,
        calibration: calibrations,
        stepwise: to_set(
            &sw_reports,
            "study_stepwise",
            &format!("Stepwise models fitted by rockfrag study ({rule_name} impact rule)."),
        )?,
        paper_form,
        stepwise_reports: sw_reports,
        paper_form_reports: pf_reports,
        weights: weights_out,
        not_fitted,
        classes,
        failed: r.failed,
        full_pool,
    })
}
