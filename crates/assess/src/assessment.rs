//! The whole assessment of one bridge: every record at every stripe, as built and
//! rocking at each alpha, the curves fitted over the stripes, the decision, bootstrap
//! bands (records resampled with replacement, the same resample for every alpha, level
//! and system) and the model sets beside it ([`assess`], [`assess_sets`]).

use crate::bridge::AssessBridge;
use crate::fit::{CurveSet, StripeRow, Values, asbuilt_values, rocking_values};
use crate::options::AssessOptions;
use crate::surrogate::{self, SurrogateComparison};
use crate::{Result, bail, fit, run};
use rayon::prelude::*;
use rockfrag_dynamics::ResponseClass;
use rockfrag_fragility::decision::DesignDecision;
use rockfrag_fragility::{Capacities, ModelSet};
use rockfrag_motions::{IntensityMeasures, Record};

/// One fitted curve: a row of `curves.csv`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CurveRow {
    /// Impact rule.
    pub impact_rule: String,
    /// `p_o`, `p_c`, `p_i`, `p_u`, `p_any`, `p_c_ds2`.., `asbuilt_ds1` .. `asbuilt_ds4`.
    pub mode: String,
    /// Slenderness (NaN-free: 0 for the as-built modes, which do not depend on it).
    pub alpha_rad: f64,
    /// The fit (None when the stripes give none; `note` says why).
    pub median: Option<f64>,
    /// Dispersion.
    pub beta: Option<f64>,
    /// 5 % and 95 % bootstrap percentiles of the median and beta.
    pub median_lo: Option<f64>,
    /// See `median_lo`.
    pub median_hi: Option<f64>,
    /// See `median_lo`.
    pub beta_lo: Option<f64>,
    /// See `median_lo`.
    pub beta_hi: Option<f64>,
    /// Replicates with a fit.
    pub replicates_fitted: usize,
    /// Why there is no fit.
    pub note: String,
}

/// The bootstrap of the decision.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DecisionBootstrap {
    /// Replicates.
    pub replicates: usize,
    /// Per alpha, the share of replicates in which it is admissible.
    pub admissible_share: Vec<f64>,
    /// Per alpha, the share in which overturning binds (P_O above as-built DS4 somewhere).
    pub overturn_binds_share: Vec<f64>,
    /// Share of replicates with an admissible range.
    pub any_admissible_share: f64,
    /// Share with a paper reading.
    pub paper_reading_share: f64,
    /// 5-95 % of the cost-optimal alpha.
    pub cost_optimal: Option<(f64, f64)>,
    /// Share with a risk-optimal alpha.
    pub risk_optimal_share: f64,
}

/// A whole assessment.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Assessment {
    /// The bridge.
    pub bridge: AssessBridge,
    /// The motion set's label.
    pub motions: String,
    /// Record names.
    pub records: Vec<String>,
    /// The IM (`pgv`, `sa1`, `satn`) and its unit.
    pub im: String,
    /// Unit of the IM.
    pub unit: String,
    /// Levels.
    pub levels: Vec<f64>,
    /// Scale-factor caps.
    pub scale_caps: (f64, f64),
    /// The sweep.
    pub alphas: Vec<f64>,
    /// Impact rules, the main first.
    pub rules: Vec<String>,
    /// `fibre` or `sdof`.
    pub asbuilt_model: String,
    /// Capacities.
    pub capacities: Capacities,
    /// Analyses run: (rocking, as-built).
    pub analyses: (usize, usize),
    /// `assess.csv`.
    pub rows: Vec<StripeRow>,
    /// `curves.csv`.
    pub curves: Vec<CurveRow>,
    /// The curves of the main rule, for figures and exports.
    pub main_curves: CurveSet,
    /// The decision per rule (the main first).
    pub decisions: Vec<DesignDecision>,
    /// Its bootstrap (main rule).
    pub bootstrap: Option<DecisionBootstrap>,
    /// The surrogate beside it (`--models`).
    pub surrogate: Option<SurrogateComparison>,
    /// IMs of the criteria.
    pub criteria_ims: Vec<f64>,
    /// Wall time of the analyses, s.
    pub analyses_s: f64,
}

/// The records of an assessment: the motion set, or `n` of it evenly spaced (every
/// (len / n)-th, the first included).
pub fn pick_records(
    records: Vec<Record>,
    ims: Vec<IntensityMeasures>,
    n: Option<usize>,
) -> (Vec<Record>, Vec<IntensityMeasures>) {
    match n {
        Some(n) if n < records.len() && n > 0 => {
            let len = records.len();
            let keep: Vec<usize> = (0..n).map(|i| i * len / n).collect();
            let r = keep.iter().map(|&i| records[i].clone()).collect();
            let m = keep.iter().map(|&i| ims[i].clone()).collect();
            (r, m)
        }
        _ => (records, ims),
    }
}

/// Runs the assessment of `bridge` on `records` (with their unscaled IMs) under `opts`;
/// with `models`, the surrogate beside it; `tick` once per (record, level).
pub fn assess(
    bridge: AssessBridge,
    motions: &str,
    records: &[Record],
    ims: &[IntensityMeasures],
    opts: &AssessOptions,
    models: Option<&ModelSet>,
    tick: &(dyn Fn() + Sync),
) -> Result<Assessment> {
    let sets: Vec<&ModelSet> = models.into_iter().collect();
    Ok(assess_sets(bridge, motions, records, ims, opts, &sets, tick)?.0)
}

/// The records' names and the task list of an assessment, checked before any analysis:
/// the options, a record at every level within the scale caps (callers that write a
/// directory run this before they claim it).
pub fn check_stripes(
    bridge: &AssessBridge,
    records: &[Record],
    ims: &[IntensityMeasures],
    opts: &AssessOptions,
) -> Result<(Vec<String>, Vec<run::Task>)> {
    opts.validate()?;
    if records.is_empty() {
        bail!("the motion set has no records");
    }
    let names: Vec<String> = records.iter().map(|r| r.name.clone()).collect();
    let tn = 2.0 * std::f64::consts::PI / bridge.omega_n_rad_s;
    let rec_im = run::record_ims(opts.stripes.im, records, ims, tn)?;
    let tasks = run::tasks(opts, &names, &rec_im)?;
    Ok((names, tasks))
}

/// [`assess`] with every model set of `models` compared with the direct simulation (the
/// held-out validation); the assessment's own `surrogate` is the first set's.
pub fn assess_sets(
    bridge: AssessBridge,
    motions: &str,
    records: &[Record],
    ims: &[IntensityMeasures],
    opts: &AssessOptions,
    models: &[&ModelSet],
    tick: &(dyn Fn() + Sync),
) -> Result<(Assessment, Vec<SurrogateComparison>)> {
    let (_, tasks) = check_stripes(&bridge, records, ims, opts)?;
    let (a, s, _) = assess_tasks(bridge, motions, records, ims, tasks, opts, models, tick)?;
    Ok((a, s))
}

/// [`assess_sets`] on a task list made elsewhere (records chosen for each stripe, each
/// with its own factor, as `rockfrag assess --site` does): the tasks are analysed and
/// assembled into stripes as the scaled set's are; the analysed tasks come back too.
#[allow(clippy::too_many_arguments, reason = "assess_sets's arguments and the tasks")]
pub fn assess_tasks(
    bridge: AssessBridge,
    motions: &str,
    records: &[Record],
    ims: &[IntensityMeasures],
    tasks: Vec<run::Task>,
    opts: &AssessOptions,
    models: &[&ModelSet],
    tick: &(dyn Fn() + Sync),
) -> Result<(Assessment, Vec<SurrogateComparison>, Vec<run::Task>)> {
    opts.validate()?;
    if let Some(t) = tasks.iter().find(|t| t.record >= records.len() || t.level >= opts.stripes.levels.len()) {
        bail!(
            "task of record {} at level {}: outside the {} records and {} levels",
            t.record,
            t.level,
            records.len(),
            opts.stripes.levels.len()
        );
    }
    let t0 = std::time::Instant::now();
    let done = analyse(&bridge, records, tasks, opts, tick)?;
    let analyses_s = t0.elapsed().as_secs_f64();
    let (a, s) = assemble(bridge, motions, records, ims, &done, opts, models, analyses_s)?;
    Ok((a, s, done))
}

/// The tasks analysed as built (the model of `opts.asbuilt`) and rocking (every alpha
/// and rule of `opts`, the footing of `opts.massless_footing`), in task order.
pub fn analyse(
    bridge: &AssessBridge,
    records: &[Record],
    tasks: Vec<run::Task>,
    opts: &AssessOptions,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<run::Task>> {
    let fs = bridge.spec.column.fibre_section(rockfrag_sampling::FIBRE_LAYERS)?;
    let sdof = run::asbuilt_model(bridge, opts)?;
    let asb_model = match &sdof {
        Some(c) => run::AsBuilt::Sdof(*c),
        None => run::AsBuilt::Fibre(&fs),
    };
    run::run_tasks(bridge, &asb_model, opts, records, tasks, &opts.rules, opts.massless_footing, tick)
}

/// The stripes, curves, decisions, bootstrap and surrogates of analysed tasks.
#[allow(clippy::too_many_arguments, reason = "the bridge, its records and the analysed tasks of one assessment")]
pub fn assemble(
    bridge: AssessBridge,
    motions: &str,
    records: &[Record],
    ims: &[IntensityMeasures],
    done: &[run::Task],
    opts: &AssessOptions,
    models: &[&ModelSet],
    analyses_s: f64,
) -> Result<(Assessment, Vec<SurrogateComparison>)> {
    let names: Vec<String> = records.iter().map(|r| r.name.clone()).collect();
    let caps = Capacities::default();
    let (nr, nl, na) = (records.len(), opts.stripes.levels.len(), opts.alphas.len());
    let mut asb: Values<5> = vec![vec![None; nl]; nr];
    let mut rock: Vec<Vec<Values<8>>> = vec![vec![vec![vec![None; nl]; nr]; na]; opts.rules.len()];
    let mut classes = vec![vec![vec![[0usize; 3]; nl]; na]; opts.rules.len()];
    let mut collapsed = vec![0usize; nl];
    let mut out_of_range = vec![0usize; nl];
    let mut counts = (0, 0);
    for t in done {
        let Some(res) = &t.result else {
            out_of_range[t.level] += 1;
            continue;
        };
        counts.1 += 1;
        asb[t.record][t.level] = Some(asbuilt_values(&res.asbuilt, &caps));
        collapsed[t.level] += usize::from(res.asbuilt.collapsed);
        for (ri, per_alpha) in res.rocking.iter().enumerate() {
            for (a, o) in per_alpha.iter().enumerate() {
                counts.0 += 1;
                rock[ri][a][t.record][t.level] = Some(rocking_values(o, &caps));
                let k = match o.class {
                    ResponseClass::FullContact => 0,
                    ResponseClass::Rocking => 1,
                    ResponseClass::Overturned => 2,
                };
                classes[ri][a][t.level][k] += 1;
            }
        }
    }
    let levels = &opts.stripes.levels;
    let ones = vec![1.0; nr];
    let (n_asb, z_asb) = fit::stripe_sums(&asb, &ones, nl);
    let mut rows = Vec::new();
    let mut sets = Vec::new();
    for (ri, rule) in opts.rules.iter().enumerate() {
        for (a, &alpha) in opts.alphas.iter().enumerate() {
            let (n, z) = fit::stripe_sums(&rock[ri][a], &ones, nl);
            for l in 0..nl {
                let m = n[l].max(1.0);
                let c = classes[ri][a][l];
                rows.push(StripeRow {
                    impact_rule: rule.as_str().into(),
                    alpha_rad: alpha,
                    level: l,
                    im: levels[l],
                    analysed: n[l] as usize,
                    out_of_range: out_of_range[l],
                    full_contact: c[0] as f64 / m,
                    rocking: c[1] as f64 / m,
                    overturned: c[2] as f64 / m,
                    p_o: z[l][1] / m,
                    p_c: z[l][2] / m,
                    p_i: z[l][6] / m,
                    asbuilt: std::array::from_fn(|k| z_asb[l][k] / n_asb[l].max(1.0)),
                    asbuilt_collapsed: collapsed[l] as f64 / n_asb[l].max(1.0),
                    p_c_higher: [z[l][3] / m, z[l][4] / m, z[l][5] / m],
                });
            }
        }
        sets.push(CurveSet::fit(&asb, &rock[ri], &ones, levels));
    }
    let xs = opts.criteria_ims();
    let decisions: Vec<DesignDecision> =
        sets.iter().map(|s| s.decide(&opts.alphas, levels, &xs, &opts.hazard, &opts.rule())).collect::<Result<_>>()?;
    // Bootstrap of the main rule: records resampled, one stream per replicate.
    let reps: Vec<(CurveSet, DesignDecision)> = (0..opts.bootstrap as u64)
        .into_par_iter()
        .map(|b| -> Result<(CurveSet, DesignDecision)> {
            let mut w = vec![0.0; nr];
            for i in rockfrag_learn::bootstrap::resample(nr, b, opts.seed) {
                w[i] += 1.0;
            }
            let s = CurveSet::fit(&asb, &rock[0], &w, levels);
            let d = s.decide(&opts.alphas, levels, &xs, &opts.hazard, &opts.rule())?;
            Ok((s, d))
        })
        .collect::<Result<_>>()?;
    let curves = curve_rows(opts, &sets, &reps);
    let bootstrap = (!reps.is_empty()).then(|| decision_bootstrap(&opts.alphas, &reps));
    let surrogates: Vec<SurrogateComparison> = models
        .iter()
        .map(|m| surrogate::compare(m, &caps, &bridge, records, ims, done, opts, &rows, &decisions[0]))
        .collect::<Result<_>>()?;
    let surrogate = surrogates.first().cloned();
    let a = Assessment {
        motions: motions.to_string(),
        records: names,
        im: opts.stripes.im.as_str().into(),
        unit: opts.stripes.im.unit().into(),
        levels: levels.clone(),
        scale_caps: (opts.stripes.scale_min, opts.stripes.scale_max),
        alphas: opts.alphas.clone(),
        rules: opts.rules.iter().map(|r| r.as_str().to_string()).collect(),
        asbuilt_model: opts.asbuilt.as_str().into(),
        capacities: caps,
        analyses: counts,
        rows,
        curves,
        main_curves: sets.swap_remove(0),
        decisions,
        bootstrap,
        surrogate,
        criteria_ims: xs,
        analyses_s,
        bridge,
    };
    Ok((a, surrogates))
}

fn band(mut v: Vec<f64>) -> (Option<f64>, Option<f64>) {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return (None, None);
    }
    v.sort_by(f64::total_cmp);
    let q = |p| rockfrag_learn::bootstrap::quantile_sorted(&v, p);
    (Some(q(0.05)), Some(q(0.95)))
}

fn curve_rows(opts: &AssessOptions, sets: &[CurveSet], reps: &[(CurveSet, DesignDecision)]) -> Vec<CurveRow> {
    let mut out = Vec::new();
    let row = |rule: &str, mode: &str, alpha: f64, c: &fit::DirectCurve, rep: Vec<&fit::DirectCurve>| {
        let fitted: Vec<_> = rep.iter().filter_map(|c| c.fit).collect();
        let (mlo, mhi) = band(fitted.iter().map(|f| f.median).collect());
        let (blo, bhi) = band(fitted.iter().map(|f| f.beta).collect());
        CurveRow {
            impact_rule: rule.into(),
            mode: mode.into(),
            alpha_rad: alpha,
            median: c.fit.map(|f| f.median),
            beta: c.fit.map(|f| f.beta),
            median_lo: mlo,
            median_hi: mhi,
            beta_lo: blo,
            beta_hi: bhi,
            replicates_fitted: fitted.len(),
            note: c.note.clone(),
        }
    };
    for (ri, s) in sets.iter().enumerate() {
        let rule = opts.rules[ri].as_str();
        let main = ri == 0;
        for (a, &alpha) in opts.alphas.iter().enumerate() {
            for (k, mode) in fit::ROCKING_MODES.iter().enumerate() {
                let rep = if main { reps.iter().map(|r| &r.0.rocking[a][k]).collect() } else { Vec::new() };
                out.push(row(rule, mode, alpha, &s.rocking[a][k], rep));
            }
        }
        if main {
            for (k, mode) in fit::ASBUILT_MODES.iter().enumerate().take(4) {
                let rep = reps.iter().map(|r| &r.0.asbuilt[k]).collect();
                out.push(row(rule, mode, 0.0, &s.asbuilt[k], rep));
            }
        }
    }
    out
}

fn decision_bootstrap(alphas: &[f64], reps: &[(CurveSet, DesignDecision)]) -> DecisionBootstrap {
    let n = reps.len() as f64;
    let share = |f: &dyn Fn(&DesignDecision) -> bool| reps.iter().filter(|r| f(&r.1)).count() as f64 / n;
    let per_alpha = |f: &dyn Fn(&rockfrag_fragility::decision::AlphaDecision) -> bool| -> Vec<f64> {
        (0..alphas.len()).map(|a| reps.iter().filter(|r| f(&r.1.rows[a])).count() as f64 / n).collect()
    };
    let (lo, hi) = band(reps.iter().filter_map(|r| r.1.cost_optimal_alpha).collect());
    DecisionBootstrap {
        replicates: reps.len(),
        admissible_share: per_alpha(&|r| r.binding == "neither"),
        overturn_binds_share: per_alpha(&|r| r.overturn.max_excess > 0.0),
        any_admissible_share: share(&|d| d.admissible.is_some()),
        paper_reading_share: share(&|d| d.paper_reading.is_some()),
        cost_optimal: lo.zip(hi),
        risk_optimal_share: share(&|d| d.risk_optimal_alpha.is_some()),
    }
}
