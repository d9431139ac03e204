//! The SVG figures of the report (Figs. 7, 10-22), drawn from an [`Analysis`]: the
//! fitted models and their bootstrap replicates give the curves and bands, the cases
//! the data points. Each function writes its files into the study directory and
//! returns their names for the report's templates.

use crate::plot::{Chart, Histogram, Series, Style, render_histograms, render_svg};
use rockfrag_fragility::{CurvePoint, ModelSet, SampleCase};
use rockfrag_study::Result;
use rockfrag_study::analysis::{Analysis, Curves, FIG21_ALPHAS, band_of};
use std::f64::consts::PI;
use std::path::Path;

/// The files of Figs. 10-21.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Figures {
    /// Figs. 10-20 in the order of their numbers (issue 42: the report shows them so).
    pub ordered: Vec<NamedFigure>,
    /// Fig. 21, one pair of panels per model set.
    pub fig21: Vec<Fig21Files>,
}

/// A figure with its title.
#[derive(Debug, Clone, serde::Serialize)]
pub struct NamedFigure {
    /// Title (the figure's caption).
    pub title: String,
    /// File name.
    pub file: String,
}

/// One model set's pair of Fig. 21 panels.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Fig21Files {
    /// Model set.
    pub label: String,
    /// Overturning against as-built DS4.
    pub overturn: String,
    /// Column damage against as-built DS1.
    pub column: String,
}

/// The decision's two figures.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DecisionFigures {
    /// The criteria's margins against alpha (Fig. 23).
    pub margins: String,
    /// Rates and repair costs against alpha (Fig. 24).
    pub rates: String,
}

/// The legend's name of the bootstrap bands.
pub const BOOTSTRAP_BAND: &str = "shaded: 90 % bootstrap band (5-95 % of the replicates)";

/// The shaded 90 % bootstrap band of column `f`.
pub fn shade(reps: &[Vec<CurvePoint>], f: fn(&CurvePoint) -> f64, color: usize) -> Series {
    crate::plot::named_band(BOOTSTRAP_BAND, &band_of(reps, f), Some(color))
}

fn paired(mut s: Series, color: usize) -> Series {
    s.color = Some(color);
    s
}

fn line(name: &str, pts: &[CurvePoint], f: fn(&CurvePoint) -> f64, style: Style) -> Series {
    Series { name: name.into(), points: pts.iter().map(|p| (p.pgv_m_s, f(p))).collect(), style, color: None }
}

fn prob_chart(title: &str, series: Vec<Series>) -> Chart {
    Chart::fragility(title, series)
}

fn save(dir: &Path, name: &str, chart: &Chart) -> Result<String> {
    rockfrag_study::io::write_atomic(&dir.join(name), render_svg(chart))?;
    Ok(name.to_string())
}

/// What the figures of Figs. 10-21 are drawn from: the output directory, the analysis,
/// the curves with their bootstrap replicates, the paper's printed models and the
/// Fig. 21 sample bridge.
struct Canvas<'a> {
    dir: &'a Path,
    a: &'a Analysis,
    curves: &'a Curves<'a>,
    paper: ModelSet,
    base: SampleCase,
}

/// Figures 10-21 into `dir`; returns their file names.
pub fn figures(dir: &Path, a: &Analysis, curves: &Curves) -> Result<Figures> {
    let cv = Canvas { dir, a, curves, paper: ModelSet::paper(), base: SampleCase::default() };
    let (f10, f12) = fig10_12(&cv)?;
    let named = |title: &str, file: String| NamedFigure { title: title.into(), file };
    let mut ordered = vec![named("Fig. 10", f10), named("Fig. 11", fig11(&cv)?), named("Fig. 12", f12)];
    ordered.extend(predicted_vs_actual(&cv)?);
    ordered.extend([named("Fig. 14", fig14(&cv)?), named("Fig. 16", fig16(&cv)?), named("Fig. 19", fig19(&cv)?)]);
    // By the number in the file name (figNN_...).
    ordered.sort_by_key(|f| f.file.get(3..5).and_then(|n| n.parse::<u32>().ok()).unwrap_or(u32::MAX));
    Ok(Figures { ordered, fig21: fig21(&cv)? })
}

/// Figs. 10 and 12: the class probabilities P(U) and P(O|U) at three alphas, refitted
/// (with bands) and as printed, with the cases' outcomes.
fn fig10_12(cv: &Canvas) -> Result<(String, String)> {
    let (fitted, paper, base, curves) = (&cv.a.learned.paper_form, &cv.paper, cv.base, cv.curves);
    let (uplift, overturn) = rockfrag_study::analysis::observed(&cv.a.table)?;
    let mut s10 = Vec::new();
    let mut s12 = Vec::new();
    for (k, (a, name)) in [(PI / 30.0, "pi/30"), (PI / 15.0, "pi/15"), (PI / 8.0, "pi/8")].into_iter().enumerate() {
        let case = SampleCase { alpha_rad: a, ..base };
        let c = curves.at(fitted, &case)?;
        let rc = curves.replicates(&case)?;
        s10.push(shade(&rc, |p| p.p_uplift, k));
        s12.push(shade(&rc, |p| p.p_overturn_given_uplift, k));
        s10.push(paired(line(&format!("P(U), alpha = {name}"), &c, |p| p.p_uplift, Style::Line), k));
        s12.push(paired(line(&format!("P(O|U), alpha = {name}"), &c, |p| p.p_overturn_given_uplift, Style::Line), k));
        let c = curves.at(paper, &SampleCase { alpha_rad: a, ..base })?;
        s10.push(paired(line(&format!("Eq. (10), alpha = {name}"), &c, |p| p.p_uplift, Style::Dashed), k));
        s12.push(paired(
            line(&format!("Eq. (11), alpha = {name}"), &c, |p| p.p_overturn_given_uplift, Style::Dashed),
            k,
        ));
    }
    // The cases as observed shares per PGV bin (issue 42: 0/1 markers on the frame's
    // edges were hard to see), and the axis cut to the cases' PGV range.
    s10.push(Series {
        name: "cases: share uplifted per PGV bin".into(),
        points: binned_shares(&uplift),
        style: Style::Points,
        color: Some(7),
    });
    s12.push(Series {
        name: "uplifted cases: share overturned per PGV bin".into(),
        points: binned_shares(&overturn),
        style: Style::Points,
        color: Some(7),
    });
    let range = data_range(&uplift);
    let chart = |title: &str, series| Chart { x_range: range, ..prob_chart(title, series) };
    let f10 = save(cv.dir, "fig10_p_uplift.svg", &chart("Fig. 10: P(U), refitted (solid) and Eq. (10) (dashed)", s10))?;
    let f12 =
        save(cv.dir, "fig12_p_overturn.svg", &chart("Fig. 12: P(O|U), refitted (solid) and Eq. (11) (dashed)", s12))?;
    Ok((f10, f12))
}

/// The smallest and largest x of `(x, outcome)` points (None without points).
fn data_range(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let xs = points.iter().map(|p| p.0).filter(|x| x.is_finite() && *x > 0.0);
    let (lo, hi) = xs.fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
    (lo < hi).then_some((lo, hi))
}

/// `(x, outcome 0/1)` points as the observed share per bin: 10 bins evenly spaced in
/// ln x over the points' range, each with at least 5 points, at the geometric mean of
/// its x.
pub fn binned_shares(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let Some((lo, hi)) = data_range(points) else { return Vec::new() };
    let bins = 10;
    let (a, w) = (lo.ln(), (hi.ln() - lo.ln()) / bins as f64);
    let mut acc = vec![(0.0, 0.0, 0usize); bins];
    for &(x, y) in points.iter().filter(|p| p.0.is_finite() && p.0 > 0.0) {
        let k = (((x.ln() - a) / w) as usize).min(bins - 1);
        acc[k] = (acc[k].0 + x.ln(), acc[k].1 + y, acc[k].2 + 1);
    }
    acc.into_iter().filter(|b| b.2 >= 5).map(|(lx, y, n)| ((lx / n as f64).exp(), y / n as f64)).collect()
}

/// Fig. 11: the weight sensitivity of P(O|U).
fn fig11(cv: &Canvas) -> Result<String> {
    let empty = (
        Vec::new(),
        rockfrag_learn::WeightPoint { factor: f64::NAN, weight: f64::NAN, accuracy: f64::NAN, recall: f64::NAN },
    );
    let (pts, best) = cv.a.learned.weights.as_ref().unwrap_or(&empty);
    let rate = |name: &str, f: fn(&rockfrag_learn::WeightPoint) -> f64| Series {
        name: name.into(),
        points: pts.iter().map(|p| (p.factor, f(p))).collect(),
        style: Style::Line,
        color: None,
    };
    save(
        cv.dir,
        "fig11_weight_sensitivity.svg",
        &Chart {
            title: format!(
                "Fig. 11: P(O|U) weight sensitivity (balance {:.2} at {:.2} n0/n1)",
                0.5 * (best.accuracy + best.recall),
                best.factor
            ),
            x_label: "weight factor / (n0/n1)".into(),
            y_label: "5-fold CV rate".into(),
            x_log: false,
            y_range: Some((0.0, 1.0)),
            x_range: None,
            diagonal: false,
            series: vec![rate("accuracy", |p| p.accuracy), rate("recall", |p| p.recall)],
        },
    )
}

/// Figs. 13, 15, 18 and 20: each demand model's out-of-fold prediction against the
/// actual value, paper form and stepwise.
fn predicted_vs_actual(cv: &Canvas) -> Result<Vec<NamedFigure>> {
    let learned = &cv.a.learned;
    let mut predicted = Vec::new();
    for (key, file, title) in [
        ("drift_full_contact", "fig13_pred_vs_actual_drift_fc.svg", "Fig. 13: ln(u_max/H_e), full contact"),
        ("drift_rocking", "fig15_pred_vs_actual_drift_r.svg", "Fig. 15: ln(u_max/H_e), rocking"),
        ("theta_rocking", "fig18_pred_vs_actual_theta_r.svg", "Fig. 18: ln(theta_max/alpha), rocking"),
        ("drift_asbuilt", "fig20_pred_vs_actual_asbuilt.svg", "Fig. 20: ln(u_max/H_e), as-built"),
    ] {
        let mut series = Vec::new();
        for reps in [&learned.paper_form_reports, &learned.stepwise_reports] {
            if let Some(m) = reps.iter().find(|m| m.key == key) {
                series.push(Series {
                    name: format!("{} (CV R^2 {:.2})", m.how, m.cv_r2.unwrap_or(f64::NAN)),
                    points: m.oof.iter().map(|(p, a)| (*a, *p)).collect(),
                    style: Style::Points,
                    color: None,
                });
            }
        }
        let f = save(
            cv.dir,
            file,
            &Chart {
                title: format!("{title}: 5-fold out-of-fold prediction"),
                x_label: "actual (ln)".into(),
                y_label: "predicted (ln)".into(),
                x_log: false,
                y_range: None,
                x_range: None,
                diagonal: true,
                series,
            },
        )?;
        predicted.push(NamedFigure { title: title.to_string(), file: f });
    }
    Ok(predicted)
}

/// Fig. 14: P(CD|FC) at H_e = 7.9 m for five omega_n.
fn fig14(cv: &Canvas) -> Result<String> {
    let (fitted, paper, base, curves) = (&cv.a.learned.paper_form, &cv.paper, cv.base, cv.curves);
    let mut s14 = Vec::new();
    for (k, wn) in [5.0, 7.5, 10.0, 15.0, 20.0].into_iter().enumerate() {
        let case = SampleCase { omega_n_rad_s: wn, ..base };
        let c = curves.at(fitted, &case)?;
        s14.push(shade(&curves.replicates(&case)?, |p| p.p_cd_fc, k));
        s14.push(paired(line(&format!("w_n = {wn} rad/s"), &c, |p| p.p_cd_fc, Style::Line), k));
        let c = curves.at(paper, &SampleCase { omega_n_rad_s: wn, ..base })?;
        s14.push(paired(line(&format!("Eq. (12), w_n = {wn} rad/s"), &c, |p| p.p_cd_fc, Style::Dashed), k));
    }
    save(
        cv.dir,
        "fig14_p_cd_fc.svg",
        &prob_chart("Fig. 14: P(CD|FC), slight damage, H_e = 7.9 m (dashed: the paper's)", s14),
    )
}

/// Fig. 16: P(CD|R) with alpha and with omega_n.
fn fig16(cv: &Canvas) -> Result<String> {
    let (fitted, paper, base, curves) = (&cv.a.learned.paper_form, &cv.paper, cv.base, cv.curves);
    let mut s16 = Vec::new();
    for (k, (a, name)) in
        [(PI / 30.0, "pi/30"), (PI / 15.0, "pi/15"), (PI / 10.0, "pi/10"), (PI / 8.0, "pi/8")].into_iter().enumerate()
    {
        let case = SampleCase { alpha_rad: a, ..base };
        let c = curves.at(fitted, &case)?;
        s16.push(shade(&curves.replicates(&case)?, |p| p.p_cd_r, k));
        s16.push(paired(line(&format!("alpha = {name}"), &c, |p| p.p_cd_r, Style::Line), k));
        let c = curves.at(paper, &SampleCase { alpha_rad: a, ..base })?;
        s16.push(paired(line(&format!("Eq. (13), alpha = {name}"), &c, |p| p.p_cd_r, Style::Dashed), k));
    }
    for (k, wn) in [5.0, 20.0].into_iter().enumerate() {
        let c = curves.at(fitted, &SampleCase { omega_n_rad_s: wn, ..base })?;
        s16.push(paired(line(&format!("w_n = {wn} rad/s (alpha pi/15)"), &c, |p| p.p_cd_r, Style::Points), 4 + k));
    }
    save(cv.dir, "fig16_p_cd_r.svg", &prob_chart("Fig. 16: P(CD|R), slight damage (dashed: the paper's)", s16))
}

/// Fig. 19: P(ID|R) with alpha, f_r, omega_v and CAV_2.
fn fig19(cv: &Canvas) -> Result<String> {
    let (fitted, paper, base, curves) = (&cv.a.learned.paper_form, &cv.paper, cv.base, cv.curves);
    let mut s19 = Vec::new();
    for (k, (a, name)) in [(PI / 30.0, "pi/30"), (PI / 15.0, "pi/15"), (PI / 8.0, "pi/8")].into_iter().enumerate() {
        let case = SampleCase { alpha_rad: a, ..base };
        let c = curves.at(fitted, &case)?;
        s19.push(shade(&curves.replicates(&case)?, |p| p.p_id_r, k));
        s19.push(paired(line(&format!("alpha = {name}"), &c, |p| p.p_id_r, Style::Line), k));
        let c = curves.at(paper, &SampleCase { alpha_rad: a, ..base })?;
        s19.push(paired(line(&format!("Eq. (14), alpha = {name}"), &c, |p| p.p_id_r, Style::Dashed), k));
    }
    for (j, (k, name)) in [(1.0, "w_v = f_r"), (10.0, "w_v = 10 f_r")].into_iter().enumerate() {
        let c = curves.at(fitted, &SampleCase { omega_v_rad_s: k * base.fr_rad_s, ..base })?;
        s19.push(paired(line(name, &c, |p| p.p_id_r, Style::Points), 3 + j));
    }
    for (j, cav) in [1.0, 10.0].into_iter().enumerate() {
        let c = curves.at(fitted, &SampleCase { cav2_m_s: cav, ..base })?;
        s19.push(paired(line(&format!("CAV_2 = {cav} m/s"), &c, |p| p.p_id_r, Style::Points), 5 + j));
    }
    save(cv.dir, "fig19_p_id_r.svg", &prob_chart("Fig. 19: P(ID|R), theta_max/alpha = 0.25 (dashed: the paper's)", s19))
}

/// Fig. 21: rocking against as-built at eight alphas, one pair of panels per model set
/// (bands for the study's own sets).
fn fig21(cv: &Canvas) -> Result<Vec<Fig21Files>> {
    let learned = &cv.a.learned;
    let mut sets: Vec<(String, &ModelSet)> =
        vec![("study paper form".into(), &learned.paper_form), ("study stepwise".into(), &learned.stepwise)];
    let corrected = ModelSet::paper_corrected();
    sets.push(("paper (as printed)".into(), &cv.paper));
    sets.push(("paper_corrected".into(), &corrected));
    for (r, a) in &cv.a.others {
        sets.push((format!("study paper form, impact rule {}", r.as_str()), &a.paper_form));
    }
    let mut fig21 = Vec::new();
    for (label, set) in sets {
        let reps: Option<&[ModelSet]> = if std::ptr::eq(set, &learned.paper_form) {
            Some(cv.curves.boot)
        } else if std::ptr::eq(set, &learned.stepwise) {
            Some(&cv.a.boot.stepwise[..])
        } else {
            None
        };
        fig21.push(fig21_pair(cv, label, set, reps.filter(|r| !r.is_empty()))?);
    }
    Ok(fig21)
}

/// One model set's pair of Fig. 21 panels, with the bands of its replicates when given.
fn fig21_pair(cv: &Canvas, label: String, set: &ModelSet, reps: Option<&[ModelSet]>) -> Result<Fig21Files> {
    let (base, curves) = (cv.base, cv.curves);
    let mut so = Vec::new();
    let mut sc = Vec::new();
    let mut first = None;
    for (k, (a, name)) in FIG21_ALPHAS.into_iter().enumerate() {
        let case = SampleCase { alpha_rad: a, ..base };
        let c = curves.at(set, &case)?;
        if let Some(reps) = reps {
            let rc = curves.replicates_of(reps, &case)?;
            so.push(shade(&rc, |p| p.p_overturn, k));
            sc.push(shade(&rc, |p| p.p_column, k));
        }
        so.push(paired(line(&format!("P_O, alpha = {name}"), &c, |p| p.p_overturn, Style::Line), k));
        sc.push(paired(line(&format!("P_C, alpha = {name}"), &c, |p| p.p_column, Style::Line), k));
        first.get_or_insert(c);
    }
    let c = first.expect("eight alphas");
    let n = FIG21_ALPHAS.len();
    if let Some(reps) = reps {
        let rc = curves.replicates_of(reps, &base)?;
        so.push(shade(&rc, |p| p.asbuilt[3], n));
        sc.push(shade(&rc, |p| p.asbuilt[0], n));
    }
    so.push(paired(line("as-built DS4", &c, |p| p.asbuilt[3], Style::Dashed), n));
    sc.push(paired(line("as-built DS1", &c, |p| p.asbuilt[0], Style::Dashed), n));
    let slug: String = label.chars().map(|ch| if ch.is_ascii_alphanumeric() { ch } else { '_' }).collect();
    let overturn = save(
        cv.dir,
        &format!("fig21_{slug}_overturn.svg"),
        &prob_chart(&format!("Fig. 21: overturning vs as-built DS4, {label}"), so),
    )?;
    let column = save(
        cv.dir,
        &format!("fig21_{slug}_column.svg"),
        &prob_chart(&format!("Fig. 21: column damage vs as-built DS1, {label}"), sc),
    )?;
    Ok(Fig21Files { label, overturn, column })
}

/// Fig. 7: histograms of PGA, PGV, omega_v and Sa(1.0 s) of the scaled motions of the
/// cases; returns the file name.
pub fn fig7(dir: &Path, a: &Analysis) -> Result<String> {
    let t = &a.table;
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
    let name = "fig07_motions.svg";
    rockfrag_study::io::write_atomic(
        &dir.join(name),
        render_histograms(&format!("IM distributions of the {n} motions of the cases (Fig. 7)"), &panels),
    )?;
    Ok(name.to_string())
}

/// Fig. 22: each damage state's outcome curve with its Wald band against the PSDM route
/// with its bootstrap band, and the binned shares; returns the file names.
pub fn fig22(dir: &Path, a: &Analysis) -> Result<Vec<String>> {
    let mut files = Vec::new();
    for (k, st) in a.results.outcomes.states.iter().enumerate() {
        let mut series = Vec::new();
        if let Ok(f) = &st.fit {
            let tri: Vec<(f64, f64, f64)> = f.curve.iter().map(|c| (c.0, c.2, c.3)).collect();
            series.push(crate::plot::named_band("shaded: 90 % Wald band of the outcome fit", &tri, Some(0)));
            series.push(Series {
                name: "outcome MLE (probit)".into(),
                points: f.curve.iter().map(|c| (c.0, c.1)).collect(),
                style: Style::Line,
                color: Some(0),
            });
        }
        series.push(crate::plot::named_band("shaded: 90 % bootstrap band of the PSDM route", &st.psdm_band, Some(1)));
        series.push(Series {
            name: "PSDM route (paper-form refit)".into(),
            points: st.psdm.clone(),
            style: Style::Dashed,
            color: Some(1),
        });
        series.push(Series {
            name: "share failed per PGV bin".into(),
            points: st.bins.clone(),
            style: Style::Points,
            color: Some(2),
        });
        let file = format!("fig22_outcomes_{k}.svg");
        rockfrag_study::io::write_atomic(
            &dir.join(&file),
            render_svg(&Chart::fragility(&format!("{}: outcomes against the PSDM route", st.name), series)),
        )?;
        files.push(file);
    }
    Ok(files)
}

/// The decision against alpha for the study paper form, PSDM route (solid) and with the
/// as-built curves from the outcomes (dashed): the criteria's margins, and the rates and
/// repair costs on the example hazard curve. Returns the two file names.
pub fn decision(dir: &Path, a: &Analysis) -> Result<DecisionFigures> {
    let d = &a.results.decision;
    let label = &d.sets[0].label;
    let mut margins = Vec::new();
    let mut rates = Vec::new();
    for (k, s) in d.sets.iter().filter(|s| &s.label == label).enumerate() {
        let style = if k == 0 { Style::Line } else { Style::Dashed };
        let rows = &s.decision.rows;
        let pts = |f: &dyn Fn(&rockfrag_fragility::decision::AlphaDecision) -> f64| {
            rows.iter().map(|r| (r.alpha_rad, f(r))).collect::<Vec<_>>()
        };
        let route = &s.route;
        type Of = fn(&rockfrag_fragility::decision::AlphaDecision) -> f64;
        let margin_lines: [(&str, Of); 2] =
            [("max (P_O - P_DS4)", |r| r.overturn.max_excess), ("max (P_C - P_DS1)", |r| r.column.max_excess)];
        let rate_lines: [(&str, Of); 4] = [
            ("rocking repair cost", |r| 1e3 * r.rocking_cost),
            ("as-built repair cost", |r| 1e3 * r.asbuilt_cost),
            ("overturning rate", |r| 1e3 * r.overturn_rate),
            ("as-built DS4 rate", |r| 1e3 * r.asbuilt_ds4_rate),
        ];
        for (out, lines) in [(&mut margins, &margin_lines[..]), (&mut rates, &rate_lines[..])] {
            for (c, (name, f)) in lines.iter().enumerate() {
                out.push(Series { name: format!("{name}, {route}"), points: pts(f), style, color: Some(c) });
            }
        }
    }
    margins.push(Series {
        name: "criterion holds below 0".into(),
        points: vec![
            (d.sets[0].decision.rows[0].alpha_rad, 0.0),
            (d.sets[0].decision.rows.last().map(|r| r.alpha_rad).unwrap_or(0.4), 0.0),
        ],
        style: Style::Dashed,
        color: Some(7),
    });
    let chart = |title: &str, y: &str, series: Vec<Series>| Chart {
        title: title.into(),
        x_label: "alpha (rad)".into(),
        y_label: y.into(),
        x_log: false,
        y_range: None,
        x_range: None,
        diagonal: false,
        series,
    };
    let f1 = save(
        dir,
        "fig23_decision_margins.svg",
        &chart(&format!("Decision: largest excess of rocking over as-built, {label}"), "probability", margins),
    )?;
    let f2 = save(
        dir,
        "fig24_decision_rates.svg",
        &chart(&format!("Decision: rates and repair cost on the example hazard, {label}"), "per 1000 years", rates),
    )?;
    Ok(DecisionFigures { margins: f1, rates: f2 })
}

/// Fig. 26: reliability diagrams of the held-out cloud, one chart per model set of the
/// first two (the study's paper form and stepwise) and one of P(O|U) by every set:
/// predicted probability against the observed share per bin, with the diagonal.
/// Returns (file, caption) pairs.
pub fn validation(dir: &Path, v: &rockfrag_study::validation::ValidationResults) -> Result<Vec<(String, String)>> {
    let chart = |title: String, series: Vec<Series>| Chart {
        title,
        x_label: "predicted probability".into(),
        y_label: "observed share".into(),
        x_log: false,
        y_range: Some((0.0, 1.0)),
        x_range: Some((0.0, 1.0)),
        diagonal: true,
        series,
    };
    let pts = |r: &rockfrag_study::validation::CloudRow| -> Vec<(f64, f64)> {
        r.bins.iter().filter(|b| b.n >= 5).map(|b| (b.predicted, b.observed)).collect()
    };
    let mut out = Vec::new();
    let mut sets: Vec<&str> = Vec::new();
    for r in &v.cloud {
        if !sets.contains(&r.set.as_str()) {
            sets.push(&r.set);
        }
    }
    let show = ["p_u", "p_o_given_u", "p_o", "p_c", "asbuilt_ds4"];
    for (k, set) in sets.iter().take(2).enumerate() {
        let series: Vec<Series> = v
            .cloud
            .iter()
            .filter(|r| r.set == *set && show.contains(&r.quantity.as_str()))
            .enumerate()
            .map(|(c, r)| Series { name: r.quantity.clone(), points: pts(r), style: Style::Line, color: Some(c) })
            .collect();
        let title = format!("Held-out cloud: reliability of {set} (bins of at least 5 cases)");
        let file = save(dir, &format!("fig26_validation_reliability_{k}.svg"), &chart(title.clone(), series))?;
        out.push((file, title));
    }
    let series: Vec<Series> = v
        .cloud
        .iter()
        .filter(|r| r.quantity == "p_o_given_u")
        .enumerate()
        .map(|(c, r)| Series { name: r.set.clone(), points: pts(r), style: Style::Line, color: Some(c) })
        .collect();
    let title = "Held-out cloud: reliability of P(O|U) by every model set".to_string();
    out.push((save(dir, "fig26_validation_p_o_given_u.svg", &chart(title.clone(), series))?, title));
    Ok(out)
}

#[cfg(test)]
mod tests {
    /// Ten bins evenly spaced in ln x over [0.1, 10]: ten points at x = 0.1 (all 1) fill
    /// the first bin, share 1 at x = 0.1; six at x = 10 (half 1) the last, share 0.5 at
    /// 10; four at x = 1 (below the 5-point minimum) are left out.
    #[test]
    fn binned_shares_by_hand() {
        let mut pts = vec![(0.1, 1.0); 10];
        pts.extend([(10.0, 1.0), (10.0, 0.0), (10.0, 1.0), (10.0, 0.0), (10.0, 1.0), (10.0, 0.0)]);
        pts.extend([(1.0, 1.0); 4]);
        pts.push((f64::NAN, 1.0));
        let b = super::binned_shares(&pts);
        assert_eq!(b.len(), 2, "{b:?}");
        assert!((b[0].0 - 0.1).abs() < 1e-12 && b[0].1 == 1.0, "{b:?}");
        assert!((b[1].0 - 10.0).abs() < 1e-9 && b[1].1 == 0.5, "{b:?}");
        assert_eq!(super::data_range(&pts), Some((0.1, 10.0)));
        assert_eq!(super::binned_shares(&[]), Vec::<(f64, f64)>::new());
    }
}
