//! `report.md` from a [`StudyResults`] through the templates in `templates/` (one per
//! section, embedded at compile time; minijinja). The prose lives in the templates; the
//! filters here only format numbers the way the report prints them.

use minijinja::value::Serde;
use minijinja::{Environment, Value, context};
use rockfrag_study::analysis::StudyResults;
use serde::Serialize;
use std::f64::consts::PI;

/// The templates, by name.
const TEMPLATES: [(&str, &str); 14] = [
    ("report.md.j2", include_str!("../templates/report.md.j2")),
    ("macros.md.j2", include_str!("../templates/macros.md.j2")),
    ("setup.md.j2", include_str!("../templates/setup.md.j2")),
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
    env.add_filter("pct", pct);
    env.add_filter("pi1", pi1);
    env.add_filter("groups", groups);
    env.add_filter("from_firth", from_firth);
    Ok(env)
}

/// Renders `template` (one of the section templates, or `report.md.j2` for the whole
/// report) from the results and the figures' file names.
pub fn render(template: &str, results: &StudyResults, figs: &impl Serialize) -> Result<String, RenderError> {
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
        assert_eq!(pct(v(0.9412)), "94.1 %");
        assert_eq!(pi1(v(PI / 15.0)), "15.0");
        assert_eq!(from_firth("paper form (Firth penalised)".into()), "Firth penalised)");
        assert_eq!(from_firth("stepwise".into()), "");
        let g = Value::from(Serde(vec![(456usize, 0.8, 1.2), (184, 1.25, 2.5)]));
        assert_eq!(groups(g), "[(456, 0.8, 1.2), (184, 1.25, 2.5)]");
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
