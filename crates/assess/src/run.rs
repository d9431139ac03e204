//! The analyses of an assessment: every record scaled to every stripe level, the as-built
//! column once per (record, level) and the rocking bridge at every alpha and impact rule.
//! One task per (record, level), run in parallel; the results come back in task order,
//! so they do not depend on the thread count.

use super::bridge::AssessBridge;
use super::options::AssessOptions;
use crate::spec::{AsBuiltModel, StripeIm};
use crate::{Context, Result, bail};
use rayon::prelude::*;
use rockfrag_dynamics::{
    FixedBaseColumn, GroundMotion, ImpactRule, ResponseClass, RockingOptions, simulate_fibre_column,
    simulate_fixed_base,
};
use rockfrag_motions::{IntensityMeasures, Record};

/// The rocking response of one analysis, as the outcomes need it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RockingOutcome {
    /// Response class.
    pub class: ResponseClass,
    /// Peak column drift u_max / H_e.
    pub drift_ratio: f64,
    /// theta_max / alpha.
    pub theta_ratio: f64,
}

/// The as-built response of one analysis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AsBuiltOutcome {
    /// Peak drift ratio (the collapse drift when it collapsed).
    pub drift_ratio: f64,
    /// Collapsed (drift past the collapse drift or no convergence).
    pub collapsed: bool,
}

/// One (record, level).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Task {
    /// Record index in the set.
    pub record: usize,
    /// Stripe index.
    pub level: usize,
    /// Scale factor = level / the record's IM.
    pub scale: f64,
    /// None: the factor is outside the caps, not analysed (counted per stripe).
    pub result: Option<TaskResult>,
}

/// The responses of an analysed task.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TaskResult {
    /// The as-built column.
    pub asbuilt: AsBuiltOutcome,
    /// Rocking responses by [rule][alpha].
    pub rocking: Vec<Vec<RockingOutcome>>,
}

/// The unscaled IM of each record that the stripes scale to.
pub fn record_ims(im: StripeIm, records: &[Record], ims: &[IntensityMeasures], tn_s: f64) -> Result<Vec<f64>> {
    records
        .par_iter()
        .zip(ims)
        .map(|(r, i)| -> Result<f64> {
            let v = match im {
                StripeIm::Pgv => i.pgv_m_s,
                StripeIm::Sa1 => i.sa_1p0_g,
                StripeIm::SaTn => {
                    rockfrag_motions::sa_at_period_m_s2(r, tn_s, 0.05)? / rockfrag_motions::STANDARD_GRAVITY_M_S2
                }
            };
            if !(v.is_finite() && v > 0.0) {
                bail!("record {}: {} = {v}, which no scale factor brings to a level", r.name, im.as_str());
            }
            Ok(v)
        })
        .collect()
}

/// The task list (record-major, levels inside), with the caps applied. Errors before any
/// analysis when a level has no record inside the caps.
pub fn tasks(opts: &AssessOptions, names: &[String], im: &[f64]) -> Result<Vec<Task>> {
    let st = &opts.stripes;
    let mut out = Vec::with_capacity(im.len() * st.levels.len());
    for (r, &v) in im.iter().enumerate() {
        for (l, level) in st.levels.iter().enumerate() {
            out.push(Task { record: r, level: l, scale: level / v, result: None });
        }
    }
    for (l, level) in st.levels.iter().enumerate() {
        let inside = out.iter().filter(|t| t.level == l && (st.scale_min..=st.scale_max).contains(&t.scale)).count();
        if inside == 0 {
            bail!(
                "--stripes: level {l} ({level} {}) needs scale factors outside [{}, {}] for all {} records (e.g. {} at {}); widen --scale-min / --scale-max or move the level",
                st.im.unit(),
                st.scale_min,
                st.scale_max,
                names.len(),
                names.first().map(String::as_str).unwrap_or("-"),
                out.iter().find(|t| t.level == l).map(|t| t.scale).unwrap_or(f64::NAN)
            );
        }
    }
    Ok(out)
}

/// The as-built column model of the assessment.
#[derive(Debug)]
pub enum AsBuilt<'a> {
    /// The fibre column of the bridge's section.
    Fibre(&'a rockfrag_dynamics::section::FibreSection),
    /// The SDOF column calibrated to its pushover.
    Sdof(FixedBaseColumn),
}

/// Runs every task (module docs); `tick` is called once per task done.
#[allow(clippy::too_many_arguments, reason = "the bridge, its models and the motion set of one assessment")]
pub fn run_tasks(
    bridge: &AssessBridge,
    asbuilt: &AsBuilt,
    opts: &AssessOptions,
    records: &[Record],
    tasks: Vec<Task>,
    rules: &[ImpactRule],
    massless: bool,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Task>> {
    let st = &opts.stripes;
    let rockers: Vec<_> = opts.alphas.iter().map(|&a| bridge.rocking(a, massless)).collect::<Result<_>>()?;
    tasks
        .into_par_iter()
        .map(|mut t| -> Result<Task> {
            if !(st.scale_min..=st.scale_max).contains(&t.scale) {
                tick();
                return Ok(t);
            }
            let rec = &records[t.record];
            let ctx = || format!("record {} at level {} (scale {:.4})", rec.name, t.level, t.scale);
            let scaled = rec.scaled(t.scale)?;
            let motion = GroundMotion::new(scaled.dt_s(), scaled.accel_m_s2().to_vec())?;
            let asb = match asbuilt {
                AsBuilt::Fibre(fs) => {
                    let o = opts.integration.options(&bridge.spec.column, bridge.spec.he_m);
                    let r = simulate_fibre_column(
                        fs,
                        bridge.spec.he_m,
                        bridge.spec.deck_mass_kg,
                        bridge.axial_load_n,
                        bridge.spec.zeta,
                        &motion,
                        opts.asbuilt_tail_s,
                        o,
                    )
                    .with_context(|| format!("{}: fibre as-built analysis", ctx()))?;
                    let d = if r.collapsed { r.drift_ratio.max(o.collapse_drift) } else { r.drift_ratio };
                    AsBuiltOutcome { drift_ratio: d, collapsed: r.collapsed }
                }
                AsBuilt::Sdof(col) => {
                    let r = simulate_fixed_base(col, &motion, opts.asbuilt_tail_s)
                        .with_context(|| format!("{}: SDOF as-built analysis", ctx()))?;
                    let d =
                        if r.collapsed { r.drift_ratio.max(rockfrag_dynamics::COLLAPSE_DRIFT) } else { r.drift_ratio };
                    AsBuiltOutcome { drift_ratio: d, collapsed: r.collapsed }
                }
            };
            let rocking = rocking_outcomes(&rockers, rules, opts, &motion, &ctx)?;
            t.result = Some(TaskResult { asbuilt: asb, rocking });
            tick();
            Ok(t)
        })
        .collect()
}

/// The as-built model of `model` for `bridge` (the SDOF column calibrated to the fibre
/// pushover with the degrading rule, as the study's SDOF option).
pub fn asbuilt_model(bridge: &AssessBridge, opts: &AssessOptions) -> Result<Option<FixedBaseColumn>> {
    Ok(match opts.asbuilt {
        AsBuiltModel::Fibre => None,
        // The rocking bridge's hysteretic column is this very column.
        AsBuiltModel::Sdof => match bridge.column_law {
            Some(c) => Some(c),
            None => Some(
                crate::bridge::calibrated_column(
                    &bridge.spec.column,
                    bridge.spec.he_m,
                    bridge.spec.deck_mass_kg,
                    bridge.spec.zeta,
                    opts.integration,
                )
                .context("the SDOF column calibrated to the fibre pushover")?,
            ),
        },
    })
}

/// The rocking bridge at every alpha and rule under one motion, [rule][alpha].
fn rocking_outcomes(
    rockers: &[rockfrag_dynamics::RockingBridge],
    rules: &[ImpactRule],
    opts: &AssessOptions,
    motion: &GroundMotion,
    ctx: &dyn Fn() -> String,
) -> Result<Vec<Vec<RockingOutcome>>> {
    let mut rocking = Vec::with_capacity(rules.len());
    for &rule in rules {
        let ro = RockingOptions { impact_rule: rule, tail_s: opts.rocking_tail_s, ..Default::default() };
        let mut per_alpha = Vec::with_capacity(rockers.len());
        for (a, rb) in opts.alphas.iter().zip(rockers) {
            let r = rockfrag_dynamics::simulate_rocking(rb, motion, &ro)
                .with_context(|| format!("{}: rocking at alpha {a:.5} ({})", ctx(), rule.as_str()))?;
            per_alpha.push(RockingOutcome { class: r.class, drift_ratio: r.drift_ratio, theta_ratio: r.theta_ratio });
        }
        rocking.push(per_alpha);
    }
    Ok(rocking)
}

/// The analysed tasks `done` again with the rocking bridge only, with the footing of
/// `opts.massless_footing` (massless or the bridge's own); the as-built results are kept
/// (they do not depend on the footing). The footing comparison of `rockfrag assess --site`.
pub fn rerun_rocking(
    bridge: &AssessBridge,
    opts: &AssessOptions,
    records: &[Record],
    done: &[Task],
) -> Result<Vec<Task>> {
    let rockers: Vec<_> =
        opts.alphas.iter().map(|&a| bridge.rocking(a, opts.massless_footing)).collect::<Result<_>>()?;
    done.par_iter()
        .map(|t| -> Result<Task> {
            let mut t = t.clone();
            let Some(res) = t.result.as_mut() else { return Ok(t) };
            let rec = &records[t.record];
            let ctx = || format!("record {} at level {} (scale {:.4})", rec.name, t.level, t.scale);
            let scaled = rec.scaled(t.scale)?;
            let motion = GroundMotion::new(scaled.dt_s(), scaled.accel_m_s2().to_vec())?;
            res.rocking = rocking_outcomes(&rockers, &opts.rules, opts, &motion, &ctx)?;
            Ok(t)
        })
        .collect()
}
