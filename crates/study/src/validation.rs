//! The surrogates against direct simulation on held-out bridges (issue 39): every model
//! set of the study checked where it is used, on bridges it was not fitted to.
//!
//! **Held-out bridges.** K bridges drawn from the study's population distributions
//! (Table 1, the same Latin hypercube) with a seed of their own
//! ([`Validation::seed`]), so that none is a bridge of the study.
//!
//! **(a) The held-out cloud.** The K bridges under new motions of the study's motion
//! model (the motion set rebuilt with the validation's seed where the set is simulated;
//! a fixed set of records, e.g. FEMA P695, is paired and scaled afresh), `motions` each,
//! scaled as in the study (its scale groups in proportion), analysed by the study's own
//! case runner into `validation/cases.csv`. Each model set is evaluated at every case's
//! own IMs and bridge parameters (`rockfrag_fragility::scenario_point`), and each
//! probability (P_U, P(O|U) over the uplifted cases, P_O, P_C, P_I, as-built DS1-DS4) is
//! set against what the case shows: the class for P_U, P(O|U) and P_O, and for the
//! damage states the capacity convolved with the observed demand, P(C < D) with the
//! study's lognormal capacity (overturning and as-built collapse count 1), exactly as
//! the direct multiple-stripe curves count them (`assess::fit`). Reported: a
//! reliability diagram per probability (10 equal bins of the prediction), the Brier
//! score and the mean observed - predicted per bin.
//!
//! **(b) Multiple stripes.** Each held-out bridge assessed directly (`assess`: the
//! study's motion set, `records` records evenly spaced, `stripes`, `alphas`, the
//! study's as-built column and impact rule, no bootstrap); every model set evaluated at
//! each analysed record's own scaled IMs and averaged per stripe (the `own IMs` route
//! of `surrogate.csv`) against the simulated fractions: per bridge and quantity the
//! mean and largest |difference| over the stripes with at least
//! [`MIN_STRIPE_RECORDS`] records, and the decision interval of each route (the
//! direct curves; the model set at the Fig. 21 secondary IMs, its answer for the
//! bridge).
//!
//! **Verdict** ([`SetVerdict`]): a model set passes when, on every held-out bridge, the
//! mean |difference| of P_O, P_C and as-built DS4 is at most [`MEAN_TOLERANCE`] and the
//! largest at most [`MAX_TOLERANCE`], and every reliability bin of at least
//! [`MIN_BIN_CASES`] cases lies within [`BIN_TOLERANCE`] of the diagonal. The study's
//! answer comes from its paper form when that passes; otherwise from the direct
//! simulation of the Fig. 21 bridge, and the report says so ([`Trusted`]).

pub use crate::analysis::validation::*;
pub use crate::config::Validation;

use crate::analysis::learning::table_scenarios;
use crate::assess::bridge::BridgeSpec;
use crate::assess::direct::study_options;
use crate::assess::fit::{asbuilt_values, rocking_values};
use crate::assess::run::{AsBuiltOutcome, RockingOutcome};
use crate::assess::{QUANTITIES, assess_sets, pick_records};
use crate::config::{DirectCheck, StudyConfig};
use crate::motion_set::MotionSource;
use crate::outputs::load_population_config;
use crate::run::Inputs;
use crate::table::{CaseStatus, Table};
use crate::{Context, Result, bail};
use rockfrag_dynamics::ResponseClass;
use rockfrag_fragility::{Capacities, ModelSet, scenario_point};
use std::path::Path;

/// The configuration of the held-out cloud: K bridges of another seed, `motions` each,
/// the motion set rebuilt with the validation's seed, the scale groups in proportion,
/// one impact rule and one as-built model, no direct check or validation of its own.
pub fn cloud_config(cfg: &StudyConfig, v: &Validation) -> StudyConfig {
    let mut c = cfg.clone();
    c.n_bridges = v.bridges;
    c.population_seed = v.seed;
    c.design_seed = v.seed.wrapping_add(1);
    c.motions_per_bridge = v.motions;
    c.motions = match &cfg.motions {
        MotionSource::PaperLike { near_fault, far_field, embedded, .. } => MotionSource::PaperLike {
            near_fault: *near_fault,
            far_field: *far_field,
            embedded: *embedded,
            seed: v.seed.wrapping_add(2),
        },
        MotionSource::Synthetic { scenarios, .. } => {
            MotionSource::Synthetic { scenarios: scenarios.clone(), seed: v.seed.wrapping_add(2) }
        }
        other => other.clone(),
    };
    let total = v.bridges * v.motions;
    let whole: usize = cfg.scale_groups.iter().map(|g| g.count).sum::<usize>().max(1);
    let mut left = total;
    let n = cfg.scale_groups.len();
    c.scale_groups = cfg
        .scale_groups
        .iter()
        .enumerate()
        .map(|(i, g)| {
            let k = if i + 1 == n { left } else { (g.count * total).div_ceil(whole).min(left) };
            left -= k;
            rockfrag_sampling::ScaleGroup { count: k, ..*g }
        })
        .filter(|g| g.count > 0)
        .collect();
    c.compare_impact_rules = false;
    c.compare_asbuilt = false;
    c.direct = None;
    c.validation = None;
    c
}

/// Runs the validation of `sets` (label, model set; the first is the study's main set)
/// for the study `cfg` whose inputs are `inp`, the cloud's files in `dir`.
pub fn validate(
    cfg: &StudyConfig,
    inp: &Inputs,
    sets: &[(String, &ModelSet)],
    dir: &Path,
    progress: &dyn crate::Progress,
) -> Result<ValidationResults> {
    let Some(v) = &cfg.validation else { bail!("the configuration has no validation") };
    v.check()?;
    let t0 = std::time::Instant::now();
    let caps = Capacities::default();
    // (a) The held-out cloud.
    let vcfg = cloud_config(cfg, v);
    crate::run::prepare_dir(&vcfg, dir, false, true).context("validation: the held-out cloud's directory")?;
    progress.start("validation: the held-out cloud's population and motions", 0);
    let vin = crate::run::prepare_in(&vcfg, Some(dir)).context("validation: the held-out cloud's inputs")?;
    progress.finish();
    let failed = crate::run::run_cases(
        &vcfg,
        &vin,
        &dir.join("cases.csv"),
        crate::run::Shard::ALL,
        Default::default(),
        &crate::progress::Prefixed("validation: the held-out cloud, ", progress),
    )
    .context("validation: the held-out cloud's analyses")?;
    let table = Table::read_for_analysis(&dir.join("cases.csv"))?;
    let cloud = cloud_rows(&table, sets, &caps)?;
    // (b) Multiple stripes on each held-out bridge: the cloud's own bridges (the same
    // population, drawn once), with the options of the study's direct check.
    let check = DirectCheck {
        records: v.records,
        stripes: v.stripes.clone(),
        alphas: v.alphas.clone(),
        bootstrap: 0,
        seed: v.seed,
    };
    let opts = study_options(cfg, &check)?;
    let n = (v.records > 0).then_some(v.records);
    let (records, ims) = pick_records(inp.records.clone(), inp.base_ims.clone(), n);
    let assumptions = load_population_config(cfg.population_file.as_deref().map(Path::new))?.assumptions;
    let label = cfg.motion_source().label();
    let model_refs: Vec<&ModelSet> = sets.iter().map(|s| s.1).collect();
    let mut bridges = Vec::with_capacity(v.bridges);
    let tasks_per_bridge = (records.len() * opts.stripes.levels.len()) as u64;
    progress.start(
        "validation: the held-out bridges by direct simulation (records x levels)",
        tasks_per_bridge * v.bridges as u64,
    );
    for id in 0..v.bridges {
        let spec = BridgeSpec::from_bridge(&vin.bridges[id], &assumptions, id);
        let bridge = spec
            .prepare_with(cfg.rocking_column, cfg.fibre_integration)
            .with_context(|| format!("validation: held-out bridge {id}"))?;
        let (omega_n_rad_s, he_m, zeta) = (bridge.omega_n_rad_s, bridge.spec.he_m, bridge.spec.zeta);
        let (a, comps) = assess_sets(bridge, &label, &records, &ims, &opts, &model_refs, &|| progress.inc(1))
            .with_context(|| format!("validation: held-out bridge {id} by direct simulation"))?;
        let checks = comps
            .iter()
            .zip(sets)
            .map(|(c, (name, _))| {
                let quantities: Vec<QuantityError> = QUANTITIES
                    .iter()
                    .enumerate()
                    .map(|(q, qn)| {
                        let counted: Vec<_> = c.rows.iter().filter(|r| r.own_records >= MIN_STRIPE_RECORDS).collect();
                        let d: Vec<f64> = counted.iter().map(|r| (r.own[q] - r.direct[q]).abs()).collect();
                        let beyond_noise = counted
                            .iter()
                            .zip(&d)
                            .filter(|(r, d)| **d > noise_bound(r.own[q], r.own_records + r.own_undefined))
                            .count();
                        QuantityError {
                            quantity: qn.to_string(),
                            mean_abs: (!d.is_empty()).then(|| d.iter().sum::<f64>() / d.len() as f64),
                            max_abs: d.iter().copied().reduce(f64::max),
                            stripes: d.len(),
                            beyond_noise,
                        }
                    })
                    .collect();
                // A quantity without a counted stripe is not checked, and a set is
                // within the targets only where every verdict quantity was checked.
                let passes = VERDICT_QUANTITIES.iter().all(|&q| {
                    let e = &quantities[q];
                    e.mean_abs.is_some_and(|m| m <= MEAN_TOLERANCE) && e.max_abs.is_some_and(|m| m <= MAX_TOLERANCE)
                });
                BridgeSetCheck {
                    set: name.clone(),
                    quantities,
                    admissible: c.decision.as_ref().and_then(|d| d.admissible),
                    passes,
                }
            })
            .collect();
        bridges.push(BridgeCheck {
            id,
            omega_n_rad_s,
            he_m,
            zeta,
            direct_admissible: a.decisions[0].admissible,
            sets: checks,
        });
    }
    progress.finish();
    let step = crate::config::parse_alphas(&v.alphas)?.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let verdicts: Vec<SetVerdict> = sets.iter().map(|(name, _)| verdict(name, &cloud, &bridges, step)).collect();
    let trusted = match verdicts.first() {
        Some(m) if m.passes => Trusted {
            route: "surrogate".into(),
            set: Some(m.set.clone()),
            why: format!(
                "the {} models are within the targets on all {} held-out bridges and in every counted reliability bin",
                m.set, v.bridges
            ),
        },
        Some(m) => Trusted {
            route: "direct simulation".into(),
            set: None,
            why: format!(
                "the {} models miss the targets (within them on {} of {} held-out bridges{}), so the study's answer is the direct simulation's",
                m.set,
                m.bridges_passing,
                v.bridges,
                m.worst_bin_gap.map(|g| format!(", largest reliability-bin gap {g:.3}")).unwrap_or_default()
            ),
        },
        None => Trusted { route: "direct simulation".into(), set: None, why: "no model set to check".into() },
    };
    Ok(ValidationResults {
        config: v.clone(),
        cloud_cases: table.n,
        cloud_failed: failed,
        cloud,
        bridges,
        verdicts,
        trusted,
        targets: TARGETS,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// (a): every set's predictions at every analysed case against its outcome.
fn cloud_rows(t: &Table, sets: &[(String, &ModelSet)], caps: &Capacities) -> Result<Vec<CloudRow>> {
    let scen = table_scenarios(t)?;
    let status = t.status()?;
    let class = t.class("class")?;
    let drift = t.f("drift_ratio")?;
    let theta = t.f("theta_ratio")?;
    let asb = t.f("asbuilt_drift_ratio")?;
    let collapsed = t.f("asbuilt_collapsed")?;
    // Observed values per case: [P_U, P(O|U) (uplifted only), P_O, P_C, P_I, DS1..DS4].
    let mut obs: Vec<(usize, [f64; 9])> = Vec::new();
    for i in 0..t.n {
        let (CaseStatus::Ok, Some(c)) = (status[i], class[i]) else { continue };
        let r = rocking_values(&RockingOutcome { class: c, drift_ratio: drift[i], theta_ratio: theta[i] }, caps);
        let a = asbuilt_values(&AsBuiltOutcome { drift_ratio: asb[i], collapsed: collapsed[i] == 1.0 }, caps);
        let over = if c == ResponseClass::Overturned { 1.0 } else { 0.0 };
        // P_C of Eq. (5) is column DS1 or overturning; P_I of Eq. (6) impact or overturning.
        obs.push((i, [r[0], over, over, r[2], r[6], a[0], a[1], a[2], a[3]]));
    }
    let mut out = Vec::new();
    for (name, m) in sets {
        let mut pred: Vec<Vec<f64>> = vec![Vec::new(); 9];
        let mut seen: Vec<Vec<f64>> = vec![Vec::new(); 9];
        let mut undefined = 0usize;
        for (i, o) in &obs {
            let p = match scenario_point(m, caps, &scen[*i]) {
                Ok(p) => p,
                Err(rockfrag_fragility::FragilityError::NonFinitePredictor { .. }) => {
                    undefined += 1;
                    continue;
                }
                Err(e) => return Err(e.into()),
            };
            let a = p.asbuilt;
            let v =
                [p.p_uplift, p.p_overturn_given_uplift, p.p_overturn, p.p_column, p.p_impact, a[0], a[1], a[2], a[3]];
            for q in 0..9 {
                // P(O|U) is conditional on uplift: the uplifted cases only.
                if q == 1 && o[0] < 0.5 {
                    continue;
                }
                pred[q].push(v[q].clamp(0.0, 1.0));
                seen[q].push(o[q]);
            }
        }
        for q in 0..9 {
            if pred[q].is_empty() {
                continue;
            }
            let bins = rockfrag_learn::reliability(&pred[q], &seen[q], 10)?;
            let worst_gap = bins.iter().filter(|b| b.n >= MIN_BIN_CASES).map(|b| b.gap().abs()).reduce(f64::max);
            let n = pred[q].len();
            out.push(CloudRow {
                set: name.clone(),
                quantity: CLOUD_QUANTITIES[q].to_string(),
                n,
                undefined,
                brier: rockfrag_learn::brier(&pred[q], &seen[q])?,
                mean_gap: (seen[q].iter().sum::<f64>() - pred[q].iter().sum::<f64>()) / n as f64,
                worst_gap,
                bins,
            });
        }
    }
    Ok(out)
}

/// The model sets a finished study directory holds, in the order the study validates
/// them: its paper form (`models_paper_form.ron`), its stepwise set (`models.ron`),
/// the paper weighting and its prior correction where written, and the paper's two.
pub fn study_sets(dir: &Path) -> Result<Vec<(String, ModelSet)>> {
    let mut sets = Vec::new();
    let files = [
        ("models_paper_form.ron", crate::analysis::paper_form_label(None)),
        ("models.ron", "study, stepwise".to_string()),
        ("models_held_out.ron", crate::analysis::HELD_OUT_LABEL.to_string()),
        ("models_paper_weighting.ron", "study, paper form, paper weighting".to_string()),
        (
            "models_paper_weighting_prior_corrected.ron",
            "study, paper form, paper weighting prior-corrected".to_string(),
        ),
    ];
    for (file, label) in files {
        let p = dir.join(file);
        if p.exists() {
            let t = std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
            sets.push((label, ModelSet::from_ron(&t, &p.display().to_string())?));
        }
    }
    if sets.is_empty() {
        bail!(
            "{} holds no study models (models_paper_form.ron, models.ron): give a finished study's directory, or --models",
            dir.display()
        );
    }
    sets.push(("paper (as printed)".into(), ModelSet::paper()));
    sets.push(("paper_corrected".into(), ModelSet::paper_corrected()));
    Ok(sets)
}

/// `rockfrag validate`: the validation `v` of model sets (`sets`, or the study's own,
/// [`study_sets`]) for the finished study in `study_dir` (its `study_config.ron` and
/// its motion set), into `out`: the held-out cloud in `out/validation/`,
/// `validation.csv`, `validation_reliability.csv` and `validation.json`, then the
/// report by `report` (`rockfrag_report::write_validation_report`). The directory is
/// claimed by the output-directory rule ([`rockfrag_outdir`]): another run's results are
/// refused unless `overwrite`, and then removed first.
pub fn validate_study(
    study_dir: &Path,
    sets: Option<Vec<(String, ModelSet)>>,
    v: Validation,
    out: &Path,
    overwrite: bool,
    report: &dyn Fn(&ValidationResults, &Path) -> Result<()>,
    progress: &dyn crate::Progress,
) -> Result<ValidationResults> {
    let cfg_path = study_dir.join(crate::config::CONFIG_FILE);
    if !cfg_path.exists() {
        bail!(
            "{} has no {}: give the directory of a study (`rockfrag study --out DIR`)",
            study_dir.display(),
            crate::config::CONFIG_FILE
        );
    }
    let mut cfg = StudyConfig::load(Some(&cfg_path))?;
    v.check()?;
    cfg.validation = Some(v);
    let sets = match sets {
        Some(s) if !s.is_empty() => s,
        _ => study_sets(study_dir)?,
    };
    let key = serde_json::json!({
        "study": study_dir.to_string_lossy(),
        "config_hash": crate::config_hash(&cfg)?,
        "models": sets.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>(),
    });
    rockfrag_outdir::claim(out, "validate", &key, overwrite)?;
    let inp = crate::run::prepare_in(&cfg, Some(study_dir))?;
    let refs: Vec<(String, &ModelSet)> = sets.iter().map(|(n, m)| (n.clone(), m)).collect();
    let r = validate(&cfg, &inp, &refs, &out.join("validation"), progress)?;
    crate::io::write_atomic(&out.join("validation.csv"), validation_csv(&r))?;
    crate::io::write_atomic(&out.join("validation_reliability.csv"), reliability_csv(&r))?;
    crate::io::write_atomic(&out.join("validation.json"), serde_json::to_string_pretty(&r)?)?;
    report(&r, out)?;
    rockfrag_outdir::complete(out)?;
    Ok(r)
}
