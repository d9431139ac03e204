//! `rockfrag-report`: the last stages of a study, from its cases table to the report:
//! (5) learning and bootstrap (through `rockfrag-study`), (6) fragility curves, bands,
//! design, outcome fragility, IM choice and stripes, (7) `report.md` with its SVG
//! figures, `summary.json` and `timings.json`. [`finish`] runs them on a study
//! directory whose `cases.csv` is complete; every file is written through a temporary
//! name and a rename.

pub mod im_choice;
pub mod mle;
pub mod plot;
pub mod sections;
pub mod stripes;

use rockfrag_dynamics::{ImpactRule, ResponseClass};
use rockfrag_fragility::{Capacities, ModelSet};
use rockfrag_study::fit::{self, Learned, Rule, Table, learn};
use rockfrag_study::{Result, StudyConfig, motion_set, run};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Data points of Figs. 10 and 12.
#[derive(Debug)]
pub struct Observed {
    /// (PGV, 1 if uplifted else 0).
    pub uplift: Vec<(f64, f64)>,
    /// (PGV, 1 if overturned else 0) among uplifted cases.
    pub overturn: Vec<(f64, f64)>,
}

fn observed(t: &Table) -> Result<Observed> {
    let pgv = t.f("pgv_m_s")?;
    let class = t.class("class")?;
    let mut o = Observed { uplift: vec![], overturn: vec![] };
    for (v, c) in pgv.iter().zip(class) {
        let Some(c) = c else { continue };
        o.uplift.push((*v, if *c == ResponseClass::FullContact { 0.0 } else { 1.0 }));
        if *c != ResponseClass::FullContact {
            o.overturn.push((*v, if *c == ResponseClass::Overturned { 1.0 } else { 0.0 }));
        }
    }
    Ok(o)
}

fn quantiles(v: &[f64]) -> [f64; 3] {
    rockfrag_sampling::quantiles_5_50_95(&v.iter().cloned().filter(|x| x.is_finite()).collect::<Vec<_>>())
}

fn class_split(t: &Table, col: &str) -> Result<(usize, usize, usize)> {
    let c = t.class(col)?;
    let count = |k: ResponseClass| c.iter().filter(|x| **x == Some(k)).count();
    Ok((count(ResponseClass::FullContact), count(ResponseClass::Rocking), count(ResponseClass::Overturned)))
}

fn fmt_range(r: Option<(f64, f64)>) -> String {
    match r {
        Some((a, b)) => {
            format!("{a:.4} to {b:.4} rad (pi/{:.1} to pi/{:.1})", std::f64::consts::PI / a, std::f64::consts::PI / b)
        }
        None => "none in pi/30 to pi/8".into(),
    }
}

struct FinishPaths {
    out: PathBuf,
}

/// Stages 5-7 from `out/cases.csv`: learning, curves, figures and the report.
pub fn finish(
    cfg: &StudyConfig,
    inp: &run::Inputs,
    out: &std::path::Path,
    failures: usize,
    mut times: Vec<(&'static str, f64)>,
    t_all: Instant,
) -> Result<()> {
    let cfg = cfg.clone();
    let a = FinishPaths { out: out.to_path_buf() };
    let t = Instant::now();
    let table = Table::read(&a.out.join("cases.csv"))?;
    let learned = learn(&cfg, &table, Rule::Main)?;
    let mut others = Vec::new();
    for r in cfg.other_rules() {
        others.push((r, learn(&cfg, &table, Rule::Other(r))?));
    }
    run::write_atomic(&a.out.join("models.ron"), &learned.stepwise.to_ron())?;
    run::write_atomic(&a.out.join("models_paper_form.ron"), &learned.paper_form.to_ron())?;
    for (r, al) in &others {
        run::write_atomic(&a.out.join(format!("models_paper_form_{}.ron", r.as_str())), &al.paper_form.to_ron())?;
    }
    times.push(("learning (stepwise, CV, weight sensitivity)", t.elapsed().as_secs_f64()));
    let t = Instant::now();
    let boot = fit::bootstrap(&cfg, &table, Rule::Main, &learned)?;
    times.push(("bootstrap (every model refitted on each resample)", t.elapsed().as_secs_f64()));
    let t = Instant::now();
    let caps = Capacities::default();
    let pgvs = sections::levels(&cfg)?;
    let curves = sections::Curves::new(pgvs.clone(), cfg.method(), &caps, &boot.paper_form);
    // The paper's Monte Carlo once, against the closed form (the Fig. 21 bridge, paper form).
    let mc_check = sections::mc_against_closed(
        &learned.paper_form,
        &caps,
        &rockfrag_fragility::SampleCase::default(),
        &pgvs,
        cfg.mc_samples,
        cfg.mc_seed,
    )?;
    let obs = observed(&table)?;
    let figs = sections::figures(&a.out, &learned, &others, &curves, &obs, &boot.stepwise)?;
    let mut designs = Vec::new();
    let paper = ModelSet::paper();
    let corrected = ModelSet::paper_corrected();
    let main_label = paper_form_label(None);
    for (label, set) in [
        (main_label.as_str(), &learned.paper_form),
        ("study, stepwise", &learned.stepwise),
        ("paper (as printed)", &paper),
        ("paper_corrected", &corrected),
    ] {
        designs.push((label.to_string(), sections::design(set, &caps, &pgvs)?.1));
    }
    for (r, al) in &others {
        designs.push((paper_form_label(Some(*r)), sections::design(&al.paper_form, &caps, &pgvs)?.1));
    }
    let mut uncertainty =
        sections::uncertainty(&a.out, &learned, &boot, &curves, &caps, &pgvs, cfg.bootstrap_reselect)?;
    uncertainty.push_str(&mle::section(&a.out, &table, &learned, &caps, &curves, cfg.bootstrap_seed ^ 0x0C0A)?);
    uncertainty.push_str(&im_choice::section(&table, inp)?);
    if let Some(st) = &cfg.stripes {
        uncertainty.push_str(&stripes::section(st, &table)?);
    }
    times.push(("fragility curves, bands, figures and design", t.elapsed().as_secs_f64()));
    let fig7 = fig7(&a.out, &table)?;
    let md =
        write_report(&cfg, inp, &table, &learned, &others, &figs, &fig7, &designs, failures, mc_check, &uncertainty)?;
    run::write_atomic(&a.out.join("report.md"), &md)?;
    let stats = rule_stats(&cfg, &table, &others)?;
    let rules: serde_json::Map<String, serde_json::Value> = stats
        .iter()
        .map(|st| {
            let c = st.classes;
            (
                st.rule.as_str().to_string(),
                serde_json::json!({
                    "classes": {"full_contact": c.0, "rocking": c.1, "overturned": c.2},
                    "impacts": st.impacts,
                    "truncated_sequences": st.truncated,
                }),
            )
        })
        .collect();
    let mut summary = summary_json(&learned, &designs);
    summary["impact_rules"] = serde_json::Value::Object(rules);
    summary["impact_rule"] = serde_json::json!(cfg.impact_rule.as_str());
    run::write_atomic(&a.out.join("summary.json"), &serde_json::to_string_pretty(&summary)?)?;
    // Timings vary from run to run: kept out of the report and summary so that those are
    // byte-identical for one configuration on any number of threads.
    let timings = serde_json::json!({
        "stage_seconds": times.iter().map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
        "wall_seconds": t_all.elapsed().as_secs_f64(),
        "threads": rayon::current_num_threads(),
    });
    run::write_atomic(&a.out.join("timings.json"), &serde_json::to_string_pretty(&timings)?)?;
    Ok(())
}

fn summary_json(l: &Learned, designs: &[(String, Option<(f64, f64)>)]) -> serde_json::Value {
    let coef = |reps: &[fit::ModelReport]| -> serde_json::Value {
        reps.iter()
            .map(|m| {
                (m.key.clone(), serde_json::json!({
                    "predictors": m.predictors, "coefficients": m.coefficients,
                    "cv_r2": m.cv_r2, "cv_accuracy_recall": m.cv_accuracy_recall, "residual_variance": m.residual_variance,
                }))
            })
            .collect::<serde_json::Map<_, _>>()
            .into()
    };
    serde_json::json!({
        "classes": {"full_contact": l.classes.0, "rocking": l.classes.1, "overturned": l.classes.2},
        "failed": l.failed,
        "paper_form": coef(&l.paper_form_reports),
        "stepwise": coef(&l.stepwise_reports),
        "balance": l.weights.as_ref().map(|w| serde_json::json!({"factor": w.1.factor, "accuracy": w.1.accuracy, "recall": w.1.recall})),
        "not_fitted": l.not_fitted.iter().map(|(k, why)| serde_json::json!({"model": k, "reason": why})).collect::<Vec<_>>(),
        "admissible_alpha": designs.iter().map(|(k, r)| (k.to_string(), serde_json::json!(r.map(|x| [x.0, x.1])))).collect::<serde_json::Map<_, _>>(),
    })
}

#[allow(clippy::too_many_arguments)]
fn write_report(
    cfg: &StudyConfig,
    inp: &run::Inputs,
    t: &Table,
    l: &Learned,
    others: &[(ImpactRule, Learned)],
    figs: &str,
    fig7: &str,
    designs: &[(String, Option<(f64, f64)>)],
    failures: usize,
    mc_check: (f64, f64, String),
    uncertainty: &str,
) -> Result<String> {
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(w, "# rockfrag study report\n");
    let _ = writeln!(
        w,
        "The probabilistic fragility study of *Seismic fragilities of single-column highway bridges with rocking column-footing*, rerun end to end by rockfrag {} on real records. Every number below comes from the files beside this report (`cases.csv`, `models.ron`, `models_paper_form.ron`, `summary.json`).\n",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(w, "## Set-up\n");
    let _ = writeln!(
        w,
        "- Bridges: {} Latin-hypercube samples (seed {}), Iman-Conover restructuring: largest |rank correlation| between sampled columns {:.3} before, {:.3} after.",
        cfg.n_bridges, cfg.population_seed, inp.rank_correlation.0, inp.rank_correlation.1
    );
    let (lo, hi) = inp.record_use.iter().fold((usize::MAX, 0), |(a, b), r| (a.min(r.1), b.max(r.1)));
    let used = inp.record_use.iter().filter(|r| r.1 > 0).count();
    let _ = writeln!(
        w,
        "- Motions: {} cases from {used} records of {}, each record used {lo} to {hi} times; {}.",
        inp.cases.len(),
        cfg.motion_source().label(),
        if inp.explicit_motions {
            "scale factors from the selection (the scale groups do not apply)".to_string()
        } else {
            format!("scale groups {:?}", cfg.scale_groups.iter().map(|g| (g.count, g.low, g.high)).collect::<Vec<_>>())
        }
    );
    let _ = writeln!(
        w,
        "- Rocking analyses: impact rule `{}` (repeated under {}), footing `{:?}`, RK4 step w h = {}, tail {} s. As-built: `{:?}` hysteresis, tail {} s.",
        cfg.impact_rule.as_str(),
        if others.is_empty() {
            "no other rule".to_string()
        } else {
            others.iter().map(|(r, _)| format!("`{}`", r.as_str())).collect::<Vec<_>>().join(" and ")
        },
        cfg.footing,
        cfg.rocking_omega_h,
        cfg.rocking_tail_s,
        cfg.hysteresis,
        cfg.fixed_base_tail_s
    );
    let _ = writeln!(
        w,
        "- Learning: stepwise p-value {} in / {} out, {}-fold CV (seed {}). Fragility: {}, {} PGV levels from {} to {} m/s. The paper's Monte Carlo (N = {} per level, seed {}, common random numbers) on the Fig. 21 curves differs from the closed form by at most {:.2e} ({}), {:.1} binomial standard errors.",
        cfg.p_enter,
        cfg.p_remove,
        cfg.folds,
        cfg.cv_seed,
        cfg.method_label(),
        cfg.pgv_levels,
        cfg.pgv_from_m_s,
        cfg.pgv_to_m_s,
        cfg.mc_samples,
        cfg.mc_seed,
        mc_check.0,
        mc_check.2,
        mc_check.1
    );
    let _ = writeln!(w, "- Failed analyses: {failures}. Wall time per stage: `timings.json`.\n");
    motion_section(w, cfg, inp, t, fig7)?;
    // Population and motions against Figs. 6 and 7.
    let _ = writeln!(w, "## Population (Fig. 6) and motions (Fig. 7)\n");
    let _ = writeln!(w, "| quantity | 5 % | 50 % | 95 % | paper |\n| --- | --- | --- | --- | --- |");
    let bq = |f: fn(&rockfrag_sampling::Bridge) -> f64| quantiles(&inp.bridges.iter().map(f).collect::<Vec<_>>());
    for (name, q, paper) in [
        ("T_n (s)", bq(|b| b.props.tn_s), "mostly 0.3-1.2"),
        ("alpha (rad)", bq(|b| b.props.alpha_rad), "pi/30-pi/8 = 0.105-0.393"),
        ("f_r (rad/s)", bq(|b| b.props.fr_rad_s), "mostly 1.0-1.3"),
        ("PGA (g)", quantiles(t.f("pga_g")?), "Fig. 7(a)"),
        ("PGV (m/s)", quantiles(t.f("pgv_m_s")?), "Fig. 7(b)"),
        ("omega_v (rad/s)", quantiles(t.f("omega_v_rad_s")?), "Fig. 7(c)"),
        ("Sa(1.0 s) (g)", quantiles(t.f("sa_1p0_g")?), "Fig. 7(d)"),
    ] {
        let _ = writeln!(w, "| {name} | {:.3} | {:.3} | {:.3} | {paper} |", q[0], q[1], q[2]);
    }
    // Classes.
    let main = class_split(t, "class")?;
    let _ = writeln!(w, "\n## Response classes (Fig. 8)\n");
    let _ = writeln!(w, "| | full contact | rocking | overturned |\n| --- | --- | --- | --- |");
    let _ = writeln!(w, "| paper | 178 | 386 | 76 |");
    let _ = writeln!(
        w,
        "| this study, impact rule `{}` | {} | {} | {} |",
        cfg.impact_rule.as_str(),
        main.0,
        main.1,
        main.2
    );
    for (r, _) in others {
        let o = class_split(t, &format!("class_{}", r.as_str()))?;
        let _ = writeln!(w, "| this study, impact rule `{}` | {} | {} | {} |", r.as_str(), o.0, o.1, o.2);
    }
    if let motion_set::MotionSource::PaperLike { .. } = cfg.motion_source() {
        let scales: Vec<f64> = t.f("scale_factor")?.to_vec();
        let mut ta_fr_s = Vec::new();
        let (alpha, fr) = (t.f("alpha_rad")?, t.f("fr_rad_s")?);
        for i in 0..scales.len() {
            ta_fr_s.push((alpha[i].tan(), fr[i], scales[i]));
        }
        let (fc, ov) = motion_set::paper_expected_counts(
            &ta_fr_s,
            motion_set::PAPER_PGV_MEDIAN_M_S,
            motion_set::PAPER_PGV_DISPERSION,
        );
        let _ = writeln!(
            w,
            "| Eqs. (10)-(11) on these cases and the paper-implied PGV lognormal | {fc:.0} | {:.0} | {ov:.0} |",
            scales.len() as f64 - fc - ov
        );
        let _ = writeln!(
            w,
            "\nThe paper-like motion set is built so that the paper's own Eqs. (10)-(11) predict the paper's class counts on these cases (last row); the first rows are what the dynamics gives for the same motions and bridges. Where they differ, the physics of rockfrag's 2-DOF model and impact rule disagrees with the paper's fitted class models, not the motion set with the paper's.\n"
        );
    }
    // Fitted equations.
    let _ = writeln!(w, "\n## Fitted equations against Eqs. (10)-(15)\n");
    let _ = writeln!(
        w,
        "Each of the paper's equation forms refitted to this study's cases (same predictors), coefficient by coefficient, with the paper's performance figures beside ours.\n"
    );
    for m in &l.paper_form_reports {
        let eq = sections::PaperValues::EQS.iter().find(|e| e.0 == m.key).expect("six equations");
        let _ = writeln!(w, "### {} `{}`\n", eq.1, m.key);
        let _ = writeln!(w, "{}", sections::coefficient_table(m));
        let _ = writeln!(w, "This study: {}. Paper: {}, {}.\n", sections::performance(m), eq.2, eq.3);
    }
    let _ = writeln!(w, "## Stepwise selection over the dimensionless candidate pool\n");
    let _ = writeln!(
        w,
        "Forward-backward selection (p < {} to enter, > {} to leave) over the {} predictors the fragility sample case defines (PGV, omega_p, omega_v, CAV_2 and w_n, zeta_n, f_r, alpha, H_e in the dimensionless groups of Eqs. (10)-(15)); these are the models in `models.ron`. For P(O|U) the minority weight is the balance point below.\n",
        cfg.p_enter,
        cfg.p_remove,
        fit::FRAGILITY_POOL.len()
    );
    for m in &l.stepwise_reports {
        let _ = writeln!(
            w,
            "### `{}`: {}\n",
            m.key,
            if m.predictors.is_empty() { "intercept only".to_string() } else { m.predictors.join(", ") }
        );
        let _ = writeln!(w, "{}", sections::coefficient_table(m));
        let _ = writeln!(w, "{}.\n", sections::performance(m));
    }
    let _ = writeln!(w, "Exploratory selection over every IM group (PGA, Sa, PSV, CAV, Arias, I_V, ... as well):\n");
    for (k, sel, score) in &l.full_pool {
        let _ =
            writeln!(w, "- `{k}`: {} ({})", sel.join(", "), score.map(|x| format!("fit {x:.3}")).unwrap_or_default());
    }
    if !l.not_fitted.is_empty() {
        let _ = writeln!(w, "\n**Models not fitted** (the model sets use the paper's equation for these):\n");
        for (k, why) in &l.not_fitted {
            let _ = writeln!(w, "- `{k}`: {why}");
        }
    }
    let _ = writeln!(w, "\n## Weight sensitivity of P(O|U) (Fig. 11)\n");
    if let Some((pts, best)) = &l.weights {
        let _ = writeln!(w, "| factor (x n0/n1) | weight | CV accuracy | CV recall |\n| --- | --- | --- | --- |");
        for p in pts {
            let _ = writeln!(w, "| {:.2} | {:.2} | {:.3} | {:.3} |", p.factor, p.weight, p.accuracy, p.recall);
        }
        let _ = writeln!(
            w,
            "\nBalance point: factor {:.2} (accuracy {:.3}, recall {:.3}); the paper's is about 0.81 at 0.9 n1/n2.\n",
            best.factor, best.accuracy, best.recall
        );
    } else {
        let _ = writeln!(w, "Not available: P(O|U) could not be fitted.\n");
    }
    let _ = writeln!(
        w,
        "## Figures\n\nFragility figures use the paper-form refit unless a caption says otherwise; {}.\n",
        cfg.method_label()
    );
    w.push_str(figs);
    let _ = writeln!(w, "\n## Admissible slenderness (section 5)\n");
    let _ = writeln!(
        w,
        "alpha is admissible when, over PGV {}-{} m/s, rocking overturning P_O stays at or below the as-built DS4 probability and rocking column damage P_C at or below as-built DS1 (Fig. 21 bridge: f_r 1.1 rad/s, w_n 10 rad/s, zeta 4.5 %, w_p 20 rad/s, w_v = 5 f_r, CAV_2 3 m/s; closed form). The paper reports pi/15 to pi/10.\n",
        cfg.pgv_from_m_s, cfg.pgv_to_m_s
    );
    let _ = writeln!(w, "| model set | admissible alpha |\n| --- | --- |");
    for (k, r) in designs {
        let _ = writeln!(w, "| {k} | {} |", fmt_range(*r));
    }
    w.push_str(uncertainty);
    impact_rule_section(w, cfg, t, l, others, designs)?;
    let _ = writeln!(w, "## How the building blocks are validated\n");
    let _ = writeln!(
        w,
        "The test suite (`cargo test --workspace`) pins every block against something rockfrag did not produce:\n"
    );
    let _ = writeln!(
        w,
        "- IMs of genuine PEER records against eqsig 1.2.17, pyrotd 0.6.1 and numpy (PGA, PGV, Sa to 0.5 %, the rest to 1 %); closed forms for sines and triangular pulses."
    );
    let _ = writeln!(
        w,
        "- Rocking: Housner's linearised free rocking, the exact quarter period for alpha = pi/9, restitution cos(2 alpha), uplift of a slow ramp at g b w^2 / (H_e w^2 + g), energy conservation to 1e-8, six pulse cases and three real-record cases against an independent scipy DOP853 solver under the `rigid` rule (class equal, peaks within 2 % and 3 %). The `contact` impact against a brute-force solution of the complementarity problem over the four contact modes (10^4 random states, footings and both column models), Housner's (I_O - 2 m b^2) / I_O in the rigid-column limit to 1e-9, the flat landing's loss of the deck's vertical energy to 1e-12, energy never raised (property test), and classes, impacts and peaks unchanged (within 1 %) when three real records are resampled at dt/2 and dt/4."
    );
    let _ = writeln!(
        w,
        "- As-built column: the exact SDOF solution in the elastic limit, hand-traced hysteresis cycles, and OpenSees 3.7.1.2 Steel01 within 1 % on four record cases."
    );
    let _ = writeln!(
        w,
        "- Sections: a cracked-section hand calculation (first yield, 0.5 %) and Priestley's phi_y = 2.25 eps_y / D; the section 2.1 mass ratios (6 % and 4 %)."
    );
    let _ = writeln!(
        w,
        "- Statistics: NIST's certified Longley values (1e-8) and statsmodels 0.15.0 (OLS, weighted logit, stepwise order; 1e-6 on coefficients, 1e-4 on p-values)."
    );
    let _ =
        writeln!(w, "- Fragility: Monte Carlo within four standard errors of the closed form; Eqs. (5)-(7) by hand.\n");
    let _ = writeln!(w, "## Where and why this study differs from the paper\n");
    match cfg.motion_source() {
        motion_set::MotionSource::PaperLike { .. } => {
            let _ = writeln!(
                w,
                "- **Records.** The paper scaled 456 PEER records of M 6.5-8.0; the paper-like set stands in simulated motions of the published stochastic models (near fault up to M 7.9 and far field up to M 7.6 on firm ground: the models' limits) plus the FEMA P695 records, selected to the PGV distribution the paper's own class models imply. Its amplitudes follow the paper; its spectral shapes, durations and pulse content are those of the stochastic models, whose far-field medians fall below the NGA-West2 models towards M 7.6 (the validation tests), so frequency-dependent results can still differ from the paper's records."
            );
        }
        _ => {
            let _ = writeln!(
                w,
                "- **Records.** The paper scaled 456 PEER records of M 6.5-8.0; this study uses {}, so the motion set's amplitudes, IM correlations and class split differ from the paper's; `cargo xtask reproduce` (the paper-like set) is the study built to the paper's amplitudes.",
                cfg.motion_source().label()
            );
        }
    }
    let _ = writeln!(
        w,
        "- **Impact rule.** The paper conserves angular momentum but does not say what closes the 2-DOF jump; rockfrag's main results use `{}` (unilateral contact at both footing corners, derived in the dynamics crate's documentation) and the impact-rule section above shows the other rules.",
        cfg.impact_rule.as_str()
    );
    let _ = writeln!(
        w,
        "- **As-built column.** The paper used fiber-section finite elements; rockfrag uses a single-degree-of-freedom column with a `{:?}` hysteresis calibrated by a fiber moment-curvature analysis of each sampled section (Mander concrete, Priestley's plastic hinge), so the as-built drift model differs.",
        cfg.hysteresis
    );
    let _ = writeln!(
        w,
        "- **Eq. (15) sign.** As printed, Eq. (15) gives a median as-built drift of about 10 % at PGV = 0.25 m/s for the Fig. 21 bridge, where an elastic estimate gives about 0.4 %; flipping the sign of its omega_p term gives 0.4 %. Both readings are shown (`paper` and `paper_corrected`); the admissible range depends on which one is used, and the refit on this study's data gives the sign of the omega_p coefficient directly (table above)."
    );
    let _ = writeln!(
        w,
        "- **Population.** Fig. 5's discrete column shapes and widths are not legible in the text; rockfrag's default shares and sizes (documented in the population configuration) produce the Fig. 6 ranges shown above."
    );
    let _ = writeln!(
        w,
        "- **Closed form.** The paper convolves demand and capacity by Monte Carlo; with lognormal demand and capacity the convolution is Phi((mu_D - ln C_m) / sqrt(s_D^2 + beta_C^2)) exactly, which rockfrag uses (the Monte Carlo agrees within its sampling error, set-up above)."
    );
    Ok(s)
}

/// Fig. 7: histograms of PGA, PGV, omega_v and Sa(1.0 s) of the scaled motions of the
/// cases; returns the markdown that embeds it.
fn fig7(dir: &std::path::Path, t: &Table) -> Result<String> {
    use crate::plot::{Histogram, render_histograms};
    let panels = vec![
        Histogram {
            title: "PGA".into(),
            x_label: "PGA (g)".into(),
            values: t.f("pga_g")?.to_vec(),
            x_log: true,
            bins: 30,
        },
        Histogram {
            title: "PGV".into(),
            x_label: "PGV (m/s)".into(),
            values: t.f("pgv_m_s")?.to_vec(),
            x_log: true,
            bins: 30,
        },
        Histogram {
            title: "omega_v".into(),
            x_label: "omega_v (rad/s)".into(),
            values: t.f("omega_v_rad_s")?.to_vec(),
            x_log: true,
            bins: 25,
        },
        Histogram {
            title: "Sa(1.0 s)".into(),
            x_label: "Sa(1.0 s) (g)".into(),
            values: t.f("sa_1p0_g")?.to_vec(),
            x_log: true,
            bins: 30,
        },
    ];
    let n = panels[0].values.len();
    run::write_atomic(
        &dir.join("fig07_motions.svg"),
        &render_histograms(&format!("IM distributions of the {n} motions of the cases (Fig. 7)"), &panels),
    )?;
    Ok(format!("![Fig. 7: IM distributions of the {n} scaled motions](fig07_motions.svg)\n"))
}

/// The report's section on the motion set.
fn motion_section(w: &mut String, cfg: &StudyConfig, inp: &run::Inputs, t: &Table, fig7: &str) -> Result<()> {
    let _ = writeln!(w, "## The motion set (section 3.2, Fig. 7)\n");
    let _ = writeln!(
        w,
        "Source: {}. Each record's scenario, sampled model parameters and unscaled IMs are in `motions.csv`.\n",
        cfg.motion_source().label()
    );
    for n in &inp.motion_notes {
        let _ = writeln!(w, "- {n}");
    }
    let pgv = t.f("pgv_m_s")?;
    let q = quantiles(pgv);
    let _ =
        writeln!(w, "- scaled PGV of the {} cases 5/50/95 %: {:.3} / {:.3} / {:.3} m/s", pgv.len(), q[0], q[1], q[2]);
    if let motion_set::MotionSource::PaperLike { .. } = cfg.motion_source() {
        // The paper-implied scaled distribution: the lognormal times the cases' factors.
        let scales = t.f("scale_factor")?;
        let std_normal = statrs::distribution::Normal::standard();
        let nd = |x: f64| statrs::distribution::ContinuousCDF::cdf(&std_normal, x);
        let cdf = |x: f64| {
            scales
                .iter()
                .map(|s| nd(((x / s).ln() - motion_set::PAPER_PGV_MEDIAN_M_S.ln()) / motion_set::PAPER_PGV_DISPERSION))
                .sum::<f64>()
                / scales.len() as f64
        };
        let inv = |p: f64| {
            let (mut lo, mut hi) = (1e-4f64.ln(), 100f64.ln());
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if cdf(mid.exp()) < p { lo = mid } else { hi = mid }
            }
            (0.5 * (lo + hi)).exp()
        };
        let (alpha, fr) = (t.f("alpha_rad")?, t.f("fr_rad_s")?);
        let cases: Vec<(f64, f64, f64)> = (0..scales.len()).map(|i| (alpha[i].tan(), fr[i], scales[i])).collect();
        let k = scales.len() as f64 / 640.0;
        let implied = motion_set::paper_implied_pgv_lognormal(&cases, 178.0 * k, 76.0 * k)
            .map(|(m, b)| format!("median {m:.3} m/s, dispersion {b:.3}"))
            .unwrap_or_else(|e| format!("no solution ({e})"));
        let _ = writeln!(
            w,
            "- paper-implied scaled PGV 5/50/95 % for these scale factors: {:.3} / {:.3} / {:.3} m/s. The unscaled target, median {} m/s and dispersion {}, is the lognormal for which Eqs. (10)-(11) give the paper's 178 full-contact and 76 overturned cases of 640 on the default population and design; solved again on this study's own cases it is {implied}",
            inv(0.05),
            inv(0.5),
            inv(0.95),
            motion_set::PAPER_PGV_MEDIAN_M_S,
            motion_set::PAPER_PGV_DISPERSION
        );
    }
    let _ = writeln!(w, "\n{fig7}");
    Ok(())
}

/// Sum of an integer column (empty cells, of failed rows, count 0).
fn column_sum(t: &Table, col: &str) -> Result<f64> {
    Ok(t.f(col)?.iter().filter(|x| x.is_finite()).sum())
}

/// The label of a paper-form model set in the admissible-slenderness list: the main
/// rule's, or another rule's.
fn paper_form_label(other: Option<ImpactRule>) -> String {
    match other {
        None => "study, paper form".to_string(),
        Some(r) => format!("study, paper form, impact rule {}", r.as_str()),
    }
}

/// An admissible slenderness range (rad), if any.
type Admissible = Option<(f64, f64)>;

/// What the cases table says of one impact rule.
struct RuleStats {
    rule: ImpactRule,
    /// Full contact, rocking, overturned.
    classes: (usize, usize, usize),
    impacts: f64,
    energy_gain: f64,
    truncated: f64,
}

/// The main rule (columns without suffix) and every other rule run (`_<rule>`).
fn rule_stats(cfg: &StudyConfig, t: &Table, others: &[(ImpactRule, Learned)]) -> Result<Vec<RuleStats>> {
    std::iter::once((cfg.impact_rule, String::new()))
        .chain(others.iter().map(|(r, _)| (*r, format!("_{}", r.as_str()))))
        .map(|(rule, sfx)| {
            Ok(RuleStats {
                rule,
                classes: class_split(t, &format!("class{sfx}"))?,
                impacts: column_sum(t, &format!("impacts{sfx}"))?,
                energy_gain: column_sum(t, &format!("energy_gain_impacts{sfx}"))?,
                truncated: column_sum(t, &format!("truncated_sequences{sfx}"))?,
            })
        })
        .collect()
}

/// The report's comparison of the impact rules: class split, impacts, truncated
/// sequences, the paper-form models, the admissible slenderness, and which conclusions
/// depend on the rule.
fn impact_rule_section(
    w: &mut String,
    cfg: &StudyConfig,
    t: &Table,
    l: &Learned,
    others: &[(ImpactRule, Learned)],
    designs: &[(String, Option<(f64, f64)>)],
) -> Result<()> {
    let _ = writeln!(w, "\n## The impact rule (section 2.1)\n");
    let coarse = column_sum(t, "coarse_sampling")?;
    let _ = writeln!(
        w,
        "Main rule `{}`, footing `{:?}`. `contact` solves each impact as unilateral contact at both footing corners (impulses >= 0, no rebound where a corner pushes, the deck receiving only an axial impulse through the axially rigid column): the bridge lands on the new corner when the footing's rotary inertia about its base centre exceeds (m + m_f) b^2 - m u^2, and flat otherwise (always for the paper's massless footing). `rigid` (u'+ = 0) and `udot` (u'+ = u'-) close the jump by assumption and are kept for the sensitivity. Records sampled too coarsely for the column (dt > T_n / 10; a warning, the cases are kept): {coarse:.0} cases.\n",
        cfg.impact_rule.as_str(),
        cfg.footing
    );
    if others.is_empty() {
        let _ = writeln!(w, "The other rules were not run (`compare_impact_rules: false`).\n");
        return Ok(());
    }
    let design_of = |label: String| designs.iter().find(|d| d.0 == label).and_then(|d| d.1);
    // (stats, admissible alpha, learned models) per rule, the main rule first.
    let stats = rule_stats(cfg, t, others)?;
    let rows: Vec<(&RuleStats, Admissible, &Learned)> = stats
        .iter()
        .zip(std::iter::once((None, l)).chain(others.iter().map(|(r, al)| (Some(*r), al))))
        .map(|(st, (other, learned))| (st, design_of(paper_form_label(other)), learned))
        .collect();
    let _ = writeln!(
        w,
        "| rule | full contact | rocking | overturned | impacts | energy-gaining impacts | truncated sequences | admissible alpha (paper form) |\n| --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for (st, d, _) in &rows {
        let c = st.classes;
        let _ = writeln!(
            w,
            "| `{}` | {} | {} | {} | {:.0} | {:.0} | {:.0} | {} |",
            st.rule.as_str(),
            c.0,
            c.1,
            c.2,
            st.impacts,
            st.energy_gain,
            st.truncated,
            fmt_range(*d)
        );
    }
    let flat = column_sum(t, "landings_flat")?;
    let corner = column_sum(t, "landings_corner")?;
    let _ = writeln!(
        w,
        "\nLandings under the main rule: {flat:.0} flat, {corner:.0} on the new corner. Fig. 21 above has one pair of panels per rule.\n"
    );
    // Paper-form coefficients side by side.
    let _ = write!(w, "| model | term |");
    for (st, ..) in &rows {
        let _ = write!(w, " `{}` |", st.rule.as_str());
    }
    let _ = writeln!(w, "\n| --- | --- |{}", " --- |".repeat(rows.len()));
    let mut max_rel: f64 = 0.0;
    for m in &l.paper_form_reports {
        let mut terms = vec!["intercept".to_string()];
        terms.extend(m.predictors.iter().cloned());
        for (k, term) in terms.iter().enumerate() {
            let _ = write!(w, "| `{}` | `{term}` |", m.key);
            for (_, _, al) in &rows {
                let v = al.paper_form_reports.iter().find(|b| b.key == m.key).and_then(|b| b.coefficients.get(k));
                match v {
                    Some(v) => {
                        let _ = write!(w, " {v:.3} |");
                        if k > 0 {
                            max_rel = max_rel.max(((v - m.coefficients[k]) / m.coefficients[k].abs().max(1e-9)).abs());
                        }
                    }
                    None => {
                        let _ = write!(w, " - |");
                    }
                }
            }
            let _ = writeln!(w);
        }
    }
    // Which conclusions depend on the rule.
    let ov: Vec<usize> = rows.iter().map(|r| r.0.classes.2).collect();
    let fc: Vec<usize> = rows.iter().map(|r| r.0.classes.0).collect();
    let spread = |v: &[usize]| {
        let (lo, hi) = (*v.iter().min().unwrap_or(&0), *v.iter().max().unwrap_or(&0));
        (lo, hi, hi as f64 - lo as f64 > 0.15 * (hi as f64).max(1.0))
    };
    let (ov_lo, ov_hi, ov_dep) = spread(&ov);
    let (fc_lo, fc_hi, fc_dep) = spread(&fc);
    let designs_agree = rows.windows(2).all(|p| match (p[0].1, p[1].1) {
        (None, None) => true,
        (Some(a), Some(b)) => (a.0 - b.0).abs() < 0.02 && (a.1 - b.1).abs() < 0.02,
        _ => false,
    });
    let _ = writeln!(w, "\nWhat depends on the rule:\n");
    let _ = writeln!(
        w,
        "- Full contact: {fc_lo} to {fc_hi} cases ({}): uplift is decided before any impact, so only re-uplifts after an impact can move a case.",
        if fc_dep { "depends on the rule" } else { "does not depend on the rule" }
    );
    let _ = writeln!(
        w,
        "- Overturning: {ov_lo} to {ov_hi} cases ({}).",
        if ov_dep { "depends on the rule" } else { "within 15 % across the rules" }
    );
    let _ = writeln!(
        w,
        "- Fitted paper-form models: the largest relative change of a slope coefficient from the main rule is {:.0} % ({}).",
        100.0 * max_rel,
        if max_rel < 0.25 {
            "the models do not depend materially on the rule"
        } else {
            "the models depend on the rule"
        }
    );
    let _ = writeln!(
        w,
        "- Admissible slenderness: {}.\n",
        if designs_agree && rows.iter().all(|r| r.1.is_none()) {
            "none in pi/30 to pi/8 under every rule"
        } else if designs_agree {
            "the same under every rule (within 0.02 rad)"
        } else {
            "differs between the rules; the `contact` row is the one the mechanics determines"
        }
    );
    Ok(())
}
