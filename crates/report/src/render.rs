//! `report.md` from a [`StudyResults`] through the templates in `templates/` (one per
//! section, embedded at compile time; minijinja). The prose lives in the templates; the
//! filters here only format numbers the way the report prints them.

use minijinja::value::Serde;
use minijinja::{Environment, Value, context};
use rockfrag_study::analysis::StudyResults;
use serde::Serialize;
use std::f64::consts::PI;

/// The templates, by name.
const TEMPLATES: [(&str, &str); 18] = [
    ("assess.md.j2", include_str!("../templates/assess.md.j2")),
    ("direct.md.j2", include_str!("../templates/direct.md.j2")),
    ("report.md.j2", include_str!("../templates/report.md.j2")),
    ("macros.md.j2", include_str!("../templates/macros.md.j2")),
    ("setup.md.j2", include_str!("../templates/setup.md.j2")),
    ("summary.md.j2", include_str!("../templates/summary.md.j2")),
    ("motions.md.j2", include_str!("../templates/motions.md.j2")),
    ("classes.md.j2", include_str!("../templates/classes.md.j2")),
    ("models.md.j2", include_str!("../templates/models.md.j2")),
    ("figures.md.j2", include_str!("../templates/figures.md.j2")),
    ("design.md.j2", include_str!("../templates/design.md.j2")),
    ("decision.md.j2", include_str!("../templates/decision.md.j2")),
    ("outcomes.md.j2", include_str!("../templates/outcomes.md.j2")),
    ("im_choice.md.j2", include_str!("../templates/im_choice.md.j2")),
    ("stripes.md.j2", include_str!("../templates/stripes.md.j2")),
    ("impact_rules.md.j2", include_str!("../templates/impact_rules.md.j2")),
    ("closing.md.j2", include_str!("../templates/closing.md.j2")),
    ("validation.md.j2", include_str!("../templates/validation.md.j2")),
];

/// Errors of rendering: a template that does not parse or a value it cannot print.
#[derive(Debug, thiserror::Error)]
#[error("report template: {0}")]
pub struct RenderError(String);

impl From<minijinja::Error> for RenderError {
    fn from(e: minijinja::Error) -> Self {
        // The template's name and line are in the error's display.
        let mut s = format!("{e}");
        let mut src = std::error::Error::source(&e);
        while let Some(c) = src {
            s.push_str(&format!(": {c}"));
            src = c.source();
        }
        RenderError(s)
    }
}

/// A template value as f64 (NaN for none, undefined or a non-number: the report prints
/// `NaN`, as Rust's formatting of a missing value did).
fn number(v: &Value) -> f64 {
    f64::try_from(v.clone()).unwrap_or(f64::NAN)
}

/// `{{ x|f(3) }}`: fixed decimals.
fn fixed(v: Value, n: usize) -> String {
    format!("{:.n$}", number(&v))
}

/// `{{ x|e(2) }}`: scientific with `n` decimals (`1.23e-4`).
fn sci(v: Value, n: usize) -> String {
    format!("{:.n$e}", number(&v))
}

/// `{{ x|num }}`: Rust's shortest round-trip display of a number (`0.05`, `2`).
fn num(v: Value) -> String {
    if v.is_integer() { v.to_string() } else { format!("{}", number(&v)) }
}

/// `{{ x|g3 }}`: three decimals, scientific below 1e-3 or from 1e4, `0` for zero.
fn g3(v: Value) -> String {
    let x = number(&v);
    if x == 0.0 {
        "0".into()
    } else if x.abs() < 1e-3 || x.abs() >= 1e4 {
        format!("{x:.3e}")
    } else {
        format!("{x:.3}")
    }
}

/// `{{ x|p3 }}`: a probability or a difference of probabilities, as `g3` but `0` below
/// 5e-7 in magnitude (issue 42: `-3.151e-18` is rounding noise of two curves that are
/// both 0 or 1 there, and no study resolves a probability that small).
fn p3(v: Value) -> String {
    if number(&v).abs() < 5e-7 { "0".into() } else { g3(v) }
}

/// `{{ x|pct }}`: a share as `12.3 %`.
fn pct(v: Value) -> String {
    format!("{:.1} %", 100.0 * number(&v))
}

/// `{{ alpha|pi1 }}`: pi / alpha with one decimal (`pi/{{ a|pi1 }}` prints `pi/15.0`).
fn pi1(v: Value) -> String {
    format!("{:.1}", PI / number(&v))
}

/// `{{ groups|groups }}`: scale groups (`count`, `low`, `high`) as `[(456, 0.8, 1.2), ...]`.
fn groups(v: Value) -> String {
    let items: Vec<String> = v
        .try_iter()
        .map(|it| {
            it.map(|g| {
                let f = |k: &str| g.get_attr(k).map(num).unwrap_or_default();
                format!("({}, {}, {})", f("count"), f("low"), f("high"))
            })
            .collect()
        })
        .unwrap_or_default();
    format!("[{}]", items.join(", "))
}

/// `{{ how|from_firth }}`: the part of a model's provenance from `Firth` on.
fn from_firth(s: String) -> String {
    s.find("Firth").map(|i| s[i..].to_string()).unwrap_or_default()
}

/// The template environment with every template and filter of the report.
pub fn environment() -> Result<Environment<'static>, RenderError> {
    let mut env = Environment::new();
    env.set_syntax(
        minijinja::syntax::SyntaxConfig::builder()
            .trim_blocks(true)
            .lstrip_blocks(true)
            .keep_trailing_newline(true)
            .build()?,
    );
    for (name, src) in TEMPLATES {
        env.add_template(name, src)?;
    }
    env.add_filter("f", fixed);
    env.add_filter("e", sci);
    env.add_filter("num", num);
    env.add_filter("g3", g3);
    env.add_filter("p3", p3);
    env.add_filter("pct", pct);
    env.add_filter("pi1", pi1);
    env.add_filter("groups", groups);
    env.add_filter("from_firth", from_firth);
    Ok(env)
}

/// Renders `template` (one of the section templates, or `report.md.j2` for the whole
/// report) from the results and the figures' file names.
pub fn render(template: &str, results: &StudyResults, figs: &impl Serialize) -> Result<String, RenderError> {
    render_value(template, results, figs)
}

/// [`render`] from any value shaped like the results (a section reads only its part),
/// as the tests render a section from hand-made numbers.
pub fn render_value(template: &str, results: &impl Serialize, figs: &impl Serialize) -> Result<String, RenderError> {
    let env = environment()?;
    let t = env.get_template(template)?;
    Ok(t.render(context! { r => Value::from(Serde(results)), figs => Value::from(Serde(figs)) })?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The filters print as Rust's formatting does (hand-written expectations).
    #[test]
    fn filters_format_numbers_as_the_report_prints_them() {
        let v = |x: f64| Value::from(x);
        assert_eq!(fixed(v(0.12345), 3), "0.123");
        assert_eq!(fixed(Value::from(()), 2), "NaN");
        assert_eq!(fixed(Value::from(7), 1), "7.0");
        assert_eq!(sci(v(0.000_234_5), 2), "2.35e-4");
        assert_eq!(num(v(2.0)), "2");
        assert_eq!(num(v(0.05)), "0.05");
        assert_eq!(num(Value::from(12)), "12");
        assert_eq!(g3(v(0.0)), "0");
        assert_eq!(g3(v(0.000_123_4)), "1.234e-4");
        assert_eq!(g3(v(12_345.0)), "1.234e4");
        assert_eq!(g3(v(-1.23456)), "-1.235");
        assert_eq!(p3(v(-3.151e-18)), "0");
        assert_eq!(p3(v(3.078e-4)), "3.078e-4");
        assert_eq!(p3(v(-0.027)), "-0.027");
        assert_eq!(pct(v(0.9412)), "94.1 %");
        assert_eq!(pi1(v(PI / 15.0)), "15.0");
        assert_eq!(from_firth("paper form (Firth penalised)".into()), "Firth penalised)");
        assert_eq!(from_firth("stepwise".into()), "");
        let g = Value::from(Serde(serde_json::json!([
            {"count": 456, "low": 0.8, "high": 1.2},
            {"count": 184, "low": 1.25, "high": 2.5},
        ])));
        assert_eq!(groups(g), "[(456, 0.8, 1.2), (184, 1.25, 2.5)]");
    }

    /// A macro of `macros.md.j2` on hand-made values.
    fn macro_of(call: &str, r: serde_json::Value) -> String {
        let env = environment().unwrap();
        let src = format!("{{% from \"macros.md.j2\" import range, pirange, performance %}}{{{{ {call} }}}}");
        env.render_str(&src, context! { r => Value::from(Serde(r)) }).unwrap()
    }

    /// The range macros read the ends by name; an empty range reads as none.
    #[test]
    fn ranges_print_both_ends_by_name() {
        let r = serde_json::json!({"from_rad": PI / 15.0, "to_rad": PI / 10.0});
        assert_eq!(macro_of("range(r)", r.clone()), "0.2094 to 0.3142 rad (pi/15.0 to pi/10.0)");
        assert_eq!(macro_of("pirange(r)", r), "pi/15.0 to pi/10.0");
        assert_eq!(macro_of("range(r)", serde_json::Value::Null), "none in pi/30 to pi/8");
        assert_eq!(macro_of("pirange(r)", serde_json::Value::Null), "none");
    }

    /// A logistic model's performance line from hand-made numbers: accuracy and recall by
    /// name, the minority weight, and the Firth note.
    #[test]
    fn a_logistic_performance_line_reads_accuracy_and_recall_by_name() {
        let m = serde_json::json!({
            "n": 462, "how": "paper form (Firth penalised: separated)", "cv_r2": null, "dropped_rows": 0,
            "accuracy_recall": {"accuracy": 0.8123, "recall": 0.7}, "cv_accuracy_recall": {"accuracy": 0.81, "recall": 0.795},
            "minority_weight": 4.56,
        });
        assert_eq!(
            macro_of("performance(r)", m),
            "n = 462, accuracy 81.2 % / recall 70.0 % on the fitted data, 5-fold CV accuracy 81.0 % / recall 79.5 %, minority weight 4.56 [Firth penalised: separated)]"
        );
    }

    /// The class section from hand-made results: one row per rule, and the paper-implied
    /// row only with the paper-like set.
    #[test]
    fn the_class_section_from_hand_made_results() {
        let counts =
            |f: usize, r: usize, o: usize| serde_json::json!({"full_contact": f, "rocking": r, "overturned": o});
        let mut r = serde_json::json!({"classes": {
            "rules": [{"rule": "contact", "classes": counts(170, 410, 60)}, {"rule": "rigid", "classes": counts(170, 400, 70)}],
            "paper_expected": null,
        }});
        let md = render_value("classes.md.j2", &r, &serde_json::json!({})).unwrap();
        assert_eq!(
            md,
            "\n## Response classes (Fig. 8)\n\n| | full contact | rocking | overturned |\n| --- | --- | --- | --- |\n| paper | 178 | 386 | 76 |\n| this study, impact rule `contact` | 170 | 410 | 60 |\n| this study, impact rule `rigid` | 170 | 400 | 70 |\n"
        );
        r["classes"]["paper_expected"] =
            serde_json::json!({"full_contact": 177.6, "rocking": 386.2, "overturned": 76.2});
        let md = render_value("classes.md.j2", &r, &serde_json::json!({})).unwrap();
        assert!(
            md.contains("| Eqs. (10)-(11) on these cases and the paper-implied PGV lognormal | 178 | 386 | 76 |\n"),
            "{md}"
        );
    }

    /// A field the template needs and the results lack is an error naming the
    /// template, never a silent blank.
    #[test]
    fn a_missing_section_is_an_error_naming_the_template() {
        let e = render_value("classes.md.j2", &serde_json::json!({}), &serde_json::json!({})).unwrap_err();
        assert!(e.to_string().contains("classes.md.j2"), "{e}");
    }

    /// Every template parses.
    #[test]
    fn every_template_parses() {
        let env = environment().unwrap();
        for (name, _) in TEMPLATES {
            env.get_template(name).unwrap();
        }
    }
}
