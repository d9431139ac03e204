//! Stage 4b: training cases where the decision is made (issue 39, item 4;
//! `StudyConfig::decision_cases`), into `decision_cases.csv`.
//!
//! **Why.** The paper's cloud pairs each bridge with two motions at its own sampled
//! alpha, so the cases thin out exactly where the slenderness decision is read: slender
//! footings under strong shaking, stocky footings at the onset of overturning (in the
//! default cloud every overturned case has alpha <= pi/14). Rather than an adaptive
//! design, which would tie the training set to the first fit's errors and make the
//! cases depend on the models they train, the study adds a fixed multiple-stripe design
//! across alpha: some of the population's bridges, each at every alpha of the decision's
//! sweep (its footing resized, `Bridge::with_alpha`), under records scaled to PGV
//! stripes over the decision's range. The cases are chosen by their predictors (bridge,
//! alpha, PGV), never by their outcome, so the conditional likelihood of every model
//! stays the likelihood of the same conditional probability: the class models remain
//! calibrated probabilities (unlike the paper's class-balancing weight, which selects
//! by outcome), and the demand models remain regressions of the same conditional mean.
//!
//! **Which models learn from them.** The study's own model sets (stepwise, held-out
//! selection; `analysis::learning`) learn from the cloud and these cases together, with
//! folds grouped by bridge, so the copies of a bridge never straddle a fold. The
//! paper's forms, the class counts, the paper's cross-validation and everything the
//! report compares with the paper keep the cloud alone. An as-built analysis does not
//! depend on alpha, so each motion's as-built response is written once, on the row of
//! the sweep's first alpha; the rows of the other alphas leave it empty and the as-built
//! model does not count them twice.

use super::case::{asbuilt, asbuilt_alt, case_ims, header, rocking_bridge, rocking_cells, rocking_options};
use super::inputs::Inputs;
use crate::config::StudyConfig;
use crate::progress::Progress;
use crate::table::{CaseRow, RowStatus};
use crate::{Context, Result};
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use rockfrag_dynamics::{GroundMotion, simulate_rocking};
use rockfrag_sampling::Case;
use std::path::Path;

/// The file the stage writes in the study directory.
pub const DECISION_CASES_FILE: &str = "decision_cases.csv";

/// One motion of the design: a population bridge, a stripe and a scaled record, analysed
/// as built once and rocking at every alpha of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct DecisionMotion {
    /// Population bridge id.
    pub bridge_id: usize,
    /// Stripe index.
    pub stripe: usize,
    /// The stripe's PGV, m/s.
    pub level_m_s: f64,
    /// Record index in the study's motion set.
    pub record_index: usize,
    /// Scale factor (level / the record's PGV).
    pub scale_factor: f64,
}

/// The design's motions, bridge by bridge, stripe by stripe: `bridges` population ids
/// evenly spaced (k n / bridges; every bridge of a smaller population), and for each
/// bridge and stripe `records` distinct records drawn uniformly (one seeded stream per
/// bridge) among those whose scale factor lies within the stripes' caps (fewer where fewer qualify; none at a level no record
/// reaches, said by the report's counts).
pub fn design(cfg: &StudyConfig, inp: &Inputs) -> Result<Vec<DecisionMotion>> {
    let Some(dc) = &cfg.decision_cases else { return Ok(Vec::new()) };
    let n = inp.bridges.len();
    let (copies, st, _) = dc.parse(n)?;
    let mut out = Vec::new();
    for k in 0..copies {
        let bridge_id = k * n / copies;
        let mut rng = rand::rngs::StdRng::seed_from_u64(rockfrag_learn::seed::stream_seed(dc.seed, bridge_id as u64));
        for (stripe, &level) in st.levels.iter().enumerate() {
            let mut eligible: Vec<usize> = (0..inp.records.len())
                .filter(|&r| {
                    let s = level / inp.base_ims[r].pgv_m_s;
                    s.is_finite() && (st.scale_min..=st.scale_max).contains(&s)
                })
                .collect();
            // A partial Fisher-Yates shuffle: the first `records` of a random order.
            let take = dc.records.min(eligible.len());
            for i in 0..take {
                let j = rng.random_range(i..eligible.len());
                eligible.swap(i, j);
            }
            for &record_index in &eligible[..take] {
                out.push(DecisionMotion {
                    bridge_id,
                    stripe,
                    level_m_s: level,
                    record_index,
                    scale_factor: level / inp.base_ims[record_index].pgv_m_s,
                });
            }
        }
    }
    Ok(out)
}

/// The rows of one motion: one per alpha (case ids from `first_id`), the as-built
/// response on the first.
fn motion_rows(
    cfg: &StudyConfig,
    inp: &Inputs,
    m: &DecisionMotion,
    alphas: &[f64],
    first_id: usize,
) -> Result<Vec<CaseRow>> {
    let b = &inp.bridges[m.bridge_id];
    let rec = &inp.records[m.record_index];
    let what = || format!("decision case of bridge {}, record {}, PGV {} m/s", m.bridge_id, rec.name, m.level_m_s);
    let scaled = rec.scaled(m.scale_factor).with_context(what)?;
    let motion = GroundMotion::new(scaled.dt_s(), scaled.accel_m_s2().to_vec()).with_context(what)?;
    let case = Case {
        case_id: first_id,
        bridge_id: m.bridge_id,
        motion_id: m.record_index,
        record: rec.name.clone(),
        record_index: m.record_index,
        scale_factor: m.scale_factor,
    };
    let main = asbuilt(cfg, inp, &case, &motion, cfg.asbuilt).with_context(what)?;
    let alt = asbuilt_alt(cfg, inp, &case, &motion).with_context(what)?;
    let opts = rocking_options(cfg);
    let mut rows = Vec::with_capacity(alphas.len());
    for (k, &alpha) in alphas.iter().enumerate() {
        let copy = b.with_alpha(alpha, &inp.assumptions).with_context(what)?;
        let bridge = rocking_bridge(cfg, inp, &copy).with_context(what)?;
        let r = simulate_rocking(&bridge, &motion, &opts).with_context(|| format!("{}, alpha {alpha}", what()))?;
        rows.push(CaseRow {
            case_id: first_id + k,
            bridge_id: m.bridge_id,
            record: rec.name.clone(),
            scale_factor: m.scale_factor,
            bridge: copy.csv_values().into_iter().skip(1).collect(),
            ims: Some(case_ims(&inp.base_ims[m.record_index], rec, m.scale_factor, alpha)),
            rocking: Some(rocking_cells(&r)),
            asbuilt: (k == 0).then(|| main.clone()),
            asbuilt_alt: if k == 0 { alt.clone() } else { None },
            other_rules: cfg.other_rules().into_iter().map(|r| (r, None)).collect(),
            stripe: cfg.stripes.as_ref().map(|_| (m.stripe, m.level_m_s)),
            status: RowStatus::Ok,
        });
    }
    Ok(rows)
}

/// Runs the design into `out/decision_cases.csv` (the header of `cases.csv`), in
/// parallel over motions with the rows in design order (the file does not depend on the
/// thread count). Returns the number of rows; nothing is written without
/// `decision_cases`.
pub fn run_decision_cases(cfg: &StudyConfig, inp: &Inputs, out: &Path, progress: &dyn Progress) -> Result<usize> {
    let Some(dc) = &cfg.decision_cases else { return Ok(0) };
    let (_, _, alphas) = dc.parse(inp.bridges.len())?;
    let motions = design(cfg, inp)?;
    progress.start("training cases across alpha (decision cases)", motions.len() as u64);
    let rows: Vec<Vec<CaseRow>> = motions
        .par_iter()
        .enumerate()
        .map(|(i, m)| {
            let r = motion_rows(cfg, inp, m, &alphas, i * alphas.len());
            progress.inc(1);
            r
        })
        .collect::<Result<_>>()?;
    progress.finish();
    let path = out.join(DECISION_CASES_FILE);
    let tmp = path.with_extension("csv.tmp");
    let mut n = 0;
    {
        let mut w = csv::Writer::from_path(&tmp).with_context(|| format!("writing {}", tmp.display()))?;
        w.write_record(header(cfg))?;
        for row in rows.iter().flatten() {
            w.write_record(row.cells(cfg))?;
            n += 1;
        }
        w.flush()?;
    }
    std::fs::rename(&tmp, &path).with_context(|| format!("writing {}", path.display()))?;
    Ok(n)
}
