//! The case-resampling bootstrap of the study's models (B replicates, one seeded
//! stream each): every model refitted on each resample, Firth's fit where a resample
//! separates, a replicate left out and counted where no refit exists (issue 39).

use super::{Coefs, Learned, Rule, bootstrap_min_rows, dataset, model_set_from, names, pool_of, rows, specs};
use crate::config::StudyConfig;
use crate::table::Table;
use crate::{Context, Result, bail};
use rockfrag_fragility::{ModelSet, Predictor};
use rockfrag_learn::{Criterion, Family, Weights, fit_logistic, fit_ols, stepwise};

/// The stream of the decision cases' resamples (beside the cloud's).
const DECISION_STREAM: u64 = 0xDEC1_5104;

/// The bootstrap of a study's models: B replicate model sets of the paper forms and of
/// the stepwise models.
#[derive(Debug)]
pub struct Bootstrap {
    /// Replicates of the paper-form set.
    pub paper_form: Vec<ModelSet>,
    /// Replicates of the stepwise set.
    pub stepwise: Vec<ModelSet>,
    /// Logistic refits that needed Firth's penalised fit (separated resamples).
    pub firth_refits: usize,
    /// Replicates left out: a separated resample on which Firth's fit did not converge,
    /// or a resample with too few cases of a class for a refit.
    pub skipped: usize,
}

/// Case-resampling bootstrap (B = `cfg.bootstrap`, seed `cfg.bootstrap_seed`, one
/// stream per replicate): every model of `learned` is refitted on each resample with
/// its predictors and minority weight fixed, or with the stepwise selection rerun when
/// `cfg.bootstrap_reselect`; separated logistic resamples are refitted by Firth. A
/// resample with too few cases of a class for a refit (rare: the models are fitted only
/// on twice that many) is left out and counted with the replicates whose Firth fit does
/// not converge (counted, never fatal: issue 39).
pub fn bootstrap(
    cfg: &StudyConfig,
    table: &Table,
    decision: Option<&Table>,
    rule: Rule,
    learned: &Learned,
) -> Result<Bootstrap> {
    use rayon::prelude::*;
    rockfrag_learn::bootstrap::check_replicates(cfg.bootstrap)?;
    let r = rows(table, decision, rule)?;
    let (n, n_decision) = (r.n_cloud, r.len() - r.n_cloud);
    let crit = Criterion::PValue { enter: cfg.p_enter, remove: cfg.p_remove };
    let out: Vec<Option<(ModelSet, ModelSet, usize)>> = (0..cfg.bootstrap as u64)
        .into_par_iter()
        .map(|rep| -> Result<Option<(ModelSet, ModelSet, usize)>> {
            // The cloud resampled as without decision cases (the paper forms' replicates
            // are the cloud's alone), the decision cases on a stream of their own.
            let mut pool = rockfrag_learn::bootstrap::resample(n, rep, cfg.bootstrap_seed);
            if n_decision > 0 {
                let seed = rockfrag_learn::seed::stream_seed(cfg.bootstrap_seed, DECISION_STREAM);
                pool.extend(rockfrag_learn::bootstrap::resample(n_decision, rep, seed).into_iter().map(|i| n + i));
            }
            let sp = specs(&r, &pool);
            let mut firth = 0usize;
            let mut sets = Vec::new();
            for (k, reps) in [&learned.paper_form_reports, &learned.stepwise_reports].into_iter().enumerate() {
                let mut fits: Vec<Coefs> = Vec::new();
                for m in reps {
                    let s = sp.iter().find(|s| s.key == m.key).expect("six specs");
                    // The paper forms learn from the cloud alone.
                    let cloud;
                    let idx: &[usize] = if k == 0 {
                        cloud = s.cloud(&r);
                        &cloud
                    } else {
                        &s.idx
                    };
                    if idx.len() < bootstrap_min_rows(s.logistic) {
                        // A resample with too few cases of the class for a refit: left out
                        // and counted with the non-converged ones (at most 10 %).
                        return Ok(None);
                    }
                    let reselect = cfg.bootstrap_reselect && m.how.starts_with("stepwise");
                    let fixed: Vec<Predictor> = m
                        .predictors
                        .iter()
                        .map(|p| Predictor::from_name(p).with_context(|| format!("unknown predictor {p}")))
                        .collect::<Result<_>>()?;
                    let (d, keep, _, _) = if reselect {
                        dataset(&r, idx, &*s.y, &pool_of(cfg, s.key), false)?
                    } else {
                        dataset(&r, idx, &*s.y, &fixed, true)?
                    };
                    let w = m.minority_weight.map(Weights::Minority).unwrap_or(Weights::Unit);
                    let preds = if reselect {
                        let fam = if s.logistic { Family::Binomial(Weights::Unit) } else { Family::Gaussian };
                        stepwise(&d, "y", &names(&keep), fam, crit).map(|x| x.selected).unwrap_or_else(|_| names(&keep))
                    } else {
                        names(&keep)
                    };
                    if s.logistic {
                        match fit_logistic(&d, "y", &preds, w) {
                            Ok(f) => fits.push((m.key.clone(), preds, f.coefficients, None)),
                            // Separated, or a Newton iteration that does not converge on a
                            // nearly separated resample: Firth's penalised fit, whose
                            // estimate always exists; a resample on which even that does
                            // not converge is left out and counted, never the end of the
                            // study (issue 39).
                            Err(
                                rockfrag_learn::LearnError::Separation { .. }
                                | rockfrag_learn::LearnError::NoConvergence(_),
                            ) => {
                                let Ok(f) = rockfrag_learn::fit_firth_estimate(&d, "y", &preds, w) else {
                                    return Ok(None);
                                };
                                firth += 1;
                                fits.push((m.key.clone(), preds, f.coefficients, None));
                            }
                            Err(
                                rockfrag_learn::LearnError::RankDeficient { .. }
                                | rockfrag_learn::LearnError::TooFewRows { .. },
                            ) => {
                                return Ok(None);
                            }
                            Err(e) => {
                                return Err(
                                    crate::StudyError::from(e).context(format!("bootstrap replicate {rep}: {}", m.key))
                                );
                            }
                        }
                    } else {
                        match fit_ols(&d, "y", &preds) {
                            Ok(f) => fits.push((m.key.clone(), preds, f.coefficients, Some(f.residual_variance))),
                            // A resample whose design is rank-deficient (a repeated case
                            // carrying a whole level of a predictor): left out and counted.
                            Err(
                                rockfrag_learn::LearnError::RankDeficient { .. }
                                | rockfrag_learn::LearnError::TooFewRows { .. },
                            ) => {
                                return Ok(None);
                            }
                            Err(e) => {
                                return Err(
                                    crate::StudyError::from(e).context(format!("bootstrap replicate {rep}: {}", m.key))
                                );
                            }
                        }
                    }
                }
                sets.push(fits);
            }
            let pf = model_set_from(&sets[0], "bootstrap paper form", String::new(), &learned.paper_form)?;
            let sw = model_set_from(&sets[1], "bootstrap stepwise", String::new(), &learned.stepwise)?;
            Ok(Some((pf, sw, firth)))
        })
        .collect::<Result<_>>()?;
    // A replicate that cannot be refitted is left out and counted (the report gives the
    // count); the study's analyses are never lost to it. Only a bootstrap of which no
    // replicate could be refitted at all has nothing to give, and says why.
    let skipped = out.iter().filter(|x| x.is_none()).count();
    if skipped == cfg.bootstrap {
        bail!(
            "none of the {} bootstrap replicates could be refitted (a class too small for a refit, or a separated logistic resample that even Firth's penalised fit could not converge on): too few cases of the minority class for a bootstrap (enlarge the study, or set bootstrap: 2 to skip the bands)",
            cfg.bootstrap
        );
    }
    let out: Vec<(ModelSet, ModelSet, usize)> = out.into_iter().flatten().collect();
    let firth_refits = out.iter().map(|x| x.2).sum();
    let (paper_form, stepwise): (Vec<ModelSet>, Vec<ModelSet>) = out.into_iter().map(|x| (x.0, x.1)).unzip();
    Ok(Bootstrap { paper_form, stepwise, firth_refits, skipped })
}
