//! The report of `rockfrag assess`: its figures (direct curves per alpha against the
//! as-built ones, the criteria's margins, and the direct against the surrogate per alpha)
//! and `report.md`, rendered by `templates/assess.md.j2` from a view of the assessment
//! with named fields only.

use crate::plot::{Chart, Series, Style, render_svg};
use rockfrag_fragility::AdmissibleRange;
use rockfrag_study::Result;
use rockfrag_study::assess::fit::{CurveSet, DirectCurve};
use rockfrag_study::assess::{Assessment, Q_DS4, Q_P_C, Q_P_O};
use rockfrag_study::io::write_atomic;
use serde::Serialize;
use std::f64::consts::PI;
use std::path::Path;

/// The study report's figures of its direct check (`fig25_direct_*.svg`): P_O and P_C
/// per alpha and the margins; returns (file, caption) pairs.
pub fn study_figures(a: &Assessment, dir: &Path) -> Result<Vec<(String, String)>> {
    Ok(figures(a, dir, "fig25_direct_", false)?.into_iter().map(|f| (f.file, f.caption)).collect())
}

/// An alpha range as the report prints it: `0.2094 to 0.3142 rad (pi/15.0 to pi/10.0)`
/// or `none`.
pub fn range_text(r: &AdmissibleRange) -> String {
    match r {
        Some((lo, hi)) => format!("{lo:.4} to {hi:.4} rad (pi/{:.1} to pi/{:.1})", PI / lo, PI / hi),
        None => "none".into(),
    }
}

fn opt_alpha(a: Option<f64>) -> String {
    a.map(|x| format!("{x:.4} rad (pi/{:.1})", PI / x)).unwrap_or_else(|| "none".into())
}

fn curve_series(name: &str, c: &DirectCurve, levels: &[f64], xs: &[f64], color: usize, style: Style) -> Series {
    Series {
        name: name.into(),
        points: xs.iter().map(|&x| (x, c.probability(levels, x))).collect(),
        style,
        color: Some(color),
    }
}

fn chart(title: &str, x_label: &str, series: Vec<Series>) -> Chart {
    Chart { x_label: x_label.into(), ..Chart::fragility(title, series) }
}

fn save(dir: &Path, name: &str, c: &Chart) -> Result<String> {
    write_atomic(&dir.join(name), render_svg(c))?;
    Ok(name.to_string())
}

/// The figures: P_O and P_C per alpha against as-built DS4 and DS1, the margins, and per
/// alpha the direct against the surrogate (with `--models`).
fn figures(a: &Assessment, dir: &Path, prefix: &str, per_alpha: bool) -> Result<Vec<Figure>> {
    let c: &CurveSet = &a.main_curves;
    let xs = &a.criteria_ims;
    let xl = format!("{} ({})", a.im.to_uppercase(), a.unit);
    let mut out = Vec::new();
    for (mode, k, asb, file, title) in [
        ("P_O", 1usize, 3usize, "overturn.svg", "Overturning P_O per alpha against as-built DS4 (direct)"),
        ("P_C", 2, 0, "column.svg", "Rocking column damage P_C per alpha against as-built DS1 (direct)"),
    ] {
        let mut s: Vec<Series> = a
            .alphas
            .iter()
            .enumerate()
            .map(|(i, al)| {
                curve_series(
                    &format!("{mode}, alpha pi/{:.1}", PI / al),
                    &c.rocking[i][k],
                    &a.levels,
                    xs,
                    i + 1,
                    Style::Line,
                )
            })
            .collect();
        s.push(curve_series(&format!("as built DS{}", asb + 1), &c.asbuilt[asb], &a.levels, xs, 0, Style::Dashed));
        let obs = a.rows.iter().filter(|r| r.alpha_rad == a.alphas[0] && r.impact_rule == a.rules[0]);
        s.push(Series {
            name: format!("as built DS{}, observed", asb + 1),
            points: obs.map(|r| (r.im, r.asbuilt[asb])).collect(),
            style: Style::Points,
            color: Some(0),
        });
        out.push(Figure { file: save(dir, &format!("{prefix}{file}"), &chart(title, &xl, s))?, caption: title.into() });
    }
    let d = &a.decisions[0];
    let line = |name: &str, f: &dyn Fn(&rockfrag_fragility::decision::AlphaDecision) -> f64, color| Series {
        name: name.into(),
        points: d.rows.iter().map(|r| (r.alpha_rad, f(r))).collect(),
        style: Style::Line,
        color: Some(color),
    };
    let mut m = vec![
        line("max (P_O - P_DS4)", &|r| r.overturn.max_excess, 1),
        line("max (P_C - P_DS1)", &|r| r.column.max_excess, 2),
    ];
    m.push(Series {
        name: "criterion holds below 0".into(),
        points: vec![(a.alphas[0], 0.0), (*a.alphas.last().unwrap_or(&a.alphas[0]), 0.0)],
        style: Style::Dashed,
        color: Some(7),
    });
    let margins = Chart {
        title: "Decision by direct simulation: largest excess of rocking over as built".into(),
        x_label: "alpha (rad)".into(),
        y_label: "probability".into(),
        x_log: false,
        y_range: None,
        x_range: None,
        diagonal: false,
        series: m,
    };
    out.push(Figure { file: save(dir, &format!("{prefix}margins.svg"), &margins)?, caption: margins.title.clone() });
    if let Some(sc) = a.surrogate.as_ref().filter(|_| per_alpha) {
        for (i, al) in a.alphas.iter().enumerate() {
            let rows: Vec<_> = sc.rows.iter().filter(|r| r.alpha_rad == *al).collect();
            let pts = |f: &dyn Fn(&rockfrag_study::assess::SurrogateRow) -> Option<f64>| -> Vec<(f64, f64)> {
                rows.iter().filter_map(|r| f(r).map(|v| (r.im, v))).collect()
            };
            let mut s = vec![
                curve_series("P_O direct (fit)", &c.rocking[i][1], &a.levels, xs, 1, Style::Line),
                Series {
                    name: "P_O direct (observed)".into(),
                    points: pts(&|r| Some(r.direct[Q_P_O])),
                    style: Style::Points,
                    color: Some(1),
                },
                Series {
                    name: "P_O surrogate, own IMs".into(),
                    points: pts(&|r| Some(r.own[Q_P_O])),
                    style: Style::Dashed,
                    color: Some(1),
                },
                curve_series("P_C direct (fit)", &c.rocking[i][2], &a.levels, xs, 2, Style::Line),
                Series {
                    name: "P_C surrogate, own IMs".into(),
                    points: pts(&|r| Some(r.own[Q_P_C])),
                    style: Style::Dashed,
                    color: Some(2),
                },
                curve_series("as built DS4 direct (fit)", &c.asbuilt[3], &a.levels, xs, 0, Style::Line),
                Series {
                    name: "as built DS4 surrogate, own IMs".into(),
                    points: pts(&|r| Some(r.own[Q_DS4])),
                    style: Style::Dashed,
                    color: Some(0),
                },
            ];
            if rows.iter().any(|r| r.fixed.is_some()) {
                s.push(Series {
                    name: "P_O surrogate, Fig. 21 fixed IMs".into(),
                    points: pts(&|r| r.fixed.map(|f| f[Q_P_O])),
                    style: Style::Points,
                    color: Some(4),
                });
            }
            let title = format!("Direct against surrogate at alpha pi/{:.1}", PI / al);
            let file = format!("{prefix}surrogate_{i}.svg");
            out.push(Figure { file: save(dir, &file, &chart(&title, &xl, s))?, caption: title });
        }
    }
    Ok(out)
}

/// A figure of the report.
#[derive(Debug, Clone, Serialize)]
struct Figure {
    file: String,
    caption: String,
}

/// One alpha of the decision table.
#[derive(Debug, Clone, Serialize)]
struct AlphaView {
    alpha_rad: f64,
    binding: String,
    overturn_excess: f64,
    overturn_at: f64,
    column_excess: f64,
    column_at: f64,
    admissible_share: Option<f64>,
    surrogate_binding: Option<String>,
}

/// The report's view of an assessment: named fields only.
#[derive(Debug, Clone, Serialize)]
struct View {
    bridge: String,
    omega_n_rad_s: f64,
    he_m: f64,
    deck_mass_kg: f64,
    k_n_m: f64,
    zeta: f64,
    motions: String,
    records: usize,
    im: String,
    unit: String,
    levels: usize,
    level_from: f64,
    level_to: f64,
    scale_min: f64,
    scale_max: f64,
    alphas: usize,
    rules: String,
    asbuilt_model: String,
    rocking_analyses: usize,
    asbuilt_analyses: usize,
    analyses_s: f64,
    admissible: String,
    paper_reading: String,
    risk_optimal: String,
    cost_optimal: String,
    rocking_cheaper: bool,
    tolerance: f64,
    alpha_step_rad: f64,
    ends: Option<rockfrag_fragility::decision::RangeEnds>,
    rows: Vec<AlphaView>,
    replicates: usize,
    any_admissible_share: Option<f64>,
    surrogate_admissible: Option<String>,
    surrogate_paper_reading: Option<String>,
    same_answer: Option<bool>,
    largest: Vec<rockfrag_study::assess::LargestDifference>,
    other_rules: Vec<RuleView>,
    figures: Vec<Figure>,
}

#[derive(Debug, Clone, Serialize)]
struct RuleView {
    rule: String,
    admissible: String,
}

fn view(a: &Assessment, figures: Vec<Figure>) -> View {
    let d = &a.decisions[0];
    let sd = a.surrogate.as_ref().and_then(|s| s.decision.as_ref());
    let rows = d
        .rows
        .iter()
        .enumerate()
        .map(|(i, r)| AlphaView {
            alpha_rad: r.alpha_rad,
            binding: r.binding.clone(),
            overturn_excess: r.overturn.max_excess,
            overturn_at: r.overturn.pgv_m_s,
            column_excess: r.column.max_excess,
            column_at: r.column.pgv_m_s,
            admissible_share: a.bootstrap.as_ref().map(|b| b.admissible_share[i]),
            surrogate_binding: sd.map(|s| s.rows[i].binding.clone()),
        })
        .collect();
    View {
        bridge: a.bridge.spec.name.clone(),
        omega_n_rad_s: a.bridge.omega_n_rad_s,
        he_m: a.bridge.spec.he_m,
        deck_mass_kg: a.bridge.spec.deck_mass_kg,
        k_n_m: a.bridge.k_n_m,
        zeta: a.bridge.spec.zeta,
        motions: a.motions.clone(),
        records: a.records.len(),
        im: a.im.clone(),
        unit: a.unit.clone(),
        levels: a.levels.len(),
        level_from: a.levels[0],
        level_to: *a.levels.last().unwrap_or(&a.levels[0]),
        scale_min: a.scale_caps.0,
        scale_max: a.scale_caps.1,
        alphas: a.alphas.len(),
        rules: a.rules.join(", "),
        asbuilt_model: a.asbuilt_model.clone(),
        rocking_analyses: a.analyses.0,
        asbuilt_analyses: a.analyses.1,
        analyses_s: a.analyses_s,
        admissible: range_text(&d.admissible),
        paper_reading: range_text(&d.paper_reading),
        risk_optimal: opt_alpha(d.risk_optimal_alpha),
        cost_optimal: opt_alpha(d.cost_optimal_alpha),
        rocking_cheaper: d.rocking_cheaper,
        tolerance: d.rule.tolerance,
        alpha_step_rad: d.alpha_step_rad,
        ends: d.ends.clone(),
        rows,
        replicates: a.bootstrap.as_ref().map(|b| b.replicates).unwrap_or(0),
        any_admissible_share: a.bootstrap.as_ref().map(|b| b.any_admissible_share),
        surrogate_admissible: sd.map(|s| range_text(&s.admissible)),
        surrogate_paper_reading: sd.map(|s| range_text(&s.paper_reading)),
        same_answer: a.surrogate.as_ref().and_then(|s| s.same_answer),
        largest: a.surrogate.iter().flat_map(|s| s.largest.iter().take(6)).cloned().collect(),
        other_rules: a
            .rules
            .iter()
            .zip(&a.decisions)
            .skip(1)
            .map(|(r, d)| RuleView { rule: r.clone(), admissible: range_text(&d.admissible) })
            .collect(),
        figures,
    }
}

/// Draws the figures and writes `report.md` and `report.html` into `dir`; returns the
/// file names.
pub fn write(a: &Assessment, dir: &Path) -> Result<Vec<String>> {
    let figs = figures(a, dir, "assess_", true)?;
    let mut files: Vec<String> = figs.iter().map(|f| f.file.clone()).collect();
    let v = view(a, figs);
    let md = crate::render::render_value("assess.md.j2", &v, &()).map_err(rockfrag_study::pipeline::render_error)?;
    write_atomic(&dir.join("report.md"), &md)?;
    let html = crate::html::report_html(&md, dir).map_err(rockfrag_study::StudyError::from)?;
    write_atomic(&dir.join("report.html"), html)?;
    files.extend(["report.md".to_string(), "report.html".to_string()]);
    // A site's assessment (`rockfrag assess --site`) wrote its answer first as
    // `site.md`: its web page, with the site's figures inlined.
    let site = dir.join("site.md");
    if site.exists() {
        let md = std::fs::read_to_string(&site).map_err(rockfrag_study::StudyError::from)?;
        let html = crate::html::report_html(&md, dir).map_err(rockfrag_study::StudyError::from)?;
        write_atomic(&dir.join("site.html"), html)?;
        files.push("site.html".into());
    }
    Ok(files)
}
