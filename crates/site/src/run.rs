//! The whole site assessment: the stripes made before any analysis ([`prepare_site`]),
//! then analysed as one multiple-stripe assessment (`rockfrag_assess::assess_tasks`:
//! the same fitted curves, decision and bootstrap as a scaled set's), the same records
//! again with the other footing (massless, the paper's, or the bridge's own block), and
//! the scaling-bias groups ([`assess_site`]).

use crate::bias::{self, BiasGroups, BiasRow};
use crate::error::{Result, invalid};
use crate::hazard::{Site, SiteHazard};
use crate::pool::{Origin, Recorded};
use crate::stripes::{SiteStripes, StripeOptions, make_stripes};
use rockfrag_assess::assessment::{analyse, assemble, assess_tasks};
use rockfrag_assess::bridge::AssessBridge;
use rockfrag_assess::fit::{asbuilt_values, rocking_values};
use rockfrag_assess::options::AssessOptions;
use rockfrag_assess::run::{Task, rerun_rocking};
use rockfrag_assess::spec::StripeIm;
use rockfrag_assess::{Assessment, CurveRow};
use rockfrag_fragility::decision::DesignDecision;
use rockfrag_fragility::{Capacities, HazardCurve, ModelSet};
use rockfrag_motions::gmm::Gmm;
use rockfrag_motions::{IntensityMeasures, Record};
use rockfrag_portfolio::Rupture;
use rockfrag_portfolio::risk::RatedRupture;
use serde::Serialize;

/// What a site assessment needs besides the bridge and the options.
#[derive(Debug, Clone)]
pub struct SiteInputs {
    /// The rupture.
    pub rupture: Rupture,
    /// The site.
    pub site: Site,
    /// The ground-motion model.
    pub gmm: Gmm,
    /// The recorded part of the pool.
    pub recorded: Vec<Recorded>,
    /// Rated ruptures for the site's hazard curve (with their rupture files read).
    pub ruptures: Option<(Vec<RatedRupture>, Vec<Rupture>)>,
    /// The stripes' options.
    pub stripes: StripeOptions,
}

/// A site's stripes ready to analyse.
#[derive(Debug, Clone)]
pub struct PreparedSite {
    /// The rupture at the site.
    pub hazard: SiteHazard,
    /// The stripes.
    pub stripes: SiteStripes,
    /// The records of every stripe (each once).
    pub records: Vec<Record>,
    /// Their unscaled IMs.
    pub ims: Vec<IntensityMeasures>,
    /// One task per (stripe, record), with its factor.
    pub tasks: Vec<Task>,
    /// The site's PGV hazard curve (with `--ruptures`).
    pub hazard_curve: Option<HazardCurve>,
    /// The scaling-bias groups.
    pub bias: Vec<BiasGroups>,
    /// Wall time of the pool and the selection, s.
    pub prepare_s: f64,
}

/// Makes the site's stripes (no analysis): the hazard, the pool, the targets and the
/// selections, checked. `opts` gets the stripes' caps and, with rated ruptures, the
/// site's hazard curve.
pub fn prepare_site(bridge: &AssessBridge, opts: &mut AssessOptions, inp: &SiteInputs) -> Result<PreparedSite> {
    let t0 = std::time::Instant::now();
    if opts.stripes.im != StripeIm::Pgv {
        invalid!("--site: the site's stripes are levels of PGV (the conditioning IM); give --stripes pgv:FROM:TO:N");
    }
    inp.stripes.validate()?;
    let hazard = SiteHazard::new(&inp.rupture, inp.site, inp.gmm)?;
    opts.stripes.scale_min = inp.stripes.scale_min;
    opts.stripes.scale_max = inp.stripes.scale_max;
    let hazard_curve = match &inp.ruptures {
        Some((list, rups)) => Some(crate::hazard::hazard_curve(list, rups, inp.site, inp.gmm)?),
        None => None,
    };
    if let Some(h) = &hazard_curve {
        opts.hazard = h.clone();
    }
    let tn = 2.0 * std::f64::consts::PI / bridge.omega_n_rad_s;
    let stripes = make_stripes(&hazard, tn, &opts.stripes.levels, &inp.recorded, &inp.stripes)?;
    let picks = stripes.selections.iter().flat_map(|s| s.picks.iter().map(move |&(i, f)| (i, s.level, f)));
    let (pool_index, mut tasks) = tasks_of(picks);
    tasks.sort_by_key(|t| (t.record, t.level));
    let records = pool_index.iter().map(|&i| stripes.pool[i].record.clone()).collect();
    let ims = pool_index.iter().map(|&i| stripes.pool[i].ims.clone()).collect();
    let p_level: Vec<f64> = stripes.targets.iter().map(|t| t.pulse_probability).collect();
    let bias = bias::bias_groups(
        &stripes.pool,
        &opts.stripes.levels,
        stripes.spread.pulse_probability,
        &p_level,
        inp.stripes.n,
    );
    Ok(PreparedSite { hazard, stripes, records, ims, tasks, hazard_curve, bias, prepare_s: t0.elapsed().as_secs_f64() })
}

/// The answer with the other footing.
#[derive(Debug, Clone, Serialize)]
pub struct FootingAnswer {
    /// `massless` (the paper's) or `block` (the bridge's own footing).
    pub footing: String,
    /// The decision.
    pub decision: DesignDecision,
    /// Its fitted curves (main rule).
    pub curves: Vec<CurveRow>,
    /// Overturned share per (alpha, stripe).
    pub overturned: Vec<Vec<f64>>,
}

/// The same bridge on a scaled set, under the site's options (its hazard curve): the
/// comparison of `rockfrag assess --site`.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The set (`fema-p695`, `paper-like`).
    pub motions: String,
    /// Scale caps.
    pub scale_caps: (f64, f64),
    /// The decision.
    pub decision: DesignDecision,
    /// Overturned share per (alpha, stripe).
    pub overturned: Vec<Vec<f64>>,
    /// Records scaled outside the caps per stripe.
    pub out_of_range: Vec<usize>,
}

/// A pool motion as the outputs name it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoolEntry {
    /// Record name.
    pub name: String,
    /// Pulse-like.
    pub pulse_like: bool,
    /// Where it comes from.
    pub origin: Origin,
    /// Unscaled PGV, m/s.
    pub pgv_m_s: f64,
}

/// A site's whole assessment.
#[derive(Debug, Clone, Serialize)]
pub struct SiteAssessment {
    /// The rupture at the site.
    pub hazard: SiteHazard,
    /// The target periods, s.
    pub periods_s: Vec<f64>,
    /// The site scenario's spread.
    pub spread: crate::target::ScenarioSpread,
    /// The site scenario's simulated R_rup, km.
    pub site_scenario_km: f64,
    /// The targets.
    pub targets: Vec<crate::target::StripeTarget>,
    /// The selections.
    pub selections: Vec<crate::stripes::StripeSelection>,
    /// Pool size: recorded, site scenario, stripe batches.
    pub pool_counts: [usize; 3],
    /// Simulation batches per stripe.
    pub batches: Vec<usize>,
    /// The site's hazard curve.
    pub hazard_curve: Option<HazardCurve>,
    /// The assessment on the site's stripes (the bridge's footing, or `--massless-footing`).
    #[serde(skip)]
    pub assessment: Assessment,
    /// The other footing's answer on the same records.
    pub other_footing: FootingAnswer,
    /// The scaling bias.
    pub bias: Vec<BiasRow>,
    /// The pool without its records, by pool index (for `stripes.csv`).
    #[serde(skip)]
    pub pool: Vec<PoolEntry>,
    /// The selected ln Sa (scaled) per stripe and record, for the figure.
    #[serde(skip)]
    pub selected_ln_sa: Vec<Vec<Vec<f64>>>,
    /// Share of the bootstrap replicates of the records with an admissible alpha.
    pub bootstrap_any_admissible: Option<f64>,
    /// Per alpha, the share of replicates in which it is admissible.
    pub bootstrap_admissible_share: Vec<f64>,
    /// Wall times: pool and selection, analyses, the other footing, the bias, s.
    pub times_s: [f64; 4],
}

/// The slenderness of the bias table: the sweep's alpha closest to pi/12, between the
/// paper's pi/15 and pi/10.
pub fn bias_alpha(alphas: &[f64]) -> usize {
    let goal = std::f64::consts::PI / 12.0;
    (0..alphas.len()).min_by(|&a, &b| (alphas[a] - goal).abs().total_cmp(&(alphas[b] - goal).abs())).unwrap_or(0)
}

/// Analyses the prepared stripes (module docs); `tick` once per stripe task.
pub fn assess_site(
    bridge: AssessBridge,
    p: PreparedSite,
    opts: &AssessOptions,
    models: &[&ModelSet],
    tick: &(dyn Fn() + Sync),
) -> Result<SiteAssessment> {
    let label = format!("site {:.4},{:.4} ({})", p.hazard.site.lon_deg, p.hazard.site.lat_deg, p.hazard.rupture);
    let t0 = std::time::Instant::now();
    let (a, _, done) = assess_tasks(bridge.clone(), &label, &p.records, &p.ims, p.tasks.clone(), opts, models, tick)?;
    let t1 = std::time::Instant::now();
    let mut o2 = opts.clone();
    o2.massless_footing = !opts.massless_footing;
    let done2 = rerun_rocking(&bridge, &o2, &p.records, &done)?;
    let (a2, _) = assemble(bridge.clone(), &label, &p.records, &p.ims, &done2, &o2, &[], 0.0)?;
    let other_footing = FootingAnswer {
        footing: if o2.massless_footing { "massless" } else { "block" }.into(),
        decision: a2.decisions[0].clone(),
        curves: a2.curves.iter().filter(|c| c.impact_rule == a2.rules[0]).cloned().collect(),
        overturned: overturned(&a2),
    };
    let t2 = std::time::Instant::now();
    let bias = bias_rows(&bridge, &p, opts)?;
    let t3 = std::time::Instant::now();
    let pool = &p.stripes.pool;
    let mut counts = [0usize; 3];
    for m in pool {
        counts[m.origin.slot()] += 1;
    }
    let selected_ln_sa = p
        .stripes
        .selections
        .iter()
        .map(|s| s.picks.iter().map(|&(i, f)| pool[i].ln_sa.iter().map(|v| v + f.ln()).collect()).collect())
        .collect();
    Ok(SiteAssessment {
        periods_s: p.stripes.periods_s.clone(),
        spread: p.stripes.spread,
        site_scenario_km: p.stripes.site_scenario_km,
        targets: p.stripes.targets.clone(),
        selections: p.stripes.selections.clone(),
        pool_counts: counts,
        batches: p.stripes.batches.clone(),
        hazard_curve: p.hazard_curve.clone(),
        bootstrap_any_admissible: a.bootstrap.as_ref().map(|b| b.any_admissible_share),
        bootstrap_admissible_share: a.bootstrap.as_ref().map(|b| b.admissible_share.clone()).unwrap_or_default(),
        assessment: a,
        other_footing,
        bias,
        pool: pool
            .iter()
            .map(|m| PoolEntry {
                name: m.record.name.clone(),
                pulse_like: m.pulse_like,
                origin: m.origin,
                pgv_m_s: m.ims.pgv_m_s,
            })
            .collect(),
        selected_ln_sa,
        times_s: [p.prepare_s, (t1 - t0).as_secs_f64(), (t2 - t1).as_secs_f64(), (t3 - t2).as_secs_f64()],
        hazard: p.hazard,
    })
}

/// The overturned share per (alpha, stripe) of the main rule.
pub fn overturned(a: &Assessment) -> Vec<Vec<f64>> {
    let rule = &a.rules[0];
    a.alphas
        .iter()
        .map(|&al| {
            a.rows.iter().filter(|r| &r.impact_rule == rule && r.alpha_rad == al).map(|r| r.overturned).collect()
        })
        .collect()
}

/// The records (pool indices, each once, in order of first use) and one task per
/// (pool index, level, factor) of `picks`, its record indexing the first list.
fn tasks_of(picks: impl Iterator<Item = (usize, usize, f64)>) -> (Vec<usize>, Vec<Task>) {
    let mut seen = std::collections::HashMap::new();
    let mut idx = Vec::new();
    let tasks = picks
        .map(|(i, level, scale)| {
            let record = *seen.entry(i).or_insert_with(|| {
                idx.push(i);
                idx.len() - 1
            });
            Task { record, level, scale, result: None }
        })
        .collect();
    (idx, tasks)
}

/// The scaling-bias groups analysed and compared (`bias` module docs).
fn bias_rows(bridge: &AssessBridge, p: &PreparedSite, opts: &AssessOptions) -> Result<Vec<BiasRow>> {
    if p.bias.is_empty() {
        return Ok(Vec::new());
    }
    let pool = &p.stripes.pool;
    // Task `level` here is the group: 2 g for the scaled, 2 g + 1 for the unscaled.
    let picks = p.bias.iter().enumerate().flat_map(|(g, grp)| {
        [&grp.scaled, &grp.unscaled]
            .into_iter()
            .enumerate()
            .flat_map(move |(k, list)| list.iter().map(move |&(i, f)| (i, 2 * g + k, f)))
    });
    let (idx, tasks) = tasks_of(picks);
    let records: Vec<Record> = idx.iter().map(|&i| pool[i].record.clone()).collect();
    let mut o = opts.clone();
    o.stripes.scale_min = 0.0;
    o.stripes.scale_max = f64::INFINITY;
    o.rules.truncate(1);
    let done = analyse(bridge, &records, tasks, &o, &|| ())?;
    let caps = &Capacities::default();
    let ai = bias_alpha(&opts.alphas);
    let mut rows = Vec::new();
    for (g, grp) in p.bias.iter().enumerate() {
        let vals = |k: usize, f: &dyn Fn(&rockfrag_assess::run::TaskResult) -> f64| -> Vec<f64> {
            done.iter().filter(|t| t.level == 2 * g + k).filter_map(|t| t.result.as_ref().map(f)).collect()
        };
        let po = |r: &rockfrag_assess::run::TaskResult| rocking_values(&r.rocking[0][ai], caps)[1];
        let po_at = |a: usize| move |r: &rockfrag_assess::run::TaskResult| rocking_values(&r.rocking[0][a], caps)[1];
        let pooled = |a: usize| {
            let v: Vec<f64> = [vals(0, &po_at(a)), vals(1, &po_at(a))].concat();
            v.iter().sum::<f64>() / v.len().max(1) as f64
        };
        let mid = (0..opts.alphas.len())
            .min_by(|&a, &b| (pooled(a) - 0.5).abs().total_cmp(&(pooled(b) - 0.5).abs()))
            .unwrap_or(0);
        let ds4 = |r: &rockfrag_assess::run::TaskResult| asbuilt_values(&r.asbuilt, caps)[3];
        let seed = rockfrag_motions::synth::motion_seed(opts.seed, 1000 + g as u64);
        let f: Vec<f64> = grp.scaled.iter().map(|x| x.1).collect();
        rows.push(BiasRow {
            level: grp.level,
            level_m_s: grp.level_m_s,
            alpha_rad: opts.alphas[ai],
            counts: [grp.scaled.len(), grp.unscaled.len()],
            scale_range: [f.iter().copied().fold(f64::INFINITY, f64::min), f.iter().copied().fold(0.0, f64::max)],
            p_o: bias::ratio(&vals(0, &po), &vals(1, &po), 1000, seed),
            alpha_mid_rad: opts.alphas[mid],
            p_o_mid: bias::ratio(&vals(0, &po_at(mid)), &vals(1, &po_at(mid)), 1000, seed ^ 2),
            asbuilt_ds4: bias::ratio(&vals(0, &ds4), &vals(1, &ds4), 1000, seed ^ 1),
        });
    }
    Ok(rows)
}
