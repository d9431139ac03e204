//! Stages 5-6 on a complete cases table ([`analyse`]): learning under every rule, the
//! bootstrap, the curves' analyses and every number of the report, gathered into one
//! [`StudyResults`]; nothing here formats prose.

use super::curves::{Curves, McCheck, banded_curves_csv, decision_rule, design, levels, mc_against_closed};
use super::decision::{self, DecisionResults};
use super::learning::{self, Bootstrap, Learned, ModelReport, Rule};
use super::results::*;
use super::summary::{
    AnswerSummary, AsBuiltSummary, Balance, ClassCounts, Classes, ModelSummary, NotFitted, OrderedMap, RuleSummary,
    Summary,
};
use super::{im_choice, outcomes, stripes};
use crate::Result;
use crate::config::StudyConfig;
use crate::motion_set;
use crate::run::Inputs;
use crate::table::Table;
use rockfrag_dynamics::{ImpactRule, ResponseClass};
use rockfrag_fragility::{Capacities, ModelSet, SampleCase};

/// The label of a paper-form model set in the admissible-slenderness list: the main
/// rule's, or another rule's.
pub fn paper_form_label(other: Option<ImpactRule>) -> String {
    match other {
        None => "study, paper form".to_string(),
        Some(r) => format!("study, paper form, impact rule {}", r.as_str()),
    }
}

fn quantiles(v: &[f64]) -> [f64; 3] {
    rockfrag_sampling::quantiles_5_50_95(&v.iter().cloned().filter(|x| x.is_finite()).collect::<Vec<_>>())
}

/// Sum of a numeric column (empty cells, of failed rows, count 0).
fn column_sum(t: &Table, col: &str) -> Result<f64> {
    Ok(t.f(col)?.iter().filter(|x| x.is_finite()).sum())
}

/// (uplift, overturn-given-uplift) data points of Figs. 10 and 12: (PGV, 0 or 1).
pub type Observed = (Vec<(f64, f64)>, Vec<(f64, f64)>);

/// The cases' class outcomes against PGV (Figs. 10 and 12).
pub fn observed(t: &Table) -> Result<Observed> {
    let pgv = t.floats("pgv_m_s")?;
    let class = t.class("class")?;
    let (mut up, mut ov) = (vec![], vec![]);
    for (v, c) in pgv.iter().zip(class) {
        let Some(c) = c else { continue };
        up.push((*v, if *c == ResponseClass::FullContact { 0.0 } else { 1.0 }));
        if *c != ResponseClass::FullContact {
            ov.push((*v, if *c == ResponseClass::Overturned { 1.0 } else { 0.0 }));
        }
    }
    Ok((up, ov))
}

/// Stages 5-6 on a complete cases table: learning under every rule, the bootstrap,
/// the curves' analyses and every number of the report. Returns the analysis and the
/// time of each stage (s).
pub fn analyse(
    cfg: &StudyConfig,
    inp: &Inputs,
    table: Table,
    decision_table: Option<Table>,
    failures: usize,
) -> Result<(Analysis, Vec<(&'static str, f64)>)> {
    let (mut times, t) = (Vec::new(), std::time::Instant::now());
    let (learned, others) = learn_rules(cfg, &table, decision_table.as_ref())?;
    times.push(("learning (stepwise, CV, weight sensitivity)", t.elapsed().as_secs_f64()));
    let t = std::time::Instant::now();
    let boot = learning::bootstrap(cfg, &table, decision_table.as_ref(), Rule::Main, &learned)?;
    times.push(("bootstrap (every model refitted on each resample)", t.elapsed().as_secs_f64()));
    let t = std::time::Instant::now();
    let caps = Capacities::default();
    let pgvs = levels(cfg)?;
    let rule = decision_rule(cfg, &table)?;
    let curves = Curves::new(pgvs.clone(), cfg.method(), &caps, &boot.paper_form);
    let mc_check =
        mc_against_closed(&learned.paper_form, &caps, &SampleCase::default(), &pgvs, cfg.mc_samples, cfg.mc_seed)?;
    let paper = ModelSet::paper();
    let corrected = ModelSet::paper_corrected();
    let mut designs = Vec::new();
    let weighted_sets = weighting_sets(&learned);
    let mut main_sets: Vec<(String, &ModelSet)> = vec![
        (paper_form_label(None), &learned.paper_form),
        ("study, stepwise".to_string(), &learned.stepwise),
        (HELD_OUT_LABEL.to_string(), &learned.held_out),
        ("paper (as printed)".to_string(), &paper),
        ("paper_corrected".to_string(), &corrected),
    ];
    main_sets.extend(weighted_sets.iter().map(|(l, s)| (l.clone(), *s)));
    for (label, set) in &main_sets {
        designs.push(DesignRow { label: label.clone(), admissible: design(set, &caps, &pgvs, &rule)?.1 });
    }
    for (r, al) in &others {
        designs.push(DesignRow {
            label: paper_form_label(Some(*r)),
            admissible: design(&al.paper_form, &caps, &pgvs, &rule)?.1,
        });
    }
    // The replicates' decisions serve the bootstrap section and the decision section.
    let rep_decisions = decision::replicate_decisions(&boot.paper_form, &caps, &pgvs, &rule)?;
    let (bootstrap, fragility_csv) =
        bootstrap_summary(&learned, &boot, &rep_decisions, &curves, &caps, &pgvs, &rule, cfg.bootstrap_reselect)?;
    let risk = risk_rows(&learned, &boot)?;
    let outcomes = outcomes::outcome_fragility(&table, &learned, &caps, &curves, cfg.bootstrap_seed ^ 0x0C0A)?;
    // The as-built models compared, and the model set with the other model's Eq. (15).
    let main_model = cfg.asbuilt.as_str();
    let main_refit = learned.paper_form_reports.iter().find(|m| m.key == "drift_asbuilt").cloned();
    let mut asbuilt_rows = Vec::new();
    let mut alt_set = None;
    if let Some(r) = main_refit.clone() {
        asbuilt_rows.push(decision::asbuilt_model_row(
            &table,
            main_model,
            "asbuilt_drift_ratio",
            "asbuilt_collapsed",
            r,
            &learned.paper_form,
            &caps,
        )?);
    }
    if cfg.compare_asbuilt {
        let other = cfg.asbuilt.other().as_str();
        let col = format!("asbuilt_{other}_drift_ratio");
        let (pf, _) = learning::asbuilt_refit(cfg, &table, &col)?;
        let set = learning::with_asbuilt(&learned.paper_form, &pf, &format!("study_paper_form_asbuilt_{other}"))?;
        asbuilt_rows.push(decision::asbuilt_model_row(
            &table,
            other,
            &col,
            &format!("asbuilt_{other}_collapsed"),
            pf,
            &set,
            &caps,
        )?);
        alt_set = Some((format!("study, paper form, as-built {other}"), set));
    }
    let mut decision_sets = main_sets.clone();
    for (r, al) in &others {
        decision_sets.push((paper_form_label(Some(*r)), &al.paper_form));
    }
    if let Some((label, set)) = &alt_set {
        decision_sets.push((label.clone(), set));
    }
    let decision = decision::decision_results(
        &decision_sets,
        &learned.paper_form,
        &rep_decisions,
        &outcomes,
        &caps,
        &pgvs,
        &rule,
        &inp.bridges,
        asbuilt_rows,
        main_model,
    )?;
    let im_choice = im_choice::im_choice(&table, inp)?;
    let stripes = match &cfg.stripes {
        Some(st) => Some(stripes::stripe_results(st, &table)?),
        None => None,
    };
    times.push(("fragility curves, bands, figures and design", t.elapsed().as_secs_f64()));
    let impact_rules = impact_rules(cfg, &table, &learned, &others, &designs)?;
    let column_match = super::column_match::for_study(cfg, &table)?;
    let decision_cases = decision_cases(cfg, &table, decision_table.as_ref())?;
    let mut summary = summary(cfg, &learned, &designs, &impact_rules, &decision);
    summary.decision_cases = decision_cases.as_ref().map(|d| d.classes);
    summary.full_contact_drift_ratio = column_match.as_ref().map(|c| [c.p10, c.p50, c.p90]);
    summary.full_contact_drift_ratio_sdof =
        column_match.as_ref().and_then(|c| c.sdof.as_ref()).map(|c| [c.p10, c.p50, c.p90]);
    let results = StudyResults {
        version: env!("CARGO_PKG_VERSION").to_string(),
        setup: setup(cfg, inp, &others, mc_check, failures),
        motions: motion_summary(cfg, inp, &table)?,
        quantiles: quantile_rows(inp, &table)?,
        classes: class_table(cfg, &table, &others)?,
        equations: equations(&learned),
        stepwise: learned.stepwise_reports.clone(),
        stepwise_pool: learning::FRAGILITY_POOL.len(),
        asbuilt_pool: learning::ASBUILT_POOL.len(),
        decision_cases,
        full_pool: learned
            .full_pool
            .iter()
            .map(|(key, selected, score)| PoolSelection { key: key.clone(), selected: selected.clone(), score: *score })
            .collect(),
        not_fitted: not_fitted(&learned),
        weights: learned
            .weights
            .as_ref()
            .map(|(points, balance)| WeightSensitivity { points: points.clone(), balance: *balance }),
        weighting: weighting(&learned, &caps)?,
        summary,
        column_match,
        direct: None,
        validation: None,
        answer: None,
        designs,
        bootstrap,
        risk,
        outcomes,
        im_choice,
        stripes,
        impact_rules,
        decision,
    };
    Ok((Analysis { table, learned, others, boot, pgvs, fragility_csv, results, direct: None }, times))
}

/// Stage 5 under the main rule (with the decision cases) and every other rule (the
/// decision cases are analysed under the main rule only).
fn learn_rules(
    cfg: &StudyConfig,
    table: &Table,
    decision: Option<&Table>,
) -> Result<(Learned, Vec<(ImpactRule, Learned)>)> {
    let main = learning::learn(cfg, table, decision, Rule::Main)?;
    let others = cfg
        .other_rules()
        .into_iter()
        .map(|r| Ok((r, learning::learn(cfg, table, None, Rule::Other(r))?)))
        .collect::<Result<_>>()?;
    Ok((main, others))
}

/// The counts of the decision cases (None without them).
fn decision_cases(cfg: &StudyConfig, table: &Table, d: Option<&Table>) -> Result<Option<DecisionCasesResults>> {
    Ok(match (&cfg.decision_cases, d) {
        (Some(dc), Some(d)) => Some(DecisionCasesResults::new(table, d, dc)?),
        _ => None,
    })
}

fn setup(
    cfg: &StudyConfig,
    inp: &Inputs,
    others: &[(ImpactRule, Learned)],
    mc_check: McCheck,
    failures: usize,
) -> Setup {
    let (lo, hi) = inp.record_use.iter().fold((usize::MAX, 0), |(a, b), r| (a.min(r.1), b.max(r.1)));
    Setup {
        n_bridges: cfg.n_bridges,
        population_seed: cfg.population_seed,
        rank_correlation: RankCorrelation { before: inp.rank_correlation.0, after: inp.rank_correlation.1 },
        redrawn: inp.redrawn.iter().map(|&(bridge, redraws)| Redrawn { bridge, redraws }).collect(),
        n_cases: inp.cases.len(),
        records_used: inp.record_use.iter().filter(|r| r.1 > 0).count(),
        record_uses: RecordUses { fewest: lo, most: hi },
        motion_source: cfg.motion_source().label(),
        paper_like: matches!(cfg.motion_source(), motion_set::MotionSource::PaperLike { .. }),
        explicit_motions: inp.explicit_motions,
        scale_groups: cfg.scale_groups.clone(),
        impact_rule: cfg.impact_rule.as_str().to_string(),
        other_rules: others.iter().map(|(r, _)| r.as_str().to_string()).collect(),
        footing: format!("{:?}", cfg.footing),
        rocking_omega_h: cfg.rocking_omega_h,
        rocking_tail_s: cfg.rocking_tail_s,
        hysteresis: format!("{:?}", cfg.hysteresis),
        asbuilt: cfg.asbuilt.as_str().to_string(),
        fibre_integration: cfg.fibre_integration.describe(),
        compare_asbuilt: cfg.compare_asbuilt,
        fixed_base_tail_s: cfg.fixed_base_tail_s,
        p_enter: cfg.p_enter,
        p_remove: cfg.p_remove,
        folds: cfg.folds,
        cv_seed: cfg.cv_seed,
        method: cfg.method_label(),
        pgv_levels: cfg.pgv_levels,
        pgv_from_m_s: cfg.pgv_from_m_s,
        pgv_to_m_s: cfg.pgv_to_m_s,
        mc_samples: cfg.mc_samples,
        mc_seed: cfg.mc_seed,
        mc_check,
        failures,
    }
}

/// (tan alpha, f_r, scale factor) of every case.
fn paper_cases(t: &Table) -> Result<Vec<(f64, f64, f64)>> {
    let (scales, alpha, fr) = (t.f("scale_factor")?, t.f("alpha_rad")?, t.f("fr_rad_s")?);
    Ok((0..scales.len()).map(|i| (alpha[i].tan(), fr[i], scales[i])).collect())
}

fn motion_summary(cfg: &StudyConfig, inp: &Inputs, t: &Table) -> Result<MotionSummary> {
    let pgv = t.floats("pgv_m_s")?;
    let paper_like = matches!(cfg.motion_source(), motion_set::MotionSource::PaperLike { .. });
    let (median, dispersion) = (motion_set::PAPER_PGV_MEDIAN_M_S, motion_set::PAPER_PGV_DISPERSION);
    let (mut implied_q, mut implied_again) = (None, None);
    if paper_like {
        // The paper-implied scaled distribution: the lognormal times the cases' factors,
        // a mixture whose quantiles are found by bisection in ln PGV.
        let scales = t.f("scale_factor")?;
        let std_normal = statrs::distribution::Normal::standard();
        let nd = |x: f64| statrs::distribution::ContinuousCDF::cdf(&std_normal, x);
        let cdf = |x: f64| {
            scales.iter().map(|s| nd(((x / s).ln() - median.ln()) / dispersion)).sum::<f64>() / scales.len() as f64
        };
        let inv = |p: f64| {
            let (mut lo, mut hi) = (1e-4f64.ln(), 100f64.ln());
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if cdf(mid.exp()) < p { lo = mid } else { hi = mid }
            }
            (0.5 * (lo + hi)).exp()
        };
        implied_q = Some(Quantiles { p5: inv(0.05), p50: inv(0.5), p95: inv(0.95) });
        let cases = paper_cases(t)?;
        let k = scales.len() as f64 / 640.0;
        implied_again = Some(
            motion_set::paper_implied_pgv_lognormal(&cases, 178.0 * k, 76.0 * k)
                .map(|(median, dispersion)| Lognormal { median, dispersion })
                .map_err(|e| e.to_string()),
        );
    }
    Ok(MotionSummary {
        notes: inp.motion_notes.clone(),
        n_cases: pgv.len(),
        pgv_quantiles_m_s: quantiles(pgv).into(),
        paper_implied_quantiles_m_s: implied_q,
        paper_target: Lognormal { median, dispersion },
        implied_again,
    })
}

fn quantile_rows(inp: &Inputs, t: &Table) -> Result<Vec<QuantileRow>> {
    let bq = |f: fn(&rockfrag_sampling::Bridge) -> f64| quantiles(&inp.bridges.iter().map(f).collect::<Vec<_>>());
    let rows = [
        ("T_n (s)", bq(|b| b.props.tn_s), "mostly 0.3-1.2"),
        ("alpha (rad)", bq(|b| b.props.alpha_rad), "pi/30-pi/8 = 0.105-0.393"),
        ("f_r (rad/s)", bq(|b| b.props.fr_rad_s), "mostly 1.0-1.3"),
        ("PGA (g)", quantiles(t.floats("pga_g")?), "Fig. 7(a)"),
        ("PGV (m/s)", quantiles(t.floats("pgv_m_s")?), "Fig. 7(b)"),
        ("omega_v (rad/s)", quantiles(t.floats("omega_v_rad_s")?), "Fig. 7(c)"),
        ("Sa(1.0 s) (g)", quantiles(t.floats("sa_1p0_g")?), "Fig. 7(d)"),
    ];
    Ok(rows.into_iter().map(|(n, q, p)| QuantileRow { name: n.into(), q: q.into(), paper: p.into() }).collect())
}

fn class_table(cfg: &StudyConfig, t: &Table, others: &[(ImpactRule, Learned)]) -> Result<ClassTable> {
    let mut rules =
        vec![RuleClasses { rule: cfg.impact_rule.as_str().to_string(), classes: ClassCounts::of(t.class("class")?) }];
    for (r, _) in others {
        rules.push(RuleClasses {
            rule: r.as_str().to_string(),
            classes: ClassCounts::of(t.class(&format!("class_{}", r.as_str()))?),
        });
    }
    let paper_expected = if matches!(cfg.motion_source(), motion_set::MotionSource::PaperLike { .. }) {
        let cases = paper_cases(t)?;
        let (fc, ov) = motion_set::paper_expected_counts(
            &cases,
            motion_set::PAPER_PGV_MEDIAN_M_S,
            motion_set::PAPER_PGV_DISPERSION,
        );
        Some(ExpectedClasses { full_contact: fc, rocking: cases.len() as f64 - fc - ov, overturned: ov })
    } else {
        None
    };
    Ok(ClassTable { rules, paper_expected })
}

fn equations(l: &Learned) -> Vec<EquationRow> {
    let paper = ModelSet::paper();
    l.paper_form_reports
        .iter()
        .map(|m| {
            let eq = PAPER_PERFORMANCE.iter().find(|e| e.0 == m.key).expect("six equations");
            EquationRow {
                equation: eq.1,
                report: m.clone(),
                // The printed coefficients stand beside the paper forms only.
                paper_coefficients: if m.how.starts_with("paper form") {
                    paper.coefficients(&m.key).unwrap_or_default()
                } else {
                    Vec::new()
                },
                paper_performance: PaperPerformance { metric: eq.2, error: eq.3 },
            }
        })
        .collect()
}

/// The calibration of the class models and P_O of the Fig. 21 bridge at pi/15 and pi/10
/// by each fit of P(O|U).
fn weighting(l: &Learned, caps: &Capacities) -> Result<Weighting> {
    use std::f64::consts::PI;
    let mut p_overturn = Vec::new();
    if let Some(w) = &l.paper_weighting {
        let levels = [0.25, 0.5, 1.0, 2.0];
        for alpha_rad in [PI / 15.0, PI / 10.0] {
            let c = SampleCase { alpha_rad, ..SampleCase::default() };
            let po = |m: &ModelSet| -> Result<Vec<f64>> {
                let pts =
                    rockfrag_fragility::fragility_curves(m, caps, &c, &levels, rockfrag_fragility::Method::ClosedForm)?;
                Ok(pts.iter().map(|p| p.p_overturn).collect())
            };
            let (a, b, d) = (po(&l.paper_form)?, po(&w.weighted)?, po(&w.corrected)?);
            for (k, &pgv_m_s) in levels.iter().enumerate() {
                p_overturn.push(WeightingPoint {
                    alpha_rad,
                    pgv_m_s,
                    calibrated: a[k],
                    weighted: b[k],
                    corrected: d[k],
                });
            }
        }
    }
    let held_out = l
        .held_out_reports
        .iter()
        .map(|m| super::results::HeldOutSelection {
            key: m.key.clone(),
            predictors: m.predictors.clone(),
            coefficients: m.coefficients.clone(),
            steps: l.held_out_paths.iter().find(|p| p.0 == m.key).map(|p| p.1.clone()).unwrap_or_default(),
        })
        .collect();
    Ok(Weighting {
        weight: l.paper_weighting.as_ref().and_then(|w| w.report.minority_weight),
        calibration: l.calibration.clone(),
        p_overturn,
        held_out,
    })
}

/// The label of the model set selected by held-out error.
pub const HELD_OUT_LABEL: &str = "study, held-out selection";

/// The model sets of the paper's class-balancing weight of P(O|U) and its prior
/// correction, labelled for the design and decision tables (empty without a P(O|U)
/// fit).
fn weighting_sets(l: &Learned) -> Vec<(String, &ModelSet)> {
    match &l.paper_weighting {
        Some(w) => vec![
            ("study, paper form, paper weighting".to_string(), &w.weighted),
            ("study, paper form, paper weighting prior-corrected".to_string(), &w.corrected),
        ],
        None => Vec::new(),
    }
}

#[allow(
    clippy::too_many_arguments,
    reason = "the bootstrap section reads the fits, the replicates and the curves at once"
)]
fn bootstrap_summary(
    learned: &Learned,
    boot: &Bootstrap,
    rep_decisions: &[rockfrag_fragility::DesignDecision],
    curves: &Curves,
    caps: &Capacities,
    pgvs: &[f64],
    rule: &rockfrag_fragility::DecisionRule,
    reselect: bool,
) -> Result<(BootstrapSummary, String)> {
    use rayon::prelude::*;
    let b = boot.paper_form.len();
    let base = SampleCase::default();
    let c = curves.at(&learned.paper_form, &base)?;
    let reps = curves.replicates(&base)?;
    // Admissible slenderness over the replicates.
    let base_pts = design(&learned.paper_form, caps, pgvs, rule)?;
    let per: Vec<(Vec<bool>, rockfrag_fragility::AdmissibleRange)> =
        rep_decisions.iter().map(|d| (d.rows.iter().map(|r| r.binding == "neither").collect(), d.admissible)).collect();
    let n_alpha = base_pts.0.len();
    let share: Vec<f64> = (0..n_alpha).map(|k| per.iter().filter(|p| p.0[k]).count() as f64 / b as f64).collect();
    let nonempty: Vec<(f64, f64)> = per.iter().filter_map(|p| p.1).collect();
    let q = |v: &mut Vec<f64>, p: f64| {
        v.sort_by(f64::total_cmp);
        rockfrag_learn::bootstrap::quantile_sorted(v, p)
    };
    let ends = (!nonempty.is_empty()).then(|| {
        let mut lo: Vec<f64> = nonempty.iter().map(|r| r.0).collect();
        let mut hi: Vec<f64> = nonempty.iter().map(|r| r.1).collect();
        EndBands {
            lower_lo_rad: q(&mut lo, 0.05),
            lower_hi_rad: q(&mut lo, 0.95),
            upper_lo_rad: q(&mut hi, 0.05),
            upper_hi_rad: q(&mut hi, 0.95),
        }
    });
    let sw_nonempty = boot
        .stepwise
        .par_iter()
        .map(|m| design(m, caps, pgvs, rule).map(|(_, r)| r.is_some()))
        .collect::<Result<Vec<bool>>>()?
        .iter()
        .filter(|x| **x)
        .count();
    // Conclusions at the level nearest 0.5 m/s.
    let i5 = c
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1.pgv_m_s - 0.5).abs().total_cmp(&(b.1.pgv_m_s - 0.5).abs()))
        .map(|(i, _)| i)
        .unwrap_or(0);
    let col_lower = reps.iter().filter(|r| r[i5].p_column < r[i5].asbuilt[0]).count() as f64 / b as f64;
    let ov_lower = reps.iter().filter(|r| r[i5].p_overturn < r[i5].asbuilt[3]).count() as f64 / b as f64;
    let csv = banded_curves_csv(&c, &reps);
    let summary = BootstrapSummary {
        replicates: b,
        reselect,
        firth_refits: boot.firth_refits,
        skipped: boot.skipped,
        admissible: base_pts.1,
        nonempty_share: nonempty.len() as f64 / b as f64,
        ends,
        stepwise_admissible: design(&learned.stepwise, caps, pgvs, rule)?.1,
        stepwise_nonempty_share: sw_nonempty as f64 / boot.stepwise.len().max(1) as f64,
        alpha_shares: base_pts
            .0
            .iter()
            .enumerate()
            .step_by(5)
            .map(|(k, p)| AlphaShare { alpha_rad: p.alpha_rad, share: share[k] })
            .collect(),
        conclusion_pgv_m_s: c[i5].pgv_m_s,
        column_lower_share: col_lower,
        overturn_lower_share: ov_lower,
    };
    Ok((summary, csv))
}

/// Mean annual frequencies of the Fig. 21 bridge on the example hazard curve, rocking
/// against as-built, with the 5-95 % bootstrap range.
fn risk_rows(learned: &Learned, boot: &Bootstrap) -> Result<Vec<RiskRow>> {
    use rayon::prelude::*;
    let hazard = rockfrag_fragility::HazardCurve::example();
    let base = SampleCase::default();
    let main = rockfrag_fragility::damage_state_rates(&learned.paper_form, &base, &hazard)?;
    let reps: Vec<Vec<(String, f64)>> = boot
        .paper_form
        .par_iter()
        .map(|m| rockfrag_fragility::damage_state_rates(m, &base, &hazard).map_err(Into::into))
        .collect::<Result<_>>()?;
    Ok(main
        .into_iter()
        .enumerate()
        .map(|(k, (state, rate))| {
            let mut v: Vec<f64> = reps.iter().map(|r| r[k].1).collect();
            v.sort_by(f64::total_cmp);
            let band = Band {
                lo: rockfrag_learn::bootstrap::quantile_sorted(&v, 0.05),
                hi: rockfrag_learn::bootstrap::quantile_sorted(&v, 0.95),
            };
            RiskRow { state, rate, band, p_50_years: rockfrag_fragility::probability_in_years(rate, 50.0) }
        })
        .collect())
}

fn impact_rules(
    cfg: &StudyConfig,
    t: &Table,
    l: &Learned,
    others: &[(ImpactRule, Learned)],
    designs: &[DesignRow],
) -> Result<ImpactRules> {
    let design_of = |label: String| designs.iter().find(|d| d.label == label).and_then(|d| d.admissible);
    let rule_rows: Vec<(RuleRow, &Learned)> = std::iter::once((cfg.impact_rule, String::new(), None, l))
        .chain(others.iter().map(|(r, al)| (*r, format!("_{}", r.as_str()), Some(*r), al)))
        .map(|(rule, sfx, other, learned)| {
            Ok((
                RuleRow {
                    rule: rule.as_str().to_string(),
                    classes: ClassCounts::of(t.class(&format!("class{sfx}"))?),
                    impacts: column_sum(t, &format!("impacts{sfx}"))?,
                    energy_gain: column_sum(t, &format!("energy_gain_impacts{sfx}"))?,
                    truncated: column_sum(t, &format!("truncated_sequences{sfx}"))?,
                    admissible: design_of(paper_form_label(other)),
                },
                learned,
            ))
        })
        .collect::<Result<_>>()?;
    let mut coefficients = Vec::new();
    let mut max_rel: f64 = 0.0;
    for m in &l.paper_form_reports {
        let mut terms = vec!["intercept".to_string()];
        terms.extend(m.predictors.iter().cloned());
        for (k, term) in terms.iter().enumerate() {
            let mut values = Vec::new();
            for (_, al) in &rule_rows {
                let v = al.paper_form_reports.iter().find(|b| b.key == m.key).and_then(|b| b.coefficients.get(k));
                if let Some(v) = v
                    && k > 0
                {
                    max_rel = max_rel.max(((v - m.coefficients[k]) / m.coefficients[k].abs().max(1e-9)).abs());
                }
                values.push(v.copied());
            }
            coefficients.push(RuleCoefficient { model: m.key.clone(), term: term.clone(), values });
        }
    }
    let spread = |v: &[usize]| {
        let (lo, hi) = (*v.iter().min().unwrap_or(&0), *v.iter().max().unwrap_or(&0));
        Spread { lowest: lo, highest: hi, depends_on_rule: hi as f64 - lo as f64 > 0.15 * (hi as f64).max(1.0) }
    };
    let ov: Vec<usize> = rule_rows.iter().map(|r| r.0.classes.overturned).collect();
    let fc: Vec<usize> = rule_rows.iter().map(|r| r.0.classes.full_contact).collect();
    let designs_agree = rule_rows.windows(2).all(|p| match (p[0].0.admissible, p[1].0.admissible) {
        (None, None) => true,
        (Some(a), Some(b)) => (a.0 - b.0).abs() < 0.02 && (a.1 - b.1).abs() < 0.02,
        _ => false,
    });
    let all_none = rule_rows.iter().all(|r| r.0.admissible.is_none());
    Ok(ImpactRules {
        coarse: column_sum(t, "coarse_sampling")?,
        compared: !others.is_empty(),
        landings: Landings { flat: column_sum(t, "landings_flat")?, corner: column_sum(t, "landings_corner")? },
        coefficients,
        max_relative_change: max_rel,
        full_contact_spread: spread(&fc),
        overturned_spread: spread(&ov),
        designs_agree,
        all_none,
        rows: rule_rows.into_iter().map(|(r, _)| r).collect(),
    })
}

/// The models not fitted, and why.
fn not_fitted(l: &Learned) -> Vec<NotFitted> {
    l.not_fitted.iter().map(|(k, why)| NotFitted { model: k.clone(), reason: why.clone() }).collect()
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn models(reps: &[ModelReport]) -> OrderedMap<ModelSummary> {
    OrderedMap(
        reps.iter()
            .map(|m| {
                (
                    m.key.clone(),
                    ModelSummary {
                        predictors: m.predictors.clone(),
                        coefficients: m.coefficients.iter().map(|x| finite(*x)).collect(),
                        cv_r2: m.cv_r2.and_then(finite),
                        cv_accuracy_recall: m.cv_accuracy_recall.map(|(a, r)| (finite(a), finite(r))),
                        residual_variance: m.residual_variance.and_then(finite),
                    },
                )
            })
            .collect(),
    )
}

/// `summary.json` of a study: its headline numbers from the learned models, the
/// designs, the impact rules and the decision.
fn summary(
    cfg: &StudyConfig,
    l: &Learned,
    designs: &[DesignRow],
    rules: &ImpactRules,
    decision: &DecisionResults,
) -> Summary {
    let pair = |x: Option<(f64, f64)>| x.map(|x| [x.0, x.1]);
    Summary {
        classes: Classes { full_contact: l.classes.0, rocking: l.classes.1, overturned: l.classes.2 },
        failed: l.failed,
        paper_form: models(&l.paper_form_reports),
        stepwise: models(&l.stepwise_reports),
        balance: l.weights.as_ref().map(|w| Balance {
            factor: finite(w.1.factor),
            accuracy: finite(w.1.accuracy),
            recall: finite(w.1.recall),
        }),
        not_fitted: not_fitted(l),
        admissible_alpha: OrderedMap(
            designs.iter().map(|d| (d.label.clone(), d.admissible.map(|x| [x.0, x.1]))).collect(),
        ),
        impact_rules: OrderedMap(
            rules
                .rows
                .iter()
                .map(|r| {
                    (
                        r.rule.clone(),
                        RuleSummary { classes: r.classes, impacts: r.impacts, truncated_sequences: r.truncated },
                    )
                })
                .collect(),
        ),
        impact_rule: cfg.impact_rule.as_str().to_string(),
        design_answer: OrderedMap(
            decision
                .sets
                .iter()
                .filter(|d| d.route == "PSDM")
                .map(|d| {
                    (
                        d.label.clone(),
                        AnswerSummary {
                            admissible: pair(d.decision.admissible),
                            paper_reading: pair(d.decision.paper_reading),
                            risk_optimal_alpha: d.decision.risk_optimal_alpha,
                        },
                    )
                })
                .collect(),
        ),
        asbuilt: decision
            .asbuilt_models
            .iter()
            .map(|m| AsBuiltSummary { model: m.model.clone(), past_ds: m.past_ds, collapsed: m.collapsed })
            .collect(),
        design_answer_direct: None,
        full_contact_drift_ratio: None,
        full_contact_drift_ratio_sdof: None,
        rocking_columns: Vec::new(),
        validation: None,
        decision_cases: None,
        answer: None,
    }
}
