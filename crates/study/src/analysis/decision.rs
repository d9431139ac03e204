//! The slenderness decision explained (issue 18): `rockfrag_fragility::decision` for every
//! model set of the report, by both routes to the as-built curves, with bootstrap bands
//! of the designer's alphas, the share of the population that rocking would serve
//! better, and the two as-built column models compared.
//!
//! Routes:
//! - **PSDM** (the paper's): every curve from the model set (Eqs. (10)-(15)) and the
//!   capacities.
//! - **as-built from outcomes**: the rocking curves from the model set, the as-built
//!   DS1-DS4 curves from the maximum-likelihood probit fits of the outcomes (Fig. 22),
//!   evaluated at each alpha's bridge covariates.
//! - **outcomes**: every curve (P_O, P_C, P_I and as-built) from the outcome fits.
//!
//! The decision of `summary.json` (`design_answer`) is the PSDM route's, as the paper's.

use super::learning::ModelReport;
use super::named::PerState;
use super::outcomes::OutcomeFragility;
use crate::Result;
use crate::table::Table;
use rayon::prelude::*;
use rockfrag_fragility::decision::{DecisionRule, DesignDecision, Margin, decide, repair_cost_ratios};
use rockfrag_fragility::{
    Capacities, CurvePoint, DESIGN_ALPHA_COUNT, DESIGN_ALPHA_RANGE_RAD, HazardCurve, Method, ModelSet, SampleCase,
    alpha_grid, fragility_curves,
};
use serde::Serialize;

/// One model set and route.
#[derive(Debug, Clone, Serialize)]
pub struct DecisionSet {
    /// Model-set label (as in the admissible-slenderness table).
    pub label: String,
    /// `PSDM`, `as-built from outcomes` or `outcomes`.
    pub route: String,
    /// The decision.
    pub decision: DesignDecision,
    /// Runs of equal binding criteria along the sweep.
    pub binding_runs: Vec<BindingRun>,
    /// The alpha where overturning comes nearest to holding, and its margin.
    pub tightest_overturn: Tightest,
    /// The alpha where column damage comes nearest to holding, and its margin.
    pub tightest_column: Tightest,
}

impl DecisionSet {
    fn new(label: &str, route: &str, decision: DesignDecision) -> DecisionSet {
        let mut runs: Vec<BindingRun> = Vec::new();
        for r in &decision.rows {
            match runs.last_mut() {
                Some(last) if last.binding == r.binding => last.to_rad = r.alpha_rad,
                _ => runs.push(BindingRun { binding: r.binding.clone(), from_rad: r.alpha_rad, to_rad: r.alpha_rad }),
            }
        }
        let tight = |f: fn(&rockfrag_fragility::decision::AlphaDecision) -> Margin| {
            decision
                .rows
                .iter()
                .map(|r| Tightest { alpha_rad: r.alpha_rad, margin: f(r) })
                .min_by(|a, b| a.margin.max_excess.total_cmp(&b.margin.max_excess))
                .unwrap_or(Tightest {
                    alpha_rad: f64::NAN,
                    margin: Margin { max_excess: f64::NAN, pgv_m_s: f64::NAN, rocking: f64::NAN, asbuilt: f64::NAN },
                })
        };
        DecisionSet {
            label: label.to_string(),
            route: route.to_string(),
            tightest_overturn: tight(|r| r.overturn),
            tightest_column: tight(|r| r.column),
            decision,
            binding_runs: runs,
        }
    }
}

/// A reading of a model set and route compared with the paper's pi/15 to pi/10.
#[derive(Debug, Clone, Serialize)]
pub struct PaperMatch {
    /// Model set.
    pub label: String,
    /// Route.
    pub route: String,
    /// `admissible` or `paper reading`.
    pub reading: String,
    /// The range, rad.
    #[serde(serialize_with = "rockfrag_fragility::named_range::serialize_pair")]
    pub range: (f64, f64),
    /// Largest distance of an end from the paper's, rad.
    pub distance_rad: f64,
    /// Both ends within two steps of the sweep (0.013 rad).
    pub matches: bool,
}

/// A curve at one PGV by the two routes (the disagreement where the decision is made).
#[derive(Debug, Clone, Serialize)]
pub struct RoutePoint {
    /// The curve.
    pub name: String,
    /// PGV, m/s.
    pub pgv_m_s: f64,
    /// The PSDM route (study paper form, Fig. 21 bridge).
    pub psdm: f64,
    /// The outcome fit at the Fig. 21 bridge.
    pub outcomes: Option<f64>,
    /// The binned share of the cases nearest that PGV (all bridges).
    pub binned: Option<BinnedShare>,
}

/// Bootstrap bands of the designer's alphas (study paper form, PSDM route).
#[derive(Debug, Clone, Serialize)]
pub struct DecisionBands {
    /// Replicates used.
    pub replicates: usize,
    /// 5-95 % of the risk-optimal alpha over the replicates that have one.
    #[serde(serialize_with = "rockfrag_fragility::named_range::serialize")]
    pub risk_optimal: Option<(f64, f64)>,
    /// Share of replicates with a risk-optimal alpha (rocking lost less often).
    pub risk_optimal_share: f64,
    /// 5-95 % of the cost-optimal alpha.
    #[serde(serialize_with = "rockfrag_fragility::named_range::serialize")]
    pub cost_optimal: Option<(f64, f64)>,
    /// Share of replicates in which rocking at its cost-optimal alpha is cheaper.
    pub cheaper_share: f64,
    /// Share of replicates with an admissible range.
    pub admissible_share: f64,
    /// Share of replicates with a paper reading.
    pub paper_reading_share: f64,
}

/// The population's bridges with rocking at the study's cost-optimal alpha.
#[derive(Debug, Clone, Serialize)]
pub struct PopulationShare {
    /// The alpha, rad.
    pub alpha_rad: f64,
    /// Bridges.
    pub bridges: usize,
    /// Share whose expected annual repair cost is lower rocking than as built.
    pub cheaper: f64,
    /// Share whose overturning rate is below their as-built DS4 rate.
    pub safer: f64,
}

/// One as-built model in the comparison.
#[derive(Debug, Clone, Serialize)]
pub struct AsBuiltModelRow {
    /// `fibre` or `sdof`.
    pub model: String,
    /// Cases past the median drift capacity of DS1-DS4 (0.7, 1.5, 2.5, 5 %).
    #[serde(serialize_with = "super::named::per_state")]
    pub past_ds: [usize; 4],
    /// Collapsed cases.
    pub collapsed: usize,
    /// Median drift ratio over the cases.
    pub median_drift: f64,
    /// Eq. (15) refitted (paper form).
    pub refit: ModelReport,
    /// DS1-DS4 of the Fig. 21 bridge by the refit at PGV 0.25, 0.5, 1 and 2 m/s.
    pub ds_at: Vec<StatesAt>,
}

/// The decision section.
#[derive(Debug, Clone, Serialize)]
pub struct DecisionResults {
    /// Every model set and route.
    pub sets: Vec<DecisionSet>,
    /// The curves by both routes at the top of the PGV range (and at 1 m/s).
    pub routes: Vec<RoutePoint>,
    /// The route point where the PSDM route and the outcome fit differ most.
    pub largest_gap: Option<RoutePoint>,
    /// Bootstrap bands.
    pub bands: DecisionBands,
    /// The population share.
    pub population: PopulationShare,
    /// The as-built models compared (empty without `compare_asbuilt`).
    pub asbuilt_models: Vec<AsBuiltModelRow>,
    /// The as-built model of the study.
    pub asbuilt_model: String,
    /// HAZUS repair-cost ratios used.
    #[serde(serialize_with = "super::named::per_state")]
    pub repair_cost_ratios: [f64; 4],
    /// Every non-empty reading against pi/15 to pi/10, nearest first.
    pub paper_matches: Vec<PaperMatch>,
}

/// A run of alphas along the sweep with the same binding criterion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BindingRun {
    /// The failing criteria (`overturning`, `column damage`, `both`, `neither`).
    pub binding: String,
    /// First alpha of the run, rad.
    pub from_rad: f64,
    /// Last alpha of the run, rad.
    pub to_rad: f64,
}

/// The alpha at which a criterion comes nearest to holding.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tightest {
    /// Alpha, rad.
    pub alpha_rad: f64,
    /// The criterion's margin there.
    pub margin: Margin,
}

/// The share of the cases of the PGV bin nearest a route point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BinnedShare {
    /// Share of the bin's cases past the state.
    pub share: f64,
    /// The bin's PGV, m/s.
    pub pgv_m_s: f64,
}

/// The as-built DS1-DS4 probabilities at one PGV.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StatesAt {
    /// PGV, m/s.
    pub pgv_m_s: f64,
    /// P(DS_k | PGV).
    pub p: PerState<f64>,
}

/// The readings against the paper's range, nearest first.
fn paper_matches(sets: &[DecisionSet]) -> Vec<PaperMatch> {
    use std::f64::consts::PI;
    let (lo, hi) = (PI / 15.0, PI / 10.0);
    let step = (DESIGN_ALPHA_RANGE_RAD.1 - DESIGN_ALPHA_RANGE_RAD.0) / (DESIGN_ALPHA_COUNT - 1) as f64;
    let mut out = Vec::new();
    for s in sets {
        for (reading, r) in [("admissible", s.decision.admissible), ("paper reading", s.decision.paper_reading)] {
            if let Some(r) = r {
                let d = (r.0 - lo).abs().max((r.1 - hi).abs());
                out.push(PaperMatch {
                    label: s.label.clone(),
                    route: s.route.clone(),
                    reading: reading.to_string(),
                    range: r,
                    distance_rad: d,
                    matches: d <= 2.0 * step + 1e-12,
                });
            }
        }
    }
    out.sort_by(|a, b| a.distance_rad.total_cmp(&b.distance_rad));
    out
}

/// The decision's alpha sweep (the design sweep's pi/30 to pi/8, 46 values).
pub fn alphas() -> Vec<f64> {
    let (lo, hi) = DESIGN_ALPHA_RANGE_RAD;
    alpha_grid(lo, hi, DESIGN_ALPHA_COUNT)
}

/// The outcome fit of a state by name (None when it failed).
fn outcome_model<'a>(o: &'a OutcomeFragility, name: &str) -> Option<&'a rockfrag_learn::FragilityFit> {
    o.states.iter().find(|s| s.name == name).and_then(|s| s.fit.as_ref().ok()).map(|f| &f.model)
}

struct OutcomeCurves<'a> {
    asbuilt: Option<[&'a rockfrag_learn::FragilityFit; 4]>,
    rocking: Option<[&'a rockfrag_learn::FragilityFit; 3]>,
}

impl<'a> OutcomeCurves<'a> {
    fn of(o: &'a OutcomeFragility) -> OutcomeCurves<'a> {
        let get = |n: &str| outcome_model(o, n);
        let asbuilt = match (get("as-built DS1"), get("as-built DS2"), get("as-built DS3"), get("as-built DS4")) {
            (Some(a), Some(b), Some(c), Some(d)) => Some([a, b, c, d]),
            _ => None,
        };
        let rocking = match (
            get("rocking overturning P_O"),
            get("rocking column damage P_C (DS1)"),
            get("rocking impact damage P_I"),
        ) {
            (Some(a), Some(b), Some(c)) => Some([a, b, c]),
            _ => None,
        };
        OutcomeCurves { asbuilt, rocking }
    }

    /// Overwrites the as-built curves (and with `rocking`, P_O, P_C and P_I) of `pts`.
    fn apply(&self, c: &SampleCase, pts: &mut [CurvePoint], rocking: bool) {
        let z = super::outcomes::covariates(c);
        for p in pts {
            if let Some(a) = &self.asbuilt {
                let mut ds: [f64; 4] = std::array::from_fn(|k| a[k].probability(p.pgv_m_s, &z));
                // Keep the states nested (independent fits may cross in the tails).
                for k in 1..4 {
                    ds[k] = ds[k].min(ds[k - 1]);
                }
                p.asbuilt = ds;
            }
            if rocking && let Some(r) = &self.rocking {
                p.p_overturn = r[0].probability(p.pgv_m_s, &z);
                p.p_column = r[1].probability(p.pgv_m_s, &z).max(p.p_overturn);
                p.p_impact = r[2].probability(p.pgv_m_s, &z).max(p.p_overturn);
            }
        }
    }
}

/// The PSDM route's curves of a model set.
fn psdm<'a>(
    m: &'a ModelSet,
    caps: &'a Capacities,
) -> impl Fn(&SampleCase, &[f64]) -> rockfrag_fragility::Result<Vec<CurvePoint>> + Sync + 'a {
    move |c: &SampleCase, p: &[f64]| fragility_curves(m, caps, c, p, Method::ClosedForm)
}

/// The PSDM decision of each bootstrap replicate of a model set at the Fig. 21 bridge on
/// the example hazard curve: the bands of the designer's alphas and, per alpha, the
/// share of replicates in which it is admissible (the bootstrap section).
pub fn replicate_decisions(
    replicates: &[ModelSet],
    caps: &Capacities,
    pgvs: &[f64],
    rule: &DecisionRule,
) -> Result<Vec<DesignDecision>> {
    let (hazard, base, alphas) = (HazardCurve::example(), SampleCase::default(), alphas());
    Ok(replicates
        .par_iter()
        .map(|m| decide(&psdm(m, caps), &base, &alphas, pgvs, &hazard, rule))
        .collect::<std::result::Result<_, _>>()?)
}

/// Every decision of the report (`reps`: [`replicate_decisions`] of the main set).
#[allow(
    clippy::too_many_arguments,
    reason = "the decision section gathers the model sets, the bootstrap, the outcome fits and the population at one call"
)]
pub fn decision_results(
    sets: &[(String, &ModelSet)],
    main: &ModelSet,
    reps: &[DesignDecision],
    outcomes: &OutcomeFragility,
    caps: &Capacities,
    pgvs: &[f64],
    rule: &DecisionRule,
    bridges: &[rockfrag_sampling::Bridge],
    asbuilt_models: Vec<AsBuiltModelRow>,
    asbuilt_model: &str,
) -> Result<DecisionResults> {
    let hazard = HazardCurve::example();
    let base = SampleCase::default();
    let alphas = alphas();
    let oc = OutcomeCurves::of(outcomes);
    let mut out = Vec::new();
    for (label, m) in sets {
        let f = psdm(m, caps);
        out.push(DecisionSet::new(label, "PSDM", decide(&f, &base, &alphas, pgvs, &hazard, rule)?));
        if oc.asbuilt.is_some() {
            let g = |c: &SampleCase, p: &[f64]| {
                let mut pts = fragility_curves(m, caps, c, p, Method::ClosedForm)?;
                oc.apply(c, &mut pts, false);
                Ok(pts)
            };
            out.push(DecisionSet::new(
                label,
                "as-built from outcomes",
                decide(&g, &base, &alphas, pgvs, &hazard, rule)?,
            ));
        }
    }
    if oc.asbuilt.is_some() && oc.rocking.is_some() {
        let g = |c: &SampleCase, p: &[f64]| {
            let mut pts = fragility_curves(main, caps, c, p, Method::ClosedForm)?;
            oc.apply(c, &mut pts, true);
            Ok(pts)
        };
        out.push(DecisionSet::new(
            "study outcomes (Fig. 22 fits)",
            "outcomes",
            decide(&g, &base, &alphas, pgvs, &hazard, rule)?,
        ));
    }
    let band = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (!v.is_empty()).then(|| {
            (rockfrag_learn::bootstrap::quantile_sorted(&v, 0.05), rockfrag_learn::bootstrap::quantile_sorted(&v, 0.95))
        })
    };
    let n = reps.len().max(1) as f64;
    let share = |f: &dyn Fn(&DesignDecision) -> bool| reps.iter().filter(|d| f(d)).count() as f64 / n;
    let bands = DecisionBands {
        replicates: reps.len(),
        risk_optimal: band(reps.iter().filter_map(|d| d.risk_optimal_alpha).collect()),
        risk_optimal_share: share(&|d| d.risk_optimal_alpha.is_some()),
        cost_optimal: band(reps.iter().filter_map(|d| d.cost_optimal_alpha).collect()),
        cheaper_share: share(&|d| d.rocking_cheaper),
        admissible_share: share(&|d| d.admissible.is_some()),
        paper_reading_share: share(&|d| d.paper_reading.is_some()),
    };
    // The population at the main set's cost-optimal alpha (without an admissible alpha,
    // at the alpha of its least overturning rate: the population block names the alpha).
    let main_dec = &out[0].decision;
    let a = main_dec.cost_optimal_alpha.unwrap_or(main_dec.least_overturning_alpha);
    let (pts, w) = hazard.integration_points_with(rockfrag_fragility::decision::DECISION_HAZARD_SUBPOINTS);
    let per_bridge: Vec<(bool, bool)> = bridges
        .par_iter()
        .map(|b| {
            let fr = (rockfrag_motions::STANDARD_GRAVITY_M_S2 * a.cos() / b.props.he_m).sqrt();
            let c = SampleCase {
                alpha_rad: a,
                fr_rad_s: fr,
                omega_n_rad_s: b.props.omega_n_rad_s,
                zeta: b.sample.zeta,
                omega_v_rad_s: 5.0 * fr,
                // The main set is the paper's forms, which read no footing.
                footing: None,
                ..base
            };
            let curve = fragility_curves(main, caps, &c, &pts, Method::ClosedForm)?;
            let sum = |f: &dyn Fn(&CurvePoint) -> f64| curve.iter().zip(&w).map(|(p, w)| w * f(p)).sum::<f64>();
            let cheaper = sum(&|p| repair_cost_ratios(p).0) < sum(&|p| repair_cost_ratios(p).1);
            let safer = sum(&|p| p.p_overturn) < sum(&|p| p.asbuilt[3]);
            Ok((cheaper, safer))
        })
        .collect::<Result<_>>()?;
    let nb = per_bridge.len().max(1) as f64;
    let population = PopulationShare {
        alpha_rad: a,
        bridges: per_bridge.len(),
        cheaper: per_bridge.iter().filter(|x| x.0).count() as f64 / nb,
        safer: per_bridge.iter().filter(|x| x.1).count() as f64 / nb,
    };
    let routes = route_points(outcomes, pgvs);
    let largest_gap = routes
        .iter()
        .filter(|p| p.outcomes.is_some())
        .max_by(|a, b| {
            let g = |p: &RoutePoint| (p.psdm - p.outcomes.unwrap_or(p.psdm)).abs();
            g(a).total_cmp(&g(b))
        })
        .cloned();
    Ok(DecisionResults {
        paper_matches: paper_matches(&out),
        sets: out,
        largest_gap,
        routes,
        bands,
        population,
        asbuilt_models,
        asbuilt_model: asbuilt_model.to_string(),
        repair_cost_ratios: rockfrag_fragility::HAZUS_REPAIR_COST_RATIOS,
    })
}

/// The as-built DS1/DS4 and rocking P_O/P_C curves at 1 m/s and at the top of the range
/// by both routes, with the binned share nearest each PGV.
fn route_points(o: &OutcomeFragility, pgvs: &[f64]) -> Vec<RoutePoint> {
    let top = pgvs[pgvs.len() - 1];
    let mut out = Vec::new();
    for name in ["as-built DS1", "as-built DS4", "rocking overturning P_O", "rocking column damage P_C (DS1)"] {
        let Some(s) = o.states.iter().find(|s| s.name == name) else { continue };
        for v in [1.0f64.min(top), top] {
            let near = |xs: &[(f64, f64)]| {
                xs.iter().copied().min_by(|a, b| (a.0.ln() - v.ln()).abs().total_cmp(&(b.0.ln() - v.ln()).abs()))
            };
            let psdm = near(&s.psdm).map(|p| p.1).unwrap_or(f64::NAN);
            let fit = s.fit.as_ref().ok().and_then(|f| {
                f.curve
                    .iter()
                    .min_by(|a, b| (a.0.ln() - v.ln()).abs().total_cmp(&(b.0.ln() - v.ln()).abs()))
                    .map(|c| c.1)
            });
            out.push(RoutePoint {
                name: name.to_string(),
                pgv_m_s: v,
                psdm,
                outcomes: fit,
                binned: near(&s.bins).map(|b| BinnedShare { share: b.1, pgv_m_s: b.0 }),
            });
        }
    }
    out
}

/// The as-built model comparison row of the drift column `drift` (and `collapsed`).
pub fn asbuilt_model_row(
    t: &Table,
    model: &str,
    drift: &str,
    collapsed: &str,
    refit: ModelReport,
    set: &ModelSet,
    caps: &Capacities,
) -> Result<AsBuiltModelRow> {
    let d = t.f(drift)?;
    let c = t.f(collapsed).unwrap_or_default();
    let ok: Vec<f64> = d.iter().copied().filter(|x| x.is_finite()).collect();
    let past_ds = std::array::from_fn(|k| ok.iter().filter(|x| **x > caps.column[k].median).count());
    let mut sorted = ok.clone();
    sorted.sort_by(f64::total_cmp);
    let median_drift = if sorted.is_empty() { f64::NAN } else { sorted[sorted.len() / 2] };
    let levels = [0.25, 0.5, 1.0, 2.0];
    let pts = fragility_curves(set, caps, &SampleCase::default(), &levels, Method::ClosedForm)?;
    Ok(AsBuiltModelRow {
        model: model.to_string(),
        past_ds,
        collapsed: c.iter().filter(|x| **x == 1.0).count(),
        median_drift,
        refit,
        ds_at: pts.iter().map(|p| StatesAt { pgv_m_s: p.pgv_m_s, p: PerState::from(p.asbuilt) }).collect(),
    })
}

/// `decision.csv`: every alpha of every model set and route.
pub fn decision_csv(d: &DecisionResults) -> String {
    use crate::format::num;
    let mut out = String::from(
        "model_set,route,alpha_rad,binding,overturn_excess,overturn_pgv_m_s,p_overturn,asbuilt_ds4,\
column_excess,column_pgv_m_s,p_column,asbuilt_ds1,mean_p_column,overturn_rate,asbuilt_ds4_rate,rocking_cost,asbuilt_cost\n",
    );
    for s in &d.sets {
        for r in &s.decision.rows {
            let cells = [
                r.alpha_rad,
                f64::NAN,
                r.overturn.max_excess,
                r.overturn.pgv_m_s,
                r.overturn.rocking,
                r.overturn.asbuilt,
                r.column.max_excess,
                r.column.pgv_m_s,
                r.column.rocking,
                r.column.asbuilt,
                r.mean_p_column,
                r.overturn_rate,
                r.asbuilt_ds4_rate,
                r.rocking_cost,
                r.asbuilt_cost,
            ];
            let mut line = format!("\"{}\",{}", s.label, s.route);
            for (i, c) in cells.iter().enumerate() {
                line.push(',');
                if i == 1 {
                    line.push_str(&r.binding);
                } else {
                    line.push_str(&num(*c));
                }
            }
            out.push_str(&line);
            out.push('\n');
        }
    }
    out
}
