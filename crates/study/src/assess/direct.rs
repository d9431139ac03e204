//! The study's "Fig. 21 by direct simulation": `assess` of the Fig. 21 bridge on the
//! study's own motion set (its configuration's `direct`), the decision beside the
//! surrogate's (the study's own paper-form models at this bridge), and whether the
//! surrogate's answer stands.

use super::{Assessment, assess, bridge::BridgeSpec, options::AssessOptions, pick_records};
use crate::config::{DirectCheck, FootingModel, StudyConfig};
use crate::run::Inputs;
use crate::{Context, Result};
use rockfrag_fragility::{AdmissibleRange, ModelSet};
use serde::Serialize;

/// An alpha range with named ends (None: none).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Range {
    /// Smallest alpha, rad.
    pub from_rad: f64,
    /// Largest alpha, rad.
    pub to_rad: f64,
}

fn range(r: AdmissibleRange) -> Option<Range> {
    r.map(|(from_rad, to_rad)| Range { from_rad, to_rad })
}

/// One alpha of the direct decision.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirectAlpha {
    /// Slenderness, rad.
    pub alpha_rad: f64,
    /// The criteria that fail by direct simulation.
    pub binding: String,
    /// Largest P_O - P_DS4.
    pub overturn_excess: f64,
    /// Largest P_C - P_DS1.
    pub column_excess: f64,
    /// Share of bootstrap replicates in which it is admissible (None without bootstrap).
    pub admissible_share: Option<f64>,
    /// The surrogate's binding criteria there.
    pub surrogate_binding: String,
}

/// The report's numbers of the direct check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirectSummary {
    /// Records, levels, alphas.
    pub records: usize,
    /// Stripe levels.
    pub levels: usize,
    /// The stripes' IM range, m/s (PGV) or g.
    pub level_from: f64,
    /// See `level_from`.
    pub level_to: f64,
    /// The IM's unit.
    pub unit: String,
    /// Rocking and as-built analyses.
    pub rocking_analyses: usize,
    /// See `rocking_analyses`.
    pub asbuilt_analyses: usize,
    /// w_n of the bridge, rad/s.
    pub omega_n_rad_s: f64,
    /// Deck mass, kg.
    pub deck_mass_kg: f64,
    /// The direct admissible range.
    pub admissible: Option<Range>,
    /// The direct paper reading.
    pub paper_reading: Option<Range>,
    /// The direct risk-optimal alpha (an admissible one).
    pub risk_optimal_alpha: Option<f64>,
    /// The direct cost-optimal alpha (an admissible one).
    pub cost_optimal_alpha: Option<f64>,
    /// Rocking costs less a year than as built at the cost-optimal alpha.
    pub rocking_cheaper: bool,
    /// What sets each end of the direct range.
    pub ends: Option<rockfrag_fragility::decision::RangeEnds>,
    /// The sweep's largest spacing, rad.
    pub alpha_step_rad: f64,
    /// The criteria's tolerance.
    pub tolerance: f64,
    /// The surrogate's admissible range at this bridge.
    pub surrogate_admissible: Option<Range>,
    /// The surrogate's paper reading.
    pub surrogate_paper_reading: Option<Range>,
    /// The surrogate's answer stands (same admissible range and paper reading).
    pub surrogate_stands: bool,
    /// Share of bootstrap replicates with an admissible alpha.
    pub any_admissible_share: Option<f64>,
    /// Per alpha.
    pub rows: Vec<DirectAlpha>,
    /// The largest surrogate - direct differences (quantity, route, where).
    pub largest: Vec<super::LargestDifference>,
}

/// The options of a direct assessment on a study's terms (`check`'s stripes, sweep,
/// bootstrap and seed; the study's impact rule, as-built column and its integration,
/// time-history tails, footing model and decision tolerance): the Fig. 21 check here
/// and the held-out validation's stripes.
pub fn study_options(cfg: &StudyConfig, check: &DirectCheck) -> Result<AssessOptions> {
    let (stripes, alphas) = check.parse()?;
    Ok(AssessOptions {
        stripes,
        alphas,
        rules: vec![cfg.impact_rule],
        asbuilt: cfg.asbuilt,
        integration: cfg.fibre_integration,
        bootstrap: check.bootstrap,
        seed: check.seed,
        rocking_tail_s: cfg.rocking_tail_s,
        asbuilt_tail_s: cfg.fixed_base_tail_s,
        massless_footing: cfg.footing == FootingModel::Massless,
        tolerance: cfg.decision_tolerance,
        ..AssessOptions::with_defaults()
    })
}

/// Runs the direct check of `cfg.direct` (None when the configuration has none).
pub fn direct_check(
    cfg: &StudyConfig,
    inp: &Inputs,
    models: &ModelSet,
    progress: &dyn crate::Progress,
) -> Result<Option<(Assessment, DirectSummary)>> {
    let Some(d) = &cfg.direct else { return Ok(None) };
    let opts = study_options(cfg, d)?;
    let n = (d.records > 0).then_some(d.records);
    let (records, ims) = pick_records(inp.records.clone(), inp.base_ims.clone(), n);
    let bridge = BridgeSpec::fig21_for(cfg.rocking_column, cfg.fibre_integration)?
        .prepare_with(cfg.rocking_column, cfg.fibre_integration)?;
    let label = cfg.motion_source().label();
    progress.start(
        "the Fig. 21 bridge by direct simulation (records x levels)",
        (records.len() * opts.stripes.levels.len()) as u64,
    );
    let a = assess(bridge, &label, &records, &ims, &opts, Some(models), &|| progress.inc(1))
        .context("the Fig. 21 bridge by direct simulation")?;
    progress.finish();
    let s = summarise(&a);
    Ok(Some((a, s)))
}

fn summarise(a: &Assessment) -> DirectSummary {
    let d = &a.decisions[0];
    let sur = a.surrogate.as_ref();
    let sd = sur.and_then(|s| s.decision.as_ref());
    DirectSummary {
        records: a.records.len(),
        levels: a.levels.len(),
        level_from: a.levels[0],
        level_to: *a.levels.last().unwrap_or(&a.levels[0]),
        unit: a.unit.clone(),
        rocking_analyses: a.analyses.0,
        asbuilt_analyses: a.analyses.1,
        omega_n_rad_s: a.bridge.omega_n_rad_s,
        deck_mass_kg: a.bridge.spec.deck_mass_kg,
        admissible: range(d.admissible),
        paper_reading: range(d.paper_reading),
        risk_optimal_alpha: d.risk_optimal_alpha,
        cost_optimal_alpha: d.cost_optimal_alpha,
        rocking_cheaper: d.rocking_cheaper,
        ends: d.ends.clone(),
        alpha_step_rad: d.alpha_step_rad,
        tolerance: d.rule.tolerance,
        surrogate_admissible: sd.and_then(|s| range(s.admissible)),
        surrogate_paper_reading: sd.and_then(|s| range(s.paper_reading)),
        surrogate_stands: sur.and_then(|s| s.same_answer).unwrap_or(false),
        any_admissible_share: a.bootstrap.as_ref().map(|b| b.any_admissible_share),
        rows: d
            .rows
            .iter()
            .enumerate()
            .map(|(i, r)| DirectAlpha {
                alpha_rad: r.alpha_rad,
                binding: r.binding.clone(),
                overturn_excess: r.overturn.max_excess,
                column_excess: r.column.max_excess,
                admissible_share: a.bootstrap.as_ref().map(|b| b.admissible_share[i]),
                surrogate_binding: sd.map(|s| s.rows[i].binding.clone()).unwrap_or_default(),
            })
            .collect(),
        largest: sur.map(|s| s.largest.iter().take(4).cloned().collect()).unwrap_or_default(),
    }
}
